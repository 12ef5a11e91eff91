"""One week of the AweTurbine FMU through fmpy: wind at 18 gates in, the
internal MPC controller (multiple sensors, expected energy) flying the
turbine, altitude and power out. Writes a PNG with the wind field, the
altitude flown over it, and the net power.

    .venv/bin/python examples/fmu_week.py [--fmu target/fmu/AweTurbine.fmu]
        [--wind wind.csv] [--out out/fmu_week.png] [--step 600]

`--wind` takes a wide CSV record (the planner's format: a time column, then
one column per gate headed by its height in m, one row per 30-min interval);
the default is the project's default record, planner/data/default_record.csv.
The first week is flown.
"""

import argparse
import sys
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.dates as mdates  # noqa: E402
import matplotlib.patheffects as patheffects  # noqa: E402
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from awe_grid.record import at_gates, fmu_inputs, read_record  # noqa: E402
from fmpy import simulate_fmu  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
TAU = 1800.0
HEIGHTS = 150.0 + 50.0 * np.arange(18)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=str(ROOT / "target" / "fmu" / "AweTurbine.fmu"))
    ap.add_argument("--wind", default=str(ROOT / "planner" / "data" / "default_record.csv"), help="wide CSV record")
    ap.add_argument("--out", default=str(ROOT / "out" / "fmu_week.png"))
    ap.add_argument("--step", type=float, default=600.0, help="communication step (s), a divisor of 1800")
    args = ap.parse_args()

    # The first week at the FMU's 18 gates.
    record = read_record(args.wind)
    wind = at_gates(record, HEIGHTS)[: 7 * 48]
    k = wind.shape[0]
    start = np.datetime64(record.times[0].replace(tzinfo=None), "s")  # UTC

    # Inputs are interval averages, one sample per interval start; the FMU
    # declares them discrete, so fmpy holds each value over its interval.
    # The setpoint is unused by the internal controller; giving it keeps fmpy
    # from warning about an input without a signal.
    signals = fmu_inputs(wind, TAU, setpoint=150.0)

    result = simulate_fmu(
        args.fmu,
        stop_time=k * TAU,
        output_interval=args.step,
        input=signals,
        start_values={"controller": 2, "sensor": 2},  # expected energy, multiple sensors
        output=["altitude", "net_power", "p1", "p3", "energy", "hub_wind", "moves"],
    )
    # Time axes in UTC dates: the FMU's time is seconds since the record's first interval.
    def dates(seconds):
        return start + np.asarray(np.round(seconds), dtype="timedelta64[s]")

    t = dates(result["time"])
    # Two rows of plots and a narrow column for the colour bar: the bar takes
    # its own column, so that both panels keep the same width and their time
    # axes line up.
    fig, axes = plt.subplots(
        2, 2, figsize=(12, 7), layout="constrained",
        gridspec_kw={"height_ratios": [3, 2], "width_ratios": [60, 1]},
    )
    (ax1, cax), (ax2, blank) = axes
    blank.axis("off")
    ax2.sharex(ax1)
    edges_t = dates(np.arange(k + 1) * TAU)
    edges_h = np.concatenate([HEIGHTS - 25.0, [HEIGHTS[-1] + 25.0]])
    mesh = ax1.pcolormesh(edges_t, edges_h, wind.T, cmap="viridis", shading="flat")
    fig.colorbar(mesh, cax=cax, label="wind speed (m/s)")
    # A dark outline keeps the white line visible on the light cells and in the legend.
    ax1.step(t, result["altitude"], where="pre", color="white", lw=1.5, label="altitude flown",
             path_effects=[patheffects.Stroke(linewidth=3, foreground="k"), patheffects.Normal()])
    ax1.set_ylabel("altitude (m)")
    ax1.set_title(
        f"AweTurbine FMU, one week: {result['energy'][-1]:.0f} kWh net, {result['moves'][-1]} moves"
    )
    ax1.tick_params(labelbottom=False)
    ax2.step(t, result["net_power"], where="pre", label="net power", color="k")
    ax2.step(t, result["p1"], where="pre", label="generated p1", color="#009E73", alpha=0.7)
    ax2.step(t, -result["p3"], where="pre", label="-adjustment p3", color="#D55E00", alpha=0.7)
    ax2.xaxis.set_major_locator(mdates.DayLocator())
    ax2.xaxis.set_major_formatter(mdates.DateFormatter("%b %d"))
    ax2.set_xlabel(f"date (UTC), {record.times[0].year}")
    ax2.set_ylabel("power (kW)")
    # One legend for both panels, outside the data, below the time axis.
    handles = ax1.get_legend_handles_labels()[0] + ax2.get_legend_handles_labels()[0]
    fig.legend(handles=handles, loc="outside lower center", ncol=4, frameon=False)
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"{result['energy'][-1]:.1f} kWh over {k} intervals")
    print(f"wrote {out}", file=sys.stderr)


if __name__ == "__main__":
    main()

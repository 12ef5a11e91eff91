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
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from awe_mosaik.record import at_gates, fmu_inputs, read_record  # noqa: E402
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
    wind = at_gates(read_record(args.wind), HEIGHTS)[: 7 * 48]
    k = wind.shape[0]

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
    hours = result["time"] / 3600.0

    fig, (ax1, ax2) = plt.subplots(2, 1, figsize=(12, 7), sharex=True, gridspec_kw={"height_ratios": [3, 2]})
    edges_t = np.arange(k + 1) * TAU / 3600.0
    edges_h = np.concatenate([HEIGHTS - 25.0, [HEIGHTS[-1] + 25.0]])
    mesh = ax1.pcolormesh(edges_t, edges_h, wind.T, cmap="viridis", shading="flat")
    fig.colorbar(mesh, ax=ax1, label="wind speed (m/s)")
    ax1.step(hours, result["altitude"], where="pre", color="white", lw=1.5, label="altitude flown")
    ax1.set_ylabel("altitude (m)")
    ax1.legend(loc="upper right")
    ax1.set_title(
        f"AweTurbine FMU, one week: {result['energy'][-1]:.0f} kWh net, {result['moves'][-1]} moves"
    )
    ax2.step(hours, result["net_power"], where="pre", label="net power", color="k")
    ax2.step(hours, result["p1"], where="pre", label="generated p1", color="tab:green", alpha=0.6)
    ax2.step(hours, -result["p3"], where="pre", label="-adjustment p3", color="tab:red", alpha=0.6)
    ax2.set_xlabel("time (h)")
    ax2.set_ylabel("power (kW)")
    ax2.legend(loc="lower left", ncol=3, framealpha=0.9)
    fig.tight_layout()
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}: {result['energy'][-1]:.1f} kWh over {k} intervals")


if __name__ == "__main__":
    main()

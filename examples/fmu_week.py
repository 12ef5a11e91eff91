"""One week of the AweTurbine FMU through fmpy: wind at 18 gates in, the
internal MPC controller (multiple sensors, expected energy) flying the
turbine, altitude and power out. Writes a PNG with the wind field, the
altitude flown over it, and the net power.

    .venv/bin/python examples/fmu_week.py [--fmu target/fmu/AweTurbine.fmu]
        [--wind wind.csv] [--out out/fmu_week.png] [--step 600]

`--wind` takes a CSV with one row per 30-min interval: a time column (s)
followed by the wind speed (m/s) at the 18 gates 150, 200, ..., 1000 m.
Without it a synthetic week is used.
"""

import argparse
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402
from fmpy import simulate_fmu  # noqa: E402

ROOT = Path(__file__).resolve().parent.parent
TAU = 1800.0
HEIGHTS = 150.0 + 50.0 * np.arange(18)
WIND = [f"wind[{i + 1}]" for i in range(18)]


def synthetic_week(seed=1):
    """Sheared, diurnal, randomly drifting wind (336 intervals x 18 gates)."""
    rng = np.random.default_rng(seed)
    k = np.arange(7 * 48)[:, None]
    base = 4.0 + 6.0 * (HEIGHTS[None, :] / 1000.0) ** 0.3
    diurnal = 2.5 * np.sin(2 * np.pi * k / 48.0 + HEIGHTS[None, :] / 400.0)
    walk = np.cumsum(rng.normal(0, 0.5, (len(k), 1)) + rng.normal(0, 0.15, (len(k), 18)), axis=0) * 0.3
    return np.clip(base + diurnal + walk, 0.0, None)


def main():
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--fmu", default=str(ROOT / "target" / "fmu" / "AweTurbine.fmu"))
    ap.add_argument("--wind", help="CSV: time, then 18 gate speeds per row")
    ap.add_argument("--out", default=str(ROOT / "out" / "fmu_week.png"))
    ap.add_argument("--step", type=float, default=600.0, help="communication step (s), a divisor of 1800")
    args = ap.parse_args()

    wind = np.loadtxt(args.wind, delimiter=",", skiprows=1)[: 7 * 48, 1:19] if args.wind else synthetic_week()
    k = wind.shape[0]

    # Inputs are interval averages, one sample per interval start; the FMU
    # declares them discrete, so fmpy holds each value over its interval.
    signals = np.zeros(k, dtype=[("time", float)] + [(n, float) for n in WIND])
    signals["time"] = TAU * np.arange(k)
    for i, n in enumerate(WIND):
        signals[n] = wind[:, i]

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
    ax2.legend(loc="upper right")
    fig.tight_layout()
    out = Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, dpi=110)
    print(f"wrote {out}: {result['energy'][-1]:.1f} kWh over {k} intervals")


if __name__ == "__main__":
    main()

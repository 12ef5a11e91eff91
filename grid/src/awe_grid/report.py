"""What both example scenarios (mosaik, HELICS) show of a run: its figure
(:func:`plot`) and the lines their commands print at its end
(:func:`print_summary`)."""

from __future__ import annotations

from pathlib import Path


def plot(df, path: Path, bus: str, title: str = "") -> None:
    """The figure of a run's results (a DataFrame with the columns both
    scenarios write): turbine net power, altitude, the voltage at ``bus``,
    the feeder's import and household load, over the hours since the start."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    t = df["time_s"] / 3600.0
    fig, ax = plt.subplots(4, 1, figsize=(10, 9), sharex=True)
    ax[0].step(t, df["turbine_net_kw"], where="post", color="tab:blue")
    ax[0].axhline(0, color="0.6", lw=0.6)
    ax[0].set_ylabel("turbine net\npower (kW)")
    ax[1].step(t, df["turbine_altitude_m"], where="post", color="tab:green")
    ax[1].set_ylabel("altitude (m)")
    ax[2].plot(t, df["bus_vm_pu"], color="tab:red")
    ax[2].set_ylabel(f"voltage at\n{bus} (p.u.)")
    ax[3].plot(t, df["feeder_import_mw"] * 1000.0, color="tab:purple", label="import from upstream grid")
    ax[3].plot(t, df["households_mw"] * 1000.0, color="0.5", lw=0.8, ls="--", label="household load")
    ax[3].axhline(0, color="0.6", lw=0.6)
    ax[3].set_ylabel("feeder (kW)")
    ax[3].legend(loc="upper right", fontsize=8)
    ax[3].set_xlabel(f"hours since {df['time_utc'].iloc[0]}")
    if title:
        fig.suptitle(f"AweTurbine on the CIGRE LV feeder: {title}", fontsize=10)
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def print_summary(s: dict, out: Path) -> None:
    """The lines both example scenarios (mosaik, HELICS) end with: energies,
    the bus voltage range and the files written."""
    print(f"turbine energy {s['turbine_energy_kwh']:.3f} kWh, seen by the grid {s['grid_energy_kwh']:.3f} kWh")
    print(f"voltage at {s['bus']}: {s['min_bus_vm_pu']:.4f} .. {s['max_bus_vm_pu']:.4f} p.u.")
    figure = f", {s['figure']}" if s.get("figure") else ""
    print(f"wrote {out / 'results.csv'}, {out / 'summary.json'}{figure}")

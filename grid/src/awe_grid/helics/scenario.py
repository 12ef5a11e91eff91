"""The HELICS example: the AweTurbine FMU on the CIGRE LV feeder as a HELICS
federation (a wind, a turbine and a grid federate around ``helics_broker``).

    awe-helics-scenario                      # two days, results in out/helics/
    python -m awe_grid.helics.scenario --hours 6 --step 1800 --out /tmp/helics

The same world as the mosaik example (:mod:`awe_grid.mosaik.scenario`): the
default record from its first interval, remote sensor, the FMU's internal
expected-energy controller, the turbine as a static generator at ``Bus R14``
of pandapower's CIGRE LV network with the household loads. The turbine and
the grid step every ``--step`` seconds (default 600; it must divide the FMU's
``tau`` = 1800 s), the wind federate once per ``tau``.

Outputs in ``--out``: ``results.csv`` (one row per step, both sides of the
federation; columns described in ``summary.json``), ``summary.json``,
``helics_scenario.png``, and ``logs/`` (each process's log and each
federate's configuration).
"""

from __future__ import annotations

import argparse
import csv
import json
import sys
import time
from datetime import timedelta
from pathlib import Path
from typing import Any

from ..cli import add_input_options, add_run_options, scenario_main
from ..report import plot
from .federation import FederationConfig, FederationError, FederationRun, run_federation

#: Result columns (results.csv) and their meaning.
COLUMNS = {
    "time_s": "simulation time at the start of the step (s)",
    "time_utc": "record time at the start of the step",
    "turbine_net_kw": "turbine federate: the FMU's net_power over the step, as published (kW, positive = generation)",
    "turbine_altitude_m": "turbine federate: the FMU's altitude (m)",
    "turbine_energy_kwh": "turbine federate: the FMU's cumulative net energy at the end of the step (kWh)",
    "grid_net_kw": "grid federate: the turbine's net power as received over HELICS (kW)",
    "grid_sgen_mw": "grid federate: power of the turbine's static generator in the power flow (MW, positive = generation)",
    "bus_vm_pu": "voltage magnitude at the turbine's bus (p.u.)",
    "bus_p_mw": "net power at the turbine's bus from the power flow (MW, load convention: generation is negative)",
    "bus_load_mw": "household load at the turbine's bus (MW)",
    "households_mw": "total household load of the feeder (MW)",
    "feeder_import_mw": "external grid P (MW): import from the upstream grid, positive = import",
}

#: Columns of the volt-watt loop (METHOD.md 14).
VOLT_WATT_COLUMNS = {
    "curtailed_kw": "turbine federate: the FMU's curtailed_power over the step, P_gen - p1 (kW)",
    "export_limit_kw": "grid federate: the cap its volt-watt controller published after the power flow at time_s "
    "(kW; 1e30: none), taken by the turbine from the next step on",
}


#: The columns of the settled volt-watt loop (METHOD.md 14; export_limit_kw is then the cap flown).
SETTLED_COLUMNS = {
    "curtailed_kw": VOLT_WATT_COLUMNS["curtailed_kw"],
    "export_limit_kw": "grid federate: the settled cap the turbine flies the step under (kW; P_rated: none binds): "
    "at an epoch the cap the curve gives at the voltage it produces, between epochs the interval's",
    "settle_iterations": "grid federate: power flows run at time_s (the settled cap's trials at an epoch, 1 between)",
    "settle_residual_kw": "grid federate: the curve's cap at the committed voltage minus the cap flown (kW)",
}


def settled(config: Any) -> bool:
    """Whether a run closes the volt-watt loop settled (:data:`SETTLED_COLUMNS`)."""
    return config.volt_watt != "off" and config.volt_watt_timing == "settled"


def columns_of(config: Any) -> dict[str, str]:
    """The result columns of a run and their meaning."""
    if settled(config):
        return {**COLUMNS, **SETTLED_COLUMNS}
    return {**COLUMNS, **VOLT_WATT_COLUMNS} if extended(config) else COLUMNS


def _read(path: Path) -> list[dict[str, str]]:
    with path.open(newline="") as f:
        return list(csv.DictReader(f))


def extended(config: Any) -> bool:
    """Whether a run is one of METHOD.md 14's (volt-watt or the weak feeder),
    whose results have the loop's columns (:data:`VOLT_WATT_COLUMNS`)."""
    return config.volt_watt != "off" or config.feeder != "cigre_lv"


def merge(run: FederationRun) -> list[dict[str, Any]]:
    """Joins the turbine's and the grid's CSVs step by step (floats exact).

    Raises RuntimeError when the two sides do not have the same steps."""
    turbine, grid = _read(run.turbine_csv), _read(run.grid_csv)
    n = run.plan.steps
    if len(turbine) != n or len(grid) != n:
        raise RuntimeError(f"expected {n} steps from each federate, got turbine {len(turbine)}, grid {len(grid)}")
    t0 = run.plan.record.times[run.plan.config.record_start]
    rows = []
    for tr, gr in zip(turbine, grid):
        if float(tr["time_s"]) != float(gr["time_s"]):
            raise RuntimeError(f"the federates' steps differ: turbine t = {tr['time_s']} s, grid t = {gr['time_s']} s")
        t = float(tr["time_s"])
        rows.append({
            "time_s": t,
            "time_utc": (t0 + timedelta(seconds=t)).isoformat(),
            "turbine_net_kw": float(tr["net_power_kw"]),
            "turbine_altitude_m": float(tr["altitude_m"]),
            "turbine_energy_kwh": float(tr["energy_kwh"]),
            "grid_net_kw": float(gr["net_power_kw"]),
            "grid_sgen_mw": float(gr["sgen_p_mw"]),
            "bus_vm_pu": float(gr["bus_vm_pu"]),
            "bus_p_mw": float(gr["bus_p_mw"]),
            "bus_load_mw": float(gr["bus_load_mw"]),
            "households_mw": float(gr["households_mw"]),
            "feeder_import_mw": float(gr["feeder_import_mw"]),
        })  # fmt: skip
        if extended(run.plan.config):
            rows[-1].update(curtailed_kw=float(tr["curtailed_kw"]), export_limit_kw=float(gr["export_limit_kw"]))
        if settled(run.plan.config):
            rows[-1].update(
                settle_iterations=int(gr["settle_iterations"]), settle_residual_kw=float(gr["settle_residual_kw"])
            )
    return rows


def run_scenario(config: FederationConfig, figure: bool = True) -> dict[str, Any]:
    """Runs the federation; writes results.csv, summary.json and the figure.

    Returns the summary. Raises :class:`~awe_grid.errors.ConfigError` before anything starts on
    a bad configuration, :class:`~awe_grid.helics.federation.FederationError` when
    the federation fails (no process left running)."""
    import helics

    wall0 = time.perf_counter()
    run = run_federation(config)
    rows = merge(run)
    out = Path(config.out)
    with (out / "results.csv").open("w", newline="") as f:
        columns = columns_of(config)
        w = csv.DictWriter(f, fieldnames=list(columns))
        w.writeheader()
        for r in rows:
            w.writerow({k: repr(v) if isinstance(v, float) else v for k, v in r.items()})
    run.turbine_csv.unlink()
    run.grid_csv.unlink()
    step = float(config.step_s)
    plan = run.plan
    summary: dict[str, Any] = {
        "framework": f"HELICS {helics.helicsGetVersion()} (core type {config.core_type})",
        "controller_note": "FMU internal controller (remote sensor, expected energy)",
        "record": str(plan.record.path),
        "start_utc": plan.record.times[config.record_start].isoformat(),
        "hours": config.hours,
        "step_s": step,
        "tau_s": plan.tau,
        "steps": plan.steps,
        "bus": plan.bus_name,
        "turbine_energy_kwh": rows[-1]["turbine_energy_kwh"],
        "grid_energy_kwh": sum(r["grid_net_kw"] for r in rows) * step / 3600.0,
        "min_bus_vm_pu": min(r["bus_vm_pu"] for r in rows),
        "max_bus_vm_pu": max(r["bus_vm_pu"] for r in rows),
        "federation_wall_s": run.wall_s,
        "columns": columns,
    }
    if extended(config):
        summary.update(feeder=config.feeder, volt_watt=config.volt_watt)
    if config.volt_watt != "off":
        summary["volt_watt_timing"] = config.volt_watt_timing
    if figure:
        import pandas as pd

        plot(pd.DataFrame(rows), out / "helics_scenario.png", bus=plan.bus_name, title=f"HELICS federation, {step:g} s steps")
        summary["figure"] = str(out / "helics_scenario.png")
    summary["wall_s"] = time.perf_counter() - wall0
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    return summary


def main(argv: list[str] | None = None) -> int:
    """``awe-helics-scenario`` (= ``python -m awe_grid.helics.scenario``)."""
    ap = argparse.ArgumentParser(prog="awe-helics-scenario", description=__doc__.split("\n\n")[0])
    add_run_options(ap, "out/helics", float, 600.0, "time step (s) of the turbine and the grid")
    add_input_options(ap)
    ap.add_argument("--port", type=int, default=None, help="broker port [a free one]")
    ap.add_argument("--timeout", type=float, default=600.0, help="wall-clock limit of the run (s) [600]")
    ap.add_argument("--no-figure", action="store_true")
    a = ap.parse_args(argv)
    config = FederationConfig(
        out=Path(a.out), hours=a.hours, step_s=a.step, bus=a.bus,
        record=Path(a.record) if a.record else None, fmu=Path(a.fmu) if a.fmu else None,
        broker_port=a.port, timeout_s=a.timeout,
    )  # fmt: skip
    return scenario_main(
        lambda: run_scenario(config, figure=not a.no_figure),
        lambda s: f"{s['framework']}: {s['steps']} steps of {s['step_s']:g} s, wall time {s['wall_s']:.1f} s",
        a.out,
        failures=(FederationError,),
    )


if __name__ == "__main__":
    sys.exit(main())

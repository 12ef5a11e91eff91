"""Example scenario: the AweTurbine FMU on a CIGRE low-voltage feeder.

    python -m awe_grid.mosaik.scenario            # two days, results in out/grid/
    python -m awe_grid.mosaik.scenario --hours 6 --out /tmp/grid

The world: the AweTurbine FMU (:class:`awe_grid.mosaik.AweSim`) driven by the wind
record (default ``planner/data/default_record.csv``, from its first interval),
remote sensor, expected-energy objective; pandapower's CIGRE LV network
(``pandapower.networks.create_cigre_network_lv``) through mosaik-pandapower-2;
the turbine as a static generator at a named bus (default ``Bus R14``, on the
residential feeder, which has no load of its own); household loads at the
residential load buses from the daily profile of :mod:`awe_grid.households`
(each CIGRE residential load's ``p_mw``/``q_mvar`` taken as its peak). The
industrial and commercial subnetworks' loads are switched off, so the external
grid's ``P[MW]`` is the residential feeder's import from the upstream grid
(plus the transformer's losses). All simulators step every ``--step`` seconds
(default 300; it must divide the FMU's planning interval of 1800 s).

Controller (``--controller``): ``expected_energy`` is the FMU's internal
controller (the default); ``trajectory`` flies the altitudes of ``awe run
--sensor remote --objective expected-energy --trajectory`` through the FMU's
external controller (for FMU builds without the internal controller);
``auto`` uses the internal one when the FMU has it, else the trajectory. The
summary says which ran.

Outputs in ``--out``: ``results.csv`` (one row per step), ``summary.json``,
``grid_scenario.png`` (turbine power, altitude, bus voltage at the turbine,
feeder import).
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
import tempfile
import warnings
from datetime import timedelta
from pathlib import Path
from typing import Any

from ..cli import add_input_options, add_run_options, scenario_main
from ..errors import ConfigError
from ..fmu import FmuDescription, TurbineInstance
from ..network import DEFAULT_BUS, feeder_of
from ..paths import default_awe_bin, default_fmu_path, default_record_path
from ..record import read_record
from ..report import plot
from ..settings import check_hours, check_out_dir, check_step
from ..turbine import tau_of
from ..voltwatt import (
    IEEE1547_POINTS,
    MAX_SETTLE_ITERATIONS,
    NO_CAP_KW,
    VOLT_WATT_TIMINGS,
    VoltWatt,
    VoltWattCurve,
    rated_power_kw,
)

SIM_CONFIG = {
    "AWE": {"python": "awe_grid.mosaik.simulator:AweSim"},
    "Grid": {"python": "mosaik_components.pandapower:Simulator"},
    "Households": {"python": "awe_grid.mosaik.households:HouseholdSim"},
    "Monitor": {"python": "awe_grid.mosaik.monitor:MonitorSim"},
    "VoltWatt": {"python": "awe_grid.mosaik.voltwatt:VoltWattSim"},
}

#: Result columns (results.csv) and their meaning.
COLUMNS = {
    "time_s": "simulation time at the start of the step (s)",
    "time_utc": "record time at the start of the step",
    "turbine_p_mw": "turbine net power sent to the grid over the step, sgen convention: MW, positive = generation",
    "turbine_net_kw": "the FMU's net_power output over the step (kW)",
    "turbine_altitude_m": "the FMU's altitude output (m)",
    "turbine_energy_kwh": "the FMU's cumulative net energy at the end of the step (kWh)",
    "bus_vm_pu": "voltage magnitude at the turbine's bus (p.u.)",
    "bus_p_mw": "net load at the turbine's bus from the power flow (MW, load convention: generation is negative)",
    "bus_load_mw": "household load connected at the turbine's bus (MW)",
    "grid_sgen_mw": "generation the grid sees at the turbine's bus: bus_load_mw - bus_p_mw (MW)",
    "households_mw": "total household load of the feeder (MW)",
    "feeder_import_mw": "external grid P (MW): import from the upstream grid, positive = import",
}

#: Columns added under volt-watt (and on the weak feeder).
VOLT_WATT_COLUMNS = {
    "curtailed_kw": "the FMU's curtailed_power over the step: P_gen - p1 (kW)",
    "export_limit_kw": "the cap the volt-watt controller sent after the power flow at time_s (kW; 1e30: none); "
    "the turbine takes it from the next step on and the FMU samples it at its next planning epoch",
}

#: The columns of the settled volt-watt loop (they replace export_limit_kw's meaning).
SETTLED_COLUMNS = {
    "curtailed_kw": VOLT_WATT_COLUMNS["curtailed_kw"],
    "export_limit_kw": "the settled cap the turbine flies the step under (kW; P_rated: none binds): at an epoch "
    "the cap the curve gives at the voltage it produces, between epochs the interval's (the FMU holds it)",
    "settle_iterations": "power flows run at time_s: the settled cap's trials at an epoch, 1 between epochs",
    "settle_residual_kw": "the curve's cap at the committed voltage minus the cap flown (kW); within "
    "SETTLE_TOL_KW at an epoch unless the curve jumps across the cap there",
}

#: How the volt-watt loop may run: off, or on with the cap-aware or the cap-blind planner.
VOLT_WATT_MODES = ("off", "aware", "blind")


def internal_controller_available(fmu: str | Path | None = None) -> bool:
    """Whether the FMU accepts ``controller = expected_energy`` (its internal planner)."""
    desc = FmuDescription(fmu)
    try:
        inst = TurbineInstance(desc, "probe", desc.resolve({"controller": "expected_energy", "sensor": "remote"}))
    except ConfigError:
        return False
    inst.free()
    return True


def awe_run_trajectory(out_csv: Path, record: Path | None = None, awe_bin: Path | None = None) -> Path:
    """Runs ``awe run --sensor remote --objective expected-energy --trajectory out_csv``."""
    awe_bin = Path(awe_bin) if awe_bin else default_awe_bin()
    if not awe_bin.is_file():
        raise ConfigError(
            f"awe binary not found at {awe_bin}: build it with `cargo build --release -p awe-cli` or set AWE_BIN"
        )
    cmd = [str(awe_bin), "run", "--sensor", "remote", "--objective", "expected-energy", "--trajectory", str(out_csv)]
    if record is not None:
        cmd += ["--record", str(record)]
    res = subprocess.run(cmd, capture_output=True, text=True)
    if res.returncode != 0:
        raise RuntimeError(f"{' '.join(cmd)} failed ({res.returncode}): {res.stderr.strip()}")
    return out_csv


def run_scenario(
    out: str | Path = "out/grid",
    hours: float = 48.0,
    step: int = 300,
    bus: str = DEFAULT_BUS,
    controller: str = "expected_energy",
    record: str | Path | None = None,
    fmu: str | Path | None = None,
    awe_bin: str | Path | None = None,
    figure: bool = True,
    turbine_params: dict[str, Any] | None = None,
    feeder: str = "cigre_lv",
    volt_watt: str = "off",
    volt_watt_points: tuple = IEEE1547_POINTS,
    record_start: int = 0,
    volt_watt_timing: str = "settled",
) -> dict[str, Any]:
    """Builds and runs the world; returns the summary (also written to summary.json).

    ``feeder`` is ``cigre_lv`` or ``weak`` (:func:`awe_grid.network.weak_feeder`);
    ``volt_watt`` one of :data:`VOLT_WATT_MODES`: with ``aware`` or ``blind`` a
    volt-watt controller (:mod:`awe_grid.mosaik.voltwatt`, curve
    ``volt_watt_points``) reads the turbine bus's voltage and sends the FMU's
    ``export_limit``, and the FMU plans cap-aware or cap-blind (its
    ``cap_blind`` parameter). ``volt_watt_timing`` is one of
    :data:`awe_grid.voltwatt.VOLT_WATT_TIMINGS`: ``settled`` (the default)
    runs turbine, grid and controller in a same-time loop to the settled cap
    at each epoch, ``next`` closes the loop one step later (METHOD.md 14 as
    written). ``record_start`` is the record interval the run starts at
    (the example starts at the first)."""
    import mosaik
    import pandas as pd

    # Every setting is checked before anything starts (or is written).
    out = check_out_dir("--out", out)
    if volt_watt not in VOLT_WATT_MODES:
        raise ConfigError(f"--volt-watt {volt_watt!r}: use one of {', '.join(VOLT_WATT_MODES)}")
    if volt_watt_timing not in VOLT_WATT_TIMINGS:
        raise ConfigError(f"volt_watt_timing {volt_watt_timing!r}: use one of {', '.join(VOLT_WATT_TIMINGS)}")
    curve = VoltWattCurve(tuple(volt_watt_points))
    if controller not in ("auto", "expected_energy", "trajectory"):
        raise ConfigError(f"--controller {controller!r}: use auto, expected_energy or trajectory")
    record = Path(record) if record is not None else default_record_path()
    rec = read_record(record)  # fails early on a missing or bad record
    fmu = Path(fmu) if fmu is not None else default_fmu_path()
    desc = FmuDescription(fmu)  # fails early on a missing FMU
    resolved = desc.resolve(turbine_params or {})  # unknown names and bad values, with the list of valid ones
    tau = tau_of(desc, resolved)
    check_step(step, tau, f"mosaik step of {step:g} s" if isinstance(step, (int, float)) else f"mosaik step {step!r}")
    # The record must hold every interval the run reaches (mosaik would find out only at its end).
    if isinstance(record_start, bool) or not isinstance(record_start, int) or record_start < 0:
        raise ConfigError(f"record_start = {record_start!r}: a non-negative integer (record interval) is required")
    steps, _ = check_hours("--hours", hours, float(step), tau, len(rec), record, record_start)
    t0 = rec.times[record_start]
    until = int(steps * step)
    feeder_kind = feeder
    feeder = feeder_of(feeder_kind, bus)  # unknown bus: the error lists the bus names
    controlled = volt_watt != "off"
    settled = controlled and volt_watt_timing == "settled"
    out.mkdir(parents=True, exist_ok=True)
    if controller == "auto":
        controller = "expected_energy" if internal_controller_available(fmu) else "trajectory"
    params: dict[str, Any] = {"record": str(record), "sensor": "remote", **(turbine_params or {})}
    if record_start:
        params["record_start"] = record_start
    if controller == "trajectory":
        if record_start:
            raise ConfigError("--controller trajectory flies `awe run` from the record's start: record_start must be 0")
        traj = awe_run_trajectory(out / "awe_run_trajectory.csv", record, Path(awe_bin) if awe_bin else None)
        params.update(controller="external", setpoints=str(traj))
    elif controller == "expected_energy":
        params.update(controller="expected_energy")
    if controlled:
        if controller != "expected_energy":
            raise ConfigError("volt-watt needs the FMU's internal controller (--controller expected_energy)")
        params["cap_blind"] = volt_watt == "blind"
        vw = VoltWatt(rated_power_kw(desc.start_value, resolved), curve)

    net = feeder.net
    house_specs = [(h.bus, h.p_peak_mw, h.q_peak_mvar) for h in feeder.houses]

    world = mosaik.World(
        SIM_CONFIG, time_resolution=1.0, skip_greetings=True, max_loop_iterations=MAX_SETTLE_ITERATIONS + 2
    )
    try:
        if settled:
            # the same-time loop turbine -> grid -> controller -> turbine: one group, its
            # back edge weak; the grid event-based, solving whenever a new power arrives
            with world.group():
                awe = world.start("AWE", step_size=step, fmu=str(fmu), settled=True)
                turbine = awe.Turbine(**params)
                grid_sim = world.start("Grid", step_size=None)
                grid = grid_sim.Grid(net=net)
                vw_ent = world.start("VoltWatt", settled=True, tau_s=tau).VoltWatt(
                    p_rated_kw=vw.p_rated_kw, points=curve.points
                )
        else:
            awe = world.start("AWE", step_size=step, fmu=str(fmu))
            turbine = awe.Turbine(**params)
            grid_sim = world.start("Grid", step_size=step)
            grid = grid_sim.Grid(net=net)
        children = {e.eid: e for e in grid.children}
        bus_ent = children[f"Bus-{feeder.bus}"]
        ext_grid = next(e for e in grid.children if e.type == "ExternalGrid")
        hh_sim = world.start("Households", step_size=step)
        monitor = world.start("Monitor", step_size=step).Monitor(path=str(out / "raw.csv"))

        world.connect(turbine, bus_ent, "P_gen[MW]", "Q_gen[MVar]")
        world.connect(turbine, monitor, "P_gen[MW]", "net_power", "altitude", "energy", "curtailed_power")
        if settled:
            world.connect(bus_ent, vw_ent, "Vm[pu]")
            world.connect(vw_ent, turbine, "export_limit", weak=True)
        with warnings.catch_warnings():
            # mosaik advises against event outputs (the event-based grid's and controller's)
            # into the time-based monitor's inputs: the monitor steps once a time, after the
            # loop at that time, and records the committed values (tested), which is the point
            warnings.filterwarnings("ignore", message="A connection between the non-persistent attribute")
            if settled:
                world.connect(vw_ent, monitor, "cap", "iterations", "residual_kw")
            world.connect(bus_ent, monitor, "Vm[pu]", "P[MW]")
            world.connect(ext_grid, monitor, "P[MW]")
        if controlled and not settled:
            vw_ent = world.start("VoltWatt", step_size=step).VoltWatt(p_rated_kw=vw.p_rated_kw, points=curve.points)
            world.connect(bus_ent, vw_ent, "Vm[pu]")
            # The loop closes one step later: the cap of the power flow at t reaches the turbine at t + step.
            world.connect(vw_ent, turbine, "export_limit", time_shifted=True, initial_data={"export_limit": NO_CAP_KW})
            world.connect(vw_ent, monitor, "export_limit")
        houses = []
        for b, p, q in house_specs:
            h = hh_sim.Household(p_peak_mw=p, q_peak_mvar=q, start_hour=t0.hour + t0.minute / 60)
            world.connect(h, children[f"Bus-{b}"], "P_load[MW]", "Q_load[MVar]")
            world.connect(h, monitor, "P_load[MW]")
            houses.append((b, h))
        world.run(until=until, print_progress=False)
    finally:
        try:
            world.shutdown()
        except Exception:
            pass

    raw = pd.read_csv(out / "raw.csv")
    t_full = turbine.full_id
    df = pd.DataFrame({"time_s": raw["time_s"]})
    df["time_utc"] = [(t0 + timedelta(seconds=float(s))).isoformat() for s in raw["time_s"]]
    df["turbine_p_mw"] = raw[f"{t_full}.P_gen[MW]"]
    df["turbine_net_kw"] = raw[f"{t_full}.net_power"]
    df["turbine_altitude_m"] = raw[f"{t_full}.altitude"]
    df["turbine_energy_kwh"] = raw[f"{t_full}.energy"]
    df["bus_vm_pu"] = raw[f"{bus_ent.full_id}.Vm[pu]"]
    df["bus_p_mw"] = raw[f"{bus_ent.full_id}.P[MW]"]
    at_bus = [h for b, h in houses if b == feeder.bus]
    df["bus_load_mw"] = sum((raw[f"{h.full_id}.P_load[MW]"] for h in at_bus), 0.0 * raw["time_s"])
    df["grid_sgen_mw"] = df["bus_load_mw"] - df["bus_p_mw"]
    df["households_mw"] = sum((raw[f"{h.full_id}.P_load[MW]"] for _, h in houses), 0.0 * raw["time_s"])
    df["feeder_import_mw"] = raw[f"{ext_grid.full_id}.P[MW]"]
    # Only the runs of METHOD.md 14 (volt-watt or the weak feeder) have the
    # loop's columns: the example's outputs stay as they were.
    extended = controlled or feeder_kind != "cigre_lv"
    if extended:
        df["curtailed_kw"] = raw[f"{t_full}.curtailed_power"]
        if settled:
            df["export_limit_kw"] = raw[f"{vw_ent.full_id}.cap"]
            df["settle_iterations"] = raw[f"{vw_ent.full_id}.iterations"].astype(int)
            df["settle_residual_kw"] = raw[f"{vw_ent.full_id}.residual_kw"]
        else:
            df["export_limit_kw"] = raw[f"{vw_ent.full_id}.export_limit"] if controlled else NO_CAP_KW
    df.to_csv(out / "results.csv", index=False)
    (out / "raw.csv").unlink()

    summary = {
        "controller": controller,
        "controller_note": (
            "FMU internal controller (remote sensor, expected energy)"
            if controller == "expected_energy"
            else "FMU external controller flying the altitudes of `awe run --sensor remote --objective expected-energy`"
        ),
        "record": str(record),
        "start_utc": t0.isoformat(),
        "hours": hours,
        "step_s": step,
        "bus": feeder.bus_name,
        "turbine_energy_kwh": float(df["turbine_energy_kwh"].iloc[-1]),
        "grid_energy_kwh": float((df["grid_sgen_mw"] * step / 3600.0 * 1000.0).sum()),
        "min_bus_vm_pu": float(df["bus_vm_pu"].min()),
        "max_bus_vm_pu": float(df["bus_vm_pu"].max()),
        "columns": {**COLUMNS, **(SETTLED_COLUMNS if settled else VOLT_WATT_COLUMNS)} if extended else COLUMNS,
    }
    if extended:
        summary.update(feeder=feeder_kind, volt_watt=volt_watt)
    if controlled:
        summary["volt_watt_timing"] = volt_watt_timing
        summary["volt_watt_points"] = [list(p) for p in curve.points]
        summary["p_rated_kw"] = vw.p_rated_kw
    (out / "summary.json").write_text(json.dumps(summary, indent=2) + "\n")
    if figure:
        plot(df, out / "grid_scenario.png", bus=feeder.bus_name, title=summary["controller_note"])
        summary["figure"] = str(out / "grid_scenario.png")
    return summary


def main(argv: list[str] | None = None) -> int:
    ap = argparse.ArgumentParser(prog="python -m awe_grid.mosaik.scenario", description=__doc__.split("\n\n")[0])
    add_run_options(ap, "out/grid", int, 300, "mosaik step (s) of every simulator")
    ap.add_argument(
        "--controller", default="expected_energy", choices=["expected_energy", "trajectory", "auto"],
        help="the FMU's internal controller [expected_energy], the altitudes of `awe run` (trajectory), "
        "or auto: internal if the FMU has it",
    )
    add_input_options(ap)
    ap.add_argument("--awe", default=None, help="awe binary, for --controller trajectory [$AWE_BIN or target/release/awe]")
    ap.add_argument("--no-figure", action="store_true")
    a = ap.parse_args(argv)
    return scenario_main(
        lambda: run_scenario(
            out=a.out, hours=a.hours, step=a.step, bus=a.bus, controller=a.controller,
            record=a.record, fmu=a.fmu, awe_bin=a.awe, figure=not a.no_figure,
        ),
        lambda s: f"controller: {s['controller_note']}",
        a.out,
    )  # fmt: skip


if __name__ == "__main__":
    sys.exit(main())

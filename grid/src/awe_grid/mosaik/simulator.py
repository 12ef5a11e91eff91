"""mosaik API v3 simulator for the AweTurbine FMU, over fmpy.

One entity per turbine (model ``Turbine``), each its own FMU instance. Start
it in a mosaik world with::

    SIM_CONFIG = {"AWE": {"python": "awe_grid.mosaik:AweSim"}}
    awe = world.start("AWE", step_size=300)            # fmu=... optional
    turbine = awe.Turbine(record="planner/data/default_record.csv",
                          sensor="remote", controller="expected_energy")

Simulator parameters (``world.start``): ``fmu`` (path of AweTurbine.fmu,
default ``$AWE_FMU`` or ``target/fmu/AweTurbine.fmu`` under the repository
root), ``step_size`` (the mosaik step in mosaik time units, default 300;
with mosaik's default ``time_resolution`` of 1.0 these are seconds) and
``settled`` (default False): the settled volt-watt loop, in which the
simulator is hybrid, ``export_limit`` triggers it, and an ``export_limit``
that arrives at the time of its last step (a same-time loop, through a
weak connection) flies that step's interval again under that cap
(:class:`awe_grid.turbine.SettlingTurbine`).

Entity parameters (``Turbine(...)``): every FMU parameter by its model
description name (``h_min``, ``tau``, ``sensor``, ``controller``, ``motion``,
..., per-gate arrays as a list, enumerations by item name), plus

- ``record``: wind record (wide CSV) whose row ``record_start + k`` feeds the
  wind inputs during interval ``k``; its gate heights become the FMU's
  ``gate_height`` and its interval must equal ``tau``. Without a record the
  wind must come from another simulator through the ``wind`` input.
- ``record_start``: first record interval used (default 0).
  With a record and no ``sigma_hh``/``sigma_ht``/``sigma_tt`` given, the
  forecast's Sigma is estimated from the whole record over its operating
  gates, as ``awe run`` does for the record it is given.
- ``setpoints``: an ``awe run --trajectory`` CSV whose ``altitude_m`` of row
  ``k`` is the ``altitude_setpoint`` of interval ``k`` (external controller
  only; otherwise connect ``altitude_setpoint`` from another simulator).

Every error in these (unknown name, value out of bounds, missing record, a
step that does not divide ``tau``, the FMU refusing its configuration) is
raised from ``world.start`` or the entity's creation, before the simulation
starts.

Attributes. Inputs: ``wind`` (list of 18 speeds in m/s, one per gate) or
``wind[1]`` .. ``wind[18]``, ``altitude_setpoint`` (m), and ``export_limit``
(kW, the cap on the generated power the FMU samples at its next planning
epoch, METHOD.md 14; a volt-watt controller, :mod:`awe_grid.mosaik.voltwatt`,
sends it). Outputs, each the
value over the mosaik step that *starts* at the current time (the FMU's
outputs after its step ``[t, t + step]``):

- ``P_gen[MW]``: net power in MW, generator sign convention (positive = fed
  into the grid, negative when holding the aerostat costs more than it
  generates); connect it to a mosaik-pandapower-2 ``Bus``'s ``P_gen[MW]``
  (a static generator, pandapower's ``sgen.p_mw``). ``Q_gen[MVar]`` is 0
  (unity power factor).
- the FMU's scalar outputs by their names, in the FMU's units:
  ``net_power``, ``p1``, ``p2``, ``p3``, ``curtailed_power`` (kW), ``energy`` (kWh, cumulative since
  the start), ``altitude``, ``planned_altitude`` (m), ``hub_wind`` (m/s),
  ``move`` (km), ``interval``, ``moves``.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import mosaik_api_v3

from ..errors import ConfigError
from ..fmu import GATES, FmuDescription, TurbineInstance
from ..record import Record, read_record, read_trajectory_altitudes
from ..settings import check_step
from ..turbine import SettlingTurbine, tau_of, turbine_scalars

#: Entity parameters of the adapter itself (the FMU's parameters come on top).
ADAPTER_PARAMS = ["record", "record_start", "setpoints"]
#: Simulator parameters accepted by ``world.start`` besides ``time_resolution``.
SIM_PARAMS = ["fmu", "step_size", "settled"]
#: Grid-side outputs.
GRID_ATTRS = ["P_gen[MW]", "Q_gen[MVar]"]
WIND_ATTRS = ["wind"] + [f"wind[{j + 1}]" for j in range(GATES)]

META: dict[str, Any] = {
    "api_version": "3.0",
    "type": "time-based",
    "models": {
        "Turbine": {
            "public": True,
            "params": ADAPTER_PARAMS,  # completed from the FMU in init()
            "attrs": GRID_ATTRS + WIND_ATTRS + ["altitude_setpoint", "export_limit"],
        }
    },
}


class _Entity:
    def __init__(self, eid: str, inst: Any, tau: float, record: Record | None, record_start: int, setpoints):
        self.eid = eid
        # a TurbineInstance, or in the settled volt-watt loop a SettlingTurbine
        self.inst = inst
        self.tau = tau
        self.record = record
        self.record_start = record_start
        self.setpoints = setpoints
        self.out: dict[str, float] = {}


class AweSim(mosaik_api_v3.Simulator):
    """The mosaik simulator; see the module documentation."""

    def __init__(self) -> None:
        super().__init__({**META, "models": {k: dict(v) for k, v in META["models"].items()}})
        self.desc: FmuDescription | None = None
        self.entities: dict[str, _Entity] = {}
        self.step_size = 300
        self.step_s = 300.0
        self.time_resolution = 1.0
        self.settled = False
        self._last_time: int | None = None
        self._records: dict[Path, Record] = {}

    # ----- set-up -----

    def init(self, sid: str, time_resolution: float = 1.0, **sim_params: Any):
        unknown = sorted(set(sim_params) - set(SIM_PARAMS))
        if unknown:
            raise ConfigError(
                f"unknown AweSim simulator parameter(s) {', '.join(unknown)}; accepted: "
                + ", ".join(SIM_PARAMS + ["time_resolution"])
                + " (turbine parameters go to the Turbine entities)"
            )
        step_size = sim_params.get("step_size", 300)
        if isinstance(step_size, bool) or not isinstance(step_size, int) or step_size <= 0:
            raise ConfigError(f"step_size = {step_size!r}: a positive integer (mosaik time units) is required")
        if not (isinstance(time_resolution, (int, float)) and time_resolution > 0):
            raise ConfigError(f"time_resolution = {time_resolution!r} must be > 0")
        self.sid = sid
        self.step_size = step_size
        self.time_resolution = float(time_resolution)
        self.step_s = step_size * self.time_resolution
        self.desc = FmuDescription(sim_params.get("fmu"))
        self.settled = sim_params.get("settled", False)
        if not isinstance(self.settled, bool):
            raise ConfigError(f"settled = {self.settled!r}: True or False is required")
        turbine = self.meta["models"]["Turbine"]
        if self.settled:
            self.meta["type"] = "hybrid"
            turbine["trigger"] = ["export_limit"]
        fmu_params = self.desc.parameter_names() + [n for n in self.desc.parameters if "[" in n]
        turbine["params"] = ADAPTER_PARAMS + fmu_params
        scalar_outputs = [n for n in self.desc.outputs if "[" not in n]
        turbine["attrs"] = GRID_ATTRS + WIND_ATTRS + ["altitude_setpoint", "export_limit"] + scalar_outputs
        return self.meta

    def _record(self, path: Any) -> Record:
        p = Path(path)
        if p not in self._records:
            self._records[p] = read_record(p)
        return self._records[p]

    def create(self, num: int, model: str, **params: Any):
        if model != "Turbine":
            raise ConfigError(f"AweSim has no model '{model}' (only 'Turbine')")
        assert self.desc is not None
        adapter = {k: params.pop(k) for k in ADAPTER_PARAMS if k in params}
        unknown = [k for k in params if k not in self.desc.vars and k not in self.desc.parameter_names()]
        if unknown:
            raise ConfigError(
                f"unknown Turbine parameter(s) {', '.join(unknown)}; accepted: "
                + ", ".join(ADAPTER_PARAMS + self.desc.parameter_names())
            )
        record = self._record(adapter["record"]) if adapter.get("record") is not None else None
        scalars = turbine_scalars(self.desc, params, record)
        tau = tau_of(self.desc, scalars)
        check_step(
            self.step_s,
            tau,
            f"mosaik step of {self.step_s:g} s (step_size {self.step_size} x time_resolution {self.time_resolution:g} s)",
        )
        record_start = adapter.get("record_start", 0)
        if isinstance(record_start, bool) or not isinstance(record_start, int) or record_start < 0:
            raise ConfigError(f"record_start = {record_start!r}: a non-negative integer (record interval) is required")
        if record is not None:
            if not math.isclose(record.interval_s, tau):
                raise ConfigError(
                    f"wind record {record.path} has {record.interval_s:g} s intervals but tau = {tau:g} s; "
                    "they must be equal (resample the record first)"
                )
            if record_start >= len(record):
                raise ConfigError(f"record_start = {record_start} is past the record's {len(record)} intervals")
        setpoints = None
        controller = int(scalars.get("controller", self.desc.start_value("controller")))
        external = controller == self.desc.vars["controller"].items["external"]
        if adapter.get("setpoints") is not None:
            if not external:
                raise ConfigError("'setpoints' drives the external controller: set controller='external' to use it")
            setpoints = read_trajectory_altitudes(adapter["setpoints"])
            scalars.setdefault("h_start", float(setpoints[0]))
        if self.settled and external:
            raise ConfigError("the settled volt-watt loop needs the FMU's internal controller, not controller='external'")
        created = []
        for _ in range(num):
            eid = f"Turbine-{len(self.entities)}"
            name = f"{self.sid}.{eid}"
            if self.settled:
                make = lambda cap, name=name: TurbineInstance(self.desc, name, scalars, 0.0, cap)  # noqa: E731
                inst: Any = SettlingTurbine(make, tau, self.step_s)
            else:
                inst = TurbineInstance(self.desc, name, scalars, start_time=0.0)
            self.entities[eid] = _Entity(eid, inst, tau, record, record_start, setpoints)
            created.append({"eid": eid, "type": model})
        return created

    # ----- simulation -----

    def step(self, time: int, inputs: dict, max_advance: int):
        if self.settled and time == self._last_time:
            # a same-time loop: fly the step again under the cap that came back
            for eid, ent in self.entities.items():
                if "export_limit" in inputs.get(eid, {}):
                    ent.out = ent.inst.retry(float(_single(eid, "export_limit", inputs[eid]["export_limit"])))
            return None
        self._last_time = time
        t_s = time * self.time_resolution
        for eid, ent in self.entities.items():
            data = inputs.get(eid, {})
            k = int(math.floor(t_s / ent.tau + 1e-9))
            wind = _wind_input(eid, data)
            if wind is None and ent.record is not None:
                row = ent.record_start + k
                if row >= len(ent.record):
                    raise RuntimeError(
                        f"{eid}: the wind record {ent.record.path} ends after {len(ent.record)} intervals "
                        f"(record_start {ent.record_start}); the simulation asks for interval {row} at t = {t_s:g} s"
                    )
                wind = ent.record.speeds[row]
            if wind is None:
                raise RuntimeError(
                    f"{eid}: no wind at t = {t_s:g} s: give the entity a 'record' or connect its 'wind' input"
                )
            if self.settled:
                ent.out = ent.inst.step([float(x) for x in wind])
                continue
            ent.inst.set_wind(wind)
            if "altitude_setpoint" in data:
                ent.inst.set_setpoint(_single(eid, "altitude_setpoint", data["altitude_setpoint"]))
            elif ent.setpoints is not None:
                if k >= len(ent.setpoints):
                    raise RuntimeError(f"{eid}: the setpoints trajectory ends after {len(ent.setpoints)} intervals")
                ent.inst.set_setpoint(float(ent.setpoints[k]))
            if "export_limit" in data:
                ent.inst.set_export_limit(_single(eid, "export_limit", data["export_limit"]))
            ent.inst.do_step(self.step_s)
            ent.out = ent.inst.outputs()
        return time + self.step_size

    def get_data(self, outputs: dict) -> dict:
        data: dict = {}
        for eid, attrs in outputs.items():
            ent = self.entities[eid]
            d = {}
            for attr in attrs:
                if attr == "P_gen[MW]":
                    d[attr] = ent.out["net_power"] / 1000.0
                elif attr == "Q_gen[MVar]":
                    d[attr] = 0.0
                elif attr in ent.out:
                    d[attr] = ent.out[attr]
                else:
                    raise ValueError(f"{eid}: '{attr}' is not an output of the Turbine model")
            data[eid] = d
        return data

    def finalize(self) -> None:
        for ent in self.entities.values():
            ent.inst.free()
        self.entities.clear()
        if self.desc is not None:
            self.desc.cleanup()


def _single(eid: str, attr: str, sources: dict) -> Any:
    if len(sources) != 1:
        raise RuntimeError(f"{eid}: '{attr}' has {len(sources)} sources ({', '.join(sources)}); connect exactly one")
    return next(iter(sources.values()))


def _wind_input(eid: str, data: dict) -> list[float] | None:
    if "wind" in data:
        w = list(_single(eid, "wind", data["wind"]))
        if len(w) != GATES:
            raise RuntimeError(f"{eid}: the 'wind' input has {len(w)} values, expected {GATES}")
        return [float(x) for x in w]
    gates = [f"wind[{j + 1}]" for j in range(GATES)]
    present = [g for g in gates if g in data]
    if not present:
        return None
    if len(present) != GATES:
        missing = [g for g in gates if g not in data]
        raise RuntimeError(f"{eid}: per-gate wind inputs missing: {', '.join(missing)}")
    return [float(_single(eid, g, data[g])) for g in gates]


def main() -> None:
    """Runs the simulator as a separate process (``"cmd": "awe-mosaik-sim %(addr)s"`` or ``"python -m awe_grid.mosaik %(addr)s"``)."""
    mosaik_api_v3.start_simulation(AweSim(), "AweTurbine FMU (airborne wind energy) over fmpy")


if __name__ == "__main__":
    main()

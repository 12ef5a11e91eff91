"""The volt-watt controller (:class:`awe_grid.voltwatt.VoltWatt`) as a mosaik
simulator: it reads a bus's ``Vm[pu]`` from mosaik-pandapower-2's power flow
and sends ``export_limit`` (kW), the cap of the turbine's next interval.

Entity parameters: ``p_rated_kw`` (the turbine's rated generation) and
``points`` (the curve's ``(V p.u., P / P_rated)`` points; default IEEE
1547-2018's). Connect ``Vm[pu]`` from the turbine's ``Bus`` and
``export_limit`` to the turbine with ``time_shifted=True`` (the loop
turbine -> grid -> controller -> turbine needs one step of delay) and
``initial_data={"export_limit": 1e30}`` (no cap before the first power
flow)."""

from __future__ import annotations

from typing import Any

import mosaik_api_v3

from ..voltwatt import IEEE1547_POINTS, VoltWatt, VoltWattCurve

META: dict[str, Any] = {
    "api_version": "3.0",
    "type": "time-based",
    "models": {"VoltWatt": {"public": True, "params": ["p_rated_kw", "points"], "attrs": ["Vm[pu]", "export_limit"]}},
}


class VoltWattSim(mosaik_api_v3.Simulator):
    """Volt-watt controllers, one per turbine; see the module documentation."""

    def __init__(self) -> None:
        super().__init__(META)
        self.controllers: dict[str, VoltWatt] = {}
        self.caps: dict[str, float] = {}

    def init(self, sid: str, time_resolution: float = 1.0, step_size: int = 300):
        self.step_size = int(step_size)
        return self.meta

    def create(self, num: int, model: str, p_rated_kw: float, points: Any = IEEE1547_POINTS):
        created = []
        for _ in range(num):
            eid = f"VoltWatt-{len(self.controllers)}"
            self.controllers[eid] = VoltWatt(float(p_rated_kw), VoltWattCurve(tuple(map(tuple, points))))
            created.append({"eid": eid, "type": model})
        return created

    def step(self, time: int, inputs: dict, max_advance: int):
        for eid, vw in self.controllers.items():
            sources = inputs.get(eid, {}).get("Vm[pu]", {})
            if len(sources) != 1:
                raise RuntimeError(f"{eid}: 'Vm[pu]' has {len(sources)} sources; connect the turbine's bus")
            self.caps[eid] = vw.cap_kw(float(next(iter(sources.values()))))
        return time + self.step_size

    def get_data(self, outputs: dict) -> dict:
        return {eid: {"export_limit": self.caps[eid]} for eid, attrs in outputs.items() if "export_limit" in attrs}

"""The volt-watt controller (:class:`awe_grid.voltwatt.VoltWatt`) as a mosaik
simulator: it reads a bus's ``Vm[pu]`` from mosaik-pandapower-2's power flow
and sends the turbine's ``export_limit`` (kW).

Entity parameters: ``p_rated_kw`` (the turbine's rated generation) and
``points`` (the curve's ``(V p.u., P / P_rated)`` points; default IEEE
1547-2018's). Simulator parameters: ``step_size`` and ``settled`` (with
``tau_s``, the FMU's planning interval); see
:data:`awe_grid.voltwatt.VOLT_WATT_TIMINGS` for the two timings.

- Next interval (``settled=False``, time-based): after each power flow the
  cap of the curve at its voltage. Connect ``Vm[pu]`` from the turbine's
  ``Bus`` and ``export_limit`` to the turbine with ``time_shifted=True``
  (the loop turbine -> grid -> controller -> turbine needs one step of
  delay) and ``initial_data={"export_limit": 1e30}`` (no cap before the
  first power flow).
- Settled (``settled=True``, event-based, triggered by ``Vm[pu]``): at each
  planning epoch the controller runs :class:`awe_grid.voltwatt.SettledCap`
  in a same-time loop: while the search goes on, it sends the next trial as
  ``export_limit`` (a *weak* connection to the turbine, all three of
  turbine, grid and controller started in one ``world.group()``); the
  turbine flies its interval again, the grid solves again, and so on. Once
  it has settled it sends nothing more on ``export_limit`` (the loop ends)
  and outputs ``cap`` (the committed cap, kW), ``iterations`` (power flows
  at this time) and ``residual_kw`` (the curve at the committed voltage
  minus the cap). Between epochs the FMU holds the interval's cap: one
  power flow, ``cap`` the one in effect.
"""

from __future__ import annotations

import math
from typing import Any

import mosaik_api_v3

from ..errors import ConfigError
from ..voltwatt import IEEE1547_POINTS, SettledCap, VoltWatt, VoltWattCurve

META: dict[str, Any] = {
    "api_version": "3.0",
    "type": "time-based",
    "models": {
        "VoltWatt": {
            "public": True,
            "params": ["p_rated_kw", "points"],
            "attrs": ["Vm[pu]", "export_limit", "cap", "iterations", "residual_kw"],
        }
    },
}


class VoltWattSim(mosaik_api_v3.Simulator):
    """Volt-watt controllers, one per turbine; see the module documentation."""

    def __init__(self) -> None:
        super().__init__({**META, "models": {k: dict(v) for k, v in META["models"].items()}})
        self.controllers: dict[str, VoltWatt] = {}
        self.out: dict[str, dict[str, float]] = {}
        self.search: dict[str, SettledCap | None] = {}
        self.in_effect: dict[str, float] = {}

    def init(self, sid: str, time_resolution: float = 1.0, step_size: int = 300, settled: bool = False,
             tau_s: float = 1800.0):  # fmt: skip
        self.step_size = int(step_size)
        self.time_resolution = float(time_resolution)
        self.settled = bool(settled)
        self.tau_s = float(tau_s)
        if self.settled:
            if not (math.isfinite(self.tau_s) and self.tau_s > 0):
                raise ConfigError(f"tau_s = {tau_s!r} must be finite and > 0")
            self.meta["type"] = "event-based"
        self._last_time: int | None = None
        return self.meta

    def create(self, num: int, model: str, p_rated_kw: float, points: Any = IEEE1547_POINTS):
        created = []
        for _ in range(num):
            eid = f"VoltWatt-{len(self.controllers)}"
            self.controllers[eid] = VoltWatt(float(p_rated_kw), VoltWattCurve(tuple(map(tuple, points))))
            created.append({"eid": eid, "type": model})
        return created

    def step(self, time: int, inputs: dict, max_advance: int):
        new_time = time != self._last_time
        self._last_time = time
        for eid, vw in self.controllers.items():
            sources = inputs.get(eid, {}).get("Vm[pu]", {})
            if len(sources) != 1:
                raise RuntimeError(f"{eid}: 'Vm[pu]' has {len(sources)} sources; connect the turbine's bus")
            v = float(next(iter(sources.values())))
            if not self.settled:
                self.out[eid] = {"export_limit": vw.cap_kw(v)}
                continue
            if new_time:
                t = time * self.time_resolution
                epoch = abs(t / self.tau_s - round(t / self.tau_s)) <= 1e-9
                self.search[eid] = SettledCap(vw) if epoch else None
            s = self.search[eid]
            if s is None:
                # between epochs the FMU holds the interval's cap
                cap = self.in_effect[eid]
                self.out[eid] = {"cap": cap, "iterations": 1, "residual_kw": vw.cap_kw(v) - min(cap, vw.p_rated_kw)}
                continue
            s.observe(v)
            if s.done:
                self.in_effect[eid] = s.cap_kw
                self.out[eid] = {"cap": s.cap_kw, "iterations": s.iterations, "residual_kw": s.residual_kw}
            else:
                self.out[eid] = {"export_limit": s.trial}
        return None if self.settled else time + self.step_size

    def get_data(self, outputs: dict) -> dict:
        return {eid: {a: x for a, x in self.out[eid].items() if a in attrs} for eid, attrs in outputs.items()}

"""Household loads from a daily profile, as a mosaik API v3 simulator.

Model ``Household``: one load with peak demand ``p_peak_mw`` (and
``q_peak_mvar``); its demand at time ``t`` is the peak times the profile
factor at the local hour ``start_hour + t / 3600`` (mod 24), interpolated
linearly between the hourly points (:func:`awe_grid.households.household_load`).
Outputs ``P_load[MW]`` and ``Q_load[MVar]`` (load sign convention: positive =
consumed), ready to connect to a mosaik-pandapower-2 ``Bus``.

The default profile is :data:`awe_grid.households.H0_SUMMER_WEEKDAY`, a
stylised residential summer weekday; give your own 24 factors with the
``profile`` parameter.
"""

from __future__ import annotations

from typing import Any

import mosaik_api_v3

from ..households import H0_SUMMER_WEEKDAY, household_load

META = {
    "api_version": "3.0",
    "type": "time-based",
    "models": {
        "Household": {
            "public": True,
            "params": ["p_peak_mw", "q_peak_mvar", "profile", "start_hour"],
            "attrs": ["P_load[MW]", "Q_load[MVar]"],
        }
    },
}


class HouseholdSim(mosaik_api_v3.Simulator):
    def __init__(self) -> None:
        super().__init__(META)
        self.loads: dict[str, dict[str, Any]] = {}
        self.out: dict[str, tuple[float, float]] = {}

    def init(self, sid: str, time_resolution: float = 1.0, step_size: int = 300):
        self.time_resolution = float(time_resolution)
        self.step_size = int(step_size)
        return self.meta

    def create(self, num: int, model: str, p_peak_mw: float, q_peak_mvar: float = 0.0, profile=None, start_hour: float = 0.0):
        profile = list(H0_SUMMER_WEEKDAY if profile is None else profile)
        if len(profile) != 24:
            raise ValueError(f"profile needs 24 hourly factors, got {len(profile)}")
        out = []
        for _ in range(num):
            eid = f"Household-{len(self.loads)}"
            self.loads[eid] = {"p": float(p_peak_mw), "q": float(q_peak_mvar), "profile": profile, "h0": float(start_hour)}
            out.append({"eid": eid, "type": model})
        return out

    def step(self, time: int, inputs: dict, max_advance: int):
        hour = time * self.time_resolution / 3600.0
        for eid, ld in self.loads.items():
            self.out[eid] = household_load(ld["p"], ld["q"], ld["profile"], ld["h0"] + hour)
        return time + self.step_size

    def get_data(self, outputs: dict) -> dict:
        return {
            eid: {a: self.out[eid][0] if a == "P_load[MW]" else self.out[eid][1] for a in attrs}
            for eid, attrs in outputs.items()
        }

"""A wind-profile source as a mosaik simulator: replays a wind record's
interval averages as a ``wind`` output (list of speeds in m/s, one per gate),
for worlds where the turbines' wind comes from another simulator (e.g. a
weather model in its place). Model ``WindProfile``, parameters ``record``
(wide CSV) and ``record_start`` (first interval)."""

from __future__ import annotations

import mosaik_api_v3

from ..errors import ConfigError
from ..record import read_record

META = {
    "api_version": "3.0",
    "type": "time-based",
    "models": {"WindProfile": {"public": True, "params": ["record", "record_start"], "attrs": ["wind", "heights_m"]}},
}


class WindProfileSim(mosaik_api_v3.Simulator):
    def __init__(self) -> None:
        super().__init__(META)
        self.ents: dict = {}
        self.now: dict = {}

    def init(self, sid: str, time_resolution: float = 1.0, step_size: int = 300):
        self.time_resolution = float(time_resolution)
        self.step_size = int(step_size)
        return self.meta

    def create(self, num: int, model: str, record: str, record_start: int = 0):
        rec = read_record(record)
        if not 0 <= record_start < len(rec):
            raise ConfigError(f"record_start = {record_start} outside the record's {len(rec)} intervals")
        out = []
        for _ in range(num):
            eid = f"WindProfile-{len(self.ents)}"
            self.ents[eid] = (rec, record_start)
            out.append({"eid": eid, "type": model})
        return out

    def step(self, time: int, inputs: dict, max_advance: int):
        t = time * self.time_resolution
        for eid, (rec, start) in self.ents.items():
            row = start + int(t // rec.interval_s)
            if row >= len(rec):
                raise RuntimeError(f"{eid}: the record {rec.path} ends at interval {len(rec)}")
            self.now[eid] = rec.speeds[row].tolist()
        return time + self.step_size

    def get_data(self, outputs: dict) -> dict:
        res = {}
        for eid, attrs in outputs.items():
            rec, _ = self.ents[eid]
            res[eid] = {a: (self.now[eid] if a == "wind" else rec.heights_m.tolist()) for a in attrs}
        return res

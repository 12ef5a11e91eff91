"""A minimal in-process mosaik collector: records every input it gets and
writes one CSV (a row per step, a column per ``<source entity>.<attr>``) at
the end of the simulation."""

from __future__ import annotations

import csv
from pathlib import Path

import mosaik_api_v3

META = {
    "api_version": "3.0",
    "type": "time-based",
    "models": {"Monitor": {"public": True, "any_inputs": True, "params": ["path"], "attrs": []}},
}


class MonitorSim(mosaik_api_v3.Simulator):
    def __init__(self) -> None:
        super().__init__(META)
        self.rows: list[dict] = []
        self.path: Path | None = None

    def init(self, sid: str, time_resolution: float = 1.0, step_size: int = 300):
        self.time_resolution = float(time_resolution)
        self.step_size = int(step_size)
        return self.meta

    def create(self, num: int, model: str, path: str):
        if num != 1 or self.path is not None:
            raise ValueError("create exactly one Monitor")
        self.path = Path(path)
        return [{"eid": "Monitor", "type": model}]

    def step(self, time: int, inputs: dict, max_advance: int):
        row = {"time_s": time * self.time_resolution}
        for _eid, attrs in inputs.items():
            for attr, sources in attrs.items():
                for src, value in sources.items():
                    row[f"{src}.{attr}"] = value
        self.rows.append(row)
        return time + self.step_size

    def finalize(self) -> None:
        if self.path is None or not self.rows:
            return
        self.path.parent.mkdir(parents=True, exist_ok=True)
        cols = list(dict.fromkeys(k for r in self.rows for k in r))
        with self.path.open("w", newline="") as f:
            w = csv.DictWriter(f, fieldnames=cols)
            w.writeheader()
            w.writerows(self.rows)

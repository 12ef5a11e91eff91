"""FMU messages reach the instance that logged them, with several turbines in
one process, errors, and instances freed and garbage-collected in between.

fmpy's logger proxy has one static callback; before awe_grid.fmilog each
turbine installed its own, so instance A's error landed in the log of the
turbine created last, and once that turbine was freed and collected A's next
message called freed memory (SIGSEGV). These tests run in a child process
(``sys.executable``), so that such a crash is a failing test (a negative
return code) rather than the end of pytest; the child prints one JSON line
with what it saw and the parent asserts on it."""

from __future__ import annotations

import json
import subprocess
import sys
import textwrap
from pathlib import Path

import pytest

NEG_WIND = "fmi2SetReal: wind[5] = -2.5 m/s: wind speed must be finite and >= 0 m/s"
NAN_WIND = "fmi2SetReal: wind[5] = NaN: wind speed must be finite and >= 0 m/s"
MOVE_WARNING = "the setpoint asks for a move of 850 m, more than r_max * tau = 300 m"
ILLEGAL = "Illegal call sequence"


def run_child(tmp_path: Path, code: str, *args: str, timeout: float = 120.0) -> dict:
    """Runs ``code`` in a fresh interpreter; returns the JSON of its last stdout line.
    A signal (returncode < 0, e.g. -11 for SIGSEGV) or any error fails the test."""
    script = tmp_path / "child.py"
    script.write_text(textwrap.dedent(code))
    p = subprocess.run(
        [sys.executable, str(script), *args], cwd=tmp_path, capture_output=True, text=True, timeout=timeout
    )
    assert p.returncode == 0, f"child exited with {p.returncode}\nstdout:\n{p.stdout[-3000:]}\nstderr:\n{p.stderr[-3000:]}"
    lines = [ln for ln in p.stdout.splitlines() if ln.startswith("{")]
    assert lines, f"child printed no result\nstdout:\n{p.stdout[-3000:]}\nstderr:\n{p.stderr[-3000:]}"
    return json.loads(lines[-1])


ADAPTER_CHILD = """
import gc, json, math, sys
from awe_grid.fmu import FmuDescription, TurbineInstance

d = FmuDescription(sys.argv[1])
ext = d.resolve({"controller": "external"})
ts = {n: TurbineInstance(d, n, ext) for n in ("A", "B", "C")}
wind = [8.0] * 18
for t in ts.values():
    t.set_wind(wind)
    t.do_step(600.0)
res = {}

bad = list(wind)
bad[4] = -2.5
try:
    ts["B"].set_wind(bad)
    res["b_report"] = None
except RuntimeError as e:
    res["b_report"] = str(e)
res["after_error"] = {n: list(t.log.messages) for n, t in ts.items()}

# free the turbine created last (whose callback fmpy's proxy called before
# the fix) and collect it
c = ts.pop("C")
c.free()
c_log = c.log
del c
gc.collect()

# A logs (a warning) and steps on; B logs again (its own illegal call)
A, B = ts["A"], ts["B"]
A.set_setpoint(1000.0)  # applied at the next interval start, t = 1800 s
for _ in range(5):
    A.set_wind(wind)
    A.do_step(600.0)
res["a_out"] = A.outputs()
try:
    B.do_step(600.0)
    res["b_report2"] = None
except RuntimeError as e:
    res["b_report2"] = str(e)

# a turbine created after the collection reports its own NaN error
D = TurbineInstance(d, "D", ext)
nan = list(wind)
nan[4] = float("nan")
try:
    D.set_wind(nan)
    res["d_report"] = None
except RuntimeError as e:
    res["d_report"] = str(e)
gc.collect()
A.set_wind(wind)
A.do_step(600.0)
res["a_out2"] = A.outputs()
res["final"] = {n: list(t.log.messages) for n, t in {"A": A, "B": B, "D": D}.items()}
res["c_final"] = list(c_log.messages)
for t in (A, B, D):
    t.free()
d.cleanup()  # the unzipped FMU
print(json.dumps(res))
"""


def _texts(messages):
    return [m for _, _, m in messages]


def test_three_turbines_each_log_their_own_messages_across_free_and_gc(tmp_path, fmu_path):
    r = run_child(tmp_path, ADAPTER_CHILD, str(fmu_path))
    # B's own report holds the FMU's message; the others logged nothing
    assert r["b_report"] is not None and NEG_WIND in r["b_report"]
    assert r["b_report"].startswith("FMU instance 'B' failed setting the wind at t = 600.0 s")
    after = r["after_error"]
    assert _texts(after["B"]) == [NEG_WIND]
    assert after["A"] == [] and after["C"] == []
    # after C was freed and collected: A's warning is A's, B's error is B's
    fin = r["final"]
    a_texts = _texts(fin["A"])
    assert len(a_texts) == 1 and MOVE_WARNING in a_texts[0] and fin["A"][0][0] == 1  # fmi2Warning
    assert r["b_report2"] is not None and "fmi2DoStep: " + ILLEGAL in r["b_report2"]
    assert _texts(fin["B"])[0] == NEG_WIND and ILLEGAL in _texts(fin["B"])[1]
    assert r["d_report"] is not None and NAN_WIND in r["d_report"]
    assert _texts(fin["D"]) == [NAN_WIND]
    assert r["c_final"] == []  # nothing reached the freed turbine's log
    # A stepped correctly: interval 0 at 150 m, interval 1 at 1000 m, wind 8 m/s
    # (METHOD.md section 2: p1 = k1 v^3, p2 = k2 v^2, p3 = k3 v^2 |u|, u = 0.85 km)
    k1, k2, k3, v = 0.0579, 0.09, 1.08, 8.0
    net0 = k1 * v**3 - k2 * v**2
    net1 = net0 - k3 * v**2 * 0.85
    a = r["a_out"]
    assert (a["altitude"], a["interval"], a["moves"]) == (1000.0, 1, 1)
    # rel 1e-12: the same formula, summed over 600 s steps in a different order
    assert a["net_power"] == pytest.approx(net1, rel=1e-12)
    assert a["energy"] == pytest.approx(net0 * 0.5 + net1 * 0.5, rel=1e-12)
    # a third of interval 2, at 1000 m without a move
    a2 = r["a_out2"]
    assert (a2["interval"], a2["net_power"]) == (2, pytest.approx(net0, rel=1e-12))
    assert a2["energy"] == pytest.approx(net0 * 0.5 + net1 * 0.5 + net0 / 6, rel=1e-12)
    assert all(isinstance(x, (int, float)) and x == x for x in a2.values())


FAULTY_MODULE = """
import mosaik_api_v3
from awe_grid.mosaik.simulator import AweSim


class TrackedAweSim(AweSim):
    \"\"\"AweSim that keeps its entities reachable for the test.\"\"\"

    made = []

    def __init__(self):
        super().__init__()
        self.all_entities = {}
        TrackedAweSim.made.append(self)

    def create(self, num, model, **params):
        out = super().create(num, model, **params)
        self.all_entities.update(self.entities)
        return out


META = {"api_version": "3.0", "type": "time-based",
        "models": {"Wind": {"public": True, "params": ["nan_from"], "attrs": ["wind"]}}}


class FaultyWind(mosaik_api_v3.Simulator):
    \"\"\"8 m/s at every gate; NaN at gate 5 from time nan_from on.\"\"\"

    def __init__(self):
        super().__init__(META)
        self.ents = {}
        self.t = 0

    def init(self, sid, time_resolution=1.0, step_size=600):
        self.step_size = step_size
        return self.meta

    def create(self, num, model, nan_from=None):
        out = []
        for _ in range(num):
            eid = f"Wind-{len(self.ents)}"
            self.ents[eid] = nan_from
            out.append({"eid": eid, "type": model})
        return out

    def step(self, time, inputs, max_advance):
        self.t = time
        return time + self.step_size

    def get_data(self, outputs):
        res = {}
        for eid, attrs in outputs.items():
            w = [8.0] * 18
            if self.ents[eid] is not None and self.t >= self.ents[eid]:
                w[4] = float("nan")
            res[eid] = {"wind": w}
        return res
"""

MOSAIK_CHILD = """
import gc, json, sys
sys.path.insert(0, ".")
import mosaik
import faulty

cfg = {"AWE": {"python": "faulty:TrackedAweSim"}, "Wind": {"python": "faulty:FaultyWind"}}
w = mosaik.World(cfg, skip_greetings=True)
awe = w.start("AWE", step_size=600, fmu=sys.argv[1])
ts = awe.Turbine.create(3, controller="external", gate_height=list(range(150, 1001, 50)))
winds = w.start("Wind", step_size=600)
for i, t in enumerate(ts):
    w.connect(winds.Wind(nan_from=3600 if i == 1 else None), t, "wind")
res = {"ids": [t.eid for t in ts]}
try:
    w.run(until=7200, print_progress=False)
    res["error"] = None
except Exception as e:
    res["error"] = f"{type(e).__name__}: {e}"
ents = faulty.TrackedAweSim.made[0].all_entities
res["after_error"] = {eid: list(e.inst.log.messages) for eid, e in ents.items()}
res["times"] = {eid: e.inst.time for eid, e in ents.items()}

# free Turbine-2 (created last) and collect it; Turbine-0 steps on and logs
t2 = ents.pop("Turbine-2").inst
t2.free()
del t2
gc.collect()
t0 = ents["Turbine-0"].inst
t0.set_setpoint(1000.0)
while t0.time < 7200.0:
    t0.set_wind([8.0] * 18)
    t0.do_step(600.0)
res["t0_out"] = t0.outputs()
res["final"] = {eid: list(e.inst.log.messages) for eid, e in ents.items()}
w.shutdown()  # finalize frees the rest (Turbine-2's free is idempotent)
print(json.dumps(res))
"""


def test_mosaik_world_of_three_turbines_reports_the_failing_turbines_own_error(tmp_path, fmu_path):
    (tmp_path / "faulty.py").write_text(textwrap.dedent(FAULTY_MODULE))
    r = run_child(tmp_path, MOSAIK_CHILD, str(fmu_path))
    assert r["ids"] == ["Turbine-0", "Turbine-1", "Turbine-2"]
    assert r["error"] is not None
    assert "FMU instance 'AWE-0.Turbine-1' failed setting the wind at t = 3600.0 s" in r["error"]
    assert NAN_WIND in r["error"]
    after = r["after_error"]
    assert _texts(after["Turbine-1"]) == [NAN_WIND]
    assert after["Turbine-0"] == [] and after["Turbine-2"] == []
    # Turbine-0 (stepped before Turbine-1 at 3600 s) went on alone after Turbine-2 was collected
    assert r["times"]["Turbine-0"] == 4200.0
    t0 = r["t0_out"]
    assert (t0["altitude"], t0["interval"], t0["moves"]) == (1000.0, 3, 1)
    fin = r["final"]
    assert len(fin["Turbine-0"]) == 1 and MOVE_WARNING in fin["Turbine-0"][0][2]
    assert _texts(fin["Turbine-1"]) == [NAN_WIND]

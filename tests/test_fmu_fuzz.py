"""Random FMI call sequences through fmpy's low-level FMU2Slave API, in child
processes, and extreme parameter combinations set before initialization.

Properties, checked at every call:

- the process never dies with a signal and never hangs (each child has a
  timeout, CHILD_TIMEOUT_S);
- every call either returns (fmi2OK / fmi2Warning) or raises fmpy's
  FMICallException (fmpy raises on any status above fmi2Warning); any other
  exception is a violation;
- every fmi2Error / fmi2Fatal comes with at least one non-empty error
  message logged by that instance during that call (collected per instance
  by the process-wide logger of ``awe_grid.fmilog``);
- after any error, ``fmi2Reset`` works (returns fmi2OK), and at the end of
  every sequence each live instance is reset, initialized with default
  parameters, stepped once and freed without error;
- every Real output read after a successful ``fmi2DoStep`` is finite.

Sequences are random and include illegal orders: instantiate (also with a
wrong GUID), setupExperiment (also NaN or negative start, stop times before
the start), enter/exit initialization, setReal/setInteger/setBoolean/getReal/
getInteger/getBoolean on valid, invalid and wrong-type value references with
out-of-range values, NaN, inf, negative and huge winds, doStep with huge,
tiny, zero, negative and non-finite steps and at wrong communication points,
terminate, reset, setDebugLogging with unknown categories, get/set/free FMU
state (also states already freed, i.e. NULL), serialize/deserialize (also
into an existing state, and with mutated bytes: flipped bytes, NaN or huge
numbers written over 8 bytes, truncated, extended, random, empty), and
freeInstance. Values come from the FMU's model description
(``fmpy.read_model_description``), never hard-coded value references.

Seeds (fixed, so that every run draws the same sequences): SEEDS, one child
process each running SEQUENCES_PER_CHILD sequences; sequence ``i`` of seed
``s`` is drawn from ``random.Random(f"{s}:{i}")``, so a failure report
names ``seed:index`` and lists the executed calls with their values.
Steps in the random sequences are at most one day, so that a sequence costs
at most a few thousand planning epochs; huge finite steps (1e300 s) have
their own test.

Run a child by hand: ``python tests/test_fmu_fuzz.py random FMU SEED START STOP`` (or
``params FMU``, ``hugestep FMU``); it prints one line per call and a JSON
summary.
"""

from __future__ import annotations

import json
import math
import os
import random
import signal
import struct
import subprocess
import sys
import tempfile
import threading
import time
import zlib
from pathlib import Path

import pytest

SEEDS = [2014, 2015, 2016, 2017, 2018, 2019]
# The serialized state's frame (fmu/src/model/state.rs): magic (8 bytes),
# version (4), length (4), CRC-32 of the payload (4), then the payload, whose
# first fields are the GUID hash (8) and the FMI machine state (1).
STATE_HEADER = 20
STATE_MACHINE_BYTE = 28


def reseal(blob: bytes) -> bytes:
    """`blob` with the CRC-32 of its payload recomputed (zlib's crc32 is the
    IEEE 802.3 CRC the FMU uses), so that a corrupted payload passes the
    checksum and reaches the field checks."""
    if len(blob) < STATE_HEADER:
        return blob
    return blob[:16] + struct.pack("<I", zlib.crc32(blob[STATE_HEADER:])) + blob[STATE_HEADER:]
SEQUENCES_PER_CHILD = 50
# A hang bound for a whole child, generous enough for a machine whose cores
# are all busy (the children take seconds each on an idle one).
CHILD_TIMEOUT_S = 300.0
# The folder a child extracts the FMU into, made and removed by the parent.
UNZIPDIR_ENV = "AWE_FUZZ_UNZIPDIR"
# A single FMI call that computes longer than this (CPU seconds of the child,
# so that a loaded machine does not make a bounded call look slow) is
# reported with its sequence even when the child finishes within its timeout.
SLOW_CALL_S = 5.0
# Address-space limit of a child: an FMU that tries to allocate gigabytes
# (e.g. for a corrupt sample count) fails inside the child instead of
# exhausting the machine's memory.
CHILD_MEMORY_BYTES = 3 << 30

NAN, INF = float("nan"), float("inf")


# =====================================================================
# child side
# =====================================================================


class Violation(Exception):
    pass


class Child:
    """Drives FMU2Slave instances and checks the properties call by call."""

    def __init__(self, fmu: str):
        from fmpy import extract, read_model_description

        from awe_grid import fmilog

        self.fmilog = fmilog
        self.md = read_model_description(fmu)
        # The parent gives the folder (and removes it, whatever the child's
        # fate); a child run by hand removes its own at exit.
        unzipdir = os.environ.get(UNZIPDIR_ENV)
        if unzipdir is None:
            import atexit
            import shutil

            unzipdir = tempfile.mkdtemp(prefix="awefuzz")
            atexit.register(shutil.rmtree, unzipdir, True)
        self.unzipdir = extract(fmu, unzipdir=unzipdir)
        vars_ = self.md.modelVariables
        self.vr = {v.name: v.valueReference for v in vars_}
        self.type = {v.name: v.type for v in vars_}
        self.real_vrs = [v.valueReference for v in vars_ if v.type == "Real"]
        self.int_vrs = [v.valueReference for v in vars_ if v.type in ("Integer", "Enumeration")]
        self.bool_vrs = [v.valueReference for v in vars_ if v.type == "Boolean"]
        self.real_out = [v.valueReference for v in vars_ if v.type == "Real" and v.causality == "output"]
        self.real_out_names = {v.valueReference: v.name for v in vars_ if v.type == "Real" and v.causality == "output"}
        self.wind_vrs = [self.vr[f"wind[{i + 1}]"] for i in range(18)]
        self.params = [v for v in vars_ if v.causality == "parameter"]
        used = set(self.real_vrs) | set(self.int_vrs) | set(self.bool_vrs)
        self.invalid_vrs = [x for x in (99, 999, 1999, 2999, 4000, 65535, 2**31, 2**32 - 1) if x not in used]
        self.stats = {"calls": 0, "ok": 0, "errors": 0, "steps_ok": 0, "deserialized_mutated": 0, "set_mutated": 0,
                      "mutated_tried": 0, "resealed_tried": 0}
        self.violations: list[dict] = []
        self.log_ops: list[str] = []
        self.label = ""
        self.n_inst = 0

    # ----- output -----


    def count_mutation(self, how: str | None) -> None:
        """Counts a deserialization attempt of a corrupted blob (`how` says
        how it was corrupted; None for an intact one)."""
        if how is not None:
            self.stats["mutated_tried"] += 1
            self.stats["resealed_tried"] += how.endswith("resealed")
    def emit(self, line: str) -> None:
        sys.stdout.write(line + "\n")
        sys.stdout.flush()

    def op(self, text: str) -> None:
        self.log_ops.append(text)
        self.emit(f"OP {text}")

    def violate(self, kind: str, detail: str) -> None:
        v = {"seq": self.label, "kind": kind, "detail": detail, "ops": list(self.log_ops)}
        self.violations.append(v)
        self.emit("VIOL " + json.dumps(v))

    # ----- instances -----

    def instantiate(self, name: str, guid: str | None = None, logging_on: bool = False):
        from fmpy.fmi2 import FMU2Slave

        log = self.fmilog.claim(name)
        s = FMU2Slave(
            guid=guid or self.md.guid,
            unzipDirectory=self.unzipdir,
            modelIdentifier=self.md.coSimulation.modelIdentifier,
            instanceName=log.name,
        )
        self.n_inst += 1
        self.op(f"{log.name} = FMU2Slave(guid={'WRONG' if guid else 'md.guid'}).instantiate(loggingOn={logging_on})")
        mark = log.mark()
        try:
            s.instantiate(callbacks=self.fmilog.callbacks(), loggingOn=logging_on)
        except Exception as e:
            if guid is None:
                self.violate("instantiate failed", repr(e))
            elif not [m for st, _, m in log.since(mark) if st >= 3 and m.strip()]:
                self.violate("error without message", f"fmi2Instantiate with a wrong GUID: {e!r}")
            s.freeLibrary()
            log.release()
            return None
        if guid is not None:
            self.violate("wrong GUID accepted", "fmi2Instantiate returned an instance for a wrong GUID")
        return Inst(s, log)

    def call(self, inst: "Inst", text: str, f, *args, **kw):
        """One FMI call: returns (True, result) or (False, status); checks the properties."""
        from fmpy.fmi1 import FMICallException

        self.stats["calls"] += 1
        self.op(f"{inst.name}.{text}")
        mark = inst.log.mark()
        t0 = time.process_time()
        try:
            try:
                res = f(*args, **kw)
            finally:
                dt = time.process_time() - t0
                if dt > SLOW_CALL_S:
                    self.violate("slow call", f"{inst.name}.{text} computed for {dt:.1f} s (CPU)")
        except FMICallException as e:
            self.stats["errors"] += 1
            msgs = [m for st, _, m in inst.log.since(mark) if st in (3, 4) and m.strip()]
            if e.status in (3, 4) and not msgs:
                self.violate("error without message", f"{inst.name}.{text}: {e}")
            if e.status not in (2, 3, 4):
                self.violate("odd status", f"{inst.name}.{text}: {e}")
            inst.errored = True
            inst.fatal = inst.fatal or e.status == 4
            return False, e.status
        except Exception as e:  # noqa: BLE001 - any other exception is a finding
            self.violate("unexpected exception", f"{inst.name}.{text}: {type(e).__name__}: {e}")
            return False, None
        self.stats["ok"] += 1
        return True, res

    def check_outputs(self, inst: "Inst", after: str) -> None:
        ok, y = self.call(inst, f"getReal(<{len(self.real_out)} Real outputs>)", inst.s.getReal, self.real_out)
        if not ok:
            self.violate("outputs unreadable after a successful step", f"{inst.name} after {after}")
            return
        bad = [f"{self.real_out_names[r]}={x!r}" for r, x in zip(self.real_out, y) if not math.isfinite(x)]
        if bad:
            self.violate("non-finite outputs after fmi2OK", f"{inst.name} after {after}: " + ", ".join(bad[:8]))

    def recover(self, inst: "Inst") -> None:
        """Reset, default initialization, one interval, terminate, free: all must succeed."""
        steps = [
            ("reset()", inst.s.reset, (), {}),
            ("setupExperiment(startTime=0.0)", inst.s.setupExperiment, (), {"startTime": 0.0}),
            ("enterInitializationMode()", inst.s.enterInitializationMode, (), {}),
            ("exitInitializationMode()", inst.s.exitInitializationMode, (), {}),
            ("setReal(wind, [8.0]*18)", inst.s.setReal, (self.wind_vrs, [8.0] * 18), {}),
            ("doStep(0.0, 1800.0)", inst.s.doStep, (0.0, 1800.0), {}),
        ]
        if not inst.fatal:
            for text, f, a, kw in steps:
                ok, _ = self.call(inst, "[recover] " + text, f, *a, **kw)
                if not ok:
                    self.violate("recovery failed", f"{inst.name}.{text} after the sequence")
                    break
            else:
                self.check_outputs(inst, "[recover] doStep")
                self.call(inst, "[recover] terminate()", inst.s.terminate)
        self.free(inst)

    def free(self, inst: "Inst") -> None:
        self.op(f"{inst.name}.freeInstance()")
        try:
            inst.s.freeInstance()
        except Exception as e:  # noqa: BLE001
            self.violate("unexpected exception", f"{inst.name}.freeInstance(): {e!r}")
        inst.log.release()
        inst.live = False

    # ----- random sequences -----

    def run_random(self, seed: int, start: int, stop: int) -> None:
        for i in range(start, stop):
            self.label = f"{seed}:{i}"
            self.log_ops = []
            self.emit(f"BEGIN {self.label}")
            Sequence(self, random.Random(f"{seed}:{i}"), f"s{seed}_{i}").run()
            self.emit(f"END {self.label}")

    # ----- extreme parameters -----

    def run_params(self) -> None:
        for i, (params, ctl_steps) in enumerate(param_cases(self)):
            self.label = f"params:{i}"
            self.log_ops = []
            self.emit(f"BEGIN {self.label}")
            inst = self.instantiate(f"p{i}")
            if inst is None:
                continue
            self.call(inst, "setupExperiment(startTime=0.0)", inst.s.setupExperiment, startTime=0.0)
            self.call(inst, "enterInitializationMode()", inst.s.enterInitializationMode)
            set_ok = True
            for name, value in params.items():
                vr = self.vr[name]
                if self.type[name] == "Real":
                    ok, _ = self.call(inst, f"setReal([{vr}], [{value!r}])  # {name}", inst.s.setReal, [vr], [value])
                else:
                    ok, _ = self.call(inst, f"setInteger([{vr}], [{value!r}])  # {name}", inst.s.setInteger, [vr], [value])
                set_ok = set_ok and ok
            if set_ok:
                ok, _ = self.call(inst, "exitInitializationMode()", inst.s.exitInitializationMode)
                if ok:
                    self.stats.setdefault("param_cases_accepted", 0)
                    self.stats["param_cases_accepted"] += 1
                    tau = params.get("tau", 1800.0)
                    h = min(tau, 1800.0) if math.isfinite(tau) and tau > 0 else 1800.0
                    t = 0.0
                    rng = random.Random(i)
                    sp = params.get("h_start", 150.0)
                    for k in range(ctl_steps):
                        wind = [rng.uniform(0.0, 20.0) for _ in range(18)]
                        self.call(inst, f"setReal(wind, {wind!r})", inst.s.setReal, self.wind_vrs, wind)
                        self.call(inst, f"setReal([setpoint], [{sp!r}])", inst.s.setReal, [self.vr["altitude_setpoint"]], [sp])
                        ok, _ = self.call(inst, f"doStep({t!r}, {h!r})", inst.s.doStep, t, h)
                        if not ok:
                            break
                        t += h
                        self.stats["steps_ok"] += 1
                        self.check_outputs(inst, f"doStep {k} of params {params}")
                else:
                    self.stats.setdefault("param_cases_refused", 0)
                    self.stats["param_cases_refused"] += 1
            self.recover(inst)
            self.emit(f"END {self.label}")

    # ----- systematic state-blob corruption -----

    def blob_base(self, inst: "Inst") -> float | None:
        """Reset, internal EE with remote sensors, two intervals; the time reached."""
        s = inst.s
        steps = [
            ("reset()", s.reset, ()),
            ("setupExperiment(startTime=0.0)", s.setupExperiment, ()),
            ("enterInitializationMode()", s.enterInitializationMode, ()),
            ("setInteger([controller, sensor], [2, 3])", s.setInteger, ([self.vr["controller"], self.vr["sensor"]], [2, 3])),
            ("exitInitializationMode()", s.exitInitializationMode, ()),
        ]
        for k in range(2):
            wind = [4.0 + 0.5 * j + k for j in range(18)]
            steps += [(f"setReal(wind, {wind!r})", s.setReal, (self.wind_vrs, wind)),
                      (f"doStep({1800.0 * k!r}, 1800.0)", s.doStep, (1800.0 * k, 1800.0))]
        for text, f, a in steps:
            ok, _ = self.call(inst, "[base] " + text, f, *a)
            if not ok:
                self.violate("recovery failed", f"{inst.name}.{text} (reset and re-initialization after a corrupt blob)")
                return None
        return 3600.0

    def blob_cases(self, blob: bytes) -> list[tuple[str, bytes]]:
        """Raw corruptions (caught by the header and the CRC-32) and resealed
        ones (a valid CRC-32 over the corrupted payload: caught, or not, by
        the field checks behind it)."""
        nan8 = struct.pack("<d", NAN)
        m = STATE_MACHINE_BYTE
        cases = [(f"byte {m} (machine state) = {x}, resealed", reseal(blob[:m] + bytes([x]) + blob[m + 1 :]))
                 for x in (*range(10), 127, 255)]
        for i in range(STATE_HEADER, len(blob) - 7):
            cases.append((f"f64 NaN written at offset {i}, resealed", reseal(blob[:i] + nan8 + blob[i + 8 :])))
        for i in range(1, len(blob)):
            cases.append((f"byte {i} = 0xff", blob[:i] + b"\xff" + blob[i + 1 :]))
        for n in range(0, len(blob), 7):
            cases.append((f"truncated to {n} bytes", blob[:n]))
        cases.append(("one byte appended", blob + b"\x00"))
        return cases

    def run_blobs(self, start: int) -> None:
        inst = self.instantiate("blob")
        self.label = "blobs:base"
        self.blob_base(inst)
        ok, st = self.call(inst, "st = getFMUstate()", inst.s.getFMUstate)
        ok, blob = self.call(inst, "blob = serializeFMUstate(st)", inst.s.serializeFMUstate, st)
        self.call(inst, "freeFMUstate(st)", inst.s.freeFMUstate, st)
        cases = self.blob_cases(blob)
        self.emit(f"CASES {len(cases)}")
        for i in range(start, len(cases)):
            how, b = cases[i]
            self.label = f"blobs:{i}"
            self.log_ops = [f"# blob = serializeFMUstate(getFMUstate()) after [base] ({len(blob)} bytes), then {how}"]
            self.emit(f"BEGIN {self.label}")
            if not inst.live:
                inst = self.instantiate(f"blob{i}")
            if self.blob_base(inst) is None:
                self.free(inst)
                self.emit(f"END {self.label}")
                continue
            ok, st = self.call(inst, f"st = deSerializeFMUstate(blob {how})", inst.s.deSerializeFMUstate, b)
            if ok:
                self.stats["deserialized_mutated"] += 1
                ok, _ = self.call(inst, "setFMUstate(st)", inst.s.setFMUstate, st)
                if ok and "(machine state)" in how:
                    # a restored state must leave the instance resettable (FMI: fmi2Reset
                    # is allowed in every state that fmi2GetFMUstate could have saved)
                    ok, _ = self.call(inst, "reset()", inst.s.reset)
                    if not ok:
                        self.violate("reset refused after setFMUstate", f"{inst.name}: blob {how}")
                    ok = False
                if ok:
                    self.stats["set_mutated"] += 1
                    ok, t = self.call(inst, "t = getRealStatus(fmi2LastSuccessfulTime)", inst.s.getRealStatus, 2)
                    wind = [8.0] * 18
                    if ok:
                        self.call(inst, "setReal(wind, [8.0]*18)", inst.s.setReal, self.wind_vrs, wind)
                        ok, _ = self.call(inst, f"doStep({t!r}, 1800.0)", inst.s.doStep, t, 1800.0)
                        if ok:
                            self.stats["steps_ok"] += 1
                            self.check_outputs(inst, f"doStep({t!r}, 1800.0) after setFMUstate(blob {how})")
                self.call(inst, "freeFMUstate(st)", inst.s.freeFMUstate, st)
            inst.fatal = False
            # the next case's [base] starts with reset(): it must work
            self.emit(f"END {self.label}")
        if inst.live:
            self.free(inst)

    def run_hugestep(self) -> None:
        for i, (ctl, h) in enumerate([(1, 1e300), (2, 1e300), (1, 1.7976931348623157e308)]):
            self.label = f"hugestep:{i}"
            self.log_ops = []
            self.emit(f"BEGIN {self.label}")
            inst = self.instantiate(f"h{i}")
            self.call(inst, "setupExperiment(startTime=0.0)", inst.s.setupExperiment, startTime=0.0)
            self.call(inst, "enterInitializationMode()", inst.s.enterInitializationMode)
            self.call(inst, f"setInteger([controller], [{ctl}])", inst.s.setInteger, [self.vr["controller"]], [ctl])
            self.call(inst, "exitInitializationMode()", inst.s.exitInitializationMode)
            self.call(inst, "setReal(wind, [8.0]*18)", inst.s.setReal, self.wind_vrs, [8.0] * 18)
            ok, _ = self.call(inst, f"doStep(0.0, {h!r})", inst.s.doStep, 0.0, h)
            if ok:
                self.check_outputs(inst, f"doStep(0.0, {h!r})")
            self.recover(inst)
            self.emit(f"END {self.label}")


class Inst:
    def __init__(self, s, log):
        self.s = s
        self.log = log
        self.name = log.name
        self.live = True
        self.errored = False
        self.fatal = False
        self.t: float | None = None  # the communication point the harness believes
        self.states: list = []  # [ctypes state, time or None]
        self.blobs: list = []  # [bytes, time]


REAL_POOL = [NAN, INF, -INF, -1.0, -0.0, 0.0, 5e-324, 1e-300, 0.6, 1.0, 2.5, 8.0, 12.0, 17.0, 150.0, 1000.0,
             1500.0, 1800.0, 1e200, 1e308, -1e308]
INT_POOL = [-(2**31), -1, 0, 1, 2, 3, 4, 5, 48, 49, 100, 10001, 100000, 2**31 - 1]
BOOL_POOL = [0, 1, 2, -1]
#: The setters the fuzz calls, with the variable type they take and the values it draws.
SETTERS = {"setReal": ("Real", REAL_POOL), "setInteger": ("Integer", INT_POOL), "setBoolean": ("Boolean", BOOL_POOL)}
#: The getters the fuzz calls, with the variable type they read.
GETTERS = {"getReal": "Real", "getInteger": "Integer", "getBoolean": "Boolean"}
STEP_POOL = [1800.0, 1800.0, 600.0, 600.0, 60.0, 1.0, 0.25, 1e-9, 5e-324, 3600.0, 5400.0, 86400.0, 0.0, -0.0,
             -600.0, NAN, INF, -INF]
CATEGORIES = ["logEvents", "logStatusWarning", "logStatusError", "nope", "100%s%n", ""]


class Sequence:
    def __init__(self, child: Child, rng: random.Random, prefix: str):
        self.c = child
        self.rng = rng
        self.prefix = prefix
        self.insts: list[Inst] = []
        self.n = 0

    def new_instance(self) -> Inst | None:
        self.n += 1
        wrong = self.rng.random() < 0.05
        inst = self.c.instantiate(
            f"{self.prefix}_{self.n}",
            guid="{00000000-0000-0000-0000-000000000000}" if wrong else None,
            logging_on=self.rng.random() < 0.3,
        )
        if inst is not None:
            self.insts.append(inst)
        return inst

    def live(self) -> list[Inst]:
        return [i for i in self.insts if i.live]

    def run(self) -> None:
        rng = self.rng
        for _ in range(2 if rng.random() < 0.3 else 1):
            inst = self.new_instance()
            if inst is not None and rng.random() < 0.6:
                self.legal_start(inst)
        for _ in range(rng.randint(5, 60)):
            live = self.live()
            if not live:
                if self.new_instance() is None:
                    continue
                live = self.live()
            self.random_op(rng.choice(live))
        for inst in self.live():
            self.c.recover(inst)

    def legal_start(self, inst: Inst) -> None:
        c, s = self.c, inst.s
        c.call(inst, "setupExperiment(startTime=0.0)", s.setupExperiment, startTime=0.0)
        c.call(inst, "enterInitializationMode()", s.enterInitializationMode)
        for _ in range(self.rng.randint(0, 3)):
            p = self.rng.choice(c.params)
            if p.type == "Real":
                x = float(p.start) * self.rng.choice([0.5, 1.0, 1.0, 2.0])
                c.call(inst, f"setReal([{p.valueReference}], [{x!r}])  # {p.name}", s.setReal, [p.valueReference], [x])
            else:
                x = self.rng.randint(int(p.min or 1), int(p.max or 3) if p.name != "samples" else 200)
                if p.name == "horizon":
                    x = min(x, 12)
                c.call(inst, f"setInteger([{p.valueReference}], [{x}])  # {p.name}", s.setInteger, [p.valueReference], [x])
        ok, _ = c.call(inst, "exitInitializationMode()", s.exitInitializationMode)
        if ok:
            inst.t = 0.0
        self.op_wind(inst)

    def pick_vrs(self, kind: str) -> list[int]:
        c, rng = self.c, self.rng
        own = {"Real": c.real_vrs, "Integer": c.int_vrs, "Boolean": c.bool_vrs}[kind]
        n = rng.choice([0, 1, 1, 1, 2, 3])
        out = []
        for _ in range(n):
            r = rng.random()
            if r < 0.75:
                out.append(rng.choice(own))
            elif r < 0.9:
                out.append(rng.choice(c.invalid_vrs))
            else:
                out.append(rng.choice(c.real_vrs + c.int_vrs + c.bool_vrs))
        return out

    def op_wind(self, inst: Inst, bad: float = 0.15) -> None:
        rng = self.rng
        wind = [round(rng.uniform(0.0, 25.0), 3) for _ in range(18)]
        if rng.random() < bad:
            wind[rng.randrange(18)] = rng.choice([NAN, INF, -1.0, -1e-300, 1e200, 1e308])
        self.c.call(inst, f"setReal(wind, {wind!r})", inst.s.setReal, self.c.wind_vrs, wind)

    def mutate(self, blob: bytes) -> tuple[bytes, str]:
        """A corrupted copy of `blob`; payload mutations are half the time
        resealed with a fresh CRC-32 so that they reach the field checks
        behind the checksum (the state header: magic, version, length, CRC-32
        of bytes 20..)."""
        b, how = self.mutate_raw(blob)
        if len(b) == len(blob) and b[:STATE_HEADER] == blob[:STATE_HEADER] and self.rng.random() < 0.5:
            b = reseal(b)
            how += ", resealed"
        return b, how

    def mutate_raw(self, blob: bytes) -> tuple[bytes, str]:
        rng = self.rng
        kind = rng.choice(["flip", "flip", "f64", "f64", "truncate", "extend", "random", "empty", "machine"])
        b = bytearray(blob)
        if kind == "flip" and b:
            changes = []
            for _ in range(rng.randint(1, 8)):
                i = rng.randrange(len(b))
                x = rng.randrange(256)
                b[i] = x
                changes.append(f"{i}:{x:#04x}")
            return bytes(b), "bytes set " + ",".join(changes)
        if kind == "f64" and len(b) >= 8:
            i = rng.randrange(len(b) - 7)
            x = rng.choice([NAN, INF, -INF, 1e308, -1e308, -1.0, 5e-324, 1e18, 2.0**63])
            b[i : i + 8] = struct.pack("<d", x)
            return bytes(b), f"f64 {x!r} written at offset {i}"
        if kind == "truncate":
            n = rng.randrange(len(b) + 1)
            return bytes(b[:n]), f"truncated to {n} bytes"
        if kind == "extend":
            extra = bytes(rng.randrange(256) for _ in range(rng.randint(1, 16)))
            return bytes(b) + extra, f"{len(extra)} bytes appended ({extra.hex()})"
        if kind == "random":
            r = bytes(rng.randrange(256) for _ in range(len(b)))
            return r, f"random bytes (Random seeded by this sequence), {len(r)} bytes"
        if kind == "machine" and len(b) > STATE_MACHINE_BYTE:
            x = rng.randrange(256) if rng.random() < 0.5 else rng.randrange(8)
            b[STATE_MACHINE_BYTE] = x
            return bytes(b), f"byte {STATE_MACHINE_BYTE} (machine state) set to {x}"
        return b"", "empty"

    def random_op(self, inst: Inst) -> None:
        c, rng, s = self.c, self.rng, inst.s
        ops = [
            ("setup", 3), ("enter", 3), ("exit", 3), ("setReal", 8), ("setInteger", 5), ("setBoolean", 2),
            ("getReal", 3), ("getInteger", 2), ("getBoolean", 2), ("wind", 10), ("step", 12), ("goodstep", 14),
            ("terminate", 2), ("reset", 3), ("getstate", 4), ("setstate", 4), ("freestate", 2), ("serialize", 4),
            ("deserialize", 6), ("roundtrip", 8), ("debuglog", 2), ("status", 1), ("free", 1), ("new", 1),
            ("legal", 4),
        ]
        kind = rng.choices([k for k, _ in ops], weights=[w for _, w in ops])[0]
        if kind == "setup":
            start = rng.choice([0.0, 0.0, 100.5, -5.0, NAN, INF, 1e300])
            stop = rng.choice([None, None, 3600.0, start - 1 if math.isfinite(start) else 0.0, NAN, 1e9])
            tol = rng.choice([None, 1e-6, -1.0, NAN])
            ok, _ = c.call(inst, f"setupExperiment(tolerance={tol!r}, startTime={start!r}, stopTime={stop!r})",
                           s.setupExperiment, tolerance=tol, startTime=start, stopTime=stop)
            if ok:
                inst.t = start
        elif kind == "enter":
            c.call(inst, "enterInitializationMode()", s.enterInitializationMode)
        elif kind == "exit":
            ok, _ = c.call(inst, "exitInitializationMode()", s.exitInitializationMode)
            if ok and inst.t is None:
                inst.t = 0.0
        elif kind in SETTERS:
            ty, pool = SETTERS[kind]
            vrs = self.pick_vrs(ty)
            vals = [rng.choice(pool) for _ in vrs]
            c.call(inst, f"{kind}({vrs}, {vals!r})", getattr(s, kind), vrs, vals)
        elif kind in GETTERS:
            vrs = self.pick_vrs(GETTERS[kind])
            c.call(inst, f"{kind}({vrs})", getattr(s, kind), vrs)
        elif kind == "wind":
            self.op_wind(inst)
        elif kind == "step":
            h = rng.choice(STEP_POOL)
            r = rng.random()
            t = inst.t if inst.t is not None else 0.0
            if r < 0.7:
                cp = t
            else:
                cp = rng.choice([t + 1e-9, t - 1e-9, t + 1e-3, 0.0, t - 600.0, NAN, INF, -1.0])
            no_prior = rng.choice([True, True, False])
            ok, _ = c.call(inst, f"doStep({cp!r}, {h!r}, noSetFMUStatePriorToCurrentPoint={no_prior})",
                           s.doStep, cp, h, no_prior)
            if ok:
                inst.t = cp + h
                c.stats["steps_ok"] += 1
                c.check_outputs(inst, f"doStep({cp!r}, {h!r})")
        elif kind == "goodstep":
            # a legal step (when the instance is running): wind, then doStep at its point
            self.op_wind(inst, bad=0.03)
            h = rng.choice([1800.0, 600.0, 60.0, 3600.0, 900.0, 1.0, 86400.0])
            t = inst.t if inst.t is not None else 0.0
            ok, _ = c.call(inst, f"doStep({t!r}, {h!r})", s.doStep, t, h)
            if ok:
                inst.t = t + h
                c.stats["steps_ok"] += 1
                c.check_outputs(inst, f"doStep({t!r}, {h!r})")
        elif kind == "roundtrip":
            # get, serialize, (mutate), deserialize, set, step: where corrupt blobs would bite
            ok, st = c.call(inst, f"st{len(inst.states)} = getFMUstate()", s.getFMUstate)
            if not ok:
                return self.after(inst)
            inst.states.append([st, inst.t, False])
            ok, blob = c.call(inst, f"blob{len(inst.blobs)} = serializeFMUstate(st{len(inst.states) - 1})",
                              s.serializeFMUstate, st)
            if not ok:
                return self.after(inst)
            inst.blobs.append([blob, inst.t, False])
            how, t, mutated = "intact", inst.t, False
            if rng.random() < 0.8:
                blob, how = self.mutate(blob)
                t, mutated = None, True
            c.count_mutation(how if mutated else None)
            ok, st2 = c.call(inst, f"st{len(inst.states)} = deSerializeFMUstate(blob{len(inst.blobs) - 1} {how})",
                             s.deSerializeFMUstate, blob)
            if not ok:
                return self.after(inst)
            c.stats["deserialized_mutated"] += mutated
            inst.states.append([st2, t, mutated])
            ok, _ = c.call(inst, f"setFMUstate(st{len(inst.states) - 1})", s.setFMUstate, st2)
            if not ok:
                return self.after(inst)
            c.stats["set_mutated"] += mutated
            inst.t = t
            for _ in range(rng.randint(1, 3)):
                ok, tnow = c.call(inst, "getRealStatus(fmi2LastSuccessfulTime)", s.getRealStatus, 2)
                if not ok:
                    break
                self.op_wind(inst, bad=0.0)
                h = rng.choice([1800.0, 600.0, 60.0])
                ok, _ = c.call(inst, f"doStep({tnow!r}, {h!r})", s.doStep, tnow, h)
                if not ok:
                    break
                inst.t = tnow + h
                c.stats["steps_ok"] += 1
                c.check_outputs(inst, f"doStep({tnow!r}, {h!r}) after setFMUstate(blob {how})")
        elif kind == "terminate":
            c.call(inst, "terminate()", s.terminate)
        elif kind == "reset":
            ok, _ = c.call(inst, "reset()", s.reset)
            if ok:
                inst.t = None
                if rng.random() < 0.5:
                    self.legal_start(inst)
        elif kind == "getstate":
            ok, st = c.call(inst, f"st{len(inst.states)} = getFMUstate()", s.getFMUstate)
            if ok:
                inst.states.append([st, inst.t, False])
        elif kind == "setstate":
            if inst.states:
                j = rng.randrange(len(inst.states))
                st, t, mutated = inst.states[j]
                ok, _ = c.call(inst, f"setFMUstate(st{j})" + (" # NULL (freed)" if not st else ""), s.setFMUstate, st)
                if ok:
                    inst.t = t
                    if mutated:
                        c.stats["set_mutated"] += 1
        elif kind == "freestate":
            if inst.states:
                j = rng.randrange(len(inst.states))
                c.call(inst, f"freeFMUstate(st{j})" + (" # NULL (freed)" if not inst.states[j][0] else ""),
                       s.freeFMUstate, inst.states[j][0])
        elif kind == "serialize":
            if inst.states:
                j = rng.randrange(len(inst.states))
                st = inst.states[j][0]
                ok, blob = c.call(inst, f"blob{len(inst.blobs)} = serializeFMUstate(st{j})"
                                  + (" # NULL (freed)" if not st else ""), s.serializeFMUstate, st)
                if ok:
                    inst.blobs.append([blob, inst.states[j][1], inst.states[j][2]])
        elif kind == "deserialize":
            if inst.blobs:
                j = rng.randrange(len(inst.blobs))
                blob, t, mutated = inst.blobs[j]
                how = "intact"
                if rng.random() < 0.6:
                    blob, how = self.mutate(blob)
                    t, mutated = None, True
                into = None
                if inst.states and rng.random() < 0.3:
                    into = rng.randrange(len(inst.states))
                target = f"st{into}" if into is not None else f"st{len(inst.states)}"
                c.count_mutation(how if mutated else None)
                ok, st = c.call(inst, f"{target} = deSerializeFMUstate(blob{j} {how}"
                                + (f", state=st{into})" if into is not None else ")"),
                                s.deSerializeFMUstate, blob, inst.states[into][0] if into is not None else None)
                if ok:
                    if mutated:
                        c.stats["deserialized_mutated"] += 1
                    if into is not None:
                        inst.states[into][1:] = [t, mutated]
                    else:
                        inst.states.append([st, t, mutated])
        elif kind == "debuglog":
            cats = rng.sample(CATEGORIES, rng.randint(0, 2))
            on = rng.random() < 0.5
            c.call(inst, f"setDebugLogging({on}, {cats!r})", s.setDebugLogging, on, cats)
        elif kind == "status":
            k = rng.choice([0, 1, 2, 3, 99])
            fn = rng.choice(["getRealStatus", "getBooleanStatus", "getIntegerStatus"])
            c.call(inst, f"{fn}({k})", getattr(s, fn), k)
        elif kind == "free":
            c.free(inst)
        elif kind == "new":
            if len(self.live()) < 3:
                self.new_instance()
        elif kind == "legal":
            self.legal_start(inst)
        self.after(inst)

    def after(self, inst: Inst) -> None:
        c, rng, s = self.c, self.rng, inst.s
        if inst.live and inst.errored:
            inst.errored = False
            # after any error: reset works (unless fmi2Fatal: then only freeInstance)
            if inst.fatal:
                c.free(inst)
            elif rng.random() < 0.5:
                ok, _ = c.call(inst, "reset()  # after the error", s.reset)
                if not ok:
                    c.violate("reset after an error failed", f"{inst.name}.reset()")
                inst.t = None
                if ok and rng.random() < 0.7:
                    self.legal_start(inst)


def param_cases(c: Child):
    """(parameters, steps) pairs: each parameter at and past its bounds, and
    extreme combinations; run with internal controllers and few steps."""
    tiny, huge, fmax = 5e-324, 1e300, 1.7976931348623157e308
    cases = []
    single = {
        "horizon": [1, 48, 49, 0, -1, 2**31 - 1],
        "samples": [1, 10000, 10001, 0, -5, 2**31 - 1],
        "tau": [1.0, 0.999, 1e-300, 1e9, huge, fmax],
        "r_max": [tiny, 1e-300, 1e-12, huge, fmax],
        "k1": [1e308, fmax, 1e300, 1e150, tiny],
        "k2": [1e308, fmax, 1e150],
        "k3": [1e308, fmax, 1e150],
        "v_r": [0.0, tiny, 1e308],
        "v_cap": [tiny, 1e-300, 1e308, fmax],
        "alpha": [0.0, 1.0, tiny, 1.0 - 2**-53, 1.0 + 2**-52, -0.0],
        "sigma_hh": [0.0, tiny, huge],
        "sigma_tt": [0.0, tiny, huge],
        "sigma_ht": [-huge, huge, 0.0],
        "h_start": [0.0, 150.0, 1000.0, 1e308],
        "h_max": [150.0, 200.0, 1e308],
        "h_min": [0.0, 999.0, 1000.0],
    }
    for name, values in single.items():
        for x in values:
            for ctl in (2, 3):
                cases.append(({name: x, "controller": ctl}, 3))
    both_max = {"horizon": 48, "samples": 10000}
    for ctl in (2, 3, 4):
        cases.append(({**both_max, "controller": ctl, "sensor": 3}, 2))
    cases += [
        ({"k1": 1e308, "v_r": 1e308, "controller": 2}, 3),
        ({"k1": 1e154, "k2": 1e154, "k3": 1e154, "controller": 2}, 3),
        ({"r_max": 1e-300, "tau": 1.0, "controller": 2}, 3),
        ({"r_max": huge, "tau": huge, "controller": 2}, 3),
        ({"sigma_hh": huge, "sigma_tt": huge, "sigma_ht": huge, "controller": 3, "alpha": 1.0}, 3),
        ({"sigma_hh": 0.0, "sigma_tt": 0.0, "sigma_ht": 0.0, "controller": 4}, 3),
        ({"sigma_hh": 1.0, "sigma_tt": 1.0, "sigma_ht": 1.0, "controller": 3}, 3),  # PSD boundary
        ({"v_cap": tiny, "alpha": 1.0, "controller": 3, "samples": 10000}, 2),
        ({"v_cap": 1e308, "sigma_hh": huge, "sigma_tt": huge, "controller": 2}, 3),
        ({"h_min": 500.0, "h_max": 550.0, "controller": 2, "h_start": 500.0}, 3),
        ({"alpha": 0.0, "controller": 3, "samples": 1}, 3),
        ({"horizon": 48, "samples": 1, "controller": 4, "tau": 1.0}, 3),
        ({"motion": 2, "r_max": tiny, "controller": 2}, 3),
        ({"motion": 2, "r_max": huge, "controller": 2, "tau": huge}, 3),
        ({"motion": 2, "r_max": 1e-300, "controller": 1, "h_start": 1000.0}, 3),
    ]
    return cases


def fmi3_limits(fmu3: str) -> dict:
    """The FMI 3.0 cases of the second hardening round through fmpy's
    FMU3Slave, in a child: Sigma beyond its physical bound (setter and a
    resealed state blob), one doStep over the work bound (it took 80 s), and
    a logMessage that frees the instance that is logging. Each is refused
    with a message, the instance unchanged or freed, the process alive.
    Returns counts for the summary; raises AssertionError on a violation."""
    from fmpy import extract, read_model_description
    from fmpy.fmi3 import FMU3Slave

    md = read_model_description(fmu3)
    unzipdir = extract(fmu3, unzipdir=os.environ[UNZIPDIR_ENV])
    vr = {v.name: v.valueReference for v in md.modelVariables}
    stats = {"refused": 0, "freed_in_callback": 0}

    def make(name: str, on_message=None):
        messages: list[str] = []
        s = FMU3Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName=name)

        def log(_env, _status, _category, message):
            messages.append(message.decode())
            if on_message is not None:
                on_message(s)

        s.instantiate(loggingOn=True, logMessage=log)
        return s, messages

    def refused(call, *args, **kwargs) -> None:
        try:
            call(*args, **kwargs)
        except Exception:  # fmpy raises FMICallException on fmi3Error
            stats["refused"] += 1
            return
        raise AssertionError(f"{call.__name__}{args} was accepted")

    # Sigma beyond MAX_SIGMA through fmi3SetFloat64: refused, named, unchanged.
    s, log = make("sigma")
    before = s.getFloat64([vr["sigma_hh"]])
    refused(s.setFloat64, [vr["sigma_hh"]], [1e308])
    assert any("sigma_hh = 1e308 m2/s2 is above its maximum 14400 m2/s2" in m for m in log), log
    assert s.getFloat64([vr["sigma_hh"]]) == before
    s.freeInstance()

    # A running state with sigma_hh = f64::MAX, resealed: refused, instance unchanged.
    s, log = make("blob")
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    s.setFloat64([vr["wind"]], [8.0] * 18)
    s.doStep(0.0, 1800.0)
    blob = bytes(s.serializeFMUState(s.getFMUState()))
    sigma_hh = struct.pack("<d", s.getFloat64([vr["sigma_hh"]])[0])
    assert blob.count(sigma_hh) == 1, "sigma_hh's bytes are not unique in the state"
    bad = reseal(blob.replace(sigma_hh, struct.pack("<d", sys.float_info.max)))
    values = s.getFloat64([vr["energy"], vr["altitude"], vr["time"]])
    refused(s.deserializeFMUState, bad)
    assert any("sigma_hh = 1.7976931348623157e308" in m for m in log), log
    assert s.getFloat64([vr["energy"], vr["altitude"], vr["time"]]) == values
    s.doStep(1800.0, 1800.0)  # the instance goes on
    s.freeInstance()

    # One doStep of 1,000 intervals with PI at horizon 48, samples 4629: refused
    # before any work, with the longest step that fits.
    s, log = make("budget")
    s.setInt32([vr["horizon"], vr["samples"]], [48, 4629])
    s.setInt64([vr["controller"]], [4])
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    s.setFloat64([vr["wind"]], [8.0] * 18)
    refused(s.doStep, 0.0, 1000 * 1800.0)
    assert any("MAX_STEP_WORK" in m and "split it into communication steps of at most 12 planning intervals" in m
               for m in log), log
    assert s.getFloat64([vr["time"]]) == [0.0]
    s.freeInstance()

    # A logMessage that frees the instance that is logging, during a refused
    # step. fmi3FreeInstance itself: fmpy's freeInstance also unloads the
    # library, which no FMU can survive from inside its own call.
    def free_me(slave):
        stats["freed_in_callback"] += 1
        slave.fmi3FreeInstance(slave.component)

    s, log = make("reentrant", on_message=free_me)
    refused(s.doStep, 0.0, 1800.0)  # in Instantiated: "Illegal call sequence", logged
    assert len(log) == 1 and "Illegal call sequence" in log[0], log
    refused(s.terminate)  # the freed handle is refused without a message
    assert len(log) == 1, log
    s.freeLibrary()
    return stats


def child_main(argv: list[str]) -> None:
    import resource

    resource.setrlimit(resource.RLIMIT_AS, (CHILD_MEMORY_BYTES, CHILD_MEMORY_BYTES))
    mode, fmu = argv[0], argv[1]
    if mode == "fmi3limits":
        print("DONE " + json.dumps({"stats": fmi3_limits(fmu), "violations": 0}), flush=True)
        return
    c = Child(fmu)
    if mode == "random":
        c.run_random(int(argv[2]), int(argv[3]), int(argv[4]))
    elif mode == "params":
        c.run_params()
    elif mode == "hugestep":
        c.run_hugestep()
    elif mode == "blobs":
        c.run_blobs(int(argv[2]))
    else:
        raise SystemExit(f"unknown mode {mode}")
    c.emit("DONE " + json.dumps({"stats": c.stats, "violations": len(c.violations)}))


# =====================================================================
# parent side (pytest)
# =====================================================================


def run_child(fmu: str, *args: str, timeout: float = CHILD_TIMEOUT_S, seq_timeout: float | None = None):
    """Runs a child; kills it when it runs longer than ``timeout`` in all or
    ``seq_timeout`` in one begun sequence (a hang). Returns (stdout, stderr,
    returncode or None, hung)."""
    cmd = [sys.executable, __file__, args[0], fmu, *args[1:]]
    with tempfile.TemporaryFile("w+") as errf, tempfile.TemporaryDirectory(prefix="awefuzz") as unzipdir:
        env = {**os.environ, "PYTHONUNBUFFERED": "1", "PYTHONFAULTHANDLER": "1", UNZIPDIR_ENV: unzipdir}
        p = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=errf, text=True, env=env)
        lines: list[str] = []
        # start of the running sequence; None until the first one begins, so
        # that the child's start-up (imports, unzipping, which a loaded
        # machine slows) counts against ``timeout`` only, not ``seq_timeout``
        began: list[float | None] = [None]

        def read():
            for line in p.stdout:
                if line.startswith("BEGIN "):
                    began[0] = time.monotonic()
                lines.append(line)

        reader = threading.Thread(target=read, daemon=True)
        reader.start()
        t0 = time.monotonic()
        hung = False
        while p.poll() is None:
            now = time.monotonic()
            seq_hung = seq_timeout is not None and began[0] is not None and now - began[0] > seq_timeout
            if now - t0 > timeout or seq_hung:
                p.kill()
                hung = True
                break
            time.sleep(0.02)
        p.wait()
        reader.join(5.0)
        errf.seek(0)
        err = errf.read()
    return "".join(lines), err, (None if hung else p.returncode), hung


def last_sequence(out: str) -> tuple[str, list[str]]:
    """The sequence that was running when the child stopped, and its calls."""
    label, ops = "?", []
    for line in out.splitlines():
        if line.startswith("BEGIN "):
            label, ops = line[6:], []
        elif line.startswith("OP "):
            ops.append(line[3:])
        elif line.startswith("END "):
            label, ops = "(between sequences)", []
    return label, ops


def death(out: str, err: str, rc, hung: bool, timeout: float) -> str | None:
    """Why the child stopped abnormally (None if it exited with 0), with the
    sequence that was running and its calls."""
    if not hung and rc == 0:
        return None
    label, ops = last_sequence(out)
    if hung:
        how = f"hung (no exit within {timeout:g} s)"
    elif rc < 0:
        how = f"died with signal {-rc} ({signal.Signals(-rc).name})"
    else:
        how = f"exited with {rc}"
    tail = "\n".join(ln for ln in err.splitlines() if not ln.lstrip()[:1].isdigit() and "at " not in ln[:12])
    return (
        f"the child process {how} in sequence {label}; its calls (the last one did it):\n  "
        + "\n  ".join(ops[-60:])
        + f"\nstderr (without backtrace):\n{tail[-2000:]}"
    )


def violations(out: str) -> list[dict]:
    return [json.loads(line[5:]) for line in out.splitlines() if line.startswith("VIOL ")]


def summary(out: str) -> dict | None:
    done = [json.loads(line[5:]) for line in out.splitlines() if line.startswith("DONE ")]
    return done[-1]["stats"] if done else None


def report(what: str, deaths: list[str], viols: list[dict]) -> None:
    """Fails with every crash or hang and each kind of violation's first reproducer."""
    if not deaths and not viols:
        return
    lines = [f"{what}: {len(deaths)} crashed or hung child processes, {len(viols)} property violations"]
    if deaths:
        lines.append("- crashes and hangs: " + "; ".join(d.split(";")[0] for d in deaths)[:3000])
    kinds: dict[str, list[dict]] = {}
    for v in viols:
        kinds.setdefault(v["kind"], []).append(v)
    for kind, vs in kinds.items():
        lines.append(f"- {kind}: {len(vs)}, in sequences {', '.join(sorted({v['seq'] for v in vs}))[:600]}")
        for v in vs[:12]:
            lines.append(f"    {v['seq']}: {v['detail'][:300]}")
    for d in deaths:
        lines.append("\n" + d)
    for kind, vs in kinds.items():
        lines.append(f"\nreproducer of '{kind}', sequence {vs[0]['seq']}:\n  " + "\n  ".join(vs[0]["ops"][-40:]))
    pytest.fail("\n".join(lines), pytrace=False)


def check_child(out: str, err: str, rc, hung: bool, what: str, timeout: float = CHILD_TIMEOUT_S) -> dict:
    """Fails on a crash, a hang or a property violation; returns the child's summary."""
    d = death(out, err, rc, hung, timeout)
    report(what, [d] if d else [], violations(out))
    stats = summary(out)
    assert stats is not None, f"{what}: the child printed no summary\nstderr:\n{err[-3000:]}"
    return stats


def run_resumable(fmu: str, what: str, args, label_prefix: str, budget_s: float, seq_timeout: float):
    """Runs a child; after a crash or a hang in one sequence (or case), runs
    the rest in a new child, so that one report lists every crashing
    sequence. Stops resuming after ``budget_s``. Returns (deaths, violations,
    summed stats, unfinished note)."""
    deaths, viols, stats = [], [], {}
    start, t0, note = 0, time.monotonic(), ""
    while True:
        out, err, rc, hung = run_child(fmu, *args(start), seq_timeout=seq_timeout)
        viols += violations(out)
        for k, v in (summary(out) or {}).items():
            stats[k] = stats.get(k, 0) + v
        d = death(out, err, rc, hung, seq_timeout if hung else CHILD_TIMEOUT_S)
        if d is None:
            break
        deaths.append(d)
        label, _ = last_sequence(out)
        if not label.startswith(label_prefix):
            break
        start = int(label.rsplit(":", 1)[1]) + 1
        if time.monotonic() - t0 > budget_s:
            note = f" (stopped resuming after {budget_s:g} s, at sequence {label_prefix}{start})"
            break
    return deaths, viols, stats, note


@pytest.mark.parametrize("seed", SEEDS)
def test_random_call_sequences(fmu, seed):
    """SEQUENCES_PER_CHILD sequences of one seed in one child (resumed in a
    new child after a crash or hang)."""
    deaths, viols, stats, note = run_resumable(
        fmu, f"seed {seed}", lambda start: ("random", str(seed), str(start), str(SEQUENCES_PER_CHILD)),
        f"{seed}:", budget_s=60.0, seq_timeout=20.0,
    )
    report(f"seed {seed}{note}", deaths, viols)
    # the sequences reached deep states, not only early refusals: steps, and
    # corrupted blobs offered to deSerializeFMUstate, some resealed so that
    # they pass the checksum and meet the field checks
    assert stats["steps_ok"] >= 50 and stats["mutated_tried"] >= 10 and stats["resealed_tried"] >= 3, stats
    assert stats["errors"] >= 200 and stats["ok"] >= 1000, stats


def test_corrupted_state_blobs_are_refused_or_harmless(fmu):
    """A serialized state after two intervals (internal EE, remote sensors),
    corrupted one way per case: every machine-state byte value of note, NaN
    written over 8 bytes at every offset, 0xff at every byte, truncations,
    one byte appended. Each case: deserialize, set, step from the restored
    time; every call returns or raises with a logged message, outputs after
    a successful step are finite, and reset then works."""
    deaths, viols, stats, note = run_resumable(
        fmu, "blobs", lambda start: ("blobs", str(start)), "blobs:", budget_s=40.0, seq_timeout=20.0
    )
    report(f"corrupted state blobs{note}", deaths, viols)
    assert stats["deserialized_mutated"] >= 1 and stats["steps_ok"] >= 1, stats


def test_extreme_parameters_give_finite_outputs_or_a_logged_error(fmu):
    stats = check_child(*run_child(fmu, "params"), "extreme parameters")
    assert stats.get("param_cases_accepted", 0) >= 20 and stats.get("param_cases_refused", 0) >= 10, stats


def test_huge_finite_step_returns(fmu):
    """doStep(0, 1e300): a finite step of ~5e296 planning intervals must return
    (fmi2OK with finite outputs, or a logged error) rather than run forever.
    Each of the three cases has 30 s from its BEGIN line (a refused step
    takes milliseconds; the bound is for a busy machine, not for the step);
    the child's start-up (imports, unzipping), which a loaded machine slows,
    counts against the whole child's timeout only."""
    out, err, rc, hung = run_child(fmu, "hugestep", seq_timeout=30.0)
    check_child(out, err, rc, hung, "huge step", timeout=30.0)


def test_fmi3_sigma_bounds_step_budget_and_a_log_message_that_frees(fmu3):
    """The FMI 3.0 cases of the second hardening round (see `fmi3_limits`),
    in a child so that a crash is reported, not suffered."""
    stats = check_child(*run_child(fmu3, "fmi3limits"), "FMI 3.0 limits")
    assert stats == {"refused": 5, "freed_in_callback": 1}, stats


if __name__ == "__main__":
    sys.path.insert(0, str(Path(__file__).resolve().parent))
    child_main(sys.argv[1:])

"""Helpers shared by the FMU tests (a plain module, importable from any test
folder): paths, wind fields, a `run` helper that drives the FMU through fmpy's
simulate_fmu with the wind (and setpoint) as held, discrete inputs, an
FMU2Slave wrapper, and the FMU messages collected by the process-wide logger
of `awe_mosaik.fmilog`.

fmpy formats FMU messages through one native proxy that forwards to a single
global Python callback (fmpy/logging); a callback created per
simulate_fmu(logger=...) call dies with that call and leaves the proxy
dangling. So the tests never pass `logger=`: every instance's messages reach
awe_mosaik.fmilog's one callback, which hands them to the instance's own log
(Slave.log) and to MESSAGES (every instance, for simulate_fmu runs)."""

import os
import threading
from pathlib import Path

import numpy as np
from fmpy import simulate_fmu

import awe
from awe_mosaik import fmilog
from awe_mosaik.record import fmu_inputs

ROOT = Path(__file__).resolve().parent.parent
FMU = ROOT / "target" / "fmu" / "AweTurbine.fmu"
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
TAU = 1800.0
GATES = 18
HEIGHTS = 150.0 + 50.0 * np.arange(GATES)
WIND = [f"wind[{i + 1}]" for i in range(GATES)]
# Per-interval outputs compared between runs.
INTERVAL_OUTPUTS = ["altitude", "net_power", "p1", "p2", "p3", "hub_wind", "move", "moves", "interval"]


def record_wind(path, heights=HEIGHTS):
    """A record's wind at the given gates (intervals x gates, m/s), read by
    the planner's own reader (`awe.read_record`), so the FMU sees exactly the
    values `awe run` reads."""
    rec = awe.read_record(str(path))
    gates = list(rec.gates_m)
    return rec.speeds[:, [gates.index(h) for h in heights]]


def synthetic_wind(intervals, seed=7):
    """A deterministic wind field (intervals x 18 gates, m/s): shear, a
    diurnal cycle and noise, clipped at 0."""
    rng = np.random.default_rng(seed)
    k = np.arange(intervals)[:, None]
    base = 4.0 + 6.0 * (HEIGHTS[None, :] / 1000.0) ** 0.3
    diurnal = 2.5 * np.sin(2 * np.pi * k / 48.0 + HEIGHTS[None, :] / 400.0)
    # a random walk in time, mostly shared across gates (wind profiles are smooth in height)
    shared = rng.normal(0.0, 0.5, size=(intervals, 1))
    local = rng.normal(0.0, 0.15, size=(intervals, GATES))
    noise = np.cumsum(shared + local, axis=0) * 0.3
    return np.clip(base + diurnal + noise, 0.0, None)


def zigzag_setpoint(intervals):
    """An external altitude schedule that moves often and within the rate limit."""
    # a fast zigzag over 7 gates riding on a slow triangle wave over 10 more:
    # every move is at most 5 gates (250 m), within r_max * tau = 300 m
    slow = [10 - abs((k // 20) % 20 - 10) for k in range(intervals)]
    gates = [(3 * k) % 7 + s for k, s in zip(range(intervals), slow)]
    return HEIGHTS[np.clip(gates, 0, GATES - 1)]


def inputs(wind, setpoint=None):
    """fmpy input signals: one row per interval start, held over the interval
    (the inputs have variability="discrete", so fmpy does not interpolate)."""
    return fmu_inputs(wind, TAU, setpoint)


def run(fmu, wind, setpoint=None, step=TAU, start_values=None, output=None, **kw):
    """Simulates the whole record through simulate_fmu; returns fmpy's result."""
    outputs = output or (INTERVAL_OUTPUTS + ["energy", "planned_altitude"])
    return simulate_fmu(
        fmu,
        start_time=0.0,
        stop_time=TAU * wind.shape[0],
        output_interval=step,
        input=inputs(wind, setpoint),
        start_values=start_values or {},
        output=outputs,
        **kw,
    )


def per_interval(result, start=0.0):
    """The rows at the end of each interval (they describe that interval)."""
    t = result["time"]
    ends = np.isclose(np.mod(t, TAU), 0.0) & (t > start)
    return result[ends]


# Every FMU message of the process: (instance name, status, message).
MESSAGES = []
_MESSAGES_LOCK = threading.Lock()


def _collect(name, status, _category, message):
    with _MESSAGES_LOCK:
        MESSAGES.append((name, status, message))
    print(f"[{fmilog.label(status)}] {name}: {message}")  # shown by pytest on failure


fmilog.add_listener(_collect)


class LogCollector:
    """The FMU messages logged after its creation (optionally of one instance)."""

    def __init__(self, instance=None):
        self.start = len(MESSAGES)
        self.instance = instance

    @property
    def messages(self):
        return [(st, m) for name, st, m in MESSAGES[self.start :] if self.instance in (None, name)]

    def text(self):
        return "\n".join(m for _, m in self.messages)


class Slave:
    """An FMU2Slave with the FMU's messages collected and values by name."""

    def __init__(self, unzipdir, model_description, name="slave"):
        from fmpy.fmi2 import FMU2Slave

        #: this instance's messages (status, category, message), by the session logger
        self.log = fmilog.claim(name)
        name = self.log.name
        self.vr = {v.name: v.valueReference for v in model_description.modelVariables}
        self.type = {v.name: v.type for v in model_description.modelVariables}
        self.fmu = FMU2Slave(
            guid=model_description.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        self.fmu.instantiate(callbacks=fmilog.callbacks())
        self.freed = False
        self.time = 0.0

    def init(self, start_values=None, stop_time=None):
        self.fmu.setupExperiment(startTime=0.0, stopTime=stop_time)
        self.fmu.enterInitializationMode()
        for name, value in (start_values or {}).items():
            self.set(name, value)
        self.fmu.exitInitializationMode()
        self.time = 0.0

    def set(self, name, value):
        vr = [self.vr[name]]
        if self.type[name] == "Real":
            self.fmu.setReal(vr, [float(value)])
        else:
            self.fmu.setInteger(vr, [int(value)])

    def set_wind(self, row, setpoint=None):
        self.fmu.setReal([self.vr[n] for n in WIND], [float(x) for x in row])
        if setpoint is not None:
            self.set("altitude_setpoint", setpoint)

    def get(self, name):
        vr = [self.vr[name]]
        t = self.type[name]
        if t == "Real":
            return self.fmu.getReal(vr)[0]
        if t == "Boolean":
            return self.fmu.getBoolean(vr)[0]
        return self.fmu.getInteger(vr)[0]

    def step(self, h):
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def interval(self, row, setpoint=None, step=TAU):
        """One interval with its wind; returns the per-interval outputs."""
        self.set_wind(row, setpoint)
        for _ in range(int(round(TAU / step))):
            self.step(step)
        return tuple(self.get(n) for n in INTERVAL_OUTPUTS + ["energy"])

    def free(self):
        """fmi2FreeInstance once (idempotent), then unregisters the log."""
        if self.freed:
            return
        self.freed = True
        try:
            self.fmu.freeInstance()
        finally:
            self.log.release()

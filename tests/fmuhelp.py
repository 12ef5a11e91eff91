"""Helpers shared by the FMU tests (a plain module, importable from any test
folder): paths, wind fields, a `run` helper that drives the FMU through fmpy's
simulate_fmu with the wind (and setpoint) as held, discrete inputs, an
FMU2Slave wrapper, and the FMU messages collected by the process-wide logger
of `awe_grid.fmilog`.

fmpy formats FMU messages through one native proxy that forwards to a single
global Python callback (fmpy/logging); a callback created per
simulate_fmu(logger=...) call dies with that call and leaves the proxy
dangling. So the tests never pass `logger=`: every instance's messages reach
awe_grid.fmilog's one callback, which hands them to the instance's own log
(Slave.log) and to MESSAGES (every instance, for simulate_fmu runs)."""

import csv
import datetime
import os
import re
import subprocess
import threading
from pathlib import Path

import numpy as np

import awe
import awe.fmu
from awe.fmu import simulate_fmu
from awe_grid import fmilog
from awe_grid.record import fmu_inputs

ROOT = Path(__file__).resolve().parent.parent
# The FMUs under test: target/fmu/ (scripts/package-fmu), or the folder
# AWE_FMU_DIR names (scripts/dist runs the FMU tests on its release FMUs).
FMU_DIR = Path(os.environ.get("AWE_FMU_DIR", ROOT / "target" / "fmu"))
FMU = FMU_DIR / "AweTurbine.fmu"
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
        elif self.type[name] == "String":
            self.fmu.setString(vr, [str(value)])
        elif self.type[name] == "Boolean":
            self.fmu.setBoolean(vr, [bool(value)])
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
        if t == "String":
            return self.fmu.getString(vr)[0].decode()
        if t == "Boolean":
            return self.fmu.getBoolean(vr)[0]
        return self.fmu.getInteger(vr)[0]

    def step(self, h: float) -> None:
        """One fmi3DoStep of `h` seconds."""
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


def state_continues_exactly(a: Slave, fresh: Slave, rest, at: float) -> tuple:
    """Saves `a`'s FMI 2.0 state, then flies ``rest(slave)`` (what follows,
    returning a list or an array) three ways: straight on from `a`, from
    the state set back into `a`, and from the serialized state restored
    into `fresh` (never initialized), each from time `at`. Asserts the
    three equal bit for bit; returns ``(straight, blob)``."""
    same = lambda x: x.tobytes() if isinstance(x, np.ndarray) else x  # noqa: E731
    state = a.fmu.getFMUstate()
    blob = a.fmu.serializeFMUstate(state)
    straight = rest(a)
    a.fmu.setFMUstate(state)
    a.time = at
    assert same(rest(a)) == same(straight)
    a.fmu.freeFMUstate(state)
    st = fresh.fmu.deSerializeFMUstate(blob)
    fresh.fmu.setFMUstate(st)
    fresh.fmu.freeFMUstate(st)
    fresh.time = at
    assert same(rest(fresh)) == same(straight)
    return straight, blob


# ---------------------------------------------------------------------------
# FMI 3.0: AweTurbine-fmi3.fmu beside FMU, the same model with arrays.
# ---------------------------------------------------------------------------

FMU3 = FMU_DIR / "AweTurbine-fmi3.fmu"


# generationDateAndTime of a source tree without git (fmu/src/xml.rs)
FALLBACK_GENERATION_DATE = "2026-01-01T00:00:00Z"


def commit_date() -> str:
    """The FMUs' expected generationDateAndTime: SOURCE_DATE_EPOCH when set,
    else the committer date of HEAD in UTC (git's own %ct, formatted here,
    independently of the packager), else the fixed fallback."""
    epoch = os.environ.get("SOURCE_DATE_EPOCH")
    if epoch is None:
        try:
            out = subprocess.run(
                ["git", "-C", str(ROOT), "log", "-1", "--format=%ct"], capture_output=True, text=True, check=True
            ).stdout.strip()
        except (OSError, subprocess.CalledProcessError):
            return FALLBACK_GENERATION_DATE
        epoch = out
    return datetime.datetime.fromtimestamp(int(epoch), datetime.timezone.utc).strftime("%Y-%m-%dT%H:%M:%SZ")


def undated(description: str) -> str:
    """A packaged model description without its generationDateAndTime: the
    committed (generated) one, which carries no date, so that it stays the
    same from commit to commit."""
    return re.sub(r' generationDateAndTime="[^"]*"', "", description, count=1)


def generation_date(description: str) -> str | None:
    m = re.search(r' generationDateAndTime="([^"]*)"', description)
    return m.group(1) if m else None
#: The per-gate rows, arrays of GATES elements in FMI 3 (scalars name[i] in FMI 2).
ARRAYS = ["gate_height", "wind", "reading", "forecast_mean", "forecast_std", "observed"]
#: Every output of the model.
ALL_OUTPUTS = INTERVAL_OUTPUTS + ["energy", "planned_altitude", "reading", "forecast_mean", "forecast_std", "observed"]


def fmi2_names(names: list[str]) -> list[str]:
    """The FMI 2 variable names of FMI 3 names.

    Parameters
    ----------
    names : list of str
        FMI 3 variable names; an array becomes its GATES scalars ``name[i]``.

    Returns
    -------
    list of str
        The FMI 2 names, arrays first.
    """
    return [f"{n}[{i + 1}]" for n in names if n in ARRAYS for i in range(GATES)] + [n for n in names if n not in ARRAYS]


def run3(
    fmu3: str,
    wind: np.ndarray,
    setpoint: np.ndarray | None = None,
    step: float = TAU,
    start_values: dict | None = None,
    output: list[str] | None = None,
    **kw,
) -> np.ndarray:
    """Simulates the whole record through simulate_fmu on the FMI 3 FMU.

    fmpy 0.3.32's input table cannot hold array inputs, so the wind array
    and the setpoint are set as fmpy would hold them, by the package's
    ``awe.fmu.feeder``: the values of interval 0 as start values, then those
    of each interval from the step_finished callback.

    Parameters
    ----------
    fmu3 : str
        Path of the FMI 3 FMU.
    wind : numpy.ndarray
        Wind (intervals x GATES, m/s), one row per interval.
    setpoint : numpy.ndarray, optional
        External altitude setpoint per interval (m).
    step : float
        Communication step (s).
    start_values : dict, optional
        Parameters by name.
    output : list of str, optional
        Outputs to record (default: every output).
    **kw
        Passed on to simulate_fmu.

    Returns
    -------
    numpy.ndarray
        fmpy's result, arrays as (rows, GATES) fields.
    """
    fields = [("time", np.float64), ("wind", np.float64, (wind.shape[1],))]
    if setpoint is not None:
        fields.append(("altitude_setpoint", np.float64))
    table = np.zeros(wind.shape[0], dtype=fields)
    table["time"] = TAU * np.arange(wind.shape[0])
    table["wind"] = wind
    sv = dict(start_values or {})
    sv["wind"] = list(map(float, wind[0]))
    if setpoint is not None:
        table["altitude_setpoint"] = setpoint
        sv["altitude_setpoint"] = float(setpoint[0])
    return simulate_fmu(
        fmu3,
        start_time=0.0,
        stop_time=TAU * wind.shape[0],
        output_interval=step,
        start_values=sv,
        output=output or ALL_OUTPUTS,
        step_finished=awe.fmu.feeder(table, TAU),
        **kw,
    )


def columns(result: np.ndarray, names: list[str]) -> dict[str, np.ndarray]:
    """Each output of `names` as scalar columns, from an FMI 2 or FMI 3 result.

    Parameters
    ----------
    result : numpy.ndarray
        A simulate_fmu result.
    names : list of str
        FMI 3 output names.

    Returns
    -------
    dict of str to numpy.ndarray
        Columns by FMI 2 name (``name`` or ``name[i]``).
    """
    out = {}
    for n in names:
        if n in ARRAYS and n in result.dtype.names:
            for i in range(GATES):
                out[f"{n}[{i + 1}]"] = result[n][:, i]
        elif n in ARRAYS:
            for i in range(GATES):
                out[f"{n}[{i + 1}]"] = result[f"{n}[{i + 1}]"]
        else:
            out[n] = result[n]
    return out


class Slave3:
    """An FMU3Slave with its own messages and values by name (arrays whole).

    Parameters
    ----------
    unzipdir : str
        The extracted FMI 3 FMU.
    model_description : fmpy.model_description.ModelDescription
        Its model description.
    name : str
        Instance name.
    """

    def __init__(self, unzipdir: str, model_description, name: str = "slave3") -> None:
        from fmpy.fmi3 import FMU3Slave

        #: this instance's messages (status, message)
        self.messages = []

        def log(_env, status, _category, message):
            self.messages.append((status, message.decode()))
            print(f"[{fmilog.label(status)}] {name}: {message.decode()}")  # shown by pytest on failure

        self.var = {v.name: v for v in model_description.modelVariables}
        self.fmu = FMU3Slave(
            guid=model_description.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=model_description.coSimulation.modelIdentifier,
            instanceName=name,
        )
        # loggingOn = false, fmusim's default: the FMU logs its warnings and
        # errors all the same (the tests read the reasons from them), only
        # its debug messages wait for loggingOn
        self.fmu.instantiate(loggingOn=False, logMessage=log)
        self.freed = False
        self.time = 0.0

    def text(self) -> str:
        """Every message of this instance, one per line."""
        return "\n".join(m for _, m in self.messages)

    def _accessor(self, name: str):
        v = self.var[name]
        return "Int64" if v.type == "Enumeration" else v.type, v

    def init(self, start_values: dict | None = None, stop_time: float | None = None) -> None:
        """Sets `start_values` in Instantiated, then initializes at t = 0."""
        for name, value in (start_values or {}).items():
            self.set(name, value)
        self.fmu.enterInitializationMode(startTime=0.0, stopTime=stop_time)
        self.fmu.exitInitializationMode()
        self.time = 0.0

    def set(self, name: str, value) -> None:
        """Sets a variable (an array from a sequence)."""
        ty, v = self._accessor(name)
        values = list(np.atleast_1d(value))
        getattr(self.fmu, "set" + ty)([v.valueReference], values)

    def get(self, name: str):
        """A variable's value (a tuple for arrays)."""
        ty, v = self._accessor(name)
        n = int(np.prod(v.shape)) if v.shape else 1
        values = getattr(self.fmu, "get" + ty)([v.valueReference], nValues=n)
        return tuple(values) if v.shape else values[0]

    def step(self, h: float) -> None:
        """One fmi3DoStep of `h` seconds."""
        self.fmu.doStep(currentCommunicationPoint=self.time, communicationStepSize=h)
        self.time += h

    def interval(self, row, setpoint: float | None = None, step: float = TAU) -> tuple:
        """One interval with its wind; returns every output."""
        self.set("wind", [float(x) for x in row])
        if setpoint is not None:
            self.set("altitude_setpoint", float(setpoint))
        for _ in range(int(round(TAU / step))):
            self.step(step)
        return tuple(self.get(n) for n in ALL_OUTPUTS)

    def free(self) -> None:
        """fmi3FreeInstance once (idempotent)."""
        if not self.freed:
            self.freed = True
            self.fmu.freeInstance()


def trajectory(awe, tmp_path, *args):
    """`awe run ARGS --trajectory`: its columns by name (time left out)."""
    path = tmp_path / "trajectory.csv"
    subprocess.check_call([awe, "run", *args, "--trajectory", str(path)])
    with open(path) as f:
        rows = list(csv.reader(f))
    assert rows[0] == ["k", "time", "altitude_m", "move_km", "wind_m_s", "p1_kw", "p2_kw", "p3_kw", "net_kw"]
    cols = {name: np.array([float(r[j]) for r in rows[1:]]) for j, name in enumerate(rows[0]) if name != "time"}
    return cols


def assert_rel(got, want, rtol=1e-9):
    """The cross-check's tolerance (DESIGN.md: energy 1e-9 relative): the
    FMU and the season simulator sum the same terms in a different order."""
    np.testing.assert_allclose(got, want, rtol=rtol, atol=rtol * np.max(np.abs(want)))

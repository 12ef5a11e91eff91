"""Starts and supervises the HELICS federation: the broker and the three
federates (wind, turbine, grid), each its own process.

:class:`FederationConfig` holds the scenario; :meth:`FederationConfig.validate`
checks all of it (record, FMU and its parameters, the step against ``tau``,
the bus) *before* any process starts and returns the :class:`Plan` the
processes are configured from. :func:`run_federation` then starts
``helics_broker`` (the binary the ``helics`` wheel ships, on a free local port
unless one is given), waits until it listens, starts the federates
(``python -m awe_grid.helics.wind|turbine|feeder --config FILE.json``), and waits
for all of them:

- every federate exits 0 and the broker ends: done;
- a federate exits non-zero, or the broker ends (it does right after a
  federate's global error, before that federate has exited): the others
  are waited for until they have stopped on their own (the failing one
  raised a HELICS global error), every process still running is then
  killed, and :class:`FederateFailed` names the federate that failed (exit
  code :data:`~awe_grid.helics.common.EXIT_FAILED`; the others exit with
  :data:`~awe_grid.helics.common.EXIT_ABORTED`), with the end of its log. The
  wait ends when they have: a deadline (:data:`GRACE_S` while the broker
  runs, :data:`STOP_S` after) only guards against one that does not;
- the broker exits first with no federate failing, or ``timeout_s`` passes:
  everything is killed, :class:`FederateFailed` (``"broker"``) or
  :class:`FederationTimeout`.

Whatever happens, nothing started here outlives :func:`run_federation`: each
process runs in its own session and is killed with its process group, then
reaped (a ``finally`` clause). As a second guard the broker is told
``--maxcosimduration``, so it ends the federation by itself should the runner
be killed.
"""

from __future__ import annotations

import json
import math
import os
import signal
import socket
import subprocess
import sys
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Callable, Mapping

from ..errors import ConfigError
from ..fmu import FmuDescription
from ..network import DEFAULT_BUS, feeder_of
from ..paths import default_fmu_path, default_record_path
from ..record import Record, read_record
from ..settings import check_hours, check_out_dir, check_step, check_timeout
from ..turbine import tau_of, turbine_scalars
from ..voltwatt import IEEE1547_POINTS, VOLT_WATT_TIMINGS, VoltWatt, VoltWattCurve, rated_power_kw
from .common import EXIT_ABORTED, EXIT_FAILED

#: The federates, in start order: name -> module run as ``python -m``.
FEDERATES = {"wind": "awe_grid.helics.wind", "turbine": "awe_grid.helics.turbine", "grid": "awe_grid.helics.feeder"}
#: Core types accepted (tcp_ss: one listening socket, the broker's; the cores only connect out).
CORE_TYPES = ("tcp_ss", "tcp", "zmq", "zmq_ss")
#: How long the federates may take to stop by themselves after a failure
#: while the broker still runs (s): a federate that failed before it joined
#: raised no global error, and the others wait for it in the broker for ever.
GRACE_S = 10.0
#: How long the federates may take to stop once the broker has ended (s):
#: they have nothing left to wait for, so this deadline is only a guard, and
#: generous, since a loaded machine stretches a Python process's exit (after
#: a global error it still disconnects and frees its federate) to seconds.
STOP_S = 120.0


class FederationError(RuntimeError):
    """The federation did not complete; :attr:`pids` are the processes it had started (all ended)."""

    def __init__(self, message: str, pids: Mapping[str, int]):
        super().__init__(message)
        self.pids = dict(pids)


class FederateFailed(FederationError):
    """A federate (or the broker) exited with an error.

    Attributes
    ----------
    federate
        The name of the process that failed: ``wind``, ``turbine``, ``grid`` or ``broker``.
    returncode
        Its exit code.
    log
        The path of its log (stdout and stderr).
    """

    def __init__(self, federate: str, returncode: int, log: Path, detail: str, pids: Mapping[str, int]):
        super().__init__(
            f"HELICS federate '{federate}' failed (exit code {returncode}): {detail or 'no message'} "
            f"[log: {log}]; the federation was stopped",
            pids,
        )
        self.federate = federate
        self.returncode = returncode
        self.log = log


class FederationTimeout(FederationError):
    """The federation ran longer than ``timeout_s``; every process was killed."""


@dataclass(frozen=True)
class FederationConfig:
    """One run of the federation.

    Parameters
    ----------
    out
        Output directory (federate CSVs, configurations and logs).
    hours
        Simulated hours from the record interval ``record_start``; a whole
        number of steps.
    step_s
        The communication step (s) of the turbine and the grid; it must divide
        the FMU's ``tau``.
    bus
        The CIGRE LV bus of the turbine.
    record, fmu
        Wind record and FMU (defaults: ``$AWE_RECORD`` /
        ``planner/data/default_record.csv``, ``$AWE_FMU`` / ``target/fmu/AweTurbine.fmu``).
    record_start
        First record interval.
    turbine_params
        FMU parameters (model-description names), on top of the remote
        sensor and the internal expected-energy controller; ``gate_height``
        comes from the record and Sigma is estimated from it unless given.
    core_type
        HELICS core type, one of :data:`CORE_TYPES`.
    broker_port
        The broker's port; None picks a free one per run.
    timeout_s
        Wall-clock limit of the whole run.
    feeder
        ``cigre_lv`` or ``weak`` (:func:`awe_grid.network.weak_feeder`).
    volt_watt, volt_watt_points
        ``off``, or ``aware`` / ``blind``: the grid runs the volt-watt
        controller (:class:`awe_grid.voltwatt.VoltWatt`, curve
        ``volt_watt_points``) and the FMU plans cap-aware or cap-blind.
    volt_watt_timing
        One of :data:`awe_grid.voltwatt.VOLT_WATT_TIMINGS`: ``settled`` (the
        default), turbine and grid iterate at each epoch to the settled cap
        (iterative time requests); ``next``, the cap of a power flow reaches
        the turbine one step later (METHOD.md 14 as written).
    """

    out: Path = Path("out/helics")
    hours: float = 48.0
    step_s: float = 600.0
    bus: str = DEFAULT_BUS
    record: Path | None = None
    fmu: Path | None = None
    record_start: int = 0
    turbine_params: Mapping[str, Any] = field(default_factory=dict)
    core_type: str = "tcp_ss"
    broker_port: int | None = None
    timeout_s: float = 600.0
    feeder: str = "cigre_lv"
    volt_watt: str = "off"
    volt_watt_points: tuple = IEEE1547_POINTS
    volt_watt_timing: str = "settled"

    def validate(self) -> "Plan":
        """Checks the whole configuration; nothing is started.

        Raises
        ------
        ConfigError
            Naming the bad setting and its limit: a step that does not divide
            ``tau``, hours that are not a whole number of steps or run past the
            record, a missing record or FMU, bad FMU parameters, an unknown bus
            or core type, a bad port or timeout.
        """
        if isinstance(self.step_s, bool) or not isinstance(self.step_s, (int, float)) or not self.step_s > 0:
            raise ConfigError(f"step_s = {self.step_s!r}: a positive number of seconds is required")
        check_out_dir("out =", self.out)
        if self.core_type not in CORE_TYPES:
            raise ConfigError(f"core_type {self.core_type!r}: use one of {', '.join(CORE_TYPES)}")
        if self.broker_port is not None and not (isinstance(self.broker_port, int) and 1024 <= self.broker_port <= 65535):
            raise ConfigError(f"broker_port = {self.broker_port!r}: a port in 1024..65535 (or None for a free one)")
        check_timeout("timeout_s =", self.timeout_s)
        record_path = Path(self.record) if self.record is not None else default_record_path()
        fmu_path = Path(self.fmu) if self.fmu is not None else default_fmu_path()
        record = read_record(record_path)
        desc = FmuDescription(fmu_path)
        if self.volt_watt not in ("off", "aware", "blind"):
            raise ConfigError(f"volt_watt = {self.volt_watt!r}: use off, aware or blind")
        if self.volt_watt_timing not in VOLT_WATT_TIMINGS:
            raise ConfigError(f"volt_watt_timing = {self.volt_watt_timing!r}: use one of {', '.join(VOLT_WATT_TIMINGS)}")
        curve = VoltWattCurve(tuple(self.volt_watt_points))
        params = {"sensor": "remote", "controller": "expected_energy", **dict(self.turbine_params)}
        if self.volt_watt != "off":
            params["cap_blind"] = self.volt_watt == "blind"
        scalars = turbine_scalars(desc, params, record)
        tau = tau_of(desc, scalars)
        check_step(float(self.step_s), tau, f"HELICS time step of {self.step_s:g} s")
        if not math.isclose(record.interval_s, tau):
            raise ConfigError(
                f"wind record {record.path} has {record.interval_s:g} s intervals but tau = {tau:g} s; "
                "they must be equal (resample the record first)"
            )
        if isinstance(self.record_start, bool) or not isinstance(self.record_start, int) or self.record_start < 0:
            raise ConfigError(f"record_start = {self.record_start!r}: a non-negative integer (record interval) is required")
        steps, intervals = check_hours(
            "hours =", self.hours, float(self.step_s), tau, len(record), record.path, self.record_start
        )
        bus_name = feeder_of(self.feeder, self.bus).bus_name  # unknown feeder or bus: the error lists the names
        volt_watt = None
        if self.volt_watt != "off":
            vw = VoltWatt(rated_power_kw(desc.start_value, scalars), curve)
            volt_watt = {
                "p_rated_kw": vw.p_rated_kw, "points": [list(p) for p in curve.points],
                "timing": self.volt_watt_timing, "tau": tau,
            }  # fmt: skip
        t0 = record.times[self.record_start]
        return Plan(
            config=self,
            record=record,
            fmu=fmu_path,
            scalars=scalars,
            tau=tau,
            steps=steps,
            intervals=intervals,
            start_hour=t0.hour + t0.minute / 60.0 + t0.second / 3600.0,
            volt_watt=volt_watt,
            bus_name=bus_name,
        )


@dataclass(frozen=True)
class Plan:
    """A validated configuration: what each federate is given."""

    config: FederationConfig
    record: Record
    fmu: Path
    scalars: dict[str, Any]
    tau: float
    steps: int
    intervals: int
    start_hour: float
    #: The grid's volt-watt controller (``p_rated_kw``, ``points``), or None.
    volt_watt: dict[str, Any] | None = None
    #: The turbine's bus (on the weak feeder, the cable's far end).
    bus_name: str = DEFAULT_BUS

    def federate_configs(self, out: Path, broker_port: int) -> dict[str, dict[str, Any]]:
        """The JSON configuration of each federate."""
        c = self.config
        base = {"broker_port": broker_port, "core_type": c.core_type}
        return {
            "wind": {
                **base, "name": "wind", "record": str(self.record.path), "record_start": c.record_start,
                "intervals": self.intervals, "tau": self.tau,
                "settled": self.volt_watt is not None and self.volt_watt["timing"] == "settled",
            },
            "turbine": {
                **base, "name": "turbine", "fmu": str(self.fmu), "scalars": self.scalars, "tau": self.tau,
                "step_s": float(c.step_s), "steps": self.steps, "out": str(out / "turbine.csv"),
                "volt_watt": self.volt_watt is not None,
                "settled": self.volt_watt is not None and self.volt_watt["timing"] == "settled",
            },
            "grid": {
                **base, "name": "grid", "bus": c.bus, "step_s": float(c.step_s), "steps": self.steps,
                "start_hour": self.start_hour, "out": str(out / "grid.csv"),
                "feeder": c.feeder, "volt_watt": self.volt_watt,
            },
        }  # fmt: skip


@dataclass(frozen=True)
class FederationRun:
    """A completed run: the federates' CSVs and what was started."""

    plan: Plan
    turbine_csv: Path
    grid_csv: Path
    broker_port: int
    pids: dict[str, int]
    wall_s: float


def broker_executable() -> Path:
    """The ``helics_broker`` binary of the installed ``helics`` wheel.

    The wheel's ``helics_broker`` console script is a Python wrapper that
    starts the binary as a child; the binary itself is started instead, so that
    the broker is the process the runner supervises and kills."""
    try:
        from helics.bin import BIN_DIR
    except ImportError as e:
        raise ConfigError("the helics package is not installed: pip install -r grid/requirements.txt") from e
    exe = Path(BIN_DIR) / "helics_broker"
    if not exe.is_file():
        raise ConfigError(f"helics_broker not found at {exe} (the helics wheel ships it there)")
    return exe


def free_port() -> int:
    """A TCP port that is free on 127.0.0.1 right now (the OS picks it)."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return int(s.getsockname()[1])


def _listening(port: int) -> bool:
    """Whether some socket listens on ``port`` (read from /proc/net, no connection made)."""
    for table in ("/proc/net/tcp", "/proc/net/tcp6"):
        try:
            lines = Path(table).read_text().splitlines()[1:]
        except OSError:
            continue
        for line in lines:
            fields = line.split()
            if len(fields) > 3 and fields[3] == "0A" and int(fields[1].rsplit(":", 1)[1], 16) == port:
                return True
    return False


def _tail(log: Path, n: int = 6) -> str:
    try:
        lines = [ln.strip() for ln in log.read_text(errors="replace").splitlines() if ln.strip()]
    except OSError:
        return ""
    errors = [ln for ln in lines if ": error:" in ln or ": aborted:" in ln]
    return errors[-1] if errors else " | ".join(lines[-n:])


def _kill(procs: dict[str, subprocess.Popen]) -> None:
    """Terminates, then kills, the process group of each process still
    running, and reaps it. A process that has already been reaped is not
    signalled again: its pid (and group id) may belong to someone else by now."""
    running = [p for p in procs.values() if p.poll() is None]
    for p in running:
        try:
            os.killpg(p.pid, signal.SIGTERM)
        except ProcessLookupError:
            pass
    deadline = time.monotonic() + 3.0
    for p in running:
        try:
            p.wait(timeout=max(0.0, deadline - time.monotonic()))
        except subprocess.TimeoutExpired:
            try:
                os.killpg(p.pid, signal.SIGKILL)
            except ProcessLookupError:
                pass
            p.wait()


def run_federation(config: FederationConfig, plan: Plan | None = None) -> FederationRun:
    """Validates ``config`` (unless ``plan`` is given), starts the broker and
    the federates, waits for them and returns their outputs.

    Raises
    ------
    ConfigError
        From :meth:`FederationConfig.validate`, before anything starts.
    FederateFailed, FederationTimeout
        When the federation does not complete; no process is left running.
    """
    plan = plan or config.validate()
    out = Path(config.out)
    logs = out / "logs"
    logs.mkdir(parents=True, exist_ok=True)
    broker = broker_executable()
    port = config.broker_port or free_port()
    procs: dict[str, subprocess.Popen] = {}
    log_paths: dict[str, Path] = {}
    t_start = time.monotonic()

    def start(name: str, cmd: list[str]) -> None:
        log_paths[name] = logs / f"{name}.log"
        with log_paths[name].open("w") as log:
            procs[name] = subprocess.Popen(
                cmd, stdin=subprocess.DEVNULL, stdout=log, stderr=subprocess.STDOUT, start_new_session=True
            )

    def pids() -> dict[str, int]:
        return {n: p.pid for n, p in procs.items()}

    try:
        start(
            "broker",
            [
                str(broker), f"--coretype={config.core_type}", f"--port={port}", f"--federates={len(FEDERATES)}",
                "--loglevel=warning", "--terminate_on_error", f"--maxcosimduration={int(config.timeout_s + 60)}s",
            ],
        )  # fmt: skip
        deadline = time.monotonic() + 10.0
        while not _listening(port):
            if procs["broker"].poll() is not None or time.monotonic() > deadline:
                raise FederateFailed(
                    "broker", procs["broker"].wait() if procs["broker"].poll() is not None else -1,
                    log_paths["broker"], f"not listening on port {port}: {_tail(log_paths['broker'])}", pids(),
                )  # fmt: skip
            time.sleep(0.02)
        for name, cfg in plan.federate_configs(out, port).items():
            path = logs / f"{name}.json"
            path.write_text(json.dumps(cfg, indent=2) + "\n")
            start(name, [sys.executable, "-m", FEDERATES[name], "--config", str(path)])
        _supervise(procs, log_paths, t_start + config.timeout_s, pids)
    finally:
        _kill(procs)
    return FederationRun(
        plan=plan,
        turbine_csv=out / "turbine.csv",
        grid_csv=out / "grid.csv",
        broker_port=port,
        pids=pids(),
        wall_s=time.monotonic() - t_start,
    )


def _wait_for_federates(procs: dict[str, subprocess.Popen], federates: list[str]) -> None:
    """Waits until every federate has ended: at most :data:`GRACE_S` while
    the broker runs, :data:`STOP_S` once it has ended (the federation is over
    then, and each federate ends by itself, reporting why)."""
    start = time.monotonic()
    while any(procs[n].poll() is None for n in federates):
        limit = STOP_S if procs["broker"].poll() is not None else GRACE_S
        if time.monotonic() - start > limit:
            return
        time.sleep(0.02)


def _supervise(
    procs: dict[str, subprocess.Popen], logs: dict[str, Path], deadline: float, pids: Callable[[], dict[str, int]]
) -> None:
    """Waits for the federates; raises on the first failure or at ``deadline`` (see the module documentation)."""
    federates = [n for n in procs if n != "broker"]
    failed: list[str] = []  # in the order their exits were seen
    while True:
        codes = {n: procs[n].poll() for n in federates}
        failed += [n for n in federates if codes[n] not in (None, 0) and n not in failed]
        if failed:
            # let the others stop on the global error, then pick the one that failed by itself
            # (a federate that never joined sent none: the others are killed after GRACE_S)
            _wait_for_federates(procs, federates)
            codes = {n: procs[n].poll() for n in federates}
            order = failed + [n for n in federates if n not in failed and codes[n] not in (None, 0)]
            own = [n for n in order if codes[n] == EXIT_FAILED]
            crashed = [n for n in order if codes[n] != EXIT_ABORTED]  # e.g. killed by a signal
            culprit = (own or crashed or order)[0]
            raise FederateFailed(culprit, int(codes[culprit]), logs[culprit], _tail(logs[culprit]), pids())
        if all(c == 0 for c in codes.values()):
            try:
                procs["broker"].wait(timeout=10.0)
            except subprocess.TimeoutExpired:
                pass  # the federates are done; the broker is killed by the caller
            return
        if procs["broker"].poll() is not None:
            # the broker ends right after a federate's global error, before that federate
            # has exited: wait for every federate to end, and name the one that failed
            _wait_for_federates(procs, federates)
            if any(procs[n].poll() not in (None, 0) for n in federates):
                continue  # a federate failed: named above
            if all(procs[n].poll() == 0 for n in federates):
                return
            rc = procs["broker"].returncode
            raise FederateFailed("broker", rc, logs["broker"], _tail(logs["broker"]), pids())
        if time.monotonic() > deadline:
            running = [n for n in procs if procs[n].poll() is None]
            raise FederationTimeout(
                f"the HELICS federation did not finish within its timeout; still running: {', '.join(running)}; "
                "every process was killed",
                pids(),
            )
        time.sleep(0.02)

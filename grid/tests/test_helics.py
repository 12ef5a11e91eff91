"""The HELICS federation (awe_grid.helics): two days of the default record at
1800 s steps; what the grid federate receives is the FMU's net power at every
step, the energy is `awe run`'s, a failing federate stops everything, and bad
configurations are refused before any process starts."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
import subprocess
from pathlib import Path

import pytest

from awe_grid.errors import ConfigError
from awe_grid.helics.common import EXIT_ABORTED, FAIL_ENV
import awe_grid.helics.federation as runner
from awe_grid.helics.federation import FederateFailed, FederationConfig, FederationError, FederationTimeout, run_federation
from awe_grid.helics.scenario import COLUMNS, run_scenario
from awe_grid.mosaik.scenario import awe_run_trajectory
from awe_grid.mosaik.scenario import run_scenario as run_scenario_mosaik

HOURS = 48
STEP = 1800
TAU = 1800
STEPS = HOURS * 3600 // STEP


def _floats(path: Path) -> list[dict]:
    """CSV rows with every numeric cell as float (written with repr: exact)."""
    with path.open(newline="") as f:
        return [{k: (v if k == "time_utc" else float(v)) for k, v in r.items()} for r in csv.DictReader(f)]


@pytest.fixture(scope="module")
def federation(tmp_path_factory, fmu_path, record_path):
    out = tmp_path_factory.mktemp("helics")
    summary = run_scenario(FederationConfig(out=out, hours=HOURS, step_s=STEP, fmu=fmu_path, record=record_path))
    return summary, _floats(out / "results.csv"), out


@pytest.fixture(scope="module")
def awe_run(tmp_path_factory, awe_bin, record_path):
    """`awe run --sensor remote --objective expected-energy` on the same record
    (the FMU's Sigma is estimated from the whole record, as awe run does), cut
    to the federation's intervals."""
    traj = awe_run_trajectory(tmp_path_factory.mktemp("awe") / "traj.csv", record_path, awe_bin)
    with traj.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) >= HOURS * 3600 // TAU
    return rows[: HOURS * 3600 // TAU]


def _processes_with(text: str) -> list[int]:
    """Pids of live processes whose command line contains ``text``."""
    found = []
    for d in Path("/proc").iterdir():
        if not d.name.isdigit():
            continue
        try:
            cmd = (d / "cmdline").read_bytes().replace(b"\0", b" ").decode(errors="replace")
            state = (d / "stat").read_text().rsplit(")", 1)[1].split()[0]
        except OSError:
            continue
        if text in cmd and state != "Z":
            found.append(int(d.name))
    return found


def _assert_all_ended(pids: dict[str, int], port: int) -> None:
    assert set(pids) == {"broker", "wind", "turbine", "grid"}
    for name, pid in pids.items():
        assert not Path(f"/proc/{pid}").exists(), f"{name} (pid {pid}) is still there"
    # and no broker of this run under any pid (e.g. a child the runner did not know of)
    assert _processes_with(f"--port={port}") == []


def test_runs_every_step_and_writes_outputs(federation):
    summary, rows, out = federation
    assert len(rows) == STEPS
    assert [r["time_s"] for r in rows] == [float(i * STEP) for i in range(STEPS)]
    assert list(rows[0]) == list(COLUMNS)
    assert all(math.isfinite(v) for r in rows for k, v in r.items() if k != "time_utc")
    assert (out / "helics_scenario.png").stat().st_size > 10_000
    assert json.loads((out / "summary.json").read_text())["steps"] == STEPS
    assert summary["framework"].startswith("HELICS 3.6.1")
    # the federates' own CSVs are merged into results.csv and removed
    assert not (out / "turbine.csv").exists() and not (out / "grid.csv").exists()
    for name in ("broker", "wind", "turbine", "grid"):
        assert (out / "logs" / f"{name}.log").is_file()


def test_grid_power_equals_the_fmu_net_power_at_every_step(federation):
    _, rows, _ = federation
    # bit for bit: the doubles travel unconverted (publication and input both in kW)
    assert [r["grid_net_kw"] for r in rows] == [r["turbine_net_kw"] for r in rows]
    # the power flow's static generator carries exactly that power (MW)
    assert [r["grid_sgen_mw"] for r in rows] == [r["grid_net_kw"] / 1000.0 for r in rows]
    # and the bus balance of the solved flow has it: bus P = load - generation
    # (1e-9 MW: Newton-Raphson's tolerance on the power mismatch is 1e-8 MVA by default)
    for r in rows:
        assert r["bus_p_mw"] == pytest.approx(r["bus_load_mw"] - r["grid_sgen_mw"], abs=1e-9), r["time_s"]
    # non-trivial: the power changes from step to step and is never zero
    assert len({r["turbine_net_kw"] for r in rows}) > STEPS // 2
    assert all(r["turbine_net_kw"] != 0 for r in rows)


def test_energy_and_every_step_equal_awe_run(federation, awe_run):
    summary, rows, _ = federation
    per = TAU // STEP
    for k, ref in enumerate(awe_run):
        for r in rows[k * per : (k + 1) * per]:
            assert r["turbine_altitude_m"] == float(ref["altitude_m"]), f"interval {k}"
            # 1e-9 kW: the FMU and awe run evaluate the same power formula, the last bits may differ
            assert r["turbine_net_kw"] == pytest.approx(float(ref["net_kw"]), rel=1e-12, abs=1e-9), f"interval {k}"
    awe_kwh = sum(float(r["net_kw"]) * TAU / 3600.0 for r in awe_run)
    # rel 1e-9: the same terms, summed in a different order
    assert rows[-1]["turbine_energy_kwh"] == pytest.approx(awe_kwh, rel=1e-9)
    assert summary["grid_energy_kwh"] == pytest.approx(awe_kwh, rel=1e-9)
    assert summary["turbine_energy_kwh"] == rows[-1]["turbine_energy_kwh"]


def test_the_grid_federate_solves_the_mosaik_examples_feeder(federation, tmp_path, fmu_path, record_path):
    # the mosaik example (mosaik-pandapower-2, the household simulator) over the same days and steps
    _, rows, _ = federation
    run_scenario_mosaik(
        out=tmp_path, hours=HOURS, step=STEP, fmu=fmu_path, record=record_path, controller="expected_energy", figure=False
    )
    mosaik = _floats(tmp_path / "results.csv")
    assert len(mosaik) == len(rows)
    for m, r in zip(mosaik, rows):
        assert m["time_s"] == r["time_s"]
        assert m["turbine_net_kw"] == pytest.approx(r["turbine_net_kw"], rel=1e-12, abs=1e-12)
        # 1e-9: two routes to the same pandapower flow, converged to its 1e-8 MVA tolerance
        assert m["households_mw"] == pytest.approx(r["households_mw"], abs=1e-12)
        assert m["bus_vm_pu"] == pytest.approx(r["bus_vm_pu"], abs=1e-9), r["time_s"]
        assert m["feeder_import_mw"] == pytest.approx(r["feeder_import_mw"], abs=1e-9), r["time_s"]


def test_voltage_and_feeder_balance_are_plausible(federation):
    _, rows, _ = federation
    # the network wiring: the bus voltage within +-10 %, and the feeder's import is the
    # household load minus the turbine's generation up to the line and transformer losses
    assert all(0.9 <= r["bus_vm_pu"] <= 1.1 for r in rows)
    peak = max(r["households_mw"] for r in rows)
    for r in rows:
        losses = r["feeder_import_mw"] - (r["households_mw"] - r["grid_sgen_mw"])
        assert 0 <= losses < 0.05 * peak, r["time_s"]


#: Who subscribes, directly or not, to each federate's publications.
DEPENDENTS = {"grid": [], "turbine": ["grid"], "wind": ["turbine", "grid"]}


@pytest.mark.parametrize("federate", ["grid", "turbine", "wind"])
def test_a_failing_federate_stops_the_federation(federate, tmp_path, fmu_path, record_path, monkeypatch):
    monkeypatch.setenv(FAIL_ENV, f"{federate}:3")
    config = FederationConfig(out=tmp_path, hours=12, step_s=STEP, fmu=fmu_path, record=record_path)
    with pytest.raises(FederateFailed, match=rf"federate '{federate}' failed \(exit code 1\).*failing on purpose") as e:
        run_federation(config)
    assert e.value.federate == federate
    port = json.loads((tmp_path / "logs" / "grid.json").read_text())["broker_port"]
    _assert_all_ended(e.value.pids, port)
    # the federates that depend on the failing one were stopped by its global error (they
    # report the abort, exit code 3), rather than going on with stale values
    for other in DEPENDENTS[federate]:
        log = (tmp_path / "logs" / f"{other}.log").read_text()
        assert f"{other}: aborted" in log and federate in log, f"{other} (exit code {EXIT_ABORTED} expected):\n{log}"


class _Clock:
    """Virtual time for the supervisor (its ``time`` module): ``sleep`` moves it on at once."""

    def __init__(self):
        self.now = 0.0

    def monotonic(self):
        return self.now

    def sleep(self, seconds):
        self.now += seconds


class _Process:
    """A stand-in for a ``subprocess.Popen`` that exits with ``code`` at virtual time ``at`` (None: never)."""

    def __init__(self, clock, code, at):
        self.clock, self.code, self.at, self.pid = clock, code, at, 0

    def poll(self):
        return self.code if self.at is not None and self.clock.now >= self.at else None

    @property
    def returncode(self):
        return self.poll()

    def wait(self, timeout=None):
        if self.at is None:
            self.clock.now += timeout
            raise subprocess.TimeoutExpired("stand-in", timeout)
        self.clock.now = max(self.clock.now, self.at)
        return self.code


def _supervised(monkeypatch, tmp_path, ends):
    """Runs the supervisor over processes that end as `ends` says: name -> (exit code, virtual time or None)."""
    clock = _Clock()
    monkeypatch.setattr(runner, "time", clock)
    procs = {name: _Process(clock, code, at) for name, (code, at) in ends.items()}
    logs = {name: tmp_path / f"{name}.log" for name in ends}
    for name, path in logs.items():
        path.write_text(f"{name}: error: failing on purpose\n" if ends[name][0] == 1 else f"{name}: aborted: ...\n")
    with pytest.raises(FederationError) as e:
        runner._supervise(procs, logs, 1e9, lambda: {})
    return e.value, clock.now


def test_the_failing_federate_is_named_however_long_it_takes_to_exit(monkeypatch, tmp_path):
    # Once, under load: "federate 'broker' failed (exit code 0)". The broker ends at once on the
    # grid's global error, and every federate's Python process takes seconds to exit after it
    # (disconnecting and freeing its federate): a wait of 3 s for them named the broker.
    e, waited = _supervised(monkeypatch, tmp_path, {
        "broker": (0, 0.5), "wind": (EXIT_ABORTED, 4.0), "turbine": (EXIT_ABORTED, 4.5), "grid": (1, 5.5)})
    assert isinstance(e, FederateFailed) and (e.federate, e.returncode) == ("grid", 1), e
    assert waited < 6.0, "the wait ends when the last federate has"
    # A federate seen failing first, the others stopping long after it (the broker ended on its error).
    e, _ = _supervised(monkeypatch, tmp_path, {
        "broker": (0, 1.0), "wind": (1, 0.5), "turbine": (EXIT_ABORTED, 40.0), "grid": (EXIT_ABORTED, 41.0)})
    assert (e.federate, e.returncode) == ("wind", 1), e


def test_a_wait_for_federates_that_do_not_end_is_bounded(monkeypatch, tmp_path):
    # A federate that failed before joining: the others wait for it in the broker, which runs on.
    e, waited = _supervised(monkeypatch, tmp_path, {
        "broker": (0, None), "wind": (3, None), "turbine": (1, 0.5), "grid": (3, None)})
    assert (e.federate, e.returncode) == ("turbine", 1), e
    assert runner.GRACE_S <= waited < runner.GRACE_S + 1.0, waited
    # The broker gone and a federate that never ends: named after STOP_S, not waited for for ever.
    e, waited = _supervised(monkeypatch, tmp_path, {
        "broker": (0, 0.5), "wind": (0, 1.0), "turbine": (0, None), "grid": (0, 1.0)})
    assert (e.federate, e.returncode) == ("broker", 0), e
    assert runner.STOP_S <= waited < runner.STOP_S + 1.0, waited


def test_a_federate_that_cannot_start_stops_the_federation(tmp_path, fmu_path, record_path):
    # validated with the real FMU, then the turbine federate is handed a missing one: it fails
    # before joining, and the others (waiting for it in the broker) are killed
    config = FederationConfig(out=tmp_path, hours=2, step_s=STEP, fmu=fmu_path, record=record_path)
    plan = dataclasses.replace(config.validate(), fmu=tmp_path / "missing.fmu")
    with pytest.raises(FederateFailed, match=r"federate 'turbine' failed.*AweTurbine FMU not found") as e:
        run_federation(config, plan=plan)
    port = json.loads((tmp_path / "logs" / "grid.json").read_text())["broker_port"]
    _assert_all_ended(e.value.pids, port)


def test_a_federation_past_its_timeout_is_killed(tmp_path, fmu_path, record_path):
    config = FederationConfig(out=tmp_path, hours=HOURS, step_s=STEP, fmu=fmu_path, record=record_path, timeout_s=0.5)
    with pytest.raises(FederationTimeout, match="did not finish within its timeout"):
        try:
            run_federation(config)
        except FederationTimeout as e:
            port = json.loads((tmp_path / "logs" / "grid.json").read_text())["broker_port"]
            _assert_all_ended(e.pids, port)
            raise


@pytest.mark.parametrize("step", [420, 7, 3600])
def test_step_not_dividing_tau_is_refused_before_the_start(step, tmp_path, fmu_path, record_path, nothing_starts):
    config = FederationConfig(out=tmp_path / "out", hours=2, step_s=step, fmu=fmu_path, record=record_path)
    with pytest.raises(ConfigError, match=rf"HELICS time step of {step} s does not divide .* tau = 1800 s; .* 600 s"):
        run_federation(config)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    "change, message",
    [
        ({"fmu": "missing.fmu"}, "AweTurbine FMU not found .*scripts/package-fmu"),
        ({"record": "missing.csv"}, "wind record .*missing.csv not found"),
        ({"bus": "Bus X"}, "no bus named 'Bus X' .* Bus R14"),
        ({"hours": 1.1}, "hours = 1.1 must be a positive whole number of 1800-s steps"),
        ({"hours": 24 * 400}, "need 19200 intervals; the wind record .* has 2976"),
        ({"turbine_params": {"h_max": 1e6}}, "'h_max' = 1000000.0 m is above its maximum"),
        ({"core_type": "mpi"}, "core_type 'mpi': use one of tcp_ss"),
    ],
)
def test_bad_configuration_is_refused_before_the_start(change, message, tmp_path, fmu_path, record_path,
                                                       nothing_starts):
    base = {"out": tmp_path / "out", "hours": 2, "step_s": STEP, "fmu": fmu_path, "record": record_path}
    for key in ("fmu", "record"):
        if key in change:
            change = {**change, key: tmp_path / change[key]}
    with pytest.raises(ConfigError, match=message):
        run_federation(FederationConfig(**{**base, **change}))
    assert not (tmp_path / "out").exists()

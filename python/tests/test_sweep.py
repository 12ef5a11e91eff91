"""Sweeps on Dask (`awe.sweep`, `awe-sweep`): the sweep equals the same
studies run one by one by the `awe` command line, to the bit; an interrupted
sweep resumes and runs only what is missing; a worker that dies mid-task
costs nothing; failing tasks are listed while the others complete; a bad
spec is refused before anything runs.

The records are short cuts of the embedded default season (four days), and
the studies sweep two alphas, so that every task takes a fraction of a
second. One 2-worker `LocalCluster` serves the module."""

import csv
import hashlib
import json
import os
import signal
import subprocess
import re
import sys
import time
from pathlib import Path

import dask
import pyarrow.parquet as pq
import pytest
from childproc import default_sigint
from distributed import Client, LocalCluster

import awe
from awe.sweeps import CRASH_HOOK, FINDING_COLUMNS, SpecError, load_spec, tasks_of

ROOT = Path(__file__).resolve().parents[2]
AWE_BIN = Path(os.environ.get("AWE_BIN", ROOT / "target" / "release" / "awe"))
SWEEP_BIN = Path(sys.executable).with_name("awe-sweep")
EVAL = {"alphas": "0.5:0.6:0.1", "bootstrap": 20, "train_days": 1.0}


def cut(path, days, offset_days=0):
    """Writes `days` days of the default season from `offset_days` on as a
    wide CSV (times in seconds, every value printed to round-trip)."""
    r = awe.read_record()
    per_day = int(86400 / r.interval_s)
    k0, k1 = offset_days * per_day, (offset_days + days) * per_day
    lines = ["time," + ",".join(repr(float(h)) for h in r.gates_m)]
    for t, row in zip(r.times[k0:k1], r.speeds[k0:k1]):
        lines.append(repr(float(t)) + "," + ",".join(repr(float(x)) for x in row))
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def records(tmp_path_factory):
    d = tmp_path_factory.mktemp("records")
    return {"a": cut(d / "a.csv", 4), "b": cut(d / "b.csv", 4, offset_days=6), "long": cut(d / "long.csv", 8)}


@pytest.fixture(scope="module")
def hook(tmp_path_factory):
    """The directory of the crash test hook (armed by a test that wants it)."""
    return tmp_path_factory.mktemp("hook")


@pytest.fixture(scope="module")
def scratch(tmp_path_factory):
    """Dask's temporary folder for this module (so that nothing is left in the system temp folder)."""
    return tmp_path_factory.mktemp("dask")


@pytest.fixture(scope="module")
def client(hook, scratch):
    # The scheduler's scratch folder comes from the configuration, the workers' from `local_directory`.
    with dask.config.set({"temporary-directory": str(scratch)}), LocalCluster(
        n_workers=2, threads_per_worker=1, processes=True, dashboard_address=":0", env={CRASH_HOOK: str(hook)},
        local_directory=str(scratch),
    ) as cluster, Client(cluster) as c:
        yield c


def sweep_env(scratch):
    """The environment of an `awe-sweep` child: its own cluster's scratch under `scratch`."""
    return {**os.environ, "DASK_TEMPORARY_DIRECTORY": str(scratch)}


def spec_of(records, **extra):
    spec = {
        "records": [str(r) for r in records],
        "grid": {"r_max": [0.01, 0.005], "horizon": [2, 3]},
        "evaluation": dict(EVAL),
    }
    spec.update(extra)
    return spec


def read_csv(path):
    with open(path, newline="") as f:
        return list(csv.DictReader(f))


def cli_study(record, out, r_max, horizon):
    """`awe study` of one grid point; its study.csv rows."""
    args = [str(AWE_BIN), "study", "--record", str(record), "--out", str(out), "--r-max", repr(r_max),
            "--horizon", str(horizon), "--alphas", EVAL["alphas"], "--bootstrap", str(EVAL["bootstrap"]),
            "--train-days", repr(EVAL["train_days"])]
    subprocess.run(args, check=True, capture_output=True)
    return read_csv(out / "study.csv")


def number(text):
    return None if text == "" else float(text)


@pytest.fixture(scope="module")
def reference(client, records, tmp_path_factory):
    """A complete sweep of 2 records x 4 grid points."""
    out = tmp_path_factory.mktemp("reference")
    return awe.sweep(spec_of([records["a"], records["b"]]), out, client, quiet=True)


def test_sweep_equals_cli_studies_one_by_one(reference, records, tmp_path):
    res = reference
    assert res.ok and len(res.tasks) == 8 and sorted(res.ran) == sorted(t.id for t in res.tasks) and not res.skipped
    rows = read_csv(res.out / "summary.csv")
    assert list(rows[0])[:5] == ["task", "record", "record_sha256", "r_max", "horizon"]
    assert list(rows[0])[5:11] == ["kind", "sensor", "objective", "alpha", "altitude_m", "mean_power_kw"]
    # The Parquet summary and the CSV hold the same values.
    assert pq.read_table(res.out / "summary.parquet").to_pylist() == res.summary.to_pylist()
    assert len(rows) == res.summary.num_rows
    by_task = {}
    for r in rows:
        by_task.setdefault(r["task"], []).append(r)
    assert len(by_task) == 8
    for n, task in enumerate(res.tasks):
        got = by_task[task.id]
        assert task.record_sha256 == hashlib.sha256(Path(task.record).read_bytes()).hexdigest()
        assert {r["record_sha256"] for r in got} == {task.record_sha256}
        want = cli_study(task.record, tmp_path / str(n), task.point["r_max"], task.point["horizon"])
        assert len(got) == len(want) == 9 + 5  # nine scenarios; five baselines with a split
        # The claims' verdicts, one column each, as awe study's study.json has them.
        findings = json.loads((tmp_path / str(n) / "study.json").read_text())["findings"]
        assert len(findings) == len(FINDING_COLUMNS)
        for g in got:
            assert [g[c] for c in FINDING_COLUMNS] == [f["verdict"] for f in findings], task.id
        for g, w in zip(got, want):
            assert (g["record"], float(g["r_max"]), int(g["horizon"])) == (task.record, *task.point.values())
            assert [g[c] for c in ("kind", "sensor", "objective")] == [w[c] for c in ("kind", "sensor", "objective")]
            # Every number to the bit: both print the shortest round-trip text.
            for c in ("alpha", "altitude_m", "mean_power_kw", "p1_kw", "p2_kw", "p3_kw", "ratio", "travel_km",
                      "moves", "ci_lo", "ci_hi"):
                assert number(g[c]) == number(w[c]), (task.id, g["objective"], c)
    # One Parquet file per task, named by its content hash.
    files = sorted(p.name for p in (res.out / "tasks").iterdir())
    assert files == sorted(f"{t.key}.parquet" for t in res.tasks)
    svg = (res.out / "remote_vs_multiple.svg").read_text()
    assert svg.lstrip().startswith("<?xml")
    manifest = json.loads((res.out / "sweep.json").read_text())
    assert manifest["failed"] == [] and manifest["tasks"] == [t.id for t in res.tasks]
    # The summary page: self-contained, with the figure inline, every task
    # and the swept keys with their units.
    page = (res.out / "summary.html").read_text()
    assert page.startswith("<!DOCTYPE html>") and page.count("<svg") == 1
    assert svg[svg.find("<svg"):] in page
    lower = page.lower()
    for bad in ("<script", "<link", "<img", "src=", "@import", "url(http"):
        assert bad not in lower, bad
    assert all(t.id in page for t in res.tasks)
    assert "r_max (km/min)" in page and "horizon (intervals)" in page
    assert page.count("<tr>") == 1 + res.summary.num_rows


def test_cell_text_contrasts_with_its_colour():
    from awe.sweeps.outputs import _text_on
    import matplotlib

    viridis = matplotlib.colormaps["viridis"]
    assert _text_on(viridis(1.0)) == "k"  # yellow: dark text
    assert _text_on(viridis(0.0)) == "w"  # purple: light text
    assert _text_on((1.0, 1.0, 1.0, 1.0)) == "k" and _text_on((0.0, 0.0, 0.0, 1.0)) == "w"


def test_relative_paths_start_at_the_spec_folder(records, tmp_path, monkeypatch):
    folder = tmp_path / "site"
    (folder / "data").mkdir(parents=True)
    (folder / "data" / "a.csv").write_bytes(Path(records["a"]).read_bytes())
    spec = folder / "sweep.toml"
    spec.write_text('records = ["data/*.csv"]\nout = "results"\n[evaluation]\nbootstrap = 0\n')
    elsewhere = tmp_path / "elsewhere"
    elsewhere.mkdir()
    monkeypatch.chdir(elsewhere)
    s = load_spec(spec)
    assert s.records == (str(folder / "data" / "a.csv"),) and s.out == str(folder / "results")
    # A relative spec path too: its folder, relative to the working directory.
    monkeypatch.chdir(tmp_path)
    assert load_spec(Path("site") / "sweep.toml").records == (str(Path("site") / "data" / "a.csv"),)
    spec.write_text('records = ["missing.csv"]\n')
    with pytest.raises(SpecError) as e:
        load_spec(spec)
    assert f"relative paths start at the spec's folder {folder}" in str(e.value)
    # A dict has no folder: the working directory.
    with pytest.raises(SpecError, match=f"relative paths start at {tmp_path}"):
        load_spec({"records": ["missing.csv"]})


def test_task_keys_follow_the_content(records, tmp_path):
    spec = load_spec(spec_of([records["a"]]))
    keys = [t.key for t in tasks_of(spec)]
    assert len(set(keys)) == 4
    # A copy of the record elsewhere, and a fixed value written out: the same tasks.
    copy = tmp_path / "copy.csv"
    copy.write_bytes(Path(records["a"]).read_bytes())
    same = spec_of([copy], params={"k1": 0.0579})
    assert [t.key for t in tasks_of(load_spec(same))] == keys
    # Any option changes every key.
    other = spec_of([records["a"]], evaluation={**EVAL, "bootstrap": 21})
    assert not set(t.key for t in tasks_of(load_spec(other))) & set(keys)


def test_resume_after_killing_the_driver(client, records, reference, scratch, tmp_path):
    spec = tmp_path / "sweep.toml"
    spec.write_text(
        f'records = ["{records["long"]}", "{records["a"]}", "{records["b"]}"]\n'
        "[grid]\nr_max = [0.01, 0.005]\nhorizon = [2, 3]\n"
        f'[evaluation]\nalphas = "{EVAL["alphas"]}"\nbootstrap = {EVAL["bootstrap"]}\ntrain_days = 1.0\n'
    )
    out = tmp_path / "out"
    tasks = tasks_of(load_spec(spec))
    # The driver with its own one-worker LocalCluster, killed with its workers
    # (one process group) once two tasks are done.
    proc = subprocess.Popen([str(SWEEP_BIN), str(spec), "--out", str(out), "--workers", "1"],
                            start_new_session=True, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            env=sweep_env(scratch))
    done = []
    deadline = time.monotonic() + 120
    while len(done) < 2 and proc.poll() is None and time.monotonic() < deadline:
        time.sleep(0.02)
        done = list((out / "tasks").glob("*.parquet")) if (out / "tasks").exists() else []
    os.killpg(proc.pid, signal.SIGKILL)
    proc.wait()
    assert 2 <= len(done) < len(tasks), f"killed after {len(done)} of {len(tasks)} tasks"
    err = proc.stderr.read().decode()
    assert "dashboard: http://" in err and f"{len(tasks)} tasks: {len(tasks)} to run" in err
    before = {p.name: (p.stat().st_ino, p.stat().st_mtime_ns) for p in (out / "tasks").glob("*.parquet")}
    assert not (out / "summary.csv").exists()

    res = awe.sweep(spec, out, client, quiet=True)
    assert res.ok
    finished = {n.removesuffix(".parquet")[:16] for n in before}
    assert sorted(res.skipped) == sorted(finished)
    assert sorted(res.ran) == sorted(t.id for t in tasks if t.id not in finished)
    # The files of the first run were kept as they were.
    for name, stat in before.items():
        p = out / "tasks" / name
        assert (p.stat().st_ino, p.stat().st_mtime_ns) == stat
    # The tasks shared with the complete reference sweep give its rows exactly.
    ref = {}
    for r in reference.summary.to_pylist():
        ref.setdefault(r["task"], []).append(r)
    rows = res.summary.to_pylist()
    shared = [r for r in rows if r["task"] in ref]
    assert len(shared) == sum(len(v) for v in ref.values())
    assert shared == [r for t in reference.tasks for r in ref[t.id]]
    # A third run has nothing left to do and writes the same summary.
    first = (out / "summary.csv").read_bytes()
    again = awe.sweep(spec, out, client, quiet=True)
    assert again.ran == [] and len(again.skipped) == len(tasks)
    assert (out / "summary.csv").read_bytes() == first


def test_a_worker_killed_mid_task_changes_nothing(client, records, reference, hook, tmp_path):
    (hook / "arm").touch()
    res = awe.sweep(spec_of([records["a"], records["b"]]), tmp_path, client, quiet=True)
    assert (hook / "fired").exists() and not (hook / "arm").exists(), "no worker was killed"
    assert res.ok and len(res.ran) == 8
    assert res.summary.to_pylist() == reference.summary.to_pylist()
    client.wait_for_workers(2, timeout=60)


def test_failing_tasks_are_listed_and_the_others_complete(client, records, tmp_path, capfd):
    bad = tmp_path / "bad.csv"
    text = Path(records["a"]).read_text().splitlines()
    text[2] = text[2].rsplit(",", 1)[0] + ",fast"
    bad.write_text("\n".join(text) + "\n")
    spec = tmp_path / "sweep.toml"
    # A 4-day record trains 1 day but not 4 (S must stay <= K - 2).
    spec.write_text(
        f'records = ["{records["a"]}", "{bad}"]\n[grid]\ntrain_days = [1.0, 4.0]\n'
        f'[evaluation]\nalphas = "{EVAL["alphas"]}"\nbootstrap = 0\n'
    )
    out = tmp_path / "out"
    scheduler = client.scheduler.address
    p = subprocess.run([str(SWEEP_BIN), str(spec), "--out", str(out), "--scheduler", scheduler],
                       capture_output=True, text=True)
    assert p.returncode == 1, p.stderr
    assert "3 of 4 tasks failed" in p.stderr
    # Not on a terminal: one progress line per finished task, in the order they finished.
    lines = [line for line in p.stderr.splitlines() if line.startswith("[")]
    assert [line.split("]")[0] for line in lines] == ["[1/4", "[2/4", "[3/4", "[4/4"], p.stderr
    assert sum(line.endswith(" failed") for line in lines) == 3
    assert sum(" done in " in line for line in lines) == 1 and "\r" not in p.stderr
    # The count comes first, before the scheduler is reached; each line but
    # the last says about how long the rest will take.
    err = p.stderr.splitlines()
    count = err.index(f"4 tasks: 4 to run, 0 already done, in {out}")
    assert count < err.index(lines[0]) and all(count < n for n, line in enumerate(err) if line.startswith("dashboard"))
    assert all(re.match(r"\[\d/4\] \(about \d+ (s|min|h \d+ min) left\) task ", line) for line in lines[:-1]), lines
    assert re.match(r"\[4/4\] task ", lines[-1]), lines
    failures = json.loads((out / "failures.json").read_text())
    assert len(failures) == 3
    by = {(Path(f["record"]).name, f["point"]["train_days"]): f["error"] for f in failures}
    assert set(by) == {("a.csv", 4.0), ("bad.csv", 1.0), ("bad.csv", 4.0)}
    assert "train_days" in by[("a.csv", 4.0)]
    assert f"RecordError: {bad}:3:" in by[("bad.csv", 1.0)] and "`fast`" in by[("bad.csv", 1.0)]
    for f in failures:
        assert f["task"] in p.stderr
    rows = read_csv(out / "summary.csv")
    assert {(Path(r["record"]).name, r["train_days"]) for r in rows} == {("a.csv", "1.0")}
    assert len(rows) == 9 + 5
    # The rerun retries the failed tasks only, and fails the same way; from
    # Python it prints nothing unless asked.
    capfd.readouterr()
    again = awe.sweep(spec, out, client)
    assert len(again.skipped) == 1 and len(again.ran) == 0 and len(again.failures) == 3
    assert capfd.readouterr() == ("", "")


def test_a_netcdf_record_sweeps_as_its_csv(client, records, tmp_path):
    nc = tmp_path / "a.nc"
    awe.read_record(records["a"]).to_xarray().to_netcdf(nc)
    spec = {
        "records": [str(records["a"]), str(nc)],
        "evaluation": {"bootstrap": 0},
        "run": {"scenarios": ["remote/ee", "omniscient"]},
    }
    res = awe.sweep(spec, tmp_path / "out", client)
    assert res.ok, res.failures
    rows = res.summary.to_pylist()
    # The netCDF file's own SHA-256, as the sweep hashed it; the same numbers as the CSV's.
    assert rows[2]["record_sha256"] == hashlib.sha256(nc.read_bytes()).hexdigest()
    drop = ("task", "record", "record_sha256")
    assert [{k: v for k, v in r.items() if k not in drop} for r in rows[:2]] == [
        {k: v for k, v in r.items() if k not in drop} for r in rows[2:]
    ]


def test_scenarios_sweep_equals_single_runs(client, records, tmp_path):
    url = "file://" + str(records["a"])
    spec = {
        "records": [url],
        "grid": {"horizon": [2, 3]},
        "evaluation": {"bootstrap": 0, "forecast": "memory"},
        "run": {"scenarios": ["remote/ee", "multiple/ucb@0.75", "single/pi", "omniscient", "baseline/fixed-best"]},
    }
    res = awe.sweep(spec, tmp_path, client, quiet=True)
    assert res.ok
    rows = res.summary.to_pylist()
    assert [(r["kind"], r["sensor"], r["objective"], r["alpha"]) for r in rows[:5]] == [
        ("scenario", "remote", "expected_energy", None),
        ("scenario", "multiple", "ucb", 0.75),
        ("scenario", "single", "probability_of_improvement", None),
        ("baseline", "", "omniscient", None),
        ("baseline", "", "fixed_best", None),
    ]
    assert len(rows) == 10 and {r["record"] for r in rows} == {url}
    rec = awe.read_record(str(records["a"]))
    runs = [dict(sensor="remote", objective="ee"), dict(sensor="multiple", objective="ucb", alpha=0.75),
            dict(sensor="single", objective="pi"), dict(baseline="omniscient"), dict(baseline="fixed-best")]
    for horizon, chunk in ((2, rows[:5]), (3, rows[5:])):
        for kw, r in zip(runs, chunk):
            out = awe.run(rec, **kw, params={"horizon": horizon}, bootstrap=0, forecast="memory")
            assert r["horizon"] == horizon
            assert {k: r[k] for k in out["metrics"]} == out["metrics"]
            assert r["altitude_m"] == out["altitude_m"]


def test_a_sweep_over_the_forecasts_equals_single_runs(client, records, tmp_path):
    spec = {
        "records": [str(records["a"])],
        "grid": {"forecast": ["persistence", "shear", "gpkf"]},
        "evaluation": {"bootstrap": 0},
        "run": {"scenarios": ["multiple/ee"]},
    }
    assert [t.options["forecast"] for t in tasks_of(load_spec(spec))] == ["persistence", "shear", "gpkf"]
    res = awe.sweep(spec, tmp_path, client, quiet=True)
    assert res.ok, res.failures
    rows = res.summary.to_pylist()
    assert [r["forecast"] for r in rows] == ["persistence", "shear", "gpkf"]
    rec = awe.read_record(str(records["a"]))
    for r in rows:
        out = awe.run(rec, sensor="multiple", objective="ee", forecast=r["forecast"], bootstrap=0)
        assert {k: r[k] for k in out["metrics"]} == out["metrics"]
    # The forecasts fly different seasons: the sweep did not run one three times.
    assert len({r["mean_power_kw"] for r in rows}) == 3


@pytest.mark.parametrize(
    "text, key, message",
    [
        ('records = ["{a}"]\nrecrods = []\n', "recrods", "unknown key"),
        ('records = ["{a}"]\n[grid]\nhorizn = [2]\n', "grid.horizn", "unknown key"),
        ('records = ["{a}"]\n[evaluation]\nalpha = "0.5:0.6:0.1"\n', "evaluation.alpha", "unknown key"),
        ('records = ["{a}", "{d}/missing.csv"]\n', "records[1]", "no such file"),
        ('records = ["{d}/*.nope"]\n', "records[0]", "matches no file"),
        ('records = ["{a}"]\n[grid]\nhorizon = [2, 0]\n', "grid (horizon = 0)", "`horizon` = 0 must lie within [1, 48]"),
        ('records = ["{a}"]\n[grid]\nr_max = 0.01\n', "grid.r_max", "non-empty list"),
        ('records = ["{a}"]\n[grid]\nhorizon = [2, 2]\n', "grid.horizon", "repeated"),
        ('records = ["{a}"]\n[params]\nhorizon = 2\n[grid]\nhorizon = [3]\n', "grid.horizon", "also given"),
        ('records = ["{a}"]\n[evaluation]\nsigma = "sometimes"\n', "evaluation", "sometimes"),
        ('records = ["{a}"]\n[grid]\nforecast = ["persistence", "oracle"]\n', "forecast = 'oracle'", "oracle"),
        ('records = ["{a}"]\n[grid]\nforecast = ["gpkf", "kriging"]\n', "forecast = 'kriging'",
         "unknown forecast `kriging` (expected persistence, memory, shear or gpkf)"),
        ('records = ["{a}"]\n[evaluation]\nalphas = "0.9:0.5:0.1"\n', "evaluation", "alphas"),
        ('records = ["{a}"]\n[run]\nscenarios = ["remote/xx"]\n', "run.scenarios[0]", "objective"),
        ('records = ["{a}"]\n[run]\nscenarios = ["multiple/ucb"]\n', "run.scenarios[0]", "alpha"),
        ('records = ["{a}"]\n[run]\nwhat = "everything"\n', "run.what", "study"),
        ('records = ["{a}"]\n[run]\nscenarios = ["fixed-trained-best"]\n', "evaluation", "needs train_days"),
        ('records = ["{a}"\n', "", "not valid TOML"),
        ("[grid]\nhorizon = [2]\n", "records", "missing"),
        # 20^4 = 160,000 points: refused from the sizes, before any point is built
        ('records = ["{a}"]\n[grid]\n' + "".join(f"{k} = {list(range(1, 21))}\n" for k in ("horizon", "samples", "k1", "k2")),
         "grid", "20 x 20 x 20 x 20 = 160000 grid points: at most MAX_TASKS = 100000"),
        # 2 records x 60,000 points
        ('records = ["{a}", "{b}"]\n[grid]\nsamples = ' + str(list(range(1, 10_001))) + "\nk1 = [0.01, 0.02, 0.03, 0.04, 0.05, 0.06]\n",
         "records", "2 records x the grid's points make more than MAX_TASKS = 100000 tasks"),
    ],
)
def test_a_bad_spec_is_refused_before_any_task(records, tmp_path, text, key, message):
    spec = tmp_path / "bad.toml"
    spec.write_text(text.format(a=records["a"], b=records["b"], d=tmp_path))
    out = tmp_path / "out"
    with pytest.raises(SpecError) as e:
        awe.sweep(spec, out, client=object())  # never used: the spec fails first
    assert e.value.source == str(spec) and key in e.value.key
    assert message in str(e.value)
    assert not out.exists()


def test_cli_refuses_a_bad_spec_with_exit_2(records, tmp_path):
    spec = tmp_path / "bad.toml"
    spec.write_text(f'records = ["{records["a"]}"]\n[grid]\nv_cap = [17.0, -1.0]\n')
    p = subprocess.run([str(SWEEP_BIN), str(spec), "--out", str(tmp_path / "out")], capture_output=True, text=True)
    assert p.returncode == 2
    assert str(spec) in p.stderr and "v_cap" in p.stderr and "-1.0" in p.stderr
    assert "dashboard" not in p.stderr and not (tmp_path / "out").exists()


# A spec check that reads a FIFO or a device would block or read for ever, so
# these cases run in a child with a bounded wait: a regression fails, never hangs.
CHECK_TIMEOUT_S = 60


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_records_that_are_not_regular_files_are_refused(records, tmp_path):
    os.mkfifo(tmp_path / "fifo1.csv")
    (tmp_path / "folder.csv").mkdir()
    cases = [
        (f"{tmp_path}/fifo*.csv", "records[0]", f"{tmp_path}/fifo1.csv: a FIFO, not a regular file"),
        (f"{tmp_path}/fifo1.csv", "records[0]", "a FIFO, not a regular file; records are regular files"),
        ("/dev/zer?", "records[0]", "/dev/zero: a device, not a regular file"),
        ("file:///dev/zero", "records[0]", "file:///dev/zero: a device, not a regular file"),
        (f"{tmp_path}/folder.csv", "records[0]", "a directory, not a regular file"),
        (f"file://{tmp_path}/folder.csv", "records[0]", "a directory, not a regular file"),
        (f"memory://{tmp_path}/nothing", "records[0]", "no such file"),
    ]
    code = (
        "import json, sys\nfrom awe.sweeps import SpecError, load_spec\n"
        "for record in json.loads(sys.argv[1]):\n"
        "    try:\n        load_spec({'records': [record]})\n        print('accepted')\n"
        "    except SpecError as e:\n        print(json.dumps([e.key, str(e)]))\n"
    )
    arg = json.dumps([c[0] for c in cases])
    done = subprocess.run([sys.executable, "-c", code, arg], capture_output=True, text=True, timeout=CHECK_TIMEOUT_S)
    assert done.returncode == 0, done.stderr
    got = [json.loads(line) for line in done.stdout.splitlines()]
    assert len(got) == len(cases), done.stdout
    for (record, key, words), (k, message) in zip(cases, got):
        assert k == key and words in message, (record, k, message)


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_power_tables_that_are_not_regular_files_are_refused(records, tmp_path):
    """Once, `awe-sweep` hung silently in its spec check on a FIFO table in
    [params] or [grid]: now refused at once (exit 2), naming the table."""
    os.mkfifo(tmp_path / "fifo.csv")
    (tmp_path / "folder.csv").mkdir()
    table = tmp_path / "kite.csv"
    table.write_text("v_m_s,150,1000\n0,0,0\n20,300,400\n")
    for name, kind in [("fifo.csv", "a FIFO"), ("/dev/zero", "a device"), ("folder.csv", "a directory")]:
        shown = name if name.startswith("/") else str(tmp_path / name)
        for section, key in [(f'[params]\npower_table = "{name}"\n', "`params`"),
                             (f'[grid]\npower_table = ["kite.csv", "{name}"]\n', "`grid (power_table = ")]:
            spec = tmp_path / "spec.toml"
            spec.write_text(f'records = ["{records["a"]}"]\n' + section)
            p = subprocess.run([str(SWEEP_BIN), str(spec), "--out", str(tmp_path / "out")], capture_output=True,
                               text=True, timeout=CHECK_TIMEOUT_S)
            assert p.returncode == 2 and "Traceback" not in p.stderr, (name, p.stderr)
            assert f"error: sweep spec {spec}: {key}" in p.stderr, (name, p.stderr)
            assert f"power table {shown}: {kind}, not a regular file" in p.stderr, (name, p.stderr)
            assert not (tmp_path / "out").exists()


def test_an_empty_power_table_is_the_papers_model(records, tmp_path):
    table = tmp_path / "kite.csv"
    table.write_text("v_m_s,150,1000\n0,0,0\n20,300,400\n")
    paper = [t.key for t in tasks_of(load_spec(spec_of([records["a"]])))]
    empty = [t.key for t in tasks_of(load_spec(spec_of([records["a"]], params={"power_table": ""})))]
    assert empty == paper
    swept = tasks_of(load_spec(spec_of([records["a"]], grid={"r_max": [0.01, 0.02], "power_table": ["", str(table)]})))
    by_table = {t.point["power_table"]: t for t in swept if t.point["r_max"] == 0.01}
    assert by_table[""].params["power_table"] == "" and by_table[""].power_sha256 == ""
    assert by_table[str(table)].power_sha256 == hashlib.sha256(table.read_bytes()).hexdigest()


def test_a_spec_that_cannot_be_parsed_safely_is_a_spec_error(records, tmp_path):
    nested = tmp_path / "nested.toml"
    nested.write_text(f'records = ["{records["a"]}"]\nx = ' + "[" * 100_000 + "]" * 100_000 + "\n")
    big = tmp_path / "big.toml"
    big.write_text(f'records = ["{records["a"]}"]\n' + "# padding\n" * (awe._awe.MAX_CONFIG_BYTES // 10 + 1))
    cases = [(nested, "nested too deeply"), (big, "above the limit of 1048576 bytes (MAX_CONFIG_BYTES)"),
             (tmp_path, "a directory, not a regular file")]
    if hasattr(os, "mkfifo"):
        os.mkfifo(tmp_path / "fifo.toml")
        cases.append((tmp_path / "fifo.toml", "a FIFO, not a regular file; a spec is a regular TOML file"))
    for spec, words in cases:
        p = subprocess.run([str(SWEEP_BIN), str(spec), "--out", str(tmp_path / "out")], capture_output=True,
                           text=True, timeout=CHECK_TIMEOUT_S)
        assert p.returncode == 2 and "Traceback" not in p.stderr, (spec, p.stderr)
        assert p.stderr.startswith(f"error: sweep spec {spec}: ") and words in p.stderr, (spec, p.stderr)
        assert not (tmp_path / "out").exists()


def test_spec_values_beyond_the_packages_ranges_are_spec_errors(records, tmp_path):
    cases = [
        ({"evaluation": {"bootstrap": 10**30}}, "evaluation", "option `bootstrap` = 1000000000000000000000000000000"),
        # The bound as it is (0 is off), whatever the value's size.
        ({"evaluation": {"bootstrap": -1}}, "evaluation",
         "option `bootstrap` = -1: expected a count within [0, 1000000] (0 = off; limits::MAX_RESAMPLES)"),
        ({"grid": {"bootstrap": [0, 2**63 - 1]}}, "grid (bootstrap = 9223372036854775807)",
         "option `bootstrap` = 9223372036854775807: expected a count within [0, 1000000] (0 = off"),
        ({"evaluation": {"alphas": "0.5:1:inf"}}, "evaluation", "option `alphas` = 0.5:1:inf: expected start:stop:step"),
        ({"evaluation": {"alphas": "0.5:1:1e-10"}}, "evaluation", "the number of alphas"),
        ({"grid": {"k1": [0.1, 10**400]}}, "grid (k1 = 1000", "too large for a floating-point number"),
        ({"grid": {"horizon": [2, 2**70]}}, "grid (horizon = 1180591620717411303424)", "must lie within [1, 48]"),
    ]
    for extra, key, words in cases:
        with pytest.raises(SpecError) as e:
            load_spec({"records": [str(records["a"])], **extra})
        assert e.value.key.startswith(key) and words in str(e.value), (extra, e.value.key, str(e.value))


def scenarios_spec(records):
    return {"records": [str(records["a"])], "grid": {"horizon": [2]}, "evaluation": {"bootstrap": 0},
            "run": {"scenarios": ["remote/ee", "multiple/ee"]}}


def test_output_files_follow_the_umask(client, records, tmp_path):
    old = os.umask(0o022)
    try:
        res = awe.sweep(scenarios_spec(records), tmp_path / "out", client, quiet=True)
    finally:
        os.umask(old)
    assert res.ok
    files = [p for p in (tmp_path / "out").rglob("*") if p.is_file()]
    names = {p.relative_to(tmp_path / "out").as_posix() for p in files}
    assert {"summary.parquet", "summary.csv", "sweep.json", "remote_vs_multiple.svg", "summary.html"} <= names, names
    assert any(n.startswith("tasks/") for n in names), names
    for p in files:
        assert p.stat().st_mode & 0o777 == 0o644, (p, oct(p.stat().st_mode))


def test_a_failed_write_is_one_clear_error_and_keeps_what_was_written(client, records, tmp_path, monkeypatch):
    import pyarrow.parquet

    # The summary's write fails as on a full disk; the task files stay.
    real = pyarrow.parquet.write_table

    def full(table, where, *args, **kwargs):
        if Path(where).name.startswith(".summary.parquet."):
            raise OSError(28, "No space left on device")
        return real(table, where, *args, **kwargs)

    monkeypatch.setattr(pyarrow.parquet, "write_table", full)
    out = tmp_path / "out"
    with pytest.raises(awe.sweeps.OutputError) as e:
        awe.sweep(scenarios_spec(records), out, client, quiet=True)
    assert e.value.errno == 28 and str(e.value) == f"cannot write {out / 'summary.parquet'}: No space left on device"
    assert len(list((out / "tasks").glob("*.parquet"))) == 1
    assert not [p for p in out.iterdir() if p.name.endswith(".tmp")], "the temporary file is removed"
    # The command line: an output under a file is one line and exit 1.
    (tmp_path / "file").write_text("")
    spec = tmp_path / "s.toml"
    spec.write_text(f'records = ["{records["a"]}"]\n[run]\nscenarios = ["remote/ee"]\n')
    p = subprocess.run([str(SWEEP_BIN), str(spec), "--out", str(tmp_path / "file" / "out")], capture_output=True,
                       text=True, timeout=CHECK_TIMEOUT_S)
    assert p.returncode == 1 and "Traceback" not in p.stderr, p.stderr
    assert p.stderr == f"error: cannot write {tmp_path / 'file' / 'out'}: Not a directory (the files already written are kept: run again to resume)\n"


def test_the_sweeps_own_cluster_leaves_nothing_in_the_temp_folder(records, tmp_path):
    temp = tmp_path / "temp"
    temp.mkdir()
    spec = tmp_path / "s.toml"
    spec.write_text(f'records = ["{records["a"]}"]\n[evaluation]\nbootstrap = 0\n[run]\nscenarios = ["remote/ee"]\n')
    env = {k: v for k, v in os.environ.items() if not k.startswith("DASK_")}
    env["TMPDIR"] = str(temp)
    p = subprocess.run([str(SWEEP_BIN), str(spec), "--out", str(tmp_path / "out"), "--workers", "1", "--no-progress"],
                       capture_output=True, text=True, env=env, timeout=300)
    assert p.returncode == 0, p.stderr
    assert list(temp.iterdir()) == [], "the cluster's scratch folder is removed with it"


def test_ctrl_c_says_how_many_tasks_are_done_and_exits_130(client, records, scratch, tmp_path):
    spec = tmp_path / "sweep.toml"
    # Ten alphas, so that a task takes a second or so and the signal (sent
    # within 20 ms of the first result) lands mid-sweep.
    spec.write_text(
        f'records = ["{records["long"]}", "{records["a"]}", "{records["b"]}"]\n'
        '[grid]\nhorizon = [2, 3]\n[evaluation]\nalphas = "0.50:0.95:0.05"\nbootstrap = 0\n'
    )
    out = tmp_path / "out"
    proc = subprocess.Popen([str(SWEEP_BIN), str(spec), "--out", str(out), "--workers", "1", "--no-progress"],
                            stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=sweep_env(scratch),
                            preexec_fn=default_sigint)
    try:
        deadline = time.monotonic() + 240
        while proc.poll() is None and time.monotonic() < deadline:
            if (out / "tasks").exists() and list((out / "tasks").glob("*.parquet")):
                break
            time.sleep(0.02)
        assert proc.poll() is None, f"the sweep ended first: {proc.stderr.read()}"
        proc.send_signal(signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
            proc.wait()
    done = len(list((out / "tasks").glob("*.parquet")))
    assert proc.returncode == 130, err
    assert "Traceback" not in err, err
    assert err.endswith(f"interrupted: {done} of 6 tasks done; run again to resume\n"), err
    assert 1 <= done < 6
    # The rerun resumes: the finished tasks are skipped.
    res = awe.sweep(spec, out, client, quiet=True)
    assert res.ok and len(res.skipped) == done and len(res.ran) == 6 - done


def test_ctrl_c_while_a_result_is_saved_is_held_until_it_is_counted():
    # Once, under load: "interrupted: 0 of 6 tasks done" with one task's file
    # written (the signal landed between the save and the count), and a
    # traceback of distributed's on stderr (the signal landed in its sync()).
    from awe.sweeps.driver import _sigint_deferred

    previous = signal.signal(signal.SIGINT, signal.default_int_handler)
    try:
        steps = []
        with pytest.raises(KeyboardInterrupt):
            with _sigint_deferred():
                os.kill(os.getpid(), signal.SIGINT)
                steps.append("saved")
                steps.append("counted")
        assert steps == ["saved", "counted"], "the block ran to its end before the interrupt"
        assert signal.getsignal(signal.SIGINT) is signal.default_int_handler
        with _sigint_deferred():
            steps.append("no signal")
        assert steps[-1] == "no signal"
    finally:
        signal.signal(signal.SIGINT, previous)


def test_the_time_left_reads_as_a_duration():
    from awe.sweeps.driver import _duration

    cases = [(0.2, "1 s"), (40.4, "40 s"), (89, "89 s"), (91, "2 min"), (45 * 60, "45 min"), (89 * 60, "89 min"),
             (4.5 * 3600, "4 h 30 min"), (100 * 3600 + 59, "100 h 1 min")]
    assert [(x, _duration(x)) for x, _ in cases] == cases


def test_version():
    p = subprocess.run([str(SWEEP_BIN), "--version"], capture_output=True, text=True, timeout=60)
    assert p.returncode == 0 and p.stdout == f"awe-sweep {awe.__version__}\n", (p.stdout, p.stderr)

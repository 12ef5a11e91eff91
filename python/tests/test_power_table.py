"""The power surface as a table (METHOD.md section 12) through the Python
package: `awe.Params(power_table=...)` from a path, a DataFrame and arrays
gives the runs `awe run --power-table` gives with the same file (the
command line reads the file itself: an independent path to the same
numbers); bad tables are refused naming the line and column the cell has
in the file; the sweep sweeps over tables and keys its tasks on their
content."""

import csv
import json
import os
import subprocess
import warnings
from pathlib import Path

import numpy as np
import pytest

import awe
from awe.sweeps import load_spec, tasks_of

ROOT = Path(__file__).resolve().parents[2]
AWE_BIN = Path(os.environ.get("AWE_BIN", ROOT / "target" / "release" / "awe"))

SPEEDS = [float(v) for v in range(0, 31)]
HEIGHTS = [150.0, 400.0, 800.0]


def kite(v, h, scale=1.0):
    """A pumping-kite-like surface: consumes power in light wind, rated above
    11 m/s, more from higher up, cut out above 25 m/s."""
    if v > 25.0:
        return 0.0
    if v < 3.0:
        return -2.0
    return scale * 0.05 * min(v, 11.0) ** 3 * (1.0 + 4e-4 * (h - 150.0))


def values(scale=1.0):
    return [[kite(v, h, scale) for h in HEIGHTS] for v in SPEEDS]


def write_table(path, scale=1.0):
    lines = ["v_m_s," + ",".join(repr(h) for h in HEIGHTS)]
    for v, row in zip(SPEEDS, values(scale)):
        lines.append(repr(v) + "," + ",".join(repr(x) for x in row))
    path.write_text("# a kite for tests\n" + "\n".join(lines) + "\n")
    return path


def cli(*args):
    assert AWE_BIN.exists(), f"{AWE_BIN} missing: build it with `cargo build --release -p awe-cli`"
    return subprocess.run([str(AWE_BIN), *args], check=True, capture_output=True, text=True).stdout


def trajectory_csv(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {c: [float(r[c]) for r in rows] for c in rows[0] if c != "time"}


@pytest.fixture
def table(tmp_path):
    return write_table(tmp_path / "kite.csv")


RUN = dict(sensor="multiple", objective="ucb", alpha=0.6, bootstrap=0)


def test_path_dataframe_and_arrays_give_the_cli_run_to_the_bit(table, tmp_path):
    import pandas as pd

    out = tmp_path / "t.csv"
    cli("run", "--power-table", str(table), "--sensor", "multiple", "--objective", "ucb", "--alpha", "0.6",
        "--bootstrap", "0", "--trajectory", str(out))
    want = trajectory_csv(out)
    frame = pd.DataFrame(values(), index=SPEEDS, columns=HEIGHTS)
    # The file's layout (a v_m_s column); pandas' default float parser is
    # not exact to the last bit, its round-trip one is.
    read_back = pd.read_csv(table, comment="#", float_precision="round_trip")
    given = {
        "path": str(table),
        "PathLike": table,
        "DataFrame": frame,
        "DataFrame read from the file": read_back,
        "arrays": (np.array(SPEEDS), np.array(HEIGHTS), np.array(values())),
        "lists": (SPEEDS, HEIGHTS, values()),
    }
    for what, power_table in given.items():
        p = awe.Params(power_table=power_table)
        info = p.power()
        assert info["model"] == "table" and info["speeds"] == SPEEDS and info["heights"] == HEIGHTS, what
        got = awe.run(**RUN, params=p)["trajectory"]
        for c, column in want.items():
            assert got[c].tolist() == column, (what, c)
    # The table matters: the paper's model gives another run.
    paper = awe.run(**RUN)["trajectory"]
    assert paper["p1_kw"].tolist() != want["p1_kw"]
    # Negative generation (light wind) reaches p1 as it is.
    assert min(want["p1_kw"]) == -2.0


def test_study_and_compare_with_a_table_equal_the_cli(table, tmp_path):
    out = tmp_path / "study"
    cli("study", "--power-table", str(table), "--out", str(out), "--alphas", "0.6:0.8:0.2", "--bootstrap", "50")
    want = json.loads((out / "study.json").read_text())
    got = awe.study(params={"power_table": str(table)}, alphas="0.6:0.8:0.2", bootstrap=50, threads=1)
    for d in (want, got):
        del d["wall_time_s"]
    assert got == want
    assert got["power"]["model"] == "table" and got["power"]["path"] == str(table)
    assert got["power"]["sha256"] == __import__("hashlib").sha256(table.read_bytes()).hexdigest()
    paper = awe.study(alphas="0.6:0.8:0.2", bootstrap=0)
    assert paper["power"] == {"model": "paper"}
    assert paper["scenarios"][0]["mean_power_kw"] != got["scenarios"][0]["mean_power_kw"]

    week = tmp_path / "week.csv"
    rec = awe.read_record()
    with open(week, "w") as f:
        f.write("time," + ",".join(repr(float(h)) for h in rec.gates_m) + "\n")
        for t, row in zip(rec.times[:240], rec.speeds[:240]):
            f.write(repr(float(t)) + "," + ",".join(repr(float(x)) for x in row) + "\n")
    out = tmp_path / "compare"
    cli("compare", "--record", str(week), "--power-table", str(table), "--out", str(out), "--sensor", "single",
        "--planners", "dp,flow", "--bootstrap", "50")
    want = json.loads((out / "compare.json").read_text())
    got = awe.compare(str(week), sensor="single", planners="dp,flow", bootstrap=50, params=awe.Params(power_table=table))
    for d in (want, got):
        for row in d["rows"]:
            for k in ("solve_ms_median", "solve_ms_p99", "forecast_ms_median"):
                assert row.pop(k) >= 0
    assert got == want


def test_to_dict_and_repr_name_the_table(table):
    p = awe.Params(power_table=str(table), horizon=2)
    d = p.to_dict()
    assert d["power_table"] == str(table) and p.power_table == str(table)
    assert f"'power_table': '{table}'" in repr(p)
    assert awe.Params(**d) == p
    # The paper's model: no key, and the attribute is absent.
    assert "power_table" not in awe.Params().to_dict() and awe.Params(power_table=None) == awe.Params()
    assert awe.Params().power() == {"model": "paper"}
    with pytest.raises(AttributeError, match="power_table"):
        awe.Params().power_table
    # Arrays are named as such; the same values from a path are another table (another source).
    a = awe.Params(power_table=(SPEEDS, HEIGHTS, values()))
    assert a.to_dict()["power_table"] == "power_table (arrays)" and a != awe.Params(power_table=table)
    assert a == awe.Params(power_table=(np.array(SPEEDS), HEIGHTS, np.array(values())))
    assert len(a.power()["sha256"]) == 64


def test_bad_tables_name_line_column_and_parameter(tmp_path):
    import pandas as pd

    def refused(power_table, kind=ValueError):
        with pytest.raises(kind) as e:
            awe.Params(power_table=power_table)
        return str(e.value)

    bad = tmp_path / "bad.csv"
    files = [
        ("v_m_s,100,300\n0,1,1\n10,2,NaN\n", ":3:3: bad value `NaN`: expected a finite power"),
        ("v_m_s,300,100\n0,1,1\n10,2,2\n", ":1:3: height `100` is not above the previous one"),
        ("v_m_s,100\n5,1\n2,2\n", ":3:1: speed `2` is not above the previous one"),
        ("v_m_s,100\n0,1\n", ":3:1: 1 speed row(s); a power table needs at least two"),
        ("v_m_s,100,200\n0,1,1\n10,2\n", ":3:3: expected 3 fields"),
        ("v_m_s,100,high\n0,1,1\n10,2,2\n", ":1:3: bad power table header field `high`"),
        ("v_m_s,100\n" + "".join(f"{i / 10},1\n" for i in range(257)), ":258:1: more than 256 speeds (rows)"),
    ]
    for text, words in files:
        bad.write_text(text)
        msg = refused(str(bad))
        assert msg.startswith(f"{bad}{words}") or f"{bad}{words}" in msg, (text[:40], msg)
    assert refused(str(tmp_path / "missing.csv")).startswith(f"power table {tmp_path / 'missing.csv'}: ")

    s, h = np.arange(3.0), np.array([100.0, 300.0])
    arrays = [
        ((s, h, [[1, 1], [2, np.nan], [3, 3]]), "power_table (arrays):3:3: bad value `NaN`"),
        ((s, h[::-1], np.ones((3, 2))), "power_table (arrays):1:3: height `100` is not above"),
        ((s[::-1], h, np.ones((3, 2))), "power_table (arrays):3:1: speed `1` is not above"),
        ((s[:1], h, np.ones((1, 2))), "power_table (arrays):3:1: 1 speed row(s)"),
        ((s, h, [[1, 1], [2], [3, 3]]), "power_table (arrays):3:3: expected 3 fields"),
        ((s, ["100", "high"], np.ones((3, 2))), "power_table (arrays):1:3: bad power table header field `'high'`"),
        ((s, h, [[1, 1], [2, "x"], [3, 3]]), "power_table (arrays):3:3: bad value `'x'`: expected a number"),
        ((s, h, np.ones((2, 2))), "parameter `power_table`: power_table (arrays): 3 speeds but 2 rows of values"),
        ((np.arange(257.0), h, np.ones((257, 2))), "power_table (arrays):258:1: more than 256 speeds (rows)"),
        ((s, np.arange(65.0), np.ones((3, 65))), "power_table (arrays):1:66: more than 64 heights (columns)"),
    ]
    for args, words in arrays:
        msg = refused(args)
        assert msg.startswith(words), (words, msg)
    # Sizes are checked from the lengths before a value is converted: 1e9
    # zero-stride rows are refused at once.
    many = np.broadcast_to(np.float64(0.0), (10**9,))
    assert "more than 256 speeds" in refused((many, h, np.broadcast_to(1.0, (10**9, 2))))
    frame = pd.DataFrame([[1.0, 1.0], [2.0, np.nan]], index=[0.0, 10.0], columns=[100.0, 300.0])
    assert refused(frame).startswith("power_table (DataFrame):3:3: bad value `NaN`")
    frame = pd.DataFrame([[1.0], [2.0]], index=[0.0, 10.0], columns=["wind"])
    assert refused(frame).startswith("power_table (DataFrame):1:2: bad power table header field `'wind'`")
    for wrong in (3.5, {"a": 1}, (1, 2)):
        assert "parameter `power_table`" in refused(wrong, TypeError)
    assert "not a string" in refused(("0,1", HEIGHTS, values()), TypeError)
    # Through a dict of parameters too, as the study takes them.
    bad.write_text(files[0][0])
    with pytest.raises(ValueError, match=":3:3: bad value `NaN`"):
        awe.run(**RUN, params={"power_table": str(bad)})


def test_the_sweep_sweeps_over_tables_keyed_by_content(tmp_path, monkeypatch):
    """Two tables of a grid: two tasks with different results; the task keys
    follow the tables' content, not their paths; a changed table is another task."""
    import dask
    from distributed import Client, LocalCluster

    site = tmp_path / "site"
    (site / "tables").mkdir(parents=True)
    write_table(site / "tables" / "kite-a.csv")
    write_table(site / "tables" / "kite-b.csv", scale=1.5)
    rec = awe.read_record()
    with open(site / "days.csv", "w") as f:
        f.write("time," + ",".join(repr(float(h)) for h in rec.gates_m) + "\n")
        for t, row in zip(rec.times[:192], rec.speeds[:192]):
            f.write(repr(float(t)) + "," + ",".join(repr(float(x)) for x in row) + "\n")
    spec = site / "sweep.toml"
    spec.write_text(
        'records = ["days.csv"]\n[grid]\npower_table = ["tables/kite-a.csv", "tables/kite-b.csv"]\n'
        '[run]\nscenarios = ["remote/ee", "multiple/ee"]\n[evaluation]\nbootstrap = 0\n'
    )
    monkeypatch.chdir(tmp_path)  # relative to the spec's folder, not the working directory
    s = load_spec(Path("site") / "sweep.toml")
    assert s.grid == (("power_table", (str(Path("site/tables/kite-a.csv")), str(Path("site/tables/kite-b.csv")))),)
    tasks = tasks_of(s)
    assert len(tasks) == 2 and tasks[0].key != tasks[1].key
    assert tasks[0].params["power_table"] == str(site / "tables" / "kite-a.csv")
    # A copy elsewhere: the same task; the same path with other numbers: another.
    copy = tmp_path / "copy.csv"
    copy.write_bytes((site / "tables" / "kite-a.csv").read_bytes())
    moved = load_spec({"records": [str(site / "days.csv")], "params": {"power_table": str(copy)},
                       "run": {"scenarios": ["remote/ee", "multiple/ee"]}, "evaluation": {"bootstrap": 0}})
    assert tasks_of(moved)[0].key == tasks[0].key
    spec.write_text(spec.read_text().replace("kite-b.csv", "kite-c.csv"))
    with pytest.raises(awe.sweeps.SpecError) as e:
        load_spec(spec)
    assert "`grid (power_table = " in str(e.value) and "kite-c.csv" in str(e.value), str(e.value)
    spec.write_text(spec.read_text().replace("kite-c.csv", "kite-b.csv"))

    out = tmp_path / "out"
    scratch = tmp_path / "dask"
    with dask.config.set({"temporary-directory": str(scratch)}), LocalCluster(
        n_workers=1, threads_per_worker=1, processes=False, dashboard_address=":0", local_directory=str(scratch)
    ) as cluster, Client(cluster) as client:
        with warnings.catch_warnings(record=True) as caught:
            warnings.simplefilter("always")
            res = awe.sweep(spec, out, client, quiet=True)
        assert res.ok and len(res.ran) == 2
        # The figure labels the tables by file name: whole paths crowded the
        # axes out of the figure (matplotlib's tight layout gave up).
        assert not [w for w in caught if "layout" in str(w.message)], [str(w.message) for w in caught]
        assert (out / "remote_vs_multiple.svg").stat().st_size > 0
        rows = res.summary.to_pylist()
        by = {}
        for r in rows:
            by.setdefault(r["power_table"], {})[r["sensor"]] = r["mean_power_kw"]
        a, b = (by[str(site / "tables" / n)] for n in ("kite-a.csv", "kite-b.csv"))
        assert a != b
        # Each task is the single run with its table.
        for path, got in by.items():
            for sensor, power in got.items():
                want = awe.run(str(site / "days.csv"), sensor=sensor, objective="ee", bootstrap=0,
                               params={"power_table": path})
                assert power == want["metrics"]["mean_power_kw"], (path, sensor)
        # Resume: nothing to do; then an edited table reruns its task only.
        again = awe.sweep(spec, out, client, quiet=True)
        assert again.ran == [] and len(again.skipped) == 2
        write_table(site / "tables" / "kite-b.csv", scale=2.0)
        edited = awe.sweep(spec, out, client, quiet=True)
        assert edited.skipped == [tasks[0].id] and len(edited.ran) == 1 and edited.ran != [tasks[1].id]


def test_swept_tables_are_ticked_by_file_name(tmp_path):
    """The sweep's figure labels swept tables by file name: whole paths
    crowded the axes out of the figure (matplotlib gave up its layout)."""
    from types import SimpleNamespace

    import matplotlib
    import pyarrow as pa
    from awe.sweeps.outputs import _tick, write_figure

    assert _tick("power_table", "/a/long/folder/kite-a.csv") == "kite-a.csv"
    assert _tick("r_max", 0.02) == "0.02"
    deep = "/".join(["a-folder-with-a-rather-long-name"] * 4)
    tables = [f"/{deep}/kite-{c}.csv" for c in "ab"]
    spec = SimpleNamespace(swept=("power_table",), grid=(("power_table", tuple(tables)),))
    rows = [
        dict(task=f"t{i}", record="r.csv", kind="scenario", objective="expected_energy", alpha=None,
             sensor=sensor, mean_power_kw=power, power_table=table)
        for i, table in enumerate(tables)
        for sensor, power in (("remote", 30.0 + i), ("multiple", 27.0))
    ]
    with warnings.catch_warnings(), matplotlib.rc_context({"svg.fonttype": "none"}):
        warnings.simplefilter("error")
        path = write_figure(tmp_path, spec, pa.Table.from_pylist(rows))
    svg = path.read_text(encoding="utf-8")
    assert "kite-a.csv" in svg and "kite-b.csv" in svg and deep not in svg

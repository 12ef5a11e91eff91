"""The export limit (METHOD.md 14) through the Python package: `awe.run`,
`awe.study` and `awe.compare` with `export_limit=` (a number, a series file,
a sequence) and `cap_blind=` equal the `awe` program with `--export-limit`,
`--export-limit-file` and `--cap-blind`, bit for bit; bad caps are refused
with a ValueError naming the option and its limit."""

import csv
import json
import os
import subprocess
from pathlib import Path

import numpy as np
import pytest

import awe
from awe.sweeps import load_spec

ROOT = Path(__file__).resolve().parents[2]
AWE_BIN = Path(os.environ.get("AWE_BIN", ROOT / "target" / "release" / "awe"))
RECORD = ROOT / "planner" / "data" / "default_record.csv"


def cli(*args):
    assert AWE_BIN.exists(), f"{AWE_BIN} missing: build it with `cargo build --release -p awe-cli`"
    return subprocess.run([str(AWE_BIN), *args], check=True, capture_output=True, text=True).stdout


def cli_trajectory(tmp_path, *args):
    """`awe run ARGS --trajectory`: columns by name (time left out; an empty cap is NaN)."""
    path = tmp_path / "t.csv"
    cli("run", *args, "--bootstrap", "0", "--trajectory", str(path))
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    return {n: np.array([float(r[j]) if r[j] else np.nan for r in rows[1:]]) for j, n in enumerate(rows[0]) if n != "time"}


def caps_of_record():
    """A cap per interval of the default record: none, 0 and values between."""
    n = len(awe.read_record().times)
    pattern = [float("inf"), 30.0, 60.0, 0.0, 12.5, 45.0]
    return np.array([pattern[(k // 4) % len(pattern)] for k in range(n)])


def assert_same_trajectory(frame, want):
    for name, col in want.items():
        if name == "k":
            continue
        np.testing.assert_array_equal(frame[name].to_numpy(dtype=float), col, err_msg=name)


@pytest.mark.parametrize("blind", [False, True], ids=["aware", "blind"])
def test_run_with_a_constant_cap_equals_the_cli_to_the_bit(tmp_path, blind):
    flag = ["--cap-blind"] if blind else []
    want = cli_trajectory(tmp_path, "--sensor", "multiple", "--objective", "expected-energy", "--export-limit", "40", *flag)
    out = awe.run(sensor="multiple", objective="expected-energy", bootstrap=0, export_limit=40, cap_blind=blind)
    frame = out["trajectory"]
    assert list(frame.columns)[-2:] == ["cap_kw", "p1_curtailed_kw"]
    assert_same_trajectory(frame, want)
    assert frame["p1_kw"].max() <= 40.0 and (frame["cap_kw"] == 40.0).all()
    assert out["metrics"]["p1_curtailed_kw"] == pytest.approx(frame["p1_curtailed_kw"].mean(), rel=1e-12)


def test_a_series_as_file_and_as_sequence_equals_the_cli(tmp_path):
    caps = caps_of_record()
    with open(RECORD) as f:
        times = [r[0] for r in csv.reader(f)][1:]
    path = tmp_path / "caps.csv"
    path.write_text("time,cap_kw\n" + "".join(f"{t},{float(c)!r}\n" for t, c in zip(times, caps)))
    want = cli_trajectory(tmp_path, "--sensor", "remote", "--objective", "ucb", "--alpha", "0.7",
                          "--export-limit-file", str(path))  # fmt: skip
    kw = dict(sensor="remote", objective="ucb", alpha=0.7, bootstrap=0)
    from_file = awe.run(**kw, export_limit=str(path))["trajectory"]
    from_path = awe.run(**kw, export_limit=path)["trajectory"]
    from_array = awe.run(**kw, export_limit=caps)["trajectory"]
    from_list = awe.run(**kw, export_limit=list(caps))["trajectory"]
    for frame in (from_file, from_path, from_array, from_list):
        assert_same_trajectory(frame, want)
    assert np.isnan(from_array["cap_kw"][0]) and from_array["cap_kw"][4] == 30.0


def test_study_and_compare_with_a_cap_equal_the_cli(tmp_path):
    cli("study", "--out", str(tmp_path / "s"), "--alphas", "0.6:0.6:0.1", "--bootstrap", "0", "--export-limit", "50")
    want = json.loads((tmp_path / "s" / "study.json").read_text())
    got = awe.study(alphas="0.6:0.6:0.1", bootstrap=0, threads=1, export_limit=50.0)
    for d in (want, got):
        del d["wall_time_s"]
    assert got == want and got["export_limit"] is not None
    cli("compare", "--out", str(tmp_path / "c"), "--sensor", "single", "--planners", "dp,flow", "--bootstrap", "0",
        "--export-limit", "50", "--cap-blind")  # fmt: skip
    want = json.loads((tmp_path / "c" / "compare.json").read_text())
    got = awe.compare(sensor="single", planners="dp,flow", bootstrap=0, export_limit=50, cap_blind=True)
    for d in (want, got):
        for row in d["rows"]:
            for k in ("solve_ms_median", "solve_ms_p99", "forecast_ms_median"):
                assert row.pop(k) >= 0
    assert got == want


def test_no_cap_keeps_the_run():
    base = awe.run(sensor="single", objective="expected-energy", bootstrap=0)
    for none in (None, float("inf"), 1e30, 5e300):
        out = awe.run(sensor="single", objective="expected-energy", bootstrap=0, export_limit=none)
        assert list(out["trajectory"].columns) == list(awe.TRAJECTORY_COLUMNS)
        assert out["trajectory"].equals(base["trajectory"]) and out["metrics"] == base["metrics"]


@pytest.mark.parametrize(
    "value, message",
    [
        (-1.0, "`export_limit` = -1 kW: expected a cap >= 0 kW"),
        (float("nan"), "`export_limit` = NaN kW: expected a cap >= 0 kW"),
        ([10.0, -2.0], "cap -2 kW of interval 1: expected a cap >= 0 kW"),
        ([10.0, 20.0], "2 cap(s) for a season of 2976 interval(s)"),
    ],
)
def test_bad_caps_are_refused_naming_the_option_and_its_limit(value, message):
    with pytest.raises(ValueError) as e:
        awe.run(sensor="single", objective="expected-energy", bootstrap=0, export_limit=value)
    assert message in str(e.value) and "export_limit" in str(e.value), str(e.value)


def test_bad_cap_options_are_refused_before_any_run(tmp_path):
    with pytest.raises(ValueError, match="`cap_blind` = True needs an `export_limit`"):
        awe.run(sensor="single", objective="expected-energy", cap_blind=True)
    with pytest.raises(TypeError, match="export_limit"):
        awe.run(sensor="single", objective="expected-energy", export_limit=True)
    with pytest.raises(ValueError, match="export limit .*missing.csv"):
        awe.run(sensor="single", objective="expected-energy", export_limit=str(tmp_path / "missing.csv"))


def test_sweeps_take_the_cap_options(tmp_path):
    base = {"records": [str(RECORD)], "run": {"what": "scenarios", "scenarios": ["single/ee"]}}
    spec = load_spec({**base, "evaluation": {"export_limit": 40.0, "cap_blind": True}})
    assert spec.evaluation["export_limit"] == 40.0 and spec.evaluation["cap_blind"] is True
    swept = load_spec({**base, "grid": {"export_limit": [20.0, 60.0]}})
    assert [v for k, vs in swept.grid for v in vs] == [20.0, 60.0]
    with pytest.raises(ValueError, match="export_limit"):
        load_spec({**base, "evaluation": {"export_limit": -5.0}})
    with pytest.raises(ValueError, match="cap_blind is for scenarios"):
        load_spec({"records": [str(RECORD)], "evaluation": {"export_limit": 40.0, "cap_blind": True}})

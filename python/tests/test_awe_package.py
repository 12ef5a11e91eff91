"""The `awe` Python package against the `awe` command line: the same study
report, the same trajectories to the last bit, the record errors with their
location, the parameter checks, and runs in parallel Python threads."""

import csv
import json
import math
import os
import subprocess
import threading
from datetime import datetime, timezone
from decimal import Decimal
from pathlib import Path

import numpy as np
import pytest

import awe

ROOT = Path(__file__).resolve().parents[2]
AWE_BIN = Path(os.environ.get("AWE_BIN", ROOT / "target" / "release" / "awe"))


def cli(*args, cwd=None):
    assert AWE_BIN.exists(), f"{AWE_BIN} missing: build it with `cargo build --release -p awe-cli`"
    return subprocess.run([str(AWE_BIN), *args], check=True, capture_output=True, text=True, cwd=cwd).stdout


def seconds(text):
    """A time of the trajectory CSV: ISO 8601 UTC or plain seconds."""
    if text.endswith("Z"):
        return datetime.strptime(text, "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=timezone.utc).timestamp()
    return float(text)


STUDY_ARGS = dict(alphas="0.50:0.90:0.20", train_days=10.0, sigma="online", bootstrap=300)


def test_study_equals_cli_study_json(tmp_path):
    cli(
        "study", "--out", str(tmp_path), "--alphas", STUDY_ARGS["alphas"], "--train-days", "10",
        "--sigma", "online", "--bootstrap", "300",
    )
    want = json.loads((tmp_path / "study.json").read_text())
    # The CLI computes on three threads, this on one: the results must not care.
    got = awe.study(**STUDY_ARGS, threads=1)
    assert got["wall_time_s"] > 0
    for d in (want, got):
        del d["wall_time_s"]
    # Same record (the embedded season): its path and SHA-256 agree too.
    assert got == want


def test_study_of_a_read_record_names_it(tmp_path):
    path = tmp_path / "season.csv"
    cli("synth", "--seed", "7", "--out", str(path))
    rec = awe.read_record(str(path))
    out = tmp_path / "out"
    cli("study", "--record", str(path), "--out", str(out), "--alphas", "0.6:0.6:0.1", "--bootstrap", "0")
    want = json.loads((out / "study.json").read_text())
    got = awe.study(rec, alphas="0.6:0.6:0.1", bootstrap=0)
    for d in (want, got):
        del d["wall_time_s"]
    assert got["record"]["sha256"] == want["record"]["sha256"] == rec.sha256
    assert got == want


@pytest.mark.parametrize(
    "cli_args, kwargs",
    [
        (["--sensor", "multiple", "--objective", "ucb", "--alpha", "0.6"],
         dict(sensor="multiple", objective="ucb", alpha=0.6)),
        (["--sensor", "remote", "--objective", "expected-energy", "--train-days", "7", "--forecast", "memory"],
         dict(sensor="remote", objective="expected-energy", train_days=7.0, forecast="memory")),
        (["--baseline", "fixed-trained-best", "--train-days", "5"], dict(baseline="fixed-trained-best", train_days=5.0)),
        (["--sensor", "multiple", "--objective", "expected-energy", "--forecast", "gpkf"],
         dict(sensor="multiple", objective="expected-energy", forecast="gpkf")),
        (["--sensor", "single", "--objective", "ucb", "--alpha", "0.7", "--forecast", "shear", "--train-days", "7",
          "--sigma", "online"],
         dict(sensor="single", objective="ucb", alpha=0.7, forecast="shear", train_days=7.0, sigma="online")),
    ],
)
def test_run_equals_cli_trajectory_to_the_bit(tmp_path, cli_args, kwargs):
    csv_path = tmp_path / "t.csv"
    cli("run", *cli_args, "--bootstrap", "0", "--trajectory", str(csv_path))
    assert_trajectory_is_the_csv(awe.run(**kwargs, bootstrap=0), csv_path)


def assert_trajectory_is_the_csv(out, csv_path):
    """`awe.run`'s trajectory is the CSV of `awe run --trajectory`, bit for bit."""
    with open(csv_path, newline="") as f:
        rows = list(csv.reader(f))
    assert rows[0] == list(awe.TRAJECTORY_COLUMNS)
    frame = out["trajectory"]
    assert list(frame.columns) == rows[0]
    assert len(frame) == len(rows) - 1
    for c, name in enumerate(rows[0]):
        want = [seconds(r[c]) if name == "time" else float(r[c]) for r in rows[1:]]
        got = frame[name].tolist()
        if name == "time":  # UTC datetimes in Python, ISO 8601 UTC in the CSV
            assert frame[name].dt.tz is not None and str(frame[name].dt.tz) == "UTC"
            got = [t.timestamp() for t in got]
        assert got == want, name
    assert math.isclose(out["metrics"]["mean_power_kw"], frame["net_kw"].mean(), rel_tol=1e-12)


def test_run_reports_interval_and_evaluation():
    out = awe.run(baseline="omniscient", train_days=3.0, bootstrap=200)
    lo, hi = out["ci95"]
    assert lo <= out["metrics"]["mean_power_kw"] <= hi
    assert out["evaluation"]["train_intervals"] == out["first"] == 144
    assert out["metrics"]["ratio"] == 1.0


def test_record_roundtrip_and_from_arrays():
    rec = awe.read_record()
    assert rec.speeds.shape == (len(rec.times), len(rec.gates_m))
    assert rec.interval_s == 1800.0
    again = awe.Record.from_arrays(rec.times, rec.gates_m, rec.speeds)
    assert np.array_equal(again.speeds, rec.speeds) and np.array_equal(again.times, rec.times)
    assert again.source == "arrays"
    a = awe.run(rec, sensor="single", objective="ee", bootstrap=0)
    b = awe.run(again, sensor="single", objective="ee", bootstrap=0)
    assert a["metrics"] == b["metrics"]
    frame = rec.to_pandas()
    assert frame.shape == rec.speeds.shape and list(frame.columns) == list(rec.gates_m)


def test_from_arrays_checks_sizes_first_and_names_array_and_index():
    # 1e8 rows of 4 gates, as zero-stride views (no memory): refused from the
    # shapes at once, before a value is copied or read.
    many = np.broadcast_to(np.float64(0.0), (10**8,))
    with pytest.raises(awe.RecordError) as e:
        awe.Record.from_arrays(many, np.array([150.0, 200.0, 250.0, 300.0]), np.broadcast_to(1.0, (10**8, 4)))
    assert "100000000" in str(e.value) and "MAX_INTERVALS" in str(e.value), str(e.value)
    with pytest.raises(awe.RecordError, match="MAX_RECORD_VALUES"):
        awe.Record.from_arrays(np.arange(2.0) * 1800, np.arange(2_000_001.0), np.broadcast_to(1.0, (2, 2_000_001)))
    t, h = np.arange(3) * 1800.0, np.array([150.0, 200.0])
    cases = [
        ((t, np.array([200.0, 150.0]), np.ones((3, 2))), "arrays: gates_m[1] = 150: above gates_m[0] = 200"),
        ((t[::-1], h, np.ones((3, 2))), "arrays: times[1] = 1800: after times[0] = 3600"),
        ((np.array([0.0, np.nan, 3600.0]), h, np.ones((3, 2))), "arrays: times[1] = NaN: a finite time"),
        ((t, h, np.array([[1.0, 2.0], [3.0, -4.0], [5.0, 6.0]])), "arrays: speeds[1, 1] = -4: a speed (m/s) within [0, 120]"),
        ((t, h, np.array([[1.0, 2.0], [3.0, np.nan], [5.0, 6.0]])), "arrays: 1 missing value(s)"),
    ]
    for args, words in cases:
        with pytest.raises(awe.RecordError) as e:
            awe.Record.from_arrays(*args)
        assert str(e.value).startswith(words), str(e.value)
    # Missing values filled as a read file's are; strided input reads row by row.
    filled = awe.Record.from_arrays(t, h, np.array([[1.0, 2.0], [3.0, np.nan], [5.0, 6.0]]), fill=True)
    assert filled.speeds[1, 1] == 4.0  # linear in time between 2 and 6
    strided = awe.Record.from_arrays(t, h, np.arange(12.0).reshape(3, 4)[:, ::2])
    assert strided.speeds.tolist() == [[0.0, 2.0], [4.0, 6.0], [8.0, 10.0]]
    # The same values give the same record and the same SHA-256.
    rec = awe.read_record()
    a, b = (awe.Record.from_arrays(rec.times, rec.gates_m, rec.speeds) for _ in range(2))
    assert a.sha256 == b.sha256 and len(a.sha256) == 64 and np.array_equal(a.speeds, rec.speeds)


def test_from_arrays_takes_array_likes_and_datetimes_and_pandas_round_trips():
    import pandas as pd

    rec = awe.read_record()
    want = awe.Record.from_arrays(rec.times[:4], rec.gates_m, rec.speeds[:4])
    # Lists, ints, float32 speeds exactly representable: the same record.
    t = [int(x) for x in rec.times[:4]]
    h = [int(x) for x in rec.gates_m]
    halves = np.round(rec.speeds[:4] * 2) / 2  # float32 holds halves exactly
    a = awe.Record.from_arrays(t, h, halves.astype(np.float32))
    assert np.array_equal(a.times, want.times) and np.array_equal(a.gates_m, want.gates_m)
    assert np.array_equal(a.speeds, halves)
    # datetime64, a naive DatetimeIndex (taken as UTC) and a tz-aware one (converted to UTC).
    utc = pd.to_datetime(rec.times[:4], unit="s", utc=True)
    for times in (utc.tz_localize(None).to_numpy(), utc.tz_localize(None), utc.tz_convert("America/Denver")):
        b = awe.Record.from_arrays(times, rec.gates_m, rec.speeds[:4])
        assert np.array_equal(b.times, want.times) and b.sha256 == want.sha256, type(times)
    # to_pandas: a UTC DatetimeIndex; from_pandas reads it back (index or a time column).
    frame = rec.to_pandas()
    assert str(frame.index.tz) == "UTC" and frame.index[0] == pd.Timestamp("2014-07-01T00:00:00Z")
    back = awe.Record.from_pandas(frame)
    assert np.array_equal(back.times, rec.times) and np.array_equal(back.speeds, rec.speeds)
    assert np.array_equal(back.gates_m, rec.gates_m)
    with_column = frame.reset_index()
    with_column.columns = ["time"] + [str(c) for c in frame.columns]
    assert np.array_equal(awe.Record.from_pandas(with_column).times, rec.times)
    # Bad input names the argument, the column or the row.
    with pytest.raises(TypeError, match="times: expected numbers, got an array of <U"):
        awe.Record.from_arrays(["a", "b"], [150.0], [[1.0], [2.0]])
    with pytest.raises(ValueError, match=r"speeds has 1 dimension\(s\)"):
        awe.Record.from_arrays([0, 1800], [150.0], [1.0, 2.0])
    with pytest.raises(awe.RecordError, match=r"arrays: times\[1\] = NaN"):
        awe.Record.from_arrays(np.array(["2014-07-01T00:00", "NaT"], dtype="datetime64[s]"), [150.0], [[1.0], [2.0]])
    with pytest.raises(ValueError, match="column 'wind': expected a gate height in m"):
        awe.Record.from_pandas(pd.DataFrame({"wind": [1.0, 2.0]}, index=[0.0, 1800.0]))
    # Sizes from the shapes, before int times would be converted (1e8 zero-stride rows).
    with pytest.raises(awe.RecordError, match="MAX_INTERVALS"):
        awe.Record.from_arrays(np.broadcast_to(np.int64(0), (10**8,)), [150], np.broadcast_to(1, (10**8, 1)))


def test_record_errors_carry_path_line_column(tmp_path):
    bad = tmp_path / "bad.csv"
    bad.write_text("time,150,200\n0,1,2\n1800,1,x\n3600,1,2\n")
    with pytest.raises(awe.RecordError) as e:
        awe.read_record(str(bad))
    assert isinstance(e.value, ValueError)
    assert (e.value.path, e.value.line, e.value.column) == (str(bad), 3, 3)
    assert str(bad) in str(e.value)
    with pytest.raises(awe.RecordError) as e:
        awe.read_record(str(tmp_path / "missing.csv"))
    assert e.value.path == str(tmp_path / "missing.csv") and e.value.line is None and e.value.column is None
    with pytest.raises(awe.RecordError) as e:
        awe.Record.from_arrays(np.array([0.0, 1800.0, 3000.0]), np.array([150.0, 200.0]), np.ones((3, 2)))
    assert e.value.path == "arrays" and e.value.line is None
    assert str(e.value).startswith("arrays: times[2] = 3000: 1200 s after times[1], but the record's interval is 1800 s")
    with pytest.raises(ValueError, match="shape"):
        awe.Record.from_arrays(np.array([0.0, 1800.0]), np.array([150.0, 200.0]), np.ones((3, 2)))
    # A record interval other than tau is refused by the run, naming both.
    rec = awe.Record.from_arrays(np.arange(10) * 600.0, np.array([150.0, 200.0]), np.ones((10, 2)))
    with pytest.raises(ValueError, match="tau"):
        awe.run(rec, baseline="omniscient")


def test_params_validate_like_the_cli():
    p = awe.Params(horizon=4, k3=2.0)
    assert p.horizon == 4 and p.k3 == 2.0 and p.k1 == 0.0579 and p.h_start is None
    assert p == awe.Params(k3=2.0, horizon=4)
    cases = [
        (dict(horizon=0), "parameter `horizon` = 0 must lie within [1, 48]"),
        (dict(horizon=49), "parameter `horizon` = 49 must lie within [1, 48]"),
        (dict(r_max=-1.0), "parameter `r_max` = -1 must lie within (0, 1]"),
        (dict(v_cap=float("nan")), "parameter `v_cap` = NaN"),
        (dict(h_start=2000.0), "h_start"),
        (dict(h_min=1000.0, h_max=150.0), "h_min = 1000 m must be below h_max = 150 m"),
        (dict(samples=-3), "parameter `samples` = -3 must lie within [1, 10000]"),
        (dict(horizn=4), "unknown parameter `horizn`"),
    ]
    for kwargs, words in cases:
        with pytest.raises(ValueError) as e:
            awe.Params(**kwargs)
        assert words in str(e.value), (kwargs, str(e.value))
    with pytest.raises(TypeError, match="horizon"):
        awe.Params(horizon=1.5)
    with pytest.raises(ValueError, match="alpha"):
        awe.run(sensor="single", objective="ucb", alpha=1.5)
    with pytest.raises(ValueError, match="train_days"):
        awe.run(baseline="fixed-trained-best")
    with pytest.raises(ValueError, match="unknown sensor"):
        awe.run(sensor="dual", objective="ee")
    for threads in (0, 17):
        with pytest.raises(ValueError, match=f"threads = {threads}: expected 1 to 16"):
            awe.study(threads=threads)
    assert awe.run(baseline="omniscient", params={"horizon": 2}, bootstrap=0)["metrics"]["ratio"] == 1.0


def test_numpy_scalars_and_messages_in_the_users_terms():
    # numpy scalars are numbers and integers like Python's own.
    p = awe.Params(horizon=np.int64(3), samples=np.uint16(500), k1=np.float32(0.0625), v_r=np.float64(6.5))
    assert (p.horizon, p.samples, p.k1, p.v_r) == (3, 500, 0.0625, 6.5)
    refused = [
        (dict(horizon=True), TypeError, "parameter `horizon` = True: expected an integer, got bool"),
        (dict(horizon=np.bool_(True)), TypeError, "parameter `horizon` = np.True_: expected an integer"),
        (dict(horizon=3.0), TypeError, "parameter `horizon` = 3.0: expected an integer, got float"),
        (dict(k1=False), TypeError, "parameter `k1` = False: expected a number, not a bool"),
        (dict(k1="1"), TypeError, "parameter `k1` = '1': expected a number, got str"),
        # Beyond the float range: said so, with the value shortened.
        (dict(k1=10**400), ValueError, "parameter `k1` = 10000000000000000000... (401 characters): too large"),
        (dict(horizon=2**70), ValueError, "parameter `horizon` = 1180591620717411303424 must lie within [1, 48]"),
        (dict(horizon=np.int64(-2)), ValueError, "parameter `horizon` = -2 must lie within [1, 48]"),
        (dict(samples=np.int64(10**6)), ValueError, "parameter `samples` = 1000000 must lie within [1, 10000]"),
    ]
    for kwargs, kind, words in refused:
        with pytest.raises(kind) as e:
            awe.Params(**kwargs)
        assert words in str(e.value), (kwargs, str(e.value))
    # The alpha sweep (the planner's parser): a step that is not finite, an
    # alpha that rounds to 0, too many alphas, in the user's own text.
    alphas = [
        ("0.5:1:inf", "option `alphas` = 0.5:1:inf: expected start:stop:step with 0 < start <= stop <= 1 and a finite step"),
        ("nan:1:0.1", "option `alphas` = nan:1:0.1: expected start:stop:step"),
        ("5e-324:5e-324:1", "option `alphas` = 5e-324:5e-324:1: expected alphas of at least 1e-12"),
        ("0.5:1:1e-300", "the number of alphas"),
    ]
    for text, words in alphas:
        for check in (lambda: awe.study(alphas=text), lambda: awe._awe._check_study(alphas=text)):
            with pytest.raises(ValueError) as e:
                check()
            assert words in str(e.value), (text, str(e.value))


CONFIGS = [
    dict(sensor="multiple", objective="ucb", alpha=0.7, bootstrap=100),
    dict(sensor="single", objective="probability-of-improvement", train_days=5.0, sigma="online", bootstrap=100),
]


def _same(a, b):
    assert a["metrics"] == b["metrics"] and a["ci95"] == b["ci95"] and a["label"] == b["label"]
    assert a["trajectory"].equals(b["trajectory"])


def test_threads_give_the_sequential_results():
    sequential = [awe.run(**c) for c in CONFIGS]
    results = [None] * len(CONFIGS)

    def work(i):
        results[i] = awe.run(**CONFIGS[i])

    threads = [threading.Thread(target=work, args=(i,)) for i in range(len(CONFIGS))]
    for t in threads:
        t.start()
    for t in threads:
        t.join()
    for a, b in zip(sequential, results):
        _same(a, b)


def test_a_computing_thread_does_not_block_python():
    """While a thread computes, the main thread keeps running Python code: it
    counts loop iterations until the computation ends. With the GIL held for
    the whole computation it could not run at all between the start and the
    end of the call (a handful of iterations at most)."""
    started, finished = threading.Event(), threading.Event()
    result = {}

    def work():
        started.set()
        result["out"] = awe.study(alphas="0.6:0.6:0.1", bootstrap=0)
        finished.set()

    t = threading.Thread(target=work)
    t.start()
    started.wait()
    count = 0
    while not finished.is_set():
        count += 1
    t.join()
    assert result["out"]["scenarios"]
    print("iterations while computing:", count)
    assert count > 100_000, count


def test_compare_equals_cli_compare_json(tmp_path):
    rec = awe.read_record()
    path = tmp_path / "week.csv"
    with open(path, "w") as f:
        f.write("time," + ",".join(repr(float(h)) for h in rec.gates_m) + "\n")
        for t, row in zip(rec.times[:240], rec.speeds[:240]):
            f.write(repr(float(t)) + "," + ",".join(repr(float(x)) for x in row) + "\n")
    out = tmp_path / "out"
    cli("compare", "--record", str(path), "--out", str(out), "--sensor", "single", "--planners", "dp,flow",
        "--bootstrap", "100")
    want = json.loads((out / "compare.json").read_text())
    got = awe.compare(str(path), sensor="single", planners="dp,flow", bootstrap=100)
    timing = ("solve_ms_median", "solve_ms_p99", "forecast_ms_median")
    for d in (want, got):
        for row in d["rows"]:
            for k in timing:
                assert row.pop(k) >= 0
    assert got == want


def test_estimate_sigma_is_the_study_sigma(tmp_path):
    """`awe.estimate_sigma` is the Sigma `awe study` reports (full record, no
    split), over the operating gates the parameters select."""
    for params, flags in ((None, []), (awe.Params(h_min=300.0, h_max=800.0), ["--h-min", "300", "--h-max", "800"])):
        out = tmp_path / str(len(flags))
        cli("study", "--out", str(out), "--alphas", "0.6:0.6:0.1", "--bootstrap", "0", *flags)
        (hh, ht), (_, tt) = json.loads((out / "study.json").read_text())["sigma"]
        assert awe.estimate_sigma(None, params) == (hh, ht, tt)
    full, narrow = awe.estimate_sigma(), awe.estimate_sigma(params=dict(h_min=300.0, h_max=800.0))
    assert full != narrow
    with pytest.raises(ValueError, match="h_min"):
        awe.estimate_sigma(params=dict(h_min=990.0, h_max=1000.0))


def test_ratio_is_none_without_positive_omniscient_power():
    """METHOD.md 8: with every power negative (a rated speed of 1 mm/s) a
    ratio of two negative powers would rank a worse policy above 1, so it is
    undefined; with positive power it is a number at most 1."""
    worst = awe.run(baseline="fixed-worst", params={"v_r": 1e-3}, bootstrap=0)
    assert worst["metrics"]["mean_power_kw"] < 0
    assert worst["metrics"]["ratio"] is None
    ok = awe.run(baseline="fixed-worst", bootstrap=0)
    assert 0 < ok["metrics"]["ratio"] <= 1


def _num_rule(x):
    """The number format of every message (the CLI's and the FMU's
    ``planner::num``), restated from Python's ``repr`` (itself the shortest
    round trip): positional within [1e-4, 1e6), else scientific as
    ``1.5e-7`` (no ``+``, no leading zeros in the exponent)."""
    if math.isnan(x):
        return "NaN"
    if math.isinf(x):
        return "inf" if x > 0 else "-inf"
    sign = "-" if math.copysign(1.0, x) < 0 else ""
    if x == 0:
        return sign + "0"
    _, digits, exp = Decimal(repr(abs(x))).normalize().as_tuple()
    digits = "".join(map(str, digits))
    if 1e-4 <= abs(x) < 1e6:
        if exp >= 0:
            return sign + digits + "0" * exp
        point = len(digits) + exp
        if point > 0:
            return sign + digits[:point] + "." + digits[point:]
        return sign + "0." + "0" * -point + digits
    mantissa = digits[0] + ("." + digits[1:] if len(digits) > 1 else "")
    return f"{sign}{mantissa}e{exp + len(digits) - 1}"


def test_numbers_in_messages_have_one_format():
    """`awe._awe._num` is the planner's number format (the one helper of the
    package's messages): equal to its rule restated here on thousands of
    doubles of every magnitude, and read back exactly."""
    rng = np.random.default_rng(20140701)
    values = [0.0, -0.0, 1800.0, 0.0579, 1e6, 999999.0, 1e-4, 9e-5, 1e300, -1e308, 5e-324, 2.2250738585072014e-308,
              1.7976931348623157e308, float("nan"), float("inf"), -float("inf"), 0.1 + 0.2, 1 / 3, 1234567.0]
    for edge in (1e-4, 1e6):
        values += [math.nextafter(edge, 0.0), math.nextafter(edge, math.inf), -edge]
    values += list(rng.integers(0, 2**63, size=5000, dtype=np.uint64).view(np.float64))  # random bit patterns
    values += list(10.0 ** rng.uniform(-320, 308, size=3000) * rng.choice([-1.0, 1.0], size=3000))
    for x in map(float, values):
        text = awe._awe._num(x)
        assert text == _num_rule(x), (x, text)
        if math.isfinite(x):
            assert float(text) == x and math.copysign(1.0, float(text)) == math.copysign(1.0, x), (x, text)
            assert len(text) <= 25, text
    assert (awe._awe._num(1e300), awe._awe._num(1.5e-7), awe._awe._num(1234567.0)) == ("1e300", "1.5e-7", "1.234567e6")


def test_the_record_path_prints_numbers_short():
    # Once: `gates_m[0] = 1000...` (301 digits) for 1e300, and so for speeds, times and height_offset.
    t, h, ones = np.arange(3) * 1800.0, np.array([150.0, 200.0]), np.ones((3, 2))
    cases = [
        ((np.array([0.0, 1800.0, 1e300]), h, ones), "arrays: times[2] = 1e300: a finite time"),
        ((np.array([1e11, 1e11, 1e11]), h, ones), "arrays: times[1] = 1e11: after times[0] = 1e11"),
        ((t, np.array([1e300, 2e300]), ones), "arrays: gates_m[0] = 1e300: a height (m) within [0, 20000]"),
        ((t, np.array([150.0, 1.5e-7]), ones), "arrays: gates_m[1] = 1.5e-7: above gates_m[0] = 150"),
        ((t, h, np.array([[1.0, 2.0], [3.0, 1e300], [5.0, 6.0]])), "arrays: speeds[1, 1] = 1e300: a speed (m/s)"),
        ((np.array([0.0, 1.8e6, 3.6e6 + 7]), h, ones),
         "arrays: times[2] = 3.600007e6: 1.800007e6 s after times[1], but the record's interval is 1.8e6 s"),
    ]
    for args, words in cases:
        with pytest.raises(awe.RecordError) as e:
            awe.Record.from_arrays(*args)
        assert str(e.value).startswith(words), str(e.value)
    ds = awe.read_record().to_xarray()
    with pytest.raises(awe.RecordError) as e:
        awe.Record.from_xarray(ds, height_offset=1e308)
    assert str(e.value) == (
        "wind_speed: `height`[0] = -1e308: a height (m) within [0, 20000] (limits::MAX_ALTITUDE_M) "
        "(the height coordinate less height_offset = 1e308 m)"
    ), str(e.value)
    for offset in (math.inf, math.nan):
        with pytest.raises(ValueError, match=f"height_offset = {awe._awe._num(offset)}: expected the ground's height"):
            awe.Record.from_xarray(ds, height_offset=offset)


def test_the_bootstrap_bound_reads_as_it_is():
    # Once: "[1, 1e6]" although 0 (off) is accepted, and "expected a count >= 0" for 2**64.
    assert awe.run(baseline="omniscient", bootstrap=0)["ci95"] is None
    bound = "expected a count within [0, 1000000] (0 = off; limits::MAX_RESAMPLES)"
    given = [(-1, "-1"), (10**6 + 1, "1000001"), (2**64, "18446744073709551616"), (np.int64(-5), "-5"),
             (10**40, "10000000000000000000... (41 characters)")]
    for n, text in given:
        for check in (lambda: awe.run(baseline="omniscient", bootstrap=n), lambda: awe._awe._check_study(evaluation={"bootstrap": n})):
            with pytest.raises(ValueError) as e:
                check()
            assert str(e.value) == f"option `bootstrap` = {text}: {bound}", str(e.value)


def test_the_evaluation_options_reach_the_extension_as_one_checked_dict():
    # run, study and compare pass train_days, sigma, forecast and bootstrap
    # on as one dict: each is read by its name, the same check for every
    # entry point, and a key or type the extension does not know is named.
    checks = [
        lambda e: awe._awe._check_study(evaluation=e),
        lambda e: awe._awe._check_run({"baseline": "omniscient"}, evaluation=e),
    ]
    for check in checks:
        assert check(None) is not None and check({}) is not None
        with pytest.raises(TypeError, match="unknown evaluation option 'seed': expected one of train_days, sigma"):
            check({"seed": 1})
        with pytest.raises(TypeError, match="option `train_days` = 'ten': expected a number of days"):
            check({"train_days": "ten"})
        with pytest.raises(TypeError, match="option `train_days` = True: expected a number of days"):
            check({"train_days": True})
        with pytest.raises(TypeError, match="option `sigma` = 3: expected a string"):
            check({"sigma": 3})
        with pytest.raises(ValueError, match="forecast"):
            check({"forecast": "crystal-ball"})
        with pytest.raises(ValueError, match="train_days"):
            check({"sigma": "train"})
    with pytest.raises(TypeError, match="unknown key 'altitude' of what `run` flies: expected one of sensor"):
        awe._awe._check_run({"altitude": 300})
    with pytest.raises(TypeError, match="option `alpha` = '0.9': expected a number"):
        awe._awe._check_run({"sensor": "single", "objective": "ucb", "alpha": "0.9"})
    assert awe._awe._check_run({"sensor": "multiple", "objective": "ucb", "alpha": 0.75}) == (
        "scenario", "multiple", "ucb", 0.75)
    # The public functions build the dict from their keywords: the same
    # refusals, and None for an option is its default.
    with pytest.raises(TypeError, match="option `train_days` = 'ten'"):
        awe.run(baseline="omniscient", train_days="ten")
    a = awe.run(baseline="fixed-best", bootstrap=0)
    b = awe.run(baseline="fixed-best", bootstrap=0, sigma=None, train_days=None)
    assert a["metrics"] == b["metrics"]


def test_a_params_key_that_is_not_a_name_is_named():
    # Once: a bare PyO3 TypeError ("'int' object cannot be converted to 'PyString'").
    words = "params: key 1 (int): expected a parameter name, a str (one of h_min, h_max"
    calls = [
        lambda p: awe.run(baseline="omniscient", params=p, bootstrap=0),
        lambda p: awe.study(params=p, bootstrap=0),
        lambda p: awe.compare(params=p, bootstrap=0),
        lambda p: awe.estimate_sigma(params=p),
        lambda p: awe.fmu.simulate(params=p, setpoint=[150.0] * 2976),
    ]
    for call in calls:
        for params in ({1: 2}, {"horizon": 2, 1: 2}):
            with pytest.raises(TypeError) as e:
                call(params)
            assert str(e.value).startswith(words), str(e.value)
    with pytest.raises(TypeError, match=r"params: key b'horizon' \(bytes\): expected a parameter name"):
        awe.run(baseline="omniscient", params={b"horizon": 2})


def test_a_convex_season_beyond_its_work_bound_is_refused_before_it_runs():
    # Once: `awe.run(planner="flow")` at horizon 24 computed for minutes.
    words = ["planner `flow` runs 2975 planning epochs", "(MAX_CONVEX_WORK)", "the largest horizon that fits is 17 (horizon=17)"]
    for call in (
        lambda: awe.run(sensor="remote", objective="ee", planner="flow", params={"horizon": 24}, bootstrap=0),
        lambda: awe.compare(sensor="single", params={"horizon": 24}, bootstrap=0),
        lambda: awe.study(planner="flow", params={"horizon": 24}, alphas="0.5:0.5:0.1", bootstrap=0),
    ):
        with pytest.raises(ValueError) as e:
            call()
        assert all(w in str(e.value) for w in words), str(e.value)


# The forecasts of METHOD.md 13: `awe.fit_forecast` against `awe fit --json`,
# fitted values given back (`fitted=`) against `awe run --fitted FILE`, the
# study's fitted values, and the options' checks.
@pytest.mark.parametrize(
    "cli_args, kwargs",
    [
        (["--forecast", "gpkf"], dict(forecast="gpkf")),
        (["--forecast", "shear", "--train-days", "7"], dict(forecast="shear", train_days=7.0)),
        (["--forecast", "shear", "--train-days", "7", "--sigma", "full"], dict(forecast="shear", train_days=7.0, sigma="full")),
    ],
)
def test_fit_forecast_equals_cli_fit_json(cli_args, kwargs):
    assert awe.fit_forecast(**kwargs) == json.loads(cli("fit", *cli_args, "--json"))


def trajectory(out):
    frame = out["trajectory"]
    return {c: frame[c].tolist() for c in frame.columns}


@pytest.mark.parametrize("forecast", ["shear", "gpkf"])
def test_fitted_values_given_back_equal_the_cli_fitted_file(tmp_path, forecast):
    # Fitted on the training part, then flown with those values over the whole
    # record: the fit of a run without `fitted` would be another one.
    fitted = awe.fit_forecast(forecast=forecast, train_days=5.0)
    path = tmp_path / "fitted.json"
    path.write_text(json.dumps(fitted))
    got = awe.run(sensor="multiple", objective="ee", fitted=fitted, bootstrap=0)
    assert got["evaluation"]["fitted"] == fitted
    assert trajectory(got) == trajectory(awe.run(sensor="multiple", objective="ee", forecast=forecast, fitted=fitted,
                                                 bootstrap=0))
    # The TOML `awe fit` writes reads back as the same values.
    toml_path = tmp_path / "fitted.toml"
    toml_path.write_text(cli("fit", "--forecast", forecast, "--train-days", "5"))
    for given in (path, toml_path):
        csv_path = tmp_path / "t.csv"
        cli("run", "--sensor", "multiple", "--objective", "expected-energy", "--fitted", str(given), "--bootstrap", "0",
            "--trajectory", str(csv_path))
        assert_trajectory_is_the_csv(got, csv_path)
    # Not the values a run fits on the whole record itself.
    own = awe.run(sensor="multiple", objective="ee", forecast=forecast, bootstrap=0)
    assert own["evaluation"]["fitted"] != fitted


def test_remote_shear_is_persistence():
    # The remote sensor reads every gate: the nearest reading is the gate's
    # own, which the power law does not move (METHOD.md 13.1); only Sigma_b
    # (the UCB's spread) differs, so expected energy flies the same season.
    shear = awe.run(sensor="remote", objective="ee", forecast="shear", bootstrap=0)
    persistence = awe.run(sensor="remote", objective="ee", forecast="persistence", bootstrap=0)
    assert trajectory(shear) == trajectory(persistence)
    assert shear["metrics"] == persistence["metrics"]


def test_study_holds_its_fitted_values():
    study = awe.study(alphas="0.6:0.6:0.1", forecast="shear", bootstrap=0, threads=1)
    assert study.fitted == study["evaluation"]["fitted"] == awe.fit_forecast(forecast="shear")
    assert awe.study(alphas="0.6:0.6:0.1", bootstrap=0, threads=1).fitted is None


def fitted_with(forecast, values, top=()):
    """The values `awe.fit_forecast` fits, some of them changed (in `fit`,
    and `top` beside it)."""
    fitted = awe.fit_forecast(forecast=forecast)
    fitted["fit"].update(values)
    fitted.update(top)
    return fitted


@pytest.mark.parametrize(
    "kwargs, message",
    [
        (dict(forecast="oracle"), "unknown forecast `oracle` (expected persistence, memory, shear or gpkf)"),
        (dict(fitted=("gpkf", {"gp_noise": -1.0})), "option `fitted`: parameter `gp_noise` = -1 must lie within [1e-6, 14400]"),
        (dict(fitted=("gpkf", {"gp_length_time": 0.0})), "`gp_length_time` = 0 must lie within [0.01, 1e6]"),
        (dict(fitted=("gpkf", {"gp_kernel": "cubic"})), "unknown variant `cubic`, expected `exponential` or `squared_exponential`"),
        (dict(fitted=("shear", {"shear_exponent": 5.0})), "`shear_exponent` = 5 must lie within [-2, 2]"),
        (dict(fitted=("shear", {"sigma_tt": -1.0})), "`sigma_tt` = -1 must lie within [0, 14400]"),
        (dict(fitted=("shear", {}, {"extra": 1})), "unknown key `extra`"),
        (dict(fitted=("shear", {"shear_exponent": float("nan")})), "option `fitted`"),
        (dict(forecast="gpkf", fitted=("shear", {})), "option `fitted` = shear: expected fitted values of the model given as `forecast`"),
    ],
)
def test_bad_forecast_options_name_themselves_and_their_limit(kwargs, message):
    if "fitted" in kwargs:
        kwargs["fitted"] = fitted_with(*kwargs["fitted"])
    with pytest.raises(ValueError) as e:
        awe.run(sensor="single", objective="ee", bootstrap=0, **kwargs)
    assert message in str(e.value)


def test_fitted_values_of_other_gates_are_refused():
    fitted = awe.fit_forecast(forecast="gpkf", params={"h_max": 500.0})
    with pytest.raises(ValueError, match="operating gates"):
        awe.run(sensor="single", objective="ee", fitted=fitted, bootstrap=0)


def test_fit_forecast_refuses_what_fits_nothing():
    with pytest.raises(ValueError, match="expected shear or gpkf"):
        awe.fit_forecast(forecast="memory")
    with pytest.raises(ValueError, match="forecast"):
        awe.fit_forecast(forecast="oracle")
    with pytest.raises(ValueError, match="sigma"):
        awe.fit_forecast(forecast="shear", sigma="online")  # online needs train_days
    with pytest.raises(TypeError, match="fitted"):
        awe.run(sensor="single", objective="ee", fitted=object(), bootstrap=0)


def without_wall_time(x):
    """A report with every `wall_time_s` dropped (the one field that differs between two runs)."""
    if isinstance(x, dict):
        return {k: without_wall_time(v) for k, v in x.items() if k != "wall_time_s"}
    if isinstance(x, list):
        return [without_wall_time(v) for v in x]
    return x


def test_a_study_of_several_forecasts_equals_the_cli_and_its_tables_hold_its_numbers(tmp_path):
    # The same study through the extension and through `awe study
    # --forecasts --json`; its persistence part is the plain study's.
    kwargs = dict(alphas="0.6:0.8:0.2", bootstrap=200, threads=1)
    res = awe.study(forecasts="persistence,shear,gpkf", **kwargs)
    assert isinstance(res, awe.ForecastStudyResult)
    args = ["--alphas", "0.6:0.8:0.2", "--bootstrap", "200", "--threads", "1", "--out", str(tmp_path / "out")]
    printed = json.loads(cli("study", "--forecasts", "persistence,shear,gpkf", "--json", *args))
    assert without_wall_time(res.report) == without_wall_time(printed)
    plain = awe.study(**kwargs)
    assert without_wall_time(res.studies[0].report) == without_wall_time(plain.report)
    assert awe.study(forecasts=["persistence", "shear", "gpkf"], **kwargs).report["comparison"] == res["comparison"]
    comparison = res.comparison
    assert len(comparison) == 3 * 3 and set(comparison["forecast"]) == {"persistence", "shear", "gpkf"}
    for c in res["comparison"]:
        for m in c["models"]:
            row = comparison[(comparison["sensor"] == c["sensor"]) & (comparison["forecast"] == m["forecast"])]
            assert row["mean_power_kw"].item() == m["mean_power_kw"] and row["ci_lo"].item() == m["ci95"][0]
    skill = res.skill
    assert len(skill) == sum(len(s["leads"]) for s in res["skill"]) and {"rmse", "crps", "lead"} <= set(skill.columns)
    assert list(res.findings["verdict"]) == [f["verdict"] for f in res["findings"]]
    assert res.fitted["persistence"] is None and res.fitted["gpkf"] == awe.fit_forecast(forecast="gpkf")
    for bad, message in [
        ("persistence,oracle", "unknown forecast `oracle`"),
        ("persistence,persistence", "forecasts"),
    ]:
        with pytest.raises(ValueError, match=message):
            awe.study(forecasts=bad, **kwargs)
    with pytest.raises(ValueError, match="option `forecasts` = .*: expected no export limit beside it"):
        awe.study(forecasts="persistence,gpkf", export_limit=40, **kwargs)
    with pytest.raises(TypeError, match="option `forecasts` = 3: expected names of forecasts"):
        awe.study(forecasts=3, **kwargs)

"""Independent Python re-implementations of parts of METHOD.md, checked
against the Rust `awe` program on the default record: the record reader,
Sigma, the power model on a trajectory, the fixed baselines and the
omniscient dynamic program with its tie rule; with a train/test split
(METHOD.md 11.1), the training Sigma, the trained and hindsight fixed
baselines and the omniscient optimum on the test part."""

import csv
import json
import os
import subprocess
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
RECORD = ROOT / "planner" / "data" / "default_record.csv"
TARGET = Path(os.environ.get("CARGO_TARGET_DIR", ROOT / "target"))
AWE = Path(os.environ.get("AWE_BIN", TARGET / "release" / "awe"))
K1, K2, K3, VR = 0.0579, 0.09, 1.08, 12.0
TRAIN_DAYS = 14
S = round(TRAIN_DAYS * 86400 / 1800)  # first test interval (METHOD.md 11.1)


def power(u_km, v):
    vg = min(VR, v)
    return K1 * vg * vg * vg - (K2 + K3 * abs(u_km)) * v * v


def read_wide(path):
    with open(path, newline="") as f:
        rows = list(csv.reader(f))
    heights = [float(h) for h in rows[0][1:]]
    times = [r[0] for r in rows[1:]]
    x = [[float(v) for v in r[1:]] for r in rows[1:]]
    return times, heights, x


@pytest.fixture(scope="module")
def record():
    return read_wide(RECORD)


def awe(*args):
    assert AWE.exists(), f"{AWE} missing: build it with `cargo build --release -p awe-cli`"
    return subprocess.run([str(AWE), *args], check=True, capture_output=True, text=True).stdout


def trajectory(tmp_path, *args):
    out = tmp_path / "t.csv"
    awe("run", *args, "--trajectory", str(out))
    with open(out, newline="") as f:
        return list(csv.DictReader(f))


def test_record_shape_and_trajectory_wind_match_python_reader(record, tmp_path):
    times, heights, x = record
    assert heights == [150.0 + 50.0 * i for i in range(18)]
    assert len(x) == 2976 and all(len(r) == 18 for r in x)
    rows = trajectory(tmp_path, "--sensor", "remote", "--objective", "ee")
    prev = 150.0
    for k, r in enumerate(rows):
        assert r["time"] == times[k]
        alt = float(r["altitude_m"])
        i = heights.index(alt)
        assert float(r["wind_m_s"]) == x[k][i]
        u = (alt - prev) / 1000.0
        assert abs(float(r["move_km"]) - u) < 1e-12
        assert abs(abs(u) * 1000.0) <= 300.0 + 1e-9
        want = power(u, x[k][i])
        assert abs(float(r["net_kw"]) - want) <= 1e-12 * max(1.0, abs(want))
        prev = alt


def sigma_over(x, k_end):
    """METHOD.md section 4's second moments over the (k, i) with k < k_end."""
    s_hh = s_ht = s_tt = 0.0
    m = 0
    for k in range(k_end):
        for i in range(17):
            dh, dt = x[k][i + 1] - x[k][i], x[k + 1][i] - x[k][i]
            s_hh, s_ht, s_tt, m = s_hh + dh * dh, s_ht + dh * dt, s_tt + dt * dt, m + 1
    return s_hh / m, s_ht / m, s_tt / m


@pytest.mark.parametrize("split", [False, True])
def test_sigma_matches_study_json(record, tmp_path, split):
    """The whole record's Sigma; with a split, the training part's (k <= S-2)."""
    _, _, x = record
    want = sigma_over(x, S - 1 if split else len(x) - 1)
    out = tmp_path / "study"
    extra = ["--train-days", str(TRAIN_DAYS)] if split else []
    awe("study", "--out", str(out), "--alphas", "0.5:0.6:0.1", "--bootstrap", "0", *extra)
    report = json.loads((out / "study.json").read_text())
    sigma = report["sigma"]
    for got, w in [(sigma[0][0], want[0]), (sigma[0][1], want[1]), (sigma[1][1], want[2])]:
        assert abs(got - w) <= 1e-12 * abs(w)
    assert report["evaluation"]["sigma"] == ("train" if split else "full")
    assert report["evaluation"]["test_intervals"] == len(x) - (S if split else 0)


def test_fixed_baselines_match(record, tmp_path):
    _, heights, x = record
    means = [sum(power(0.0, r[i]) for r in x) / len(x) for i in range(18)]
    best = max(range(18), key=lambda i: (means[i], -i))
    worst = min(range(18), key=lambda i: (means[i], i))
    for flag, i in [("fixed-best", best), ("fixed-worst", worst)]:
        rows = trajectory(tmp_path, "--baseline", flag)
        assert {float(r["altitude_m"]) for r in rows} == {heights[i]}
        mean = sum(float(r["net_kw"]) for r in rows) / len(rows)
        assert abs(mean - means[i]) <= 1e-9 * abs(means[i])


def test_split_fixed_baselines_match(record, tmp_path):
    """With a split: the trained best/worst gate by the training mean of
    p(0, X_k(h)), and the hindsight choice on the test part, each flown over
    the test part."""
    _, heights, x = record
    train, test = x[:S], x[S:]
    mean = lambda rows, i: sum(power(0.0, r[i]) for r in rows) / len(rows)  # noqa: E731
    trained = [mean(train, i) for i in range(18)]
    hindsight = [mean(test, i) for i in range(18)]
    picks = {
        "fixed-trained-best": max(range(18), key=lambda i: (trained[i], -i)),
        "fixed-trained-worst": min(range(18), key=lambda i: (trained[i], i)),
        "fixed-best": max(range(18), key=lambda i: (hindsight[i], -i)),
        "fixed-worst": min(range(18), key=lambda i: (hindsight[i], i)),
    }
    assert picks["fixed-trained-best"] != picks["fixed-best"], "the split should matter on this record"
    for flag, i in picks.items():
        rows = trajectory(tmp_path, "--baseline", flag, "--train-days", str(TRAIN_DAYS))
        assert len(rows) == len(test)
        assert {float(r["altitude_m"]) for r in rows} == {heights[i]}, flag
        got = sum(float(r["net_kw"]) for r in rows) / len(rows)
        assert abs(got - hindsight[i]) <= 1e-9 * abs(hindsight[i]), flag


def omniscient_path(heights, x):
    """Backward DP over `x` from h_start = 150 m, candidates by |move| then
    lower altitude, replacing only when better by more than 1e-9; returns the
    altitudes flown and the optimal total."""
    n, K = 18, len(x)
    order = [sorted((j for j in range(n) if abs(heights[j] - heights[i]) <= 300.0 + 1e-6),
                    key=lambda j: (abs(heights[j] - heights[i]), heights[j])) for i in range(n)]
    value = [0.0] * n
    choice = [None] * K
    for k in range(K - 1, -1, -1):
        new, arg = [0.0] * n, [0] * n
        for i in range(n):
            best, best_j = None, None
            for j in order[i]:
                v = power((heights[j] - heights[i]) / 1000.0, x[k][j]) + value[j]
                if best is None or v > best + 1e-9:
                    best, best_j = v, j
            new[i], arg[i] = best, best_j
        value, choice[k] = new, arg
    path, at = [], 0
    for k in range(K):
        at = choice[k][at]
        path.append(heights[at])
    return path, value[0]


@pytest.mark.parametrize("split", [False, True])
def test_omniscient_dp_with_tie_rule_matches(record, tmp_path, split):
    """The whole record; with a split, the test part alone, entered from
    a_{S-1} = h_start (METHOD.md 11.1)."""
    _, heights, x = record
    part = x[S:] if split else x
    path, total = omniscient_path(heights, part)
    extra = ["--train-days", str(TRAIN_DAYS)] if split else []
    rows = trajectory(tmp_path, "--baseline", "omniscient", *extra)
    assert [float(r["altitude_m"]) for r in rows] == path
    mean = sum(float(r["net_kw"]) for r in rows) / len(part)
    assert abs(mean - total / len(part)) <= 1e-9 * abs(mean)


# Verdicts (METHOD.md 8) and day blocks (11.4), restated in Python and
# checked against the report: the number of blocks and the reason an
# interval is missing, and every verdict from its value, interval and band.

FINDING_SLACK = [0.0, 0.0, 0.0, 0.0, 0.0, 1e-9]  # alpha* has 1e-9 for the decimal grid
STRICT_UPPER = [False, False, False, False, True, False]  # the slope's band is (-inf, 0)


def verdict_of(value, ci, band, strict, slack):
    lo_b = -float("inf") if band[0] is None else band[0] - slack
    hi_b = float("inf") if band[1] is None else band[1] + (0.0 if strict else slack)

    def inside(x):
        return lo_b <= x and (x < hi_b if strict else x <= hi_b)

    if ci is None:
        return ("holds" if inside(value) else "fails"), "point"
    lo, hi = ci
    if inside(lo) and inside(hi):
        return "holds", "interval"
    if hi < lo_b or (lo >= hi_b if strict else lo > hi_b):
        return "fails", "interval"
    return "inconclusive", "interval"


def combined(a, b):
    if a == b == "holds":
        return "holds"
    if "fails" in (a, b):
        return "fails"
    if "n/a" in (a, b):
        return "n/a"
    return "inconclusive"


@pytest.mark.parametrize("train_days,test_days", [(52, 10), (53, 9)])
def test_day_blocks_and_verdicts_match_method_8(record, tmp_path, train_days, test_days):
    """A test part of ten days has intervals, nine has none (and says why);
    either way every verdict is the one METHOD.md 8's rule gives."""
    _, _, x = record
    out = tmp_path / "study"
    awe("study", "--out", str(out), "--alphas", "0.5:0.99:0.07", "--bootstrap", "200",
        "--train-days", str(train_days), "--threads", "1")
    report = json.loads((out / "study.json").read_text())
    n = len(x) - round(train_days * 86400 / 1800)
    blocks = max(1, n // 48)
    boot = report["evaluation"]["bootstrap"]
    assert (boot["blocks"], blocks) == (test_days, test_days)
    if blocks < 10:
        assert boot["ci95_reason"] == f"{blocks} day blocks; an interval needs at least 10"
        assert all(s["ci95"] is None for s in report["scenarios"])
    else:
        assert boot["ci95_reason"] is None
        assert all(s["ci95"][0] <= s["mean_power_kw"] <= s["ci95"][1] for s in report["scenarios"])
    # d = (P_a - P_b) / |P_b| of the two "remote beats" claims, from each
    # sensor's best scenario.
    best = {sensor: max(s["mean_power_kw"] for s in report["scenarios"] if s["sensor"] == sensor)
            for sensor in ("single", "multiple", "remote")}
    for f, reference in ((0, "multiple"), (1, "single")):
        want = (best["remote"] - best[reference]) / abs(best[reference])
        assert abs(report["findings"][f]["value"] - want) <= 1e-12 * abs(want), (report["findings"][f], want)
    for f, finding in enumerate(report["findings"]):
        assert finding["holds"] == (finding["verdict"] == "holds")
        rule = (finding["band"], STRICT_UPPER[f], FINDING_SLACK[f])
        if finding.get("parts"):
            assert finding["value"] is None and finding["ci95"] is None
            verdicts = []
            for part in finding["parts"]:
                if part["verdict"] != "n/a":
                    assert (part["verdict"], part["basis"]) == verdict_of(part["value"], part["ci95"], *rule)
                verdicts.append(part["verdict"])
            assert finding["verdict"] == combined(*verdicts)
        elif finding["verdict"] == "n/a":
            assert finding["reason"] and finding["value"] is None and finding["basis"] is None
        else:
            assert (finding["verdict"], finding["basis"]) == verdict_of(finding["value"], finding["ci95"], *rule)

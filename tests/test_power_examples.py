"""The example power tables of examples/power (METHOD.md section 12): they are
what their script computes, the sampled paper table reproduces the built-in
model through the whole study, and the kite example runs and reports the
table it used."""

import csv
import hashlib
import importlib.util
import json
import subprocess
import sys

from fmuhelp import ROOT

EXAMPLES = ROOT / "examples" / "power"
# The example's script as a module of its own name (on sys.path as
# `tables` it would shadow the PyTables package for the whole session).
_spec = importlib.util.spec_from_file_location("awe_example_power_tables", EXAMPLES / "tables.py")
tables = importlib.util.module_from_spec(_spec)
_spec.loader.exec_module(tables)


def short_record(tmp_path, days):
    """The first `days` days of the default record (48 intervals a day)."""
    lines = (ROOT / "planner" / "data" / "default_record.csv").read_text(encoding="utf-8").splitlines()
    path = tmp_path / f"first_{days}_days.csv"
    path.write_text("\n".join(lines[: 1 + 48 * days]) + "\n", encoding="utf-8")
    return path


def study(awe, out, *flags):
    subprocess.run([awe, "study", "--quiet", "--out", str(out), *flags], check=True, stdout=subprocess.DEVNULL)
    return json.loads((out / "study.json").read_text(encoding="utf-8"))


def test_committed_tables_are_what_the_script_computes():
    done = subprocess.run([sys.executable, str(EXAMPLES / "tables.py"), "--check"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr


def test_tables_fit_the_limits_and_the_format():
    # METHOD.md 12: at most 256 speeds and 64 heights, both strictly increasing
    for name in ("paper.csv", "kite.csv"):
        rows = list(csv.reader((EXAMPLES / name).open(encoding="utf-8")))
        assert rows[0][0] == "v_m_s"
        heights = [float(h) for h in rows[0][1:]]
        speeds = [float(r[0]) for r in rows[1:]]
        assert 1 <= len(heights) <= 64 and 2 <= len(speeds) <= 256, name
        assert all(a < b for a, b in zip(heights, heights[1:])), name
        assert all(a < b for a, b in zip(speeds, speeds[1:])), name
        assert all(len(r) == len(heights) + 1 for r in rows[1:]), name


def test_kite_table_cuts_in_and_out_and_pays_for_a_long_tether():
    rows = list(csv.reader((EXAMPLES / "kite.csv").open(encoding="utf-8")))
    by_speed = {float(r[0]): [float(x) for x in r[1:]] for r in rows[1:]}
    assert all(p == 0.0 for p in by_speed[tables.V_CUT_OUT] + by_speed[40.0])
    assert all(p == 0.0 for p in by_speed[3.75]) and all(p > 0.0 for p in by_speed[4.0])
    # below the limits, the same wind makes less power higher up: a longer
    # tether drags more and the air is thinner
    assert all(a > b for a, b in zip(by_speed[8.0], by_speed[8.0][1:]))
    top = tables.CYCLE_EFFICIENCY * tables.P_REEL_OUT_MAX
    assert max(max(v) for v in by_speed.values()) == top


def test_sampled_paper_table_reproduces_the_built_in_model(awe, tmp_path):
    # Linear interpolation of k1 v^3 with step d errs by at most
    # k1 * 6 v_r * d^2 / 8 (the second derivative's bound over a step); every
    # mean of the study, a mean of such powers, differs by no more as long as
    # the planner makes the same decisions, which the equal move counts and
    # alphas check.
    bound = tables.K1 * 6 * tables.V_R * tables.PAPER_STEP**2 / 8
    assert bound < 0.02  # METHOD.md 12's promise for its sampled table
    record = short_record(tmp_path, 14)
    paper = study(awe, tmp_path / "paper", "--record", str(record), "--bootstrap", "0")
    table = study(
        awe, tmp_path / "table", "--record", str(record), "--bootstrap", "0",
        "--power-table", str(EXAMPLES / "paper.csv"),
    )
    assert paper["power"] == {"model": "paper"}
    assert table["power"]["model"] == "table"
    assert len(paper["scenarios"]) == len(table["scenarios"]) == 9
    pairs = list(zip(paper["scenarios"], table["scenarios"]))
    pairs += [(paper["baselines"][k], table["baselines"][k]) for k in paper["baselines"]]
    for a, b in pairs:
        assert a.get("alpha") == b.get("alpha") and a["moves"] == b["moves"], (a, b)
        assert abs(a["p1_kw"] - b["p1_kw"]) <= bound, (a, b)
        assert abs(a["mean_power_kw"] - b["mean_power_kw"]) <= bound, (a, b)
        assert a["p2_kw"] == b["p2_kw"] and a["p3_kw"] == b["p3_kw"]
    assert [f["verdict"] for f in paper["findings"]] == [f["verdict"] for f in table["findings"]]


def test_kite_example_runs_and_names_its_table(awe, tmp_path):
    record = short_record(tmp_path, 7)
    out = tmp_path / "kite_study"
    done = subprocess.run(
        [sys.executable, str(EXAMPLES / "kite_study.py"), "--awe", awe, "--record", str(record),
         "--out", str(out), "--threads", "1"],
        capture_output=True, text=True, check=True,
    )
    lines = done.stdout.splitlines()
    assert lines[0] == "| | paper turbine | pumping kite |"
    findings = json.loads((out / "paper_turbine" / "study.json").read_text(encoding="utf-8"))["findings"]
    assert len(lines) == 2 + 5 + len(findings)
    kite = json.loads((out / "pumping_kite" / "study.json").read_text(encoding="utf-8"))
    power = kite["power"]
    assert power["model"] == "table"
    assert power["sha256"] == hashlib.sha256((EXAMPLES / "kite.csv").read_bytes()).hexdigest()
    assert power["heights"] == [float(h) for h in tables.KITE_HEIGHTS]
    # k2 = 0: no holding cost anywhere; the paper's study pays one
    assert all(s["p2_kw"] == 0.0 for s in kite["scenarios"])
    paper = json.loads((out / "paper_turbine" / "study.json").read_text(encoding="utf-8"))
    assert all(s["p2_kw"] > 0.0 for s in paper["scenarios"])
    # the table's rows are the two studies' best per sensor, as their reports say
    for sensor in ("single", "multiple", "remote"):
        best = max((s for s in kite["scenarios"] if s["sensor"] == sensor), key=lambda s: s["mean_power_kw"])
        row = next(line for line in lines if line.startswith(f"| {sensor}, best"))
        assert f"{best['mean_power_kw']:.1f}" in row.split("|")[3]

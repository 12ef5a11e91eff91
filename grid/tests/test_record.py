"""`awe_grid.record` reads records with the `awe` package (the planner's
reader) and takes the forecast's Sigma from the planner: checked against the
record file's own text and against `awe study`'s study.json."""

from __future__ import annotations

import csv
import json
import subprocess
import sys
from datetime import datetime, timezone

import numpy as np
import pytest

from awe_grid.errors import ConfigError
from awe_grid.record import estimate_sigma, read_record


def test_read_record_matches_the_file_text(record_path):
    rec = read_record(record_path)
    with open(record_path, newline="") as f:
        rows = [r for r in csv.reader(f) if r]
    assert rec.path == record_path
    assert rec.heights_m.tolist() == [float(h) for h in rows[0][1:]]
    assert rec.speeds.shape == (len(rows) - 1, len(rows[0]) - 1) and len(rec) == len(rows) - 1
    assert rec.speeds[7].tolist() == [float(x) for x in rows[8][1:]]
    first = datetime.strptime(rows[1][0], "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=timezone.utc)
    last = datetime.strptime(rows[-1][0], "%Y-%m-%dT%H:%M:%SZ").replace(tzinfo=timezone.utc)
    assert (rec.times[0], rec.times[-1]) == (first, last)
    assert rec.interval_s == (rec.times[1] - rec.times[0]).total_seconds() == 1800.0


def test_bad_records_raise_config_errors_naming_the_place(tmp_path):
    with pytest.raises(ConfigError, match="wind record .*nope.csv not found"):
        read_record(tmp_path / "nope.csv")
    bad = tmp_path / "bad.csv"
    bad.write_text("time,150,200\n0,1,2\n1800,1,x\n3600,1,2\n")
    with pytest.raises(ConfigError, match=r"bad.csv:3:\d+: bad value `x`"):
        read_record(bad)
    gap = tmp_path / "gap.csv"
    gap.write_text("time,150,200\n0,1,2\n1800,1,\n3600,1,2\n")
    with pytest.raises(ConfigError, match="gap.csv"):
        read_record(gap)


def test_sigma_is_the_one_awe_study_reports(record_path, awe_bin, tmp_path):
    # Operating gates narrower than the record's: the selection matters.
    h_min, h_max = 300.0, 800.0
    rec = read_record(record_path)
    subprocess.run(
        [str(awe_bin), "study", "--record", str(record_path), "--out", str(tmp_path), "--alphas", "0.6:0.6:0.1",
         "--bootstrap", "0", "--h-min", repr(h_min), "--h-max", repr(h_max)],
        check=True, capture_output=True,
    )
    (hh, ht), (_, tt) = json.loads((tmp_path / "study.json").read_text())["sigma"]
    assert estimate_sigma(rec, h_min, h_max) == (hh, ht, tt)
    # A record built in Python (no awe.Record behind it) gives the same.
    plain = type(rec)(rec.path, rec.times, rec.heights_m, np.array(rec.speeds), rec.interval_s)
    assert estimate_sigma(plain, h_min, h_max) == (hh, ht, tt)
    with pytest.raises(ConfigError, match="Sigma over"):
        estimate_sigma(rec, 990.0, 1000.0)


def test_a_setpoint_trajectory_is_a_regular_file(tmp_path):
    """The trajectory the mosaik adapter reads its setpoints from: a FIFO
    would block the adapter, a directory is no data; named as such."""
    import os

    from awe_grid.record import read_trajectory_altitudes

    good = tmp_path / "trajectory.csv"
    good.write_text("k,time,altitude_m\n0,0,150\n1,1800,200\n")
    assert read_trajectory_altitudes(good).tolist() == [150.0, 200.0]
    (tmp_path / "folder").mkdir()
    cases = [(tmp_path / "folder", "is a directory, not a regular file"), ("/dev/zero", "is a device, not a regular file"),
             (tmp_path / "none.csv", "not found")]
    for path, words in cases:
        with pytest.raises(ConfigError, match=f"trajectory {path} {words}"):
            read_trajectory_altitudes(path)
    if hasattr(os, "mkfifo"):
        # In a child with a generous bound: a regression that opens the
        # FIFO blocks there, and fails here instead of hanging the suite.
        fifo = tmp_path / "fifo.csv"
        os.mkfifo(fifo)
        code = ("import sys\nfrom awe_grid.record import read_trajectory_altitudes\n"
                "try:\n    read_trajectory_altitudes(sys.argv[1])\nexcept Exception as e:\n    print(e)\n")
        done = subprocess.run([sys.executable, "-c", code, str(fifo)], capture_output=True, text=True, timeout=60)
        assert done.stdout.strip() == f"trajectory {fifo} is a FIFO, not a regular file", done.stdout + done.stderr

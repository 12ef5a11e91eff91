"""Both example worlds (mosaik, HELICS) check every setting before anything
starts, with the shared checks of :mod:`awe_grid.settings`: the step, the
hours against the step and the record's length, the wind record and the FMU
(regular files; the FMU a zip archive), the output directory and the
wall-clock limit. A bad setting is one line and exit 2 on the command line,
never a traceback, and nothing is started or written."""

from __future__ import annotations

import os
import subprocess
import sys

import pytest

from awe.files import MAX_FMU_BYTES, MAX_RECORD_BYTES
from awe_grid.errors import ConfigError
from awe_grid.helics.federation import FederationConfig, run_federation
from awe_grid.mosaik.scenario import run_scenario


def bad_inputs(tmp_path):
    """A FIFO, a directory, a device, a CSV given as the FMU, a path under a
    file, a file one byte over the record limit and one over the FMU limit
    (sparse: no disk space)."""
    (tmp_path / "folder").mkdir()
    (tmp_path / "plain.csv").write_text("time,150\n0,1\n")
    for name, size in (("big.csv", MAX_RECORD_BYTES + 1), ("big.fmu", MAX_FMU_BYTES + 1)):
        with open(tmp_path / name, "wb") as f:
            f.truncate(size)
    inputs = {"dir": tmp_path / "folder", "dev": "/dev/zero", "csv": tmp_path / "plain.csv",
              "under_file": tmp_path / "plain.csv" / "out", "big_record": tmp_path / "big.csv",
              "big_fmu": tmp_path / "big.fmu"}
    if hasattr(os, "mkfifo"):
        os.mkfifo(tmp_path / "fifo.csv")
        inputs["fifo"] = tmp_path / "fifo.csv"
    return inputs


# (change, message) for both worlds; the settings' names differ (--step / step_s).
COMMON = [
    ("record:fifo", r"wind record .*fifo.csv is a FIFO, not a regular file"),
    ("record:dir", r"wind record .*folder is a directory, not a regular file"),
    ("record:dev", r"wind record /dev/zero is a device, not a regular file"),
    ("fmu:csv", r"AweTurbine FMU .*plain.csv is not an FMU: not a zip archive"),
    ("fmu:dir", r"AweTurbine FMU .*folder is a directory, not a regular file"),
    ("fmu:fifo", r"AweTurbine FMU .*fifo.csv is a FIFO, not a regular file"),
    ("out:under_file", r"cannot be a directory: .*plain.csv is not a directory"),
    # From the size, before a byte is read.
    ("record:big_record", rf"wind record .*big.csv: {MAX_RECORD_BYTES + 1} bytes: above the limit of "
                          rf"{MAX_RECORD_BYTES} bytes \(MAX_RECORD_BYTES\)"),
    ("fmu:big_fmu", rf"AweTurbine FMU .*big.fmu: {MAX_FMU_BYTES + 1} bytes: above the limit of "
                    rf"{MAX_FMU_BYTES} bytes \(MAX_FMU_BYTES\)"),
]


def _apply(change, inputs, base):
    key, _, name = change.partition(":")
    if name not in inputs:
        pytest.skip(f"no {name} on this system")
    return {**base, key: inputs[name]}


@pytest.mark.parametrize(
    "change, message",
    COMMON + [
        ({"step_s": 1e-300}, r"HELICS time step of 1e-300 s is below the shortest step of 1 s"),
        ({"step_s": float("inf")}, r"HELICS time step of inf s: expected a finite number"),
        ({"timeout_s": float("inf")}, r"timeout_s = inf: expected a finite number"),
        ({"timeout_s": 1e12}, r"timeout_s = 1e\+12 must lie within \(0, 2.592e\+06\] s"),
        ({"hours": float("nan")}, r"hours = nan: expected a finite number"),
        ({"hours": 1e12}, r"need 2000000000000 intervals; the wind record .* has 2976"),
    ],
)
def test_helics_settings_are_checked_before_any_process(change, message, tmp_path, fmu_path, record_path,
                                                         nothing_starts):
    base = {"out": tmp_path / "out", "hours": 2, "step_s": 600, "fmu": fmu_path, "record": record_path}
    config = _apply(change, bad_inputs(tmp_path), base) if isinstance(change, str) else {**base, **change}
    with pytest.raises(ConfigError, match=message):
        run_federation(FederationConfig(**config))
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    "change, message",
    COMMON + [
        ({"step": 0}, r"mosaik step of 0 s is below the shortest step of 1 s"),
        ({"step": 420}, r"mosaik step of 420 s does not divide .* tau = 1800 s"),
        ({"hours": float("nan")}, r"--hours nan: expected a finite number"),
        ({"hours": float("inf")}, r"--hours inf: expected a finite number"),
        ({"hours": 0.01}, r"--hours 0.01 must be a positive whole number of 300-s steps"),
        # Beyond the record's end: refused from its length, not found after the run.
        ({"hours": 24 * 62 + 1}, r"1489 h from record interval 0 need 2978 intervals; the wind record .* has 2976"),
        ({"hours": 1e12}, r"need 2000000000000 intervals"),
        ({"bus": "Bus X"}, r"no bus named 'Bus X'"),
        ({"controller": "pid"}, r"--controller 'pid': use auto, expected_energy or trajectory"),
    ],
)
def test_mosaik_settings_are_checked_before_the_world_starts(change, message, tmp_path, fmu_path, record_path,
                                                             nothing_starts):
    base = {"out": tmp_path / "out", "hours": 2, "step": 300, "fmu": fmu_path, "record": record_path}
    config = _apply(change, bad_inputs(tmp_path), base) if isinstance(change, str) else {**base, **change}
    with pytest.raises(ConfigError, match=message):
        run_scenario(**config)
    assert not (tmp_path / "out").exists()


def test_both_worlds_name_the_fmi_version_they_take(tmp_path, fmu_path, record_path, nothing_starts):
    # Once: "has no variable 'wind[1]': not an AweTurbine FMU?" for the FMI 3.0 FMU of the same model.
    fmi3 = fmu_path.with_name("AweTurbine-fmi3.fmu")
    assert fmi3.is_file(), f"{fmi3}: scripts/package-fmu writes it beside {fmu_path.name}"
    message = r"AweTurbine FMU .*AweTurbine-fmi3.fmu is an FMI 3.0 FMU; the grid examples take the FMI 2.0 one"
    with pytest.raises(ConfigError, match=message):
        run_scenario(out=tmp_path / "out", hours=2, step=300, fmu=fmi3, record=record_path)
    with pytest.raises(ConfigError, match=message):
        run_federation(FederationConfig(out=tmp_path / "out", hours=2, step_s=600, fmu=fmi3, record=record_path))
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize(
    "command, words",
    [
        (["-m", "awe_grid.mosaik.scenario", "--step", "0"], "mosaik step of 0 s is below the shortest step of 1 s"),
        (["-m", "awe_grid.mosaik.scenario", "--hours", "inf"], "--hours inf: expected a finite number"),
        (["-m", "awe_grid.helics.scenario", "--timeout", "inf"], "timeout_s = inf: expected a finite number"),
        (["-m", "awe_grid.helics.scenario", "--step", "1e-300"], "below the shortest step of 1 s"),
    ],
)
def test_the_commands_say_one_line_and_exit_2(command, words, tmp_path, fmu_path, record_path):
    p = subprocess.run(
        [sys.executable, *command, "--out", str(tmp_path / "out"), "--fmu", str(fmu_path), "--record", str(record_path)],
        capture_output=True, text=True, timeout=120,
    )
    assert p.returncode == 2, p.stderr
    assert p.stderr.count("\n") == 1 and p.stderr.startswith("error: ") and words in p.stderr, p.stderr
    assert not (tmp_path / "out").exists()

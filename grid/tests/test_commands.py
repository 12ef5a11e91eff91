"""The grid package's commands (grid/pyproject.toml [project.scripts]) keep
their names, each names a function of the package, the environment has them
as written, and each runs: ``--help`` from the environment's own ``bin/``
exits 0 with that command's usage."""

from __future__ import annotations

import subprocess
import sys
import tomllib
from importlib import import_module
from importlib.metadata import entry_points
from pathlib import Path

import pytest

GRID = Path(__file__).resolve().parents[1]
SCRIPTS = tomllib.loads((GRID / "pyproject.toml").read_text(encoding="utf-8"))["project"]["scripts"]
#: Each command and a word only its own usage has.
COMMANDS = {"awe-mosaik-scenario": "--controller", "awe-mosaik-sim": "HOST:PORT", "awe-helics-scenario": "--port"}


def test_the_commands_keep_their_names_and_name_functions_of_the_package():
    assert sorted(SCRIPTS) == sorted(COMMANDS)
    for target in SCRIPTS.values():
        module, _, function = target.partition(":")
        assert module.startswith("awe_grid."), target
        assert callable(getattr(import_module(module), function)), target
    # installed from this pyproject (pip install -e grid)
    installed = {e.name: e.value for e in entry_points(group="console_scripts") if e.name in SCRIPTS}
    assert installed == SCRIPTS


@pytest.mark.parametrize("name", sorted(COMMANDS))
def test_each_command_runs(name):
    command = Path(sys.executable).parent / name
    done = subprocess.run([str(command), "--help"], capture_output=True, text=True, timeout=300)
    assert done.returncode == 0, done.stdout + done.stderr
    assert COMMANDS[name] in done.stdout, done.stdout
    assert not any(other in done.stdout for n, other in COMMANDS.items() if n != name), done.stdout


@pytest.mark.parametrize("world", ["mosaik", "helics"])
def test_the_volt_watt_scenario_takes_the_example_commands_options_and_refuses_a_bad_step(world, tmp_path):
    module = f"awe_grid.{world}.voltwatt_scenario"
    shown = subprocess.run([sys.executable, "-m", module, "--help"], capture_output=True, text=True, timeout=300)
    assert shown.returncode == 0, shown.stderr
    for option in ("--out", "--hours", "--step", "--record", "--fmu", "--record-start"):
        assert option in shown.stdout, shown.stdout
    # The weak feeder fixes the turbine's bus.
    assert "--bus" not in shown.stdout
    out = tmp_path / "out"
    done = subprocess.run(
        [sys.executable, "-m", module, "--step", "7", "--hours", "1", "--out", str(out)],
        capture_output=True,
        text=True,
        timeout=300,
    )
    # Refused before anything started: one line, the config exit status, no files.
    assert done.returncode == 2, done.stdout + done.stderr
    assert done.stderr.startswith("error: ") and "7 s does not divide" in done.stderr, done.stderr
    assert "Traceback" not in done.stderr and not out.exists()

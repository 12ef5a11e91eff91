"""Shared fixtures. The FMU, the ``awe`` binary and the record are found via
``AWE_FMU`` / ``AWE_BIN`` / ``AWE_RECORD`` (defaults under the repository root:
``target/fmu/AweTurbine.fmu``, ``target/release/awe``,
``planner/data/default_record.csv``). A missing artifact fails the tests that
need it, with the command that builds it; nothing is skipped."""

from __future__ import annotations

import subprocess
from pathlib import Path

import pytest

from awe_grid.paths import default_awe_bin, default_fmu_path, default_record_path


def _need(path: Path, what: str, how: str) -> Path:
    if not path.is_file():
        pytest.fail(f"{what} not found at {path}: {how}", pytrace=False)
    return path


@pytest.fixture(scope="session")
def fmu_path() -> Path:
    return _need(default_fmu_path(), "AweTurbine FMU", "run scripts/package-fmu, or set AWE_FMU")


@pytest.fixture(scope="session")
def awe_bin() -> Path:
    return _need(default_awe_bin(), "awe binary", "run `cargo build --release -p awe-planner`, or set AWE_BIN")


@pytest.fixture(scope="session")
def record_path() -> Path:
    return _need(default_record_path(), "wind record", "expected planner/data/default_record.csv, or set AWE_RECORD")


@pytest.fixture
def nothing_starts(monkeypatch):
    """Makes a process start, or a mosaik world, fail the test: the checks
    must come first.

    The libraries that the checks use are imported before the guard is
    armed. A library's first import may build a cache with a process of its
    own (pandapower imports matplotlib, whose first import on a machine
    without a font cache runs ``fc-list``): that is the library setting
    itself up, which would happen as well with valid settings, not the
    example starting a simulator or a federate."""
    import mosaik
    import pandapower.networks  # noqa: F401  (matplotlib's font cache, see above)

    def refuse(*args, **kwargs):
        raise AssertionError(f"started: {args[0] if args else kwargs}")

    monkeypatch.setattr(subprocess, "Popen", refuse)
    monkeypatch.setattr(mosaik, "World", refuse)

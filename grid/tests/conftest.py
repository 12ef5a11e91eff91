"""Shared fixtures. The FMU, the ``awe`` binary and the record are found via
``AWE_FMU`` / ``AWE_BIN`` / ``AWE_RECORD`` (defaults under the repository root:
``target/fmu/AweTurbine.fmu``, ``target/release/awe``,
``planner/data/default_record.csv``). A missing artifact fails the tests that
need it, with the command that builds it; nothing is skipped."""

from __future__ import annotations

from pathlib import Path

import pytest

from awe_mosaik.paths import default_awe_bin, default_fmu_path, default_record_path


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

"""Where the FMU, the ``awe`` binary and the default record are found.

Each can be set by an environment variable; the defaults are relative to the
repository root (``AWE_ROOT``, else the first directory at or above the current
directory, then above this package, that holds ``planner/`` and ``fmu/``).

- ``AWE_FMU``: the FMU, default ``target/fmu/AweTurbine.fmu`` (where
  ``scripts/package-fmu`` writes it, whatever ``CARGO_TARGET_DIR`` is);
- ``AWE_BIN``: the CLI, default ``target/release/awe``;
- ``AWE_RECORD``: the wind record, default ``planner/data/default_record.csv``.
"""

from __future__ import annotations

import os
from pathlib import Path


def repo_root() -> Path:
    env = os.environ.get("AWE_ROOT")
    if env:
        return Path(env)
    for start in (Path.cwd(), Path(__file__).resolve().parent):
        for d in (start, *start.parents):
            if (d / "planner").is_dir() and (d / "fmu").is_dir():
                return d
    return Path.cwd()


def _from_env(var: str, default: str) -> Path:
    env = os.environ.get(var)
    if env:
        return Path(env)
    return repo_root() / default


def default_fmu_path() -> Path:
    return _from_env("AWE_FMU", "target/fmu/AweTurbine.fmu")


def default_awe_bin() -> Path:
    return _from_env("AWE_BIN", "target/release/awe")


def default_record_path() -> Path:
    return _from_env("AWE_RECORD", "planner/data/default_record.csv")

"""Wind records and ``awe run`` trajectories, read for the simulator.

The records are read by the ``awe`` Python package (``awe.read_record``, the
planner's own reader: wide or long CSV and the other formats ``awe`` reads,
with the same checks and messages), and the forecast's Sigma is the planner's
estimate (``awe.estimate_sigma``), so the turbines fly exactly what ``awe run``
flies. The ``awe`` package is built from this workspace (``python/``, by
``scripts/setup.sh``); it is not a PyPI dependency of ``awe-grid``, since the
package of that name there is another project. Records must be complete: a
missing value is an error here (``awe.read_record(path, fill=True)`` fills).
"""

from __future__ import annotations

import csv
from dataclasses import dataclass
from datetime import datetime, timezone
from pathlib import Path
from typing import Any

import numpy as np

from .errors import ConfigError
from .settings import check_input_file


def _awe() -> Any:
    """The workspace's ``awe`` package, or a ConfigError saying how to install it."""
    try:
        import awe
    except ImportError as e:
        raise ConfigError(
            "awe_grid reads wind records with the `awe` Python package of this workspace, which is not "
            "installed: build it with scripts/setup.sh or `maturin develop --release -m python/Cargo.toml` "
            f"({e})"
        ) from None
    return awe


@dataclass
class Record:
    """A wind record as the simulator uses it.

    Attributes
    ----------
    path : Path
        The file read.
    times : list of datetime
        Start of each interval (UTC; a record in plain seconds counts from 1970-01-01).
    heights_m : numpy.ndarray
        Gate heights (m), shape ``(G,)``.
    speeds : numpy.ndarray
        Wind speeds (m/s), shape ``(K, G)``.
    interval_s : float
        Interval length (s).
    source : object, optional
        The ``awe.Record`` read (for the planner's functions), or None.
    """

    path: Path
    times: list[datetime]
    heights_m: np.ndarray  # (G,)
    speeds: np.ndarray  # (K, G), m/s
    interval_s: float
    source: Any = None

    def __len__(self) -> int:
        return self.speeds.shape[0]


def read_record(path: str | Path) -> Record:
    """Reads a wind record with ``awe.read_record``.

    Raises
    ------
    ConfigError
        When the file is missing or the planner's reader refuses it (the
        message names the file, line and column), or a value is missing.
    """
    awe = _awe()
    path = check_input_file(path, "wind record", awe.files.MAX_RECORD_BYTES, "MAX_RECORD_BYTES")
    try:
        rec = awe.read_record(str(path))
    except awe.RecordError as e:
        raise ConfigError(f"wind record {path}: {e}") from None
    speeds = np.array(rec.speeds)
    if not np.all(np.isfinite(speeds)):
        k, g = np.argwhere(~np.isfinite(speeds))[0]
        raise ConfigError(
            f"wind record {path}: missing value at interval {k}, gate {rec.gates_m[g]:g} m "
            "(missing values are not filled here)"
        )
    times = [datetime.fromtimestamp(float(t), tz=timezone.utc) for t in rec.times]
    return Record(path=path, times=times, heights_m=np.array(rec.gates_m), speeds=speeds,
                  interval_s=float(rec.interval_s), source=rec)


def at_gates(record: Record, heights_m) -> np.ndarray:
    """The record's speeds (K, len(heights_m)) at the given gate heights
    (each must be one of the record's gates), e.g. the FMU's 18 gates."""
    index = {float(h): j for j, h in enumerate(record.heights_m)}
    missing = [float(h) for h in heights_m if float(h) not in index]
    if missing:
        raise ConfigError(f"wind record {record.path}: no gate at {missing[:5]} m")
    return record.speeds[:, [index[float(h)] for h in heights_m]]


def fmu_inputs(wind: np.ndarray, tau: float = 1800.0, setpoint=None) -> np.ndarray:
    """fmpy input signals for ``simulate_fmu``: one row per interval start,
    ``wind[1..G]`` from ``wind`` (K, G) and, when given, ``altitude_setpoint``
    (a scalar or one value per interval). The FMU declares these inputs
    discrete, so fmpy holds each value over its interval."""
    names = [f"wind[{i + 1}]" for i in range(wind.shape[1])]
    if setpoint is not None:
        names.append("altitude_setpoint")
    sig = np.zeros(wind.shape[0], dtype=[("time", np.float64)] + [(n, np.float64) for n in names])
    sig["time"] = tau * np.arange(wind.shape[0])
    for i in range(wind.shape[1]):
        sig[f"wind[{i + 1}]"] = wind[:, i]
    if setpoint is not None:
        sig["altitude_setpoint"] = setpoint
    return sig


def read_trajectory_altitudes(path: str | Path) -> np.ndarray:
    """Altitude (m) per interval from an ``awe run --trajectory`` CSV
    (``k,time,altitude_m,...``), indexed by ``k``."""
    path = check_input_file(path, "trajectory", _awe().files.MAX_RECORD_BYTES, "MAX_RECORD_BYTES")
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "altitude_m" not in rows[0] or "k" not in rows[0]:
        raise ConfigError(f"trajectory {path}: expected the 'awe run --trajectory' columns k,time,altitude_m,...")
    ks = [int(r["k"]) for r in rows]
    if ks != list(range(len(ks))):
        raise ConfigError(f"trajectory {path}: k must run 0, 1, 2, ...")
    return np.array([float(r["altitude_m"]) for r in rows])


def estimate_sigma(record: Record, h_min: float, h_max: float) -> tuple[float, float, float]:
    """The forecast's Sigma ``(hh, ht, tt)`` from the record's operating gates
    (heights within ``[h_min, h_max]``): ``planner::forecast::Sigma::estimate``
    through ``awe.estimate_sigma``, so exactly what ``awe run`` uses.

    Raises
    ------
    ConfigError
        When fewer than two gates lie within ``[h_min, h_max]`` or the bounds are invalid.
    """
    awe = _awe()
    source = record.source
    if source is None:
        source = awe.Record.from_arrays(
            np.array([t.timestamp() for t in record.times], dtype=float), record.heights_m, record.speeds
        )
    try:
        return tuple(awe.estimate_sigma(source, awe.Params(h_min=h_min, h_max=h_max)))
    except ValueError as e:
        raise ConfigError(f"wind record {record.path}: Sigma over [{h_min:g}, {h_max:g}] m: {e}") from None

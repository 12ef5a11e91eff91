"""Wind records (wide CSV, as ``planner/data/default_record.csv``) and
``awe run`` trajectories, read for the simulator.

Wide CSV: a header ``time,<h1>,<h2>,...`` (gate heights in m), then one row
per interval: ISO 8601 UTC time of the interval's start and the wind speed
(m/s) averaged over the interval at each gate. Intervals must be evenly
spaced and complete (no empty cells).
"""

from __future__ import annotations

import csv
import math
from dataclasses import dataclass
from datetime import datetime
from pathlib import Path

import numpy as np

from .fmu import ConfigError


@dataclass
class Record:
    path: Path
    times: list[datetime]
    heights_m: np.ndarray  # (G,)
    speeds: np.ndarray  # (K, G), m/s
    interval_s: float

    def __len__(self) -> int:
        return self.speeds.shape[0]


def _parse_time(s: str) -> datetime:
    s = s.strip()
    if s.endswith("Z"):
        s = s[:-1] + "+00:00"
    return datetime.fromisoformat(s)


def read_record(path: str | Path) -> Record:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"wind record {path} not found")
    with path.open(newline="") as f:
        rows = list(csv.reader(f))
    if len(rows) < 2:
        raise ConfigError(f"wind record {path}: no data rows")
    header = rows[0]
    if header[0].strip().lower() != "time" or len(header) < 2:
        raise ConfigError(f"wind record {path}: expected a wide CSV with header 'time,<height m>,...'")
    try:
        heights = np.array([float(h) for h in header[1:]])
    except ValueError as e:
        raise ConfigError(f"wind record {path}: gate heights in the header must be numbers ({e})") from None
    times, speeds = [], []
    for n, row in enumerate(rows[1:], start=2):
        if not row:
            continue
        if len(row) != len(header):
            raise ConfigError(f"wind record {path}, line {n}: {len(row)} fields, expected {len(header)}")
        try:
            times.append(_parse_time(row[0]))
            speeds.append([float(x) for x in row[1:]])
        except ValueError as e:
            raise ConfigError(f"wind record {path}, line {n}: {e} (missing values are not filled here)") from None
    sp = np.array(speeds)
    if not np.all(np.isfinite(sp)) or np.any(sp < 0):
        raise ConfigError(f"wind record {path}: speeds must be finite and >= 0")
    if len(times) < 2:
        interval = math.nan
    else:
        steps = {(b - a).total_seconds() for a, b in zip(times, times[1:])}
        if len(steps) != 1:
            raise ConfigError(f"wind record {path}: intervals are not evenly spaced ({sorted(steps)[:5]} s)")
        interval = steps.pop()
    return Record(path=path, times=times, heights_m=heights, speeds=sp, interval_s=interval)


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
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"trajectory {path} not found")
    with path.open(newline="") as f:
        rows = list(csv.DictReader(f))
    if not rows or "altitude_m" not in rows[0] or "k" not in rows[0]:
        raise ConfigError(f"trajectory {path}: expected the 'awe run --trajectory' columns k,time,altitude_m,...")
    ks = [int(r["k"]) for r in rows]
    if ks != list(range(len(ks))):
        raise ConfigError(f"trajectory {path}: k must run 0, 1, 2, ...")
    return np.array([float(r["altitude_m"]) for r in rows])


def estimate_sigma(record: Record, h_min: float, h_max: float) -> tuple[float, float, float]:
    """The forecast's Sigma ``(hh, ht, tt)`` estimated from the record's
    operating gates (heights within ``[h_min, h_max]``) exactly as
    ``planner::forecast::Sigma::estimate`` does (and so as ``awe run``): mean
    over ``k < K-1``, ``i < n-1`` of ``dh^2``, ``dh dt``, ``dt^2`` with
    ``dh = X[k, i+1] - X[k, i]``, ``dt = X[k+1, i] - X[k, i]``, summed in the
    same order."""
    cols = [j for j, h in enumerate(record.heights_m) if h_min <= h <= h_max]
    x = record.speeds[:, cols].tolist()
    hh = ht = tt = 0.0
    m = 0
    for k in range(len(x) - 1):
        row, nxt = x[k], x[k + 1]
        for i in range(len(cols) - 1):
            dh = row[i + 1] - row[i]
            dt = nxt[i] - row[i]
            if math.isfinite(dh) and math.isfinite(dt):
                hh += dh * dh
                ht += dh * dt
                tt += dt * dt
                m += 1
    if m == 0:
        return (0.0, 0.0, 0.0)
    return (hh / m, ht / m, tt / m)

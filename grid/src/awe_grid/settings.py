"""The run settings both example scenarios check before anything starts.

The mosaik scenario (:mod:`awe_grid.mosaik.scenario`) and the HELICS
federation (:mod:`awe_grid.helics.federation`) check their settings the same
way: the step (:func:`check_step`), the simulated hours against the step and
the record's length (:func:`check_hours`), the input files
(:func:`check_input_file`), the output directory (:func:`check_out_dir`) and
a wall-clock limit (:func:`check_timeout`). Written once here so that both
worlds refuse and accept the same configurations, with the same messages.
The FMU and the wind record check their files here too.
"""

from __future__ import annotations

import math
import os
from pathlib import Path
from typing import Any

from awe.files import FileTooLarge, NotRegularFile, check_regular

from .errors import ConfigError

#: The shortest communication step (s) of either world: the FMU's shortest
#: planning interval is 1 s (``planner::config::limits::TAU_S``), and a finer
#: step only multiplies the steps (HELICS counts time in nanoseconds).
MIN_STEP_S = 1.0
#: The longest wall-clock limit of a run (s): 30 days.
MAX_TIMEOUT_S = 30 * 86400.0


def _number(name: str, value: Any) -> float:
    """`value` as a finite float, or a ConfigError naming `name`."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{name} {value!r}: expected a number")
    try:
        x = float(value)
    except OverflowError:
        raise ConfigError(f"{name} {value!r}: too large for a number") from None
    if not math.isfinite(x):
        raise ConfigError(f"{name} {value!r}: expected a finite number")
    return x


def check_step(step_s: float, tau: float, what: str) -> int:
    """Checks that a communication step divides ``tau``; returns ``tau / step_s``.

    Parameters
    ----------
    step_s
        The co-simulation's step (s).
    tau
        The FMU's planning interval (s).
    what
        How the step is named in the error, e.g. ``"mosaik step of 420 s"``.

    Raises
    ------
    ConfigError
        When ``step_s`` is not a finite number of at least :data:`MIN_STEP_S`
        or ``tau / step_s`` is not a whole number; the message lists steps
        that would do.
    """
    if isinstance(step_s, bool) or not isinstance(step_s, (int, float)) or not math.isfinite(step_s):
        raise ConfigError(f"the {what}: expected a finite number of seconds")
    step = float(step_s)
    if not step >= MIN_STEP_S:
        raise ConfigError(f"the {what} is below the shortest step of {MIN_STEP_S:g} s (MIN_STEP_S)")
    ratio = tau / step
    if not math.isfinite(ratio) or abs(ratio - round(ratio)) > 1e-9 * max(1.0, ratio) or round(ratio) < 1:
        divisors = [d for d in (60, 300, 600, 900, 1800, 3600) if d <= tau and abs(tau / d - round(tau / d)) < 1e-9]
        raise ConfigError(
            f"the {what} does not divide the FMU's planning interval tau = {tau:g} s; "
            f"use a step that divides it" + (f", e.g. {', '.join(f'{d} s' for d in divisors)}" if divisors else "")
        )
    return int(round(ratio))


def check_hours(name: str, hours: Any, step_s: float, tau: float, record_intervals: int, record: Any,
                start: int = 0) -> tuple[int, int]:
    """The steps and record intervals that `hours` of simulation need, checked
    against the step and the record's length before anything runs.

    Parameters
    ----------
    name
        How the setting is named in messages (``--hours``, ``hours =``).
    hours
        Simulated hours from record interval `start`.
    step_s, tau
        The (checked) communication step and the FMU's planning interval (s).
    record_intervals, record
        The record's length in intervals, and its name for messages.
    start
        The first record interval.

    Returns
    -------
    (steps, intervals)
        Whole steps of `step_s`, and the record intervals they span.

    Raises
    ------
    ConfigError
        Hours that are not finite, not a positive whole number of steps, or
        that need more intervals than the record has from `start`.
    """
    total_s = _number(name, hours) * 3600.0
    steps = total_s / step_s
    if not (math.isfinite(steps) and steps >= 1 and abs(steps - round(steps)) < 1e-9):
        raise ConfigError(f"{name} {hours!r} must be a positive whole number of {step_s:g}-s steps")
    steps = int(round(steps))
    intervals = math.ceil(steps * step_s / tau - 1e-9)
    if start + intervals > record_intervals:
        raise ConfigError(
            f"{hours:g} h from record interval {start} need {intervals} intervals; "
            f"the wind record {record} has {record_intervals}"
        )
    return steps, intervals


def check_timeout(name: str, timeout_s: Any) -> float:
    """A wall-clock limit (s): finite, positive, at most :data:`MAX_TIMEOUT_S`."""
    t = _number(name, timeout_s)
    if not 0 < t <= MAX_TIMEOUT_S:
        raise ConfigError(f"{name} {t:g} must lie within (0, {MAX_TIMEOUT_S:g}] s (MAX_TIMEOUT_S: 30 days)")
    return t


def check_input_file(
    path: str | os.PathLike[str], what: str, limit: int, limit_name: str, hint: str = ""
) -> Path:
    """An input file (the wind record, the FMU, a trajectory) that exists and
    is a regular file of at most `limit` bytes, from its metadata before it
    is opened (:func:`awe.files.check_regular`): a FIFO, a device or a
    directory is named as such, not "not found" (reading a FIFO would wait
    for ever, a device read for ever)."""
    path = Path(path)
    try:
        check_regular(path, limit, limit_name)
    except FileNotFoundError:
        raise ConfigError(f"{what} {path} not found{hint}") from None
    except FileTooLarge as e:
        raise ConfigError(f"{what} {path}: {e}") from None
    except NotRegularFile as e:
        raise ConfigError(f"{what} {path} is {e}") from None
    except OSError as e:
        raise ConfigError(f"{what} {path} cannot be read: {e.strerror or e}") from None
    return path


def check_out_dir(name: str, out: str | os.PathLike[str]) -> Path:
    """An output directory that exists, or whose nearest existing ancestor is
    a directory (it is created when the run starts, not by this check)."""
    out = Path(out)
    for p in (out, *out.parents):
        if p.exists():
            if not p.is_dir():
                where = "" if p == out else f": {p} is not a directory"
                raise ConfigError(f"{name} {out} cannot be a directory{where or ' (it is a file)'}")
            if not os.access(p, os.W_OK | os.X_OK):
                raise ConfigError(f"{name} {out}: {p} is not writable")
            return out
    return out

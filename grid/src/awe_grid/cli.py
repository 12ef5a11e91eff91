"""What the two example commands (``awe-mosaik-scenario``,
``awe-helics-scenario``) share: the options both take, in the same words
(:func:`add_run_options`, :func:`add_input_options`), and how a command runs
its scenario and turns its errors into an exit status (:func:`scenario_main`)."""

from __future__ import annotations

import argparse
import sys
from pathlib import Path
from typing import Any, Callable

from .errors import ConfigError
from .network import DEFAULT_BUS
from .report import print_summary

#: Exit status of a scenario refused before it started (a :class:`ConfigError`).
EXIT_CONFIG = 2
#: Exit status of a scenario that failed while it ran (one of ``failures``).
EXIT_RUN_FAILED = 1


def add_run_options(
    ap: argparse.ArgumentParser, out: str, step_type: type, step_s: float, step_help: str, bus: bool = True
) -> None:
    """Adds ``--out`` (default `out`), ``--hours``, ``--step`` (of `step_type`,
    default `step_s`, described by `step_help`) and, with `bus`, ``--bus``."""
    ap.add_argument("--out", default=out, help=f"output directory [{out}]")
    ap.add_argument("--hours", type=float, default=48.0, help="simulated hours from the record's start [48]")
    ap.add_argument("--step", type=step_type, default=step_s, help=f"{step_help} [{step_s:g}]")
    if bus:
        ap.add_argument("--bus", default=DEFAULT_BUS, help=f"name of the CIGRE LV bus of the turbine [{DEFAULT_BUS}]")


def add_input_options(ap: argparse.ArgumentParser) -> None:
    """Adds ``--record`` and ``--fmu`` (defaults: :mod:`awe_grid.paths`)."""
    ap.add_argument("--record", default=None, help="wind record (wide CSV) [$AWE_RECORD or planner/data/default_record.csv]")
    ap.add_argument("--fmu", default=None, help="AweTurbine.fmu [$AWE_FMU or target/fmu/AweTurbine.fmu]")


def scenario_main(
    run: Callable[[], dict[str, Any]],
    headline: Callable[[dict[str, Any]], str],
    out: str | Path,
    failures: tuple[type[Exception], ...] = (),
) -> int:
    """Runs a scenario for its console script and returns the exit status.

    ``run()`` runs it and returns its summary; then ``headline(summary)`` is
    printed, followed by :func:`print_summary` of the files in ``out``.
    A :class:`ConfigError` (a setting refused before anything started) exits
    with :data:`EXIT_CONFIG`, an exception of ``failures`` (the run failed
    under way) with :data:`EXIT_RUN_FAILED`; either prints ``error: ...`` to
    stderr and nothing else."""
    try:
        s = run()
    except ConfigError as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_CONFIG
    except failures as e:
        print(f"error: {e}", file=sys.stderr)
        return EXIT_RUN_FAILED
    print(headline(s))
    print_summary(s, Path(out))
    return 0

"""Sweeps of studies over records and parameter grids, run on Dask.

A sweep is a TOML spec (records, a grid of parameter or option values, the
evaluation options, what to run) turned into one task per record and grid
point. The tasks run on ``dask.distributed``: a ``LocalCluster`` of one
single-threaded worker process per core by default, or any existing cluster.
Each finished task is one Parquet file in ``OUT/tasks``, named by a content
hash of what determines its result (record SHA-256, parameters, options, what
to run, package version), written under a temporary name and renamed: a rerun
skips the finished tasks, so an interrupted sweep resumes and loses nothing.
``OUT/summary.parquet`` and ``OUT/summary.csv`` hold one row per task and
scenario or baseline (named as in ``study.csv``; a study's rows carry the
claims' verdicts, one ``finding_...`` column per claim), ``OUT/failures.json`` the
tasks that failed (message, record, parameters), ``OUT/sweep.json`` what this
run did, one figure the remote-vs-multiple gain over the first two swept
keys, and ``OUT/summary.html`` the figure and the summary on one
self-contained page.

Modules: :mod:`awe.sweeps.spec` (the spec), :mod:`awe.sweeps.tasks` (the
tasks and what a worker runs), :mod:`awe.sweeps.outputs` (the files),
:mod:`awe.sweeps.driver` (:func:`sweep`) and :mod:`awe.sweeps.cli`
(``awe-sweep``).

The spec is checked completely before any task starts (unknown keys, missing
records, invalid values: a :class:`SpecError` naming the file and the key);
every grid point's parameters are built as :class:`awe.Params`.

Test hook (for the tests of this module only): when the environment variable
``AWE_SWEEP_CRASH_ONCE`` names a directory holding a file ``arm``, the first
task that starts in a worker renames it to ``fired`` and kills its worker
process (``os._exit``), as a crashed machine would.
"""

from __future__ import annotations

from .cli import main
from .driver import SweepInterrupted, SweepResult, sweep
from .outputs import OutputError, write_figure, write_page
from .spec import (
    EVALUATION_DEFAULTS,
    EVALUATION_KEYS,
    GRID_OPTION_KEYS,
    MAX_TASKS,
    PARAM_KEYS,
    Scenario,
    Spec,
    SpecError,
    load_spec,
)
from .tasks import BASELINES, CRASH_HOOK, FINDING_COLUMNS, RESULT_COLUMNS, Failure, Task, finding_verdicts, run_task, study_rows, tasks_of

__all__ = [
    "SpecError", "OutputError", "SweepInterrupted", "Scenario", "Spec", "Task", "Failure", "SweepResult", "load_spec", "tasks_of", "run_task",
    "study_rows", "finding_verdicts", "write_figure", "write_page", "sweep", "main", "BASELINES", "CRASH_HOOK",
    "EVALUATION_DEFAULTS", "EVALUATION_KEYS", "FINDING_COLUMNS", "GRID_OPTION_KEYS", "MAX_TASKS", "PARAM_KEYS",
    "RESULT_COLUMNS",
]

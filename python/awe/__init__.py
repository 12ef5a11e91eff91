"""Altitude control of buoyant airborne wind energy turbines, from Python.

The ``planner`` library of the ``awe`` command line as a package: wind
records (:func:`read_record`, :class:`Record`: text and netCDF files,
numpy, pandas and xarray, module :mod:`awe.records`), validated parameters
(:class:`Params`), single runs (:func:`run`), the study (:func:`study`) and
the planner comparison (:func:`compare`), the forecast's Sigma of a record
(:func:`estimate_sigma`), and sweeps of studies over records and parameter
grids on Dask (:func:`sweep`, module :mod:`awe.sweeps`, command ``awe-sweep``;
extra ``sweep``). Every computation releases the GIL, so Python threads run
studies in parallel. Results (module :mod:`awe.results`) are the very JSON
that ``awe study`` and ``awe compare`` write, parsed into dicts, with their
tables as pandas DataFrames; :mod:`awe.fmu` runs the package's FMUs in fmpy.
"""

from __future__ import annotations

from typing import Any

from . import _awe, files, fmu
from ._awe import Params, Record, RecordError
from ._version import __version__
from .evaluation import compare, estimate_sigma, fit_forecast, run, study
from .records import read_record
from .results import TRAJECTORY_COLUMNS, CompareResult, ForecastStudyResult, RunResult, StudyResult, trajectory_frame

# Defined in awe.evaluation, named as the package's own (help(), pickles).
for _f in (estimate_sigma, fit_forecast, run, study, compare):
    _f.__module__ = __name__
del _f

__all__ = [
    "Params",
    "Record",
    "RecordError",
    "read_record",
    "estimate_sigma",
    "fit_forecast",
    "run",
    "study",
    "compare",
    "sweep",
    "RunResult",
    "StudyResult",
    "ForecastStudyResult",
    "CompareResult",
]


def sweep(spec: Any, out: Any = None, client: Any = None, **kwargs: Any) -> Any:
    """Runs a sweep of studies on Dask: :func:`awe.sweeps.sweep` (needs the extra ``sweep``).

    Parameters
    ----------
    spec : path, dict or awe.sweeps.Spec
        The sweep spec (TOML).
    out : path, optional
        Output directory (default: the spec's ``out``).
    client : distributed.Client, optional
        An existing Dask client (default: a new ``LocalCluster``).
    **kwargs
        ``workers``, ``scheduler``, ``retries``, ``progress``, ``quiet``.

    Returns
    -------
    awe.sweeps.SweepResult
        The summary, the tasks run and skipped, the failures.
    """
    from .sweeps import sweep as _sweep

    return _sweep(spec, out, client, **kwargs)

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

import os
from importlib import metadata as _metadata
from typing import Any, Dict, Optional, Union

from . import _awe, files, fmu
from ._awe import Params, Record, RecordError
from .records import read_record
from .results import TRAJECTORY_COLUMNS, CompareResult, RunResult, StudyResult, trajectory_frame

__all__ = [
    "Params",
    "Record",
    "RecordError",
    "read_record",
    "estimate_sigma",
    "run",
    "study",
    "compare",
    "sweep",
    "RunResult",
    "StudyResult",
    "CompareResult",
]

try:
    #: The package version (part of every sweep task's key).
    __version__ = _metadata.version("awe-altitude")
except _metadata.PackageNotFoundError:  # pragma: no cover - run from a source tree without installing
    __version__ = "0+unknown"


def _record(record: Any) -> Any:
    """The record argument with a path read here (so that a netCDF path reads too)."""
    if isinstance(record, (str, os.PathLike)):
        return read_record(record)
    return record


def estimate_sigma(record: Union[Record, str, None] = None, params: Union[Params, Dict[str, Any], None] = None) -> Any:
    """The forecast's Sigma ``(hh, ht, tt)`` of a record over the operating
    gates of `params` (``h_min``..``h_max``), as ``awe run`` estimates it
    from the whole record.

    Parameters
    ----------
    record : Record, str or None
        The record, a path to read, or None for the embedded default season.
    params : Params or dict, optional
        Parameters.
    """
    return _awe.estimate_sigma(_record(record), params)


def run(
    record: Union[Record, str, None] = None,
    sensor: Optional[str] = None,
    objective: Optional[str] = None,
    alpha: Optional[float] = None,
    baseline: Optional[str] = None,
    planner: str = "dp",
    params: Union[Params, Dict[str, Any], None] = None,
    train_days: Optional[float] = None,
    sigma: Optional[str] = None,
    forecast: str = "persistence",
    bootstrap: int = 2000,
) -> RunResult:
    """One scenario or baseline over a record, as ``awe run``.

    Parameters
    ----------
    record : Record, str or None
        The record, a path to read, or None for the embedded default season.
    sensor : {"single", "multiple", "remote"}, optional
        Sensor configuration of a controller (with `objective`).
    objective : {"expected-energy", "ucb", "probability-of-improvement"}, optional
        Objective of a controller; ``ucb`` needs `alpha`.
    alpha : float, optional
        UCB quantile level in (0, 1].
    baseline : str, optional
        Instead of a controller: ``omniscient``, ``fixed-best``, ``fixed-worst``,
        ``fixed-trained-best`` or ``fixed-trained-worst`` (the last two need `train_days`).
    planner : str
        Horizon solver: ``dp``, ``flow``, ``continuous`` or ``continuous:RHO``.
    params : Params or dict, optional
        Parameters (default: METHOD.md's table).
    train_days : float, optional
        Train/test split: the first D days train, the rest is evaluated.
    sigma : {"full", "train", "online"}, optional
        Which Sigma the forecast uses.
    forecast : {"persistence", "memory"}
        The forecast.
    bootstrap : int
        Paired day-block bootstrap resamples for the 95 % interval (0 = off).

    Returns
    -------
    RunResult
        A dict (attributes too): ``label``, ``first`` (first evaluated
        interval of the record), ``metrics`` (mean_power_kw, p1_kw, p2_kw,
        p3_kw, ratio, travel_km, moves), ``ci95`` (a pair or None),
        ``altitude_m`` (fixed runs), ``heights_m``, ``evaluation`` and
        ``trajectory``: a DataFrame with the columns of ``awe run
        --trajectory``, ``time`` in UTC datetimes.

    Raises
    ------
    ValueError
        For a bad option or parameter, or parameters that do not fit the record.
    RecordError
        When a record path cannot be read.
    """
    out = _awe.run(_record(record), sensor, objective, alpha, baseline, planner, params, train_days, sigma, forecast, bootstrap)
    out["trajectory"] = trajectory_frame(out["trajectory"])
    return RunResult(out)


def study(
    record: Union[Record, str, None] = None,
    params: Union[Params, Dict[str, Any], None] = None,
    alphas: str = "0.50:0.99:0.01",
    planner: str = "dp",
    train_days: Optional[float] = None,
    sigma: Optional[str] = None,
    forecast: str = "persistence",
    bootstrap: int = 2000,
    threads: int = 3,
) -> StudyResult:
    """The study of METHOD.md section 8, as ``awe study``.

    Parameters
    ----------
    record : Record, str or None
        The record, a path to read, or None for the embedded default season.
    params : Params or dict, optional
        Parameters.
    alphas : str
        UCB alpha sweep ``start:stop:step`` (inclusive).
    planner : str
        Horizon solver.
    train_days, sigma, forecast, bootstrap
        The evaluation, as for :func:`run`.
    threads : int
        Threads of computation, 1 to 16 (1 runs the three sensors' runs one
        after another in the calling thread; more run them side by side, a
        thread with no sensor to take helping another's). The results do not
        depend on it.

    Returns
    -------
    StudyResult
        The content of ``study.json`` as a dict (record, params, planner,
        evaluation, sigma, baselines, scenarios, ucb_sweep, findings,
        wall_time_s), with ``scenarios``, ``baselines``, ``ucb_sweep`` and
        ``findings`` as DataFrames (intervals as ``ci_lo``/``ci_hi``),
        ``report`` (the plain dict), ``to_json()`` and an HTML summary.

    Raises
    ------
    ValueError
        For a bad option or parameter.
    """
    return StudyResult(_awe.study(_record(record), params, alphas, planner, train_days, sigma, forecast, bootstrap, threads))


def compare(
    record: Union[Record, str, None] = None,
    params: Union[Params, Dict[str, Any], None] = None,
    sensor: Optional[str] = None,
    objective: str = "expected-energy",
    alpha: Optional[float] = None,
    planners: Union[str, list, None] = None,
    train_days: Optional[float] = None,
    sigma: Optional[str] = None,
    forecast: str = "persistence",
    bootstrap: int = 2000,
) -> CompareResult:
    """DP against the convex planners over one season, as ``awe compare``.

    Parameters
    ----------
    record : Record, str or None
        The record, a path to read, or None for the embedded default season.
    params : Params or dict, optional
        Parameters.
    sensor : str, optional
        One sensor configuration (default: all three).
    objective : str
        Objective every planner maximizes.
    alpha : float, optional
        UCB quantile level.
    planners : str or list of str, optional
        Planners (``"dp,flow,continuous"`` by default).
    train_days, sigma, forecast, bootstrap
        The evaluation, as for :func:`run`.

    Returns
    -------
    CompareResult
        The content of ``compare.json`` as a dict, with ``rows`` as a
        DataFrame, ``report``, ``to_json()`` and an HTML summary.

    Raises
    ------
    ValueError
        For a bad option or parameter.
    """
    return CompareResult(
        _awe.compare(_record(record), params, sensor, objective, alpha, planners, train_days, sigma, forecast, bootstrap)
    )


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

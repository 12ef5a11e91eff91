"""The planner's computations over a record, as the package exposes them
(:func:`awe.run`, :func:`awe.study`, :func:`awe.compare`,
:func:`awe.estimate_sigma`): the extension's calls with a record path read
by :func:`awe.records.read_record` and the reports wrapped in the result
types of :mod:`awe.results`. Re-exported by the package, whose names they are.
"""

from __future__ import annotations

import os
from typing import Any, Dict, Optional, Sequence, Union

from . import _awe
from ._awe import Params, Record
from .records import read_record
from .results import CompareResult, ForecastStudyResult, RunResult, StudyResult, trajectory_frame


def _record(record: Any) -> Any:
    """The record argument with a path read here (so that a netCDF path reads too)."""
    if isinstance(record, (str, os.PathLike)):
        return read_record(record)
    return record


#: What ``export_limit=`` takes (METHOD.md 14): a cap in kW, a path to a
#: ``time,cap_kw`` series, or one cap per record interval.
ExportLimit = Union[float, str, "os.PathLike[str]", Sequence[float], None]


def _cap(export_limit: ExportLimit) -> Any:
    """``export_limit`` as the extension takes it: an ndarray as a list of floats."""
    tolist = getattr(export_limit, "tolist", None)
    return tolist() if callable(tolist) and not isinstance(export_limit, (str, bytes)) else export_limit


def _evaluation(
    train_days: Optional[float],
    sigma: Optional[str],
    forecast: Optional[str],
    bootstrap: int,
    fitted: Optional[Dict[str, Any]] = None,
) -> Dict[str, Any]:
    """The evaluation options as the extension takes them: one dict."""
    return {"train_days": train_days, "sigma": sigma, "forecast": forecast, "bootstrap": bootstrap, "fitted": fitted}


def fit_forecast(
    record: Union[Record, str, None] = None,
    forecast: str = "gpkf",
    params: Union[Params, Dict[str, Any], None] = None,
    train_days: Optional[float] = None,
    sigma: Optional[str] = None,
) -> Dict[str, Any]:
    """A forecast's values fitted on a record (METHOD.md 13), as ``awe fit --json``.

    Parameters
    ----------
    record : Record, str or None
        The record, a path to read, or None for the embedded default season.
    forecast : {"shear", "gpkf"}
        The model to fit.
    params : Params or dict, optional
        Parameters.
    train_days : float, optional
        Fit on the first D days only (the training part of a run with `train_days`).
    sigma : {"full", "train", "online"}, optional
        Chooses the fitting data as the runs do (the whole record under
        ``full``, the training part otherwise).

    Returns
    -------
    dict
        The fitted values: ``forecast``, what the fit reports (intervals,
        pairs or heights_m, grid, ...) and ``fit``, the values a run
        (``fitted=``) or the FMU's parameters take.

    Raises
    ------
    ValueError
        For a bad option, or a record on which the model cannot be fitted.
    """
    return _awe.fit_forecast(_record(record), forecast, params, train_days, sigma)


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


# `run`, `study` and `compare` each spell out the options they share, in
# their signatures and numpydoc sections: those are what help() and
# inspect.signature show a user (and what _awe.pyi restates for the
# extension), so the repetition is the public interface's shape, left so.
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
    forecast: Optional[str] = None,
    bootstrap: int = 2000,
    fitted: Optional[Dict[str, Any]] = None,
    export_limit: ExportLimit = None,
    cap_blind: bool = False,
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
    forecast : {"persistence", "memory", "shear", "gpkf"}, optional
        The forecast (METHOD.md 4, 11.3, 13.1, 13.2; default: persistence,
        or the model of `fitted`). Shear and gpkf are fitted on the record
        (the training part with `train_days`) unless `fitted` gives their values.
    fitted : dict, optional
        Fitted values of the shear or gpkf forecast, as
        :func:`fit_forecast` returns them (``awe run --fitted FILE``).
    bootstrap : int
        Paired day-block bootstrap resamples for the 95 % interval (0 = off).
    export_limit : float, str, path or sequence of float, optional
        Export limit (METHOD.md 14), as ``--export-limit`` /
        ``--export-limit-file``: a cap on the generated power in kW in every
        interval; a path to a ``time,cap_kw`` CSV with one row per record
        interval; or a sequence (list, ndarray) of one cap per record
        interval. ``inf`` or any value >= 1e30 is no cap; a cap must be >= 0.
    cap_blind : bool
        Plan as if there were no export limit, the limit still curtailing
        what is flown (``--cap-blind``; needs `export_limit`).

    Returns
    -------
    RunResult
        A dict (attributes too): ``label``, ``first`` (first evaluated
        interval of the record), ``metrics`` (mean_power_kw, p1_kw, p2_kw,
        p3_kw, ratio, travel_km, moves), ``ci95`` (a pair or None),
        ``altitude_m`` (fixed runs), ``heights_m``, ``evaluation`` and
        ``trajectory``: a DataFrame with the columns of ``awe run
        --trajectory``, ``time`` in UTC datetimes (under an export limit
        also ``cap_kw``, NaN for none, and ``p1_curtailed_kw``).

    Raises
    ------
    ValueError
        For a bad option or parameter, or parameters that do not fit the
        record; a bad cap (negative, NaN, a series that does not fit the
        record), naming ``export_limit`` and its limit.
    RecordError
        When a record path cannot be read.
    """
    evaluation = _evaluation(train_days, sigma, forecast, bootstrap, fitted)
    out = _awe.run(
        _record(record), sensor, objective, alpha, baseline, planner, params, evaluation,
        export_limit=_cap(export_limit), cap_blind=cap_blind,
    )  # fmt: skip
    out["trajectory"] = trajectory_frame(out["trajectory"])
    return RunResult(out)


def study(
    record: Union[Record, str, None] = None,
    params: Union[Params, Dict[str, Any], None] = None,
    alphas: str = "0.50:0.99:0.01",
    planner: str = "dp",
    train_days: Optional[float] = None,
    sigma: Optional[str] = None,
    forecast: Optional[str] = None,
    bootstrap: int = 2000,
    threads: int = 3,
    fitted: Optional[Dict[str, Any]] = None,
    export_limit: ExportLimit = None,
    forecasts: Union[str, Sequence[str], None] = None,
) -> Union[StudyResult, ForecastStudyResult]:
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
    train_days, sigma, forecast, bootstrap, fitted
        The evaluation, as for :func:`run`.
    threads : int
        Threads of computation, 1 to 16 (1 runs the three sensors' runs one
        after another in the calling thread; more run them side by side, a
        thread with no sensor to take helping another's). The results do not
        depend on it.
    export_limit : float, str, path or sequence of float, optional
        Export limit, as for :func:`run`: every run flies under it, and the
        nine scenarios run cap-aware and cap-blind (``awe study
        --export-limit``).
    forecasts : str or list of str, optional
        A study of several forecasts (METHOD.md 13.4, ``awe study
        --forecasts``): among ``persistence``, ``shear`` and ``gpkf``, each
        once (``"persistence,shear,gpkf"`` or a list); not beside an export
        limit.

    Returns
    -------
    StudyResult or ForecastStudyResult
        The content of ``study.json`` as a dict (record, params, planner,
        evaluation, sigma, baselines, scenarios, ucb_sweep, findings,
        wall_time_s), with ``scenarios``, ``baselines``, ``ucb_sweep`` and
        ``findings`` as DataFrames (intervals as ``ci_lo``/``ci_hi``),
        ``report`` (the plain dict), ``to_json()`` and an HTML summary. With
        `forecasts`: a :class:`ForecastStudyResult` (the comparison, the
        findings and the skill table as DataFrames, each model's study as a
        :class:`StudyResult`).

    Raises
    ------
    ValueError
        For a bad option or parameter.
    """
    evaluation = _evaluation(train_days, sigma, forecast, bootstrap, fitted)
    out = _awe.study(
        _record(record), params, alphas, planner, evaluation, threads, export_limit=_cap(export_limit),
        forecasts=forecasts,
    )  # fmt: skip
    return ForecastStudyResult(out) if forecasts is not None else StudyResult(out)


def compare(
    record: Union[Record, str, None] = None,
    params: Union[Params, Dict[str, Any], None] = None,
    sensor: Optional[str] = None,
    objective: str = "expected-energy",
    alpha: Optional[float] = None,
    planners: Union[str, list, None] = None,
    train_days: Optional[float] = None,
    sigma: Optional[str] = None,
    forecast: Optional[str] = None,
    bootstrap: int = 2000,
    fitted: Optional[Dict[str, Any]] = None,
    export_limit: ExportLimit = None,
    cap_blind: bool = False,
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
    train_days, sigma, forecast, bootstrap, fitted
        The evaluation, as for :func:`run`.
    export_limit, cap_blind
        The export limit and the cap-blind planning, as for :func:`run`.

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
    evaluation = _evaluation(train_days, sigma, forecast, bootstrap, fitted)
    return CompareResult(
        _awe.compare(
            _record(record), params, sensor, objective, alpha, planners, evaluation,
            export_limit=_cap(export_limit), cap_blind=cap_blind,
        )
    )  # fmt: skip

"""Altitude control of buoyant airborne wind energy turbines, from Python.

The ``planner`` library of the ``awe`` command line as a package: wind
records (:func:`read_record`, :class:`Record`), validated parameters
(:class:`Params`), single runs (:func:`run`), the study (:func:`study`) and
the planner comparison (:func:`compare`), the forecast's Sigma of a record
(:func:`estimate_sigma`), and sweeps of studies over records and parameter
grids on Dask (:func:`sweep`, module :mod:`awe.sweeps`, command ``awe-sweep``;
extra ``sweep``). Every computation releases the GIL, so Python threads run
studies in parallel. Reports are the very JSON that ``awe study`` and ``awe
compare`` write, parsed into dicts.
"""

from __future__ import annotations

from importlib import metadata as _metadata
from typing import Any, Dict, Optional, Union

from . import _awe
from ._awe import Params, Record, RecordError, estimate_sigma, read_record

__all__ = ["Params", "Record", "RecordError", "read_record", "estimate_sigma", "run", "study", "compare", "sweep"]

try:
    #: The package version (part of every sweep task's key).
    __version__ = _metadata.version("awe")
except _metadata.PackageNotFoundError:  # pragma: no cover - run from a source tree without installing
    __version__ = "0+unknown"

#: Columns of the trajectory, as ``awe run --trajectory`` writes them.
TRAJECTORY_COLUMNS = ("k", "time", "altitude_m", "move_km", "wind_m_s", "p1_kw", "p2_kw", "p3_kw", "net_kw")


def _frame(columns: Dict[str, Any]) -> Any:
    """The trajectory columns as a pandas DataFrame, or the dict of numpy arrays without pandas."""
    try:
        import pandas
    except ImportError:  # pragma: no cover - pandas is optional
        return columns
    return pandas.DataFrame({c: columns[c] for c in TRAJECTORY_COLUMNS}, columns=list(TRAJECTORY_COLUMNS))


def _datetimes(times: Any) -> Any:
    """A pandas ``DatetimeIndex`` or Series of datetimes as naive UTC
    ``datetime64`` (tz-aware converted to UTC, naive taken as UTC); anything
    else as given."""
    try:
        import pandas
    except ImportError:  # pragma: no cover - pandas is optional
        return times
    if isinstance(times, (pandas.DatetimeIndex, pandas.Series)):
        if isinstance(times.dtype, pandas.DatetimeTZDtype) or times.dtype.kind == "M":
            index = pandas.DatetimeIndex(times)
            if index.tz is not None:
                index = index.tz_convert("UTC").tz_localize(None)
            return index.to_numpy()
    return times


def _seconds(a: Any) -> Any:
    """Interval start times as float64 seconds since 1970-01-01 UTC, from
    numbers (seconds) or ``datetime64`` values. NaT becomes NaN, which the
    record's checks refuse naming the row."""
    import numpy as np

    if a.dtype.kind == "M":
        return (a - np.datetime64(0, "s")) / np.timedelta64(1, "s")
    return _floats("times", a)


def _array(name: str, values: Any, ndim: int) -> Any:
    """`values` as a numpy array of `ndim` dimensions, or a TypeError naming the argument."""
    import numpy as np

    try:
        a = np.asarray(values)
    except (TypeError, ValueError) as e:
        raise TypeError(f"{name}: cannot be read as an array ({e})") from None
    if a.ndim != ndim:
        raise ValueError(f"{name} has {a.ndim} dimension(s) (shape {a.shape}); expected {ndim}")
    return a


def _floats(name: str, a: Any) -> Any:
    """A numeric (not bool) array as float64, or a TypeError naming the argument."""
    import numpy as np

    if a.dtype.kind not in "iuf":
        raise TypeError(f"{name}: expected numbers, got an array of {a.dtype}")
    return np.asarray(a, dtype=np.float64)  # no copy of a float64 array, whatever its strides


_from_float64_arrays = Record.from_arrays


def _from_arrays(times: Any, gates_m: Any, speeds: Any, fill: bool = False) -> Record:
    """Builds a record from array-likes, checked as a read file is.

    Parameters
    ----------
    times : array-like
        Interval start times: seconds (since 1970-01-01 UTC or any origin;
        ints, floats, float32), ``datetime64`` values or a pandas
        ``DatetimeIndex`` (tz-aware times are converted to UTC; naive ones
        are taken as UTC).
    gates_m : array-like
        Gate heights above ground (m), strictly increasing.
    speeds : array-like
        Speeds (m/s), shape ``(len(times), len(gates_m))``; NaN = missing.
    fill : bool
        Fill missing values as ``read_record(fill=True)`` does.

    Raises
    ------
    RecordError
        Naming the array and the index (``arrays: times[2] = 3000: ...``), or
        the size limit, checked from the shapes before anything is copied.
    TypeError, ValueError
        For an argument that is not numbers, or of the wrong shape.
    """
    t = _array("times", _datetimes(times), 1)
    h = _array("gates_m", gates_m, 1)
    # The sizes from the shapes, before any conversion copies a value.
    _awe._check_array_size(len(t), len(h))
    return _from_float64_arrays(_seconds(t), _floats("gates_m", h), _floats("speeds", _array("speeds", speeds, 2)), fill)


def _from_pandas(frame: Any, fill: bool = False) -> Record:
    """Builds a record from a pandas DataFrame: one row per interval, one
    column per gate height (m, numbers or numeric strings); the times are the
    index (a ``DatetimeIndex`` or seconds) or a ``time`` column.

    Raises
    ------
    RecordError, TypeError, ValueError
        As :meth:`Record.from_arrays`; a column that is not a height is named.
    """
    if "time" in frame.columns:
        times, frame = frame["time"], frame.drop(columns="time")
    else:
        times = frame.index
    heights = []
    for c in frame.columns:
        try:
            heights.append(float(c))
        except (TypeError, ValueError):
            raise ValueError(f"column {c!r}: expected a gate height in m (or `time`)") from None
    return _from_arrays(times, heights, frame.to_numpy(), fill)


def _to_pandas(self: Record) -> Any:
    """The record as a pandas DataFrame: one row per interval, one column per gate height (m).

    Returns
    -------
    pandas.DataFrame
        Indexed by the interval start times, a UTC ``DatetimeIndex`` named
        ``time`` (a record in plain seconds counts from 1970-01-01); NaN
        marks a missing value. ``Record.from_pandas`` reads it back.

    Raises
    ------
    ImportError
        When pandas is not installed.
    """
    import pandas

    index = pandas.DatetimeIndex(pandas.to_datetime(self.times, unit="s", utc=True), name="time")
    return pandas.DataFrame(self.speeds, index=index, columns=list(self.gates_m))


Record.from_arrays = staticmethod(_from_arrays)  # type: ignore[method-assign]
Record.from_pandas = staticmethod(_from_pandas)  # type: ignore[attr-defined]
Record.to_pandas = _to_pandas  # type: ignore[attr-defined]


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
) -> Dict[str, Any]:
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
    dict
        ``label``, ``first`` (first evaluated interval of the record),
        ``metrics`` (mean_power_kw, p1_kw, p2_kw, p3_kw, ratio, travel_km,
        moves), ``ci95`` (a pair or None), ``altitude_m`` (fixed runs),
        ``heights_m``, ``evaluation`` and ``trajectory``: a pandas DataFrame
        with the columns of ``awe run --trajectory`` (``time`` in seconds),
        or a dict of numpy arrays without pandas.

    Raises
    ------
    ValueError
        For a bad option or parameter, or parameters that do not fit the record.
    RecordError
        When a record path cannot be read.
    """
    out = _awe.run(record, sensor, objective, alpha, baseline, planner, params, train_days, sigma, forecast, bootstrap)
    out["trajectory"] = _frame(out["trajectory"])
    return out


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
) -> Dict[str, Any]:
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
        Threads of computation, 1 to 3 (the three sensors' runs; 1 runs them
        one after another in the calling thread). The results do not depend on it.

    Returns
    -------
    dict
        The content of ``study.json``: record, params, planner, evaluation,
        sigma, baselines, scenarios, ucb_sweep, findings, wall_time_s.

    Raises
    ------
    ValueError
        For a bad option or parameter.
    """
    return _awe.study(record, params, alphas, planner, train_days, sigma, forecast, bootstrap, threads)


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
) -> Dict[str, Any]:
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
    dict
        The content of ``compare.json``.

    Raises
    ------
    ValueError
        For a bad option or parameter.
    """
    return _awe.compare(record, params, sensor, objective, alpha, planners, train_days, sigma, forecast, bootstrap)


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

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
scenario or baseline (named as in ``study.csv``), ``OUT/failures.json`` the
tasks that failed (message, record, parameters), ``OUT/sweep.json`` what this
run did, one figure the remote-vs-multiple gain over the first two swept
keys, and ``OUT/summary.html`` the figure and the summary on one
self-contained page.

The spec is checked completely before any task starts (unknown keys, missing
records, invalid values: a :class:`SpecError` naming the file and the key);
every grid point's parameters are built as :class:`awe.Params`.

Test hook (for the tests of this module only): when the environment variable
``AWE_SWEEP_CRASH_ONCE`` names a directory holding a file ``arm``, the first
task that starts in a worker renames it to ``fired`` and kills its worker
process (``os._exit``), as a crashed machine would.
"""

from __future__ import annotations

import glob
import hashlib
import itertools
import json
import math
import os
import secrets
import stat
import sys
import tempfile
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from . import _awe
from ._awe import Params
from .files import file_kind

__all__ = [
    "SpecError", "OutputError", "SweepInterrupted", "Scenario", "Spec", "Task", "Failure", "SweepResult", "load_spec", "tasks_of", "run_task",
    "study_rows", "write_figure", "write_page", "sweep", "main",
]

#: Keys of a spec's top level and of its tables.
TOP_KEYS = ("records", "out", "params", "grid", "evaluation", "run")
#: The study options of :func:`awe.study` (``alphas`` only for the full study).
EVALUATION_KEYS = ("alphas", "planner", "train_days", "sigma", "forecast", "bootstrap")
RUN_KEYS = ("what", "scenarios")
#: The parameters of :class:`awe.Params`, in the order of a parameter file.
PARAM_KEYS = tuple(Params().to_dict().keys())
#: Evaluation options that may be swept as well as parameters.
GRID_OPTION_KEYS = ("planner", "train_days", "sigma", "forecast", "bootstrap")
EVALUATION_DEFAULTS: Dict[str, Any] = {
    "alphas": "0.50:0.99:0.01",
    "planner": "dp",
    "train_days": None,
    "sigma": None,
    "forecast": "persistence",
    "bootstrap": 2000,
}
#: The result columns of every row, after the task's identity and swept keys
#: (those of ``study.csv``).
RESULT_COLUMNS = (
    "kind", "sensor", "objective", "alpha", "altitude_m", "mean_power_kw", "p1_kw", "p2_kw", "p3_kw", "ratio",
    "travel_km", "moves", "ci_lo", "ci_hi",
)
#: Baselines of a study in the order of ``study.csv``.
BASELINES = ("omniscient", "fixed_best", "fixed_worst", "fixed_trained_best", "fixed_trained_worst")
CRASH_HOOK = "AWE_SWEEP_CRASH_ONCE"
#: The most tasks (records x grid points) a spec may make: every point is
#: checked and every task listed before any starts, so the count is bounded
#: before anything is built (a thousand studies of a few seconds each is
#: already hours of one core).
MAX_TASKS = 100_000


class SpecError(ValueError):
    """A sweep spec that cannot run: names the spec and the key at fault.

    Attributes
    ----------
    source : str
        The spec file (or ``<dict>``).
    key : str
        The key, dotted (``grid.horizon``, ``records[1]``), or ``""`` for the whole spec.
    """

    def __init__(self, source: str, key: str, message: str) -> None:
        self.source = source
        self.key = key
        where = f"{source}: `{key}`" if key else source
        super().__init__(f"sweep spec {where}: {message}")


@dataclass(frozen=True)
class Scenario:
    """One named run of a ``scenarios`` sweep, as ``study.csv`` names it."""

    name: str
    kind: str
    sensor: str
    objective: str
    alpha: Optional[float]


@dataclass(frozen=True)
class Spec:
    """A checked sweep spec.

    Attributes
    ----------
    source : str
        Where it came from.
    records : tuple of str
        Record paths (globs expanded, relative to the working directory) or fsspec URLs.
    record_sha256 : tuple of str
        The SHA-256 of each record's bytes when the spec was checked.
    params : dict
        Fixed parameters.
    grid : tuple of (str, tuple)
        Swept keys (parameters or evaluation options) and their values, in spec order.
    evaluation : dict
        Fixed evaluation options (the defaults of :func:`awe.study` filled in).
    what : {"study", "scenarios"}
        The full study, or the named scenarios.
    scenarios : tuple of Scenario
        The named scenarios and baselines of a ``scenarios`` sweep.
    out : str or None
        Output directory given in the spec.
    """

    source: str
    records: Tuple[str, ...]
    record_sha256: Tuple[str, ...]
    params: Dict[str, Any]
    grid: Tuple[Tuple[str, Tuple[Any, ...]], ...]
    evaluation: Dict[str, Any]
    what: str = "study"
    scenarios: Tuple[Scenario, ...] = ()
    out: Optional[str] = None

    @property
    def swept(self) -> Tuple[str, ...]:
        """The swept keys, in spec order."""
        return tuple(k for k, _ in self.grid)


@dataclass(frozen=True)
class Task:
    """One study (or set of scenarios) of the sweep: a record and a grid point.

    Attributes
    ----------
    key : str
        Content hash (hex SHA-256) of what determines the result.
    record : str
        Record path (as the spec lists it) or URL.
    record_sha256 : str
        SHA-256 of the record's bytes, when the spec was checked.
    point : dict
        The swept keys' values.
    params : dict
        Every given parameter (fixed and swept).
    options : dict
        The evaluation options (fixed and swept) that apply to `what`.
    what : str
        ``study`` or ``scenarios``.
    scenarios : tuple of Scenario
        The scenarios of a ``scenarios`` task.
    path : str
        Where the worker reads the record: the absolute path, or the URL.
    """

    key: str
    record: str
    record_sha256: str
    point: Dict[str, Any]
    params: Dict[str, Any]
    options: Dict[str, Any]
    what: str
    scenarios: Tuple[Scenario, ...] = ()
    path: str = ""

    @property
    def id(self) -> str:
        """The short task name of the summary (the key's first 16 hex digits)."""
        return self.key[:16]


@dataclass(frozen=True)
class Failure:
    """A task that failed: its error, record and parameters."""

    task: str
    record: str
    point: Dict[str, Any]
    error: str

    def __str__(self) -> str:
        point = ", ".join(f"{k}={v!r}" for k, v in self.point.items())
        return f"task {self.task} (record {self.record}{', ' if point else ''}{point}): {self.error}"


@dataclass
class SweepResult:
    """What a sweep produced.

    Attributes
    ----------
    out : Path
        The output directory.
    summary : pyarrow.Table
        One row per task and scenario or baseline (``summary.parquet``).
    tasks : list of Task
        Every task of the spec.
    ran, skipped : list of str
        Ids of the tasks computed by this run, and of those already done before it.
    failures : list of Failure
        The tasks that failed (not in the summary).
    dashboard : str or None
        The Dask dashboard address.
    """

    out: Path
    summary: Any
    tasks: List[Task]
    ran: List[str] = field(default_factory=list)
    skipped: List[str] = field(default_factory=list)
    failures: List[Failure] = field(default_factory=list)
    dashboard: Optional[str] = None

    @property
    def ok(self) -> bool:
        """True when no task failed."""
        return not self.failures


# ---------------------------------------------------------------- the spec


def _toml_load(path: Path) -> Dict[str, Any]:
    """The TOML file as a dict (tomllib on 3.11+, tomli before): a regular file
    of at most ``MAX_CONFIG_BYTES`` (the planner's limit for parameter files)."""
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - exercised on Python 3.9/3.10 only
        import tomli as tomllib
    data = _read_regular(str(path), _awe.MAX_CONFIG_BYTES, "MAX_CONFIG_BYTES")
    return tomllib.loads(data.decode("utf-8"))


class _NotRegular(OSError):
    """A path that is not a regular file, or one over its size limit (the message says which)."""


def _check_size(size: int, limit: int, limit_name: str) -> None:
    """Refuses a file larger than `limit` bytes."""
    if size > limit:
        raise _NotRegular(f"{size} bytes: above the limit of {limit} bytes ({limit_name})")


def _read_regular(path: str, limit: int, limit_name: str) -> bytes:
    """The bytes of a regular local file of at most `limit` bytes. Opened
    without blocking, so that a FIFO is refused instead of waited on."""
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0))
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise _NotRegular(f"{file_kind(st.st_mode)}, not a regular file")
        _check_size(st.st_size, limit, limit_name)
    except BaseException:
        os.close(fd)
        raise
    with os.fdopen(fd, "rb") as f:
        data = f.read(limit + 1)
    _check_size(len(data), limit, limit_name)
    return data


def _is_url(record: str) -> bool:
    return "://" in record


def _open(record: str) -> Any:
    """A record path or fsspec URL, opened for reading bytes."""
    if _is_url(record):
        import fsspec

        return fsspec.open(record, "rb")
    return open(record, "rb")


def _read_bytes(record: str) -> bytes:
    """The bytes of a record path or fsspec URL."""
    with _open(record) as f:
        return f.read()


def _check_record_file(record: str) -> None:
    """Refuses a record that is not a regular file (an object, for a URL) of
    at most ``MAX_RECORD_BYTES``, from its metadata, before a byte is read:
    hashing a FIFO or a device would wait or read for ever."""
    limit = _awe.MAX_RECORD_BYTES
    if _is_url(record):
        import fsspec
        from fsspec.implementations.local import LocalFileSystem

        fs, path = fsspec.core.url_to_fs(record)
        if isinstance(fs, LocalFileSystem):
            mode = os.stat(path).st_mode
            if not stat.S_ISREG(mode):
                raise _NotRegular(f"{file_kind(mode)}, not a regular file")
        info = fs.info(path)
        if info.get("type") != "file":
            raise _NotRegular(f"{info.get('type', 'unknown')} entry, not a file (an object)")
        size = info.get("size")
        if size is not None:
            _check_size(int(size), limit, "MAX_RECORD_BYTES")
    else:
        st = os.stat(record)
        if not stat.S_ISREG(st.st_mode):
            raise _NotRegular(f"{file_kind(st.st_mode)}, not a regular file")
        _check_size(st.st_size, limit, "MAX_RECORD_BYTES")


def _sha256(record: str) -> str:
    """The SHA-256 of a record's bytes, read in chunks (a record is not held in
    memory for it) and at most ``MAX_RECORD_BYTES`` + 1 of them, whatever
    its metadata said."""
    _check_record_file(record)
    limit = _awe.MAX_RECORD_BYTES
    h = hashlib.sha256()
    read = 0
    with _open(record) as f:
        while read <= limit:
            chunk = f.read(min(1 << 20, limit + 1 - read))
            if not chunk:
                break
            read += len(chunk)
            h.update(chunk)
    _check_size(read, limit, "MAX_RECORD_BYTES")
    return h.hexdigest()


def _expand_records(source: str, value: Any, most: int) -> Tuple[Tuple[str, str], ...]:
    """Records given as a list of paths, globs or URLs: ``(record, sha256)`` each, in order, without repeats;
    at most `most` of them (checked before any is read)."""
    if isinstance(value, str):
        value = [value]
    if not isinstance(value, list) or not value:
        raise SpecError(source, "records", "expected a non-empty list of record paths, globs or URLs")
    out: List[str] = []
    for n, item in enumerate(value):
        key = f"records[{n}]"
        if not isinstance(item, str) or not item:
            raise SpecError(source, key, f"expected a path, glob or URL, not {item!r}")
        if _is_url(item):
            try:
                import fsspec

                fs, path = fsspec.core.url_to_fs(item)
                found = sorted(fs.glob(path)) if glob.has_magic(path) else ([path] if fs.exists(path) else [])
            except (ImportError, ValueError, OSError) as e:
                raise SpecError(source, key, f"{item}: {type(e).__name__}: {e}") from None
            protocol = item.split("://", 1)[0]
            found = [p if "://" in p else f"{protocol}://{p}" for p in found]
        elif glob.has_magic(item):
            found = sorted(glob.glob(item))
        else:
            found = [item] if os.path.lexists(item) else []
        if not found:
            what = "matches no file" if glob.has_magic(item) else "no such file"
            raise SpecError(source, key, f"{item}: {what} (relative paths start at {os.getcwd()})")
        for f in found:
            try:
                _check_record_file(f)
            except _NotRegular as e:
                raise SpecError(source, key, f"{f}: {e}; records are regular files") from None
            except (OSError, ValueError) as e:
                raise SpecError(source, key, f"{f}: cannot be read ({e})") from None
        out.extend([f for f in found if f not in out])
    if len(out) > most:
        raise SpecError(
            source, "records", f"{len(out)} records x the grid's points make more than MAX_TASKS = {MAX_TASKS} tasks"
        )
    hashed = []
    for record in out:
        try:
            hashed.append((record, _sha256(record)))
        except _NotRegular as e:
            raise SpecError(source, "records", f"{record}: {e}; records are regular files") from None
        except (OSError, ValueError) as e:
            raise SpecError(source, "records", f"{record}: cannot be read ({e})") from None
    return tuple(hashed)


def _table(source: str, raw: Mapping[str, Any], name: str, allowed: Sequence[str]) -> Dict[str, Any]:
    table = raw.get(name, {})
    if not isinstance(table, dict):
        raise SpecError(source, name, "expected a table")
    for k in table:
        if k not in allowed:
            raise SpecError(source, f"{name}.{k}", f"unknown key (expected one of {', '.join(allowed)})")
    return dict(table)


def _check_params(source: str, key: str, kwargs: Mapping[str, Any]) -> Params:
    try:
        return Params(**kwargs)
    except (TypeError, ValueError) as e:
        raise SpecError(source, key, str(e)) from None


def _check_options(source: str, key: str, what: str, options: Mapping[str, Any], scenarios: Sequence[Scenario]) -> None:
    """The evaluation options checked by the package itself (as the study or the run would)."""
    try:
        if what == "study":
            _awe._check_study(**options)
        else:
            run_opts = {k: v for k, v in options.items() if k != "alphas"}
            for s in scenarios:
                _awe._check_run(**_subject(s), **run_opts)
                if s.objective.startswith("fixed_trained") and options.get("train_days") is None:
                    raise ValueError(f"scenario `{s.name}` is chosen on a training part: it needs train_days")
    except (TypeError, ValueError) as e:
        raise SpecError(source, key, str(e)) from None


def _subject(s: Scenario) -> Dict[str, Any]:
    """The `awe.run` arguments that name scenario `s`."""
    if s.kind == "baseline":
        return {"baseline": s.objective.replace("_", "-")}
    return {"sensor": s.sensor, "objective": s.objective, "alpha": s.alpha}


def _scenario(source: str, key: str, name: Any) -> Scenario:
    """``SENSOR/OBJECTIVE[@ALPHA]`` (``multiple/ucb@0.75``, ``remote/ee``) or a baseline
    (``omniscient``, ``baseline/fixed-best``), named as ``study.csv`` names it."""
    if not isinstance(name, str) or not name:
        raise SpecError(source, key, f"expected a scenario name such as \"remote/ee\", not {name!r}")
    head, _, tail = name.partition("/")
    try:
        if not tail or head == "baseline":
            kind, sensor, objective, alpha = _awe._check_run(baseline=tail if tail else head)
        else:
            objective, at, a = tail.partition("@")
            try:
                alpha = float(a) if at else None
            except ValueError:
                raise ValueError(f"alpha `{a}` of `{name}` is not a number") from None
            kind, sensor, objective, alpha = _awe._check_run(sensor=head, objective=objective, alpha=alpha)
    except (TypeError, ValueError) as e:
        raise SpecError(source, key, f"{name}: {e}") from None
    return Scenario(name=name, kind=kind, sensor=sensor, objective=objective, alpha=alpha)


def load_spec(spec: Union[str, os.PathLike, Mapping[str, Any], Spec]) -> Spec:
    """Reads and checks a sweep spec.

    Parameters
    ----------
    spec : path, dict or Spec
        A TOML file, its content as a dict, or an already checked spec.

    Returns
    -------
    Spec
        The spec, with globs expanded and records hashed.

    Raises
    ------
    SpecError
        For a missing or unreadable file, bad TOML, an unknown key, a missing
        record, an empty or ill-typed grid, or any value the package refuses.
    """
    if isinstance(spec, Spec):
        return spec
    if isinstance(spec, Mapping):
        source, raw = "<dict>", dict(spec)
    else:
        source = str(spec)
        try:
            raw = _toml_load(Path(spec))
        except FileNotFoundError:
            raise SpecError(source, "", "no such file") from None
        except _NotRegular as e:
            raise SpecError(source, "", f"{e}; a spec is a regular TOML file") from None
        except OSError as e:
            raise SpecError(source, "", f"cannot be read ({e})") from None
        except UnicodeDecodeError as e:
            raise SpecError(source, "", f"not valid TOML (not UTF-8 text: {e})") from None
        except ValueError as e:  # tomllib.TOMLDecodeError is a ValueError
            raise SpecError(source, "", f"not valid TOML ({e})") from None
        except RecursionError:
            raise SpecError(source, "", "not valid TOML here: arrays or tables nested too deeply") from None
    for k in raw:
        if k not in TOP_KEYS:
            raise SpecError(source, k, f"unknown key (expected one of {', '.join(TOP_KEYS)})")
    if "records" not in raw:
        raise SpecError(source, "records", "missing: the records to sweep over (paths, globs or URLs)")
    params = _table(source, raw, "params", PARAM_KEYS)
    evaluation = _table(source, raw, "evaluation", EVALUATION_KEYS)
    run = _table(source, raw, "run", RUN_KEYS)
    grid_raw = _table(source, raw, "grid", PARAM_KEYS + GRID_OPTION_KEYS)
    out = raw.get("out")
    if out is not None and not isinstance(out, str):
        raise SpecError(source, "out", "expected a directory path")

    what = run.get("what", "scenarios" if "scenarios" in run else "study")
    if what not in ("study", "scenarios"):
        raise SpecError(source, "run.what", f"{what!r}: expected \"study\" or \"scenarios\"")
    scenarios: Tuple[Scenario, ...] = ()
    if what == "scenarios":
        names = run.get("scenarios")
        if not isinstance(names, list) or not names:
            raise SpecError(source, "run.scenarios", "expected a non-empty list such as [\"remote/ee\", \"multiple/ucb@0.75\"]")
        scenarios = tuple(_scenario(source, f"run.scenarios[{n}]", s) for n, s in enumerate(names))
    elif "scenarios" in run:
        raise SpecError(source, "run.scenarios", "only with what = \"scenarios\" (what = \"study\" runs every scenario)")
    if what == "scenarios" and "alphas" in evaluation:
        raise SpecError(source, "evaluation.alphas", "only for what = \"study\" (a scenario names its own alpha)")

    grid: List[Tuple[str, Tuple[Any, ...]]] = []
    for k, values in grid_raw.items():
        if k in params or k in evaluation:
            table = "params" if k in params else "evaluation"
            raise SpecError(source, f"grid.{k}", f"also given in [{table}]: fix it there or sweep it here, not both")
        if not isinstance(values, list) or not values:
            raise SpecError(source, f"grid.{k}", f"expected a non-empty list of values, not {values!r}")
        if len(set(map(repr, values))) != len(values):
            raise SpecError(source, f"grid.{k}", f"repeated values in {values!r}")
        grid.append((k, tuple(values)))
    points = math.prod(len(v) for _, v in grid)
    if points > MAX_TASKS:
        sizes = " x ".join(str(len(v)) for _, v in grid)
        raise SpecError(source, "grid", f"{sizes} = {points} grid points: at most MAX_TASKS = {MAX_TASKS}")

    records = _expand_records(source, raw["records"], MAX_TASKS // points)
    fixed_eval = {**EVALUATION_DEFAULTS, **evaluation}
    # Every grid point's parameters and options, as the package checks them.
    _check_params(source, "params", params)
    _check_options(source, "evaluation", what, _options_for(what, fixed_eval), scenarios)
    for point in _points(grid):
        swept = ", ".join(f"{k} = {v!r}" for k, v in point.items())
        p = {**params, **{k: v for k, v in point.items() if k in PARAM_KEYS}}
        key = f"grid ({swept})" if swept else "params"
        _check_params(source, key, p)
        o = {**fixed_eval, **{k: v for k, v in point.items() if k not in PARAM_KEYS}}
        _check_options(source, key, what, _options_for(what, o), scenarios)

    return Spec(
        source=source,
        records=tuple(r for r, _ in records),
        record_sha256=tuple(h for _, h in records),
        params=params,
        grid=tuple(grid),
        evaluation=fixed_eval,
        what=what,
        scenarios=scenarios,
        out=out,
    )


def _points(grid: Sequence[Tuple[str, Sequence[Any]]]) -> List[Dict[str, Any]]:
    """The cartesian product of the grid, first key slowest."""
    keys = [k for k, _ in grid]
    return [dict(zip(keys, values)) for values in itertools.product(*(v for _, v in grid))]


def _options_for(what: str, options: Mapping[str, Any]) -> Dict[str, Any]:
    """The options that apply to `what` (a scenarios run has no alpha sweep)."""
    return {k: options[k] for k in EVALUATION_KEYS if what == "study" or k != "alphas"}


def _version() -> str:
    from . import __version__

    return __version__


def tasks_of(spec: Spec) -> List[Task]:
    """Every task of a checked spec: records outer, grid points inner (first key slowest).

    Parameters
    ----------
    spec : Spec
        The checked spec.

    Returns
    -------
    list of Task
        Keyed by the SHA-256 of (record SHA-256, every parameter, the options,
        what to run, the package version).
    """
    tasks = []
    for record, sha in zip(spec.records, spec.record_sha256):
        for point in _points(spec.grid):
            params = {**spec.params, **{k: v for k, v in point.items() if k in PARAM_KEYS}}
            options = _options_for(
                spec.what, {**spec.evaluation, **{k: v for k, v in point.items() if k not in PARAM_KEYS}}
            )
            identity = {
                "record_sha256": sha,
                "params": Params(**params).to_dict(),
                "options": options,
                "what": spec.what,
                "scenarios": [[s.kind, s.sensor, s.objective, s.alpha] for s in spec.scenarios],
                "version": _version(),
            }
            key = hashlib.sha256(json.dumps(identity, sort_keys=True).encode()).hexdigest()
            path = record if _is_url(record) else os.path.abspath(record)
            tasks.append(Task(key, record, sha, point, params, options, spec.what, spec.scenarios, path))
    return tasks


# ---------------------------------------------------------------- one task


def _crash_hook() -> None:
    """The documented test hook: kill this worker once (see the module docs)."""
    folder = os.environ.get(CRASH_HOOK)
    if not folder:
        return
    try:
        os.rename(os.path.join(folder, "arm"), os.path.join(folder, "fired"))
    except OSError:
        return  # not armed, or another task fired it
    os._exit(70)


def _load_record(task: Task) -> Any:
    """The task's record read by the package (a URL through a local copy)."""
    from . import RecordError, read_record

    if not _is_url(task.path):
        rec = read_record(task.path)
    else:
        data = _read_bytes(task.path)
        with tempfile.TemporaryDirectory(prefix="awe-sweep-") as d:
            local = os.path.join(d, os.path.basename(task.path.split("://", 1)[1]) or "record")
            with open(local, "wb") as f:
                f.write(data)
            try:
                rec = read_record(local)
            except RecordError as e:
                raise RecordError(f"{task.path} (read from a local copy): {e}") from None
    if rec.sha256 != task.record_sha256:
        raise RecordError(f"record {task.record} changed since the sweep was planned (SHA-256 {rec.sha256})")
    return rec


def _row(kind: str, sensor: str, objective: str, alpha: Any, altitude: Any, metrics: Mapping[str, Any], ci: Any) -> Dict[str, Any]:
    lo, hi = (ci[0], ci[1]) if ci else (None, None)
    row = {"kind": kind, "sensor": sensor, "objective": objective, "alpha": alpha, "altitude_m": altitude}
    row.update({k: metrics[k] for k in ("mean_power_kw", "p1_kw", "p2_kw", "p3_kw", "ratio", "travel_km", "moves")})
    row.update(ci_lo=lo, ci_hi=hi)
    return row


def study_rows(report: Mapping[str, Any]) -> List[Dict[str, Any]]:
    """The rows of ``study.csv`` from a study report (:func:`awe.study`'s dict).

    Parameters
    ----------
    report : dict
        The study report.

    Returns
    -------
    list of dict
        One row per scenario, then per baseline, with the columns of ``study.csv``.
    """
    rows = [
        _row("scenario", s["sensor"], s["objective"], s["alpha"], None, s, s["ci95"])
        for s in report["scenarios"]
    ]
    for name in BASELINES:
        b = report["baselines"].get(name)
        if b is not None:
            rows.append(_row("baseline", "", name, None, b.get("altitude_m"), b, b["ci95"]))
    return rows


def run_task(task: Task) -> Dict[str, Any]:
    """Runs one task (on a worker): the study or the scenarios over its record.

    Parameters
    ----------
    task : Task
        The task.

    Returns
    -------
    dict
        ``key``, ``ok``; with ``ok`` the ``rows`` (columns of ``study.csv``)
        and ``report`` (the study report as JSON, or the runs' evaluation);
        without it ``error``: the message of a bad record or parameters that
        do not fit it. Other exceptions propagate (Dask retries them).
    """
    _crash_hook()
    from . import run, study

    started = time.perf_counter()
    try:
        rec = _load_record(task)
        if task.what == "study":
            # One thread of computation per Dask thread, so that a worker
            # of N threads uses N cores, not 3N.
            report = study(rec, params=task.params, threads=1, **task.options)
            rows = study_rows(report)
        else:
            runs, rows = [], []
            for s in task.scenarios:
                out = run(rec, **_subject(s), params=task.params, **task.options)
                runs.append({"name": s.name, "label": out["label"], "evaluation": out["evaluation"]})
                rows.append(_row(s.kind, s.sensor, s.objective, s.alpha, out["altitude_m"], out["metrics"], out["ci95"]))
            report = {"runs": runs}
    except (ValueError, OSError) as e:  # awe.RecordError is a ValueError
        return {"key": task.key, "ok": False, "error": f"{type(e).__name__}: {e}"}
    return {
        "key": task.key,
        "ok": True,
        "rows": rows,
        "report": json.dumps(report),
        "seconds": time.perf_counter() - started,
    }


# ---------------------------------------------------------------- results


def _schema(spec: Spec) -> Any:
    """The summary's columns: identity, swept keys (typed by their values), results."""
    import pyarrow as pa

    fields = [pa.field("task", pa.string()), pa.field("record", pa.string()), pa.field("record_sha256", pa.string())]
    for k, values in spec.grid:
        fields.append(pa.field(k, pa.array(list(values)).type))
    fields += [pa.field(c, pa.string()) for c in ("kind", "sensor", "objective")]
    fields += [pa.field(c, pa.float64()) for c in RESULT_COLUMNS[3:11]]
    fields += [pa.field("moves", pa.int64()), pa.field("ci_lo", pa.float64()), pa.field("ci_hi", pa.float64())]
    return pa.schema(fields)


def _rows_of(task: Task, results: Sequence[Mapping[str, Any]]) -> List[Dict[str, Any]]:
    head = {"task": task.id, "record": task.record, "record_sha256": task.record_sha256, **task.point}
    return [{**head, **{c: r[c] for c in RESULT_COLUMNS}} for r in results]


def _task_file(out: Path, task: Task) -> Path:
    return out / "tasks" / f"{task.key}.parquet"


class SweepInterrupted(KeyboardInterrupt):
    """Ctrl-C (SIGINT) during a sweep: the finished tasks' files are kept, so
    a rerun resumes; says how many of the tasks were done.

    Attributes
    ----------
    done, total : int
        Tasks with a result file (this run's and earlier ones'), and all the spec's tasks.
    """

    def __init__(self, done: int, total: int) -> None:
        self.done, self.total = done, total
        super().__init__(f"interrupted: {done} of {total} tasks done; run again to resume")

    def __str__(self) -> str:
        return self.args[0]


class OutputError(OSError):
    """An output file or directory of the sweep could not be written (disk
    full, no permission, a path under a file): names the path and the
    system's reason. The files already written are kept, so a rerun resumes."""

    def __init__(self, path: Union[str, os.PathLike], error: OSError) -> None:
        self.path = str(path)
        self.reason = error.strerror or str(error)
        super().__init__(error.errno, self.reason, self.path)

    def __str__(self) -> str:
        return f"cannot write {self.path}: {self.reason}"


def _make_dir(path: Path) -> None:
    """`path` and its parents, or an :class:`OutputError`."""
    try:
        path.mkdir(parents=True, exist_ok=True)
    except OSError as e:
        raise OutputError(path, e) from None


def _write_atomic(path: Path, write: Any) -> None:
    """Writes through `write(tmp_path)` to a new temporary name beside `path`,
    then renames. The file is created as any other (the umask sets its mode),
    and any failure to write becomes an :class:`OutputError`."""
    _make_dir(path.parent)
    while True:
        tmp = str(path.parent / f".{path.name}.{secrets.token_hex(6)}.tmp")
        try:
            os.close(os.open(tmp, os.O_WRONLY | os.O_CREAT | os.O_EXCL, 0o666))
            break
        except FileExistsError:
            continue
        except OSError as e:
            raise OutputError(path, e) from None
    try:
        write(tmp)
        os.replace(tmp, path)
    except BaseException as e:
        if os.path.exists(tmp):
            os.unlink(tmp)
        if isinstance(e, OSError):
            raise OutputError(path, e) from None
        raise


def _save_task(out: Path, spec: Spec, task: Task, result: Mapping[str, Any]) -> None:
    """One finished task's Parquet file, its identity and report in the file's metadata."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    meta = {
        "awe.key": task.key,
        "awe.version": _version(),
        "awe.params": json.dumps(Params(**task.params).to_dict()),
        "awe.options": json.dumps(task.options),
        "awe.what": task.what,
        "awe.report": result["report"],
    }
    table = pa.Table.from_pylist(_rows_of(task, result["rows"]), schema=_schema(spec)).replace_schema_metadata(meta)
    _write_atomic(_task_file(out, task), lambda tmp: pq.write_table(table, tmp))


def _summary(out: Path, spec: Spec, tasks: Sequence[Task], failed: set) -> Any:
    """The summary table from the finished tasks' files, in task order."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    schema = _schema(spec)
    rows: List[Dict[str, Any]] = []
    for task in tasks:
        path = _task_file(out, task)
        if task.id in failed or not path.exists():
            continue
        # The results of the file; the identity and swept keys of this spec's task.
        results = pq.read_table(path).select(list(RESULT_COLUMNS)).to_pylist()
        rows.extend(_rows_of(task, results))
    return pa.Table.from_pylist(rows, schema=schema)


def _csv_cell(v: Any) -> str:
    if v is None:
        return ""
    if isinstance(v, float):
        return repr(v)  # shortest text that parses back to the same float
    return str(v)


def _write_summary(out: Path, table: Any) -> None:
    import csv
    import io

    import pyarrow.parquet as pq

    _write_atomic(out / "summary.parquet", lambda tmp: pq.write_table(table, tmp))
    buf = io.StringIO()
    w = csv.writer(buf, lineterminator="\n")
    w.writerow(table.column_names)
    for row in table.to_pylist():
        w.writerow([_csv_cell(row[c]) for c in table.column_names])
    _write_atomic(out / "summary.csv", lambda tmp: Path(tmp).write_text(buf.getvalue()))


def _gain_pair(table: Any) -> Optional[Tuple[str, Optional[float]]]:
    """The (objective, alpha) that remote and multiple share, expected energy
    first; None when no objective has both."""
    rows = [r for r in table.to_pylist() if r["kind"] == "scenario"]
    runs = {(r["sensor"], r["objective"], r["alpha"]) for r in rows}
    shared = sorted({(o, a) for s, o, a in runs if s == "remote" and ("multiple", o, a) in runs},
                    key=lambda oa: (oa[0] != "expected_energy", oa[0], oa[1] or 0.0))
    return shared[0] if shared else None


def write_figure(out: Path, spec: Spec, table: Any) -> Optional[Path]:
    """The remote-vs-multiple gain (%) over the first two swept keys, averaged
    over records and the other keys: a map for two keys, a curve for one, a bar
    for none. None (no figure) without matplotlib or without a remote and a
    multiple run of the same objective.

    Parameters
    ----------
    out : Path
        The output directory (the figure is ``remote_vs_multiple.svg``).
    spec : Spec
        The spec (its swept keys).
    table : pyarrow.Table
        The summary.

    Returns
    -------
    Path or None
        The figure written.
    """
    pair = _gain_pair(table)
    if pair is None:
        return None
    objective, alpha = pair
    try:
        import matplotlib

        matplotlib.use("Agg")
        import matplotlib.pyplot as plt
    except ImportError:
        return None
    keys = list(spec.swept[:2])
    power: Dict[Tuple[str, str], Dict[str, float]] = {}
    for r in table.to_pylist():
        if r["kind"] == "scenario" and r["objective"] == objective and r["alpha"] == alpha:
            power.setdefault((r["task"], r["record"]), {})[r["sensor"]] = r["mean_power_kw"]
    point_of = {(r["task"], r["record"]): tuple(r[k] for k in keys) for r in table.to_pylist()}
    gains: Dict[Tuple[Any, ...], List[float]] = {}
    for t, p in power.items():
        if "remote" in p and "multiple" in p and p["multiple"] != 0:
            gains.setdefault(point_of[t], []).append(100.0 * (p["remote"] / p["multiple"] - 1.0))
    if not gains:
        return None
    mean = {k: sum(v) / len(v) for k, v in gains.items()}
    label = objective.replace("_", " ") + (f" (alpha {alpha:g})" if alpha is not None else "")
    fig, ax = plt.subplots(figsize=(6.4, 4.4))
    if len(keys) == 2:
        xs = [v for v in dict(spec.grid)[keys[0]]]
        ys = [v for v in dict(spec.grid)[keys[1]]]
        z = [[mean.get((x, y), math.nan) for x in xs] for y in ys]
        im = ax.imshow(z, origin="lower", aspect="auto", cmap="viridis")
        ax.set_xticks(range(len(xs)), [str(x) for x in xs])
        ax.set_yticks(range(len(ys)), [str(y) for y in ys])
        for j, row in enumerate(z):
            for i, v in enumerate(row):
                if math.isfinite(v):
                    ax.text(i, j, f"{v:.2f}", ha="center", va="center", color=_text_on(im.cmap(im.norm(v))), fontsize=9)
        ax.set_xlabel(_key_label(keys[0]))
        ax.set_ylabel(_key_label(keys[1]))
        fig.colorbar(im, ax=ax, label="gain of remote over multiple (%)")
    elif len(keys) == 1:
        xs = [v for v in dict(spec.grid)[keys[0]]]
        ax.plot([str(x) for x in xs], [mean.get((x,), math.nan) for x in xs], "o-")
        ax.set_xlabel(_key_label(keys[0]))
        ax.set_ylabel("gain of remote over multiple (%)")
    else:
        ax.bar(["remote vs multiple"], [mean[()]])
        ax.set_ylabel("gain (%)")
    ax.set_title(f"Mean net power, remote vs multiple, {label}\n(mean over records and other swept keys)", fontsize=9)
    fig.tight_layout()
    path = out / "remote_vs_multiple.svg"
    _write_atomic(path, lambda tmp: fig.savefig(tmp, format="svg"))
    plt.close(fig)
    return path


#: Units of the keys a sweep may vary, for the figure's and the page's labels.
_UNITS = {
    "h_min": "m", "h_max": "m", "h_start": "m", "r_max": "km/min", "tau_s": "s", "horizon": "intervals",
    "v_r": "m/s", "v_cap": "m/s", "k1": "kW s^3/m^3", "k2": "kW s^2/m^2", "k3": "kW s^2/(m^2 km)",
    "train_days": "days", "bootstrap": "resamples",
}


def _key_label(key: str) -> str:
    """A swept key with its unit, e.g. ``r_max (km/min)``."""
    return f"{key} ({_UNITS[key]})" if key in _UNITS else key


def _text_on(rgba: Sequence[float]) -> str:
    """Black or white text, whichever contrasts more with the colour ``rgba``
    (WCAG 2 relative luminance; the two are equal at about 0.179)."""
    lin = [c / 12.92 if c <= 0.04045 else ((c + 0.055) / 1.055) ** 2.4 for c in rgba[:3]]
    return "k" if 0.2126 * lin[0] + 0.7152 * lin[1] + 0.0722 * lin[2] > 0.179 else "w"


def write_page(out: Path, spec: Spec, table: Any, figure: Optional[Path], failures: Sequence[Failure]) -> Path:
    """``summary.html``: the sweep on one self-contained page (nothing fetched;
    the figure inline as SVG): the spec, the figure, the summary table and the
    failures.

    Parameters
    ----------
    out : Path
        The output directory.
    spec : Spec
        The spec.
    table : pyarrow.Table
        The summary.
    figure : Path or None
        The figure written by :func:`write_figure`.
    failures : sequence of Failure
        The tasks that failed.

    Returns
    -------
    Path
        The page written.
    """
    from html import escape

    def cell(v: Any) -> str:
        if v is None:
            return "n/a"
        if isinstance(v, float):
            return f"{v:.4g}" if abs(v) < 1e-3 and v != 0 else f"{v:.3f}".rstrip("0").rstrip(".")
        return escape(str(v))

    cols = table.column_names
    rows = "\n".join(
        "<tr>" + "".join(f"<td>{cell(r[c])}</td>" for c in cols) + "</tr>" for r in table.to_pylist()
    )
    svg = ""
    if figure is not None and figure.exists():
        text = figure.read_text()
        svg = f"<figure>{text[text.find('<svg'):]}</figure>"
    grid = "\n".join(f"{_key_label(k)} = {list(v)}" for k, v in spec.grid) or "(no swept keys)"
    failed = "".join(f"<li>{escape(f.task)}: {escape(str(f.error))}</li>" for f in failures)
    head = "".join(f"<th>{escape(_key_label(c))}</th>" for c in cols)
    page = f"""<!DOCTYPE html>
<html lang="en"><head><meta charset="utf-8"><meta name="viewport" content="width=device-width, initial-scale=1">
<title>awe sweep: {escape(str(out))}</title>
<style>body{{font-family:system-ui,sans-serif;max-width:1160px;margin:0 auto;padding:0 14px 40px}}
.wrap{{overflow-x:auto}}table{{border-collapse:collapse;font-size:.85em}}th,td{{padding:3px 6px;border-bottom:1px solid #e3e3e3;white-space:nowrap}}
th{{background:#f4f4f4;text-align:left}}figure svg{{max-width:100%;height:auto}}figure{{break-inside:avoid}}
pre{{background:#f6f6f6;padding:8px;overflow-x:auto}}@media print{{.wrap{{overflow:visible}}}}</style></head>
<body><h1>Sweep summary</h1><p>awe {escape(_version())}; {len(set(table.column("task").to_pylist()))} tasks in the summary,
{len(failures)} failed.</p>
<h2>Spec</h2><p>{escape(str(spec.source))}</p><pre>{escape(grid)}</pre>
<h2>Remote versus multiple</h2>{svg or "<p>No figure (no remote and multiple run of one objective).</p>"}
<h2>Summary</h2><div class="wrap"><table><tr>{head}</tr>
{rows}
</table></div>
{f"<h2>Failures</h2><ul>{failed}</ul>" if failed else ""}
</body></html>
"""
    path = out / "summary.html"
    _write_atomic(path, lambda tmp: Path(tmp).write_text(page))
    return path


# ---------------------------------------------------------------- the driver


def _cores() -> int:
    """The cores this process may run on."""
    if hasattr(os, "sched_getaffinity"):
        return len(os.sched_getaffinity(0))
    return os.cpu_count() or 1


def _dashboard(client: Any) -> Optional[str]:
    try:
        return client.dashboard_link
    except Exception:  # no dashboard on this scheduler
        return None


def sweep(
    spec: Union[str, os.PathLike, Mapping[str, Any], Spec],
    out: Union[str, os.PathLike, None] = None,
    client: Any = None,
    *,
    workers: Optional[int] = None,
    scheduler: Optional[str] = None,
    retries: int = 2,
    progress: Optional[bool] = None,
    quiet: bool = False,
) -> SweepResult:
    """Runs a sweep on Dask.

    Parameters
    ----------
    spec : path, dict or Spec
        The sweep spec (TOML file, its content, or a checked :class:`Spec`).
    out : path, optional
        Output directory (default: the spec's ``out``).
    client : distributed.Client, optional
        An existing client; otherwise `scheduler` or a new ``LocalCluster``.
    workers : int, optional
        Worker processes of the new ``LocalCluster`` (default: one per core).
    scheduler : str, optional
        Address of an existing scheduler (``tcp://host:8786``).
    retries : int
        Retries of a task whose run raised an unexpected error (a worker
        that dies is handled by the scheduler, which reschedules its tasks).
    progress : bool, optional
        A progress bar on stderr (default: when stderr is a terminal).
    quiet : bool
        No status lines on stderr (dashboard address, counts).
    Returns
    -------
    SweepResult
        The summary, the tasks run and skipped, and the failures.

    Raises
    ------
    SpecError
        For a bad spec, before any task starts.
    """
    spec = load_spec(spec)
    out_dir = out if out is not None else spec.out
    if out_dir is None:
        raise SpecError(spec.source, "out", "no output directory: give `out` in the spec or to sweep()")
    if isinstance(retries, bool) or not isinstance(retries, int) or retries < 0:
        raise ValueError(f"retries = {retries!r}: expected a count >= 0")
    if workers is not None and (isinstance(workers, bool) or not isinstance(workers, int) or workers < 1):
        raise ValueError(f"workers = {workers!r}: expected a count >= 1")
    out_path = Path(out_dir)
    tasks = tasks_of(spec)
    say = (lambda msg: None) if quiet else (lambda msg: print(msg, file=sys.stderr, flush=True))

    _make_dir(out_path)
    started = time.perf_counter()
    unique: Dict[str, Task] = {}
    for t in tasks:
        unique.setdefault(t.key, t)
    todo = [t for t in unique.values() if not _task_file(out_path, t).exists()]
    skipped = [t.id for t in unique.values() if _task_file(out_path, t).exists()]
    ran: List[str] = []
    seconds: Dict[str, float] = {}
    failures: List[Failure] = []
    dashboard = None
    if todo:
        from distributed import Client, LocalCluster, as_completed

        cluster = None
        # The local cluster's workers keep their scratch files in a folder of
        # this sweep's own, removed with the cluster (Dask's default is a
        # `dask-scratch-space` left in the system temp folder).
        scratch = None
        if client is None:
            if scheduler is not None:
                client = Client(scheduler)
            else:
                import dask

                scratch = tempfile.TemporaryDirectory(
                    prefix="awe-sweep-dask-", dir=dask.config.get("temporary-directory", None)
                )
                # The scheduler takes its folder from the configuration, the
                # workers from `local_directory`.
                with dask.config.set({"temporary-directory": scratch.name}):
                    cluster = LocalCluster(
                        n_workers=workers or _cores(), threads_per_worker=1, processes=True, dashboard_address=":0",
                        local_directory=scratch.name,
                    )
                client = Client(cluster)
            made = True
        else:
            made = False
        try:
            dashboard = _dashboard(client)
            if dashboard:
                try:
                    import bokeh  # noqa: F401

                    say(f"dashboard: {dashboard}")
                except ImportError:
                    say(f"dashboard: {dashboard} (needs bokeh: pip install bokeh)")
            say(f"{len(tasks)} tasks: {len(todo)} to run, {len(skipped)} already done, in {out_path}")
            futures = {
                client.submit(run_task, t, key=f"awe-sweep-{t.key}", retries=retries, pure=False): t for t in todo
            }
            bar = _bar(len(todo), progress)
            try:
                for fut in as_completed(futures):
                    task = futures[fut]
                    try:
                        result = fut.result()
                    except Exception as e:  # a task that kept raising, or kept killing its workers
                        result = {"key": task.key, "ok": False, "error": f"{type(e).__name__}: {e}"}
                    if result["ok"]:
                        _save_task(out_path, spec, task, result)
                        ran.append(task.id)
                        seconds[task.id] = result["seconds"]
                    else:
                        failures.append(Failure(task.id, task.record, dict(task.point), result["error"]))
                    fut.release()
                    if bar is not None:
                        bar.update(1)
            except KeyboardInterrupt:
                # The files written so far stay: a rerun skips them.
                raise SweepInterrupted(len(skipped) + len(ran), len(unique)) from None
            finally:
                if bar is not None:
                    bar.close()
        finally:
            if made:
                client.close()
                if cluster is not None:
                    cluster.close()
            if scratch is not None:
                scratch.cleanup()

    failed = {f.task for f in failures}
    order = {t.id: n for n, t in enumerate(tasks)}
    failures.sort(key=lambda f: order[f.task])
    ran.sort(key=order.__getitem__)
    table = _summary(out_path, spec, tasks, failed)
    _write_summary(out_path, table)
    figure = write_figure(out_path, spec, table)
    write_page(out_path, spec, table, figure, failures)
    failures_path = out_path / "failures.json"
    if failures:
        text = json.dumps([f.__dict__ for f in failures], indent=2, default=str)
        _write_atomic(failures_path, lambda tmp: Path(tmp).write_text(text + "\n"))
    elif failures_path.exists():
        try:
            failures_path.unlink()
        except OSError as e:
            raise OutputError(failures_path, e) from None
    manifest = {
        "spec": spec.source,
        "version": _version(),
        "tasks": [t.id for t in tasks],
        "ran": ran,
        "skipped": skipped,
        "failed": [f.task for f in failures],
        "figure": figure.name if figure else None,
        "wall_time_s": time.perf_counter() - started,
        # Each task's own computing time on its worker (record read and study).
        "task_seconds": {k: seconds[k] for k in ran},
    }
    _write_atomic(out_path / "sweep.json", lambda tmp: Path(tmp).write_text(json.dumps(manifest, indent=2) + "\n"))
    say(f"done: {len(ran)} ran, {len(skipped)} already done, {len(failures)} failed; summary in {out_path / 'summary.csv'}")
    return SweepResult(out_path, table, list(tasks), ran, skipped, failures, dashboard)


def _bar(total: int, progress: Optional[bool]) -> Any:
    """A tqdm progress bar on stderr (None when off)."""
    if progress is False:
        return None
    from tqdm import tqdm

    return tqdm(total=total, unit="task", file=sys.stderr, disable=None if progress is None else False)


# ---------------------------------------------------------------- awe-sweep


def main(argv: Optional[Sequence[str]] = None) -> int:
    """The ``awe-sweep`` command: exit 0 when every task succeeded, 1 when
    some failed (listed on stderr) or an output could not be written, 2 for
    a bad spec or usage, 130 when interrupted (Ctrl-C; a rerun resumes)."""
    import argparse

    ap = argparse.ArgumentParser(
        prog="awe-sweep",
        description="Run a sweep of awe studies (records x parameter grid) on Dask; results in OUT.",
    )
    ap.add_argument("--version", action="version", version=f"awe-sweep {_version()}")
    ap.add_argument("spec", help="sweep spec (TOML)")
    ap.add_argument("--out", required=True, metavar="DIR", help="output directory (a rerun resumes it)")
    ap.add_argument("--workers", type=int, default=None, metavar="N",
                    help="worker processes of the local cluster [one per core]")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="run on an existing Dask scheduler (tcp://host:8786) instead")
    ap.add_argument("--retries", type=int, default=2, metavar="N",
                    help="retries of a task that raised an unexpected error [2]")
    ap.add_argument("--no-progress", action="store_true", help="no progress bar")
    a = ap.parse_args(argv)
    if a.workers is not None and a.scheduler is not None:
        ap.error("--workers applies to the local cluster; not with --scheduler")
    if a.workers is not None and a.workers < 1:
        ap.error(f"--workers {a.workers}: expected a count >= 1")
    if a.retries < 0:
        ap.error(f"--retries {a.retries}: expected a count >= 0")
    try:
        result = sweep(a.spec, a.out, workers=a.workers, scheduler=a.scheduler, retries=a.retries,
                       progress=False if a.no_progress else None)
    except SpecError as e:
        print(f"error: {e}", file=sys.stderr)
        return 2
    except OutputError as e:
        print(f"error: {e} (the files already written are kept: run again to resume)", file=sys.stderr)
        return 1
    except SweepInterrupted as e:
        print(e, file=sys.stderr)
        return 130
    if result.failures:
        print(f"error: {len(result.failures)} of {len(result.tasks)} tasks failed:", file=sys.stderr)
        for f in result.failures:
            print(f"  {f}", file=sys.stderr)
        return 1
    return 0


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())

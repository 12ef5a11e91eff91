"""The sweep spec: its keys, reading and checking it (:func:`load_spec`), the
records it names (paths relative to the spec file's folder, globs, fsspec
URLs; each hashed, none read twice) and the bounded reads of spec and record
files. Everything is checked here, before any task starts."""

from __future__ import annotations

import glob
import hashlib
import itertools
import math
import os
import sys
from dataclasses import dataclass
from pathlib import Path
from typing import Any, Dict, List, Mapping, Optional, Sequence, Tuple, Union

from .. import _awe
from .._awe import Params
from ..files import NotRegularFile as _NotRegular
from ..files import check_regular, check_size, read_regular

__all__ = ["SpecError", "Scenario", "Spec", "load_spec", "MAX_TASKS"]

#: Keys of a spec's top level and of its tables.
TOP_KEYS = ("records", "out", "params", "grid", "evaluation", "run")
#: The study options of :func:`awe.study` (``alphas`` only for the full study).
EVALUATION_KEYS = ("alphas", "planner", "train_days", "sigma", "forecast", "bootstrap", "export_limit", "cap_blind")
RUN_KEYS = ("what", "scenarios")
#: The parameters of :class:`awe.Params`, in the order of a parameter file,
#: then ``power_table`` (a table file, relative to the spec's folder).
PARAM_KEYS = tuple(Params().to_dict().keys()) + ("power_table",)
#: Evaluation options that may be swept as well as parameters.
GRID_OPTION_KEYS = ("planner", "train_days", "sigma", "forecast", "bootstrap", "export_limit", "cap_blind")
#: The export limit's options (METHOD.md 14): ``export_limit`` a cap in kW
#: or a series file (relative to the spec's folder); ``cap_blind`` for
#: scenarios only (a study runs the scenarios both ways).
CAP_KEYS = ("export_limit", "cap_blind")
EVALUATION_DEFAULTS: Dict[str, Any] = {
    "alphas": "0.50:0.99:0.01",
    "planner": "dp",
    "train_days": None,
    "sigma": None,
    "forecast": "persistence",
    "bootstrap": 2000,
    "export_limit": None,
    "cap_blind": False,
}
#: The result columns of every row, after the task's identity and swept keys
#: (those of ``study.csv``).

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
        Record paths (globs expanded; a relative path of a spec file joined to
        the file's folder) or fsspec URLs.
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


def _toml_load(path: Path) -> Dict[str, Any]:
    """The TOML file as a dict (tomllib on 3.11+, tomli before): a regular file
    of at most ``MAX_CONFIG_BYTES`` (the planner's limit for parameter files)."""
    if sys.version_info >= (3, 11):
        import tomllib
    else:  # pragma: no cover - exercised on Python 3.9/3.10 only
        import tomli as tomllib
    data = read_regular(str(path), _awe.MAX_CONFIG_BYTES, "MAX_CONFIG_BYTES")
    return tomllib.loads(data.decode("utf-8"))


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
            check_regular(path, limit, "MAX_RECORD_BYTES")
        info = fs.info(path)
        if info.get("type") != "file":
            raise _NotRegular(f"{info.get('type', 'unknown')} entry, not a file (an object)")
        size = info.get("size")
        if size is not None:
            check_size(int(size), limit, "MAX_RECORD_BYTES")
    else:
        check_regular(record, limit, "MAX_RECORD_BYTES")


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
    check_size(read, limit, "MAX_RECORD_BYTES")
    return h.hexdigest()


def _expand_records(source: str, value: Any, most: int, base: Optional[str]) -> Tuple[Tuple[str, str], ...]:
    """Records given as a list of paths, globs or URLs: ``(record, sha256)`` each, in order, without repeats;
    at most `most` of them (checked before any is read). A relative path
    starts at `base` (the spec file's folder), or at the working directory
    for a spec given as a dict."""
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
        else:
            item = _located(item, base)
            if glob.has_magic(item):
                found = sorted(glob.glob(item))
            else:
                found = [item] if os.path.lexists(item) else []
        if not found:
            what = "matches no file" if glob.has_magic(item) else "no such file"
            start = f"the spec's folder {os.path.abspath(base)}" if base else os.getcwd()
            raise SpecError(source, key, f"{item}: {what} (relative paths start at {start})")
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


def _located(path: str, base: Optional[str]) -> str:
    """`path` of a spec file in folder `base`: as given when absolute (or
    without a base, or empty: a ``power_table`` of ``""`` is no table, the
    paper's model), else joined to the folder, as configuration files do."""
    if not base or not path or os.path.isabs(path):
        return path
    return os.path.join(base, path)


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
        evaluation = {k: v for k, v in options.items() if k not in ("alphas", "planner") + CAP_KEYS}
        planner = options.get("planner", "dp")
        _awe._check_export_limit(options.get("export_limit"), bool(options.get("cap_blind", False)))
        if what == "study":
            _awe._check_study(options.get("alphas", EVALUATION_DEFAULTS["alphas"]), planner, evaluation)
        else:
            for s in scenarios:
                _awe._check_run(_subject(s), planner, evaluation)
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
            kind, sensor, objective, alpha = _awe._check_run({"baseline": tail if tail else head})
        else:
            objective, at, a = tail.partition("@")
            try:
                alpha = float(a) if at else None
            except ValueError:
                raise ValueError(f"alpha `{a}` of `{name}` is not a number") from None
            kind, sensor, objective, alpha = _awe._check_run({"sensor": head, "objective": objective, "alpha": alpha})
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
    base: Optional[str] = None
    if isinstance(spec, Mapping):
        source, raw = "<dict>", dict(spec)
    else:
        source = str(spec)
        folder = os.path.dirname(source)
        base = folder if folder not in ("", ".") else None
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
    if out is not None:
        out = _located(out, base)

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
    if what == "study" and ("cap_blind" in evaluation or "cap_blind" in grid_raw):
        key = "evaluation.cap_blind" if "cap_blind" in evaluation else "grid.cap_blind"
        raise SpecError(source, key, "cap_blind is for scenarios: a study runs its scenarios cap-aware and cap-blind")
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

    # Power tables, like records, are relative to the spec's folder.
    if isinstance(params.get("power_table"), str):
        params["power_table"] = _located(params["power_table"], base)
    if isinstance(evaluation.get("export_limit"), str):
        evaluation["export_limit"] = _located(evaluation["export_limit"], base)
    files = ("power_table", "export_limit")
    grid = [(k, tuple(_located(v, base) if isinstance(v, str) else v for v in vs) if k in files else vs)
            for k, vs in grid]
    records = _expand_records(source, raw["records"], MAX_TASKS // points, base)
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
    skip = ("cap_blind",) if what == "study" else ("alphas",)
    return {k: options[k] for k in EVALUATION_KEYS if k not in skip}

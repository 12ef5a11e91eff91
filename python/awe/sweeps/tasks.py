"""The tasks of a sweep: one per record and grid point, keyed by the content
that determines its result (:func:`tasks_of`), and what a worker does with
one (:func:`run_task`): read the record, run the study or the scenarios, and
return the rows of ``study.csv`` with the claims' verdicts."""

from __future__ import annotations

import hashlib
import json
import os
import tempfile
import time
from dataclasses import dataclass
from typing import Any, Dict, List, Mapping, Optional, Tuple

from .._awe import Params
from .spec import PARAM_KEYS, Scenario, Spec, _is_url, _options_for, _points, _read_bytes, _subject

__all__ = ["Task", "Failure", "tasks_of", "run_task", "study_rows", "finding_verdicts", "FINDING_COLUMNS", "CRASH_HOOK"]

#: The result columns of every row, after the task's identity and swept keys
#: (those of ``study.csv``).
RESULT_COLUMNS = (
    "kind", "sensor", "objective", "alpha", "altitude_m", "mean_power_kw", "p1_kw", "p2_kw", "p3_kw", "ratio",
    "travel_km", "moves", "ci_lo", "ci_hi",
)
#: Baselines of a study in the order of ``study.csv``.
BASELINES = ("omniscient", "fixed_best", "fixed_worst", "fixed_trained_best", "fixed_trained_worst")
CRASH_HOOK = "AWE_SWEEP_CRASH_ONCE"

#: The study's claims (METHOD.md section 8) as summary columns: the start of
#: each claim's text, and its column of verdicts (holds, fails, inconclusive, n/a).
FINDINGS = (
    ("remote beats multiple", "finding_remote_vs_multiple"),
    ("remote beats single", "finding_remote_vs_single"),
    ("single and multiple perform about on par", "finding_on_par_with_fixed"),
    ("probability of improvement holds a fixed altitude", "finding_pi_holds_altitude"),
    ("UCB with multiple sensors loses power", "finding_ucb_loses_power"),
    ("the best UCB alpha", "finding_best_ucb_alpha"),
)
#: The verdict columns of a study sweep's summary, in the study's order.
FINDING_COLUMNS = tuple(c for _, c in FINDINGS)


def finding_verdicts(report: Mapping[str, Any]) -> Dict[str, Optional[str]]:
    """Each claim's verdict from a study report, by its summary column.

    Parameters
    ----------
    report : dict
        A study report whose ``findings`` are read (:func:`awe.study`'s
        dict, or ``study.json`` loaded).

    Returns
    -------
    dict
        ``finding_...`` column -> verdict (None for a claim the report lacks).

    Raises
    ------
    ValueError
        For a claim this table does not know (a study newer than the sweep).
    """
    out: Dict[str, Optional[str]] = {c: None for c in FINDING_COLUMNS}
    for f in report.get("findings", []):
        column = next((c for start, c in FINDINGS if f["claim"].startswith(start)), None)
        if column is None:
            raise ValueError(f"finding {f['claim']!r}: no summary column for this claim (awe.sweeps.tasks.FINDINGS)")
        out[column] = f["verdict"]
    return out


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
    power_sha256 : str
        SHA-256 of the power table (``power_table``, its absolute path in
        `params`) when the spec was checked; ``""`` for the paper's model.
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
    power_sha256: str = ""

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


def _version() -> str:
    from .._version import __version__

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
        Keyed by the SHA-256 of (record SHA-256, every parameter, the power
        table's SHA-256 in place of its path, the options, what to run, the
        package version).
    """
    tasks = []
    for record, sha in zip(spec.records, spec.record_sha256):
        for point in _points(spec.grid):
            params = {**spec.params, **{k: v for k, v in point.items() if k in PARAM_KEYS}}
            if isinstance(params.get("power_table"), str) and params["power_table"]:
                # Workers may run elsewhere: the table's absolute path ("" is no table).
                params["power_table"] = os.path.abspath(params["power_table"])
            options = _options_for(
                spec.what, {**spec.evaluation, **{k: v for k, v in point.items() if k not in PARAM_KEYS}}
            )
            checked = Params(**params)
            identity: Dict[str, Any] = {
                "record_sha256": sha,
                "params": checked.to_dict(),
                "options": options,
                "what": spec.what,
                "scenarios": [[s.kind, s.sensor, s.objective, s.alpha] for s in spec.scenarios],
                "version": _version(),
            }
            power = checked.power()
            if power["model"] != "paper":
                # The table's content names the task, not its path (as for
                # records): a copy elsewhere is the same task, an edit another.
                del identity["params"]["power_table"]
                identity["power_table_sha256"] = power["sha256"]
            key = hashlib.sha256(json.dumps(identity, sort_keys=True).encode()).hexdigest()
            path = record if _is_url(record) else os.path.abspath(record)
            tasks.append(
                Task(key, record, sha, point, params, options, spec.what, spec.scenarios, path, power.get("sha256", ""))
            )
    return tasks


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
    from .._awe import RecordError
    from ..records import read_record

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
    from ..evaluation import run, study

    started = time.perf_counter()
    try:
        rec = _load_record(task)
        params = Params(**task.params)
        if params.power().get("sha256", "") != task.power_sha256:
            raise ValueError(
                f"power table {task.params['power_table']} changed since the sweep was planned "
                f"(SHA-256 {params.power()['sha256']})"
            )
        if task.what == "study":
            # One thread of computation per Dask thread, so that a worker
            # of N threads uses N cores, not 3N.
            report: Any = study(rec, params=params, threads=1, **task.options)
            rows = study_rows(report)
            # The claims' verdicts, the same on each of the task's rows.
            verdicts = finding_verdicts(report)
            rows = [{**r, **verdicts} for r in rows]
        else:
            runs, rows = [], []
            for s in task.scenarios:
                out = run(rec, **_subject(s), params=params, **task.options)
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

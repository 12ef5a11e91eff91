"""The sweep's driver (:func:`sweep`): plans the tasks, skips those already
done, runs the others on Dask (its own ``LocalCluster``, a scheduler or a
given client), saves each result as it arrives, and writes the outputs."""

from __future__ import annotations

import json
import os
import signal
import sys
import tempfile
import threading
import time
from contextlib import contextmanager
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Dict, Iterator, List, Mapping, Optional, Union

from .outputs import OutputError, _make_dir, _save_task, _summary, _task_file, _write_atomic, _write_summary, write_figure, write_page
from .spec import Spec, SpecError, load_spec
from .tasks import Failure, Task, _version, run_task, tasks_of

__all__ = ["SweepResult", "SweepInterrupted", "sweep"]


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
    progress: Optional[bool] = False,
    quiet: bool = True,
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
    progress : bool or None
        Progress on stderr: False (the default from Python) none, True a
        progress bar, None a bar on a terminal and otherwise one line per
        finished task (as ``awe-sweep`` does).
    quiet : bool
        No status lines on stderr (dashboard address, counts); True by
        default from Python, so that a sweep prints nothing unless asked.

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
    # The count before anything slow (the cluster's start, the submission):
    # a sweep of MAX_TASKS tasks says at once what it will do.
    say(f"{len(tasks)} tasks: {len(todo)} to run, {len(skipped)} already done, in {out_path}")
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
            bar = None
            try:
                futures = {
                    client.submit(run_task, t, key=f"awe-sweep-{t.key}", retries=retries, pure=False): t for t in todo
                }
                bar = _progress(len(todo), progress)
                # Ctrl-C lands while the loop waits for the next task (a plain
                # wait, safe to leave); a finished task is fetched, saved and
                # counted whole first.
                for fut in as_completed(futures):
                    with _sigint_deferred():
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
                            bar.finished(task, result)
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


@contextmanager
def _sigint_deferred() -> Iterator[None]:
    """Holds Ctrl-C (SIGINT) back for the block and delivers it after: while
    a finished task's result is fetched (a KeyboardInterrupt inside
    distributed's ``sync`` leaves distributed's own traceback on stderr)
    and saved (the file would be written but not counted). Outside the main
    thread, where Python takes no signal, the block runs as it is."""
    if threading.current_thread() is not threading.main_thread():
        yield
        return
    held: List[int] = []
    previous = signal.signal(signal.SIGINT, lambda signum, frame: held.append(signum))
    try:
        yield
    finally:
        signal.signal(signal.SIGINT, previous)
        if held:
            if callable(previous):
                previous(signal.SIGINT, None)  # Python's default raises KeyboardInterrupt
            elif previous == signal.SIG_DFL:
                raise KeyboardInterrupt


def _duration(seconds: float) -> str:
    """A time left as a person reads it: ``40 s``, ``12 min``, ``4 h 30 min``."""
    if seconds < 90:
        return f"{max(1, round(seconds))} s"
    minutes = round(seconds / 60)
    if minutes < 90:
        return f"{minutes} min"
    return f"{minutes // 60} h {minutes % 60} min"


class _Progress:
    """Progress on stderr: a tqdm bar (which shows the time left itself), or
    one line per finished task (for a log file or a pipe, where a bar would
    be one long line of redraws) with an estimate of the time left, from
    the rate at which this run's tasks have finished so far."""

    def __init__(self, total: int, bar: Any) -> None:
        self.total, self.done, self.bar = total, 0, bar
        self.started = time.monotonic()

    def left(self) -> Optional[float]:
        """Seconds until the last task is done at the rate so far (None before the first)."""
        if self.done == 0:
            return None
        return (time.monotonic() - self.started) / self.done * (self.total - self.done)

    def finished(self, task: Task, result: Mapping[str, Any]) -> None:
        self.done += 1
        if self.bar is not None:
            self.bar.update(1)
            return
        point = "".join(f", {k}={v!r}" for k, v in task.point.items())
        how = f"done in {result['seconds']:.1f} s" if result["ok"] else "failed"
        left = self.left()
        eta = f"(about {_duration(left)} left) " if left is not None and self.done < self.total else ""
        print(f"[{self.done}/{self.total}] {eta}task {task.id} ({task.record}{point}) {how}", file=sys.stderr, flush=True)

    def close(self) -> None:
        if self.bar is not None:
            self.bar.close()


def _progress(total: int, progress: Optional[bool]) -> Optional[_Progress]:
    """The progress of `total` tasks: none (False), a tqdm bar (True, or None
    on a terminal), else lines."""
    if progress is False:
        return None
    if progress is None and not sys.stderr.isatty():
        return _Progress(total, None)
    from tqdm import tqdm

    return _Progress(total, tqdm(total=total, unit="task", file=sys.stderr))

"""Sweep throughput on this machine: studies per second with 1 and 2 Dask
workers, against the same studies run one after the other by a bare
``awe study --threads 1``, which is what one single-threaded worker pays
per study. Prints a Markdown table for the book (docs/guide/sweeps.md).

Usage (from the repository root, after ``scripts/setup.sh``)::

    .venv/bin/python python/bench/sweep_bench.py [--tasks 4] [--alphas 0.50:0.99:0.01] [--bootstrap 2000]

The sweep runs on a ``LocalCluster`` started before the clock starts (its
start is reported apart), each task computing on one thread as the sweep's
tasks do; each measurement writes into a fresh directory, so
that no task is skipped. The three runs take turns for ``--rounds`` rounds
and the fastest of each is kept, since this machine is shared.
"""

from __future__ import annotations

import argparse
import math
import os
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[2]
AWE = ROOT / "target" / "release" / "awe"
RECORD = ROOT / "planner" / "data" / "default_record.csv"


def product(n_tasks: int) -> dict:
    """The grid of `n_tasks` studies (r_max x horizon, distinct points)."""
    grids = {4: {"r_max": [0.01, 0.005], "horizon": [2, 3]}, 6: {"r_max": [0.01, 0.005, 0.0025], "horizon": [2, 3]}}
    if n_tasks not in grids:
        raise SystemExit(f"--tasks {n_tasks}: 4 or 6")
    return grids[n_tasks]


def points_of(g: dict) -> list[dict]:
    return [{"r_max": r, "horizon": h} for r in g["r_max"] for h in g["horizon"]]


def bare(points: list[dict], alphas: str, bootstrap: int, out: Path) -> float:
    """Seconds for the studies run one by one by ``awe study --threads 1``."""
    started = time.perf_counter()
    for n, p in enumerate(points):
        subprocess.run(
            [str(AWE), "study", "--threads", "1", "--record", str(RECORD), "--out", str(out / f"bare{n}"),
             "--r-max", repr(p["r_max"]), "--horizon", str(p["horizon"]), "--alphas", alphas,
             "--bootstrap", str(bootstrap)],
            check=True, capture_output=True,
        )
    return time.perf_counter() - started


def swept(g: dict, alphas: str, bootstrap: int, out: Path, workers: int) -> tuple[float, float, float]:
    """(cluster start, sweep, the tasks' own computing) seconds of the same
    studies on `workers` workers."""
    import json

    from distributed import Client, LocalCluster

    import awe

    spec = {"records": [str(RECORD)], "grid": g, "evaluation": {"alphas": alphas, "bootstrap": bootstrap}}
    started = time.perf_counter()
    import dask

    # the scheduler's and workers' scratch in `out`, not a dask-scratch-space
    # left in the system temp folder
    scratch = out / f"dask{workers}"
    with dask.config.set({"temporary-directory": str(scratch)}), LocalCluster(
        n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=":0", local_directory=str(scratch)
    ) as cluster, Client(cluster) as client:
        client.wait_for_workers(workers)
        up = time.perf_counter() - started
        t0 = time.perf_counter()
        res = awe.sweep(spec, out / f"sweep{workers}", client, quiet=True)
        elapsed = time.perf_counter() - t0
    assert res.ok and len(res.ran) == len(points_of(g)), res.failures
    computing = sum(json.loads((res.out / "sweep.json").read_text())["task_seconds"].values())
    return up, elapsed, computing


def main() -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--tasks", type=int, default=4, help="studies: 4 or 6 points of r_max x horizon [4]")
    ap.add_argument("--alphas", default="0.50:0.99:0.01", help="UCB sweep of each study [awe study's]")
    ap.add_argument("--bootstrap", type=int, default=2000, help="bootstrap resamples of each study [awe study's]")
    ap.add_argument("--rounds", type=int, default=2, help="rounds of the three runs; the fastest of each is kept [2]")
    a = ap.parse_args()
    if not AWE.exists():
        raise SystemExit(f"{AWE} missing: run scripts/setup.sh")
    g = product(a.tasks)
    points = points_of(g)
    # Rounds of the three runs in turn, the fastest of each kept: on a shared
    # machine the other load comes and goes.
    t_bare, runs = math.inf, {}
    load = []
    for r in range(a.rounds):
        with tempfile.TemporaryDirectory(prefix="awe-sweep-bench-") as d:
            out = Path(d)
            t_bare = min(t_bare, bare(points, a.alphas, a.bootstrap, out))
            for w in (1, 2):
                m = swept(g, a.alphas, a.bootstrap, out / str(r), w)
                runs[w] = min(runs.get(w, m), m, key=lambda x: x[1])
        load.append(os.getloadavg()[0])
    n = len(points)
    per = t_bare / n
    import awe

    rec = awe.read_record(str(RECORD))
    days = len(rec.times) * rec.interval_s / 86400
    print(f"{n} studies of the default record ({days:g} days), alphas {a.alphas}, bootstrap {a.bootstrap}; "
          f"{len(os.sched_getaffinity(0))} cores; fastest of {a.rounds} rounds; "
          f"load average after each round {', '.join(f'{x:.1f}' for x in load)}\n")
    print("| run | cluster start (s) | wall (s) | studies/s | worker s per study | vs bare `awe study` | "
          "computing per study (s) | sweep overhead per task |")
    print("| --- | ---: | ---: | ---: | ---: | ---: | ---: | ---: |")
    print(f"| bare `awe study --threads 1`, one after another | - | {t_bare:.2f} | {n / t_bare:.3f} | {per:.2f} "
          "| - | - | - |")
    for w, (up, t, computing) in runs.items():
        # A worker's share of the wall time per task (w * t / n), against the
        # bare study and against the task's own computing on its worker: the
        # excess is what the sweep adds (Dask, transfer, the driver's files,
        # the summary and figure, a worker idle at the end).
        share, c = w * t / n, computing / n
        print(f"| awe-sweep, {w} worker{'s' if w > 1 else ''} | {up:.2f} | {t:.2f} | {n / t:.3f} | {share:.2f} | "
              f"{(share - per) / per * 100:+.1f} % | {c:.2f} | {(share - c) / c * 100:+.1f} % |")
    return 0


if __name__ == "__main__":
    sys.exit(main())

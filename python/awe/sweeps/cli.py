"""The ``awe-sweep`` command line: arguments, exit codes and the one-line
messages of a bad spec, a failed write, failed tasks and Ctrl-C."""

from __future__ import annotations

import sys
from typing import Optional, Sequence

from .driver import SweepInterrupted, sweep
from .outputs import OutputError
from .spec import SpecError
from .tasks import _version

__all__ = ["main"]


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
    ap.add_argument("spec", help="sweep spec (TOML; its relative record paths start at its folder)")
    ap.add_argument("--out", required=True, metavar="DIR", help="output directory (a rerun resumes it)")
    ap.add_argument("--workers", type=int, default=None, metavar="N",
                    help="worker processes of the local cluster [one per core]")
    ap.add_argument("--scheduler", default=None, metavar="ADDRESS",
                    help="run on an existing Dask scheduler (tcp://host:8786) instead")
    ap.add_argument("--retries", type=int, default=2, metavar="N",
                    help="retries of a task that raised an unexpected error [2]")
    ap.add_argument("--no-progress", action="store_true",
                    help="no progress (a bar on a terminal, else one line per finished task)")
    a = ap.parse_args(argv)
    if a.workers is not None and a.scheduler is not None:
        ap.error("--workers applies to the local cluster; not with --scheduler")
    if a.workers is not None and a.workers < 1:
        ap.error(f"--workers {a.workers}: expected a count >= 1")
    if a.retries < 0:
        ap.error(f"--retries {a.retries}: expected a count >= 0")
    try:
        result = sweep(a.spec, a.out, workers=a.workers, scheduler=a.scheduler, retries=a.retries,
                       progress=False if a.no_progress else None, quiet=False)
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

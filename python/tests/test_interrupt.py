"""Ctrl-C in the `awe` package: SIGINT during a long study, run or
comparison raises KeyboardInterrupt promptly and leaves no thread behind;
reading a FIFO is refused at once instead of blocking for ever.

Each case runs in a child interpreter (so that the signal reaches only it),
with bounded waits: a regression shows as a failed assertion, never a hung
test run."""

import os
import signal
import subprocess
import sys
import textwrap
import time

import pytest
from childproc import default_sigint

# A child that starts `CALL`, prints `started`, and reports how the call
# ended, how long after SIGINT's arrival (measured by the child's own clock
# from the handler), and how many OS threads it has before and after.
CHILD = textwrap.dedent(
    """
    import os, signal, sys, time
    import awe

    def threads():
        return len(os.listdir("/proc/self/task"))

    arrived = []
    def on_sigint(signum, frame):
        arrived.append(time.monotonic())
        signal.default_int_handler(signum, frame)

    signal.signal(signal.SIGINT, on_sigint)
    rec = awe.read_record()
    before = threads()
    print("started", flush=True)
    try:
        CALL
        print("finished", flush=True)
    except KeyboardInterrupt:
        done = time.monotonic()
        print(f"interrupted {done - arrived[0]:.3f} {before} {threads()}", flush=True)
    """
)

# Long enough (tens of seconds on one thread, more with horizon 8) that the
# signal, sent a fraction of a second after `started`, arrives mid-computation.
SLOW = {"horizon": 8, "samples": 2000}
CALLS = {
    "study one thread": f"awe.study(rec, params={SLOW!r}, threads=1, bootstrap=0)",
    "study three threads": f"awe.study(rec, params={SLOW!r}, threads=3, bootstrap=0)",
    "run": f"awe.run(rec, sensor='multiple', objective='ucb', alpha=0.7, params={SLOW!r}, bootstrap=0)",
    "compare": f"awe.compare(rec, params={SLOW!r}, bootstrap=0)",
}
# A generous bound for the child to end after SIGINT (the package polls
# every 50 ms and the planner stops within one epoch, a few ms): only a
# missing check, not a slow machine, gets near it.
EXIT_TIMEOUT_S = 30


def _computing(pid):
    """Whether process `pid` has the package's computing thread (named `awe-compute`)."""
    try:
        tasks = os.listdir(f"/proc/{pid}/task")
    except OSError:
        return False
    for t in tasks:
        try:
            with open(f"/proc/{pid}/task/{t}/comm") as f:
                if f.read().strip() == "awe-compute":
                    return True
        except OSError:
            pass
    return False


@pytest.mark.skipif(not os.path.isdir("/proc/self/task"), reason="counts threads through /proc")
@pytest.mark.parametrize("name", sorted(CALLS))
def test_sigint_interrupts_the_computation_and_leaves_no_thread(name):
    code = CHILD.replace("CALL", CALLS[name])
    child = subprocess.Popen(
        [sys.executable, "-c", code], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
        preexec_fn=default_sigint,
    )
    try:
        assert child.stdout.readline().strip() == "started"
        # The signal goes once the computation runs: its thread (`awe-compute`) exists.
        deadline = time.monotonic() + EXIT_TIMEOUT_S
        while not _computing(child.pid) and child.poll() is None and time.monotonic() < deadline:
            time.sleep(0.01)
        assert child.poll() is None, f"{name} ended before the signal: {child.stderr.read()}"
        assert _computing(child.pid), f"{name}: no computing thread within {EXIT_TIMEOUT_S} s"
        child.send_signal(signal.SIGINT)
        out, err = child.communicate(timeout=EXIT_TIMEOUT_S)
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()
    words = out.split()
    assert words and words[0] == "interrupted", f"{name}: {out!r} {err!r}"
    latency_s, before, after = float(words[1]), int(words[2]), int(words[3])
    # The call returned only after its computing threads were joined.
    assert after == before, f"{name}: {after} OS threads after, {before} before"
    assert latency_s < EXIT_TIMEOUT_S, latency_s
    print(f"{name}: KeyboardInterrupt {latency_s:.3f} s after SIGINT")


@pytest.mark.skipif(not hasattr(os, "mkfifo"), reason="needs FIFOs")
def test_read_record_refuses_a_fifo_without_blocking(tmp_path):
    fifo = tmp_path / "wind.csv"
    os.mkfifo(fifo)
    code = textwrap.dedent(
        f"""
        import awe
        for path in ({str(fifo)!r}, {str(tmp_path)!r}, "/dev/zero"):
            try:
                awe.read_record(path)
            except awe.RecordError as e:
                print(e.path, "|", e)
        """
    )
    # Opening a FIFO with no writer blocks for ever: the bound catches a regression.
    done = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=EXIT_TIMEOUT_S)
    assert done.returncode == 0, done.stderr
    lines = done.stdout.splitlines()
    assert len(lines) == 3, done.stdout
    # Each named for what it is (planner::files, the check every reader makes).
    assert lines[0].startswith(f"{fifo} | {fifo}: a FIFO, not a regular file (reading it could block"), lines[0]
    assert "regular files only" in lines[0]
    assert lines[1] == f"{tmp_path} | {tmp_path}: a directory, not a regular file", lines[1]
    assert lines[2].startswith("/dev/zero | /dev/zero: a device, not a regular file"), lines[2]

"""Child processes of the tests that send them SIGINT.

A process started from a shell's background job inherits SIGINT ignored
(POSIX shells ignore it in asynchronous commands), and Python then installs
no KeyboardInterrupt handler at all: a test that sends Ctrl-C to such a
child would see it run to its end. The child starts with the default
disposition instead, as it would from an interactive terminal.
"""

import contextlib
import signal
import time


def default_sigint():
    """``preexec_fn`` for ``subprocess.Popen``: SIGINT at its default."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


@contextlib.contextmanager
def killed_on_exit(child):
    """The child, killed and reaped if it still runs when the block ends
    (a failed assertion leaves no process behind)."""
    try:
        yield child
    finally:
        if child.poll() is None:
            child.kill()
            child.wait()


def interrupt_when(child, ready, timeout_s, what):
    """Sends SIGINT to ``child`` once ``ready()`` holds, then waits for its
    end; returns its ``(stdout, stderr)``. Waiting on a condition, never a
    fixed time: a loaded machine only makes it slower. Fails when the child
    ends first or ``ready()`` does not hold within ``timeout_s``."""
    deadline = time.monotonic() + timeout_s
    while not ready():
        assert child.poll() is None, f"{what} ended before the signal: {child.communicate()}"
        assert time.monotonic() < deadline, f"{what}: not ready for the signal within {timeout_s} s"
        time.sleep(0.01)
    child.send_signal(signal.SIGINT)
    return child.communicate(timeout=timeout_s)

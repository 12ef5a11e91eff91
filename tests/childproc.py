"""Child processes of the tests that send them SIGINT.

A process started from a shell's background job inherits SIGINT ignored
(POSIX shells ignore it in asynchronous commands), and Python then installs
no KeyboardInterrupt handler at all: a test that sends Ctrl-C to such a
child would see it run to its end. The child starts with the default
disposition instead, as it would from an interactive terminal.
"""

import signal


def default_sigint():
    """``preexec_fn`` for ``subprocess.Popen``: SIGINT at its default."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)

"""The ``awe`` command of the wheel: the Rust ``awe`` program, compiled into
the extension module (``awe._awe.cli_main``), run on this process's
arguments. Its output, files and exit codes are those of the ``awe`` binary
of a source build; it writes to the process's own stdout and stderr.
"""

from __future__ import annotations

import signal
import sys
from typing import Optional, Sequence

from . import _awe


def main(argv: Optional[Sequence[str]] = None) -> int:
    """Runs ``awe`` with `argv` (default: this process's arguments after the
    program's name) and returns its exit status.

    Ctrl-C ends the process as it ends the binary: the default SIGINT
    disposition replaces Python's handler, which would only be seen once the
    program returned.
    """
    args = sys.argv[1:] if argv is None else list(argv)
    signal.signal(signal.SIGINT, signal.SIG_DFL)
    # Nothing of Python's own buffered output may follow the program's.
    sys.stdout.flush()
    sys.stderr.flush()
    return _awe.cli_main(["awe", *args])

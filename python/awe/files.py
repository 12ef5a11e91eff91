"""Files from outside, named in messages: what a path that is not a regular
file is (a directory, a FIFO, a device, a socket), so that every reader of
the workspace (the sweep's spec and records, the grid examples' record and
FMU) refuses it in the same words."""

from __future__ import annotations

import stat

__all__ = ["file_kind"]


def file_kind(mode: int) -> str:
    """What a file of ``st_mode`` ``mode`` that is not regular is: ``a directory``,
    ``a FIFO``, ``a device``, ``a socket``, else ``a special file``."""
    if stat.S_ISDIR(mode):
        return "a directory"
    if stat.S_ISFIFO(mode):
        return "a FIFO"
    if stat.S_ISCHR(mode) or stat.S_ISBLK(mode):
        return "a device"
    if stat.S_ISSOCK(mode):
        return "a socket"
    return "a special file"

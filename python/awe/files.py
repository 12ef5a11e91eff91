"""Files from outside: the one check of a file's kind and size that every
Python reader of the workspace makes before it opens a file (a netCDF
record, the sweep's spec and records, the grid examples' record, FMU and
trajectory), as ``planner::files`` does for the readers in Rust.

A FIFO blocks ``open()`` until a writer comes (no signal reaches a thread
blocked there), a device such as ``/dev/zero`` never ends, a directory is
no data: so the path's metadata is looked at first, and anything but a
regular file is refused, named for what it is (a directory, a FIFO, a
device, a socket), as is a file larger than its limit, before a byte is
read."""

from __future__ import annotations

import os
import stat

from . import _awe

__all__ = ["MAX_CONFIG_BYTES", "MAX_FMU_BYTES", "MAX_RECORD_BYTES", "MAX_TABLE_BYTES", "FileTooLarge", "NotRegularFile", "check_regular", "check_size", "file_kind", "read_regular"]


#: The planner's limit of a record file (bytes, ``planner::config::limits``).
MAX_RECORD_BYTES: int = _awe.MAX_RECORD_BYTES
#: The planner's limit of a parameter file or a sweep spec (bytes).
MAX_CONFIG_BYTES: int = _awe.MAX_CONFIG_BYTES
#: The planner's limit of a power table file (bytes).
MAX_TABLE_BYTES: int = _awe.MAX_TABLE_BYTES
#: The largest FMU file opened (bytes): the AweTurbine FMUs are about 1.4 MB;
#: fmpy reads the model description from the archive and unzips it.
MAX_FMU_BYTES: int = 64 * 1024 * 1024


class NotRegularFile(OSError):
    """A path that is not a regular file (``a FIFO, not a regular file``), or
    one over its size limit (:class:`FileTooLarge`); the message leaves the
    path to the caller, which names the file in its own words."""


class FileTooLarge(NotRegularFile):
    """A regular file over its size limit (``300 bytes: above the limit of
    ...``)."""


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


def check_size(size: int, limit: int, limit_name: str) -> None:
    """Refuses a file of `size` bytes larger than `limit` (:class:`NotRegularFile`)."""
    if size > limit:
        raise FileTooLarge(f"{size} bytes: above the limit of {limit} bytes ({limit_name})")


def check_regular(path: str | os.PathLike[str], limit: int, limit_name: str) -> os.stat_result:
    """The metadata of `path` (through symlinks), which must be a regular file
    of at most `limit` bytes: checked without opening it.

    Raises
    ------
    NotRegularFile
        For a directory, a FIFO, a device or a socket; :class:`FileTooLarge`
        for a file over the limit.
    OSError
        When the path cannot be looked at (``FileNotFoundError``, ...).
    """
    st = os.stat(path)
    if not stat.S_ISREG(st.st_mode):
        raise NotRegularFile(f"{file_kind(st.st_mode)}, not a regular file")
    check_size(st.st_size, limit, limit_name)
    return st


def read_regular(path: str | os.PathLike[str], limit: int, limit_name: str) -> bytes:
    """The bytes of the regular file `path`, at most `limit` of them:
    checked by :func:`check_regular` before it is opened, opened without
    blocking (a FIFO put in its place since is refused again from the open
    file) and read up to one byte past the limit."""
    check_regular(path, limit, limit_name)
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NONBLOCK", 0) | getattr(os, "O_NOCTTY", 0))
    try:
        st = os.fstat(fd)
        if not stat.S_ISREG(st.st_mode):
            raise NotRegularFile(f"{file_kind(st.st_mode)}, not a regular file")
    except BaseException:
        os.close(fd)
        raise
    with os.fdopen(fd, "rb") as f:
        data = f.read(limit + 1)
    check_size(len(data), limit, limit_name)
    return data

"""One process-wide FMI 2.0 logger for fmpy that dispatches by instance name.

Why: fmpy formats an FMU's printf-style messages in a small native proxy
(``fmpy.logging.addLoggerProxy``) that forwards every message to ONE static
Python callback: the one of the last ``addLoggerProxy`` call. Installing a
callback per FMU instance therefore sends instance A's messages to the
instance created last, and once that callback object is garbage-collected the
next message of any instance calls freed memory (the interpreter dies with
SIGSEGV). So this module installs exactly one callback object, kept alive for
the life of the process, and routes each message by the ``instanceName`` the
FMU passes back to a handler registered for that name.

Use::

    from awe_grid import fmilog

    log = fmilog.claim("turbine-1")           # unique name, registered
    slave = FMU2Slave(..., instanceName=log.name)
    slave.instantiate(callbacks=fmilog.callbacks())
    ...
    slave.freeInstance()
    log.release()                             # unregister

Instances created with fmpy's default callbacks (``FMU2Slave.instantiate()``
without ``callbacks``, ``simulate_fmu`` without ``logger=``) reach the same
callback once :func:`install` has run, because fmpy's default callbacks also
go through the proxy. Messages of names without a handler go to the listeners
(:func:`add_listener`, which see every message) and, when no listener is
registered, are printed to stderr as fmpy's default logger would.

Never pass ``logger=`` to ``simulate_fmu`` in a process that uses this
module: fmpy would re-point the proxy to that call's callback, which dies
with the call. (Every :func:`callbacks` call re-points it back to ours.)

All functions are thread-safe; handlers run in the thread that made the FMI
call, outside the registry lock, and an exception raised by a handler is
swallowed (it must not unwind through the FMU's C frames).
"""

from __future__ import annotations

import sys
import threading
from ctypes import byref
from typing import Callable

from fmpy import calloc, free
from fmpy.fmi2 import (
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

#: fmi2Status labels by value.
LABELS = ("OK", "WARNING", "DISCARD", "ERROR", "FATAL", "PENDING")
#: fmi2Status values of errors.
ERROR, FATAL = 3, 4

#: handler(status, category, message)
Handler = Callable[[int, str, str], None]
#: listener(instance_name, status, category, message)
Listener = Callable[[str, int, str, str], None]

_lock = threading.RLock()
_handlers: dict[str, Handler] = {}
_listeners: list[Listener] = []
# The ctypes objects the FMUs call through. Module globals, never replaced or
# deleted: alive until the interpreter exits.
_logger_fn = None
_callbacks = None
_alloc_fn = fmi2CallbackAllocateMemoryTYPE(calloc)
_free_fn = fmi2CallbackFreeMemoryTYPE(free)


def label(status: int) -> str:
    """The fmi2Status label of ``status`` (its number when out of range)."""
    return LABELS[status] if 0 <= status < len(LABELS) else str(status)


def _decode(b) -> str:
    if b is None:
        return ""
    if isinstance(b, bytes):
        return b.decode("utf-8", "replace")
    return str(b)


def _dispatch(_env, instance_name, status, category, message) -> None:
    try:
        name = _decode(instance_name)
        cat = _decode(category)
        text = _decode(message)
        with _lock:
            handler = _handlers.get(name)
            listeners = tuple(_listeners)
        if handler is not None:
            try:
                handler(status, cat, text)
            except Exception:
                pass
        for listener in listeners:
            try:
                listener(name, status, cat, text)
            except Exception:
                pass
        if handler is None and not listeners:
            print(f"[{label(status)}] {name}: {text}", file=sys.stderr)
    except BaseException:  # nothing may unwind into the FMU
        pass


def install() -> None:
    """Installs the process-wide logger (idempotent; also re-points fmpy's
    proxy to it should someone else have called ``addLoggerProxy``)."""
    global _logger_fn, _callbacks
    from fmpy.logging import addLoggerProxy

    with _lock:
        if _logger_fn is None:
            _logger_fn = fmi2CallbackLoggerTYPE(_dispatch)
            _callbacks = fmi2CallbackFunctions()
            _callbacks.allocateMemory = _alloc_fn
            _callbacks.freeMemory = _free_fn
        # addLoggerProxy stores the struct's logger as the proxy's target and
        # replaces it by the proxy itself: hand it our callback every time
        # (passing the proxy would make the proxy call itself).
        _callbacks.logger = _logger_fn
        addLoggerProxy(byref(_callbacks))


def callbacks() -> fmi2CallbackFunctions:
    """The callback functions to pass to ``FMU2Slave.instantiate(callbacks=...)``
    (one struct for every instance, alive for the whole process)."""
    install()
    assert _callbacks is not None
    return _callbacks


def register(name: str, handler: Handler) -> None:
    """Routes the messages of the FMU instance ``name`` to ``handler``.

    Raises ``ValueError`` when the name already has a handler: two live
    instances with one name could not be told apart (use :func:`claim`)."""
    install()
    with _lock:
        if name in _handlers:
            raise ValueError(f"FMU instance name {name!r} already has a log handler")
        _handlers[name] = handler


def unregister(name: str, handler: Handler | None = None) -> None:
    """Removes the handler of ``name`` (only if it is ``handler``, when given)."""
    with _lock:
        if name in _handlers and (handler is None or _handlers[name] is handler):
            del _handlers[name]


def registered(name: str) -> bool:
    with _lock:
        return name in _handlers


def add_listener(listener: Listener) -> None:
    """Calls ``listener(instance_name, status, category, message)`` for every message."""
    install()
    with _lock:
        _listeners.append(listener)


def remove_listener(listener: Listener) -> None:
    with _lock:
        if listener in _listeners:
            _listeners.remove(listener)


class InstanceLog:
    """The messages of one FMU instance: ``(status, category, message)`` tuples.

    Created registered by :func:`claim`; :meth:`release` unregisters it (the
    collected messages stay readable)."""

    def __init__(self, name: str):
        self.name = name
        self.messages: list[tuple[int, str, str]] = []
        self._mlock = threading.Lock()

    def __call__(self, status: int, category: str, message: str) -> None:
        with self._mlock:
            self.messages.append((status, category, message))

    def mark(self) -> int:
        """A position in the log, for :meth:`errors` since then."""
        with self._mlock:
            return len(self.messages)

    def since(self, mark: int = 0) -> list[tuple[int, str, str]]:
        with self._mlock:
            return list(self.messages[mark:])

    def errors(self, mark: int = 0) -> list[str]:
        """Error and fatal messages logged since ``mark``."""
        return [m for st, _, m in self.since(mark) if st in (ERROR, FATAL)]

    def warnings(self, mark: int = 0) -> list[str]:
        return [m for st, _, m in self.since(mark) if st == 1]

    def text(self, mark: int = 0) -> str:
        return "\n".join(m for _, _, m in self.since(mark))

    def release(self) -> None:
        unregister(self.name, self)


def claim(base: str) -> InstanceLog:
    """Registers a new :class:`InstanceLog` under ``base``, or ``base#2``,
    ``base#3``, ... if that name is taken; instantiate the FMU with
    ``instanceName=log.name``."""
    install()
    with _lock:
        name, n = base, 1
        while name in _handlers:
            n += 1
            name = f"{base}#{n}"
        log = InstanceLog(name)
        _handlers[name] = log
        return log

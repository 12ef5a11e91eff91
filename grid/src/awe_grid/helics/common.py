"""What the three federates share: interface names and units, how a federate
joins the broker, its time requests, and how it ends (exit codes).

Time semantics. Every federate is *uninterruptible* (granted only the times
it requests) with a *period* (its step: ``tau`` for the wind, the
communication step for the turbine and the grid). The turbine and the grid
also set ``wait_for_current_time_update``: a grant at ``t`` comes only once
every federate they depend on has finished its work at ``t``, so the turbine
granted ``t`` has the wind published at ``t`` (or at the start of the current
interval), and the grid granted ``t`` has the power the turbine published at
``t`` for the step ``[t, t + step]``, at that same step, not one step later.
Each federate checks this on every step (:func:`read_input`: the input's last
update time, and that the update is new when it is due at that step).
Inputs are registered with ``only_update_on_change`` off, so a value equal to
the previous one still counts as an update.

The settled volt-watt loop (:data:`awe_grid.voltwatt.VOLT_WATT_TIMINGS`)
iterates instead: turbine and grid request their next time with
``helicsFederateRequestTimeIterative`` (iterate if needed) and neither sets
``wait_for_current_time_update``; each waits for the value it reads by
iterating at the current time until it arrives (:func:`await_update`): the
turbine's trial power for the grid, the grid's next trial cap and the wind
for the turbine. Once the grid has settled it publishes nothing more, and
both are granted the next step (:func:`request_iteration`).

Exit codes: 0 done; :data:`EXIT_FAILED` the federate itself failed (it raised
a global error first, which ends the federation); :data:`EXIT_ABORTED` the
federation ended under it (another member's error, or the broker gone). A
HELICS error can reach a federate as a time request that fails, but also as
a call that returns with no data; a missing or stale input is therefore an
abort, not a failure of the federate that reads it. The runner
(:mod:`awe_grid.helics.federation`) names the federate that exited with
:data:`EXIT_FAILED`.
"""

from __future__ import annotations

import argparse
import json
import math
import os
import sys
import traceback
from contextlib import contextmanager
from pathlib import Path
from typing import Any, Callable, Iterator

#: The wind federate's publication: the 18 gate speeds of the current interval (vector).
WIND_KEY = "wind/speeds"
#: The turbine federate's publications (each a double over the step that starts at the grant time).
NET_POWER_KEY = "turbine/net_power"
ALTITUDE_KEY = "turbine/altitude"
ENERGY_KEY = "turbine/energy"
#: The grid federate's publication under volt-watt (METHOD.md 14): the cap
#: (kW) its controller set after the power flow at the grant time, for the
#: turbine's next step; in the settled loop, the next trial cap at that time.
EXPORT_LIMIT_KEY = "grid/export_limit"
#: Publication key -> HELICS units.
UNITS = {WIND_KEY: "m/s", NET_POWER_KEY: "kW", ALTITUDE_KEY: "m", ENERGY_KEY: "kWh", EXPORT_LIMIT_KEY: "kW"}

#: Exit code of a federate that failed by itself.
EXIT_FAILED = 1
#: Exit code of a federate whose federation ended under it.
EXIT_ABORTED = 3

#: Test hook: ``<federate>:<n>`` makes that federate fail after ``n`` steps.
FAIL_ENV = "AWE_HELICS_FAIL_AFTER"


class FederationAborted(RuntimeError):
    """The federation ended under this federate (not its own failure)."""


def core_init(broker_port: int) -> str:
    """The core init string joining the broker on this machine at ``broker_port``."""
    return f"--federates=1 --broker_address=127.0.0.1 --brokerport={broker_port} --loglevel=warning"


@contextmanager
def value_federate(cfg: dict[str, Any], period_s: float, waits_for_sources: bool, offset_s: float = 0.0) -> Iterator[Any]:
    """A HELICS value federate named ``cfg["name"]`` on the broker at
    ``cfg["broker_port"]`` (core type ``cfg["core_type"]``).

    Uninterruptible, with ``period_s``; ``waits_for_sources`` sets
    ``wait_for_current_time_update`` (see the module documentation);
    ``offset_s`` shifts every grant by that much (:data:`LOOP_OFFSET_S`). On an
    exception other than :class:`FederationAborted` the federate raises a
    HELICS global error first so that the federation stops; in every case it
    disconnects and frees the federate."""
    import helics as h

    info = h.helicsCreateFederateInfo()
    h.helicsFederateInfoSetCoreTypeFromString(info, cfg["core_type"])
    h.helicsFederateInfoSetCoreInitString(info, core_init(int(cfg["broker_port"])))
    h.helicsFederateInfoSetTimeProperty(info, h.HELICS_PROPERTY_TIME_PERIOD, float(period_s))
    h.helicsFederateInfoSetFlagOption(info, h.HELICS_FLAG_UNINTERRUPTIBLE, True)
    if offset_s:
        h.helicsFederateInfoSetTimeProperty(info, h.HELICS_PROPERTY_TIME_OFFSET, float(offset_s))
    if waits_for_sources:
        h.helicsFederateInfoSetFlagOption(info, h.HELICS_FLAG_WAIT_FOR_CURRENT_TIME_UPDATE, True)
    h.helicsFederateInfoSetIntegerProperty(info, h.HELICS_PROPERTY_INT_LOG_LEVEL, h.HELICS_LOG_LEVEL_WARNING)
    fed = h.helicsCreateValueFederate(cfg["name"], info)
    h.helicsFederateInfoFree(info)
    try:
        yield fed
    except FederationAborted:
        raise
    except BaseException as e:
        if _in_error(fed):
            # the federate already knows of another member's error (an exception from a
            # HELICS call it made): a consequence, not the cause
            raise FederationAborted(f"the federation failed while this federate was working ({e})") from e
        try:
            h.helicsFederateGlobalError(fed, EXIT_FAILED, f"{cfg['name']}: {e}")
        except Exception:
            pass
        raise
    finally:
        try:
            h.helicsFederateDisconnect(fed)
        except Exception:
            pass
        h.helicsFederateFree(fed)
        h.helicsCloseLibrary()


def _in_error(fed: Any) -> bool:
    import helics as h

    try:
        return h.helicsFederateGetState(fed) == h.HELICS_STATE_ERROR
    except Exception:
        return True  # the federate itself is gone


def enter_executing(fed: Any) -> None:
    """Enters executing mode (time 0); a HELICS error here ends the federation."""
    import helics as h

    try:
        h.helicsFederateEnterExecutingMode(fed)
    except h.HelicsException as e:
        raise FederationAborted(f"entering executing mode: {e}") from e


def request_time(fed: Any, t: float) -> float:
    """Requests time ``t`` (s) and checks that exactly ``t`` is granted."""
    import helics as h

    try:
        granted = h.helicsFederateRequestTime(fed, float(t))
    except h.HelicsException as e:
        raise FederationAborted(f"requesting t = {t:g} s: {e}") from e
    if granted != t:
        # uninterruptible with a period dividing t: any other grant means the federation is ending
        raise FederationAborted(f"requested t = {t:g} s, granted {granted:g} s (the federation is ending)")
    return granted


def subscribe(fed: Any, key: str) -> Any:
    """An input of ``fed`` subscribed to publication ``key`` in its units
    (:data:`UNITS`), with ``only_update_on_change`` off (see the module
    documentation)."""
    import helics as h

    inp = h.helicsFederateRegisterSubscription(fed, key, UNITS[key])
    h.helicsInputSetOption(inp, h.HELICS_HANDLE_OPTION_ONLY_UPDATE_ON_CHANGE, False)
    return inp


def time_steps(fed: Any, name: str, n: int, period_s: float, offset_s: float = 0.0) -> Iterator[tuple[int, float]]:
    """A federate's ``n`` steps: enters executing mode (time 0), then yields
    ``(i, t)`` with ``t = i * period_s`` once ``t`` is granted
    (:func:`request_time`) and the test hook (:func:`fail_hook`) has passed
    step ``i`` of federate ``name``. Register the interfaces before the first
    step. With ``offset_s`` every step, the first too, is granted at
    ``t + offset_s`` (and ``t`` is still yielded)."""
    enter_executing(fed)
    for i in range(n):
        t = i * period_s
        if i > 0 or offset_s:
            request_time(fed, t + offset_s)
        fail_hook(name, i)
        yield i, t


#: The grid's grant offset (s) under volt-watt. The loop turbine -> grid ->
#: turbine would need both to wait for each other's updates at the same
#: time, which HELICS refuses (one federate only may declare
#: ``wait_for_current_time_update`` in a loop): so the grid, instead of
#: waiting, is granted every step 1 ms after the turbine, and so sees the
#: turbine's power of ``t`` (published before it) and publishes the cap
#: before the turbine's next step at ``t + step``.
LOOP_OFFSET_S = 1e-3

def request_iteration(fed: Any, t: float, t_next: float, last: bool = False) -> bool:
    """The settled volt-watt loop's time request at ``t``: iterate at ``t``
    if an input has a new value there (True: granted ``t`` again), else go
    on to ``t_next`` (False). HELICS grants ``t_next`` only once no member
    of the loop can publish anything more at ``t``, so the iterations end
    when the grid has sent no new cap and the turbine no new power. A grant
    of anything else means the federation is ending; at the ``last`` step,
    after which the others leave, it ends the step instead (False)."""
    import helics as h

    try:
        granted, state = h.helicsFederateRequestTimeIterative(
            fed, float(t_next), h.HELICS_ITERATION_REQUEST_ITERATE_IF_NEEDED
        )
    except h.HelicsException as e:
        if last:
            return False
        raise FederationAborted(f"requesting t = {t_next:g} s (iterating at t = {t:g} s): {e}") from e
    if state == h.HELICS_ITERATION_RESULT_ITERATING and granted == t:
        return True
    if last or (state == h.HELICS_ITERATION_RESULT_NEXT_STEP and granted == t_next):
        return False
    raise FederationAborted(f"at t = {t:g} s requested t = {t_next:g} s, granted {granted:g} s (the federation is ending)")


def settled_steps(fed: Any, name: str, n: int, period_s: float) -> Iterator[tuple[int, float]]:
    """A federate's ``n`` steps in the settled loop: as :func:`time_steps`,
    but the caller moves on to the next step itself, with the
    :func:`request_iteration` that the loop's last iteration at ``t`` ends
    in (granted ``t + period_s``)."""
    enter_executing(fed)
    for i in range(n):
        fail_hook(name, i)
        yield i, i * period_s


#: How long before its interval the wind federate publishes an interval's
#: speeds in the settled loop (s): there the turbine cannot wait for the
#: wind's update at its grant (see the module documentation), so the wind
#: must already be there when the turbine is granted the interval's start.
WIND_AHEAD_S = 1e-3


def ahead_steps(fed: Any, name: str, n: int, period_s: float) -> Iterator[int]:
    """The wind federate's ``n`` intervals in the settled loop: yields ``k``
    when interval ``k``'s speeds are to be published, :data:`WIND_AHEAD_S`
    before ``k period_s`` (the first in initializing mode, before executing
    mode; the federate has ``period_s`` and the offset ``period_s -
    WIND_AHEAD_S``). HELICS stamps them with the turbine's grant that
    delivers them, ``k period_s``."""
    import helics as h

    try:
        h.helicsFederateEnterInitializingMode(fed)
    except h.HelicsException as e:
        raise FederationAborted(f"entering initializing mode: {e}") from e
    fail_hook(name, 0)
    yield 0
    enter_executing(fed)
    for k in range(1, n):
        request_time(fed, k * period_s - WIND_AHEAD_S)
        fail_hook(name, k)
        yield k


def federate_steps(
    fed: Any, name: str, n: int, period_s: float, settled: bool, offset_s: float = 0.0
) -> Iterator[tuple[int, float]]:
    """A federate's ``(i, t)`` steps: :func:`settled_steps` in the settled
    volt-watt loop, else :func:`time_steps` (with ``offset_s``)."""
    return settled_steps(fed, name, n, period_s) if settled else time_steps(fed, name, n, period_s, offset_s)


def await_update(fed: Any, inp: Any, key: str, t: float, t_next: float) -> None:
    """Iterates at ``t`` (:func:`request_iteration`) until input ``key`` has
    a new value: in the settled loop no federate waits for the others'
    updates at a grant (``wait_for_current_time_update`` would deadlock the
    loop); each waits this way for the value it reads."""
    import helics as h

    while not h.helicsInputIsUpdated(inp):
        if not request_iteration(fed, t, t_next):
            raise FederationAborted(f"input {key!r} got no value at t = {t:g} s: its source published nothing")


#: What HELICS returns for a value it does not have (the C API's HELICS_INVALID_DOUBLE).
INVALID_DOUBLE = -1e49


def read_input(inp: Any, key: str, now: float, published_at: float, vector: bool = False) -> Any:
    """The value of input ``key`` at time ``now``, published at ``published_at``.

    Checks that the input was last updated at ``published_at`` (and, when that
    is ``now``, that the update is new), and that it holds a value: a stale
    or missing value would mean a step of lag, or a federation that is
    failing (HELICS can return control with no data once another member's
    error is on its way). Either raises :class:`FederationAborted`; the
    federate that failed reports the cause.

    Returns a float, or a list of floats with ``vector``."""
    import helics as h

    last = h.helicsInputLastUpdateTime(inp)
    if last != published_at or (published_at == now and not h.helicsInputIsUpdated(inp)):
        raise FederationAborted(
            f"input {key!r} at t = {now:g} s has no value published at t = {published_at:g} s "
            f"(last update at t = {last:g} s): its source published nothing for this step"
        )
    values = [float(x) for x in h.helicsInputGetVector(inp)] if vector else [float(h.helicsInputGetDouble(inp))]
    if values == [INVALID_DOUBLE]:
        raise FederationAborted(f"input {key!r} at t = {now:g} s holds no value")
    return values if vector else values[0]


def fail_hook(name: str, step: int) -> None:
    """The test hook of :data:`FAIL_ENV`: raises once ``step`` reaches the
    configured count for federate ``name``."""
    spec = os.environ.get(FAIL_ENV, "")
    who, _, n = spec.partition(":")
    if who == name and n.isdigit() and step >= int(n):
        raise RuntimeError(f"{FAIL_ENV}={spec}: failing on purpose after {n} steps")


def finite(x: float, what: str) -> float:
    """``x`` if finite, else a RuntimeError naming ``what`` (no NaN leaves a federate)."""
    if not math.isfinite(x):
        raise RuntimeError(f"{what} is {x}")
    return x


def federate_main(prog: str, body: Callable[[dict[str, Any]], None], argv: list[str] | None = None) -> int:
    """Entry point of a federate process: ``--config FILE.json`` -> ``body(cfg)``.

    Returns the exit code (see the module documentation); errors go to stderr
    with the federate's name."""
    ap = argparse.ArgumentParser(prog=prog, description="a federate of the AweTurbine HELICS federation")
    ap.add_argument("--config", required=True, help="JSON configuration written by awe_grid.helics.federation")
    a = ap.parse_args(argv)
    cfg = json.loads(Path(a.config).read_text())
    try:
        body(cfg)
    except FederationAborted as e:
        print(f"{cfg.get('name', prog)}: aborted: {e}", file=sys.stderr)
        return EXIT_ABORTED
    except Exception as e:
        traceback.print_exc()
        print(f"{cfg.get('name', prog)}: error: {e}", file=sys.stderr)
        return EXIT_FAILED
    return 0


def write_rows(path: str | Path, columns: list[str], rows: list[list[Any]]) -> None:
    """Writes a CSV whose floats round-trip exactly (``repr``)."""
    import csv

    with Path(path).open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(columns)
        for r in rows:
            w.writerow([repr(x) if isinstance(x, float) else x for x in r])

"""The wind federate: replays a wind record into the federation.

Publishes :data:`~awe_grid.helics.common.WIND_KEY` (a vector of the record's gate
speeds in m/s, one per gate, in the record's gate order) once per record
interval ``tau``: at ``t = k tau`` the averages of record row
``record_start + k``, for ``intervals`` intervals. Run by the federation
runner as ``python -m awe_grid.helics.wind --config FILE.json``.

Configuration keys: ``name``, ``broker_port``, ``core_type``, ``record``
(wide CSV), ``record_start``, ``intervals``, ``tau`` (s, the record's
interval) and ``settled`` (the settled volt-watt loop: each interval's
speeds are published :data:`~awe_grid.helics.common.WIND_AHEAD_S` before
it, the first in initializing mode).
"""

from __future__ import annotations

import sys
from typing import Any

from ..record import read_record
from .common import UNITS, WIND_AHEAD_S, WIND_KEY, ahead_steps, federate_main, time_steps, value_federate


def run(cfg: dict[str, Any]) -> None:
    """Runs the wind federate to its last interval (see the module documentation)."""
    import helics as h

    rec = read_record(cfg["record"])
    start, n, tau = int(cfg["record_start"]), int(cfg["intervals"]), float(cfg["tau"])
    if start + n > len(rec):
        raise RuntimeError(f"wind record {rec.path} has {len(rec)} intervals; {start} + {n} are needed")
    settled = bool(cfg.get("settled"))
    offset = tau - WIND_AHEAD_S if settled else 0.0
    with value_federate(cfg, period_s=tau, waits_for_sources=False, offset_s=offset) as fed:
        pub = h.helicsFederateRegisterGlobalPublication(fed, WIND_KEY, h.HELICS_DATA_TYPE_VECTOR, UNITS[WIND_KEY])
        steps = ahead_steps(fed, cfg["name"], n, tau) if settled else (k for k, _ in time_steps(fed, cfg["name"], n, tau))
        for k in steps:
            h.helicsPublicationPublishVector(pub, [float(x) for x in rec.speeds[start + k]])


def main(argv: list[str] | None = None) -> int:
    """``python -m awe_grid.helics.wind --config FILE.json``."""
    return federate_main("awe_grid.helics.wind", run, argv)


if __name__ == "__main__":
    sys.exit(main())

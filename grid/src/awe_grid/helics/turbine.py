"""The turbine federate: the AweTurbine FMU (over fmpy, through
:class:`awe_grid.fmu.TurbineInstance`) as a HELICS value federate.

Subscribes to :data:`~awe_grid.helics.common.WIND_KEY` (the 18 gate speeds, m/s)
and publishes, every communication step ``step_s`` at ``t = n step_s``, the
FMU's outputs after its step ``[t, t + step_s]``, that is over the step that
starts at ``t``:

- :data:`~awe_grid.helics.common.NET_POWER_KEY`: ``net_power`` in kW (positive =
  generation, ``p1 - p2 - p3``);
- :data:`~awe_grid.helics.common.ALTITUDE_KEY`: ``altitude`` in m;
- :data:`~awe_grid.helics.common.ENERGY_KEY`: ``energy`` in kWh, cumulative at the
  end of the step.

It also writes those values, step by step, to its own CSV (``out``), the
turbine side of the results. Run by the federation runner as
``python -m awe_grid.helics.turbine --config FILE.json``.

Configuration keys: ``name``, ``broker_port``, ``core_type``, ``fmu``,
``scalars`` (the FMU's scalar parameters, resolved and checked by the runner
with :func:`awe_grid.turbine.turbine_scalars`), ``tau``, ``step_s``,
``steps``, ``out``, and ``volt_watt`` (a bool): with it the turbine
subscribes to :data:`~awe_grid.helics.common.EXPORT_LIMIT_KEY` and, from its
second step on, sets the FMU's ``export_limit`` to the cap the grid published
one step earlier (the loop turbine -> grid -> controller -> turbine closes
one step later, as mosaik's time-shifted connection does).
"""

from __future__ import annotations

import math
import sys
from typing import Any

from ..fmu import GATES, FmuDescription, TurbineInstance
from .common import (
    ALTITUDE_KEY,
    ENERGY_KEY,
    EXPORT_LIMIT_KEY,
    NET_POWER_KEY,
    UNITS,
    WIND_KEY,
    federate_main,
    finite,
    read_input,
    subscribe,
    time_steps,
    value_federate,
    write_rows,
)

#: Columns of the turbine federate's CSV.
COLUMNS = ["time_s", "interval", "net_power_kw", "altitude_m", "energy_kwh", "hub_wind_m_s", "curtailed_kw"]


def run(cfg: dict[str, Any]) -> None:
    """Runs the turbine federate for ``steps`` steps (see the module documentation)."""
    import helics as h

    step, n, tau = float(cfg["step_s"]), int(cfg["steps"]), float(cfg["tau"])
    per = int(round(tau / step))  # checked by the runner: step divides tau
    desc = FmuDescription(cfg["fmu"])
    rows: list[list[Any]] = []
    inst = TurbineInstance(desc, cfg["name"], cfg["scalars"], start_time=0.0)
    try:
        with value_federate(cfg, period_s=step, waits_for_sources=True) as fed:
            wind = subscribe(fed, WIND_KEY)
            cap = subscribe(fed, EXPORT_LIMIT_KEY) if cfg.get("volt_watt") else None
            pubs = {
                key: h.helicsFederateRegisterGlobalPublication(fed, key, h.HELICS_DATA_TYPE_DOUBLE, UNITS[key])
                for key in (NET_POWER_KEY, ALTITUDE_KEY, ENERGY_KEY)
            }
            for i, t in time_steps(fed, cfg["name"], n, step):
                k = i // per
                speeds = read_input(wind, WIND_KEY, t, k * tau, vector=True)
                if len(speeds) != GATES or not all(math.isfinite(x) for x in speeds):
                    raise RuntimeError(f"{WIND_KEY} at t = {t:g} s is {speeds}: expected {GATES} finite speeds (m/s)")
                inst.set_wind(speeds)
                if cap is not None and i > 0:
                    # published at t - step + offset, delivered (and stamped) at this grant
                    inst.set_export_limit(read_input(cap, EXPORT_LIMIT_KEY, t, t))
                inst.do_step(step)
                out = inst.outputs()
                net = finite(out["net_power"], f"net_power at t = {t:g} s")
                alt = finite(out["altitude"], f"altitude at t = {t:g} s")
                energy = finite(out["energy"], f"energy at t = {t:g} s")
                h.helicsPublicationPublishDouble(pubs[NET_POWER_KEY], net)
                h.helicsPublicationPublishDouble(pubs[ALTITUDE_KEY], alt)
                h.helicsPublicationPublishDouble(pubs[ENERGY_KEY], energy)
                rows.append([t, k, net, alt, energy, float(out["hub_wind"]), float(out["curtailed_power"])])
    finally:
        inst.free()
        desc.cleanup()
        write_rows(cfg["out"], COLUMNS, rows)


def main(argv: list[str] | None = None) -> int:
    """``python -m awe_grid.helics.turbine --config FILE.json``."""
    return federate_main("awe_grid.helics.turbine", run, argv)


if __name__ == "__main__":
    sys.exit(main())

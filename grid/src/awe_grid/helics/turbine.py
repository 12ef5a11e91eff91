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
``steps``, ``out``, ``volt_watt`` (a bool) and ``settled`` (a bool). With
``volt_watt`` the turbine subscribes to
:data:`~awe_grid.helics.common.EXPORT_LIMIT_KEY`. In the next-interval loop
it sets, from its second step on, the FMU's ``export_limit`` to the cap the
grid published one step earlier (the loop turbine -> grid -> controller ->
turbine closes one step later, as mosaik's time-shifted connection does).
In the settled loop (``settled``) it flies each step with no cap first,
then, while the grid iterates at that time, flies it again under each
trial cap the grid publishes (:class:`awe_grid.turbine.SettlingTurbine`;
iterative time requests, :func:`~awe_grid.helics.common.request_iteration`);
what it publishes and records last at a time is the committed step.
"""

from __future__ import annotations

import math
import sys
from typing import Any

from ..fmu import GATES, FmuDescription, TurbineInstance
from ..turbine import SettlingTurbine
from . import common
from .common import ALTITUDE_KEY, ENERGY_KEY, EXPORT_LIMIT_KEY, NET_POWER_KEY, UNITS, WIND_KEY

#: Columns of the turbine federate's CSV.
COLUMNS = ["time_s", "interval", "net_power_kw", "altitude_m", "energy_kwh", "hub_wind_m_s", "curtailed_kw"]


def run(cfg: dict[str, Any]) -> None:
    """Runs the turbine federate for ``steps`` steps (see the module documentation)."""
    import helics as h

    step, n, tau = float(cfg["step_s"]), int(cfg["steps"]), float(cfg["tau"])
    per = int(round(tau / step))  # checked by the runner: step divides tau
    settled = bool(cfg.get("settled"))
    desc = FmuDescription(cfg["fmu"])
    rows: list[list[Any]] = []
    make = lambda cap: TurbineInstance(desc, cfg["name"], cfg["scalars"], 0.0, cap)  # noqa: E731
    inst: Any = SettlingTurbine(make, tau, step) if settled else make(None)
    try:
        with common.value_federate(cfg, period_s=step, waits_for_sources=not settled) as fed:
            wind = common.subscribe(fed, WIND_KEY)
            cap = common.subscribe(fed, EXPORT_LIMIT_KEY) if cfg.get("volt_watt") else None
            pubs = {
                key: h.helicsFederateRegisterGlobalPublication(fed, key, h.HELICS_DATA_TYPE_DOUBLE, UNITS[key])
                for key in (NET_POWER_KEY, ALTITUDE_KEY, ENERGY_KEY)
            }

            def publish(out: dict[str, float], t: float) -> list[float]:
                values = [common.finite(out[name], f"{name} at t = {t:g} s") for name in ("net_power", "altitude", "energy")]
                for key, x in zip((NET_POWER_KEY, ALTITUDE_KEY, ENERGY_KEY), values):
                    h.helicsPublicationPublishDouble(pubs[key], x)
                return values

            for i, t in common.federate_steps(fed, cfg["name"], n, step, settled):
                k = i // per
                speeds = common.read_input(wind, WIND_KEY, t, k * tau, vector=True)
                if len(speeds) != GATES or not all(math.isfinite(x) for x in speeds):
                    raise RuntimeError(f"{WIND_KEY} at t = {t:g} s is {speeds}: expected {GATES} finite speeds (m/s)")
                if settled:
                    out = inst.step(speeds)
                    net, alt, energy = publish(out, t)
                    # the grid's trial caps, until it has settled (then no new cap: the next step)
                    while common.request_iteration(fed, t, t + step, last=i == n - 1):
                        if not h.helicsInputIsUpdated(cap):
                            raise common.FederationAborted(f"iterating at t = {t:g} s with no new {EXPORT_LIMIT_KEY}")
                        out = inst.retry(common.read_input(cap, EXPORT_LIMIT_KEY, t, t))
                        net, alt, energy = publish(out, t)
                else:
                    inst.set_wind(speeds)
                    if cap is not None and i > 0:
                        # published at t - step + offset, delivered (and stamped) at this grant
                        inst.set_export_limit(common.read_input(cap, EXPORT_LIMIT_KEY, t, t))
                    inst.do_step(step)
                    out = inst.outputs()
                    net, alt, energy = publish(out, t)
                rows.append([t, k, net, alt, energy, float(out["hub_wind"]), float(out["curtailed_power"])])
    finally:
        inst.free()
        desc.cleanup()
        common.write_rows(cfg["out"], COLUMNS, rows)


def main(argv: list[str] | None = None) -> int:
    """``python -m awe_grid.helics.turbine --config FILE.json``."""
    return common.federate_main("awe_grid.helics.turbine", run, argv)


if __name__ == "__main__":
    sys.exit(main())

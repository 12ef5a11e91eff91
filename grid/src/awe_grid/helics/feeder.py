"""The grid federate: the example's pandapower feeder, solved every step.

The same network as the mosaik example (:func:`awe_grid.network.cigre_lv_feeder`:
pandapower's CIGRE LV network, household loads from the daily profile of
:mod:`awe_grid.households`, industrial and commercial loads off) with the
turbine as a static generator (``sgen``) at ``bus``. It subscribes to
:data:`~awe_grid.helics.common.NET_POWER_KEY` in kW (the publication's own unit,
so the value arrives unconverted, bit for bit), and at every step
``t = n step_s`` sets the sgen to that power (MW = kW / 1000, positive =
generation), the households to their demand at ``t``, runs the power flow
and records the sgen's power, the bus voltage and power, and the feeder's
import to its CSV (``out``). Run by the federation runner as
``python -m awe_grid.helics.feeder --config FILE.json``.

Configuration keys: ``name``, ``broker_port``, ``core_type``, ``bus`` (bus
name), ``step_s``, ``steps``, ``start_hour`` (local hour of ``t = 0`` for the
household profile), ``out``.
"""

from __future__ import annotations

import sys
from typing import Any

from ..households import H0_SUMMER_WEEKDAY, household_load
from ..network import cigre_lv_feeder
from .common import NET_POWER_KEY, federate_main, finite, read_input, subscribe, time_steps, value_federate, write_rows

#: Columns of the grid federate's CSV.
COLUMNS = [
    "time_s",
    "net_power_kw",
    "sgen_p_mw",
    "bus_vm_pu",
    "bus_p_mw",
    "bus_load_mw",
    "households_mw",
    "feeder_import_mw",
]


def run(cfg: dict[str, Any]) -> None:
    """Runs the grid federate for ``steps`` steps (see the module documentation)."""
    import pandapower as pp

    step, n, hour0 = float(cfg["step_s"]), int(cfg["steps"]), float(cfg["start_hour"])
    feeder = cigre_lv_feeder(cfg["bus"])
    net = feeder.net
    sgen = pp.create_sgen(net, feeder.bus, p_mw=0.0, q_mvar=0.0, name="AweTurbine")
    loads = [pp.create_load(net, hs.bus, p_mw=0.0, q_mvar=0.0, name=f"Household {j}") for j, hs in enumerate(feeder.houses)]
    at_bus = [ld for ld, hs in zip(loads, feeder.houses) if hs.bus == feeder.bus]
    rows: list[list[Any]] = []
    try:
        with value_federate(cfg, period_s=step, waits_for_sources=True) as fed:
            power = subscribe(fed, NET_POWER_KEY)
            for _, t in time_steps(fed, cfg["name"], n, step):
                p_kw = finite(read_input(power, NET_POWER_KEY, t, t), f"{NET_POWER_KEY} at t = {t:g} s")
                net.sgen.at[sgen, "p_mw"] = p_kw / 1000.0
                for ld, hs in zip(loads, feeder.houses):
                    p, q = household_load(hs.p_peak_mw, hs.q_peak_mvar, H0_SUMMER_WEEKDAY, hour0 + t / 3600.0)
                    net.load.at[ld, "p_mw"] = p
                    net.load.at[ld, "q_mvar"] = q
                try:
                    pp.runpp(net, numba=False)  # numba is not installed; say so instead of warning every step
                except Exception as e:  # pandapower's LoadflowNotConverged and friends
                    raise RuntimeError(
                        f"power flow at t = {t:g} s failed (turbine {p_kw!r} kW at {feeder.bus_name}, "
                        f"households {float(net.load['p_mw'].sum()) * 1000.0:.6g} kW): {e}"
                    ) from e
                vm = finite(float(net.res_bus.at[feeder.bus, "vm_pu"]), f"voltage at {feeder.bus_name}, t = {t:g} s")
                rows.append([
                    t,
                    p_kw,
                    float(net.res_sgen.at[sgen, "p_mw"]),
                    vm,
                    float(net.res_bus.at[feeder.bus, "p_mw"]),
                    float(sum(net.load.at[ld, "p_mw"] for ld in at_bus)),
                    float(net.res_load["p_mw"].loc[loads].sum()),
                    float(net.res_ext_grid["p_mw"].sum()),
                ])  # fmt: skip
    finally:
        write_rows(cfg["out"], COLUMNS, rows)


def main(argv: list[str] | None = None) -> int:
    """``python -m awe_grid.helics.feeder --config FILE.json``."""
    return federate_main("awe_grid.helics.feeder", run, argv)


if __name__ == "__main__":
    sys.exit(main())

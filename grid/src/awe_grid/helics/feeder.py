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
household profile), ``out``, ``feeder`` (``cigre_lv`` or ``weak``) and
``volt_watt`` (``{"p_rated_kw": ..., "points": [[V, f], ...]}`` or null):
with it, the grid runs the volt-watt controller of
:class:`awe_grid.voltwatt.VoltWatt` on the turbine bus's voltage after each
power flow and publishes the cap as
:data:`~awe_grid.helics.common.EXPORT_LIMIT_KEY` (kW) for the turbine's
next step. With ``"timing": "settled"`` (and ``"tau"``) the grid instead
settles the cap at each planning epoch (:class:`awe_grid.voltwatt.SettledCap`):
it solves the power flow with each trial power the turbine publishes at
that time, publishes the next trial cap while the search goes on, and
records the committed one (between epochs: one power flow, the
interval's cap), with its ``settle_iterations`` and ``settle_residual_kw``.
"""

from __future__ import annotations

import sys
from typing import Any

from ..households import H0_SUMMER_WEEKDAY, household_load
from ..network import feeder_of
from ..voltwatt import NO_CAP_KW, SettledCap, VoltWatt, VoltWattCurve
from . import common
from .common import EXPORT_LIMIT_KEY, LOOP_OFFSET_S, NET_POWER_KEY, UNITS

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
    "export_limit_kw",
]
#: Added in the settled volt-watt loop: power flows run at the step, and the
#: curve at the committed voltage minus the cap flown (kW).
SETTLED_COLUMNS = ["settle_iterations", "settle_residual_kw"]


def run(cfg: dict[str, Any]) -> None:
    """Runs the grid federate for ``steps`` steps (see the module documentation)."""
    import pandapower as pp

    step, n, hour0 = float(cfg["step_s"]), int(cfg["steps"]), float(cfg["start_hour"])
    feeder = feeder_of(cfg.get("feeder", "cigre_lv"), cfg["bus"])
    vw_cfg = cfg.get("volt_watt")
    vw = VoltWatt(float(vw_cfg["p_rated_kw"]), VoltWattCurve(tuple(map(tuple, vw_cfg["points"])))) if vw_cfg else None
    net = feeder.net
    sgen = pp.create_sgen(net, feeder.bus, p_mw=0.0, q_mvar=0.0, name="AweTurbine")
    loads = [pp.create_load(net, hs.bus, p_mw=0.0, q_mvar=0.0, name=f"Household {j}") for j, hs in enumerate(feeder.houses)]
    at_bus = [ld for ld, hs in zip(loads, feeder.houses) if hs.bus == feeder.bus]
    rows: list[list[Any]] = []
    settled = vw is not None and vw_cfg.get("timing") == "settled"
    tau = float(vw_cfg["tau"]) if settled else 0.0
    try:
        offset = LOOP_OFFSET_S if vw is not None and not settled else 0.0
        with common.value_federate(cfg, period_s=step, waits_for_sources=vw is None, offset_s=offset) as fed:
            power = common.subscribe(fed, NET_POWER_KEY)
            cap_pub = None
            if vw is not None:
                import helics as h

                cap_pub = h.helicsFederateRegisterGlobalPublication(
                    fed, EXPORT_LIMIT_KEY, h.HELICS_DATA_TYPE_DOUBLE, UNITS[EXPORT_LIMIT_KEY]
                )

            def solve(t: float, at: float) -> tuple[float, float]:
                """The power flow with the turbine's power published at ``at``: (kW, the bus's p.u.)."""
                p_kw = common.finite(common.read_input(power, NET_POWER_KEY, at, at), f"{NET_POWER_KEY} at t = {t:g} s")
                net.sgen.at[sgen, "p_mw"] = p_kw / 1000.0
                try:
                    pp.runpp(net, numba=False)  # numba is not installed; say so instead of warning every step
                except Exception as e:  # pandapower's LoadflowNotConverged and friends
                    raise RuntimeError(
                        f"power flow at t = {t:g} s failed (turbine {p_kw!r} kW at {feeder.bus_name}, "
                        f"households {float(net.load['p_mw'].sum()) * 1000.0:.6g} kW): {e}"
                    ) from e
                vm = common.finite(float(net.res_bus.at[feeder.bus, "vm_pu"]), f"voltage at {feeder.bus_name}, t = {t:g} s")
                return p_kw, vm

            in_effect = NO_CAP_KW
            for i, t in common.federate_steps(fed, cfg["name"], n, step, settled, offset):
                for ld, hs in zip(loads, feeder.houses):
                    p, q = household_load(hs.p_peak_mw, hs.q_peak_mvar, H0_SUMMER_WEEKDAY, hour0 + t / 3600.0)
                    net.load.at[ld, "p_mw"] = p
                    net.load.at[ld, "q_mvar"] = q
                extra: list[Any] = []
                if settled:
                    assert vw is not None and cap_pub is not None
                    search = SettledCap(vw) if abs(t / tau - round(t / tau)) <= 1e-9 else None
                    while True:
                        common.await_update(fed, power, NET_POWER_KEY, t, t + step)  # the turbine's (next) trial
                        p_kw, vm = solve(t, t)
                        if search is None:
                            extra = [1, vw.cap_kw(vm) - min(in_effect, vw.p_rated_kw)]
                            break
                        search.observe(vm)
                        if search.done:
                            in_effect = search.cap_kw
                            extra = [search.iterations, search.residual_kw]
                            break
                        h.helicsPublicationPublishDouble(cap_pub, search.trial)
                    cap = in_effect
                else:
                    # (HELICS stamps an update with the grant that delivers it: t + offset.)
                    p_kw, vm = solve(t, t + offset)
                    cap = NO_CAP_KW if vw is None else vw.cap_kw(vm)
                    if cap_pub is not None:
                        h.helicsPublicationPublishDouble(cap_pub, cap)
                rows.append([
                    t,
                    p_kw,
                    float(net.res_sgen.at[sgen, "p_mw"]),
                    vm,
                    float(net.res_bus.at[feeder.bus, "p_mw"]),
                    float(sum(net.load.at[ld, "p_mw"] for ld in at_bus)),
                    float(net.res_load["p_mw"].loc[loads].sum()),
                    float(net.res_ext_grid["p_mw"].sum()),
                    cap,
                    *extra,
                ])  # fmt: skip
                if settled and i < n - 1 and common.request_iteration(fed, t, t + step):
                    raise common.FederationAborted(f"a new {NET_POWER_KEY} at t = {t:g} s after the settled cap")
    finally:
        common.write_rows(cfg["out"], COLUMNS + (SETTLED_COLUMNS if settled else []), rows)


def main(argv: list[str] | None = None) -> int:
    """``python -m awe_grid.helics.feeder --config FILE.json``."""
    return common.federate_main("awe_grid.helics.feeder", run, argv)


if __name__ == "__main__":
    sys.exit(main())

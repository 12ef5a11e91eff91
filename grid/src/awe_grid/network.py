"""The example grid: pandapower's CIGRE LV network with the turbine's bus and
the residential household loads, shared by the mosaik scenario
(:mod:`awe_grid.mosaik.scenario`) and the HELICS grid federate
(:mod:`awe_grid.helics.feeder`) so both solve the same feeder.

The network is ``pandapower.networks.create_cigre_network_lv``; every CIGRE
load is switched off: the six residential ones (``Load R1``, ``R11``,
``R15`` .. ``R18``) are replaced by household loads following the daily
profile of :mod:`awe_grid.households` (each CIGRE ``p_mw`` / ``q_mvar`` taken
as the peak), the industrial and commercial ones stay off, so the external
grid's power is the residential feeder's import from the upstream grid.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from .errors import ConfigError

#: The bus of the turbine in the examples: residential, no load of its own.
DEFAULT_BUS = "Bus R14"


@dataclass(frozen=True)
class House:
    """One residential load of the feeder: its bus index and peak demand."""

    bus: int
    p_peak_mw: float
    q_peak_mvar: float


@dataclass
class Feeder:
    """The CIGRE LV network (loads off), the turbine's bus and the houses."""

    net: Any  # pandapowerNet
    bus_name: str
    bus: int  # index in net.bus
    houses: list[House]


def cigre_lv_feeder(bus: str = DEFAULT_BUS) -> Feeder:
    """Builds the example feeder with the turbine's bus ``bus`` (by name).

    Raises
    ------
    ConfigError
        When the network has no bus of that name (the message lists them).
    """
    import pandapower.networks as pn

    net = pn.create_cigre_network_lv()
    buses = {name: idx for idx, name in net.bus["name"].items()}
    if bus not in buses:
        raise ConfigError(f"no bus named {bus!r} in the CIGRE LV network; buses: {', '.join(buses)}")
    residential = net.load[net.load["name"].str.startswith("Load R")]
    houses = [House(int(r.bus), float(r.p_mw), float(r.q_mvar)) for r in residential.itertuples()]
    net.load["in_service"] = False  # replaced by the household profiles (residential) or off (I, C)
    return Feeder(net=net, bus_name=bus, bus=int(buses[bus]), houses=houses)

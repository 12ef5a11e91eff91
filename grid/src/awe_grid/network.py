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

#: The feeders of the examples: the CIGRE LV network as it is, and a weak one
#: (:func:`weak_feeder`) where the turbine alone lifts its bus above 1.06 p.u.
FEEDERS = ("cigre_lv", "weak")

#: The weak feeder's service cable from ``DEFAULT_BUS`` to the turbine's own
#: bus: pandapower's standard type and length (km).
WEAK_CABLE = ("NAYY 4x120 SE", 0.5)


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


def weak_feeder(bus: str = DEFAULT_BUS) -> Feeder:
    """The example feeder with the turbine at the end of a long service
    cable: a new bus ``Bus AWE`` joined to ``bus`` by :data:`WEAK_CABLE`
    (500 m of NAYY 4x120 SE, 0.225 + 0.08j ohm/km). At the turbine's rated
    100.05 kW and no household load its voltage rises to 1.121 p.u., above
    the volt-watt curve's knee of 1.06 p.u.: the cable's resistance, the
    CIGRE feeder's own (``Bus R14`` sits behind 105 m of 0.822 ohm/km
    cable) and the transformer's impedance all carry the export back
    upstream. The household loads pull it down in the evening.
    """
    import pandapower as pp

    f = cigre_lv_feeder(bus)
    vn = float(f.net.bus.at[f.bus, "vn_kv"])
    awe = pp.create_bus(f.net, vn_kv=vn, name="Bus AWE")
    std, km = WEAK_CABLE
    pp.create_line(f.net, f.bus, awe, length_km=km, std_type=std, name="Line R14-AWE")
    return Feeder(net=f.net, bus_name="Bus AWE", bus=int(awe), houses=f.houses)


def feeder_of(kind: str, bus: str = DEFAULT_BUS) -> Feeder:
    """The feeder ``kind`` (one of :data:`FEEDERS`) with the turbine at ``bus``
    (for ``weak``: at the end of the cable from ``bus``)."""
    if kind == "cigre_lv":
        return cigre_lv_feeder(bus)
    if kind == "weak":
        return weak_feeder(bus)
    raise ConfigError(f"feeder {kind!r}: use one of {', '.join(FEEDERS)}")

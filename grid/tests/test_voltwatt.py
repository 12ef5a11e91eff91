"""Volt-watt curtailment (METHOD.md 14) in both worlds: the curve against
hand-computed points, the weak feeder's voltage rise, the loop lowering the
time above 1.06 p.u., and mosaik and HELICS agreeing on the scenario."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from awe_grid.errors import ConfigError
from awe_grid.voltwatt import IEEE1547_POINTS, NO_CAP_KW, VoltWatt, VoltWattCurve, measures, rated_power_kw

# The record's second day: its windy morning lifts the weak feeder's bus
# above 1.06 p.u. for hours, gradually, so that the controller already caps
# the interval of the highest voltage (on the first day that voltage comes
# in the first windy interval, before the controller has seen one).
HOURS = 24
START = 48
# Three power flows per planning interval: the cap the controller sends
# after the second reaches the FMU before the interval's end, where the FMU
# samples it for the next interval (with a step of tau it would arrive one
# interval later).
STEP = 600


def test_the_ieee_1547_curve_at_hand_computed_points():
    c = VoltWattCurve()
    assert c.points == IEEE1547_POINTS and c.knee_pu == 1.06
    # f = 1 up to 1.06, then 1 - 0.8 (V - 1.06) / 0.04 = 1 - 20 (V - 1.06), 0.2 from 1.10 on
    for v, f in [(0.9, 1.0), (1.0, 1.0), (1.06, 1.0), (1.07, 0.8), (1.08, 0.6), (1.09, 0.4), (1.10, 0.2), (1.3, 0.2)]:
        assert c.factor(v) == pytest.approx(f, abs=1e-12), v
    # P_rated of METHOD.md 2's model: k1 v_r^3 = 0.0579 * 12^3 = 100.0512 kW
    p_rated = rated_power_kw({"k1": 0.0579, "v_r": 12.0, "v_cap": 17.0}.__getitem__, {})
    assert p_rated == pytest.approx(100.0512, abs=1e-12)
    assert VoltWatt(p_rated).cap_kw(1.08) == pytest.approx(60.03072, abs=1e-9)
    # below v_r a v_cap bounds the speeds: k1 v_cap^3
    assert rated_power_kw(lambda n: 0.0, {"k1": 0.1, "v_r": 12.0, "v_cap": 10.0}) == pytest.approx(100.0)


def test_curve_points_are_configurable_and_checked():
    c = VoltWattCurve(((1.03, 1.0), (1.05, 0.5), (1.08, 0.0)))
    assert c.factor(1.04) == pytest.approx(0.75) and c.factor(1.065) == pytest.approx(0.25) and c.factor(1.2) == 0.0
    for bad, message in [
        (((1.06, 1.0),), "at least two points"),
        (((1.06, 1.0), (1.06, 0.2)), "above the previous"),
        (((1.06, 1.0), (1.10, 1.5)), "must lie in [0, 1]"),
        (((float("nan"), 1.0), (1.10, 0.2)), "finite"),
    ]:
        with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
            VoltWattCurve(bad)
    with pytest.raises(ConfigError, match="P_rated"):
        VoltWatt(0.0)
    with pytest.raises(ConfigError, match="power_table"):
        rated_power_kw(lambda n: 1.0, {"power_table": "t.csv"})


def test_the_weak_feeder_lifts_the_turbine_bus_above_the_knee_at_rated_power():
    import pandapower as pp

    from awe_grid.network import cigre_lv_feeder, weak_feeder

    def rise(feeder):
        pp.create_sgen(feeder.net, feeder.bus, p_mw=0.1000512)
        pp.runpp(feeder.net, numba=False)
        return float(feeder.net.res_bus.at[feeder.bus, "vm_pu"])

    weak, plain = rise(weak_feeder()), rise(cigre_lv_feeder())
    assert weak > 1.06 and weak > plain + 0.02, (weak, plain)


def test_measures_of_a_run():
    rows = [
        {"turbine_net_kw": 40.0, "curtailed_kw": 0.0, "bus_vm_pu": 1.05},
        {"turbine_net_kw": 80.0, "curtailed_kw": 10.0, "bus_vm_pu": 1.08},
        {"turbine_net_kw": 20.0, "curtailed_kw": 30.0, "bus_vm_pu": 1.07},
    ]
    m = measures(rows, 1800.0)
    assert m["exported_kwh"] == pytest.approx(70.0) and m["curtailed_kwh"] == pytest.approx(20.0)
    assert m["max_bus_vm_pu"] == 1.08 and m["steps_above_knee"] == 2 and m["hours_above_knee"] == 1.0
    assert m["excess_pu_h"] == pytest.approx(0.5 * (0.02 + 0.01))


@pytest.fixture(scope="module")
def three_ways(tmp_path_factory, fmu_path, record_path):
    """The scenario's three runs in mosaik, and the cap-aware one in HELICS."""
    from awe_grid.helics.federation import FederationConfig
    from awe_grid.helics.scenario import run_scenario as run_helics
    from awe_grid.mosaik.voltwatt_scenario import run as run_mosaik

    out = tmp_path_factory.mktemp("volt_watt")
    result = run_mosaik(out=out / "mosaik", hours=HOURS, step=STEP, fmu=fmu_path, record=record_path, record_start=START)
    mosaik = {mode: pd.read_csv(out / "mosaik" / mode / "results.csv") for mode in result}
    config = FederationConfig(
        out=out / "helics", hours=HOURS, step_s=STEP, fmu=fmu_path, record=record_path, feeder="weak",
        volt_watt="aware", record_start=START,
    )  # fmt: skip
    run_helics(config, figure=False)
    return result, mosaik, pd.read_csv(out / "helics" / "results.csv"), out


def test_volt_watt_lowers_the_time_above_the_knee_and_the_highest_voltage(three_ways):
    result, runs, _, out = three_ways
    off = result["off"]
    assert off["steps_above_knee"] > 0, "the scenario should lift the bus above 1.06 p.u. without volt-watt"
    assert np.all(runs["off"]["export_limit_kw"] == NO_CAP_KW) and off["curtailed_kwh"] == 0.0
    for mode in ("blind", "aware"):
        m = result[mode]
        assert m["hours_above_knee"] < off["hours_above_knee"], mode
        assert m["excess_pu_h"] < off["excess_pu_h"], mode
        assert m["max_bus_vm_pu"] < off["max_bus_vm_pu"], mode
        assert m["curtailed_kwh"] > 0.0 and m["exported_kwh"] < off["exported_kwh"], mode
        df = runs[mode]
        # the cap sent is the curve at the step's voltage
        want = [VoltWatt(100.0512).cap_kw(v) for v in df["bus_vm_pu"]]
        np.testing.assert_allclose(df["export_limit_kw"], want, rtol=1e-12)
    assert (out / "mosaik" / "volt_watt.png").stat().st_size > 10_000
    assert (out / "mosaik" / "volt_watt.json").is_file()


def test_mosaik_and_helics_agree_on_the_volt_watt_loop(three_ways):
    _, runs, helics, _ = three_ways
    m = runs["aware"]
    assert len(m) == len(helics) == HOURS * 3600 // STEP
    # the same FMU, feeder, controller and timing: the power flow's own
    # convergence tolerance (1e-8 MVA in pandapower) bounds what could differ
    for col in ("bus_vm_pu", "export_limit_kw", "curtailed_kw", "turbine_net_kw", "turbine_energy_kwh", "turbine_altitude_m"):
        np.testing.assert_allclose(helics[col], m[col], rtol=1e-9, atol=1e-9, err_msg=col)

"""Volt-watt curtailment (METHOD.md 14) in both worlds: the curve against
hand-computed points, the settled cap's search against the closed-form
fixed point of a linear feeder, the turbine flown again from saved FMU
states against a direct flight, the weak feeder's voltage rise, the loop
lowering the highest voltage and the time above 1.06 p.u., the fixed point
at every epoch, and mosaik and HELICS agreeing on the scenario."""

from __future__ import annotations

import json

import numpy as np
import pandas as pd
import pytest

from awe_grid.errors import ConfigError
from awe_grid.voltwatt import (
    IEEE1547_POINTS,
    NO_CAP_KW,
    SETTLE_TOL_KW,
    SETTLE_WIDTH_KW,
    SettledCap,
    VoltWatt,
    VoltWattCurve,
    measures,
    rated_power_kw,
)

# The record's first day: its first windy interval after a calm start lifts
# the weak feeder's bus to its highest voltage of the two days, which the
# next-interval loop cannot cap (its cap comes from a calm interval's power
# flow); the settled loop caps it.
HOURS = 24
START = 0
# Three power flows per planning interval (the next-interval loop: the cap
# the controller sends after the second reaches the FMU before the
# interval's end, where the FMU samples it for the next interval).
STEP = 600
TAU = 1800
P_RATED = 100.0512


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


def _settle(v_of_cap, vw=VoltWatt(P_RATED)):
    """Runs the search against a feeder ``v_of_cap(c)``; returns it and the trials."""
    s, trials = SettledCap(vw), []
    while not s.done:
        trials.append(s.trial)
        s.observe(v_of_cap(min(s.trial, P_RATED)))
    return s, trials


@pytest.mark.parametrize("p_gen, v0, slope", [(90.0, 1.0, 0.0012), (95.0, 0.99, 0.004), (80.0, 1.01, 0.0009)])
def test_the_settled_cap_is_the_fixed_point_of_a_linear_feeder(p_gen, v0, slope):
    # V(c) = v0 + slope min(P_gen, c); on the curve's slope, c = P_r (1 - 20 (V - 1.06)):
    # the fixed point c* = P_r (1 - 20 (v0 - 1.06)) / (1 + 20 P_r slope), below P_gen here
    want = P_RATED * (1 - 20 * (v0 - 1.06)) / (1 + 20 * P_RATED * slope)
    assert want < p_gen and v0 + slope * want > 1.06
    s, trials = _settle(lambda c: v0 + slope * min(p_gen, c))
    assert trials[0] == NO_CAP_KW and s.iterations == len(trials) < 20
    # the residual's tolerance, and the curve's slope (2000 kW/p.u.) times the feeder's
    # slope turns it into at most this much of cap
    assert abs(s.residual_kw) <= SETTLE_TOL_KW
    assert s.cap_kw == pytest.approx(want, abs=SETTLE_TOL_KW)
    # the simple iteration c <- g(c) does not settle where 20 P_r slope > 1: it oscillates
    if 20 * P_RATED * slope > 1:
        c = P_RATED
        for _ in range(50):
            c = VoltWatt(P_RATED).cap_kw(v0 + slope * min(p_gen, c))
        assert abs(c - want) > 1.0


def test_no_cap_binds_below_the_knee_and_the_search_ends_at_once():
    s, trials = _settle(lambda c: 1.0 + 0.0005 * min(90.0, c))  # 1.045 p.u. at full power
    assert trials == [NO_CAP_KW] and s.done and s.cap_kw == P_RATED and s.residual_kw == 0.0
    with pytest.raises(RuntimeError, match="already committed"):
        s.observe(1.0)


def test_a_curve_that_jumps_across_the_cap_commits_its_lower_end():
    # a cap-aware planner that climbs (90 kW) for a cap above 70 kW and stays (40 kW) below:
    # below 70 the curve allows full power, above it less than the cap: no fixed point
    s, trials = _settle(lambda c: 1.0 + 0.0012 * (min(90.0, c) if c > 70.0 else min(40.0, c)))
    assert 70.0 - SETTLE_WIDTH_KW <= s.cap_kw <= 70.0
    # the last trial is the committed one, and the curve allows it (g(c) >= c)
    assert trials[-1] == s.cap_kw and s.residual_kw > 1.0


def _flight(fmu_path, record_path, step, caps, tries):
    """Flies six intervals of the record under the interval caps ``caps``:
    with ``tries``, a SettlingTurbine trying each epoch's cap after the
    ``tries`` others; without, a plain instance whose export_limit is set
    to the next interval's cap before the step that ends at its epoch (and
    at initialization for the first). Returns every step's outputs."""
    from awe_grid.fmu import FmuDescription, TurbineInstance
    from awe_grid.record import read_record
    from awe_grid.turbine import SettlingTurbine, turbine_scalars

    desc = FmuDescription(fmu_path)
    rec = read_record(record_path)
    scalars = turbine_scalars(desc, {"sensor": "remote", "controller": "expected_energy"}, rec)
    make = lambda cap: TurbineInstance(desc, "settle-test", scalars, 0.0, cap)  # noqa: E731
    per, outs = TAU // step, []
    if tries is None:
        inst = make(caps[0])
        for i in range(len(caps) * per):
            if (i + 1) % per == 0 and (i + 1) // per < len(caps):
                inst.set_export_limit(caps[(i + 1) // per])
            inst.set_wind(rec.speeds[i // per])
            inst.do_step(step)
            outs.append(inst.outputs())
        inst.free()
    else:
        turbine = SettlingTurbine(make, TAU, step)
        for i in range(len(caps) * per):
            out = turbine.step([float(x) for x in rec.speeds[i // per]])
            if i % per == 0:
                for c in tries + [caps[i // per]]:
                    out = turbine.retry(c)
            outs.append(out)
        if per > 1:
            turbine.step([float(x) for x in rec.speeds[len(caps)]])
            turbine.step([float(x) for x in rec.speeds[len(caps)]])  # within the interval: its cap is held
            with pytest.raises(RuntimeError, match="only at a planning epoch"):
                turbine.retry(50.0)
        turbine.free()
    desc.cleanup()
    return outs


@pytest.mark.parametrize("step", [600, 1800])
def test_a_turbine_flown_again_from_saved_states_equals_a_direct_flight(fmu_path, record_path, step):
    # the wind of the record's first hours lifts P_gen above these caps
    caps = [30.0, NO_CAP_KW, 20.0, 45.0, 5.0, 60.0]
    direct = _flight(fmu_path, record_path, step, caps, None)
    again = _flight(fmu_path, record_path, step, caps, [10.0, 90.0])
    assert len(direct) == len(again) == len(caps) * TAU // step
    assert any(o["curtailed_power"] > 0 for o in direct)
    per = TAU // step
    for j, (a, b) in enumerate(zip(direct, again)):
        if (j + 1) % per == 0:
            # a step that reaches an epoch was first flown with no cap: its planned_altitude
            # is that trial's plan; the committed plan is the altitude the next interval flies
            a, b = dict(a), dict(b)
            if j + 1 < len(direct):
                assert a["planned_altitude"] == again[j + 1]["altitude"], f"step {j}"
            del a["planned_altitude"], b["planned_altitude"]
        assert a == b, f"step {j}"  # bit for bit: the same FMU calls from the same states


@pytest.fixture(scope="module")
def scenario(tmp_path_factory, fmu_path, record_path):
    """The scenario's five runs in mosaik (the record's first day), and the
    settled and next-interval cap-aware runs in HELICS."""
    from awe_grid.helics.federation import FederationConfig
    from awe_grid.helics.scenario import run_scenario as run_helics
    from awe_grid.mosaik.voltwatt_scenario import run as run_mosaik

    out = tmp_path_factory.mktemp("volt_watt")
    result = run_mosaik(out=out / "mosaik", hours=HOURS, step=STEP, fmu=fmu_path, record=record_path, record_start=START)
    mosaik = {mode: pd.read_csv(out / "mosaik" / mode / "results.csv") for mode in result}
    helics = {}
    for timing in ("settled", "next"):
        config = FederationConfig(
            out=out / "helics" / timing, hours=HOURS, step_s=STEP, fmu=fmu_path, record=record_path, feeder="weak",
            volt_watt="aware", volt_watt_timing=timing, record_start=START,
        )  # fmt: skip
        run_helics(config, figure=False)
        helics[timing] = pd.read_csv(out / "helics" / timing / "results.csv")
    return result, mosaik, helics, out


def test_volt_watt_lowers_the_highest_voltage_and_the_time_above_the_knee(scenario):
    result, runs, _, out = scenario
    off = result["off"]
    assert off["steps_above_knee"] > 0, "the scenario should lift the bus above 1.06 p.u. without volt-watt"
    assert np.all(runs["off"]["export_limit_kw"] == NO_CAP_KW) and off["curtailed_kwh"] == 0.0
    for mode in ("blind", "aware", "blind_next", "aware_next"):
        m = result[mode]
        assert m["hours_above_knee"] < off["hours_above_knee"], mode
        assert m["excess_pu_h"] < off["excess_pu_h"], mode
        assert m["curtailed_kwh"] > 0.0 and m["exported_kwh"] < off["exported_kwh"], mode
    for mode in ("blind", "aware"):
        # the settled loop caps the first windy interval too, which the next-interval one cannot
        assert result[mode]["max_bus_vm_pu"] < off["max_bus_vm_pu"], mode
        assert result[mode]["max_bus_vm_pu"] < result[f"{mode}_next"]["max_bus_vm_pu"], mode
        assert result[mode]["power_flows"] > len(runs[mode]) and result[mode]["max_iterations"] > 1, mode
    for mode in ("blind_next", "aware_next"):
        # the cap sent is the curve at the step's voltage
        df = runs[mode]
        want = [VoltWatt(P_RATED).cap_kw(v) for v in df["bus_vm_pu"]]
        np.testing.assert_allclose(df["export_limit_kw"], want, rtol=1e-12)
    assert (out / "mosaik" / "volt_watt.png").stat().st_size > 10_000
    # volt_watt.json holds each run's measures as its results.csv gives them
    written = json.loads((out / "mosaik" / "volt_watt.json").read_text())
    assert set(written) == set(result)
    knee = VoltWattCurve().knee_pu
    for mode, df in runs.items():
        for key, value in measures(df.to_dict("records"), float(STEP), knee).items():
            assert written[mode][key] == pytest.approx(value, rel=1e-12, abs=1e-12), (mode, key)


def test_the_settled_cap_is_the_curve_at_the_voltage_it_produces_at_every_epoch(scenario):
    _, runs, _, _ = scenario
    vw = VoltWatt(P_RATED)
    for mode in ("blind", "aware"):
        df = runs[mode]
        epoch = (df["time_s"] % TAU) == 0
        curve = np.array([vw.cap_kw(v) for v in df["bus_vm_pu"]])
        cap = df["export_limit_kw"].to_numpy()
        # the residual reported is the curve at the committed voltage minus the cap flown
        np.testing.assert_allclose(df["settle_residual_kw"], curve - cap, rtol=0, atol=1e-9)
        assert np.all((cap >= 0.2 * P_RATED) & (cap <= P_RATED)), mode
        resid = (curve - cap)[epoch]
        # the curve allows the committed cap (g >= c) at every epoch; it equals it within the
        # tolerance unless the cap-aware planner's gate jumps across it (then the search
        # closes on the jump: a bracket of SETTLE_WIDTH_KW around the cap)
        assert np.all(resid >= -SETTLE_TOL_KW), mode
        settled = np.abs(resid) <= SETTLE_TOL_KW
        if mode == "blind":
            assert settled.all(), df[epoch][~settled]
        else:
            # a jump needs the planner to change its gate within the bracket: the exception
            assert settled.mean() > 0.9, df[epoch][~settled]
        # where the curve curtails, the search ran more than the first trial
        assert np.all(df["settle_iterations"][epoch & (cap < P_RATED)] >= 2), mode
        # between epochs the FMU holds the interval's cap: one power flow, the epoch's cap
        held = df["export_limit_kw"].where(epoch).ffill()
        np.testing.assert_array_equal(df["export_limit_kw"], held)
        assert np.all(df["settle_iterations"][~epoch] == 1), mode
        # and the FMU flies under it at every step: its net power (p1 less the
        # hold and move powers, p1 = min(P_gen, cap)) never exceeds the cap
        # (1e-9 kW: the outputs' rounding), and it curtails only at the cap
        net = df["turbine_net_kw"].to_numpy()
        assert np.all(net <= cap + 1e-9), mode
        assert (df["curtailed_kw"] > 0).any(), mode


def test_mosaik_and_helics_agree_on_the_volt_watt_loop(scenario):
    _, runs, helics, _ = scenario
    for timing, mode in (("settled", "aware"), ("next", "aware_next")):
        m, hx = runs[mode], helics[timing]
        assert len(m) == len(hx) == HOURS * 3600 // STEP
        # the same FMU, feeder, controller, search and timing: the power flow's own
        # convergence tolerance (1e-8 MVA in pandapower) bounds what could differ
        cols = ["bus_vm_pu", "export_limit_kw", "curtailed_kw", "turbine_net_kw", "turbine_energy_kwh",
                "turbine_altitude_m"] + (["settle_iterations", "settle_residual_kw"] if timing == "settled" else [])  # fmt: skip
        for col in cols:
            np.testing.assert_allclose(hx[col], m[col], rtol=1e-9, atol=1e-9, err_msg=f"{timing}: {col}")


def test_a_bad_volt_watt_timing_is_refused_before_anything_starts(tmp_path, nothing_starts, fmu_path, record_path):
    from awe_grid.helics.federation import FederationConfig
    from awe_grid.mosaik.scenario import run_scenario

    with pytest.raises(ConfigError, match="volt_watt_timing 'soon': use one of settled, next"):
        run_scenario(out=tmp_path / "m", hours=1, step=600, feeder="weak", volt_watt="aware", volt_watt_timing="soon",
                     fmu=fmu_path, record=record_path)  # fmt: skip
    config = FederationConfig(out=tmp_path / "h", hours=1, fmu=fmu_path, record=record_path, feeder="weak",
                              volt_watt="blind", volt_watt_timing="soon")  # fmt: skip
    with pytest.raises(ConfigError, match="volt_watt_timing = 'soon': use one of settled, next"):
        config.validate()
    assert not (tmp_path / "m").exists() and not (tmp_path / "h").exists()


def test_with_steps_of_tau_the_settled_cap_holds_at_every_step_in_both_worlds(tmp_path, fmu_path, record_path):
    """Every step an epoch (a step of tau): the cap of every step is the curve at its
    voltage, and the two worlds agree; the hours of the first windy morning."""
    from awe_grid.helics.federation import FederationConfig
    from awe_grid.helics.scenario import run_scenario as run_helics
    from awe_grid.mosaik.scenario import run_scenario as run_mosaik

    run_mosaik(out=tmp_path / "m", hours=8, step=TAU, feeder="weak", volt_watt="blind", fmu=fmu_path,
               record=record_path, figure=False)  # fmt: skip
    run_helics(FederationConfig(out=tmp_path / "h", hours=8, step_s=TAU, fmu=fmu_path, record=record_path,
                                feeder="weak", volt_watt="blind"), figure=False)  # fmt: skip
    m, hx = pd.read_csv(tmp_path / "m" / "results.csv"), pd.read_csv(tmp_path / "h" / "results.csv")
    vw = VoltWatt(P_RATED)
    curve = np.array([vw.cap_kw(v) for v in m["bus_vm_pu"]])
    assert len(m) == 16 and (m["export_limit_kw"] < P_RATED).any() and (m["settle_iterations"] > 1).any()
    np.testing.assert_allclose(m["export_limit_kw"], curve, rtol=0, atol=SETTLE_TOL_KW)
    for col in ("bus_vm_pu", "export_limit_kw", "curtailed_kw", "turbine_net_kw", "turbine_energy_kwh",
                "settle_iterations", "settle_residual_kw"):  # fmt: skip
        np.testing.assert_allclose(hx[col], m[col], rtol=1e-9, atol=1e-9, err_msg=col)

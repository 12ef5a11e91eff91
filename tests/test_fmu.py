"""The AweTurbine FMU through fmpy, as a user imports it (style of the
Reference FMUs' tests/test_targets.py): validation, held inputs, step-size
invariance, ramp convergence, FMU state, and errors that raise with the FMU's
own message while fresh instances keep working."""

import zipfile
from pathlib import Path

import numpy as np
import pytest
from awe.fmu import simulate_fmu
from fmpy.fmi1 import FMICallException
from fmpy.validation import validate_fmu

from fmuhelp import (
    commit_date,
    generation_date,
    undated,
    GATES,
    HEIGHTS,
    INTERVAL_OUTPUTS,
    ROOT,
    TAU,
    LogCollector,
    inputs,
    per_interval,
    run,
    state_continues_exactly,
    synthetic_wind,
    zigzag_setpoint,
)

K1, K2, K3, V_R = 0.0579, 0.09, 1.08, 12.0


def test_validate_fmu(fmu):
    assert validate_fmu(fmu) == []


def test_packed_model_description_is_the_committed_one(fmu):
    with zipfile.ZipFile(fmu) as z:
        names = set(z.namelist())
        packed = z.read("modelDescription.xml").decode()
    assert {"modelDescription.xml", "binaries/linux64/AweTurbine.so", "documentation/index.html"} <= names
    # the committed description, plus the date of the commit it was built from
    assert undated(packed) == (ROOT / "modelDescription" / "modelDescription.xml").read_text()
    assert generation_date(packed) == commit_date(), "packaged at another commit: run scripts/package-fmu"


def test_interface(model_description):
    md = model_description
    cs = md.coSimulation
    assert cs.modelIdentifier == "AweTurbine"
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.canNotUseMemoryManagementFunctions and not cs.canInterpolateInputs
    de = md.defaultExperiment
    assert (float(de.startTime), float(de.stopTime), float(de.stepSize)) == (0.0, 62 * 86400.0, 1800.0)
    by_name = {v.name: v for v in md.modelVariables}
    for i in range(GATES):
        w = by_name[f"wind[{i + 1}]"]
        # discrete: fmpy's Input holds the value between samples
        assert (w.causality, w.variability, w.unit) == ("input", "discrete", "m/s")
        assert float(by_name[f"gate_height[{i + 1}]"].start) == HEIGHTS[i]
    assert all(v.description for v in md.modelVariables)
    assert {u.name for u in md.unitDefinitions} >= {"m", "m/s", "kW", "kWh", "km/min"}
    assert [c.name for c in md.logCategories] == ["logEvents", "logStatusWarning", "logStatusError"]


def expected_power(wind, setpoint):
    """METHOD.md section 2 for an external schedule (moves from h_start = 150 m)."""
    gates = np.searchsorted(HEIGHTS, setpoint)
    v = wind[np.arange(len(gates)), gates]
    u = np.diff(np.concatenate([[HEIGHTS[0]], HEIGHTS[gates]])) / 1000.0
    vg = np.minimum(v, V_R)
    return K1 * vg**3 - K2 * v**2 - K3 * v**2 * np.abs(u), HEIGHTS[gates]


def test_external_step_motion_is_the_interval_power_model(fmu):
    wind = synthetic_wind(96)
    sp = zigzag_setpoint(96)
    r = per_interval(run(fmu, wind, sp))
    want, alt = expected_power(wind, sp)
    assert np.array_equal(r["altitude"], alt)
    np.testing.assert_allclose(r["net_power"], want, rtol=1e-12, atol=1e-12)
    np.testing.assert_allclose(r["energy"][-1], want.sum() * TAU / 3600.0, rtol=1e-12)
    assert np.array_equal(r["interval"], np.arange(96))


@pytest.mark.parametrize("controller", [1, 2])
def test_step_sizes_1800_600_60_give_identical_interval_results(fmu, controller):
    wind = synthetic_wind(4 * 48)
    sp = zigzag_setpoint(4 * 48)
    sv = {"controller": controller, "sensor": 3}
    base = per_interval(run(fmu, wind, sp, 1800.0, sv))
    for step in [600.0, 60.0]:
        r = per_interval(run(fmu, wind, sp, step, sv))
        assert len(r) == len(base)
        for name in INTERVAL_OUTPUTS + ["planned_altitude"]:
            assert np.array_equal(r[name], base[name]), (step, name)
        np.testing.assert_allclose(r["energy"], base["energy"], rtol=1e-12)


def test_ramp_converges_as_the_step_shrinks(fmu):
    wind = synthetic_wind(2 * 48)
    sp = zigzag_setpoint(2 * 48)
    step_energy = run(fmu, wind, sp, 1800.0)["energy"][-1]
    energies = {h: run(fmu, wind, sp, h, {"motion": 2})["energy"][-1] for h in [1800.0, 600.0, 60.0, 10.0, 2.0]}
    ref = energies[2.0]
    errs = [abs(energies[h] - ref) for h in [1800.0, 600.0, 60.0, 10.0]]
    assert errs[0] > errs[1] > errs[2] > errs[3]
    assert errs[3] < 1e-5 * abs(ref)
    # how far ramp is from step motion (reported in docs/guide/fmu.md)
    print(f"ramp vs step season energy: {(ref - step_energy) / abs(step_energy):+.4%}")


def test_internal_controller_runs_within_the_rate_limit(fmu):
    wind = synthetic_wind(96)
    out = INTERVAL_OUTPUTS + ["energy", "planned_altitude"] + [f"forecast_mean[{i}]" for i in (1, 9, 18)]
    out += [f"forecast_std[{i}]" for i in (1, 9, 18)] + [f"reading[{i}]" for i in (1, 18)] + ["observed[18]"]
    r = per_interval(run(fmu, wind, None, 600.0, {"controller": 2, "sensor": 2}, output=out))
    moves = np.abs(np.diff(np.concatenate([[150.0], r["altitude"]])))
    assert moves.max() <= 300.0 + 1e-9 and r["moves"][-1] > 0
    for name in out:
        assert np.all(np.isfinite(r[name].astype(float))), name
    assert r["altitude"][0] == 150.0  # launch interval flies h_start
    # the planned altitude at the end of interval k is flown in interval k+1
    assert np.array_equal(r["planned_altitude"][:-1], r["altitude"][1:])
    assert np.all(r["forecast_std[1]"] >= 0)


def test_state_get_set_and_serialize_mid_season_continue_exactly(slave):
    wind = synthetic_wind(40)
    sp = zigzag_setpoint(40)
    a = slave("a")
    a.init({"sensor": 3})
    for k in range(20):
        a.interval(wind[k], sp[k], step=600.0)
    # mid-interval too: a third of interval 20
    a.set_wind(wind[20], sp[20])
    a.step(600.0)

    def rest(s):
        out = [tuple(s.get(n) for n in INTERVAL_OUTPUTS + ["energy"])]
        s.step(600.0)
        s.step(600.0)
        out.append(tuple(s.get(n) for n in INTERVAL_OUTPUTS + ["energy"]))
        for k in range(21, 40):
            out.append(s.interval(wind[k], sp[k], step=600.0))
        return out

    state_continues_exactly(a, slave("b"), rest, 20 * TAU + 600.0)


def test_serialized_state_continues_through_simulate_fmu(fmu, slave):
    wind = synthetic_wind(30)
    sp = zigzag_setpoint(30)
    full = per_interval(run(fmu, wind, sp, 600.0))
    a = slave("a")
    a.init()
    for k in range(12):
        a.interval(wind[k], sp[k], step=600.0)
    blob = a.fmu.serializeFMUstate(a.fmu.getFMUstate())
    sig = inputs(wind, sp)
    r = simulate_fmu(
        fmu,
        start_time=12 * TAU,
        stop_time=30 * TAU,
        output_interval=600.0,
        input=sig,
        fmu_state=blob,
        output=INTERVAL_OUTPUTS + ["energy"],
    )
    r = per_interval(r, start=12 * TAU)
    for name in INTERVAL_OUTPUTS + ["energy"]:
        assert np.array_equal(r[name], full[name][12:]), name


@pytest.mark.parametrize("bad", [-1.0, np.nan, np.inf])
def test_bad_wind_input_raises_with_the_fmu_message_then_a_fresh_instance_works(fmu, bad):
    wind = synthetic_wind(10)
    wind[4, 7] = bad
    log = LogCollector()
    with pytest.raises(FMICallException) as e:
        run(fmu, wind)
    assert "fmi2SetReal" in str(e.value)
    assert "wind[8]" in log.text() and "wind speed must be finite and >= 0" in log.text()
    ok = run(fmu, synthetic_wind(10))
    assert np.isfinite(ok["energy"][-1])


def test_setpoint_outside_bounds_and_bad_parameters_raise(fmu):
    wind = synthetic_wind(6)
    sp = zigzag_setpoint(6)
    sp[3] = 1500.0
    log = LogCollector()
    with pytest.raises(FMICallException):
        run(fmu, wind, sp)
    assert "altitude_setpoint = 1500 m lies outside [h_min, h_max] = [150, 1000] m" in log.text()
    for sv, needle in [
        ({"h_min": 900.0, "h_max": 800.0}, "h_min"),
        ({"r_max": 0.0}, "r_max"),
        ({"gate_height[3]": 100.0}, "gate_height[3]"),
        ({"sigma_ht": 5.0}, "positive semidefinite"),
    ]:
        log = LogCollector()
        with pytest.raises(FMICallException) as e:
            run(fmu, wind, start_values=sv)
        assert "fmi2ExitInitializationMode" in str(e.value)
        assert needle in log.text(), log.text()
    assert np.isfinite(run(fmu, wind)["energy"][-1])


def test_illegal_calls_raise_with_the_fmu_message_then_a_fresh_instance_works(slave):
    a = slave("a")
    with pytest.raises(FMICallException) as e:
        a.step(60.0)  # before initialization
    assert "fmi2DoStep" in str(e.value)
    assert "fmi2DoStep: Illegal call sequence" in a.log.text()
    with pytest.raises(FMICallException):
        a.fmu.exitInitializationMode()  # the error terminated the instance
    a.fmu.reset()
    a.init()
    a.step(60.0)
    with pytest.raises(FMICallException):
        a.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=60.0)  # wrong time
    assert "currentCommunicationPoint = 0 but the FMU is at t = 60" in a.log.text()
    b = slave("b")
    b.init()
    b.step(60.0)
    assert b.get("altitude") == 150.0
    with pytest.raises(FMICallException):
        b.fmu.setDebugLogging(True, ["100%s"])  # the `%` survives the importer's vsnprintf
    assert "unknown log category `100%s`" in b.log.text()

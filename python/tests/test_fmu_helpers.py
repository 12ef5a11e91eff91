"""awe.fmu: the FMUs shipped in the package, the fmpy input table of a record,
and simulate() against awe.run for FMI 2 and FMI 3 and every controller:
the FMU and the season simulator are independent paths through the
planner (fmpy stepping an FMU instance vs the planner's own loop), so
their net power must agree to the bit."""

import zipfile

import numpy as np
import pandas as pd
import pytest

import awe
import awe.fmu


@pytest.fixture(scope="module")
def ten_days():
    """The first 10 days of the embedded season (480 intervals): every
    controller in a few seconds."""
    rec = awe.read_record()
    return awe.Record.from_arrays(rec.times[:480], rec.gates_m, rec.speeds[:480])


@pytest.mark.parametrize("version, fmi", [(2, "2.0"), (3, "3.0")])
def test_path_returns_the_fmus_in_the_package(version, fmi):
    p = awe.fmu.path(version)
    assert p.is_file() and p.parent.name == "fmus" and p.parent.parent.name == "awe"
    with zipfile.ZipFile(p) as z:
        md = z.read("modelDescription.xml").decode()
    assert f'fmiVersion="{fmi}"' in md
    assert f'version="{awe.__version__}"' in md  # the FMU of this package's version


def test_path_names_a_bad_version():
    with pytest.raises(ValueError, match=r"version=4: expected 2 \(FMI 2.0\) or 3 \(FMI 3.0\)"):
        awe.fmu.path(4)


def test_input_table_holds_the_record_wind(ten_days):
    t2 = awe.fmu.input_table(ten_days, version=2)
    assert t2.dtype.names == ("time",) + tuple(f"wind[{i + 1}]" for i in range(18))
    assert np.array_equal(t2["time"], 1800.0 * np.arange(480))
    assert np.array_equal(np.column_stack([t2[f"wind[{i + 1}]"] for i in range(18)]), ten_days.speeds)
    t3 = awe.fmu.input_table(ten_days, version=3, setpoint=np.full(480, 500.0))
    assert t3.dtype.names == ("time", "wind", "altitude_setpoint") and np.array_equal(t3["wind"], ten_days.speeds)
    with pytest.raises(ValueError, match=r"setpoint has shape \(3,\); expected one altitude per interval \(480,\)"):
        awe.fmu.input_table(ten_days, setpoint=[1.0, 2.0, 3.0])
    narrow = awe.Record.from_arrays(ten_days.times, ten_days.gates_m[:5], ten_days.speeds[:, :5])
    with pytest.raises(ValueError, match="5 gates, 5 of them within"):
        awe.fmu.input_table(narrow)


CONTROLLERS = [
    ("expected_energy", "multiple", None),
    ("ucb", "single", 0.6),
    ("probability_of_improvement", "remote", None),
]


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("controller, sensor, alpha", CONTROLLERS, ids=[c[0] for c in CONTROLLERS])
def test_simulate_equals_awe_run_internal_controller(ten_days, version, controller, sensor, alpha):
    sim = awe.fmu.simulate(ten_days, version=version, sensor=sensor, controller=controller, alpha=alpha)
    run = awe.run(ten_days, sensor=sensor, objective=controller, alpha=alpha, bootstrap=0).trajectory
    assert len(sim) == len(run) == 480
    assert sim["time"].equals(run["time"])
    assert np.array_equal(sim["altitude_m"], run["altitude_m"])
    assert np.array_equal(sim["net_kw"], run["net_kw"])
    assert np.array_equal(sim["wind_m_s"], run["wind_m_s"])
    assert sim["moves"].iloc[-1] == np.count_nonzero(run["move_km"])


@pytest.mark.parametrize("version", [2, 3])
@pytest.mark.parametrize("forecast", ["memory", "shear", "gpkf"])
def test_simulate_with_a_forecast_equals_awe_run(ten_days, version, forecast):
    sim = awe.fmu.simulate(ten_days, version=version, sensor="single", controller="ee", forecast=forecast)
    run = awe.run(ten_days, sensor="single", objective="ee", forecast=forecast, bootstrap=0).trajectory
    assert np.array_equal(sim["altitude_m"], run["altitude_m"])
    assert np.array_equal(sim["net_kw"], run["net_kw"])
    if forecast != "memory":
        # Given values (fitted on the first 5 days) fly as awe.run flies them.
        fitted = awe.fit_forecast(ten_days, forecast, train_days=5.0)
        sim = awe.fmu.simulate(ten_days, version=version, sensor="single", controller="ee", fitted=fitted)
        run = awe.run(ten_days, sensor="single", objective="ee", fitted=fitted, bootstrap=0).trajectory
        assert np.array_equal(sim["net_kw"], run["net_kw"])


def test_simulate_refuses_bad_fitted_values(ten_days):
    fitted = awe.fit_forecast(ten_days, "gpkf")
    fitted["fit"]["gp_length_height"] = 0.0
    with pytest.raises(ValueError, match=r"`gp_length_height` = 0 must lie within \[0.001, 1e7\]"):
        awe.fmu.simulate(ten_days, controller="ee", fitted=fitted)
    with pytest.raises(ValueError, match="forecast"):
        awe.fmu.simulate(ten_days, controller="ee", forecast="oracle")


@pytest.mark.parametrize("version", [2, 3])
def test_simulate_equals_awe_run_external_setpoint(ten_days, version):
    run = awe.run(ten_days, baseline="omniscient", bootstrap=0).trajectory
    sim = awe.fmu.simulate(ten_days, version=version, controller="external", setpoint=run["altitude_m"])
    assert np.array_equal(sim["altitude_m"], run["altitude_m"])
    assert np.array_equal(sim["net_kw"], run["net_kw"])
    # Energy integrates net power over each 1800 s interval; sums in two orders agree to 1e-12.
    assert sim["energy_kwh"].iloc[-1] == pytest.approx(run["net_kw"].sum() * 0.5, rel=1e-12)


def test_simulate_with_parameters_and_a_finer_step(ten_days):
    # A different horizon and a step of a quarter interval (step motion: the
    # per-interval outputs do not depend on the step).
    params = awe.Params(horizon=2, k3=2.0)
    sim = awe.fmu.simulate(ten_days, version=3, controller="ee", params=params, step=450.0)
    run = awe.run(ten_days, sensor="multiple", objective="ee", params=params, bootstrap=0).trajectory
    assert np.array_equal(sim["net_kw"], run["net_kw"])
    assert isinstance(sim["time"].dtype, pd.DatetimeTZDtype)


def test_simulate_names_bad_arguments(ten_days):
    cases = [
        (dict(controller="mpc"), "controller='mpc': expected one of external, expected_energy, ucb"),
        (dict(controller="ee", sensor="lidar"), "sensor='lidar': expected one of single, multiple, remote"),
        (dict(controller="ucb"), r"the ucb controller needs alpha \(alpha=\)"),
        (dict(controller="external"), "controller='external' flies setpoint="),
        (dict(controller="ee", setpoint=np.full(480, 300.0)), "setpoint= is for controller='external'"),
        (dict(controller="ee", step=700.0), "step=700.0: expected a divisor of tau_s = 1800 s"),
        (dict(controller="ee", step=float("inf")), "step=inf: expected a divisor of tau_s = 1800 s"),
        (dict(controller="ee", version=1), "version=1: expected 2"),
    ]
    for kwargs, words in cases:
        with pytest.raises(ValueError, match=words):
            awe.fmu.simulate(ten_days, **kwargs)


@pytest.mark.parametrize("version", [2, 3])
def test_simulate_fmu_removes_its_folder_when_the_simulation_fails(version, tmp_path, monkeypatch):
    import tempfile

    # every temporary folder of the call (ours and fmpy's) lands here
    scratch = tmp_path / "tmp"
    scratch.mkdir()
    monkeypatch.setattr(tempfile, "tempdir", str(scratch))
    with pytest.raises(Exception):
        # h_max below h_min: refused at the end of initialization
        awe.fmu.simulate_fmu(awe.fmu.path(version=version), stop_time=1800.0,
                             start_values={"h_min": 500.0, "h_max": 200.0})
    assert list(scratch.iterdir()) == []

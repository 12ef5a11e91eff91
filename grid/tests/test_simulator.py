"""The mosaik simulator on its own: any number of turbines, wind from the
record or from another simulator, any step dividing tau, and configuration
errors raised before the simulation starts."""

from __future__ import annotations

import mosaik
import numpy as np
import pandas as pd
import pytest

from awe_grid import ConfigError
from awe_grid.mosaik.scenario import run_scenario

SIM_CONFIG = {
    "AWE": {"python": "awe_grid.mosaik.simulator:AweSim"},
    "Wind": {"python": "awe_grid.mosaik.windsim:WindProfileSim"},
    "Monitor": {"python": "awe_grid.mosaik.monitor:MonitorSim"},
}
# A fixed altitude schedule for the external controller: climbs within r_max.
SETPOINTS = [150, 300, 450, 450, 600, 500]


def world():
    return mosaik.World(SIM_CONFIG, skip_greetings=True)


def run_world(tmp_path, fmu_path, record_path, step, hours=3, n_turbines=1, wind_from_sim=False, **params):
    """A world of turbines on the external controller following SETPOINTS via a
    trajectory file; returns the monitor's table."""
    traj = tmp_path / f"sp_{step}.csv"
    traj.write_text("k,time,altitude_m\n" + "".join(f"{k},t,{a}\n" for k, a in enumerate(SETPOINTS)))
    w = world()
    awe = w.start("AWE", step_size=step, fmu=str(fmu_path))
    kw = dict(controller="external", sensor="remote", setpoints=str(traj), **params)
    if wind_from_sim:
        kw["gate_height"] = list(range(150, 1001, 50))
        turbines = awe.Turbine.create(n_turbines, **kw)
        wind = w.start("Wind", step_size=step).WindProfile(record=str(record_path))
        for t in turbines:
            w.connect(wind, t, "wind")
    else:
        turbines = awe.Turbine.create(n_turbines, record=str(record_path), **kw)
    path = tmp_path / f"mon_{step}_{n_turbines}_{wind_from_sim}.csv"
    mon = w.start("Monitor", step_size=step).Monitor(path=str(path))
    for t in turbines:
        w.connect(t, mon, "P_gen[MW]", "net_power", "energy", "altitude", "interval")
    w.run(until=hours * 3600, print_progress=False)
    return pd.read_csv(path), [t.full_id for t in turbines]


@pytest.mark.parametrize("step", [60, 900, 1800])
def test_any_step_dividing_tau_gives_the_same_energy(tmp_path, fmu_path, record_path, step):
    ref, (rid,) = run_world(tmp_path, fmu_path, record_path, 300)
    df, (tid,) = run_world(tmp_path, fmu_path, record_path, step)
    assert df[f"{tid}.energy"].iloc[-1] == pytest.approx(ref[f"{rid}.energy"].iloc[-1], rel=1e-12)
    # the altitude schedule is followed, one interval per 1800 s
    alt = df.set_index("time_s")[f"{tid}.altitude"]
    for k, a in enumerate(SETPOINTS):
        assert alt.loc[k * 1800] == a


def test_many_turbines_and_wind_from_another_simulator(tmp_path, fmu_path, record_path):
    ref, (rid,) = run_world(tmp_path, fmu_path, record_path, 300)
    df, ids = run_world(tmp_path, fmu_path, record_path, 300, n_turbines=3, wind_from_sim=True)
    assert len(set(ids)) == 3
    for tid in ids:
        assert np.allclose(df[f"{tid}.net_power"], ref[f"{rid}.net_power"], rtol=0, atol=1e-12)
        assert np.allclose(df[f"{tid}.P_gen[MW]"], df[f"{tid}.net_power"] / 1000.0)


# ----- configuration errors, all raised before world.run -----


def test_missing_record_fails_at_creation(fmu_path, tmp_path):
    w = world()
    awe = w.start("AWE", step_size=300, fmu=str(fmu_path))
    with pytest.raises(ConfigError, match="wind record .*nope.csv not found"):
        awe.Turbine(record=str(tmp_path / "nope.csv"))
    w.shutdown()


def test_missing_fmu_fails_at_start(tmp_path):
    w = world()
    with pytest.raises(ConfigError, match="AweTurbine FMU not found .*scripts/package-fmu"):
        w.start("AWE", step_size=300, fmu=str(tmp_path / "none.fmu"))
    w.shutdown()


@pytest.mark.parametrize("step", [420, 7, 3600])
def test_step_not_dividing_tau_fails_at_creation(fmu_path, record_path, step):
    w = world()
    awe = w.start("AWE", step_size=step, fmu=str(fmu_path))
    with pytest.raises(ConfigError, match=rf"mosaik step of {step} s .* does not divide .* tau = 1800 s"):
        awe.Turbine(record=str(record_path))
    w.shutdown()


def test_step_is_checked_against_the_entitys_tau(fmu_path):
    w = world()
    awe = w.start("AWE", step_size=600, fmu=str(fmu_path))
    with pytest.raises(ConfigError, match="does not divide .* tau = 900 s"):
        awe.Turbine(tau=900, controller="external")
    w.shutdown()


def test_unknown_parameter_names_fail(fmu_path, record_path, tmp_path):
    w = world()
    with pytest.raises(ConfigError, match="unknown AweSim simulator parameter.*stepsize"):
        w.start("AWE", stepsize=300, fmu=str(fmu_path))
    awe = w.start("AWE", step_size=300, fmu=str(fmu_path))
    # mosaik itself checks entity parameters against the simulator's META
    with pytest.raises(TypeError, match="h_minimum"):
        awe.Turbine(record=str(record_path), h_minimum=100)
    w.shutdown()
    # the adapter's own check (used by the scenario and by non-mosaik callers)
    with pytest.raises(ConfigError, match="unknown FMU parameter 'h_minimum'.*h_min, h_max"):
        run_scenario(out=tmp_path, hours=1, fmu=fmu_path, record=record_path, turbine_params={"h_minimum": 100})
    # a name that is not a str: named, with the valid ones (once a bare TypeError from `name + "["`)
    with pytest.raises(ConfigError, match=r"FMU parameter name 1 \(int\): expected a str; .*h_min, h_max"):
        run_scenario(out=tmp_path, hours=1, fmu=fmu_path, record=record_path, turbine_params={1: 2})


def test_bad_values_and_conflicts_fail(fmu_path, record_path, tmp_path):
    w = world()
    awe = w.start("AWE", step_size=300, fmu=str(fmu_path))
    with pytest.raises(ConfigError, match="'sensor' = 'radar': not one of single, multiple, remote"):
        awe.Turbine(record=str(record_path), sensor="radar")
    with pytest.raises(ConfigError, match="'h_max' = -1.0 m is below its minimum"):
        awe.Turbine(record=str(record_path), h_max=-1)
    with pytest.raises(ConfigError, match="1800 s intervals but tau = 900 s"):
        awe.Turbine(record=str(record_path), tau=900)
    with pytest.raises(ConfigError, match="either 'record' .* or 'gate_height'"):
        awe.Turbine(record=str(record_path), gate_height=list(range(100, 1000, 50)))
    w.shutdown()


def test_scenario_fails_before_starting_on_bad_configuration(fmu_path, record_path, tmp_path):
    with pytest.raises(ConfigError, match="not found"):
        run_scenario(out=tmp_path, hours=1, fmu=fmu_path, record=tmp_path / "missing.csv")
    with pytest.raises(ConfigError, match="does not divide"):
        run_scenario(out=tmp_path, hours=1.4, step=420, fmu=fmu_path, record=record_path, controller="trajectory")
    with pytest.raises(ConfigError, match="no bus named 'Bus X'"):
        run_scenario(out=tmp_path, hours=1, fmu=fmu_path, record=record_path, bus="Bus X", controller="trajectory")
    assert not (tmp_path / "results.csv").exists()


def test_runs_as_a_separate_process(tmp_path, fmu_path, record_path):
    import sys

    cfg = {
        "AWE": {"cmd": f"{sys.executable} -m awe_grid.mosaik %(addr)s"},
        "Monitor": {"python": "awe_grid.mosaik.monitor:MonitorSim"},
    }
    w = mosaik.World(cfg, skip_greetings=True)
    awe = w.start("AWE", step_size=300, fmu=str(fmu_path))
    t = awe.Turbine(record=str(record_path), sensor="remote", controller="expected_energy")
    mon = w.start("Monitor", step_size=300).Monitor(path=str(tmp_path / "m.csv"))
    w.connect(t, mon, "energy", "P_gen[MW]")
    w.run(until=3600, print_progress=False)
    df = pd.read_csv(tmp_path / "m.csv")
    assert df[f"{t.full_id}.energy"].iloc[-1] == pytest.approx(df[f"{t.full_id}.P_gen[MW]"].sum() * 1000 * 300 / 3600)

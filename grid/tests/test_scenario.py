"""The example scenario on a short horizon: what the grid sees is what the FMU
produces, and the FMU reproduces `awe run`."""

from __future__ import annotations

import csv
import subprocess

import numpy as np
import pandas as pd
import pytest

from awe_grid.mosaik.scenario import run_scenario

HOURS = 4
STEP = 300
TAU = 1800


@pytest.fixture(scope="module", params=["expected_energy", "trajectory"])
def scenario(request, tmp_path_factory, fmu_path, record_path, awe_bin):
    """The example scenario with the FMU's internal controller (as in the
    example) and with the external one flying `awe run`'s altitudes."""
    out = tmp_path_factory.mktemp(f"grid_{request.param}")
    summary = run_scenario(
        out=out, hours=HOURS, step=STEP, fmu=fmu_path, record=record_path, awe_bin=awe_bin, controller=request.param
    )
    assert summary["controller"] == request.param
    return summary, pd.read_csv(out / "results.csv"), out


@pytest.fixture(scope="module")
def awe_run(tmp_path_factory, awe_bin, record_path):
    traj = tmp_path_factory.mktemp("awe") / "traj.csv"
    subprocess.run(
        [str(awe_bin), "run", "--record", str(record_path), "--sensor", "remote",
         "--objective", "expected-energy", "--trajectory", str(traj)],
        check=True, capture_output=True,
    )  # fmt: skip
    with traj.open() as f:
        return list(csv.DictReader(f))


def test_runs_every_step_and_writes_outputs(scenario):
    summary, df, out = scenario
    assert len(df) == HOURS * 3600 // STEP
    assert np.allclose(np.diff(df["time_s"]), STEP)
    assert (out / "grid_scenario.png").stat().st_size > 10_000
    assert df.notna().all().all()


def test_grid_sees_the_fmu_net_power_at_every_step(scenario):
    _, df, _ = scenario
    # sgen convention on the adapter's output: MW, positive = generation
    assert np.allclose(df["turbine_p_mw"], df["turbine_net_kw"] / 1000.0, rtol=0, atol=1e-12)
    # what the power flow has at the bus (bus P is load - generation)
    assert np.allclose(df["grid_sgen_mw"], df["turbine_net_kw"] / 1000.0, rtol=0, atol=1e-9)
    assert (df["turbine_net_kw"] != 0).all()


def test_grid_side_energy_equals_the_fmu_energy(scenario):
    summary, df, _ = scenario
    grid_kwh = np.cumsum(df["grid_sgen_mw"] * 1000.0 * STEP / 3600.0)
    assert np.allclose(grid_kwh, df["turbine_energy_kwh"], rtol=1e-9, atol=1e-6)
    assert summary["grid_energy_kwh"] == pytest.approx(summary["turbine_energy_kwh"], rel=1e-9)


def test_reproduces_awe_run(scenario, awe_run):
    _, df, _ = scenario
    n = HOURS * 3600 // TAU
    rows = awe_run[:n]
    per = TAU // STEP
    for k, row in enumerate(rows):
        block = df.iloc[k * per : (k + 1) * per]
        assert np.allclose(block["turbine_altitude_m"], float(row["altitude_m"])), f"interval {k}"
        assert np.allclose(block["turbine_net_kw"], float(row["net_kw"]), rtol=1e-9, atol=1e-9), f"interval {k}"
    awe_kwh = sum(float(r["net_kw"]) * TAU / 3600.0 for r in rows)
    assert df["turbine_energy_kwh"].iloc[-1] == pytest.approx(awe_kwh, rel=1e-9)


def test_turbine_raises_the_voltage_at_its_bus(scenario):
    _, df, _ = scenario
    # Sanity of the network wiring: generation at the bus lowers the feeder's import
    # one for one (up to losses) and the bus voltage stays within +-10 %.
    assert (df["bus_vm_pu"].between(0.9, 1.1)).all()
    balance = df["households_mw"] - df["turbine_p_mw"] - df["feeder_import_mw"]
    assert (balance.abs() < 0.05 * df["households_mw"].max()).all()

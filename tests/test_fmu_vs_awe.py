"""The FMU against the season simulator (`awe run`) on the default record:
the project's cross-check "season simulator vs FMU through fmpy (step
motion): every altitude, energy 1e-9 relative" (DESIGN.md).

The wind comes from `planner/data/default_record.csv`, the file the planner
embeds as its default record; `awe run --trajectory` writes rows
k,time,altitude_m,move_km,wind_m_s,p1_kw,p2_kw,p3_kw,net_kw."""

import numpy as np
import pytest

from fmuhelp import HEIGHTS, ROOT, TAU, assert_rel, per_interval, record_wind, run, trajectory

RECORD = ROOT / "planner" / "data" / "default_record.csv"


@pytest.fixture(scope="session")
def default_record():
    """The default record's wind at the 18 operating gates (intervals x 18)."""
    return record_wind(RECORD)


@pytest.mark.parametrize(
    "args",
    [
        ["--sensor", "multiple", "--objective", "expected-energy"],
        ["--sensor", "remote", "--objective", "ucb", "--alpha", "0.8"],
        ["--baseline", "omniscient"],
        ["--baseline", "fixed-best"],
    ],
    ids=lambda a: "-".join(a).replace("--", ""),
)
def test_external_mode_reproduces_awe_run_power(fmu, awe, default_record, tmp_path, args):
    wind = default_record
    t = trajectory(awe, tmp_path, *args)
    assert len(t["k"]) == len(wind)
    np.testing.assert_array_equal(t["wind_m_s"], wind[np.arange(len(wind)), np.searchsorted(HEIGHTS, t["altitude_m"])])
    # A fixed altitude is flown from the first interval with no climb
    # (METHOD.md section 7): launch there.
    sv = {"h_start": float(t["altitude_m"][0])} if "fixed-best" in args else {}
    r = per_interval(run(fmu, wind, t["altitude_m"], TAU, {"controller": 1, **sv}))
    assert np.array_equal(r["altitude"], t["altitude_m"])
    for fmu_name, awe_name in [("net_power", "net_kw"), ("p1", "p1_kw"), ("p2", "p2_kw"), ("p3", "p3_kw")]:
        assert_rel(r[fmu_name], t[awe_name])
    assert_rel(r["move"], t["move_km"])
    assert_rel(r["energy"][-1], t["net_kw"].sum() * TAU / 3600.0)


@pytest.mark.parametrize(
    "sensor, objective, controller",
    [
        ("multiple", ["--objective", "expected-energy"], 2),
        ("single", ["--objective", "ucb", "--alpha", "0.6"], 3),
        ("remote", ["--objective", "probability-of-improvement"], 4),
    ],
)
def test_internal_controller_matches_awe_run(fmu, awe, default_record, tmp_path, sensor, objective, controller):
    wind = default_record
    t = trajectory(awe, tmp_path, "--sensor", sensor, *objective)
    sensors = {"single": 1, "multiple": 2, "remote": 3}
    sv = {"controller": controller, "sensor": sensors[sensor]}
    if "ucb" in objective:
        sv["alpha"] = 0.6
    r = per_interval(run(fmu, wind, None, TAU, sv))
    assert np.array_equal(r["altitude"], t["altitude_m"]), "altitudes differ"
    assert_rel(r["net_power"], t["net_kw"])
    assert_rel(r["energy"][-1], t["net_kw"].sum() * TAU / 3600.0)
    assert r["moves"][-1] == np.count_nonzero(t["move_km"])

"""The forecasts of METHOD.md 13 through both FMUs: with `forecast = gpkf`
(or `shear`) and the values `awe fit` prints as parameters, the internal
planner flies `awe run --forecast gpkf` (or `shear`; and `memory`, 11.3) on
the default record bit for bit, FMI 2.0 and 3.0 alike; a GP-KF filter saved mid-season (get,
set, serialize) continues exactly; bad fitted values are refused with a
logged message naming the parameter and its limit."""

import json
import subprocess

import numpy as np
import pytest

from fmuhelp import GATES, ROOT, TAU, record_wind, state_continues_exactly

RECORD = ROOT / "planner" / "data" / "default_record.csv"
OUTPUTS = ("altitude", "p1", "net_power", "hub_wind", "forecast_mean[1]", "forecast_std[18]")
FORECAST = {"persistence": 1, "memory": 2, "shear": 3, "gpkf": 4}
KERNEL = {"exponential": 1, "squared_exponential": 2}


@pytest.fixture(scope="module")
def wind():
    return record_wind(RECORD)


def fit(awe, forecast):
    """`awe fit --forecast FORECAST --json` on the default record."""
    return json.loads(subprocess.run([awe, "fit", "--forecast", forecast, "--json"], check=True,
                                     capture_output=True, text=True).stdout)


def parameters(fitted):
    """The FMU's parameters for the fitted values (named as `awe fit`'s `[fit]`
    table; FMI 2.0 names, the climatology one element per gate)."""
    sv = {"forecast": FORECAST[fitted["forecast"]]}
    if fitted["forecast"] == "memory":
        return sv
    f = fitted["fit"]
    if fitted["forecast"] == "shear":
        sv.update({k: f[k] for k in ("shear_exponent", "sigma_hh", "sigma_ht", "sigma_tt")})
    else:
        assert len(f["climatology"]) == GATES
        sv.update({f"climatology[{i + 1}]": m for i, m in enumerate(f["climatology"])})
        sv.update({k: f[k] for k in ("gp_variance", "gp_length_height", "gp_length_time", "gp_noise")})
        sv["gp_kernel"] = KERNEL[f["gp_kernel"]]
    return sv


def fmi3(sv):
    """The same parameters under their FMI 3.0 names (arrays whole)."""
    out = {k: v for k, v in sv.items() if not k.startswith("climatology[")}
    if "climatology[1]" in sv:
        out["climatology"] = [sv[f"climatology[{i + 1}]"] for i in range(GATES)]
    return out


def get(s, name):
    """An output by its FMI 2.0 name from either slave."""
    if hasattr(s, "set_wind") or "[" not in name:
        return s.get(name)
    base, i = name[:-1].split("[")
    return s.get(base)[int(i) - 1]


def fly(s, wind, sv, init=True):
    """Flies `wind` (per interval: the OUTPUTS, exact floats)."""
    if init:
        s.init(sv)
    out = []
    for row in wind:
        if hasattr(s, "set_wind"):
            s.set_wind(row)
        else:
            s.set("wind", [float(x) for x in row])
        s.step(TAU)
        out.append(tuple(get(s, n) for n in OUTPUTS))
    return np.array(out)


def awe_trajectory(awe, tmp_path, *args):
    path = tmp_path / "trajectory.csv"
    subprocess.check_call([awe, "run", *args, "--bootstrap", "0", "--trajectory", str(path)])
    rows = path.read_text().splitlines()
    names = rows[0].split(",")
    return {n: np.array([float(r.split(",")[j]) for r in rows[1:]]) for j, n in enumerate(names) if n != "time"}


@pytest.mark.parametrize("forecast, sensor, objective, controller", [
    ("gpkf", 2, "expected-energy", 2),
    ("gpkf", 1, "probability-of-improvement", 4),
    ("shear", 1, "expected-energy", 2),
    ("memory", 1, "expected-energy", 2),
])
def test_the_fitted_forecast_flies_awe_run_bit_for_bit(awe, slave, slave3, wind, tmp_path, forecast, sensor,
                                                         objective, controller):
    sensors = {1: "single", 2: "multiple", 3: "remote"}
    t = awe_trajectory(awe, tmp_path, "--sensor", sensors[sensor], "--objective", objective, "--forecast", forecast)
    # (memory fits nothing: `awe fit` refuses it)
    fitted = {"forecast": forecast} if forecast == "memory" else fit(awe, forecast)
    sv = {"controller": controller, "sensor": sensor, **parameters(fitted)}
    r2 = fly(slave("f2"), wind, sv)
    r3 = fly(slave3("f3"), wind, fmi3(sv))
    # FMI 2.0 and 3.0 run the same model: the same bits.
    assert r2.tobytes() == r3.tobytes()
    altitude, p1, net, hub, mean, std = r2.T
    assert np.array_equal(altitude, t["altitude_m"]), "altitudes differ"
    assert np.array_equal(hub, t["wind_m_s"])
    # `awe run` writes every float in its shortest round-trip form.
    assert np.array_equal(p1, t["p1_kw"]) and np.array_equal(net, t["net_kw"])
    assert np.all(np.isfinite(mean)) and np.all(std > 0)
    # Not the persistence season: the forecast is the one given.
    base = fly(slave("p2"), wind, {"controller": controller, "sensor": sensor})
    assert not np.array_equal(base[:, 0], altitude)


def test_the_gpkf_forecast_outputs_follow_the_filter(awe, slave, wind):
    # External controller: the forecast outputs come from the run's filter,
    # which remembers what it observed; persistence reads the last interval
    # only. The same altitude, two forecasts.
    sv = {"controller": 1, "sensor": 1, **parameters(fit(awe, "gpkf"))}
    g = fly(slave("g"), wind[:60], sv)
    p = fly(slave("p"), wind[:60], {"controller": 1, "sensor": 1})
    assert np.array_equal(g[:, 0], p[:, 0])
    assert not np.array_equal(g[:, 4], p[:, 4]) and not np.array_equal(g[:, 5], p[:, 5])
    # The GP-KF's lead-1 spread lies between the filter's floor (noise r) and
    # the prior's sqrt(q + r) (METHOD.md 13.2).
    f = fit(awe, "gpkf")["fit"]
    assert np.all(g[:, 5] >= np.sqrt(f["gp_noise"]) * (1 - 1e-12))
    assert np.all(g[:, 5] <= np.sqrt(f["gp_variance"] + f["gp_noise"]) * (1 + 1e-12))


def test_a_gpkf_state_saved_mid_season_continues_bit_for_bit(awe, slave, slave3, wind):
    sv = {"controller": 3, "alpha": 0.7, "sensor": 2, **parameters(fit(awe, "gpkf"))}
    a = slave("a")
    fly(a, wind[:100], sv)
    # a third into interval 100
    a.set_wind(wind[100])
    a.step(600.0)

    def rest(s):
        s.step(600.0)
        s.step(600.0)
        return fly(s, wind[101:160], sv, init=False)

    straight, blob = state_continues_exactly(a, slave("b"), rest, 100 * TAU + 600.0)
    # The filter is in the state: a fresh filter flies otherwise from there.
    c = slave("c")
    fly(c, wind[100:101], sv)
    assert fly(c, wind[101:160], sv, init=False).tobytes() != straight.tobytes()
    # The FMI 2.0 state restores into the FMI 3.0 FMU, filter and all.
    d = slave3("d")
    d.fmu.setFMUState(d.fmu.deserializeFMUState(blob))
    d.time = 100 * TAU + 600.0
    assert rest(d).tobytes() == straight.tobytes()


@pytest.mark.parametrize("name, value, message", [
    ("gp_noise", 0.0, "gp_noise = 0 m2/s2 is below its minimum 1e-6 m2/s2"),
    ("gp_length_time", 2e6, "gp_length_time = 2e6 is above its maximum 1e6"),
    ("shear_exponent", 2.5, "shear_exponent = 2.5 is above its maximum 2"),
    ("climatology[3]", -1.0, "climatology[3] = -1 m/s is below its minimum 0 m/s"),
    ("gp_kernel", 3, "gp_kernel = 3 is not a Kernel (1 = exponential, 2 = squared_exponential)"),
    ("forecast", 5, "forecast = 5 is not a Forecast (1 = persistence, 2 = memory, 3 = shear, 4 = gpkf)"),
])
def test_bad_fitted_values_are_refused_with_a_logged_message(slave, slave3, name, value, message):
    a = slave("bad2")
    a.fmu.setupExperiment(startTime=0.0)
    a.fmu.enterInitializationMode()
    with pytest.raises(Exception):
        a.set(name, value)
    # (a unitless value's message has the empty unit's space)
    assert message in " ".join(a.log.text().split()), a.log.text()
    b = slave3("bad3")
    with pytest.raises(Exception):
        if name.startswith("climatology"):
            b.set("climatology", [1.0, 1.0, value] + [1.0] * (GATES - 3))
        else:
            b.set(name, value)
    assert message in " ".join(b.text().split()), b.text()

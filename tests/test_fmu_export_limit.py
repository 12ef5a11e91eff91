"""The export limit (METHOD.md 14) through both FMUs: the internal planner
driven with an `export_limit` series equals `awe run --export-limit-file`
with the same series (aware and cap-blind), FMI 2.0 and FMI 3.0 give the
same bits, and bad caps are refused with a logged message.

The protocol of the input: the launch interval's cap is `export_limit` at
initialization; each later interval's cap is the input's value at the
epoch before it (the end of the interval before), so an importer sets the
cap of interval k + 1 while interval k runs."""

import csv

import numpy as np
import pytest

import subprocess

from fmuhelp import ROOT, TAU, record_wind

RECORD = ROOT / "planner" / "data" / "default_record.csv"
NONE = 1e30  # no cap, as the FMU input and the series file both read it


def record_times():
    """The record's time column as written (the series file repeats it)."""
    with open(RECORD) as f:
        rows = [r for r in csv.reader(f) if r and not r[0].startswith("#")]
    return [r[0] for r in rows[1:]]


def cap_series(n):
    """Caps (kW) that bite at most hours: none, 0, and values between the
    light-wind and the rated generation (100 kW)."""
    pattern = [NONE, 30.0, 60.0, 0.0, 12.5, NONE, 45.0, 80.0]
    return np.array([pattern[(k // 3) % len(pattern)] for k in range(n)])


@pytest.fixture(scope="module")
def season(tmp_path_factory):
    """(wind, caps, path of the series file)."""
    wind = record_wind(RECORD)
    times = record_times()
    assert len(times) == len(wind)
    caps = cap_series(len(wind))
    path = tmp_path_factory.mktemp("caps") / "caps.csv"
    with open(path, "w") as f:
        f.write("time,cap_kw\n")
        for t, c in zip(times, caps):
            f.write(f"{t},{'inf' if c >= NONE else repr(float(c))}\n")
    return wind, caps, path


def capped_trajectory(awe, tmp_path, *args):
    """`awe run ARGS --trajectory` under an export limit: its columns by
    name (time left out; an empty cap_kw is none)."""
    path = tmp_path / "trajectory.csv"
    subprocess.check_call([awe, "run", *args, "--trajectory", str(path)])
    with open(path) as f:
        rows = list(csv.reader(f))
    assert rows[0][-2:] == ["cap_kw", "p1_curtailed_kw"]
    cols = {}
    for j, name in enumerate(rows[0]):
        if name != "time":
            cols[name] = np.array([float(r[j]) if r[j] else NONE for r in rows[1:]])
    return cols


def drive(slave, wind, caps, start_values):
    """Flies the season with the cap protocol; per interval: altitude, p1,
    net power, curtailed power, hub wind (exact floats)."""
    slave.init({**start_values, "export_limit": float(caps[0])})
    out = []
    for k, row in enumerate(wind):
        nxt = caps[k + 1] if k + 1 < len(caps) else NONE
        if hasattr(slave, "set_wind"):
            slave.set_wind(row)
        else:
            slave.set("wind", [float(x) for x in row])
        slave.set("export_limit", float(nxt))
        slave.step(TAU)
        out.append(tuple(slave.get(n) for n in ("altitude", "p1", "net_power", "curtailed_power", "hub_wind")))
    return np.array(out)


@pytest.mark.parametrize("blind", [False, True], ids=["aware", "blind"])
def test_internal_planner_under_a_cap_series_equals_awe_run(awe, slave, slave3, season, tmp_path, blind):
    wind, caps, path = season
    args = ["--sensor", "multiple", "--objective", "expected-energy", "--export-limit-file", str(path)]
    t = capped_trajectory(awe, tmp_path, *args, *(["--cap-blind"] if blind else []))
    assert np.array_equal(t["cap_kw"], caps)
    sv = {"controller": 2, "sensor": 2, "cap_blind": blind}
    r2 = drive(slave("cap2"), wind, caps, sv)
    r3 = drive(slave3("cap3"), wind, caps, sv)
    # FMI 2.0 and 3.0 run the same model: the same bits.
    assert r2.tobytes() == r3.tobytes()
    altitude, p1, net, curtailed, hub = r2.T
    assert np.array_equal(altitude, t["altitude_m"]), "altitudes differ"
    assert np.array_equal(hub, t["wind_m_s"])
    # `awe run` writes every float in its shortest round-trip form.
    assert np.array_equal(p1, t["p1_kw"])
    assert np.array_equal(net, t["net_kw"])
    assert np.array_equal(curtailed, t["p1_curtailed_kw"])
    # The cap holds and the curtailed part is section 2's P_gen minus p1
    # (computed here from the hub wind, independently of both programs).
    assert np.all(p1 <= caps)
    gen = 0.0579 * np.minimum(12.0, hub) ** 3
    # (a few roundings of a power of at most 100 kW apart: numpy's cube and Rust's)
    np.testing.assert_allclose(curtailed, gen - p1, rtol=0, atol=1e-12 * 100.0)
    assert np.count_nonzero(curtailed) > len(caps) // 4, "the series should bite"


def test_aware_and_blind_fly_differently_and_aware_curtails_less(slave, season):
    wind, caps, _ = season
    aware = drive(slave("aware"), wind, caps, {"controller": 2, "sensor": 2})
    blind = drive(slave("blind"), wind, caps, {"controller": 2, "sensor": 2, "cap_blind": True})
    assert not np.array_equal(aware[:, 0], blind[:, 0])
    # The aware planner does not climb for wind it cannot sell.
    assert aware[:, 3].sum() < blind[:, 3].sum()


def test_no_cap_input_keeps_the_season(slave, season):
    wind, _, _ = season
    default = slave("default")
    default.init({"controller": 2, "sensor": 2})
    base = []
    for row in wind[:200]:
        default.set_wind(row)
        default.step(TAU)
        base.append(tuple(default.get(n) for n in ("altitude", "p1", "net_power", "curtailed_power", "hub_wind")))
    for value in (NONE, float("inf"), 5e300):
        got = drive(slave(f"none-{value}"), wind[:200], np.full(200, value), {"controller": 2, "sensor": 2})
        assert got.tobytes() == np.array(base).tobytes(), value


@pytest.mark.parametrize("bad", [-1.0, -1e-300, float("nan"), float("-inf")])
def test_bad_caps_are_refused_with_a_logged_message(slave, slave3, bad):
    a = slave("bad2")
    a.init({"controller": 2})
    with pytest.raises(Exception):
        a.set("export_limit", bad)
    text = a.log.text()
    assert "export_limit = " in text and "must be >= 0 kW" in text and "1e30" in text, text
    b = slave3("bad3")
    with pytest.raises(Exception):
        b.set("export_limit", bad)
    assert "export_limit = " in b.text() and "must be >= 0 kW" in b.text(), b.text()
    # a valid cap is taken and curtails the rated generation
    b = slave3("good3")
    b.init({"export_limit": 20.0})
    b.set("wind", [12.0] * 18)
    b.step(TAU)
    # the rated generation k1 v_r^3 = 100.05 kW, capped at 20 kW
    assert b.get("p1") == 20.0 and b.get("curtailed_power") == pytest.approx(0.0579 * 12.0**3 - 20.0, abs=1e-12)

"""The FMUs with a power table (METHOD.md section 12, the String parameter
`power_table`) against `awe run --power-table` with the same file over the
default season, FMI 2.0 and FMI 3.0; a saved state carries its table into
another process (the file deleted first); a bad table is refused at
initialization with a logged message naming its line and column; a bare
file name is read from the FMU's resources folder."""

import csv
import json
import shutil
import subprocess
import sys

import numpy as np
import pytest
from fmpy.fmi1 import FMICallException

import awe
from fmuhelp import HEIGHTS, ROOT, TAU, LogCollector, per_interval, record_wind, run, run3, synthetic_wind

RECORD = ROOT / "planner" / "data" / "default_record.csv"
HEIGHTS_T = [150.0, 400.0, 800.0, 1000.0]


def kite_table(path, scale=1.0):
    """A surface that rises with height, is negative in light wind and cuts
    out above 25 m/s (rows every 0.5 m/s)."""
    speeds = [0.5 * i for i in range(61)]

    def p(v, h):
        if v > 25.0:
            return 0.0
        if v < 3.0:
            return -1.5
        return scale * 0.06 * min(v, 11.5) ** 3 * (1.0 + 5e-4 * (h - 150.0)) - 2.0

    lines = ["v_m_s," + ",".join(repr(h) for h in HEIGHTS_T)]
    lines += [repr(v) + "," + ",".join(repr(p(v, h)) for h in HEIGHTS_T) for v in speeds]
    path.write_text("\n".join(lines) + "\n")
    return path


@pytest.fixture(scope="module")
def season():
    return record_wind(RECORD)


@pytest.fixture(scope="module")
def table(tmp_path_factory):
    return kite_table(tmp_path_factory.mktemp("power") / "kite.csv")


def trajectory(awe_bin, tmp_path, *args):
    path = tmp_path / "trajectory.csv"
    subprocess.check_call([awe_bin, "run", *args, "--trajectory", str(path)])
    with open(path) as f:
        rows = list(csv.reader(f))
    return {name: np.array([float(r[j]) for r in rows[1:]]) for j, name in enumerate(rows[0]) if name != "time"}


@pytest.mark.parametrize(
    "args, start",
    [
        (["--sensor", "multiple", "--objective", "expected-energy"], {"controller": 1}),
        (["--sensor", "multiple", "--objective", "expected-energy"], {"controller": 2, "sensor": 2}),
        (["--sensor", "remote", "--objective", "ucb", "--alpha", "0.7"], {"controller": 3, "sensor": 3, "alpha": 0.7}),
    ],
    ids=["external", "internal-ee", "internal-ucb"],
)
def test_a_season_with_a_table_equals_awe_run_fmi2_and_fmi3(fmu, fmu3, awe, season, table, tmp_path, args, start):
    want = trajectory(awe, tmp_path, *args, "--power-table", str(table))
    paper = trajectory(awe, tmp_path, *args)
    assert not np.array_equal(want["p1_kw"], paper["p1_kw"]), "the table changes the season"
    assert want["p1_kw"].min() < 0, "negative generation is flown through"
    external = start["controller"] == 1
    sv = {**start, "power_table": str(table)}
    setpoint = want["altitude_m"] if external else None
    r2 = per_interval(run(fmu, season, setpoint, TAU, sv))
    r3 = per_interval(run3(fmu3, season, setpoint, TAU, sv))
    assert len(r2) == len(r3) == len(want["k"])
    for fmu_name, awe_name in [("altitude", "altitude_m"), ("p1", "p1_kw"), ("p2", "p2_kw"), ("p3", "p3_kw"),
                               ("net_power", "net_kw"), ("move", "move_km")]:
        # The same power function of the same planner: bit for bit.
        assert np.array_equal(r2[fmu_name], want[awe_name]), fmu_name
        assert np.array_equal(r3[fmu_name], r2[fmu_name]), fmu_name
    np.testing.assert_allclose(r2["energy"][-1], want["net_kw"].sum() * TAU / 3600.0, rtol=1e-9)
    assert np.array_equal(r3["energy"], r2["energy"])


CHILD = r"""
import json, sys
import numpy as np
sys.path.insert(0, {tests!r})
from fmpy import read_model_description
from fmuhelp import {cls}, TAU
md = read_model_description({unzipdir!r})
s = {cls}({unzipdir!r}, md, "child")  # a fresh instance, never initialized
blob = open({blob!r}, "rb").read()
st = s.fmu.{deser}(blob)
s.fmu.{setstate}(st)
s.time = 10 * TAU + 600.0
wind = np.load({wind!r})
out = [s.interval(wind[k], step=600.0) for k in range(11, 20)]
print(json.dumps([[float(y).hex() for x in o for y in np.atleast_1d(x)] for o in out]))
"""


def hexes(outs):
    return [[float(y).hex() for x in o for y in np.atleast_1d(x)] for o in outs]


@pytest.mark.parametrize("version", [2, 3])
def test_a_state_with_a_table_restores_in_a_fresh_process(slave, slave3, unzipdir, unzipdir3, tmp_path, version):
    table = kite_table(tmp_path / "kite.csv")
    wind = synthetic_wind(30)
    a = (slave if version == 2 else slave3)("a")
    a.init({"controller": 2, "sensor": 3, "power_table": str(table)})
    assert a.get("power_table") == str(table)
    for k in range(10):
        a.interval(wind[k], step=600.0)
    (a.set_wind if version == 2 else lambda w: a.set("wind", w))(wind[10])
    a.step(600.0)
    if version == 2:
        blob = a.fmu.serializeFMUstate(a.fmu.getFMUstate())
    else:
        blob = a.fmu.serializeFMUState(a.fmu.getFMUState())
    straight = [a.interval(wind[k], step=600.0) for k in range(11, 20)]
    # The state carries the table: the file is not read again.
    table.unlink()
    (tmp_path / "state.bin").write_bytes(blob)
    np.save(tmp_path / "wind.npy", wind)
    child = CHILD.format(
        tests=str(ROOT / "tests"),
        cls="Slave" if version == 2 else "Slave3",
        unzipdir=str(unzipdir if version == 2 else unzipdir3),
        blob=str(tmp_path / "state.bin"),
        wind=str(tmp_path / "wind.npy"),
        deser="deSerializeFMUstate" if version == 2 else "deserializeFMUState",
        setstate="setFMUstate" if version == 2 else "setFMUState",
    )
    done = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout.strip().splitlines()[-1]) == hexes(straight)


def test_a_bad_table_is_refused_with_its_line_and_column(fmu, slave3, tmp_path):
    wind = synthetic_wind(4)
    bad = tmp_path / "bad.csv"
    for text, words in [
        ("v_m_s,150,400\n0,1,1\n5,2,NaN\n", f"{bad}:3:3: bad value `NaN`: expected a finite power"),
        ("v_m_s,400,150\n0,1,1\n5,2,2\n", f"{bad}:1:3: height `150` is not above the previous one"),
        ("v_m_s,150\n0,1\n", f"{bad}:3:1: 1 speed row(s); a power table needs at least two"),
        ("v_m_s,150\n" + "".join(f"{i / 10},1\n" for i in range(257)), f"{bad}:258:1: more than 256 speeds"),
    ]:
        bad.write_text(text)
        log = LogCollector()
        with pytest.raises(FMICallException) as e:
            run(fmu, wind, start_values={"power_table": str(bad)})
        assert "fmi2ExitInitializationMode" in str(e.value)
        assert f"invalid parameter: power_table (read from {bad}): {words}" in log.text(), log.text()
        s = slave3("bad3")
        with pytest.raises(Exception):
            s.init({"power_table": str(bad)})
        assert f"fmi3ExitInitializationMode: invalid parameter: power_table (read from {bad}): {words}" in s.text()
        s.free()
    log = LogCollector()
    with pytest.raises(FMICallException):
        run(fmu, wind, start_values={"power_table": str(tmp_path / "missing.csv")})
    assert f'power_table = "{tmp_path / "missing.csv"}": {tmp_path / "missing.csv"}: No such file' in log.text()
    # Fixed: refused after initialization; the instance goes on with the table it has.
    s = slave3("fixed")
    s.init()
    with pytest.raises(Exception):
        s.set("power_table", str(bad))
    assert "parameter `power_table` is fixed" in s.text()
    assert np.isfinite(run(fmu, wind)["energy"][-1])


@pytest.mark.parametrize("version", [2, 3])
def test_a_bare_name_is_read_from_the_resources_folder(
    model_description, model_description3, unzipdir, unzipdir3, table, tmp_path, version
):
    """fmpy passes the extracted FMU's resources folder: as a file: URI to
    fmi2Instantiate, as a path to fmi3InstantiateCoSimulation."""
    from fmuhelp import Slave, Slave3

    cls, md = (Slave, model_description) if version == 2 else (Slave3, model_description3)
    copy = tmp_path / "fmu with space"  # percent-encoded in the FMI 2.0 URI
    shutil.copytree(unzipdir if version == 2 else unzipdir3, copy)
    (copy / "resources").mkdir(exist_ok=True)
    shutil.copy(table, copy / "resources" / "kite.csv")
    wind = synthetic_wind(8)
    a = cls(str(copy), md, "resources")
    b = cls(str(copy), md, "path")
    try:
        a.init({"controller": 2, "power_table": "kite.csv"})
        b.init({"controller": 2, "power_table": str(table)})
        for k in range(8):
            assert a.interval(wind[k]) == b.interval(wind[k]), k
    finally:
        a.free()
        b.free()


NAMES_CHILD = r"""
import json, sys
sys.path.insert(0, {tests!r})
from fmpy import read_model_description
from fmuhelp import {cls} as cls
md = read_model_description({unzipdir!r})
out = {{}}
for name in {names!r}:
    s = cls({unzipdir!r}, md, "names")
    try:
        s.init({{"power_table": name}})
        out[name] = None
    except Exception:
        messages = s.log.messages if hasattr(s, "log") else s.messages
        out[name] = "\n".join(m[-1] for m in messages)
    finally:
        s.free()
print(json.dumps(out))
"""


@pytest.mark.parametrize("version", [2, 3])
def test_a_relative_name_stays_in_resources_and_special_files_are_refused(unzipdir, unzipdir3, table, tmp_path, version):
    """A relative name resolves inside the FMU's resources folder (no `..`,
    no symlink out); an absolute path is read as given; a FIFO or a device
    is refused before it is opened (in a child process with a deadline, so
    a regression that blocks in open() fails instead of hanging); a file
    that is no table has a word quoted, never a line."""
    import os

    copy = tmp_path / "fmu"
    shutil.copytree(unzipdir if version == 2 else unzipdir3, copy)
    resources = copy / "resources"
    resources.mkdir(exist_ok=True)
    shutil.copy(table, resources / "kite.csv")
    secret = shutil.copy(table, tmp_path / "secret.csv")
    (resources / "out.csv").symlink_to(secret)
    os.mkfifo(tmp_path / "kite.fifo")
    passwd = tmp_path / "passwd"
    passwd.write_text("root:x:0:0:root:/root:/bin/bash\n")
    want = {
        "kite.csv": None,
        str(secret): None,
        "../secret.csv": "power_table = \"../secret.csv\": a relative name may not contain `..`",
        "out.csv": "out.csv resolves outside the FMU's resources folder",
        str(tmp_path / "kite.fifo"): f"{tmp_path / 'kite.fifo'}: a FIFO, not a regular file",
        "/dev/zero": "/dev/zero: a device, not a regular file",
        str(passwd): "bad power table header field `root\u2026`",
    }
    child = NAMES_CHILD.format(tests=str(ROOT / "tests"), cls="Slave" if version == 2 else "Slave3",
                               unzipdir=str(copy), names=list(want))
    done = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    got = json.loads(done.stdout.strip().splitlines()[-1])
    for name, words in want.items():
        if words is None:
            assert got[name] is None, f"{name}: {got[name]}"
        else:
            assert got[name] is not None and words in got[name], f"{name}: {got[name]}"
    assert "x:0" not in got[str(passwd)], "a line of the file is quoted"


def test_awe_fmu_simulate_passes_the_table_to_the_fmu(table):
    rec = awe.read_record()
    rec = awe.Record.from_arrays(rec.times[:96], rec.gates_m, rec.speeds[:96])
    p = awe.Params(power_table=table)
    want = awe.run(rec, sensor="multiple", objective="ee", params=p, bootstrap=0)
    for version in (2, 3):
        got = awe.fmu.simulate(rec, version=version, sensor="multiple", controller="ee", params=p)
        assert got["net_kw"].tolist() == want["trajectory"]["net_kw"].tolist(), version
        assert got["p1_kw"].tolist() == want["trajectory"]["p1_kw"].tolist(), version
    with pytest.raises(ValueError, match="the FMU reads its power table from a file"):
        awe.fmu.simulate(rec, params=awe.Params(power_table=([0.0, 10.0], [150.0], [[0.0], [5.0]])), setpoint=[150.0] * 96)

"""The FMI 3.0 AweTurbine FMU through fmpy (fmpy.fmi3.FMU3Slave and
simulate_fmu): validation, the array and enumeration layout, the same
results as the FMI 2.0 FMU bit for bit (a full season for the external
setpoint and for each internal controller, at 1800 s and 600 s
communication steps), FMU state save/restore and serialization into a fresh
process, and errors that raise with the FMU's own message."""

import json
import subprocess
import sys
import zipfile

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from fmuhelp import (
    commit_date,
    generation_date,
    undated,
    ALL_OUTPUTS,
    ARRAYS,
    GATES,
    HEIGHTS,
    ROOT,
    TAU,
    columns,
    fmi2_names,
    run,
    run3,
    synthetic_wind,
    zigzag_setpoint,
)

SEASON = 62 * 48  # intervals of the default experiment (62 days)


def test_validate_fmu3(fmu3):
    assert validate_fmu(fmu3) == []


def test_packed_files_and_the_same_library_as_the_fmi2_fmu(fmu, fmu3):
    with zipfile.ZipFile(fmu3) as z3, zipfile.ZipFile(fmu) as z2:
        names = set(z3.namelist())
        packed = z3.read("modelDescription.xml").decode()
        so3 = z3.read("binaries/x86_64-linux/AweTurbine.so")
        so2 = z2.read("binaries/linux64/AweTurbine.so")
        doc = z3.read("documentation/index.html").decode()
    assert {"modelDescription.xml", "binaries/x86_64-linux/AweTurbine.so", "documentation/index.html"} <= names
    # the committed description, plus the date of the commit it was built from
    assert undated(packed) == (ROOT / "modelDescription" / "fmi3" / "modelDescription.xml").read_text()
    assert generation_date(packed) == commit_date(), "packaged at another commit: run scripts/package-fmu"
    assert so3 == so2, "both FMUs carry the same library"
    assert "FMI 3.0 interface" in doc


def test_arrays_enumerations_and_capabilities(model_description3, model_description):
    md = model_description3
    assert md.fmiVersion == "3.0" and md.guid != model_description.guid
    cs = md.coSimulation
    # fmpy reads canGetAndSetFMUState and canSerializeFMUState into its FMI 2 spelling
    assert cs.canGetAndSetFMUstate and cs.canSerializeFMUstate and cs.canHandleVariableCommunicationStepSize
    assert not cs.hasEventMode and not cs.providesIntermediateUpdate and not cs.mightReturnEarlyFromDoStep
    v = {x.name: x for x in md.modelVariables}
    for name in ARRAYS:
        assert v[name].shape == (GATES,), name
    assert (v["wind"].causality, v["wind"].variability) == ("input", "discrete")
    # units through declared types (Float64Type), as the Reference FMUs have
    # them: every Float64 with a unit in FMI 2.0 has the same unit there
    for name, x in v.items():
        assert x.unit is None, f"{name} has a unit attribute"
    fmi2 = {x.name: x for x in model_description.modelVariables}
    for name, x in v.items():
        u2 = fmi2.get(f"{name}[1]" if x.shape else name)
        if u2 is not None and u2.type == "Real" and u2.unit:
            assert x.declaredType is not None and x.declaredType.unit == u2.unit, name
    assert v["wind"].declaredType.unit == "m/s" and v["time"].declaredType.unit == "s"
    assert [float(x) for x in v["gate_height"].start.split()] == list(HEIGHTS)
    assert v["observed"].type == "Boolean" and v["reading"].type == "Float64"
    for name, ty in [("sensor", "Sensor"), ("controller", "Controller"), ("motion", "Motion")]:
        assert v[name].type == "Enumeration" and v[name].declaredType.name == ty
    assert (v["moves"].type, v["interval"].type, v["horizon"].type) == ("UInt64", "UInt64", "Int32")
    assert v["time"].causality == "independent"
    # every FMI 2 scalar is an element of an FMI 3 variable with the same value reference base
    fmi2 = {x.name: x for x in model_description.modelVariables}
    for name, x in v.items():
        if name == "time":
            continue
        first = f"{name}[1]" if x.shape else name
        assert fmi2[first].valueReference == x.valueReference, name
    assert len(fmi2) == sum(int(np.prod(x.shape)) if x.shape else 1 for n, x in v.items() if n != "time")


def assert_same(r2: np.ndarray, r3: np.ndarray, what: str) -> None:
    """Every output of the two results equal bit for bit, time included."""
    assert np.array_equal(r2["time"], r3["time"]), what
    a, b = columns(r2, ALL_OUTPUTS), columns(r3, ALL_OUTPUTS)
    assert len(a) == len(b) == 9 + 2 + 4 * GATES
    for name in a:
        assert a[name].tobytes() == np.asarray(b[name], dtype=a[name].dtype).tobytes(), f"{what}: {name}"


@pytest.mark.parametrize("step", [TAU, 600.0])
@pytest.mark.parametrize("controller", [1, 2, 3, 4])
def test_a_season_of_each_controller_equals_the_fmi2_fmu_bit_for_bit(fmu, fmu3, controller, step):
    """A whole season (62 days) per case: controller 1 is the external
    setpoint (a zigzag schedule), 2..4 the internal planner's objectives."""
    wind = synthetic_wind(SEASON, seed=11)
    sp = zigzag_setpoint(SEASON) if controller == 1 else None
    sv = {"controller": controller, "sensor": 2}
    r2 = run(fmu, wind, sp, step, sv, output=fmi2_names(ALL_OUTPUTS))
    r3 = run3(fmu3, wind, sp, step, sv)
    assert len(r3) == SEASON * int(TAU / step) + 1
    assert_same(r2, r3, f"controller {controller}, step {step}")
    assert r3["moves"][-1] > 5, "the altitude changes, so the comparison covers moves"
    assert np.all(np.isfinite(r3["energy"]))


def a_third_into_interval_10(slave3, wind, init: dict):
    """An instance under `init` flown over 10 intervals of `wind` and a third of the 11th."""
    a = slave3("a")
    a.init(init)
    for k in range(10):
        a.interval(wind[k], step=600.0)
    a.set("wind", wind[10])
    a.step(600.0)
    return a


def test_get_and_set_state_continue_exactly(slave3):
    wind = synthetic_wind(30)
    a = a_third_into_interval_10(slave3, wind, {"controller": 2, "sensor": 3})
    state = a.fmu.getFMUState()
    straight = [a.interval(wind[k], step=600.0) for k in range(11, 20)]
    a.fmu.setFMUState(state)
    a.time = 10 * TAU + 600.0
    assert [a.interval(wind[k], step=600.0) for k in range(11, 20)] == straight
    a.fmu.freeFMUState(state)


CHILD = r"""
import json, sys
import numpy as np
sys.path.insert(0, {tests!r})
from fmpy import read_model_description
from fmuhelp import Slave3, TAU
md = read_model_description({unzipdir!r})
s = Slave3({unzipdir!r}, md, "child")  # a fresh instance, never initialized
blob = open({blob!r}, "rb").read()
st = s.fmu.deserializeFMUState(blob)
s.fmu.setFMUState(st)
s.fmu.freeFMUState(st)
s.time = 10 * TAU + 600.0
wind = np.load({wind!r})
out = [s.interval(wind[k], step=600.0) for k in range(11, 20)]
print(json.dumps([[float(y).hex() for x in o for y in np.atleast_1d(x)] for o in out]))
"""


def hexes(outs: list[tuple]) -> list[list[str]]:
    """Every value of a list of interval outputs, as exact hex strings."""
    flat = []
    for o in outs:
        row = []
        for x in o:
            row.extend(float(y).hex() for y in np.atleast_1d(x))
        flat.append(row)
    return flat


def test_serialized_state_continues_in_a_fresh_process(slave3, unzipdir3, tmp_path):
    wind = synthetic_wind(30)
    a = a_third_into_interval_10(slave3, wind, {"controller": 3, "sensor": 2})
    blob = a.fmu.serializeFMUState(a.fmu.getFMUState())
    straight = [a.interval(wind[k], step=600.0) for k in range(11, 20)]
    (tmp_path / "state.bin").write_bytes(blob)
    np.save(tmp_path / "wind.npy", wind)
    child = CHILD.format(
        tests=str(ROOT / "tests"),
        unzipdir=str(unzipdir3),
        blob=str(tmp_path / "state.bin"),
        wind=str(tmp_path / "wind.npy"),
    )
    done = subprocess.run([sys.executable, "-c", child], capture_output=True, text=True, timeout=120)
    assert done.returncode == 0, done.stderr
    assert json.loads(done.stdout.strip().splitlines()[-1]) == hexes(straight)


def test_the_fmi2_state_restores_into_the_fmi3_fmu(slave, slave3):
    """The same model and the same state bytes under both interfaces."""
    wind = synthetic_wind(12)
    sp = zigzag_setpoint(12)
    a = slave("fmi2")
    a.init()
    for k in range(6):
        a.interval(wind[k], sp[k])
    blob = a.fmu.serializeFMUstate(a.fmu.getFMUstate())
    b = slave3("fmi3")
    st = b.fmu.deserializeFMUState(blob)
    b.fmu.setFMUState(st)
    b.time = 6 * TAU
    for k in range(6, 12):
        want = a.interval(wind[k], sp[k])
        got = b.interval(wind[k], sp[k])
        assert got[: len(want)] == want, k


def test_bad_inputs_raise_with_the_fmu_message(slave3):
    from fmpy.fmi3 import fmi3Float64, fmi3ValueReference

    a = slave3("bad")
    a.init()
    w = list(map(float, synthetic_wind(1)[0]))
    w[7] = -1.0
    with pytest.raises(Exception):
        a.set("wind", w)
    assert "fmi3SetFloat64: wind[8] = -1 m/s: wind speed must be finite and >= 0 m/s" in a.text()
    b = slave3("sizes")
    b.init()
    vr = (fmi3ValueReference * 1)(b.var["wind"].valueReference)
    values = (fmi3Float64 * GATES)()
    with pytest.raises(Exception):
        b.fmu.fmi3GetFloat64(b.fmu.component, vr, 1, values, GATES - 1)
    assert "nValues = 17, but the 1 value reference(s) given hold 18 value(s)" in b.text()
    c = slave3("sequence")
    with pytest.raises(Exception):
        c.step(TAU)
    assert "fmi3DoStep: Illegal call sequence (the instance is in state Instantiated)" in c.text()
    d = slave3("enum")
    with pytest.raises(Exception):
        d.set("controller", 7)
    assert "controller = 7 is not a Controller" in d.text()
    fine = slave3("fine")
    fine.init()
    assert fine.interval(synthetic_wind(1)[0])[0] == 150.0

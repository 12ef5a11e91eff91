"""The wheel as a user gets it: `maturin build` (scripts/common.sh's
build_wheel, the FMUs inside) installed into a bare venv (by uv here, by pip
on scripts/dist's release wheel), where a
study, netCDF and the shipped FMUs work; the study equals the one of the
development install (two builds of the same sources), and the FMUs are the
files of target/fmu/."""

import json
import os
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import awe

ROOT = Path(__file__).resolve().parents[2]

SCRIPT = r"""
import json, sys
import numpy as np
import awe, awe.fmu
season = awe.read_record()
rec = awe.Record.from_arrays(season.times[:192], season.gates_m, season.speeds[:192])
res = awe.study(rec, alphas="0.6:0.6:0.1", bootstrap=50, threads=1)
rec.to_xarray().to_netcdf(sys.argv[1])
again = awe.read_record(sys.argv[1])
print(json.dumps({
    "version": awe.__version__,
    "module": awe.__file__,
    "report": res.report,
    "findings": res.findings["verdict"].tolist(),
    "netcdf_equal": bool(np.array_equal(again.speeds, rec.speeds)),
    "fmu": [str(awe.fmu.path(2)), str(awe.fmu.path(3))],
}))
"""


# scripts/dist runs this file on its manylinux wheel (AWE_DIST=dist), whose
# FMUs are the release FMUs of dist/; the test suite on a wheel it builds.
DIST = os.environ.get("AWE_DIST")
FMUS = Path(DIST) if DIST else ROOT / "target" / "fmu"


@pytest.fixture(scope="module")
def wheel(tmp_path_factory):
    if DIST:
        wheels = sorted(Path(DIST).glob("awe_altitude-*manylinux_2_17_x86_64*.whl"))
        assert len(wheels) == 1, wheels
        return wheels[0]
    out = tmp_path_factory.mktemp("wheels")
    done = subprocess.run(
        ["bash", "-c", 'source scripts/common.sh && build_wheel "$1"', "build_wheel", str(out)],
        cwd=ROOT,
        capture_output=True,
        text=True,
        env={**os.environ, "PYO3_PYTHON": sys.executable},
    )
    assert done.returncode == 0, done.stderr[-3000:]
    wheels = sorted(out.glob("awe_altitude-*.whl"))
    assert len(wheels) == 1 and done.stdout.strip().splitlines()[-1] == str(wheels[0]), (wheels, done.stdout)
    return wheels[0]


def test_the_wheel_holds_the_package_and_both_fmus(wheel):
    assert wheel.name.startswith(f"awe_altitude-{awe.__version__}-cp39-abi3-")
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        for fmu in ("AweTurbine.fmu", "AweTurbine-fmi3.fmu"):
            assert z.read(f"awe/fmus/{fmu}") == (FMUS / fmu).read_bytes(), fmu
        meta = z.read(f"awe_altitude-{awe.__version__}.dist-info/METADATA").decode()
    assert {"awe/__init__.py", "awe/records.py", "awe/results.py", "awe/fmu.py", "awe/py.typed"} <= names
    assert "Name: awe-altitude" in meta
    for dep in ("numpy", "pandas", "xarray", "scipy"):
        assert f"Requires-Dist: {dep}" in meta, dep
    assert "Provides-Extra: netcdf" in meta and "Provides-Extra: sweep" in meta


def test_the_wheel_works_in_a_bare_venv(wheel, tmp_path):
    venv = tmp_path / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    py = venv / "bin" / "python"
    # scripts/dist installs its release wheel with pip, as a user would; the
    # test suite with uv (scripts/common.sh's ensure_venv puts it beside this
    # interpreter), which installs the same wheel and the same dependencies
    # from its cache (measured: 1.3 s against pip's 26 s on the loaded machine)
    if DIST:
        installer = [str(py), "-m", "pip", "install", "--quiet", "--disable-pip-version-check"]
    else:
        installer = [str(Path(sys.executable).parent / "uv"), "pip", "install", "--quiet", "--python", str(py)]
    pip = subprocess.run([*installer, str(wheel)], capture_output=True, text=True)
    assert pip.returncode == 0, pip.stderr[-3000:]
    done = subprocess.run([str(py), "-c", SCRIPT, str(tmp_path / "r.nc")], capture_output=True, text=True, cwd=tmp_path)
    assert done.returncode == 0, done.stderr[-3000:]
    got = json.loads(done.stdout)
    assert got["version"] == awe.__version__
    assert Path(got["module"]).is_relative_to(venv)
    assert got["netcdf_equal"]
    for version, path in zip((2, 3), got["fmu"]):
        assert Path(path).is_relative_to(venv) and Path(path).read_bytes() == awe.fmu.path(version).read_bytes()
    # The same study from the development install.
    season = awe.read_record()
    rec = awe.Record.from_arrays(season.times[:192], season.gates_m, season.speeds[:192])
    want = awe.study(rec, alphas="0.6:0.6:0.1", bootstrap=50, threads=1).report
    for d in (want, got["report"]):
        del d["wall_time_s"]
    assert got["report"] == want
    assert got["findings"] == [f["verdict"] for f in want["findings"]]
    # The console script is there and knows its version.
    version = subprocess.run([str(venv / "bin" / "awe-sweep"), "--version"], capture_output=True, text=True)
    assert version.returncode == 0 and version.stdout.strip() == f"awe-sweep {awe.__version__}", version

"""The wheel as a user gets it: `maturin build` (scripts/common.sh's
build_wheel, the FMUs inside) installed with the extras the README's install
command names into a bare venv with no Rust on its PATH (by uv here; on
scripts/dist's release wheel by that command as printed, pip taking the
newest versions of every dependency from PyPI), where a study, netCDF-3 and
netCDF-4 records, the shipped FMUs and the `awe` program work: the study
equals the one of the development install, `awe study` writes the study.json
of target/release/awe, and every README snippet runs as printed. The wheel
holds the licence texts and the FMUs of target/fmu/."""

import json
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import pytest

import awe
import readme_snippets

ROOT = Path(__file__).resolve().parents[2]
AWE_BIN = Path(os.environ.get("AWE_BIN", ROOT / "target" / "release" / "awe"))

SCRIPT = r"""
import json, sys
import h5netcdf, h5py
import numpy as np
import awe, awe.fmu
season = awe.read_record()
rec = awe.Record.from_arrays(season.times[:192], season.gates_m, season.speeds[:192])
res = awe.study(rec, alphas="0.6:0.6:0.1", bootstrap=50, threads=1)
rec.to_xarray().to_netcdf(sys.argv[1], engine="scipy")
rec.to_xarray().to_netcdf(sys.argv[2], engine="h5netcdf")
again = {path: awe.read_record(path) for path in sys.argv[1:3]}
print(json.dumps({
    "version": awe.__version__,
    "module": awe.__file__,
    "report": res.report,
    "findings": res.findings["verdict"].tolist(),
    "netcdf_equal": [bool(np.array_equal(r.speeds, rec.speeds)) for r in again.values()],
    "netcdf_magic": [open(path, "rb").read(4).hex() for path in again],
    "h5netcdf": h5netcdf.__version__,
    "h5py": h5py.__version__,
    "fmu": [str(awe.fmu.path(2)), str(awe.fmu.path(3))],
}))
"""


# scripts/dist runs this file on its manylinux wheel (AWE_DIST=dist), whose
# FMUs are the release FMUs of dist/; the test suite on a wheel it builds.
DIST = os.environ.get("AWE_DIST")
FMUS = Path(DIST) if DIST else ROOT / "target" / "fmu"
DIST_INFO = f"awe_altitude-{awe.__version__}.dist-info"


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


def bare_env(venv):
    """The environment of a user who activated `venv` on a machine without
    Rust: its bin/ and the system's, nothing of this build's toolchain."""
    env = {k: v for k, v in os.environ.items() if not k.startswith(("CARGO", "RUST", "PYO3", "PYTHON", "VIRTUAL_ENV"))}
    env["PATH"] = os.pathsep.join([str(venv / "bin"), "/usr/local/bin", "/usr/bin", "/bin"])
    env["VIRTUAL_ENV"] = str(venv)
    for tool in ("cargo", "rustc"):
        assert shutil.which(tool, path=env["PATH"]) is None, f"{tool} is on the bare PATH"
    return env


@pytest.fixture(scope="module")
def venv(wheel, tmp_path_factory):
    """A bare venv with the wheel and the extras of the README's install
    command."""
    root = tmp_path_factory.mktemp("bare")
    venv = root / "venv"
    subprocess.run([sys.executable, "-m", "venv", str(venv)], check=True)
    command = readme_snippets.install_command()
    if DIST:
        # As printed, in a folder whose dist/ is scripts/dist's output: pip
        # from the venv, the newest dependencies from PyPI.
        (root / "dist").symlink_to(Path(DIST).resolve(), target_is_directory=True)
        done = subprocess.run(["bash", "-c", command], cwd=root, env=bare_env(venv), capture_output=True, text=True)
    else:
        # uv (scripts/common.sh's ensure_venv puts it beside this
        # interpreter) installs the same wheel and dependencies from its
        # cache (measured: 1.3 s against pip's 26 s on the loaded machine).
        extras = ",".join(readme_snippets.extras(command))
        uv = [str(Path(sys.executable).parent / "uv"), "pip", "install", "--quiet", "--python", str(venv / "bin" / "python")]
        done = subprocess.run([*uv, f"{wheel}[{extras}]"], capture_output=True, text=True)
    assert done.returncode == 0, done.stderr[-3000:]
    # the wheel under test, not a distribution of that name from elsewhere
    with zipfile.ZipFile(wheel) as z:
        ext = next(n for n in z.namelist() if n.startswith("awe/_awe") and n.endswith(".so"))
        assert (venv / "lib" / f"python{sys.version_info[0]}.{sys.version_info[1]}" / "site-packages" / ext).read_bytes() == z.read(ext)
    return venv


def test_the_wheel_holds_the_package_and_both_fmus(wheel):
    assert wheel.name.startswith(f"awe_altitude-{awe.__version__}-cp39-abi3-")
    with zipfile.ZipFile(wheel) as z:
        names = set(z.namelist())
        for fmu in ("AweTurbine.fmu", "AweTurbine-fmi3.fmu"):
            assert z.read(f"awe/fmus/{fmu}") == (FMUS / fmu).read_bytes(), fmu
        meta = z.read(f"{DIST_INFO}/METADATA").decode()
        scripts = z.read(f"{DIST_INFO}/entry_points.txt").decode()
        # the licence texts, as the repository has them (MIT asks for its
        # notice with every copy of the binaries)
        for licence in ("LICENSE-MIT", "LICENSE-APACHE"):
            assert z.read(f"{DIST_INFO}/licenses/{licence}") == (ROOT / licence).read_bytes(), licence
            assert f"License-File: {licence}" in meta, licence
    assert {"awe/__init__.py", "awe/records.py", "awe/results.py", "awe/fmu.py", "awe/py.typed", "awe/_cli.py", "awe/__main__.py"} <= names
    assert "Name: awe-altitude" in meta
    assert "License-Expression: MIT OR Apache-2.0" in meta
    for dep in ("numpy", "pandas", "xarray", "scipy"):
        assert f"Requires-Dist: {dep}" in meta, dep
    assert "Provides-Extra: netcdf" in meta and "Provides-Extra: sweep" in meta and "Provides-Extra: fmu" in meta
    # h5netcdf 1.9 no longer pulls h5py, its HDF5 reader: the extra names both
    for dep in ("h5netcdf", "h5py"):
        assert re.search(rf"^Requires-Dist: {dep}\b.*extra == 'netcdf'$", meta, re.M), dep
    assert "awe=awe._cli:main" in scripts.split() and "awe-sweep=awe.sweeps:main" in scripts.split(), scripts


def test_the_wheel_works_in_a_bare_venv(venv, tmp_path):
    py = venv / "bin" / "python"
    paths = [str(tmp_path / "r3.nc"), str(tmp_path / "r4.nc")]
    done = subprocess.run([str(py), "-c", SCRIPT, *paths], capture_output=True, text=True, cwd=tmp_path, env=bare_env(venv))
    assert done.returncode == 0, done.stderr[-3000:]
    got = json.loads(done.stdout)
    assert got["version"] == awe.__version__
    assert Path(got["module"]).is_relative_to(venv)
    # netCDF-3 (scipy, a required dependency) and netCDF-4 (HDF5: the
    # [netcdf] extra's h5netcdf over h5py) both read back
    assert got["netcdf_equal"] == [True, True]
    # (netCDF-3 classic or 64-bit offset: CDF\x01 or CDF\x02; HDF5's signature)
    three, four = (bytes.fromhex(m) for m in got["netcdf_magic"])
    assert three in (b"CDF\x01", b"CDF\x02") and four == b"\x89HDF", got["netcdf_magic"]
    print(f"bare venv: h5netcdf {got['h5netcdf']}, h5py {got['h5py']}")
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
    # The console scripts are there and know their version.
    for script in ("awe", "awe-sweep"):
        version = subprocess.run([str(venv / "bin" / script), "--version"], capture_output=True, text=True)
        assert version.returncode == 0 and version.stdout.strip() == f"{script} {awe.__version__}", version


# study.json's one number that differs from run to run: the study's own
# wall time.
WALL_TIME = re.compile(rb'("wall_time_s": )[0-9.e+-]+')


def test_awe_study_of_the_wheel_writes_the_study_json_of_the_binary(venv, tmp_path):
    assert AWE_BIN.exists(), f"{AWE_BIN} missing: build it with `cargo build --release -p awe-cli`"
    runs = {}
    for name, awe_cmd, env in [("wheel", "awe", bare_env(venv)), ("binary", str(AWE_BIN), None)]:
        cwd = tmp_path / name
        cwd.mkdir()
        done = subprocess.run([awe_cmd, "study", "--out", "out"], cwd=cwd, env=env, capture_output=True)
        assert done.returncode == 0, done.stderr.decode()[-3000:]
        runs[name] = (done.stdout, (cwd / "out" / "study.json").read_bytes(), sorted(p.name for p in (cwd / "out").iterdir()))
    (out, study, files), (want_out, want_study, want_files) = runs["wheel"], runs["binary"]
    assert out == want_out and files == want_files
    assert len(WALL_TIME.findall(study)) == 1, "study.json has one wall time"
    assert WALL_TIME.sub(rb"\1T", study) == WALL_TIME.sub(rb"\1T", want_study)


def test_every_readme_snippet_runs_as_printed_with_the_wheel(venv, tmp_path):
    blocks = readme_snippets.for_the_wheel()
    assert blocks, "the README has no snippet to run"
    env = bare_env(venv)
    for block in blocks:
        if block.language == "sh":
            cmd = ["bash", "-e", "-o", "pipefail", "-c", block.code]
        else:
            cmd = [str(venv / "bin" / "python"), "-c", block.code]
        done = subprocess.run(cmd, cwd=tmp_path, env=env, capture_output=True, text=True)
        assert done.returncode == 0, f"README.md line {block.line} ({block.language}):\n{done.stderr[-3000:]}"
    # What the quick start says it makes is there.
    for made in ("out/study/study.json", "out/study/report.html", "out/remote.csv", "out/compare/compare.json", "lidar.csv"):
        assert (tmp_path / made).is_file(), made
    season = json.loads((tmp_path / "season.json").read_text())
    assert "error" not in season and season["record"]["path"] == "season.csv", season["record"]
    # two weeks of 10-minute rows, resampled onto 30-minute intervals
    lidar = json.loads((tmp_path / "out" / "lidar" / "study.json").read_text())
    assert lidar["record"]["path"] == "lidar.csv" and lidar["record"]["intervals"] == 14 * 48, lidar["record"]

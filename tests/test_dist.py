"""The release artifacts of scripts/dist and their checker (scripts/artifacts.py).

The cross builds (aarch64 Linux, x86_64 Windows, x86_64 Linux against glibc
2.17, the manylinux wheel) take longer than the whole test suite may, so
scripts/dist runs this file on what it wrote (AWE_DIST=dist): then every
test below checks the release artifacts, and the x86_64 Linux FMU of dist/
runs a season equal to `awe run`. In the test suite (AWE_DIST unset) the
same tests run on an FMU pair that the packager writes from the host build,
and the checker is tested against the host library itself: its readings
equal binutils' (nm, objdump), and it reports a binary in the wrong
platform folder and a GLIBC symbol newer than 2.17.
"""

import hashlib
import json
import importlib.util
import os
import re
import shutil
import subprocess
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from fmuhelp import ROOT, TARGET, TAU, assert_rel, per_interval, record_wind, run, trajectory

spec = importlib.util.spec_from_file_location("artifacts", ROOT / "scripts" / "artifacts.py")
artifacts = importlib.util.module_from_spec(spec)
sys.modules["artifacts"] = artifacts  # dataclasses look their module up there
spec.loader.exec_module(artifacts)

HOST_LIB = TARGET / "release" / "libawe_fmu.so"
PACKAGER = TARGET / "release" / "awe-fmu-package"
RELEASE = "AWE_DIST" in os.environ
# every platform scripts/dist builds: FMI 3 tuple -> (FMI 2 folder, file)
PLATFORMS = {
    "x86_64-linux": ("linux64", "AweTurbine.so"),
    "aarch64-linux": ("aarch64-linux", "AweTurbine.so"),
    "x86_64-windows": ("win64", "AweTurbine.dll"),
}


def lines(cmd):
    return subprocess.run(cmd, capture_output=True, text=True, check=True).stdout.splitlines()


@pytest.fixture(scope="module")
def dist(fmu, tmp_path_factory):
    """scripts/dist's output (AWE_DIST), else a dist/ of the host build: the
    two FMUs (x86_64 Linux only) and SHA256SUMS, written by the packager."""
    if RELEASE:
        return Path(os.environ["AWE_DIST"])
    out = tmp_path_factory.mktemp("dist")
    subprocess.run(
        [PACKAGER, "--lib", HOST_LIB, "--out", out / "AweTurbine.fmu", "--out3", out / "AweTurbine-fmi3.fmu"],
        check=True,
    )
    sums = [f"{hashlib.sha256(p.read_bytes()).hexdigest()}  {p.name}" for p in sorted(out.iterdir())]
    (out / "SHA256SUMS").write_text("\n".join(sums) + "\n")
    return out


def test_the_checker_reads_exports_and_glibc_versions_as_binutils_does():
    b = artifacts.read_binary(HOST_LIB.read_bytes())
    assert (b.format, b.machine) == ("ELF", "EM_X86_64")
    nm = {ln.split()[-1] for ln in lines(["nm", "-D", "--defined-only", str(HOST_LIB)]) if " T " in ln}
    assert b.fmi_exports() == {s for s in nm if s.startswith(("fmi2", "fmi3"))}
    # the 75 functions of fmi3Functions.h (fmu/tests/ffi3.rs lists them)
    ffi3 = (ROOT / "fmu" / "tests" / "ffi3.rs").read_text()
    header = set(re.findall(r'^    "(fmi3\w+)",$', ffi3, re.M))
    assert len(header) == 75 and {s for s in b.fmi_exports() if s.startswith("fmi3")} == header
    versions = {tuple(map(int, v.split("."))) for ln in lines(["objdump", "-T", str(HOST_LIB)]) for v in re.findall(r"GLIBC_([\d.]+)", ln)}
    assert b.newest_glibc() == max(versions)


def test_the_checker_reports_wrong_platforms_exports_and_glibc(tmp_path):
    reference = artifacts.read_binary(HOST_LIB.read_bytes()).fmi_exports()
    # the host library in all three platform folders: right only for x86_64 Linux
    fmu = tmp_path / "mixed.fmu"
    bins = [a for p in PLATFORMS for a in ("--binary", f"{p}={HOST_LIB}")]
    subprocess.run([PACKAGER, *bins, "--out", tmp_path / "mixed2.fmu", "--out3", fmu], check=True)
    problems = [p for p in artifacts.check_fmu(fmu, reference) if "GLIBC" not in p]
    assert len(problems) == 2, problems
    assert "binaries/aarch64-linux: is ELF EM_X86_64, aarch64-linux needs ELF EM_AARCH64" in problems[0]
    assert "binaries/x86_64-windows: is ELF EM_X86_64, x86_64-windows needs PE AMD64" in problems[1]
    ok = artifacts.Binary("ELF", "EM_X86_64", set(reference), glibc=[(2, 2, 5), (2, 17)])
    assert artifacts.check_binary("lib", "x86_64-linux", ok, reference) == []
    new = artifacts.Binary("ELF", "EM_X86_64", set(reference), glibc=[(2, 17), (2, 34)])
    assert artifacts.check_binary("lib", "x86_64-linux", new, reference) == [
        "lib: needs GLIBC_2.34, newer than the baseline GLIBC_2.17"
    ]
    short = artifacts.Binary("PE", "AMD64", set(reference) - {"fmi3DoStep"}, imports={"kernel32.dll", "libwinpthread-1.dll"})
    got = artifacts.check_binary("dll", "win64", short, reference)
    assert len(got) == 2 and "missing ['fmi3DoStep']" in got[0] and "libwinpthread-1.dll" in got[1], got


def test_the_checker_holds_windows_imports_against_what_windows_10_ships(monkeypatch):
    reference = artifacts.read_binary(HOST_LIB.read_bytes()).fmi_exports()
    fns = {("kernel32.dll", "CloseHandle"), ("bcryptprimitives.dll", "ProcessPrng"), ("ntdll.dll", "NtReadFile")}
    dll = artifacts.Binary("PE", "AMD64", set(reference), imports={d for d, _ in fns}, functions=fns)
    assert artifacts.check_binary("dll", "win64", dll, reference) == []
    assert artifacts.windows_needed(dll) == (artifacts.WINDOWS_10, ["bcryptprimitives.dll!ProcessPrng"], [])
    # a function the list does not know is reported by name, to be looked up
    odd = artifacts.Binary("PE", "AMD64", set(reference), imports={"kernel32.dll"}, functions={("kernel32.dll", "GetSystemCpuSetInformation")})
    (problem,) = artifacts.check_binary("dll", "win64", odd, reference)
    assert "kernel32.dll!GetSystemCpuSetInformation" in problem and "WINDOWS_IMPORTS" in problem, problem
    # a binary that needs more than the promised minimum is refused
    monkeypatch.setattr(artifacts, "WINDOWS_MINIMUM", artifacts.WINDOWS_8)
    assert artifacts.check_binary("dll", "win64", dll, reference) == [
        "dll: needs Windows 10 (bcryptprimitives.dll!ProcessPrng), newer than the Windows 8 the README promises"
    ]


def test_the_readme_promises_the_windows_the_checker_holds():
    readme = " ".join((ROOT / "README.md").read_text(encoding="utf-8").split())
    assert f"x86_64 Windows {artifacts.WINDOWS_NAMES[artifacts.WINDOWS_MINIMUM].removeprefix('Windows ')} or newer" in readme
    assert "`ProcessPrng` of `bcryptprimitives.dll`" in readme


def test_the_fmus_have_every_platform_folder_documentation_and_sources(dist):
    built = PLATFORMS if RELEASE else {"x86_64-linux": PLATFORMS["x86_64-linux"]}
    for name, version in [("AweTurbine.fmu", 2), ("AweTurbine-fmi3.fmu", 3)]:
        with zipfile.ZipFile(dist / name) as z:
            names = set(z.namelist())
            readme = z.read("sources/README.md").decode()
        libs = {n for n in names if n.startswith("binaries/")}
        assert libs == {f"binaries/{t if version == 3 else f2}/{file}" for t, (f2, file) in built.items()}, name
        assert {"modelDescription.xml", "documentation/index.html", "sources/Cargo.toml", "sources/fmu/src/lib.rs"} <= names
        assert "cargo build --release -p awe-fmu --lib" in readme and "buildDescription.xml" in readme
        assert validate_fmu(str(dist / name)) == [], name


def test_every_binary_passes_the_checker_and_the_sums_are_right(dist):
    reference = artifacts.read_binary(HOST_LIB.read_bytes()).fmi_exports()
    problems = artifacts.check_sums(dist)
    for fmu in sorted(dist.glob("*.fmu")):
        found = artifacts.check_fmu(fmu, reference)
        # the host build links against this machine's glibc; only dist's
        # zig-linked binaries hold the 2.17 baseline
        problems += found if RELEASE else [p for p in found if "GLIBC" not in p]
    if RELEASE:
        wheels = sorted(dist.glob("awe_altitude-*.whl"))
        assert len(wheels) == 1, wheels
        problems += artifacts.check_wheel(wheels[0])
    assert problems == []


def test_the_x86_64_linux_fmu_runs_a_season_equal_to_awe_run(dist, awe, tmp_path):
    """The FMI 2.0 FMU of dist/ (in a release: linked against glibc 2.17 by
    zig) on the default record, external setpoint = awe run's altitudes."""
    wind = record_wind(ROOT / "planner" / "data" / "default_record.csv")
    t = trajectory(awe, tmp_path, "--sensor", "multiple", "--objective", "expected-energy")
    fmu = tmp_path / "AweTurbine.fmu"
    shutil.copy(dist / "AweTurbine.fmu", fmu)
    r = per_interval(run(str(fmu), wind, t["altitude_m"], TAU, {"controller": 1}))
    assert np.array_equal(r["altitude"], t["altitude_m"])
    assert_rel(r["net_power"], t["net_kw"])
    assert_rel(r["energy"][-1], t["net_kw"].sum() * TAU / 3600.0)


def normal_dependencies(package):
    """The names of every crate `package` links (its normal dependencies,
    transitively), from cargo's resolve of the workspace."""
    meta = json.loads(
        subprocess.run(
            ["cargo", "metadata", "--format-version", "1", "--offline", "--locked"],
            cwd=ROOT,
            capture_output=True,
            text=True,
            check=True,
        ).stdout
    )
    names = {p["id"]: p["name"] for p in meta["packages"]}
    nodes = {n["id"]: n for n in meta["resolve"]["nodes"]}
    start = next(i for i, name in names.items() if name == package)
    seen, todo = set(), [start]
    while todo:
        for dep in nodes[todo.pop()]["deps"]:
            if any(k["kind"] is None for k in dep["dep_kinds"]) and dep["pkg"] not in seen:
                seen.add(dep["pkg"])
                todo.append(dep["pkg"])
    return {names[i] for i in seen}


def test_the_fmu_links_the_science_only():
    # The Python extension links the CLI (the wheel's `awe` program); the
    # FMU's library must not: no argument parser, figures, progress bars or
    # TOML in what an importer loads.
    fmu = normal_dependencies("awe-fmu")
    assert "awe-planner" in fmu
    assert not fmu & {"awe-cli", "clap", "plotters", "indicatif", "toml", "pyo3"}, sorted(fmu)
    # the cross-check: the same walk finds them in the extension
    assert {"awe-cli", "clap", "plotters", "indicatif", "toml", "pyo3"} <= normal_dependencies("awe-python")

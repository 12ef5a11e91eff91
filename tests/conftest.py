"""Fixtures of the FMU tests: the packaged FMU, its model description and
extracted directory, the `awe` CLI, and a factory of FMU2Slave wrappers
(helpers live in fmuhelp.py, a plain module)."""

import subprocess

import pytest
from fmpy import read_model_description

from fmuhelp import FMU, ROOT, TARGET, Slave


@pytest.fixture(scope="session")
def fmu():
    """Path of the packaged FMU (built by scripts/package-fmu when missing)."""
    if not FMU.exists():
        subprocess.check_call([str(ROOT / "scripts" / "package-fmu")], cwd=ROOT)
    return str(FMU)


@pytest.fixture(scope="session")
def model_description(fmu):
    return read_model_description(fmu)


@pytest.fixture(scope="session")
def awe():
    """Path of the release `awe` CLI (built when missing)."""
    exe = TARGET / "release" / "awe"
    if not exe.exists():
        subprocess.check_call(["cargo", "build", "--release", "-p", "awe-cli", "--bin", "awe"], cwd=ROOT)
    return str(exe)


@pytest.fixture(scope="session")
def unzipdir(fmu, tmp_path_factory):
    from fmpy import extract

    return extract(fmu, unzipdir=str(tmp_path_factory.mktemp("AweTurbine")))


@pytest.fixture
def slave(unzipdir, model_description):
    """A factory of Slaves, freed after the test."""
    made = []

    def make(name="slave"):
        s = Slave(unzipdir, model_description, name)
        made.append(s)
        return s

    yield make
    for s in made:
        try:
            s.free()
        except Exception:
            pass

"""Fixtures of the FMU tests: the packaged FMU, its model description and
extracted directory, the `awe` CLI, and a factory of FMU2Slave wrappers
(helpers live in fmuhelp.py, a plain module)."""

import os
import subprocess

import pytest
from fmpy import read_model_description

from fmuhelp import FMU, ROOT, TARGET, Slave


def _given(path):
    """An FMU of AWE_FMU_DIR (scripts/dist's folder) must be there: the
    packager writes target/fmu/, not that folder."""
    if "AWE_FMU_DIR" in os.environ and not path.exists():
        pytest.fail(f"{path} is missing (AWE_FMU_DIR={os.environ['AWE_FMU_DIR']})", pytrace=False)


@pytest.fixture(scope="session")
def fmu():
    """Path of the packaged FMU (built by scripts/package-fmu when missing)."""
    _given(FMU)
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


def _factory(cls, unzipdir, model_description, default_name):
    """Yields a factory of `cls` instances and frees them after the test."""
    made = []

    def make(name=default_name):
        s = cls(unzipdir, model_description, name)
        made.append(s)
        return s

    yield make
    for s in made:
        try:
            s.free()
        except Exception:
            pass


@pytest.fixture
def slave(unzipdir, model_description):
    """A factory of Slaves, freed after the test."""
    yield from _factory(Slave, unzipdir, model_description, "slave")


@pytest.fixture(scope="session")
def fmu3():
    """Path of the packaged FMI 3.0 FMU (built by scripts/package-fmu when missing)."""
    from fmuhelp import FMU3

    _given(FMU3)
    if not FMU3.exists():
        subprocess.check_call([str(ROOT / "scripts" / "package-fmu")], cwd=ROOT)
    return str(FMU3)


@pytest.fixture(scope="session")
def model_description3(fmu3):
    return read_model_description(fmu3)


@pytest.fixture(scope="session")
def unzipdir3(fmu3, tmp_path_factory):
    from fmpy import extract

    return extract(fmu3, unzipdir=str(tmp_path_factory.mktemp("AweTurbine-fmi3")))


@pytest.fixture
def slave3(unzipdir3, model_description3):
    """A factory of FMI 3 Slaves, freed after the test."""
    from fmuhelp import Slave3

    yield from _factory(Slave3, unzipdir3, model_description3, "slave3")

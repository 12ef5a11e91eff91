"""The `awe` package ships its types (py.typed, the extension's stub
`_awe.pyi`): the package type-checks under mypy, a user's code is checked
against the stub (a right call passes, a wrong keyword is caught), and the
signatures the stub restates from the Python wrappers are theirs."""

import ast
import inspect
import subprocess
import sys
from pathlib import Path

import pytest

PYTHON_DIR = Path(__file__).resolve().parents[1]


@pytest.fixture(scope="module")
def cache(tmp_path_factory):
    """One mypy cache for the module's runs (the first fills it with numpy's
    and pandas' types), removed with pytest's temporary folders."""
    return tmp_path_factory.mktemp("mypy-cache")


def mypy(cache, *args):
    return subprocess.run(
        [sys.executable, "-m", "mypy", "--cache-dir", str(cache), "--no-error-summary", *args],
        cwd=PYTHON_DIR,
        capture_output=True,
        text=True,
        timeout=600,
    )


def test_the_package_and_its_stub_type_check(cache):
    r = mypy(cache, "-p", "awe")
    assert r.returncode == 0, r.stdout + r.stderr


def test_user_code_is_checked_against_the_stub(cache, tmp_path):
    good = tmp_path / "good.py"
    good.write_text(
        "import awe\n"
        "rec: awe.Record = awe.Record.from_xarray(None, speed='u', height_offset=2.0)\n"
        "reveal_type(awe.Record.from_arrays)\n"
    )
    r = mypy(cache, str(good))
    assert r.returncode == 0, r.stdout + r.stderr
    # The constructor as the stub types it: the wrapper's parameters.
    shown = r.stdout.split("Revealed type is", 1)[1]
    assert all(f"{p}:" in shown for p in ("times", "gates_m", "speeds", "fill")) and "-> awe._awe.Record" in shown, shown
    bad = tmp_path / "bad.py"
    bad.write_text("import awe\nawe.Record.from_xarray(None, spead='u')\n")
    r = mypy(cache, str(bad))
    assert r.returncode == 1 and 'Unexpected keyword argument "spead"' in r.stdout, r.stdout + r.stderr


def test_the_stub_restates_the_wrappers_signatures():
    """Record's constructors as the stub types them have the names, order,
    kinds and defaults of the functions awe/records.py attaches."""
    from awe import records

    tree = ast.parse((PYTHON_DIR / "awe" / "_awe.pyi").read_text())
    record = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Record")
    stubbed = {f.name: f for f in record.body if isinstance(f, ast.FunctionDef)}
    for name in ("from_arrays", "from_pandas", "from_xarray"):
        stub = stubbed[name].args
        want = inspect.signature(getattr(records, name)).parameters
        assert [a.arg for a in stub.args] == list(want), name
        defaults = [ast.literal_eval(d) for d in stub.defaults]
        assert defaults == [p.default for p in want.values() if p.default is not inspect.Parameter.empty], name

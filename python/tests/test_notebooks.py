"""The notebooks of examples/notebooks, executed as a reader would run them
(nbclient on an ipykernel of this interpreter) on a small record: every cell
must run, their own assertions included (the FMU notebook checks the FMU
against awe.run). They are committed without outputs; they run in a
temporary working directory, so what they write stays there."""

from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = Path(__file__).resolve().parents[2] / "examples" / "notebooks"
ALL = sorted(p.name for p in NOTEBOOKS.glob("*.ipynb"))


def test_the_notebooks_are_there():
    assert {"quickstart.ipynb", "fmu_in_fmpy.ipynb", "sweep_localcluster.ipynb"} <= set(ALL)


@pytest.mark.parametrize("name", ALL)
def test_notebook_is_committed_without_outputs(name):
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    nbformat.validate(nb)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert cell.outputs == [] and cell.execution_count is None, f"{name}: a cell has outputs"


@pytest.mark.parametrize("name", ALL)
def test_notebook_runs(name, tmp_path, monkeypatch):
    # Four days of the embedded season: every cell in seconds.
    monkeypatch.setenv("AWE_NOTEBOOK_DAYS", "4")
    nb = nbformat.read(NOTEBOOKS / name, as_version=4)
    client = NotebookClient(nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    errors = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs if o.output_type == "error"]
    assert not errors, errors
    # The quick start and the FMU notebook draw their figures.
    if name != "sweep_localcluster.ipynb":
        images = [o for c in nb.cells for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
        assert images, f"{name}: no figure"

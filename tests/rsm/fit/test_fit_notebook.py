"""The tutorial notebook notebooks/01-design-and-fit.ipynb runs top to bottom."""

from pathlib import Path

import nbformat
from nbclient import NotebookClient

NOTEBOOK = Path(__file__).resolve().parents[3] / "notebooks" / "01-design-and-fit.ipynb"


def test_design_and_fit_notebook_executes():
    nb = nbformat.read(NOTEBOOK, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code"), \
        "commit the notebook without outputs"
    NotebookClient(nb, timeout=120, kernel_name="python3",
                   resources={"metadata": {"path": str(NOTEBOOK.parent)}}).execute()
    text = "".join(o.get("text", "") for c in nb.cells if c.cell_type == "code"
                   for o in c.outputs)
    # MMA-C Table 7.6 / R rsm: Time*Temp p = 0.1694 > 0.1 is eliminated first
    assert "Time*Temp" in text and "remove" in text

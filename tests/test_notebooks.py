"""Every tutorial notebook in notebooks/ runs top to bottom (committed without outputs)."""

from pathlib import Path

import nbformat
import pytest
from nbclient import NotebookClient

NOTEBOOKS = sorted((Path(__file__).resolve().parents[1] / "notebooks").glob("*.ipynb"))
#: seconds per cell; the slowest cell (04's quick case study) takes about a minute here
CELL_TIMEOUT = 600
#: Figures each notebook shows (issue 23: figures built without pyplot printed as
#: "<Figure size 500x400 with 1 Axes>" until the notebooks asked for inline display).
IMAGES = {"01-design-and-fit": 5, "02-decay-traces": 1, "03-refit-published-models": 1,
          "04-case-study": 6}


def test_there_are_notebooks():
    assert NOTEBOOKS


@pytest.mark.slow
@pytest.mark.parametrize("path", NOTEBOOKS, ids=[p.stem for p in NOTEBOOKS])
def test_notebook_runs_and_is_committed_without_outputs(path, tmp_path):
    nb = nbformat.read(path, as_version=4)
    for cell in nb.cells:
        if cell.cell_type == "code":
            assert not cell.outputs and cell.execution_count is None, (
                f"{path.name}: commit notebooks without outputs (clear them first)")
    # The venv's own kernel: "python3" resolves to the interpreter running the tests. The
    # working folder is a scratch folder, so a notebook cannot write into the repository.
    client = NotebookClient(nb, timeout=CELL_TIMEOUT, kernel_name="python3",
                            resources={"metadata": {"path": str(tmp_path)}})
    client.execute()
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    errors = [o for o in outputs if o.output_type == "error"]
    assert not errors
    shown = [o for o in outputs if "image/png" in o.get("data", {})]
    unshown = [o["data"]["text/plain"] for o in outputs if "image/png" not in o.get("data", {})
               and "Figure size" in o.get("data", {}).get("text/plain", "")]
    assert not unshown, f"{path.name}: figures printed as text, not shown: {unshown}"
    assert len(shown) == IMAGES.get(path.stem, 0), f"{path.name}: {len(shown)} figures shown"

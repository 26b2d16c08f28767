"""The example notebook (``examples/paper_comparison.ipynb``) runs headless, start to end, with
no error, and draws its figures. The executed copy is kept as a test artifact
(``$FTAUV_ARTIFACTS``, default the test's temporary directory)."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

from conftest import REPO

nbformat = pytest.importorskip("nbformat")
nbclient = pytest.importorskip("nbclient")


def test_the_example_notebook_runs_headless(tmp_path):
    path = REPO / "examples" / "paper_comparison.ipynb"
    nb = nbformat.read(path, as_version=4)
    assert all(not c.get("outputs") for c in nb.cells if c.cell_type == "code"), "commit the notebook without outputs"
    # the kernel draws inline (PNG outputs) whatever backend the caller's environment names
    os.environ["MPLBACKEND"] = "module://matplotlib_inline.backend_inline"
    client = nbclient.NotebookClient(
        nb, timeout=600, kernel_name="python3", resources={"metadata": {"path": str(tmp_path)}}
    )
    client.execute()
    out = Path(os.environ.get("FTAUV_ARTIFACTS", tmp_path)) / "paper_comparison.executed.ipynb"
    out.parent.mkdir(parents=True, exist_ok=True)
    nbformat.write(nb, out)
    outputs = [o for c in nb.cells if c.cell_type == "code" for o in c.outputs]
    assert not [o for o in outputs if o.output_type == "error"]
    images = [o for o in outputs if o.output_type == "display_data" and "image/png" in o.get("data", {})]
    assert len(images) == 3, f"{len(images)} figures"
    text = "".join(o.get("text", "") for o in outputs if o.output_type == "stream")
    assert "holds in" in text and "ValueError: scenario `paper`: dt_s" in text
    tables = [o for o in outputs if o.output_type == "execute_result" and "text/html" in o.get("data", {})]
    assert tables and "ft-output" in tables[0]["data"]["text/html"]

"""Run the book's notebooks with papermill and read what they computed.

Each notebook runs in a fresh kernel, in its own working directory. A notebook that
raises fails its test with the failing cell's error. Values come from the notebooks'
``myst_nb.glue`` records (the same values the book's text shows) and from the files
they write.
"""

from __future__ import annotations

import ast
import base64
import io
import re
from pathlib import Path

import nbformat
import papermill
import pytest

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOKS = ROOT / "notebooks"
GLUE_MIME = "application/papermill.record/text/plain"
ALL = sorted(p.stem for p in NOTEBOOKS.glob("*.ipynb"))
#: Parameters of the test runs; every other notebook runs with the book's own.
PARAMETERS = {"modelling-choices": dict(scs_iterations=2000)}


def run_notebook(path: Path, workdir: Path, parameters: dict | None = None, timeout: int = 1800):
    """Execute ``path`` with papermill in ``workdir``; fail the test with the cell's error if it raises."""
    workdir.mkdir(parents=True, exist_ok=True)
    out = workdir / path.name
    try:
        papermill.execute_notebook(
            str(path),
            str(out),
            parameters=parameters or {},
            kernel_name="python3",
            # the kernel's working directory, given to nbclient: papermill's cwd= changes this whole
            # process's directory, which notebooks run side by side in threads raced for
            resources={"metadata": {"path": str(workdir)}},
            progress_bar=False,
            execution_timeout=timeout,
        )
    except papermill.PapermillExecutionError as exc:
        pytest.fail(
            f"{path.name}: cell {exc.exec_count} raised {exc.ename}: {exc.evalue}\n--- the cell ---\n{exc.source}",
            pytrace=False,
        )
    return nbformat.read(out, as_version=4)


def toc_notebooks() -> list[str]:
    """The notebooks (names) that _toc.yml puts in the book."""
    files = re.findall(r"file:\s*notebooks/([\w-]+)", (ROOT / "_toc.yml").read_text())
    assert files, "_toc.yml lists no notebooks"
    return files


def glued(nb) -> dict:
    """The values a notebook glued with ``myst_nb.glue``, parsed from their text form."""
    values = {}
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            meta = out.get("metadata", {}).get("scrapbook")
            if meta and GLUE_MIME in out.get("data", {}):
                text = out["data"][GLUE_MIME]
                try:
                    values[meta["name"]] = ast.literal_eval(text)
                except (ValueError, SyntaxError):
                    values[meta["name"]] = text
    return values


def images(nb) -> list:
    """The PNG images a notebook displayed, decoded (arrays of shape (height, width, channels))."""
    import matplotlib.image

    found = []
    for cell in nb.cells:
        for out in cell.get("outputs", []):
            data = out.get("data", {})
            if "image/png" in data:
                found.append(matplotlib.image.imread(io.BytesIO(base64.b64decode(data["image/png"])), format="png"))
    return found


def html_outputs(nb) -> list[str]:
    """The text/html outputs of a notebook."""
    return [
        out["data"]["text/html"]
        for cell in nb.cells
        for out in cell.get("outputs", [])
        if "text/html" in out.get("data", {})
    ]


def assert_image_file(path: Path) -> None:
    """``path`` is a PNG file with a non-empty picture (not one flat colour)."""
    import matplotlib.image

    assert path.is_file(), f"{path} was not written"
    img = matplotlib.image.imread(path)
    assert img.shape[0] > 100 and img.shape[1] > 100, img.shape
    assert img.std() > 0.01, f"{path} is a blank image"

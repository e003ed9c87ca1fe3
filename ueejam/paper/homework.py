"""Homework from the book's notebooks, graded by otter-grader.

``python -m ueejam homework notebooks/roadmap.ipynb --out hw`` writes

- ``hw/student/<name>.ipynb``: each notebook without its solutions
  (:func:`ueejam.paper.exercises.student_notebook`), outputs cleared: the page, its
  exercises, their skeletons and the check cells, which run the public cases;
- ``hw/autograder/tests/<label>.py``: the check of every exercise the notebooks check,
  hidden cases included;
- ``hw/autograder.zip``: otter's autograder of those checks (``otter generate``).

A submission is graded against the zip by ``otter run -a hw/autograder.zip -o DIR
submission.ipynb`` (or :func:`grade`), in the current environment, without Docker: otter runs the notebook,
each ``grader.check(label)`` then runs every case of that check, hidden ones included,
and the score is the share of cases passed, times the check's points.
"""

from __future__ import annotations

from pathlib import Path

import nbformat

from . import exercises

#: nbclient's tag for cells it does not run: the book's skeleton cells carry it (their ``...`` would
#: raise), a submission's filled-in answers must run.
SKIP_TAG = "skip-execution"


def assignment_notebook(nb):
    """The student's notebook of a homework: ``nb`` without solutions, outputs and the skip tag."""
    nb = exercises.student_notebook(nb)
    for cell in nb.cells:
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = [], None
            tags = [t for t in cell.metadata.get("tags", []) if t != SKIP_TAG]
            if tags:
                cell.metadata["tags"] = tags
            else:
                cell.metadata.pop("tags", None)
    return nb


def make_assignment(notebooks: list[Path], out: Path, requirements: Path | None = None) -> Path:
    """Write the homework of ``notebooks`` into ``out`` (module docstring); returns the autograder zip.

    ``requirements`` is a pip requirements file for otter's grading image (Gradescope, Docker);
    ``otter run`` grades in the current environment and needs none.
    """
    from otter.generate import main as otter_generate

    labels: list[str] = []
    (out / "student").mkdir(parents=True, exist_ok=True)
    for path in notebooks:
        nb = nbformat.read(path, as_version=4)
        checked = exercises.checked_labels(nb)
        if not checked:
            raise ValueError(f"{path}: no check cell (tag {exercises.CHECK_TAG!r}) to grade")
        labels += [label for label in checked if label not in labels]
        nbformat.write(assignment_notebook(nb), out / "student" / Path(path).name)
    tests = exercises.write_checks(out / "autograder" / "tests", labels, public=False)
    zip_path = (out / "autograder.zip").resolve()
    otter_generate(  # with every optional file named or refused: otter looks in no working directory
        tests_dir=str(tests.resolve()),
        output_path=str(zip_path),
        no_config=True,
        no_environment=True,
        requirements=None if requirements is None else str(Path(requirements).resolve()),
        no_requirements=requirements is None,
    )
    return zip_path


def grade(submission: Path, autograder: Path) -> dict[str, tuple[float, float]]:
    """Grade one submitted notebook with the autograder zip (``otter run``, in a process of its own: otter
    changes the working directory while it grades): exercise label -> (score, points)."""
    import json
    import subprocess
    import sys
    import tempfile

    with tempfile.TemporaryDirectory(prefix="ueejam-grade-") as out:
        cmd = [sys.executable, "-m", "otter", "run", "-a", str(Path(autograder).resolve()), "-o", out]
        res = subprocess.run([*cmd, str(Path(submission).resolve())], capture_output=True, text=True, cwd=out)
        results = Path(out) / "results.json"
        if res.returncode != 0 or not results.is_file():
            raise RuntimeError(f"otter run failed on {submission} (exit {res.returncode}): {res.stderr[-2000:]}")
        tests = json.loads(results.read_text())["tests"]
    return {t["name"]: (float(t["score"]), float(t["max_score"])) for t in tests if "max_score" in t}

"""The public checks of the book's exercises, run by the student with otter-grader.

Each exercise that has an answer to check (a coding exercise, or one whose answer is a
number) has a check named by the exercise's label, ``checks/<label>.py`` beside this module,
in otter-grader's OK format: its public cases (``"hidden": False``) are what the student
runs on the page, and its hidden cases join them in the homework's autograder. On a page::

    from ueejam.paper.exercises import grader
    grader = grader()
    ...                                   # the student's answer
    grader.check("tb-ex-speed")           # says "passed", or what is wrong

The checks ship with the package, so a downloaded notebook finds them wherever it runs.
``otter`` is imported only when a check runs: ``import ueejam`` does not need it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

#: Where the checks live: one OK-format file per exercise label.
CHECKS_DIR = Path(__file__).resolve().parent / "checks"


def check_path(label: str) -> Path:
    """The file of the check of exercise ``label``; ValueError naming the known labels if there is none."""
    path = CHECKS_DIR / f"{label}.py"
    if not path.is_file():
        raise ValueError(f"no check for exercise {label!r}; the checks are: {', '.join(check_labels())}")
    return path


def check_labels() -> list[str]:
    """The labels of every exercise that has a check, sorted."""
    return sorted(p.stem for p in CHECKS_DIR.glob("*.py"))


def grader():
    """An otter-grader ``Notebook`` whose ``check(label)`` runs the public cases of that exercise's check."""
    import otter

    return otter.Notebook(tests_dir=str(CHECKS_DIR))


def run_check(label: str, namespace: dict[str, Any]):
    """Run every case of ``label``'s check, hidden ones included, in ``namespace`` (the tests' and the
    autograder's view); returns otter's test file, with ``passed_all`` and a printable summary."""
    from otter.test_files import OKTestFile

    test = OKTestFile.from_file(str(check_path(label)))
    test.run(namespace)
    return test

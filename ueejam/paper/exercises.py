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

import pprint
import re
from dataclasses import dataclass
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


def load_check(label: str) -> dict:
    """The OK-format spec (the file's ``test`` dict) of exercise ``label``'s check."""
    namespace: dict[str, Any] = {}
    exec(compile(check_path(label).read_text(), str(check_path(label)), "exec"), namespace)
    return namespace["test"]


def public_check(label: str) -> dict:
    """``label``'s check with its public cases only (``"hidden": False``): what the student runs."""
    spec = load_check(label)
    suites = [dict(s, cases=[c for c in s["cases"] if c.get("hidden") is False]) for s in spec["suites"]]
    return dict(spec, suites=suites)


def write_checks(folder: Path, labels: list[str] | None = None, public: bool = True) -> Path:
    """Write the checks of ``labels`` (default: all) into ``folder`` as OK-format files, only their
    public cases if ``public``; returns ``folder``."""
    folder.mkdir(parents=True, exist_ok=True)
    for label in check_labels() if labels is None else labels:
        spec = public_check(label) if public else load_check(label)
        (folder / f"{label}.py").write_text(f"OK_FORMAT = True\n\ntest = {pprint.pformat(spec, width=100)}\n")
    return folder


def grader():
    """An otter-grader ``Notebook`` whose ``check(label)`` runs the public cases of that exercise's check.

    The public cases are written to a temporary folder (otter runs every case of the files it
    is given); when otter grades a homework it replaces that folder by the autograder's, hidden
    cases included. The grader keeps no log: otter's ``.OTTER_LOG`` serves its submission zips,
    which the book does not use, and would land beside the notebook.
    """
    import tempfile

    import otter

    class Grader(otter.Notebook):
        def _log_event(self, *args, **kwargs) -> None:
            """No ``.OTTER_LOG`` in the working directory."""

    folder = write_checks(Path(tempfile.mkdtemp(prefix="ueejam-checks-")))
    return Grader(tests_dir=str(folder))


def run_check(label: str, namespace: dict[str, Any]):
    """Run every case of ``label``'s check, hidden ones included, in ``namespace`` (the tests' and the
    autograder's view); returns otter's test file, with ``passed_all`` and a printable summary."""
    from otter.test_files import OKTestFile

    test = OKTestFile.from_file(str(check_path(label)))
    test.run(namespace)
    return test


#: A MyST fence that opens an exercise, a solution, or a bound of a gated solution (``` or :::).
FENCE = re.compile(
    r"^\s*(?P<fence>`{3,}|:{3,})\{(?P<name>exercise|exercise-start|exercise-end|solution|solution-start|solution-end)\}\s*(?P<arg>\S*)"
)
#: The tag of the cell that runs an exercise's public check (``grader.check(label)``).
CHECK_TAG = "check"


@dataclass(frozen=True)
class Solution:
    """One solution of a page: the label of the exercise it solves, its text lines and its code cells.

    ``cells`` are the indices of the notebook's code cells inside a gated solution
    (``solution-start`` ... ``solution-end``); a ``solution`` directive has none.
    """

    label: str
    text: tuple[str, ...]
    code: tuple[str, ...]
    cells: tuple[int, ...]


def _closes(line: str, fence: str) -> bool:
    return re.fullmatch(rf"\s*{re.escape(fence[0])}{{{len(fence)},}}\s*", line) is not None


def _mark(cells: list[tuple[str, str]]) -> list:
    """Each cell's place: for a code cell the label of the gated solution it is in (or None); for a
    Markdown cell a list of (line, label or None, name of the directive the line belongs to or None)."""
    gated, marked = None, []
    for kind, source in cells:
        if kind != "markdown":
            marked.append(gated)
            continue
        lines, out, i = source.splitlines(), [], 0
        while i < len(lines):
            m = FENCE.match(lines[i])
            if not m:
                out.append((lines[i], gated, None))
                i += 1
                continue
            name, end = m["name"], i + 1
            while end < len(lines) and not _closes(lines[end], m["fence"]):
                end += 1
            if name == "solution-start":
                gated = m["arg"] or "?"
            label = {"solution": m["arg"] or "?", "exercise": gated}.get(name, gated)
            out += [(line, label, name) for line in lines[i : end + 1]]
            if name == "solution-end":
                gated = None
            i = end + 1
        marked.append(out)
    if gated is not None:
        raise ValueError(f"the solution of {gated} has a solution-start without its solution-end")
    return marked


def _cells(nb) -> list[tuple[str, str]]:
    return [(c.cell_type, c.source) for c in nb.cells]


def exercise_labels(nb) -> list[str]:
    """The labels of the exercises of a notebook (an ``nbformat`` notebook), in order."""
    return [
        line.split(":label:", 1)[1].strip()
        for marks in _mark(_cells(nb))
        if isinstance(marks, list)
        for line, label, name in marks
        if name in ("exercise", "exercise-start") and label is None and ":label:" in line
    ]


def solutions(nb) -> list[Solution]:
    """Every solution of a notebook: gated ones (their Markdown and code cells) and ``solution`` directives."""
    found: dict[str, dict] = {}
    for index, ((kind, source), marks) in enumerate(zip(_cells(nb), _mark(_cells(nb)), strict=True)):
        if kind != "markdown":
            if marks is not None:
                found.setdefault(marks, dict(text=[], code=[], cells=[]))
                found[marks]["code"].append(source)
                found[marks]["cells"].append(index)
            continue
        for line, label, _ in marks:
            if label is not None:
                found.setdefault(label, dict(text=[], code=[], cells=[]))["text"].append(line)
    return [Solution(label, tuple(s["text"]), tuple(s["code"]), tuple(s["cells"])) for label, s in found.items()]


def strip_markdown(text: str) -> str:
    """A Markdown page without its solutions (``solution`` directives and gated solutions)."""
    (marks,) = _mark([("markdown", text)])
    return "\n".join(line for line, label, _ in marks if label is None) + ("\n" if text.endswith("\n") else "")


def student_notebook(nb):
    """A copy of ``nb`` without its solutions: no cell of a gated solution, no solution text, and no
    output of a check cell (:data:`CHECK_TAG`: in the full book it ran on the solution's answer)."""
    import copy

    nb = copy.deepcopy(nb)
    kept = []
    for cell, marks in zip(nb.cells, _mark(_cells(nb)), strict=True):
        if cell.cell_type != "markdown":
            if marks is not None:
                continue
            if CHECK_TAG in cell.metadata.get("tags", []):
                cell.outputs, cell.execution_count = [], None
        else:
            text = "\n".join(line for line, label, _ in marks if label is None)
            if not text.strip():
                continue
            cell.source = text
        kept.append(cell)
    nb.cells = kept
    return nb


#: A check cell's call: ``grader.check("<label>")``.
CHECK_CALL = re.compile(r"""grader\.check\(\s*["']([\w-]+)["']""")


def checked_labels(nb) -> list[str]:
    """The exercise labels whose checks a notebook's check cells (:data:`CHECK_TAG`) run, in order."""
    return [
        label
        for cell in nb.cells
        if cell.cell_type == "code" and CHECK_TAG in cell.metadata.get("tags", [])
        for label in CHECK_CALL.findall(cell.source)
    ]

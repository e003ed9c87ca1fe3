"""Homework (ueejam/paper/homework.py): an assignment made from roadmap.ipynb, and two submissions graded.

``python -m ueejam homework`` writes the student notebook and otter-grader's autograder; otter
grades a submission whose answers are the page's solutions full marks, and one with a wrong
tangent in (18) and a count that forgets that (1) and (2) start at the second slot the
share of the cases those answers fail. Otter runs each submission in a kernel of its own.
"""

from __future__ import annotations

import nbformat
import pytest
from notebook_support import NOTEBOOKS

from ueejam.cli import main
from ueejam.paper import exercises
from ueejam.paper.homework import grade

pytestmark = pytest.mark.notebook  # otter executes the submissions

PAGE = NOTEBOOKS / "roadmap.ipynb"
#: Wrong answers a student would write: (18) with ||v||^2 itself instead of its tangent at v_f; (1)
#: and (2) counted from the first slot.
WRONG = {
    "rm-ex-dcp": """v, tau, v_f = cp.Variable(2), cp.Variable(pos=True), np.array([12.0, 4.0])
c2 = ueejam.Scenario().aircraft.c2
induced = c2 * cp.inv_pos(cp.norm(v))
con_11c = tau <= cp.norm(v)
con_18 = cp.square(tau) <= cp.sum_squares(v)""",
    "rm-ex-count": """def count(N, M):
    found = {"(1)": 2 * N, "(2)": 2 * N, "(3)": 2, "(4)": 2, "(21)": N * M, "(23)": N * M}
    return found | {key: N for key in ("(5)", "(6)", "(11b)", "(13)", "(17)", "(18)", "(19)")}""",
}
#: The wrong submission's scores: (18)'s public case fails, its hidden one passes (3 of 4 cases of 3
#: points); both cases of the count fail.
WRONG_SCORES = {"rm-ex-dcp": (2.25, 3.0), "rm-ex-count": (0.0, 2.0)}


def submission(student: nbformat.NotebookNode, answers: dict[str, str]) -> nbformat.NotebookNode:
    """The student notebook with the cell before each check cell (the answer's) replaced by ``answers``."""
    nb = nbformat.from_dict(student)
    for i, cell in enumerate(nb.cells):
        for label in exercises.checked_labels(nbformat.v4.new_notebook(cells=[cell])):
            nb.cells[i - 1].source = answers[label]
    return nb


@pytest.fixture(scope="module")
def assignment(tmp_path_factory):
    out = tmp_path_factory.mktemp("homework")
    assert main(["homework", str(PAGE), "--out", str(out)]) == 0
    return out


def test_the_assignment_holds_no_solution_and_every_check(assignment):
    student = nbformat.read(assignment / "student" / PAGE.name, as_version=4)
    assert exercises.solutions(student) == []
    assert exercises.checked_labels(student) == ["rm-ex-dcp", "rm-ex-count"]
    assert not any(c.get("outputs") for c in student.cells if c.cell_type == "code")
    for label in ("rm-ex-dcp", "rm-ex-count"):
        spec = exercises.load_check(label)
        hidden = [c for c in spec["suites"][0]["cases"] if c.get("hidden")]
        assert hidden and (assignment / "autograder" / "tests" / f"{label}.py").read_text().count("'hidden': True")
    assert (assignment / "autograder.zip").stat().st_size > 0


def test_otter_grades_a_right_and_a_wrong_submission(assignment, tmp_path):
    student = nbformat.read(assignment / "student" / PAGE.name, as_version=4)
    right = {s.label: "\n".join(s.code) for s in exercises.solutions(nbformat.read(PAGE, as_version=4))}
    scores = {}
    for name, answers in (("right", right), ("wrong", WRONG)):
        path = tmp_path / f"{name}.ipynb"
        nbformat.write(submission(student, answers), path)
        scores[name] = grade(path, assignment / "autograder.zip")
    print(f"\nscores: {scores}")
    assert scores["right"] == {"rm-ex-dcp": (3.0, 3.0), "rm-ex-count": (2.0, 2.0)}
    assert scores["wrong"] == WRONG_SCORES

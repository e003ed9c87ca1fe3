"""The exercises' checks (ueejam/paper/exercises.py, ueejam/paper/checks/) and the removal of solutions.

Every check belongs to an exercise of a notebook, which runs it in a cell tagged ``check``
after the exercise's solution and outside it; every check has public cases (the student's),
and may have hidden ones (the homework's autograder adds them). Roadmap's checks pass the page's solutions and reject
the wrong answers a student would write. The solutions come out of a page whole: gated
ones with their code cells, directives, and the check cells' outputs.
"""

from __future__ import annotations

import nbformat
import numpy as np
import pytest
from notebook_support import NOTEBOOKS

import ueejam
from ueejam.paper import exercises

cp = pytest.importorskip("cvxpy")


def _notebooks() -> dict[str, nbformat.NotebookNode]:
    return {p.stem: nbformat.read(p, as_version=4) for p in sorted(NOTEBOOKS.glob("*.ipynb"))}


def test_every_check_is_run_by_its_page_after_its_solution_and_outside_it():
    checked = {}
    for name, nb in _notebooks().items():
        labels = exercises.exercise_labels(nb)
        gated = {i for s in exercises.solutions(nb) for i in s.cells}
        for i, cell in enumerate(nb.cells):
            if cell.cell_type != "code" or exercises.CHECK_TAG not in cell.metadata.get("tags", []):
                continue
            assert i not in gated, f"{name}: the check cell {i} is inside a solution"
            for label in exercises.CHECK_CALL.findall(cell.source):
                assert label in labels, f"{name}: checks {label}, not an exercise of the page"
                assert exercises.check_path(label).is_file()
                solved = [s for s in exercises.solutions(nb) if s.label == label and s.cells]
                assert not solved or max(solved[0].cells) < i, f"{name}: {label}'s check runs before its solution"
                checked[label] = name
        assert "grader = exercises.grader()" in "".join(c.source for c in nb.cells) or not any(
            exercises.CHECK_TAG in c.metadata.get("tags", []) for c in nb.cells
        ), f"{name}: check cells without a grader"
    assert set(exercises.check_labels()) == set(checked), "a check that no page runs"
    for label in exercises.check_labels():
        cases = exercises.load_check(label)["suites"][0]["cases"]
        assert all(isinstance(c.get("hidden"), bool) for c in cases), f"{label}: a case without its hidden flag"
        assert any(c["hidden"] is False for c in cases), f"{label}: no public case for the student"
        assert all(c["hidden"] is False for c in exercises.public_check(label)["suites"][0]["cases"])


def test_an_unknown_check_is_named_with_the_known_ones():
    with pytest.raises(ValueError, match="no check for exercise 'rm-ex-none'; the checks are: .*rm-ex-dcp"):
        exercises.check_path("rm-ex-none")


def _dcp_answer(con_18=None) -> dict:
    v, tau, v_f = cp.Variable(2), cp.Variable(pos=True), np.array([12.0, 4.0])
    c2 = ueejam.Scenario().aircraft.c2
    right_18 = cp.square(tau) <= np.sum(v_f**2) + 2 * v_f @ (v - v_f)
    return dict(
        v=v,
        tau=tau,
        induced=c2 * cp.inv_pos(cp.norm(v)),
        con_11c=tau <= cp.norm(v),
        con_18=right_18 if con_18 is None else con_18(v, tau, v_f),
    )


def _passed(label: str, namespace: dict) -> list[bool]:
    return [r.passed for r in exercises.run_check(label, namespace).test_case_results]


def test_rm_ex_dcp_passes_the_solution_and_rejects_wrong_tangents():
    assert all(_passed("rm-ex-dcp", _dcp_answer()))
    wrong = {
        "||v||^2 itself": lambda v, tau, v_f: cp.square(tau) <= cp.sum_squares(v),
        "the tangent without its slope": lambda v, tau, v_f: cp.square(tau) <= np.sum(v_f**2),
        "tau, not tau^2": lambda v, tau, v_f: tau <= np.sum(v_f**2) + 2 * v_f @ (v - v_f),
    }
    for what, con_18 in wrong.items():
        assert not all(_passed("rm-ex-dcp", _dcp_answer(con_18))), what
    induced_v = _dcp_answer() | {"induced": cp.norm(_dcp_answer()["v"])}
    assert not all(_passed("rm-ex-dcp", induced_v))


def _right_count(N: int, M: int) -> dict[str, int]:
    found = {"(1)": 2 * (N - 1), "(2)": 2 * (N - 1), "(3)": 2, "(4)": 2, "(21)": N * M, "(23)": N * M}
    return found | {key: N for key in ("(5)", "(6)", "(11b)", "(13)", "(17)", "(18)", "(19)")}


def test_rm_ex_count_passes_the_solution_and_rejects_wrong_counts():
    assert all(_passed("rm-ex-count", {"count": _right_count}))
    wrong = {
        "(1) and (2) from the first slot": lambda N, M: _right_count(N, M) | {"(1)": 2 * N, "(2)": 2 * N},
        "E~ counted as a key of (25)": lambda N, M: _right_count(N, M) | {"E~": N},
    }
    for what, count in wrong.items():
        assert not any(_passed("rm-ex-count", {"count": count})), what
    # right for this page's case only: the hidden cases (other N and M) fail it
    page = ueejam.paper_case(4, dt=0.5)
    page_only = {"count": lambda N, M: _right_count(page.N, page.M)}
    assert _passed("rm-ex-count", page_only) == [True, False]


MARKDOWN = """Text before.

```{exercise}
:label: ex-a

Do a.
```

```{solution} ex-a
The answer to a is forty-two.
```

```{solution-start} ex-a
:class: dropdown
```

Gated answer text.
"""


def test_solutions_come_out_whole_and_the_check_cell_keeps_no_output():
    check = nbformat.v4.new_code_cell('grader.check("ex-a")', metadata={"tags": [exercises.CHECK_TAG]})
    check.outputs = [nbformat.v4.new_output("execute_result", data={"text/plain": "ex-a passed"})]
    nb = nbformat.v4.new_notebook(
        cells=[
            nbformat.v4.new_markdown_cell(MARKDOWN),
            nbformat.v4.new_code_cell("answer = 42"),
            nbformat.v4.new_markdown_cell("```{solution-end}\n```\n\nAfter the solution."),
            check,
        ]
    )
    assert exercises.exercise_labels(nb) == ["ex-a"]
    sols = {(s.label, s.cells) for s in exercises.solutions(nb)}
    assert sols == {("ex-a", (1,))}  # one label: the directive's text and the gated cells together
    student = exercises.student_notebook(nb)
    text = "\n".join(c.source for c in student.cells)
    assert "Do a." in text and "Text before." in text and "After the solution." in text
    assert "forty-two" not in text and "Gated" not in text and "answer = 42" not in text
    assert student.cells[-1].outputs == [] and exercises.checked_labels(student) == ["ex-a"]
    assert "forty-two" not in exercises.strip_markdown(MARKDOWN.split("```{solution-start}")[0])
    with pytest.raises(ValueError, match="ex-a has a solution-start without its solution-end"):
        exercises.solutions(nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(MARKDOWN)]))

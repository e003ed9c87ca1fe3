"""The method pages: coding exercises (skeletons not executed, solutions executed) and what each page computes.

A coding exercise is a visible skeleton cell tagged ``skip-execution`` (its blanks
written ``...``) after an ``exercise`` directive, followed by its solution: code cells
between ``solution-start`` and ``solution-end`` that the build executes.
"""

from __future__ import annotations

import re

import nbformat
import pytest
from notebook_support import NOTEBOOKS, glued

METHOD_PAGES = (
    "toy-methods",
    "roadmap",
    "slack-variables",
    "taylor-bounds",
    "dinkelbach",
    "algorithm1",
    "beyond-algorithm1",
)
SKIP = "skip-execution"
#: An exercise (with its label) or the start or end of a gated solution (with the exercise it solves).
DIRECTIVE = r"```\{(exercise|solution-start|solution-end)\}[ \t]*(\S*)(?:\n:label: (\S+))?"


def tags(cell) -> list[str]:
    return cell.get("metadata", {}).get("tags", [])


def coding_exercises(nb) -> list[dict]:
    """Each skeleton cell with the label of the exercise before it and the solution cells after it."""
    found, label, in_solution, current = [], None, False, None
    for cell in nb.cells:
        if cell.cell_type == "markdown":
            for kind, name, exercise in re.findall(DIRECTIVE, cell.source):
                if kind == "exercise":
                    label = exercise
                elif kind == "solution-start":
                    in_solution = True
                    current = next((ex for ex in found if ex["label"] == name), None)
                else:
                    in_solution, current = False, None
        elif SKIP in tags(cell):
            found.append(dict(label=label, skeleton=cell, solution=[]))
        elif in_solution and current is not None:
            current["solution"].append(cell)
    return found


def read(name: str):
    return nbformat.read(NOTEBOOKS / f"{name}.ipynb", as_version=4)


def test_at_least_eight_coding_exercises_with_skeletons_and_solutions():
    total = 0
    for name in METHOD_PAGES:
        for ex in coding_exercises(read(name)):
            assert ex["label"], f"{name}: a skeleton cell without an exercise before it"
            assert "..." in ex["skeleton"].source, f"{name}: the skeleton of {ex['label']} has no blank '...'"
            assert ex["solution"], f"{name}: exercise {ex['label']} has no code solution after its skeleton"
            assert all(SKIP not in tags(c) for c in ex["solution"]), f"{name}: {ex['label']}'s solution is skipped"
            total += 1
    assert total >= 8, total
    assert coding_exercises(read("roadmap")), "the roadmap page has no coding exercise"


def test_method_pages_cite_no_numbers_the_letter_does_not_print():
    for name in METHOD_PAGES:
        text = "\n".join(c.source for c in read(name).cells)
        assert not re.search(r"\((26|27)\)", text), f"{name} numbers the unnumbered gradient expressions after (25)"


@pytest.mark.notebook
@pytest.mark.parametrize("name", METHOD_PAGES)
def test_skeletons_are_not_executed_and_solutions_are(executed, name):
    nb, _ = executed(name)
    for ex in coding_exercises(nb):
        sk = ex["skeleton"]
        assert sk.get("execution_count") is None and not sk.get("outputs"), f"{name}: {ex['label']}'s skeleton ran"
        for cell in ex["solution"]:
            assert cell.get("execution_count") is not None, f"{name}: {ex['label']}'s solution did not run"
            assert not [o for o in cell.get("outputs", []) if o.get("output_type") == "error"]


@pytest.mark.notebook
def test_toy_page_agrees_with_brute_force_grids(executed):
    g = glued(executed("toy-methods")[0])
    assert g["toy_dk_rel_err"] < 1e-5 and g["toy_dk_F_decreasing"] is True and g["toy_dk_F0"] > 0
    assert g["toy_dk_solves"] < g["toy_ex_bisect_solves"]  # Newton's steps against bisection
    assert g["toy_sca_x_glob"] == pytest.approx(g["toy_sca_grid_glob"], abs=1e-4)
    assert g["toy_sca_x_loc"] == pytest.approx(g["toy_sca_grid_loc"], abs=1e-4)
    assert g["toy_sca_f_loc"] < g["toy_sca_f_glob"] and g["toy_sca_x_loc"] < 0 < g["toy_sca_x_glob"]


@pytest.mark.notebook
def test_algorithm1_by_hand_matches_the_library(executed):
    g = glued(executed("algorithm1")[0])
    assert g["a1_hand_F_err"] <= g["a1_hand_F_tol"] and g["a1_hand_ee_err"] <= g["a1_hand_mu"]  # the page's tolerances
    assert g["a1_hand_monotone"] == "yes" and g["a1_hand_N"] == 50 and g["a1_hand_outer"] >= 2
    assert g["a1_ex_nofly_gap"] >= -1e-3 and g["a1_ex_nofly_before"] < 150.0  # the disk binds, and is kept
    assert g["a1_ex_nofly_around_ee"] > g["a1_ex_nofly_ee"] and g["a1_ex_nofly_around_loss"] < 1.0  # the start decides
    assert g["a1_ex_floor_thr"] >= g["a1_ex_floor"] * (1 - 1e-6) and g["a1_ex_floor_e"] < g["a1_ex_floor_e0"]


@pytest.mark.notebook
def test_beyond_algorithm1(executed):
    g = glued(executed("beyond-algorithm1")[0])
    assert g["by_fast_ee"] >= g["by_alg1_ee"] * (1 - 0.005) and g["by_fast_solves"] < g["by_alg1_solves"]
    assert g["by_merged_solves"] < g["by_alg1_solves"] and g["by_ex_merged_solves"] < g["by_ex_alg1_solves"]
    assert g["by_table1_start"] == "auto" and g["by_best_ee"] >= g["by_printed_ee"] * (1 - 1e-9)


@pytest.mark.notebook
def test_method_pages_write_their_steps(executed):
    sv = glued(executed("slack-variables")[0])
    assert sv["sv_cone_err"] < 1e-6 and sv["sv_ex13_err"] < 1e-6
    assert sv["sv_ex_near_h"] == pytest.approx(360.555, abs=1e-3)  # case 4's jammer (300, 800), source (0, 1000)
    assert sv["sv_ex_near_3d"] == pytest.approx(374.166, abs=1e-3)
    assert sv["slack_t1_start"] == "auto"
    tb = glued(executed("taylor-bounds")[0])
    assert tb["tb_ex_tau_50"] < tb["tb_ex_tau_30"] < tb["tb_ex_speed"] and tb["tb_ex_tau_59_alone"] < 3.0  # v_min
    assert 58.0 < tb["tb_ex_turn_limit"] < 59.0  # (17) decides between this angle and 60 degrees
    dk = glued(executed("dinkelbach")[0])
    assert dk["dk_ex_zero_solves"] >= dk["dk_inner"] and dk["dk_ex_zero_change"] < 1e-3
    nb, _ = executed("roadmap")
    rm = glued(nb)
    assert rm["rm_moves"] == 5 and rm["rm_cvxpy_vars"] == (10 + rm["rm_M"]) * rm["rm_N"]  # Theta and w[n]
    checks = [o["data"]["text/plain"] for c in nb.cells if "check" in c.metadata.get("tags", []) for o in c.outputs]
    assert checks == ["rm-ex-dcp results: All test cases passed!", "rm-ex-count results: All test cases passed!"]
    diagram = [o for c in nb.cells for o in c.get("outputs", []) if "image/png" in o.get("data", {})]
    assert len(diagram) == 1 and "image/svg+xml" not in diagram[0]["data"]  # matplotlib's: no system program

"""The checks of the method pages' exercises pass the right answers and fail the wrong ones a student would write.

Each check (``ueejam/paper/checks/<label>.py``, otter-grader's OK format) runs here on a
namespace like the page's: the page's own setup cells, executed from the notebook's source
on a small case (no papermill run), plus an answer. The right answer is the page's
solution cell, so the check and the page cannot drift apart; each wrong answer is one a
student would write. The last test (notebook-marked) reads the executed pages: every
check cell ran after its solution and passed.
"""

from __future__ import annotations

import re

import cvxpy as cp
import matplotlib
import nbformat
import numpy as np
import pytest
from notebook_support import NOTEBOOKS

import ueejam
from ueejam.paper import exercises
from ueejam.subproblem import SOLVER_OPTIONS, ExpansionPoint, build

matplotlib.use("Agg")

#: The pages of this file and the labels of their checked exercises.
CHECKED = {
    "toy-methods": ("toy-ex-bisection", "toy-ex-split"),
    "slack-variables": ("sv-ex-13",),
    "taylor-bounds": ("tb-ex-gap", "tb-ex-turn", "tb-ex-speed"),
    "dinkelbach": ("dk-ex-eta", "dk-ex-zero"),
    "algorithm1": ("a1-ex-complexity", "a1-ex-case", "a1-ex-start", "a1-ex-nofly", "a1-ex-floor"),
    "beyond-algorithm1": ("by-ex-merged",),
    "system-model": ("sm-ex-30", "sm-ex-range", "sm-ex-dt", "sm-ex-case"),
}


def cells(name: str) -> list:
    return nbformat.read(NOTEBOOKS / f"{name}.ipynb", as_version=4).cells


def run_cells(name: str, ns: dict, *snippets: str, params: dict | None = None) -> dict:
    """Execute in ``ns`` the parameters cell (then ``params``) and each code cell containing one of ``snippets``."""
    for cell in cells(name):
        if cell.cell_type != "code" or "skip-execution" in cell.metadata.get("tags", []):
            continue
        tags = cell.metadata.get("tags", [])
        if "parameters" in tags:
            exec(cell.source, ns)
            ns.update(params or {})
        elif any(s in cell.source for s in snippets):
            exec(cell.source, ns)
    return ns


def passes(label: str, ns: dict) -> bool:
    return exercises.run_check(label, ns).passed_all


def test_every_checked_exercise_has_a_check_cell_after_its_solution():
    for name, labels in CHECKED.items():
        sources = [(c.cell_type, c.source, c.metadata.get("tags", [])) for c in cells(name)]
        for label in labels:
            assert exercises.check_path(label).is_file()
            check = [i for i, (t, s, tags) in enumerate(sources) if t == "code" and s == f'grader.check("{label}")']
            assert len(check) == 1 and "check" in sources[check[0]][2], f"{name}: {label} has no check cell"
            end = max(i for i, (t, s, _) in enumerate(sources[: check[0]]) if t == "markdown" and "{solution-end}" in s)
            start = max(
                i for i, (t, s, _) in enumerate(sources) if t == "markdown" and f"{{solution-start}} {label}" in s
            )
            assert start < end < check[0], f"{name}: {label}'s check is not after its solution"
        text = "\n".join(s for _, s, _ in sources)
        assert "grader = exercises.grader()" in text and "from ueejam.paper import exercises" in text


def test_every_check_has_public_and_hidden_cases():
    for labels in CHECKED.values():
        for label in labels:
            spec = {}
            exec(exercises.check_path(label).read_text(), spec)
            cases = spec["test"]["suites"][0]["cases"]
            assert any(not c["hidden"] for c in cases) and any(c["hidden"] for c in cases), label
            assert all(c["failure_message"] for c in cases), label


# ---- taylor-bounds


@pytest.fixture(scope="module")
def tb():
    return run_cells("taylor-bounds", {}, "import cvxpy as cp")


def test_tb_gap(tb):
    ns = run_cells("taylor-bounds", dict(tb), 'def gap_with_h(q, q_f, H):\n    """||q - q_m||^2 + H^2 - q_l')
    assert passes("tb-ex-gap", ns)
    printed_q_l = dict(ns, q_l=lambda q, q_f, q_m, H: ns["q_l"](q, q_f, q_m, 0.0))  # H^2 dropped, as (22) prints it
    assert not passes("tb-ex-gap", printed_q_l)
    no_h_in_printed_gap = dict(ns, gap_printed=lambda q, q_f, H: np.sum((q - q_f) ** 2, axis=1))
    assert not passes("tb-ex-gap", no_h_in_printed_gap)
    no_gap = dict(ns, gap_with_h=lambda q, q_f, H: np.zeros(len(q)))  # "a tangent is exact"
    assert not passes("tb-ex-gap", no_gap)


def test_tb_turn(tb):
    ns = run_cells("taylor-bounds", dict(tb), "def max_turn(speed, v_min):")
    assert passes("tb-ex-turn", ns)
    no_half = dict(ns, max_turn=lambda V, vm: float(np.degrees(np.arccos(min(1.0, 1 + (vm / V) ** 2 - 1)))))
    assert not passes("tb-ex-turn", no_half)
    not_squared = dict(ns, max_turn=lambda V, vm: float(np.degrees(np.arccos(min(1.0, (1 + vm / V) / 2)))))
    assert not passes("tb-ex-turn", not_squared)


def test_tb_speed_fails_without_17(tb):
    ns = run_cells("taylor-bounds", dict(tb), "def largest_tau(angle, use_17=True):")
    assert passes("tb-ex-speed", ns)
    right = ns["largest_tau"]
    without_17 = dict(ns, largest_tau=lambda angle, use_17=True: right(angle, use_17=False))  # (17) left out
    assert not passes("tb-ex-speed", without_17)
    assert right(59) is None and right(59, use_17=False) is not None  # 59 degrees: only (17) makes it infeasible
    speed_not_tau = dict(ns, largest_tau=lambda angle, use_17=True: float(np.linalg.norm(ns["v_f1"])))
    assert not passes("tb-ex-speed", speed_not_tau)


# ---- dinkelbach: the library's (25) on a small case stands in for the page's


@pytest.fixture(scope="module")
def dk():
    s = ueejam.paper_case(1, dt=3.0)
    start = ueejam.over_source(s)
    sp = build(s, ExpansionPoint.at(s, start.q, start.v), "ee")

    def F_of(x):
        sol = sp.solve(x)
        return sol.objective, sol.numerator, sol.denominator

    lam_0 = ueejam.evaluate(s, start.q, start.v, start.a).table1_energy_efficiency
    ns = dict(s=s, start=start, F_of=F_of, lam_0=lam_0, eta=10.0, max_inner=50, mu=1e-3, np=np)
    x, lam_k = lam_0, []
    for _ in range(50):
        F, N_x, D_x = F_of(x)
        lam_k.append(x)
        if abs(F) <= 10.0:
            break
        x = N_x / D_x
    F_k = [F_of(x)[0] for x in lam_k]
    F_tol = 2 * (SOLVER_OPTIONS["tol_gap_abs"] + SOLVER_OPTIONS["tol_gap_rel"]) * s.N * s.bandwidth / 1e3  # as the page
    return dict(ns, lam_k=lam_k, F_k=F_k, F_tol=F_tol, lam_star=N_x / D_x, glue_all=lambda *a, **k: None)


def test_dk_eta(dk):
    ns = run_cells("dinkelbach", dict(dk), "strict_solves, strict_lam_star = len(strict_lams)")
    assert passes("dk-ex-eta", ns)
    assert not passes("dk-ex-eta", dict(ns, strict_solves=ns["strict_solves"] + 1))  # "one more solve"
    assert not passes("dk-ex-eta", dict(ns, strict_lam_star=ns["lam_0"]))  # the start, not the root


def test_dk_zero(dk):
    ns = run_cells("dinkelbach", dict(dk), "x, zero_solves, zero_F = 0.0, 0, []")
    assert passes("dk-ex-zero", ns)
    assert ns["zero_solves"] > len(dk["lam_k"])
    assert not passes("dk-ex-zero", dict(ns, zero_solves=len(dk["lam_k"])))  # the count from the EE of the start
    assert not passes("dk-ex-zero", dict(ns, lam_zero=0.0))


# ---- algorithm1: the page's hand-written (25) on its small case


@pytest.fixture(scope="module")
def a1():
    return run_cells(
        "algorithm1",
        {},
        "import time",
        "def subproblem(q_f, v_f):",
        "t0 = time.perf_counter()\nq, v, a = start_small.q",
        "lib = ueejam.solve(small",
    )


def test_a1_complexity(a1):
    ns = run_cells(
        "algorithm1", {"s": a1["small"], "sol": a1["lib"], "glue_all": lambda *a, **k: None}, "def n_variables(N, M):"
    )
    assert passes("a1-ex-complexity", ns)
    assert not passes("a1-ex-complexity", dict(ns, n_variables=lambda N, M: 10 * N))  # the paper's 10N
    assert not passes("a1-ex-complexity", dict(ns, n_variables=lambda N, M: (6 + M) * N))  # the slacks forgotten


def test_a1_case_and_start(a1):
    s = ueejam.paper_case(1, dt=5.0)  # T = 150 s and case 2's 200 s in whole slots
    sol = ueejam.solve(s, "max-ee", strategy="algorithm1", start="straight", guarantee=False, mu=1e-3, eta=10.0)
    base = dict(a1, s=s, sol=sol, other_start="over-source", glue_all=lambda *a, **k: None)
    ns = run_cells("algorithm1", base, "case2 = ueejam.solve(s2,", "from_other = ueejam.solve(s,")
    assert passes("a1-ex-case", ns) and passes("a1-ex-start", ns)
    default = ueejam.solve(ns["s2"], "max-ee", start="straight", guarantee=False)  # the default strategy, not Alg. 1
    assert len(default.history) != ns["outer_2"]
    assert not passes("a1-ex-case", dict(ns, outer_2=len(default.history)))
    assert not passes("a1-ex-case", dict(ns, turns_2=ns["turns_here"]))  # case 1's turns
    assert not passes(
        "a1-ex-start", dict(ns, ee_other=a1["lib"].metrics.table1_energy_efficiency)
    )  # the straight start


def test_a1_nofly(a1):
    ns = run_cells("algorithm1", dict(a1), 'def sca_with_disk(q, v, a, steps=30):\n    """SCA with the disk, one')
    assert passes("a1-ex-nofly", ns)
    not_affine = dict(ns, disk_tangent=lambda q, q_f, c: cp.sum(cp.square(q - c), axis=1))  # ||q - c||^2 itself
    assert not passes("a1-ex-nofly", not_affine)
    no_two = dict(
        ns,
        disk_tangent=lambda q, q_f, c: np.sum((q_f - c) ** 2, axis=1) + cp.sum(cp.multiply(q_f - c, q - q_f), axis=1),
    )
    assert not passes("a1-ex-nofly", no_two)
    straight = dict(ns, around=ns["start_small"], ee_around=ns["ee_line"], q_around=ns["q_line"])  # no detour
    assert not passes("a1-ex-nofly", straight)
    assert ns["ee_around"][-1] > 1.2 * ns["ee_line"][-1]  # the lesson: the start decides


def test_a1_floor(a1):
    ns = run_cells(
        "algorithm1", dict(a1), "floor = floor_share * R_sum(lib.q)\nq, v, a = lib.q, lib.v, lib.a\nenergies"
    )
    assert passes("a1-ex-floor", ns)
    exec(  # the floor forgotten: the energy falls further, and so does the throughput
        """
q, v, a = lib.q, lib.v, lib.a
energies, thr = [energy(v, a)], [R_sum(q)]
for _ in range(30):
    problem, lam, num, den, (qv, vv, av) = subproblem(q, v)
    cp.Problem(cp.Minimize(den / energies[0]), problem.constraints).solve(solver="CLARABEL", **SOLVER_OPTIONS)
    q, v, a = qv.value * ell, vv.value * u, av.value * ell / tu**2
    energies.append(energy(v, a))
    thr.append(R_sum(q))
    if abs(energies[-1] - energies[-2]) <= mu * energies[-2]:
        break
""",
        no_floor := dict(ns),
    )
    assert not passes("a1-ex-floor", no_floor)
    rising = dict(ns, energies=list(reversed(ns["energies"])))  # energy maximised, not minimised
    assert not passes("a1-ex-floor", rising)


# ---- the other pages


def test_toy_checks():
    ns = run_cells(
        "toy-methods", {}, "import cvxpy as cp", "d, V, lam = cp.Variable()", "def sca(x_f", "xs = np.linspace(-2, 2"
    )
    bis = run_cells("toy-methods", dict(ns), "lo, hi, solves = 0.0, 1.0, 0\nlam.value = hi")
    assert passes("toy-ex-bisection", bis)
    assert not passes("toy-ex-bisection", dict(bis, lo=bis["hi"] * 2, hi=bis["hi"] * 2 * (1 + 1e-10)))  # wrong branch
    assert not passes("toy-ex-bisection", dict(bis, solves=bis["solves"] + 5))
    split = run_cells("toy-methods", dict(ns), "surrogate = -cp.power(x, 4) + 0.3 * x - cp.square(x)")
    assert passes("toy-ex-split", split)
    two = dict(split, path=list(ns["paths"][ns["sca_starts"][0]]))  # the 2x^2 split of the page, not 3x^2
    assert not passes("toy-ex-split", two)


def test_sv_13():
    ns = run_cells("slack-variables", {}, "import cvxpy as cp", "con13 = cp.sum_squares(q - np.array(s.source) / ell)")
    assert passes("sv-ex-13", ns)
    exec("con13 = cp.sum_squares(q - np.array(s.source) / ell) <= l", no_h := dict(ns))  # H^2 forgotten
    assert not passes("sv-ex-13", no_h)


def test_sm_checks():
    ns = run_cells("system-model", {}, "import matplotlib.pyplot as plt", "above_s = np.array([s.source])")
    ns = run_cells(
        "system-model",
        ns,
        "speeds = np.linspace(s.v_min, s.v_max, 2000)",
        "v_star = v_power =",
        "v_range = (s.aircraft.c2 / s.aircraft.c1) ** 0.25",
        "by_dt = {}",
        "s4 = ueejam.paper_case(exercise_case)\nsinr4",
    )
    for label in ("sm-ex-30", "sm-ex-range", "sm-ex-dt", "sm-ex-case"):
        assert passes(label, ns), label
    plane = ns["s"].aircraft
    assert not passes("sm-ex-30", dict(ns, v_star=(plane.c2 / plane.c1) ** 0.25))  # the range speed
    assert not passes("sm-ex-range", dict(ns, v_range=ns["v_star"]))  # the speed of least power
    assert not passes("sm-ex-range", dict(ns, v_range=39.5))  # the rounded value
    assert not passes("sm-ex-dt", dict(ns, ratio_table1=1 / ns["ratio_table1"]))  # 1 s over 0.5 s
    assert not passes("sm-ex-case", dict(ns, sinr_drop_db=-ns["sinr_drop_db"]))
    assert not passes("sm-ex-case", dict(ns, worst_jammer=ns["worst_jammer"] - 1))  # numbered from 0


def test_by_merged():
    s = ueejam.paper_case(1, dt=3.0)
    ns = run_cells(
        "beyond-algorithm1",
        {"s": s, "ueejam": ueejam, "glue_all": lambda *a, **k: None},
        "runs = {\n    name: ueejam.solve(",
    )
    ns["s"] = s
    assert passes("by-ex-merged", ns)
    swapped = dict(ns, merged_solves=ns["alg1_solves"], alg1_solves=ns["merged_solves"])
    assert not passes("by-ex-merged", swapped)
    assert not passes("by-ex-merged", dict(ns, ee_gap=100 * ns["ee_gap"]))  # a percentage, not a ratio


@pytest.mark.notebook
@pytest.mark.parametrize("name", sorted(CHECKED))
def test_every_check_cell_passes_after_its_solution(executed, name):
    nb, _ = executed(name)
    for cell in nb.cells:
        if "check" in cell.metadata.get("tags", []):
            text = "".join(o.get("text", "") or "".join(o.get("data", {}).get("text/plain", "")) for o in cell.outputs)
            label = re.search(r'grader\.check\("([\w-]+)"\)', cell.source).group(1)
            assert "All test cases passed" in text, f"{name}: {label}'s check fails on the page's solution:\n{text}"

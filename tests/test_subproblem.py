"""The convex subproblem (25): slacks tight at its solution, bounds below the truth, statuses checked."""

from __future__ import annotations

import re
from pathlib import Path

import numpy as np
import pytest

import ueejam
from ueejam import model
from ueejam.subproblem import ExpansionPoint, SolverError, build


@pytest.fixture(scope="module")
def solved(small):
    t = ueejam.straight_line(small)
    point = ExpansionPoint.at(small, t.q, t.v)
    m = ueejam.evaluate(small, t.q, t.v, t.a)
    sp = build(small, point, "ee")
    return sp, sp.solve(m.table1_energy_efficiency), m


def test_start_is_feasible_so_F_is_nonnegative_and_lambda_increases(solved):
    sp, sol, start_metrics = solved
    assert sol.objective >= -1e-6 * start_metrics.table1_throughput_kbit
    assert sol.numerator / sol.denominator >= start_metrics.table1_energy_efficiency


def test_slacks_are_tight_at_the_solution(small, solved):
    """The proofs by contradiction of Section III-A/C: each slack's constraint is active."""
    _, sol, _ = solved
    speed = np.linalg.norm(sol.v, axis=1)
    v_f = ueejam.straight_line(small).v
    V_l = ueejam.bounds.speed_sq_lower_bound(sol.v, v_f)
    np.testing.assert_allclose(sol.tau, np.sqrt(V_l), rtol=1e-5)  # (18) active
    assert np.all(sol.tau <= speed * (1 + 1e-7))  # and so tau <= ||v||
    # (13) and (19) active to within the solver's duality-gap tolerance (1e-6 relative on
    # the objective: where the rate hardly depends on L[n], L[n] is pinned less tightly)
    np.testing.assert_allclose(sol.L, 1 / model.signal_power(small, sol.q), rtol=1e-3)
    jam = small.jammer_powers[0] * small.beta0 / sol.d[:, 0] + small.noise_power
    np.testing.assert_allclose(sol.I, jam, rtol=1e-3)


def test_numerator_bound_is_below_the_true_rate_and_energy_bound_above(small, solved):
    _, sol, _ = solved
    m = ueejam.evaluate(small, sol.q, sol.v, sol.a)
    assert sol.numerator <= m.table1_throughput_kbit * (1 + 1e-9)
    assert sol.denominator >= m.energy_j * (1 - 1e-9)


def test_solution_satisfies_the_kinematics(small, solved):
    _, sol, _ = solved
    assert ueejam.evaluate(small, sol.q, sol.v, sol.a).max_residual < 1e-6


def test_throughput_subproblem_has_no_denominator(small):
    t = ueejam.straight_line(small)
    sp = build(small, ExpansionPoint.at(small, t.q, t.v), "throughput")
    sol = sp.solve()
    assert sp.denominator is None and sol.denominator is None and sol.tau is None
    assert sol.objective == pytest.approx(sol.numerator)


def _printed_constraint_list() -> set[str]:
    """The constraint list of (24)-(25) as the book's notation page quotes the letter, ranges expanded."""
    text = " ".join((Path(__file__).resolve().parents[1] / "book" / "notation.md").read_text().split())
    quoted = re.search(r'The constraint list printed under \(24\) and \(25\) is "([^"]+)"', text).group(1)
    labels = set()
    for item in quoted.split(", "):
        first, _, last = item.partition("-")
        if last:  # a range of plain numbers, e.g. (17)-(19)
            labels |= {f"({k})" for k in range(int(first.strip("()")), int(last.strip("()")) + 1)}
        else:
            labels.add(item)
    return labels


def test_constraints_are_labelled_with_the_printed_list_of_25(small):
    t = ueejam.straight_line(small)
    sp = build(small, ExpansionPoint.at(small, t.q, t.v), "ee")
    printed = _printed_constraint_list()  # the book's quote of the letter, not our code
    assert printed <= set(sp.constraints)
    ours = set(sp.constraints) - printed  # our own cones (the energy term's "E~"): no equation number of their own
    assert not [k for k in ours if re.fullmatch(r"\(\d+[a-z]?\)", k)], ours


def test_a_status_that_is_not_optimal_is_an_error(small):
    t = ueejam.straight_line(small)
    sp = build(small, ExpansionPoint.at(small, t.q, t.v), "ee")
    with pytest.raises(SolverError, match=r"ended the ee subproblem \(N=40, M=1\) with status 'user_limit'") as err:
        sp.solve(1.0, max_iter=2)
    assert err.value.status == "user_limit"


def test_lambda_must_be_given_for_the_ee_subproblem(small):
    t = ueejam.straight_line(small)
    sp = build(small, ExpansionPoint.at(small, t.q, t.v), "ee")
    with pytest.raises(ValueError, match=r"lam must be a finite number >= 0"):
        sp.solve(None)
    with pytest.raises(ValueError, match=r"objective must be one of"):
        build(small, ExpansionPoint.at(small, t.q, t.v), "power")

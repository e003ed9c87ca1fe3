"""Compile once: the subproblem is DPP for every shape the library builds, and a moved problem solves as a new one."""

from __future__ import annotations

import itertools

import cvxpy as cp
import numpy as np
import pytest
import scipy.sparse as sp

import ueejam
from ueejam import conic
from ueejam.aircraft import AIRCRAFT_NAMES
from ueejam.dpp import CompiledCache
from ueejam.initial import track
from ueejam.subproblem import COMPILED, ExpansionPoint, build, clear_compiled, compiled, shape_key

#: Relative agreement of a moved problem's solution with a new one's (the issue's 1e-6).
AGREE = 1e-6
CHANNELS = ("free-space", "al-hourani-urban")
#: (mass, v_start, v_end): no Delta_K; Delta_K with fixed boundary velocities; with free ones
BOUNDARIES = ((0.0, None, None), (0.5, (50.0, 0.0), (50.0, 0.0)), (0.5, None, None))


def _scenario(aircraft: str, channel: str, radius: float, kinematics: str, boundary, jammers: int):
    mass, v_start, v_end = boundary
    s = ueejam.paper_case(
        1,
        T=20.0,
        dt=2.0,
        aircraft=aircraft,
        channel=channel,
        kinematics=kinematics,
        mass=mass,
        free_end_velocities=mass > 0 and (v_start is None or v_end is None),
        v_start=v_start,
        v_end=v_end,
        jammers=((0.0, 0.0), (200.0, 300.0)),
        P_m=0.1,
        jammer_radius=radius,
    )
    return s if jammers else s.without_jammers()


def _points(s) -> tuple[ExpansionPoint, ExpansionPoint]:
    """Two feasible expansion points: the straight line, and a path bent towards the source."""
    line = ueejam.straight_line(s)
    bump = np.sin(np.linspace(0, np.pi, s.N))[:, None] * np.array([0.0, 120.0])
    bent = track(s, line.q + bump)
    return ExpansionPoint.at(s, line.q, line.v), ExpansionPoint.at(s, bent.q, bent.v)


PRODUCT = list(
    itertools.product(
        AIRCRAFT_NAMES,
        CHANNELS,
        (0.0, 40.0),
        ("ee", "throughput"),
        ("paper", "physical"),
        BOUNDARIES,
        (0, 2),
    )
)


@pytest.mark.parametrize("aircraft,channel,radius,objective,kinematics,boundary,jammers", PRODUCT)
def test_the_subproblem_is_dpp_for_every_combination(
    aircraft, channel, radius, objective, kinematics, boundary, jammers
):
    s = _scenario(aircraft, channel, radius, kinematics, boundary, jammers)
    line = ueejam.straight_line(s)
    problem = build(s, ExpansionPoint.at(s, line.q, line.v), objective).problem
    assert problem.is_dpp() and problem.is_dcp(dpp=True)


#: A product that takes each value of every option at least once, each case solved three times.
MOVED = [
    ("fixed-wing", "free-space", 0.0, "ee", "paper", BOUNDARIES[0], 2),
    ("fixed-wing", "free-space", 40.0, "throughput", "physical", BOUNDARIES[1], 2),
    ("fixed-wing", "al-hourani-urban", 40.0, "ee", "physical", BOUNDARIES[2], 2),
    ("fixed-wing", "al-hourani-urban", 0.0, "throughput", "paper", BOUNDARIES[0], 0),
    ("rotary-wing", "free-space", 40.0, "ee", "paper", BOUNDARIES[2], 2),
    ("rotary-wing", "al-hourani-urban", 0.0, "ee", "physical", BOUNDARIES[1], 2),
    ("rotary-wing", "free-space", 0.0, "throughput", "physical", BOUNDARIES[0], 0),
    ("rotary-wing", "al-hourani-urban", 40.0, "throughput", "paper", BOUNDARIES[2], 2),
]


@pytest.mark.parametrize("aircraft,channel,radius,objective,kinematics,boundary,jammers", MOVED)
def test_a_moved_problem_solves_as_a_new_one(aircraft, channel, radius, objective, kinematics, boundary, jammers):
    s = _scenario(aircraft, channel, radius, kinematics, boundary, jammers)
    first, second = _points(s)
    lam = 2.0 if objective == "ee" else None
    moved = build(s, first, objective)
    moved.solve(lam)
    moved.update(s, second)
    again = moved.solve(lam)
    fresh = build(s, second, objective).solve(lam)
    assert again.objective == pytest.approx(fresh.objective, rel=AGREE, abs=AGREE * abs(fresh.numerator))
    assert again.numerator == pytest.approx(fresh.numerator, rel=AGREE)
    np.testing.assert_allclose(again.q, fresh.q, rtol=0, atol=AGREE * 1e3)  # metres, on a 1 km flight


def test_a_scenario_that_differs_in_data_only_shares_the_compiled_problem(small_two_jammers):
    s = small_two_jammers
    moved = s.replace(jammers=((100.0, 50.0), (-300.0, 200.0)), P_m=(0.2, 0.05), jammer_radius=(0.0, 30.0))
    assert shape_key(s, "ee", True) == shape_key(moved, "ee", True)
    assert shape_key(s, "ee", True) != shape_key(s.replace(T=s.T + s.dt), "ee", True)
    line = ueejam.straight_line(s)
    clear_compiled()
    one = compiled(s, ExpansionPoint.at(s, line.q, line.v))
    two = compiled(moved, ExpansionPoint.at(moved, line.q, line.v))
    assert one is two and len(COMPILED) == 1
    shared = two.solve(3.0)
    fresh = build(moved, ExpansionPoint.at(moved, line.q, line.v)).solve(3.0)
    assert shared.objective == pytest.approx(fresh.objective, rel=AGREE)


def test_update_refuses_another_shape(small):
    line = ueejam.straight_line(small)
    sp_ = build(small, ExpansionPoint.at(small, line.q, line.v))
    longer = small.replace(T=small.T + small.dt)
    t = ueejam.straight_line(longer)
    with pytest.raises(ValueError, match="another shape"):
        sp_.update(longer, ExpansionPoint.at(longer, t.q, t.v))


def test_the_cache_keeps_its_size_and_drops_the_least_recently_used():
    cache = CompiledCache(2)
    made = []
    for key in ("a", "b", "a", "c", "b"):
        cache.get(key, lambda key=key: made.append(key) or key)
    assert made == ["a", "b", "c", "b"] and len(cache) == 2  # "b" was dropped when "c" came
    with pytest.raises(ValueError, match="size must be an integer >= 1"):
        CompiledCache(0)


def test_the_fast_cone_ordering_gives_cvxpys_own_problem_data(small_two_jammers):
    """ueejam.conic's signed permutation against cvxpy 1.9's sparse product, entry for entry."""
    s = small_two_jammers.replace(channel="al-hourani-urban")
    line = ueejam.straight_line(s)
    ours, theirs = (build(s, ExpansionPoint.at(s, line.q, line.v)) for _ in range(2))
    ours.lam.value = theirs.lam.value = 2.0
    a = ours.problem.get_problem_data(conic.SOLVER)[0]
    b = theirs.problem.get_problem_data(cp.CLARABEL)[0]
    assert a["dims"].soc == b["dims"].soc and a["A"].shape == b["A"].shape
    assert sp.csr_matrix(a["A"] - b["A"]).count_nonzero() == 0
    np.testing.assert_array_equal(a["b"], b["b"])
    np.testing.assert_array_equal(a["c"], b["c"])

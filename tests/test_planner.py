"""The explorer's planner without solving: what each change plans, the values the plan holds, its printed call.

The previous results are straight-line flights scored with ``ueejam.evaluate`` (the planner
reads their scenarios and paths, not their optimality), so every test here runs in well
under a second.
"""

from __future__ import annotations

import pytest

import ueejam
from ueejam.classroom.planner import EVALUATE_CALL, RESAMPLED_CALL, SolvePlan, plan_solve
from ueejam.initial import check_feasible

S0 = ueejam.Scenario(T=60.0, dt=2.0)
BENCH = "[max-throughput, max-ee-no-jamming]"


def flown(scenario: ueejam.Scenario, algorithm: str) -> ueejam.Solution:
    """A straight-line flight of ``scenario`` as if ``algorithm`` had designed it."""
    t = ueejam.straight_line(scenario)
    metrics = ueejam.evaluate(scenario, t.q, t.v, t.a)
    return ueejam.Solution(scenario, algorithm, t.q, t.v, t.a, metrics, history=(), converged=True)


def benchmarks_of(scenario: ueejam.Scenario) -> tuple[ueejam.Solution, ...]:
    return tuple(flown(scenario, alg) for alg in ueejam.BENCHMARKS)


def test_a_first_solve_is_cold_and_max_ee_carries_both_benchmarks():
    bench = benchmarks_of(S0)
    plan = plan_solve(S0, "max-ee", None, benchmarks=bench[::-1])  # taken in the benchmarks' order
    assert (plan.how, plan.guaranteed, plan.start) == ("cold", True, None)
    assert plan.kwargs().keys() == {"benchmarks"}
    assert all(a is b for a, b in zip(plan.kwargs()["benchmarks"], bench, strict=True))
    assert plan.call == f'ueejam.solve(scenario, "max-ee", benchmarks={BENCH})'
    assert plan_solve(S0, "max-throughput").call == 'ueejam.solve(scenario, "max-throughput")'
    assert plan_solve(S0, "max-throughput").kwargs() == {}


def test_a_jammer_move_starts_from_the_previous_solution_itself():
    previous, s1 = flown(S0, "max-ee"), S0.replace(jammers=((50.0, 0.0),))
    bench = benchmarks_of(s1)
    plan = plan_solve(s1, "max-ee", previous, True, bench)
    assert (plan.how, plan.guaranteed) == ("warm", True)
    kwargs = plan.kwargs()
    assert kwargs["start"] is previous
    assert len(kwargs["benchmarks"]) == 2 and all(a is b for a, b in zip(kwargs["benchmarks"], bench, strict=True))
    assert plan.call == f'ueejam.solve(scenario, "max-ee", start=previous, benchmarks={BENCH})'


@pytest.mark.parametrize("change", [dict(T=70.0), dict(dt=1.0)])
def test_a_new_flight_time_or_slot_length_starts_from_the_path_re_timed(change):
    previous, s1 = flown(S0, "max-throughput"), S0.replace(**change)
    plan = plan_solve(s1, "max-throughput", previous)
    start = plan.kwargs()["start"]
    assert plan.how == "warm (resampled)" and isinstance(start, ueejam.Trajectory)
    assert start.q.shape == (s1.N, 2) and s1.N != S0.N
    assert check_feasible(s1, start, "the re-timed start") is start
    assert ueejam.evaluate(s1, start.q, start.v, start.a).max_residual < 1e-6
    assert plan.call == f'ueejam.solve(scenario, "max-throughput", start={RESAMPLED_CALL})'


def test_a_path_that_cannot_be_re_timed_is_solved_cold(monkeypatch):
    def refuse(*args):
        raise ValueError("the old path does not fit")

    monkeypatch.setattr("ueejam.classroom.planner.resample", refuse)
    s1 = S0.replace(T=70.0)
    plan = plan_solve(s1, "max-ee", flown(S0, "max-ee"), True, benchmarks_of(s1))
    assert (plan.how, plan.guaranteed, plan.start) == ("cold", True, None)
    assert plan.call == f'ueejam.solve(scenario, "max-ee", benchmarks={BENCH})'


def test_max_ee_with_a_benchmark_hidden_or_another_scenario_s_benchmarks_drops_the_guarantee():
    previous, s1 = flown(S0, "max-ee"), S0.replace(P_m=0.5)
    for bench in (benchmarks_of(s1)[:1], benchmarks_of(S0)):
        plan = plan_solve(s1, "max-ee", previous, True, bench)
        assert (plan.how, plan.guaranteed, plan.benchmarks) == ("warm", False, ())
        assert plan.kwargs() == {"start": previous, "guarantee": False}
        assert plan.call == 'ueejam.solve(scenario, "max-ee", start=previous, guarantee=False)'


def test_the_same_scenario_is_unchanged_unless_a_guarantee_is_to_be_added():
    previous, bench = flown(S0, "max-ee"), benchmarks_of(S0)
    kept = plan_solve(S0, "max-ee", previous, True, bench)
    assert (kept.how, kept.previous, kept.call) == ("unchanged", previous, EVALUATE_CALL)
    with pytest.raises(ValueError, match="has no solve"):
        kept.kwargs()
    added = plan_solve(S0, "max-ee", previous, False, bench)
    assert (added.how, added.guaranteed) == ("warm", True) and added.kwargs()["start"] is previous


def test_max_ee_without_jamming_is_re_evaluated_after_a_jammer_change_and_another_aircraft_is_cold():
    previous = flown(S0, "max-ee-no-jamming")
    plan = plan_solve(S0.replace(jammers=((50.0, 0.0), (0.0, 900.0))), "max-ee-no-jamming", previous)
    assert (plan.how, plan.guaranteed, plan.previous, plan.start) == ("re-evaluated", False, previous, None)
    assert plan.call == EVALUATE_CALL and not plan.solves
    rotary = S0.replace(aircraft="rotary-wing", v_min=0.0)
    assert plan_solve(rotary, "max-ee-no-jamming", previous).how == "cold"


def test_a_plan_is_a_frozen_value():
    plan = SolvePlan("max-throughput", "cold")
    with pytest.raises(AttributeError):
        plan.how = "warm"  # type: ignore[misc]
    assert plan == SolvePlan("max-throughput", "cold") and hash(plan) == hash(SolvePlan("max-throughput", "cold"))

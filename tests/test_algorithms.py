"""Algorithm 1 and the benchmarks on short scenarios: feasibility, monotonicity, the guarantee."""

from __future__ import annotations

import re

import numpy as np
import pytest

import ueejam
from ueejam.algorithms import ALGORITHMS
from ueejam.options import AS_PRINTED


@pytest.mark.parametrize("algorithm", ALGORITHMS)
def test_solutions_satisfy_eqs_1_to_7(small_solutions, algorithm):
    sol = small_solutions[algorithm]
    assert sol.algorithm == algorithm and sol.q.shape == sol.v.shape == sol.a.shape == (40, 2)
    res = sol.metrics.residuals
    assert max(res.values()) < 1e-6, res
    speed = np.linalg.norm(sol.v, axis=1)
    assert speed.min() >= 3.0 * (1 - 1e-6) and speed.max() <= 100.0 * (1 + 1e-6)
    assert np.linalg.norm(sol.a, axis=1).max() <= 5.0 * (1 + 1e-6)
    np.testing.assert_allclose(sol.q[-1], (500.0, 0.0), atol=1e-4)
    assert sol.converged and sol.solves >= 1


def test_max_ee_is_no_worse_than_both_benchmarks(small_solutions):
    ee = {alg: s.metrics.table1_energy_efficiency for alg, s in small_solutions.items()}
    assert ee["max-ee"] >= ee["max-ee-no-jamming"] and ee["max-ee"] >= ee["max-throughput"]
    thr = {alg: s.metrics.table1_throughput_kbit for alg, s in small_solutions.items()}
    assert thr["max-throughput"] >= max(thr.values()) * (1 - 1e-6)


def test_no_jamming_design_ignores_the_jammers_but_is_evaluated_with_them(small, small_solutions):
    sol = small_solutions["max-ee-no-jamming"]
    assert sol.scenario == small
    other = ueejam.solve(small.replace(jammers=((400.0, 900.0),)), "max-ee-no-jamming")
    np.testing.assert_allclose(other.q, sol.q, atol=1e-9)  # same design: the jammers play no part
    assert other.metrics.energy_j == pytest.approx(sol.metrics.energy_j, rel=1e-12)
    assert other.metrics.table1_throughput_kbit != pytest.approx(sol.metrics.table1_throughput_kbit, rel=1e-3)


@pytest.mark.parametrize("strategy", ueejam.STRATEGIES)
def test_every_sca_step_keeps_or_raises_the_ee(small, strategy):
    sol = ueejam.solve(small, "max-ee", strategy=strategy, start="straight", guarantee=False)
    fine = [it for it in sol.history if it.dt == small.dt]
    values = [it.true_objective for it in fine]
    assert all(b >= a * (1 - 1e-7) for a, b in zip(values, values[1:])), values
    for it in sol.history:
        assert it.objective <= it.true_objective * (1 + 1e-7)  # (24) is a lower bound of the true EE


def test_algorithm1_runs_dinkelbach_to_eta(small):
    sol = ueejam.solve(small, "max-ee", strategy="algorithm1", start="straight", guarantee=False)
    assert sol.converged
    for it in sol.history:
        assert abs(it.F[-1]) <= 10.0  # |F(lambda)| <= eta at the end of every inner loop
        assert list(it.lam) == sorted(it.lam)  # Dinkelbach's lambda never decreases
        assert it.inner_iterations == len(it.F) >= 1
    merged = ueejam.solve(small, "max-ee", strategy="merged", start="straight", guarantee=False)
    assert all(it.inner_iterations == 1 for it in merged.history)
    assert merged.metrics.table1_energy_efficiency == pytest.approx(sol.metrics.table1_energy_efficiency, rel=0.02)


def test_guarantee_beats_a_poor_start(small_two_jammers):
    s = small_two_jammers
    bench = [ueejam.solve(s, alg) for alg in ueejam.BENCHMARKS]
    sol = ueejam.solve(s, "max-ee", start="straight", max_outer=1, benchmarks=bench)
    assert sol.metrics.table1_energy_efficiency >= max(b.metrics.table1_energy_efficiency for b in bench)
    labels = [c[0] for c in sol.candidates]
    assert any("solution" in lab for lab in labels), labels  # it ran from a benchmark trajectory
    unguarded = ueejam.solve(s, "max-ee", start="straight", max_outer=1, guarantee=False)
    assert unguarded.metrics.table1_energy_efficiency < sol.metrics.table1_energy_efficiency
    assert not unguarded.converged  # stopped by max_outer, and says so


def test_starting_points():
    s = ueejam.paper_case(1)
    line = ueejam.straight_line(s)
    np.testing.assert_allclose(np.linalg.norm(line.v, axis=1), 1000 / 150)
    loop = ueejam.over_source(s)
    assert ueejam.evaluate(s, loop.q, loop.v, loop.a).max_residual < 1e-6
    assert np.min(np.linalg.norm(loop.q - np.array(s.source), axis=1)) < 400  # it does go to the source
    long = ueejam.paper_case(2, T=500.0)
    with pytest.raises(ValueError, match=r"straight line is infeasible: its speed .* = 2 m/s is below v_min = 3 m/s"):
        ueejam.straight_line(long)
    start = ueejam.default_start(long)
    assert start.label == "over the source"
    assert ueejam.evaluate(long, start.q, start.v, start.a).max_residual < 1e-6


def test_fixed_boundary_velocities_and_mass():
    s = ueejam.Scenario(T=40.0, dt=1.0, mass=10.0, v_start=(25.0, 0.0), v_end=(25.0, 0.0))
    sol = ueejam.solve(s, "max-ee", guarantee=False)
    np.testing.assert_allclose(sol.v[0], (25.0, 0.0), atol=1e-5)
    np.testing.assert_allclose(sol.v[-1], (25.0, 0.0), atol=1e-5)
    assert sol.metrics.delta_k_j == pytest.approx(0.0, abs=1e-3)
    with pytest.raises(ValueError, match=r"mass = 10 kg with free v_start and v_end: the design can start fast"):
        s.replace(v_start=None, v_end=None)  # refused when the scenario is made, before any solve
    with pytest.raises(ValueError, match=r"mass = 10 kg with free boundary velocities lets Delta_K cancel"):
        ueejam.solve(s.replace(v_start=None, v_end=None, free_end_velocities=True), "max-ee")
    free = ueejam.solve(
        s.replace(v_start=None, v_end=None, mass=0.5, free_end_velocities=True), "max-ee", guarantee=False
    )
    # free boundary speeds with a mass: the optimiser starts fast and ends slow (errata item 3)
    assert free.metrics.delta_k_j < -500.0
    assert np.linalg.norm(free.v[0]) > np.linalg.norm(free.v[-1]) + 20


def test_unknown_algorithm_strategy_start_and_bad_options(small):
    with pytest.raises(ValueError, match=r"unknown algorithm 'max-energy'; choose one of max-ee, max-throughput"):
        ueejam.solve(small, "max-energy")
    with pytest.raises(ValueError, match=r"unknown strategy 'quick'"):
        ueejam.solve(small, strategy="quick")
    with pytest.raises(ValueError, match=r"start must be one of .*; got 'circle'"):
        ueejam.solve(small, "max-throughput", start="circle")
    with pytest.raises(ValueError, match=r"mu must be a finite number > 0, got 0"):
        ueejam.solve(small, mu=0)
    with pytest.raises(ValueError, match=r"max_outer must be an integer >= 1, got 0"):
        ueejam.solve(small, max_outer=0)
    bad = ueejam.Trajectory(np.zeros((40, 2)), np.ones((40, 2)) * 10, np.zeros((40, 2)), "zeros")
    with pytest.raises(ValueError, match=r"the start zeros is not feasible: constraint eq4 is violated by 5.00e-01"):
        ueejam.solve(small, "max-throughput", start=bad)


def test_warm_start_from_a_solution(small, small_solutions):
    prev = small_solutions["max-ee"]
    again = ueejam.solve(small, "max-ee", start=prev, guarantee=False)
    assert again.metrics.table1_energy_efficiency >= prev.metrics.table1_energy_efficiency * (1 - 1e-9)
    assert again.solves <= 3


def test_the_printed_jammer_bound_runs_with_nested_dinkelbach(small_two_jammers):
    """bound_height=False (eq. 22 as printed) is not tight at the expansion point: F can start negative."""
    sol = ueejam.solve(
        small_two_jammers, "max-ee", strategy="algorithm1", start="straight", guarantee=False, bound_height=False
    )
    assert sol.metrics.max_residual < 1e-6
    assert sol.history[0].F[0] < 0  # the first Dinkelbach step sees lambda above what the bound allows
    assert all(lam >= 0 for it in sol.history for lam in it.lam)


def test_an_exhausted_inner_loop_is_not_converged(small):
    sol = ueejam.solve(small, "max-ee", strategy="algorithm1", start="straight", guarantee=False, max_inner=1)
    assert not sol.converged  # the first outer step cannot reach |F| <= eta in one solve
    assert sol.metrics.max_residual < 1e-6


def test_a_fixed_first_velocity_across_the_line(small):
    s = small.replace(v_start=(0.0, 25.0))
    line = ueejam.straight_line(s)
    np.testing.assert_allclose(line.v[0], (0.0, 25.0), atol=1e-6)
    sol = ueejam.solve(s, "max-ee", guarantee=False)
    np.testing.assert_allclose(sol.v[0], (0.0, 25.0), atol=1e-5)
    assert sol.metrics.max_residual < 1e-6


def test_solve_options_are_one_validated_hashable_value(small):
    a = ueejam.SolveOptions(eta=10, solver_options={"max_iter": 50, "verbose": False})
    b = ueejam.SolveOptions(solver_options={"verbose": False, "max_iter": 50})
    assert a == b and hash(a) == hash(b) and isinstance(a.eta, float)
    assert a.clarabel == {"max_iter": 50, "verbose": False}
    with pytest.raises(ValueError, match=r"unknown option\(s\) mu_outer of ueejam.solve; allowed: start, strategy"):
        ueejam.solve(small, mu_outer=1e-3)
    with pytest.raises(ValueError, match=r"guarantee must be True or False, got 1"):
        ueejam.SolveOptions(guarantee=1)
    with pytest.raises(ValueError, match=r"start must be one of auto, straight, over-source, .*; got 'default'"):
        ueejam.SolveOptions(start="default")
    with pytest.raises(ValueError, match=r"unknown strategy 'fast'; choose one of coarse-to-fine, merged"):
        ueejam.SolveOptions(strategy="fast")


def test_keywords_and_options_are_the_same_call(small):
    by_keywords = ueejam.solve(small, "max-ee", start="straight", mu=1e-2, guarantee=False)
    by_options = ueejam.solve(small, "max-ee", options=ueejam.SolveOptions(start="straight", mu=1e-2, guarantee=False))
    assert by_keywords.options == by_options.options
    np.testing.assert_allclose(by_keywords.q, by_options.q, atol=1e-9)
    assert by_keywords.options.strategy == "coarse-to-fine"  # 2 s slots are coarser than small's 1 s
    changed = ueejam.solve(small, "max-ee", options=by_options.options, mu=1e-3)  # keywords change options
    assert changed.options == by_options.options.replace(mu=1e-3)


def test_effective_options_fold_what_cannot_change_the_solution(small):
    eff = ueejam.algorithms.effective_options
    coarse = small.replace(dt=2.0)  # coarse_dt = dt: no coarse stage, so coarse-to-fine is merged
    assert eff(coarse, "max-ee", ueejam.SolveOptions()) == eff(
        coarse, "max-ee", ueejam.SolveOptions(strategy="merged", coarse_dt=4.0 / 3)
    )
    assert eff(small, "max-ee", ueejam.SolveOptions()) != eff(small, "max-ee", ueejam.SolveOptions(strategy="merged"))
    assert eff(small, "max-throughput", ueejam.SolveOptions()).strategy == "merged"  # it never takes the coarse stage
    assert not eff(small, "max-throughput", ueejam.SolveOptions()).guarantee
    sol = ueejam.solve(coarse, "max-ee", guarantee=False)
    assert sol.options.strategy == "merged" and {it.dt for it in sol.history} == {2.0}


def test_benchmarks_must_be_both_and_only_with_the_guarantee(small, small_solutions):
    with pytest.raises(ValueError, match=r"one max-throughput and one max-ee-no-jamming solution"):
        ueejam.solve(small, "max-ee", benchmarks=[small_solutions["max-throughput"]])
    with pytest.raises(ValueError, match=r"benchmarks are only used by the guarantee"):
        ueejam.solve(
            small,
            "max-ee",
            guarantee=False,
            benchmarks=[small_solutions["max-throughput"], small_solutions["max-ee-no-jamming"]],
        )


def _set_to_expansion_point(sp, t: ueejam.Trajectory) -> None:
    """Give every variable of the subproblem its value at the expansion point (scaled units, tight slacks)."""
    from ueejam.subproblem import ACCEL_UNIT, LENGTH_UNIT, SPEED_UNIT

    s, var = sp.scenario, sp.variables
    var["q"].value, var["v"].value, var["a"].value = t.q / LENGTH_UNIT, t.v / SPEED_UNIT, t.a / ACCEL_UNIT
    var["l"].value, var["i"].value = np.ones(s.N), np.ones(s.N)
    if var["delta"] is not None:
        var["delta"].value = np.ones((s.N, s.M))
    tau = np.linalg.norm(t.v, axis=1) / SPEED_UNIT
    var["tau"].value = tau
    (w,) = [x for x in sp.problem.variables() if x.name() == "w"]
    w.value = (1 + np.sum(t.a**2, axis=1) / s.aircraft.g**2) / tau
    for x in sp.problem.variables():
        if x.name() == "V^l[1]":  # the tangent of ||v[1]||^2 in Delta_K (mass > 0, free v[1])
            x.value = np.sum(t.v[0] ** 2) / SPEED_UNIT**2


@pytest.mark.parametrize("mass", [0.0, 0.5])
def test_the_expansion_point_is_feasible_for_25_with_F_zero(small_two_jammers, mass):
    """The premise of the monotone climb: the current point is feasible for (25) and its bound ratio is its EE."""
    from ueejam.subproblem import ExpansionPoint, build

    s = small_two_jammers.replace(mass=mass, free_end_velocities=mass > 0)
    t = ueejam.straight_line(s)
    sp = build(s, ExpansionPoint.at(s, t.q, t.v), "ee")
    _set_to_expansion_point(sp, t)
    violations = {label: max(float(np.max(c.violation())) for c in group) for label, group in sp.constraints.items()}
    assert max(violations.values()) < 1e-9, violations
    ee = ueejam.evaluate(s, t.q, t.v, t.a).table1_energy_efficiency
    sp.lam.value = ee
    assert sp.numerator.value / sp.denominator.value == pytest.approx(ee, rel=1e-9)
    assert sp.numerator.value - ee * sp.denominator.value == pytest.approx(0.0, abs=1e-9 * sp.numerator.value)


def test_the_printed_jammer_bound_excludes_the_expansion_point(small_two_jammers):
    """With eq. (22) as printed (no H^2) the current point violates (23): the premise above fails (errata item 2)."""
    from ueejam.subproblem import ExpansionPoint, build

    s = small_two_jammers
    t = ueejam.straight_line(s)
    sp = build(s, ExpansionPoint.at(s, t.q, t.v), "ee", bound_height=False)
    _set_to_expansion_point(sp, t)
    assert max(float(np.max(c.violation())) for c in sp.constraints["(23)"]) > 1e-3


def test_the_benchmarks_straightforward_runs_build_every_problem_again_and_solve_the_same(small, monkeypatch):
    from benchmarks import solver
    from ueejam import subproblem

    builds = []
    real = subproblem.build
    monkeypatch.setattr(solver, "build", lambda *args: builds.append(1) or real(*args))
    plain = ueejam.algorithms.solve_with(small, "max-ee", AS_PRINTED, builder=solver._BuiltEverySolve)
    ours = ueejam.solve(small, "max-ee", options=AS_PRINTED)
    assert len(builds) == plain.solves == ours.solves > len(ours.history)  # one build per convex solve
    np.testing.assert_allclose(plain.q, ours.q, atol=1e-6)


# ----------------------------------------------------------------- start="auto" survives a failing start
def failing_sca(monkeypatch, fails: dict[str, Exception]):
    """Make SCA from each start labelled in ``fails`` raise its exception (on any stage)."""
    real = ueejam.algorithms._sca

    def sca(design, kind, start, options, callback=None, builder=ueejam.subproblem.compiled):
        if start.label in fails:
            raise fails[start.label]
        return real(design, kind, start, options, callback, builder)

    monkeypatch.setattr(ueejam.algorithms, "_sca", sca)


INFEASIBLE = ueejam.SolverError(
    "Clarabel ended the ee subproblem with status 'infeasible', not 'optimal'", "infeasible"
)
NO_GUARANTEE = ueejam.SolveOptions(guarantee=False)


def auto_without(monkeypatch, small, dropped: str) -> ueejam.Solution:
    """start="auto" on ``small`` as if ``dropped`` were not one of its starts (no result cache)."""
    with monkeypatch.context() as m:
        m.setitem(ueejam.options.AUTO_STARTS, "ee", tuple(n for n in ueejam.options.AUTO_STARTS["ee"] if n != dropped))
        return ueejam.algorithms.solve_with(small, "max-ee", NO_GUARANTEE)


def test_auto_drops_a_start_whose_sca_fails_with_one_warning(small, monkeypatch):
    best = ueejam.algorithms.solve_with(small, "max-ee", NO_GUARANTEE)
    assert best.start == "over-source"  # the start that wins here: make it fail
    failing_sca(monkeypatch, {"over-source": INFEASIBLE})
    with pytest.warns(UserWarning) as record:
        sol = ueejam.algorithms.solve_with(small, "max-ee", NO_GUARANTEE)
    messages = [str(w.message) for w in record if issubclass(w.category, UserWarning)]
    assert len(messages) == 1  # one warning for the one start, naming it and the solver's status
    assert messages[0] == (
        "the start 'over-source' is dropped, its SCA failed with status 'infeasible': "
        "Clarabel ended the ee subproblem with status 'infeasible', not 'optimal'"
    )
    monkeypatch.undo()
    # the result is the one "auto" gives without that start: a surviving start's, ranked and refined
    expected = auto_without(monkeypatch, small, "over-source")
    assert sol.start == expected.start != "over-source"
    np.testing.assert_array_equal(sol.q, expected.q)
    assert sol.metrics.table1_energy_efficiency == expected.metrics.table1_energy_efficiency
    assert sol.metrics.max_residual < 1e-6 and sol.converged


def test_auto_drops_a_start_that_a_custom_builder_fails(small, monkeypatch):
    """A builder (``solve_with(..., builder=)``) that fails on the straight start's first expansion point."""
    first = ueejam.algorithms.plan_stages(small, "ee", NO_GUARANTEE) or small
    bad_q = ueejam.options.NAMED_STARTS["straight"](first).q

    def builder(scenario, point, objective, bound_height):
        if point.q.shape == bad_q.shape and np.allclose(point.q, bad_q):
            raise ueejam.SolverError(
                "the ee subproblem ended with status 'numerical_error' (injected)", "numerical_error"
            )
        return ueejam.subproblem.compiled(scenario, point, objective, bound_height)

    with pytest.warns(UserWarning, match=r"^the start 'straight' is dropped, its SCA failed with status "):
        sol = ueejam.algorithms.solve_with(small, "max-ee", NO_GUARANTEE, builder=builder)
    expected = auto_without(monkeypatch, small, "straight")
    assert sol.start == expected.start != "straight"
    np.testing.assert_array_equal(sol.q, expected.q)
    assert all(not label.startswith("straight") for label, _ in sol.candidates)


def test_auto_drops_an_infeasible_start_and_fails_only_when_every_start_does(small, monkeypatch):
    starts = ueejam.algorithms._build_starts(ueejam.algorithms._plan(small, "max-ee", NO_GUARANTEE, None, None))[0]
    labels = [s.traj.label for s in starts]
    assert len(labels) >= 2
    # a ValueError (an infeasible start) drops that start too
    failing_sca(monkeypatch, {labels[0]: ValueError("v must be nonzero in every slot")})
    with pytest.warns(UserWarning, match=rf"^the start '{labels[0]}' is dropped, .* ValueError: v must be nonzero"):
        sol = ueejam.algorithms.solve_with(small, "max-ee", NO_GUARANTEE)
    assert sol.start in labels[1:]
    monkeypatch.undo()
    failing_sca(monkeypatch, dict.fromkeys(labels, INFEASIBLE))
    every = "; ".join(f"'{label}' with status 'infeasible': {INFEASIBLE}" for label in labels)
    with (
        pytest.warns(UserWarning) as record,
        pytest.raises(ueejam.SolverError, match=f"^{re.escape(f'every start failed: {every}')}$") as err,
    ):
        ueejam.algorithms.solve_with(small, "max-ee", NO_GUARANTEE)
    assert err.value.status == "infeasible"  # the status they share
    assert sorted(str(w.message).split("'")[1] for w in record) == sorted(labels)  # one warning per start


def test_one_named_start_that_fails_still_raises_and_two_drop_one(small, monkeypatch):
    import warnings

    failing_sca(monkeypatch, {"straight": INFEASIBLE})
    with warnings.catch_warnings():
        warnings.simplefilter("error")  # no warning: the start's own error
        with pytest.raises(
            ueejam.SolverError, match=r"^Clarabel ended the ee subproblem with status 'infeasible'"
        ) as err:
            ueejam.algorithms.solve_with(small, "max-ee", NO_GUARANTEE.replace(start="straight"))
    assert err.value.status == "infeasible"
    with pytest.warns(UserWarning, match=r"^the start 'straight' is dropped"):
        sol = ueejam.algorithms.solve_with(small, "max-ee", NO_GUARANTEE.replace(start=("straight", "over-source")))
    assert sol.start == "over-source" and [label for label, _ in sol.candidates] == ["over-source"]


def test_auto_refines_the_next_start_when_the_best_fails_on_the_fine_slots(small, monkeypatch):
    """Coarse-to-fine: the best coarse run's fine stage fails, so the next start is continued and refined."""
    real, refined = ueejam.algorithms._refine, []

    def refine(p, run):
        refined.append(run)
        if len(refined) == 1:
            raise INFEASIBLE
        return real(p, run)

    monkeypatch.setattr(ueejam.algorithms, "_refine", refine)
    with pytest.warns(
        UserWarning, match=r"^the start 'over-source' is dropped, its SCA failed with status 'infeasible'"
    ):
        sol = ueejam.algorithms.solve_with(small, "max-ee", NO_GUARANTEE)
    assert sol.options.strategy == "coarse-to-fine" and len(refined) == 2
    monkeypatch.undo()
    expected = auto_without(monkeypatch, small, "over-source")
    assert sol.start == expected.start != "over-source"
    np.testing.assert_array_equal(sol.q, expected.q)
    assert [it.dt for it in sol.history] == [it.dt for it in expected.history]  # the coarse run, then the fine one

"""Algorithm 1 (SCA with Dinkelbach's method) and the two benchmarks of Section IV.

:func:`ueejam.solve` is the entry point::

    sol = ueejam.solve(ueejam.paper_case(1), "max-ee")
    sol.metrics.table1_energy_efficiency

Algorithms
----------
``"max-ee"``
    Algorithm 1: an outer SCA loop around the expansion point, until the relative
    change of the objective of (24) is below mu; an inner Dinkelbach loop on (25) until
    ``|F(lambda)| <= eta``.
``"max-throughput"``
    The same SCA with the denominator of (24) dropped (one solve per outer iteration).
``"max-ee-no-jamming"``
    Algorithm 1 on the scenario without its jammers; the result is evaluated with them.

Strategies
----------
``strategy="coarse-to-fine"`` (default), ``"merged"`` or ``"algorithm1"`` (the paper's
nested loops): see :class:`ueejam.SolveOptions`, where every option of :func:`ueejam.solve` is
defined, checked and documented.
"""

from __future__ import annotations

import dataclasses
import functools
import time
import warnings
from collections.abc import Callable, Iterator, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from . import model
from .initial import Trajectory, check_feasible, respect_constraints, track
from .model import Metrics
from .objectives import LeastEnergy, MaxEE, MaxThroughput, Objective, objective_from
from .options import AUTO_RANK_ITERATIONS, AUTO_STARTS, NAMED_STARTS, SolveOptions, solve_options
from .scenario import Scenario
from .subproblem import SOLVE_COUNTER, ExpansionPoint, SolverError, compiled

#: The two benchmarks of Section IV, feasible points of the Max-EE problem (its guarantee uses them).
BENCHMARKS = ("max-throughput", "max-ee-no-jamming")
#: The three algorithms, Max EE first.
ALGORITHMS = ("max-ee", *BENCHMARKS)
#: Table I's order, benchmarks first (Max EE's guarantee uses them when they are solved first).
TABLE_ORDER = (*BENCHMARKS, "max-ee")
#: Each algorithm's name in tables, legends and widgets.
LABELS = {
    "max-ee": "Max EE",
    "max-throughput": "Max Throughput",
    "max-ee-no-jamming": "Max EE without jamming",
    "least-energy": "Least energy",
}


def design_scenario(scenario: Scenario, algorithm: str, options: SolveOptions | None = None) -> Scenario:
    """The scenario an algorithm designs for with ``options`` (default ``SolveOptions()``).

    Without the jammers for "max-ee-no-jamming". With ``options.robust`` False the
    jammers' radii are dropped: the design trusts the listed positions (the paper's
    design); otherwise a radius > 0 designs for the worst case.
    """
    if objective_from(algorithm).name == "max-ee-no-jamming":
        return scenario.without_jammers()
    robust = (options if options is not None else SolveOptions()).robust
    return scenario if robust else scenario.replace(jammer_radius=0.0)


def with_scenario(sol: Solution, scenario: Scenario) -> Solution:
    """The same trajectory as a solution of ``scenario`` (same slots), its metrics evaluated there.

    "Max EE without jamming" designs depend only on the scenario without jammers, so one
    design serves every jammer placement.
    """
    if sol.scenario == scenario:
        return sol
    return dataclasses.replace(sol, scenario=scenario, metrics=model.evaluate(scenario, sol.q, sol.v, sol.a))


@dataclass(frozen=True)
class Iteration:
    """One outer (SCA) iteration.

    Attributes
    ----------
    index : int
        1-based outer iteration number within its stage.
    dt : float
        Slot length of this iteration (coarse-to-fine runs have two stages).
    objective : float
        The objective of (24) at the new point: sum R~^l / E~ (Table I's kbit/J) for the
        EE algorithms, sum R~^l (kbit/s) for Max Throughput. A lower bound of ``true_objective``.
    true_objective : float
        The same quantity from the exact model at the new point (design scenario).
    lam : tuple of float
        Dinkelbach's lambda at each inner solve (empty for Max Throughput).
    F : tuple of float
        F(lambda) = max of (25) at each inner solve (empty for Max Throughput).
    solver_time, wall_time : float
        Seconds inside Clarabel, and in all (cvxpy's compilation included).
    """

    index: int
    dt: float
    objective: float
    true_objective: float
    lam: tuple[float, ...]
    F: tuple[float, ...]
    solver_time: float
    wall_time: float

    @property
    def inner_iterations(self) -> int:
        """Number of convex solves in this outer iteration."""
        return max(1, len(self.F))


@dataclass(frozen=True, eq=False)
class Solution:
    """The result of :func:`solve`.

    Attributes
    ----------
    scenario : Scenario
        The scenario solved (for "max-ee-no-jamming", the one with the jammers; the
        design used ``scenario.without_jammers()``).
    algorithm : str
        The objective's name: "max-ee", "max-throughput", "max-ee-no-jamming" or "least-energy".
    q, v, a : ndarray, shape (N, 2)
        The trajectory (m, m/s, m/s^2).
    metrics : Metrics
        Evaluated under the scenario's jammers.
    history : tuple of Iteration
        The outer iterations of the run that produced the trajectory.
    converged : bool
        True when the outer loop stopped by the mu criterion (and every inner loop by eta).
    start : str
        Which starting point produced the trajectory: a name of
        :data:`~ueejam.options.NAMED_STARTS` as ``start=`` spells it (e.g. "loiter-ccw"),
        which ``solve(..., start=sol.start)`` accepts back, or the label of a trajectory
        given as the start (e.g. "max-throughput solution" for Max EE's guarantee).
    options : SolveOptions
        The options as they applied to this run (:func:`~ueejam.algorithms.effective_options`).
    candidates : tuple of (str, float)
        For multi-start runs, each start's label and the objective it reached: Table I's
        EE, the objective (24) (``Metrics.table1_energy_efficiency``), or the throughput.
    wall_time : float
        Seconds for the whole call.
    total_solves, total_solver_time : int, float
        Every convex solve of the call (all starts, tracking QPs and any benchmark runs
        it solved itself), and the seconds spent inside the solver.
    from_cache : bool
        True when this call loaded the solution from the result cache instead of solving
        (``wall_time`` and the solve counts are then those of the run that computed it);
        see :mod:`ueejam.cache` for when results are cached.
    objective : MaxEE, MaxThroughput or LeastEnergy
        The objective solved for (:mod:`ueejam.objectives`); ``algorithm`` is its name.
    worst_case_metrics : Metrics
        The metrics with every jammer at the point of its disk nearest the UAV
        (:func:`ueejam.evaluate_worst_case`): what a robust design (``jammer_radius`` > 0)
        is designed for. Equal to ``metrics`` when every radius is 0.
    """

    scenario: Scenario
    algorithm: str
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    metrics: Metrics
    history: tuple[Iteration, ...]
    converged: bool
    start: str = ""
    options: SolveOptions = field(default_factory=SolveOptions)
    candidates: tuple[tuple[str, float], ...] = ()
    wall_time: float = 0.0
    total_solves: int = 0
    total_solver_time: float = 0.0
    from_cache: bool = False
    objective: Objective | None = None

    @functools.cached_property
    def worst_case_metrics(self) -> Metrics:
        """The metrics with every jammer at its disk's point nearest the UAV (see the class docstring)."""
        return model.evaluate_worst_case(self.scenario, self.q, self.v, self.a)

    @property
    def trajectory(self) -> Trajectory:
        return Trajectory(self.q, self.v, self.a, label=f"{self.algorithm} solution")

    @property
    def solves(self) -> int:
        """Convex subproblem solves of the run that produced the trajectory."""
        return sum(it.inner_iterations for it in self.history)

    @property
    def solver_time(self) -> float:
        """Seconds inside the convex solver for the run that produced the trajectory."""
        return sum(it.solver_time for it in self.history)


Builder = Callable[..., Any]  # build(scenario, point, objective, bound_height) -> a Subproblem


@dataclass(frozen=True)
class _Run:
    traj: Trajectory
    history: tuple[Iteration, ...]
    converged: bool
    value: float  # EE (or throughput) of traj under the design scenario


@dataclass(frozen=True)
class _Start:
    traj: Trajectory
    given: bool  # given by the caller: a candidate itself, solved on the scenario's slots only


@dataclass(frozen=True)
class _Problem:
    """What one solve works on, fixed before anything is solved."""

    scenario: Scenario  # as given, with its jammers
    algorithm: str
    design: Scenario  # the scenario the algorithm designs for (design_scenario)
    objective: Objective
    coarse: Scenario | None  # the coarse stage of "coarse-to-fine", or None: the fine stage only
    options: SolveOptions  # as they apply to this problem (effective_options)
    callback: Callable[[Iteration, Trajectory], None] | None
    builder: Builder

    def sca(self, stage: Scenario, start: Trajectory, max_outer: int | None = None) -> _Run:
        options = self.options if max_outer is None else self.options.replace(max_outer=max_outer)
        return _sca(stage, self.objective, start, options, self.callback, self.builder)

    @property
    def kind(self) -> str:
        """The objective's kind: "ee", "throughput" or "energy"."""
        return self.objective.kind


def _objective_of(design: Scenario, objective: Objective, traj: Trajectory) -> float:
    """The objective's rank of ``traj`` (larger is better): Table I's EE, the throughput, or -E."""
    m = model.evaluate_worst_case(design, traj.q, traj.v, traj.a)  # model.evaluate when every radius is 0
    return objective.rank(m)


def _kind(algorithm) -> str:
    return objective_from(algorithm).kind


def _sca(
    design: Scenario,
    objective: Objective,
    start: Trajectory,
    options: SolveOptions,
    callback: Callable[[Iteration, Trajectory], None] | None = None,
    builder: Builder = compiled,
) -> _Run:
    """SCA from a feasible ``start`` on ``design`` for ``objective`` (Max EE, Max Throughput, least energy).

    Each outer iteration builds (25) at the current point, where every bound is tight,
    so the objective of (24) there is the true EE. With "algorithm1" it runs Dinkelbach's
    loop: lambda = that EE, solve, lambda = sum R~^l / E~ of the solution, until
    |F(lambda)| <= eta (Algorithm 1); otherwise it solves once and moves on. Either way
    the current point is feasible for (25) with F = 0, so each solution has F >= 0: its
    bound ratio, and so its true EE, is at least the current EE. (With
    ``bound_height=False`` the jammer bound is not tight at the current point, and this
    argument, and with it the monotone climb, is lost.) Max Throughput and the least
    energy solve once per iteration (no Dinkelbach); a least-energy run from a start that
    delivers less than its floor first takes Max-Throughput steps until it delivers it.
    The loop stops when the objective changes by at most ``mu`` (relative), or after
    ``max_outer`` iterations; ``converged`` is True only for the first, with every inner
    loop ended by ``eta``.

    Raises
    ------
    ValueError
        For a least-energy run whose Max-Throughput steps settle below the floor.
    """
    traj = start
    current = _objective_of(design, objective, traj)
    history: list[Iteration] = []
    converged, inner_ok = False, True
    for k in range(1, options.max_outer + 1):
        t0 = time.perf_counter()
        step = _step_objective(design, objective, traj)
        sp = builder(design, ExpansionPoint.at(design, traj.q, traj.v), step, options.bound_height)
        if step.kind == "ee":
            # lambda^k = sum R~^l / E~ at the expansion point (Algorithm 1, step 3)
            sol, lams, Fs, solver_time, ended = _dinkelbach(sp, current, options)
            inner_ok = inner_ok and ended
            bound = sol.numerator / sol.denominator
        else:
            sol = sp.solve(**options.clarabel)
            lams, Fs, solver_time = [], [], sol.solve_time
            bound = sol.numerator if step.kind == "throughput" else -sol.denominator
        old = _objective_of(design, step, traj) if step is not objective else current
        traj = Trajectory(sol.q, sol.v, sol.a)
        new = _objective_of(design, objective, traj)
        history.append(
            Iteration(
                index=k,
                dt=design.dt,
                objective=bound,
                true_objective=new,
                lam=tuple(lams),
                F=tuple(Fs),
                solver_time=solver_time,
                wall_time=time.perf_counter() - t0,
            )
        )
        if callback is not None:
            callback(history[-1], traj)
        if step is not objective:  # a Max-Throughput step of a least-energy run
            reached = _objective_of(design, step, traj)
            if _step_objective(design, objective, traj) is not objective and abs(reached - old) <= options.mu * old:
                m = model.evaluate_worst_case(design, traj.q, traj.v, traj.a)
                raise ValueError(
                    f"LeastEnergy(min_kbit={objective.min_kbit:g}): from this start, SCA on the throughput settles "
                    f"at {m.throughput_kbit:.6g} kbit, below the floor"
                )
            current = new
            continue
        done = abs(new - current) <= options.mu * abs(current)  # step 9: relative change below mu
        current = new
        if done:
            converged = inner_ok
            break
    return _Run(traj, tuple(history), converged, current)


_THROUGHPUT = MaxThroughput()


def _step_objective(design: Scenario, objective: Objective, traj: Trajectory) -> Objective:
    """The objective of the next SCA step: ``objective``, or Max Throughput for a least-energy run below its floor."""
    if isinstance(objective, LeastEnergy):
        if not objective.delivers(model.evaluate_worst_case(design, traj.q, traj.v, traj.a)):
            return _THROUGHPUT
    return objective


def _dinkelbach(sp, lam: float, options: SolveOptions):
    """The inner loop on (25) from ``lam``: (last solution, lambdas, F values, solver seconds, ended by eta).

    "algorithm1" updates lambda to sum R~^l / E~ of each solution until |F(lambda)| <= eta
    or ``max_inner`` solves; the other strategies solve once.
    """
    nested = options.strategy == "algorithm1"
    lams, Fs, solver_time = [], [], 0.0
    for _ in range(options.max_inner if nested else 1):
        sol = sp.solve(lam, **options.clarabel)  # step 5: Theta^k from (25)
        solver_time += sol.solve_time
        lams.append(lam)
        Fs.append(sol.objective)
        if not nested or abs(sol.objective) <= options.eta:  # step 7: |F(lambda)| <= eta
            return sol, lams, Fs, solver_time, True
        # step 6 (a ratio below 0 only arises with bounds that are not tight, bound_height=False)
        lam = max(sol.numerator / sol.denominator, 0.0)
    return sol, lams, Fs, solver_time, False  # stopped at max_inner


def resample(traj: Trajectory, old: Scenario, new: Scenario) -> Trajectory:
    """Map a trajectory of scenario ``old`` onto the slots of ``new``, feasibly.

    The path is kept and re-timed: position at fraction t/T of the old flight becomes
    the position at the same fraction of the new one, interpolated linearly at the new
    slot ends. :func:`ueejam.track` then makes it exactly feasible for the new
    kinematics (slot length, flight time, limits). Used for coarse-to-fine solving
    and to warm-start after the flight time changes.
    """
    t_old = np.concatenate([[0.0], np.arange(1, old.N + 1) / old.N])
    t_new = np.arange(1, new.N + 1) / new.N
    q = np.vstack([np.array(old.start), traj.q])
    q_ref = np.column_stack([np.interp(t_new, t_old, q[:, j]) for j in range(2)])
    v_ref = np.column_stack([np.interp(t_new, t_old[1:], traj.v[:, j]) for j in range(2)])  # directions of flight
    label = f"resampled from dt = {old.dt:g} s, T = {old.T:g} s"
    try:
        return track(new, q_ref, v_ref, label=label)
    except (ValueError, SolverError):  # the old directions do not fit the new slots: let track find its own
        return track(new, q_ref, label=label)


def solve(
    scenario: Scenario,
    algorithm: str = "max-ee",
    *,
    options: SolveOptions | None = None,
    benchmarks: Sequence[Solution] | None = None,
    callback: Callable[[Iteration, Trajectory], None] | None = None,
    **option_values: Any,
) -> Solution:
    """Design the UAV trajectory with one of the paper's three algorithms (without the result cache).

    :func:`ueejam.solve` is this function under the caching policy of :mod:`ueejam.cache`.

    Parameters
    ----------
    scenario : Scenario
    algorithm : {"max-ee", "max-throughput", "max-ee-no-jamming"}
    options : SolveOptions, optional
        How to solve (default ``SolveOptions()``); see :class:`ueejam.SolveOptions`.
    benchmarks : sequence of Solution, optional
        Already solved benchmark runs of this scenario (one "max-throughput", one
        "max-ee-no-jamming"), for the guarantee of "max-ee".
    callback : callable, optional
        Called as ``callback(iteration, trajectory)`` after every outer iteration.
    **option_values
        Any field of :class:`ueejam.SolveOptions` (``start``, ``strategy``, ``mu``,
        ``eta``, ``max_outer``, ``max_inner``, ``coarse_dt``, ``guarantee``,
        ``solver_options``, ``bound_height``), changing ``options``:
        ``solve(s, "max-ee", start="straight", mu=1e-4)``.

    Returns
    -------
    Solution
        Its ``options`` are the options as they applied
        (:func:`~ueejam.algorithms.effective_options`).

    Raises
    ------
    ValueError
        For an unknown algorithm or option, a bad option value, a start that does not
        exist for this scenario, or benchmarks that do not fit; before anything is solved.
    SolverError
        If a convex solve does not end "optimal". With several starts ("auto", or a tuple),
        a start whose SCA fails is dropped with a UserWarning naming it and its failure, and
        SolverError is raised only when every start fails, naming each one's failure.

    Notes
    -----
    The stages, each a function of :mod:`ueejam.algorithms`: check the call (``_check``),
    plan the stages (:func:`~ueejam.algorithms.plan_stages`: coarse then fine, or fine
    only), build the starts (``_build_starts``), run SCA from them (``_run_starts``),
    apply the guarantee (``_apply_guarantee``) and pick the best (``_best``).
    """
    return solve_with(
        scenario, algorithm, solve_options(options, **option_values), benchmarks=benchmarks, callback=callback
    )


def solve_with(
    scenario: Scenario,
    algorithm: str,
    options: SolveOptions,
    *,
    benchmarks: Sequence[Solution] | None = None,
    callback: Callable[[Iteration, Trajectory], None] | None = None,
    builder: Builder = compiled,
) -> Solution:
    """:func:`ueejam.solve` with its options as one :class:`ueejam.SolveOptions`, and the subproblem ``builder``.

    ``builder(scenario, point, objective, bound_height)`` makes the convex problem (25) of
    each SCA iteration (default :func:`ueejam.subproblem.compiled`, which reuses one compiled
    problem per shape); ``benchmarks.solver`` passes one that builds the problem again for
    every solve.
    """
    t0, solves0, solver_time0 = time.perf_counter(), SOLVE_COUNTER.solves, SOLVE_COUNTER.solver_time
    _check(scenario, algorithm, options, benchmarks)
    problem = _plan(scenario, algorithm, options, callback, builder)
    starts, best_coarse_only = _build_starts(problem)
    runs = _run_starts(problem, starts, best_coarse_only)
    runs += _apply_guarantee(problem, runs, benchmarks)
    return _best(
        problem,
        runs,
        time.perf_counter() - t0,
        SOLVE_COUNTER.solves - solves0,
        SOLVE_COUNTER.solver_time - solver_time0,
    )


def _check(scenario: Scenario, algorithm: str, options: SolveOptions, benchmarks: Sequence[Solution] | None) -> None:
    """Refuse what cannot be solved, before anything is (the options checked themselves when made)."""
    objective = objective_from(algorithm)  # ValueError naming the algorithms and objectives
    design = design_scenario(scenario, algorithm, options)
    if objective.needs_energy and (least := model.energy_lower_bound(design)) <= 0:
        raise ValueError(
            f"mass = {scenario.mass:g} kg with free boundary velocities lets Delta_K cancel the propulsion "
            f"energy (E_UAV has the lower bound {least:.3g} J <= 0), so the EE may be unbounded: "
            "fix v_start and v_end, or lower the mass"
        )
    if benchmarks is not None:
        if not (objective.name == "max-ee" and options.guarantee):
            raise ValueError('benchmarks are only used by the guarantee of "max-ee" (guarantee=True)')
        mine = sorted(b.algorithm for b in benchmarks) == sorted(BENCHMARKS)
        if not mine or any(b.scenario != scenario for b in benchmarks):
            raise ValueError(f"benchmarks must be one {' and one '.join(BENCHMARKS)} solution of this scenario")


def plan_stages(design: Scenario, kind: str, options: SolveOptions) -> Scenario | None:
    """The coarse stage of "coarse-to-fine" (``design`` with ``coarse_dt`` slots), or None: the fine stage only.

    Max Throughput hovers at v_min in circles a few metres across, which coarse slots
    cannot represent (its 2 s slots reverse direction from one slot to the next), so only
    the EE designs, which turn on circles of 100 m and more, take the coarse stage. It
    is also skipped when ``coarse_dt`` is not coarser than the scenario's slots or T is
    not a whole number (at least 2) of coarse slots.
    """
    if options.strategy != "coarse-to-fine" or kind != "ee" or options.coarse_dt <= design.dt:
        return None
    n = design.T / options.coarse_dt
    if round(n) < 2 or abs(n - round(n)) >= 1e-9:
        return None
    return design.replace(dt=options.coarse_dt)


def effective_options(scenario: Scenario, algorithm: str, options: SolveOptions) -> SolveOptions:
    """The options as they apply to this problem: equal for two calls that compute the same solution.

    "coarse-to-fine" whose coarse stage does not apply (:func:`plan_stages`) is
    "merged", and ``coarse_dt`` then plays no part (it takes its default); ``guarantee``
    is False for the benchmarks, which have none. The result cache keys on these, and
    they are ``Solution.options``.
    """
    changes: dict[str, Any] = {}
    if objective_from(algorithm).name != "max-ee":
        changes["guarantee"] = False
    if not np.any(design_scenario(scenario, algorithm, options).jammer_radii > 0):
        changes["robust"] = False  # no disk to be robust against: the paper's design
    if (
        options.strategy == "coarse-to-fine"
        and plan_stages(design_scenario(scenario, algorithm, options), _kind(algorithm), options) is None
    ):
        changes["strategy"] = "merged"
    if changes.get("strategy", options.strategy) != "coarse-to-fine":
        changes["coarse_dt"] = SolveOptions().coarse_dt
    return options.replace(**changes)


def benchmark_options(options: SolveOptions) -> SolveOptions:
    """The options of the benchmark runs behind a guaranteed "max-ee" solve.

    The same options, from the same named start(s), or "auto" when the Max-EE run starts
    from a given trajectory.
    """
    return options if options.named_start else options.replace(start="auto")


def _plan(scenario: Scenario, algorithm: str, options: SolveOptions, callback, builder: Builder) -> _Problem:
    """The problem of one solve, with its stages planned (:func:`plan_stages`)."""
    objective = objective_from(algorithm)
    design = design_scenario(scenario, algorithm, options)
    return _Problem(
        scenario,
        objective.name,
        design,
        objective,
        plan_stages(design, objective.kind, options),
        effective_options(scenario, algorithm, options),
        callback,
        builder,
    )


def _build_starts(p: _Problem) -> tuple[list[_Start], bool]:
    """The starts, named ones on the first stage's slots; and whether only the best coarse result is refined.

    "auto" builds each start of :data:`~ueejam.options.AUTO_STARTS` that exists, to be
    ranked (:func:`_rank`); a start that does not exist is skipped with its reason, kept
    for the error when none does (one whose SCA fails later is dropped with a warning by
    :func:`_run_starts`). Given starts must exist: each named one is built, each
    trajectory checked.
    """
    first = p.coarse or p.design
    if p.options.start != "auto":
        specs = p.options.start if isinstance(p.options.start, tuple) else (p.options.start,)
        return [_start_of(p.scenario, first, spec) for spec in specs], False
    starts, reasons = [], []
    for name in AUTO_STARTS[p.kind]:
        try:
            starts.append(_named_start(first, name))
        except (ValueError, SolverError) as exc:  # this start does not exist here; say why if none does
            reasons.append(str(exc))
    if p.design.constraints:  # the design without the extra constraints, repaired: often the best start
        try:
            starts.append(_unconstrained_start(p))
        except (ValueError, SolverError) as exc:
            reasons.append(str(exc))
    if not starts:
        raise ValueError("no starting point exists for this scenario: " + "; ".join(reasons))
    return starts, True


def _unconstrained_start(p: _Problem) -> _Start:
    """The design of the same objective without the extra constraints, repaired to respect them (a given start).

    SCA only climbs from where it starts, and an extra constraint such as a no-fly zone can
    leave the named starts on its poor side; the design without it, pushed out of it, is
    near the best design that respects it whenever the constraint costs little.
    """
    free = p.scenario.replace(constraints=())
    sol = solve_with(free, p.objective, p.options.replace(start="auto", guarantee=False), builder=p.builder)
    label = "the design without the extra constraints"
    traj = respect_constraints(p.design, Trajectory(sol.q, sol.v, sol.a, label))
    return _Start(check_feasible(p.design, traj, f"the start {label}"), given=True)


def _named_start(first: Scenario, name: str) -> _Start:
    """The start ``name`` of :data:`~ueejam.options.NAMED_STARTS` on the first stage's slots, labelled by its name.

    The label becomes ``Solution.start``, so a solution's start is accepted back as ``start=``.
    """
    # built without the extra constraints, then repaired to respect them (ueejam.initial.respect_constraints)
    free = first.replace(constraints=()) if first.constraints else first
    traj = respect_constraints(first, dataclasses.replace(NAMED_STARTS[name](free), label=name))
    return _Start(traj, given=False)


def _start_of(scenario: Scenario, first: Scenario, spec) -> _Start:
    """A named start built on the first stage's slots, or a given trajectory (or solution) checked feasible."""
    if isinstance(spec, str):
        return _named_start(first, spec)
    if isinstance(spec, Solution):
        spec = Trajectory(spec.q, spec.v, spec.a, f"{spec.algorithm} solution")
    return _Start(check_feasible(scenario, spec, f"the start {spec.label or 'trajectory'}"), given=True)


def _run_starts(p: _Problem, starts: Sequence[_Start], best_coarse_only: bool) -> list[tuple[str, _Run]]:
    """SCA from every start: a given trajectory on the scenario's slots (and itself as a candidate), a
    named one through the planned stages.

    With several starts (and always with "auto"), a start whose SCA raises (SolverError, or a
    ValueError from an infeasible start) is dropped with one UserWarning that names it and the
    failure, and the others go on; a SolverError naming every start's failure is raised only when
    all of them fail. A single start's failure is raised as it is.
    """
    runs: list[tuple[str, _Run]] = []
    attempt = _Attempt(tolerant=best_coarse_only or len(starts) > 1)
    named = [s for s in starts if not s.given]
    for s in starts:
        if s.given:
            sca = attempt(s.traj.label, lambda s=s: p.sca(p.design, s.traj))
            if sca is not None:
                runs.append((s.traj.label, _Run(s.traj, (), True, _objective_of(p.design, p.objective, s.traj))))
                runs.append((s.traj.label, sca))
    first = p.coarse or p.design
    if best_coarse_only:
        for label, run in _rank(p, first, named, attempt):  # the best start that survives both stages
            if (done := attempt(label, lambda run=run: _refine(p, run) if p.coarse is not None else run)) is not None:
                runs.append((label, done))
                break
    else:
        firsts = [(s.traj.label, attempt(s.traj.label, lambda s=s: p.sca(first, s.traj))) for s in named]
        for label, run in firsts:
            if run is not None and p.coarse is not None:
                run = attempt(label, lambda run=run: _refine(p, run))
            if run is not None:
                runs.append((label, run))
    if not runs:
        raise attempt.all_failed()
    return runs


@dataclass(frozen=True)
class _Attempt:
    """Runs one stage of a start; when ``tolerant``, a failure drops the start with one UserWarning.

    ``failures`` maps each dropped start's label to its failure, ``statuses`` to the solver's
    status (None for a ValueError).
    """

    tolerant: bool
    failures: dict[str, str] = field(default_factory=dict)
    statuses: dict[str, str | None] = field(default_factory=dict)

    def __call__(self, label: str, run: Callable[[], _Run]) -> _Run | None:
        if not self.tolerant:
            return run()
        try:
            return run()
        except (SolverError, ValueError) as exc:
            status = exc.status if isinstance(exc, SolverError) else None
            why = f"status {status!r}: {exc}" if isinstance(exc, SolverError) else f"ValueError: {exc}"
            self.failures[label], self.statuses[label] = why, status
            warnings.warn(f"the start {label!r} is dropped, its SCA failed with {why}", UserWarning, stacklevel=2)
            return None

    def all_failed(self) -> SolverError:
        """The error when no start is left: every start's failure, and their status if they share one."""
        statuses = set(self.statuses.values())
        return SolverError(
            "every start failed: " + "; ".join(f"{label!r} with {why}" for label, why in self.failures.items()),
            statuses.pop() if len(statuses) == 1 else None,
        )


def _rank(p: _Problem, stage: Scenario, starts: Sequence[_Start], attempt: _Attempt) -> Iterator[tuple[str, _Run]]:
    """The runs of "auto" on the first stage: the starts ranked, best first, each one's SCA run to the end.

    Each start runs :data:`~ueejam.options.AUTO_RANK_ITERATIONS` SCA iterations (none: it
    is ranked by its own objective); the best then continues where it stopped, so its
    run is the one SCA run from that start would have been. A start that fails (in its
    ranking iterations or after them) is dropped by ``attempt``; the next one is continued
    only when the caller asks for it (the one before failed, here or in the next stage).
    """
    k = min(AUTO_RANK_ITERATIONS[p.kind], p.options.max_outer)
    heats = []
    for s in starts:
        heat = attempt(
            s.traj.label,
            lambda s=s: (
                p.sca(stage, s.traj, max_outer=k)
                if k
                else _Run(s.traj, (), False, _objective_of(stage, p.objective, s.traj))
            ),
        )
        if heat is not None:
            heats.append((s.traj.label, heat))
    for label, heat in sorted(heats, key=lambda lr: lr[1].value, reverse=True):  # stable: ties keep their order
        run = attempt(label, lambda heat=heat: _continue(p, stage, heat, k))
        if run is not None:
            yield label, run


def _continue(p: _Problem, stage: Scenario, heat: _Run, k: int) -> _Run:
    """The SCA run of ``heat`` (``k`` ranking iterations) continued to the end on ``stage``, one history."""
    left = p.options.max_outer - len(heat.history)
    if (heat.history and len(heat.history) < k) or heat.converged or left < 1:  # it stopped by mu (or may not go on)
        return heat
    rest = p.sca(stage, heat.traj, max_outer=left)
    inner_ok = p.options.strategy != "algorithm1" or all(abs(it.F[-1]) <= p.options.eta for it in heat.history)
    history = heat.history + tuple(dataclasses.replace(it, index=it.index + len(heat.history)) for it in rest.history)
    return dataclasses.replace(rest, history=history, converged=rest.converged and inner_ok)


def _refine(p: _Problem, coarse_run: _Run) -> _Run:
    """The fine stage of "coarse-to-fine" from a coarse result; its history continues the coarse one."""
    run = p.sca(p.design, resample(coarse_run.traj, p.coarse, p.design))
    return dataclasses.replace(
        run, history=coarse_run.history + run.history, converged=coarse_run.converged and run.converged
    )


def _apply_guarantee(
    p: _Problem, runs: list[tuple[str, _Run]], benchmarks: Sequence[Solution] | None
) -> list[tuple[str, _Run]]:
    """Max EE's guarantee: the runs from the better benchmark, when it beats every run so far (else none)."""
    if p.algorithm != "max-ee" or not p.options.guarantee:
        return []
    if benchmarks is None:
        options = benchmark_options(p.options)
        benchmarks = [solve_with(p.scenario, alg, options, builder=p.builder) for alg in BENCHMARKS]
    bench_ee = [_objective_of(p.design, MaxEE(), b.trajectory) for b in benchmarks]  # the worst case, with radii
    best = benchmarks[int(np.argmax(bench_ee))]
    if max(bench_ee) <= max(run.value for _, run in runs):
        return []
    return _run_starts(p, [_start_of(p.scenario, p.design, best)], best_coarse_only=False)


def _best(p: _Problem, runs: list[tuple[str, _Run]], wall_time: float, solves: int, solver_time: float) -> Solution:
    """The best run as the Solution, evaluated under the scenario's jammers, with every candidate listed."""
    label, best = max(runs, key=lambda lr: lr[1].value)
    t = best.traj
    return Solution(
        scenario=p.scenario,
        algorithm=p.algorithm,
        objective=p.objective,
        q=t.q,
        v=t.v,
        a=t.a,
        metrics=model.evaluate(p.scenario, t.q, t.v, t.a),
        history=best.history,
        converged=best.converged,
        start=label,
        options=p.options,
        candidates=tuple((lab if run.history else f"{lab} (unchanged)", run.value) for lab, run in runs),
        wall_time=wall_time,
        total_solves=solves,
        total_solver_time=solver_time,
    )


def design_max_ee(scenario: Scenario, free_space: Solution) -> Solution:
    """Max EE for a scenario's channel: the default solve, and SCA from the free-space design; the better.

    The free-space design (the paper's) satisfies (1)-(7) under any channel, and no SCA
    step lowers the EE of its start, so the result is never below that design flown in
    this channel; the default solve keeps the benchmark guarantee.
    """
    own = solve(scenario, "max-ee")
    warm = solve(scenario, "max-ee", start=free_space.trajectory, guarantee=False)
    return max((own, warm), key=lambda sol: sol.metrics.energy_efficiency)

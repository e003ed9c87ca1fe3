"""The convex subproblem of eqs. (24)/(25), built with cvxpy, one line per equation.

Given an expansion point (the previous SCA iterate), :func:`build` returns the convex
problem

    max  sum_n R~^l[n] - lambda E~_UAV        (25), or  max sum_n R~^l[n]  (Max Throughput)
    s.t. (1)-(6), (11b), (13), (17), (18), (19), (21), (23)

over Theta = {q, v, a, L, I, tau, d_m}, with lambda a cvxpy Parameter so Dinkelbach's
inner loop re-solves the same problem.

Compiled once (:ref:`performance`). The expansion point's data (the tangents of (15),
of ||v||^2 (Sec. III-B) and of (22), the slack values, each jammer's worst point) and
the jammers' positions and powers are cvxpy Parameters too, so the problem is DPP: :func:`template` builds it
for a shape, :meth:`Subproblem.update` moves it to a point, and :func:`compiled` keeps
one per shape (:func:`shape_key`) for the algorithms, so that cvxpy compiles it once.

Units (:ref:`erratum-numerics`). In SI units the data span 20 orders of magnitude (gains
near 1e-10, squared distances near 1e6) and the interior-point solver stalls. So the
solver works in scaled units: lengths in 100 m (squared distances in (100 m)^2), time in
10 s (velocities in 10 m/s, accelerations in 1 m/s^2), and each slack L[n], I[n], d_m[n]
as a multiple of its value at the expansion point, so that every slack is 1 there.
Rates are in kbit/s and energy in J, so lambda is in Table I's kbit/J and F(lambda) is
in kbit, the units of the paper's eta = 10. :class:`SubproblemSolution` returns
everything in SI units.
"""

from __future__ import annotations

import dataclasses
import threading
import time
import warnings
from dataclasses import dataclass, field

import cvxpy as cp
import numpy as np

from . import bounds, conic, model
from .dpp import CompiledCache, ParameterSet
from .objectives import KINDS, objective_from
from .scenario import Scenario

LENGTH_UNIT = 100.0  # m: squared distances are in units of (100 m)^2 (errata: erratum-numerics)
TIME_UNIT = 10.0  # s: velocities are in units of 10 m/s and accelerations of 1 m/s^2
SPEED_UNIT = LENGTH_UNIT / TIME_UNIT
ACCEL_UNIT = LENGTH_UNIT / TIME_UNIT**2
SOLVER_NAME = "CLARABEL"
#: The solver of every solve: cvxpy's Clarabel interface with the fast cone ordering of :mod:`ueejam.conic`
#: (pass it as ``solver=`` to cvxpy's ``solve`` or ``get_problem_data`` of a subproblem).
SOLVER = conic.SOLVER
#: Clarabel's stopping tolerances. Its defaults (1e-8) are at the edge of what double
#: precision reaches on these problems: half the Max-Throughput subproblems of Table I's
#: case 4, and some with four or five jammers even at 1e-7, ended "optimal_inaccurate",
#: their duality gap stalled just above the tolerance. A relative gap of 1e-6 (on an
#: objective that is bounded by the tolerance of the outer loop, 1e-3) ends them "optimal".
SOLVER_OPTIONS = dict(tol_feas=1e-7, tol_gap_abs=1e-6, tol_gap_rel=1e-6)
#: The kinds of subproblem, one per kind of objective (:mod:`ueejam.objectives`).
OBJECTIVES = KINDS
#: The energy (J) per second of flight in which the least-energy subproblem sees its objective.
ENERGY_SCALE = 100.0


class SolverError(RuntimeError):
    """A convex solve did not end with status "optimal"; ``status`` holds cvxpy's status."""

    def __init__(self, message: str, status: str | None = None):
        super().__init__(message)
        self.status = status


class SolveCounter(threading.local):
    """Convex solves in this thread, and seconds inside the solver (for accounting)."""

    solves: int = 0
    solver_time: float = 0.0


#: Every call of :func:`solve_problem` adds to the counter of its thread.
SOLVE_COUNTER = SolveCounter()


def solve_problem(problem: cp.Problem, what: str, **options) -> float:
    """Solve ``problem`` with Clarabel and return the wall time; raise unless "optimal".

    Raises
    ------
    SolverError
        With cvxpy's status, if the solver fails or ends with any status but "optimal".
    """
    t0 = time.perf_counter()
    try:
        with warnings.catch_warnings():  # cvxpy warns of an inaccurate solution; we raise instead
            warnings.filterwarnings("ignore", message="Solution may be inaccurate", category=UserWarning)
            # warm_start=False: a new Clarabel solver for every solve, so that a result does not depend on
            # what the same compiled problem solved before (Clarabel's data update differs in the 9th digit)
            problem.solve(solver=SOLVER, **{"warm_start": False, **SOLVER_OPTIONS, **options})
    except cp.error.SolverError as exc:
        raise SolverError(f"{SOLVER_NAME} failed on {what}: {exc}", "solver_error") from exc
    finally:
        # cvxpy keeps the last Clarabel solver (its factorisation) for a warm start, which warm_start=False
        # never uses; a compiled problem kept for reuse should not hold it
        getattr(problem, "_solver_cache", {}).clear()
    SOLVE_COUNTER.solves += 1
    SOLVE_COUNTER.solver_time += float(problem.solver_stats.solve_time or 0.0)
    if problem.status != cp.OPTIMAL:
        raise SolverError(f"{SOLVER_NAME} ended {what} with status {problem.status!r}, not 'optimal'", problem.status)
    return time.perf_counter() - t0


@dataclass(frozen=True, eq=False)
class ExpansionPoint:
    """The SCA point (q_f, v_f) with the slack values that are tight there (SI units)."""

    q: np.ndarray
    v: np.ndarray
    L: np.ndarray  # 1 / (P_s g_su[n]): (13) with equality, 1/W
    I: np.ndarray  # sum_m P_m g_mu[n] + sigma^2: (14) with equality, W
    d: np.ndarray  # ||q_f[n] - q_m||^2 with the height: (20) with equality, m^2, (N, M)
    # (d is the inverse gain beta0 / g_mu[n]: with a LoS/NLoS channel, D of ueejam.channel; with jammer
    # radii r_m > 0, I and d are the worst case: each jammer at its disk's point nearest q_f[n])

    @classmethod
    def at(cls, scenario: Scenario, q: np.ndarray, v: np.ndarray) -> ExpansionPoint:
        """The expansion point at trajectory (q, v), with L, I and d_m at their true (worst-case) values."""
        q, v = np.asarray(q, dtype=float), np.asarray(v, dtype=float)
        return cls(
            q=q,
            v=v,
            L=1 / model.signal_power(scenario, q),
            I=model.interference_power(scenario, q, worst_case=True),
            d=model.jammer_distance_sq(scenario, q, worst_case=True),
        )


@dataclass(frozen=True, eq=False)
class SubproblemSolution:
    """One solve of the convex subproblem, in SI units.

    ``numerator`` is sum_n R~^l[n] (kbit/s, Table I's convention), ``denominator`` is
    E~_UAV (J), ``objective`` is F(lambda) = numerator - lambda * denominator for the EE
    problem, the numerator for Max Throughput, the denominator for the least-energy
    problem. ``solve_time`` is the solver's own
    time and ``wall_time`` includes cvxpy's compilation.
    """

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    L: np.ndarray
    I: np.ndarray
    d: np.ndarray
    tau: np.ndarray | None
    rate_lb: np.ndarray = field(repr=False)
    numerator: float
    denominator: float | None
    objective: float
    solve_time: float
    wall_time: float
    solver_iterations: int | None


def kinematics(s: Scenario, q, v, a) -> dict[str, list]:
    """The mobility constraints (1)-(6), and fixed boundary velocities, on scaled variables.

    The position updates (1) and (3) follow ``s.kinematics``: as printed, or constant
    acceleration over the slot (:data:`ueejam.scenario.KINEMATICS`).
    """
    dt, c = s.dt / TIME_UNIT, s.accel_term
    start, end = np.array(s.start) / LENGTH_UNIT, np.array(s.end) / LENGTH_UNIT
    N = s.N
    con = {
        "(1)": [q[1:] == q[:-1] + v[1:] * dt + c * a[1:] * dt**2],
        "(2)": [v[1:] == v[:-1] + a[1:] * dt],
        "(3)": [q[0] == start + v[0] * dt + c * a[0] * dt**2],
        "(4)": [q[N - 1] == end],
        "(5)": [cp.norm(a, 2, axis=1) <= s.a_max / ACCEL_UNIT],
        "(6)": [cp.norm(v, 2, axis=1) <= s.v_max / SPEED_UNIT],
    }
    if s.v_start is not None:
        con["v[1] = v_start"] = [v[0] == np.array(s.v_start) / SPEED_UNIT]
    if s.v_end is not None:
        con["v[N] = v_end"] = [v[N - 1] == np.array(s.v_end) / SPEED_UNIT]
    return con


def trajectory_variables(N: int) -> tuple[cp.Variable, cp.Variable, cp.Variable]:
    """The (N, 2) variables q, v, a in scaled units."""
    return cp.Variable((N, 2), name="q"), cp.Variable((N, 2), name="v"), cp.Variable((N, 2), name="a")


def trajectory_values(q, v, a) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The solved q, v, a in SI units (m, m/s, m/s^2)."""
    return q.value * LENGTH_UNIT, v.value * SPEED_UNIT, a.value * ACCEL_UNIT


@dataclass(eq=False)
class Subproblem:
    """The cvxpy problem of eq. (25) (or Max Throughput's) around one expansion point.

    Attributes
    ----------
    problem : cvxpy.Problem
    variables : dict
        The cvxpy variables ``q, v, a, tau`` (scaled units; ``tau`` is None for Max
        Throughput and for a rotary-wing UAV, whose slack of the induced power is ``y``,
        :mod:`ueejam.aircraft`), the scaled slacks ``l, i, delta``, and the paper's slacks as
        expressions in SI units: ``L = L_f l`` (1/W), ``I = I_f i`` (W) and
        ``d = d_f delta`` (m^2, M columns; None without jammers).
    lam : cvxpy.Parameter
        Dinkelbach's lambda (kbit/J); unused for Max Throughput.
    numerator, denominator : cvxpy.Expression
        sum_n R~^l[n] in kbit/s and E~_UAV in J (None for Max Throughput).
    constraints : dict
        Lists of cvxpy constraints keyed by the paper's equation label.
    data : ParameterSet
        The problem's parameters (the expansion point's data and the jammers'), each with
        the function that computes it; :meth:`update` sets them.
    key : tuple
        The shape (:func:`shape_key`): the scenarios this problem can be moved to.
    """

    scenario: Scenario
    point: ExpansionPoint | None
    objective_kind: str
    problem: cp.Problem
    variables: dict
    lam: cp.Parameter
    numerator: cp.Expression
    denominator: cp.Expression | None
    rate_lb: cp.Expression
    constraints: dict
    data: ParameterSet = field(default_factory=ParameterSet, repr=False)
    key: tuple = field(default=(), repr=False)
    floor: cp.Parameter | None = field(default=None, repr=False)

    def set_objective(self, objective) -> Subproblem:
        """Set the objective's own data (the floor of ``LeastEnergy``, kbit); returns self."""
        if self.floor is not None:
            self.floor.value = float(objective.min_kbit)
        return self

    def update(self, scenario: Scenario, point: ExpansionPoint) -> Subproblem:
        """Move the problem to ``point`` of ``scenario`` (same shape) by setting its parameters; returns self.

        No compilation follows: the next solve reuses cvxpy's compiled problem. ``scenario``
        may differ from the one built in :data:`DATA_FIELDS` only (e.g. a jammer moved).

        Raises
        ------
        ValueError
            If ``scenario`` has another shape, or ``point`` does not have N slots.
        """
        if self.key and shape_key(scenario, self.objective_kind, self.key[-1]) != self.key:
            raise ValueError("scenario has another shape than this subproblem (see ueejam.subproblem.shape_key)")
        N, M = scenario.N, scenario.M
        if point.q.shape != (N, 2) or point.v.shape != (N, 2) or point.d.shape != (N, M):
            raise ValueError(f"point must have N = {N} slots and M = {M} jammers, got q of shape {point.q.shape}")
        self.data.assign(scenario, point)
        self.scenario, self.point = scenario, point
        return self

    def solve(self, lam: float | None = None, **solver_options) -> SubproblemSolution:
        """Solve with Clarabel (for the EE problem, at the given lambda); values in SI units.

        Raises
        ------
        SolverError
            If the solver's status is anything but "optimal".
        """
        if self.objective_kind == "ee":
            if lam is None or not np.isfinite(lam) or lam < 0:
                raise ValueError(f"lam must be a finite number >= 0 for the EE subproblem, got {lam!r}")
            self.lam.value = float(lam)
        s = self.scenario
        what = f"the {self.objective_kind} subproblem (N={s.N}, M={s.M})"
        wall = solve_problem(self.problem, what, **solver_options)
        var, stats = self.variables, self.problem.solver_stats
        num = float(self.numerator.value)
        den = None if self.denominator is None else float(self.denominator.value)
        if self.objective_kind == "ee":
            value = num - float(self.lam.value) * den  # F(lambda) of (25)
        else:
            value = num if self.objective_kind == "throughput" else den
        q, v, a = trajectory_values(var["q"], var["v"], var["a"])
        return SubproblemSolution(
            q=q,
            v=v,
            a=a,
            L=var["L"].value,
            I=var["I"].value,
            d=var["d"].value if var["d"] is not None else np.zeros((s.N, 0)),
            tau=None if var["tau"] is None else var["tau"].value * SPEED_UNIT,
            rate_lb=np.asarray(self.rate_lb.value, dtype=float),
            numerator=num,
            denominator=den,
            objective=value,
            solve_time=float(stats.solve_time or 0.0),
            wall_time=wall,
            solver_iterations=stats.num_iters,
        )


def build(scenario: Scenario, point: ExpansionPoint, objective="ee", bound_height: bool = True) -> Subproblem:
    """Build the convex subproblem (25) around ``point``.

    Parameters
    ----------
    scenario : Scenario
        The design scenario; its parts supply their terms: the aircraft its speed floor and
        power bound, the channel (13) and (23), the jammers (19)-(23) on their uncertainty
        set (known positions, or disks of radius ``jammer_radius`` > 0), every extra
        constraint its restriction; every combination builds, and the problem stays a
        second-order cone program. Pass ``scenario.without_jammers()`` for "Max EE
        without jamming".
    point : ExpansionPoint
        The previous iterate (q_f, v_f) with its tight slacks, in SI units.
    objective : objective or {"ee", "throughput", "energy"}
        An objective of :mod:`ueejam.objectives` or its kind: "ee" builds F(lambda) of eq.
        (25); "throughput" drops the denominator of (24) (the "Max Throughput" benchmark,
        :ref:`erratum-benchmarks`); "energy" minimises E~ with the floor dt sum R~^l >= min_kbit.
    bound_height : bool
        Include the UAV's height H^2 in the jammer-distance bound (22). False uses the
        bound as printed, which underestimates every jammer distance by H^2 (:ref:`erratum-height`).

    Notes
    -----
    The expansion point's data (its tangents, slack values and worst-case jammer points)
    and the jammers' positions and powers are cvxpy Parameters, so the problem is DPP:
    :meth:`Subproblem.update` moves it to a new point without compiling it again, and
    :func:`compiled` keeps one per shape for the algorithms. Every call of ``build``
    returns a new problem.
    """
    sp = template(scenario, objective, bound_height).update(scenario, point)
    return sp if isinstance(objective, str) else sp.set_objective(objective)


def _kind(objective) -> str:
    if isinstance(objective, str) and objective in OBJECTIVES:
        return objective
    if isinstance(objective, str):
        raise ValueError(
            f"objective must be one of {OBJECTIVES} or an objective of ueejam.objectives, got {objective!r}"
        )
    return objective_from(objective).kind


def template(scenario: Scenario, objective="ee", bound_height: bool = True) -> Subproblem:
    """The parameterised subproblem (25) of ``scenario``'s shape, at no point yet (:meth:`Subproblem.update`).

    It iterates over the scenario's parts, each adding its terms and the parameters they need.
    """
    kind = _kind(objective)
    s = scenario
    N, ell, u = s.N, LENGTH_UNIT, SPEED_UNIT
    par = ParameterSet()  # the data, each parameter with the function that computes it at a point

    q, v, a = trajectory_variables(N)
    # The slacks, each a multiple of its value at the expansion point (errata: erratum-numerics):
    # L[n] = L_f[n] l[n], I[n] = I_f[n] i[n], d_m[n] = d_f[n, m] delta[n, m].
    l = cp.Variable(N, name="l", pos=True)
    i = cp.Variable(N, name="i", pos=True)
    L_f = par.add(lambda s, p: p.L, N, nonneg=True, name="L_f")
    I_f = par.add(lambda s, p: p.I, N, nonneg=True, name="I_f")
    L, I = cp.multiply(L_f, l), cp.multiply(I_f, i)

    con = kinematics(s, q, v, a)  # (1)-(6)
    # V^l[n] = ||v_f[n]||^2 + 2 v_f[n]^T (v[n] - v_f[n]) = 2 v_f[n]^T v[n] - ||v_f[n]||^2 (Sec. III-B)
    v_f = par.add(lambda s, p: p.v / u, (N, 2), name="v_f")
    v_f_sq = par.add(lambda s, p: np.sum((p.v / u) ** 2, axis=1), N, nonneg=True, name="||v_f||^2")
    V_l = 2 * cp.sum(cp.multiply(v_f, v), axis=1) - v_f_sq
    # the aircraft: (17), and with the energy (11b), (18) with tau (fixed-wing) or the slack y (rotary-wing)
    energy = kind != "throughput"
    air = s.aircraft.terms(s, v, a, V_l, par, energy, SPEED_UNIT, ACCEL_UNIT)
    con.update(air.speed)
    con["(13)"] = s.channel.source_terms(s, par, q, l, ell, bound_height)  # P_s g_su[n] >= 1/L[n]
    noise = par.add(lambda s, p: s.noise_power / p.I, N, nonneg=True, name="sigma^2/I_f")
    jammer_con, delta = s.jammers.terms(s, par, q, i, noise, ell, bound_height)  # (19)-(23), or (14)
    con.update(jammer_con)
    for extra in s.constraints:  # each extra constraint's restriction around the expansion point
        con[extra.label] = extra.terms(s, par, q, ell)

    # (15), kbit/s: R_f + A L_f (l - 1) + B I_f (i - 1)
    R_f, A_L, B_I = par.add(
        lambda s, p: bounds.rate_tangent_coefficients(p.L, p.I, s.bandwidth / 1e3), N, N, N, name="(15)"
    )
    rate_lb = R_f + cp.multiply(A_L, l - 1) + cp.multiply(B_I, i - 1)
    numerator = cp.sum(rate_lb)
    lam = cp.Parameter(nonneg=True, name="lambda", value=0.0)
    scale = N * s.bandwidth / 1e3  # the solver sees the rate objectives in bit/s/Hz per slot

    denominator, start_sq, floor = None, None, None
    if energy:
        con.update(air.energy)
        if s.mass != 0 and s.v_start is None:
            # the tangent V^l[1] of Delta_K as a variable: lambda may multiply no parameter (DPP)
            start_sq = cp.Variable(name="V^l[1]")
            con["V^l[1]"] = [start_sq == V_l[0]]
        denominator = s.dt * cp.sum(air.power) + _delta_k_upper(s, v * u, start_sq)  # E~_UAV of (24), J
    if kind == "energy":
        floor = cp.Parameter(nonneg=True, name="min_kbit", value=0.0)
        con["floor"] = [s.dt * numerator >= floor]  # dt sum R~^l >= min_kbit: the data delivered, kbit
        problem = cp.Problem(cp.Minimize(denominator / (ENERGY_SCALE * s.T)), _flatten(con))
    elif kind == "ee":
        problem = cp.Problem(cp.Minimize((lam * denominator - numerator) / scale), _flatten(con))  # (25)
    else:
        problem = cp.Problem(cp.Maximize(numerator / scale), _flatten(con))

    variables = dict(q=q, v=v, a=a, tau=None, y=None, l=l, i=i, delta=delta, L=L, I=I)
    if air.slack is not None:  # the aircraft's slack under its own name (tau or y)
        variables[air.slack.name()] = air.slack
    d_f = None if delta is None else par.add(lambda s, p: p.d, (N, s.M), nonneg=True, name="d_f")
    variables["d"] = None if delta is None else cp.multiply(d_f, delta)
    sp = Subproblem(s, None, kind, problem, variables, lam, numerator, denominator, rate_lb, con)
    sp.data, sp.key, sp.floor = par, shape_key(s, kind, bound_height), floor
    return sp


#: Scenario fields that enter the subproblem only through its parameters: two scenarios that differ
#: in these alone share one compiled problem (the jammers part: positions, powers and radii; the
#: radio's powers and gains).
DATA_FIELDS = ("jammers", "P_s", "noise_dbm_per_hz", "beta0_db")


def shape_key(scenario: Scenario, objective, bound_height: bool) -> tuple:
    """What fixes the compiled problem's structure: every scenario field but :data:`DATA_FIELDS`, M, the options.

    N follows from T and dt; the aircraft (its mass included), channel, extra constraints,
    kinematics and boundary velocities, the geometry of the source and the flight, and the
    objective's kind and ``bound_height`` are all in it (a ``LeastEnergy`` floor is a parameter).
    """
    fields = tuple((f.name, getattr(scenario, f.name)) for f in dataclasses.fields(scenario))
    return (tuple(kv for kv in fields if kv[0] not in DATA_FIELDS), scenario.M, _kind(objective), bool(bound_height))


#: Compiled subproblems kept per process, least recently used dropped first (each thread has its own,
#: see :class:`ueejam.dpp.CompiledCache`). Each holds its parameter tensor and cvxpy's compiled data;
#: ``python -m benchmarks compile`` measures the resident memory of the largest (Table I's case 4), which
#: bounds the 16, and the tracking QPs of :mod:`ueejam.initial` (16 more, of the kinematics alone) need less.
COMPILED_CACHE_SIZE = 16
#: The compiled subproblems of :func:`compiled` (kept on disk too, ``ueejam.compiled_store``).
COMPILED = CompiledCache(COMPILED_CACHE_SIZE, namespace="subproblem")


def compiled(scenario: Scenario, point: ExpansionPoint, objective="ee", bound_height: bool = True) -> Subproblem:
    """The subproblem (25) at ``point``, reusing this thread's compiled problem of the same shape.

    The algorithms' builder (:func:`ueejam.algorithms.solve_with`): like :func:`build`, but
    the returned object is shared: the next call of the same shape (:func:`shape_key`) in
    this thread moves it to its own point, so use it before asking for another. Kept in
    :data:`COMPILED`, an LRU of :data:`COMPILED_CACHE_SIZE` problems.
    """
    key = shape_key(scenario, objective, bound_height)
    sp = COMPILED.get(key, lambda: compile_now(template(scenario, objective, bound_height))).update(scenario, point)
    return sp if isinstance(objective, str) else sp.set_objective(objective)


def compile_now(compiled_problem):
    """Have cvxpy compile ``compiled_problem.problem`` for the library's solver now (its parameters need no
    values); returns the argument. A solve then only sets the parameters, and a copy kept on disk
    (``ueejam.compiled_store``) is kept compiled."""
    compiled_problem.problem.get_problem_data(SOLVER)
    return compiled_problem


def clear_compiled() -> None:
    """Forget every compiled problem of :func:`compiled` and of the tracking QPs (all threads)."""
    for cache in COMPILED_CACHES:
        cache.clear()


#: Every cache of compiled problems (:func:`clear_compiled` empties them; the tracking QPs of
#: :mod:`ueejam.initial` add theirs).
COMPILED_CACHES: list[CompiledCache] = [COMPILED]


def _delta_k_upper(s: Scenario, v, start_tangent):
    """Delta_K = J/2 (||v[N]||^2 - ||v[1]||^2), made convex (:ref:`erratum-delta-k`).

    ||v[N]||^2 is convex; -||v[1]||^2 is concave and is replaced by minus its tangent
    V^l[1] at v_f[1] (``start_tangent``, in scaled units), an upper bound that is tight at
    the expansion point. Fixed boundary velocities make the terms constants. Zero when
    the mass is 0.
    """
    if s.mass == 0:
        return 0.0
    end_sq = float(np.dot(s.v_end, s.v_end)) if s.v_end is not None else cp.sum_squares(v[-1])
    if s.v_start is not None:
        start_sq = float(np.dot(s.v_start, s.v_start))
    else:
        start_sq = start_tangent * SPEED_UNIT**2
    return model.kinetic_change(s, start_sq, end_sq)


def _flatten(con: dict) -> list:
    return [c for group in con.values() for c in group]

"""Feasible starting trajectories for SCA (Algorithm 1, step 1: "initialize a feasible solution").

Every function returns a :class:`Trajectory` that satisfies eqs. (1)-(7) of the
scenario exactly (to solver precision), or raises ValueError saying why it cannot.

- :func:`~ueejam.straight_line`: the constant-velocity flight from start to end (Zeng & Zhang
  2017); closed form, feasible when the speed ||end - start|| / T is in [v_min, v_max].
- :func:`~ueejam.over_source`: fly to the source, circle it, fly to the end, at a cruise speed
  near the minimum-power speed; feasible for any T long enough to get there and back.
- :func:`~ueejam.loiter`: fly to a circle round the source, loiter on it (either way round),
  leave for the end; the circle is Zeng & Zhang's (IEEE TWC 2017, Sec. IV) most
  energy-efficient circular flight, :func:`best_circle`, with the jammers.
- :func:`~ueejam.hover`: rush to the point of highest rate, circle it at v_min, rush to the end
  (what Max Throughput converges to).
- :func:`ueejam.hover_source` and :func:`ueejam.hover_best` (a UAV that hovers, rotary-wing with v_min = 0):
  fly to a point, stop, hover, fly on to the end (:func:`hover_path`); and
  :func:`best_straight`, the straight line with a hover at its point nearest the source at the
  best speed: the closed-form references of a flight with no jammers.
- :func:`~ueejam.track`: the nearest feasible trajectory to any reference path (a convex
  quadratic program); the others use it when the closed form does not apply.
- :func:`~ueejam.default_start`: the straight line where it is feasible, else over the source.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from dataclasses import dataclass

import cvxpy as cp
import numpy as np
from scipy.optimize import brentq, minimize, minimize_scalar

from . import model
from .dpp import CompiledCache
from .scenario import Scenario
from .subproblem import (
    COMPILED_CACHE_SIZE,
    COMPILED_CACHES,
    LENGTH_UNIT,
    SPEED_UNIT,
    SolverError,
    compile_now,
    kinematics,
    solve_problem,
    trajectory_values,
    trajectory_variables,
)

#: Largest relative violation of eqs. (1)-(7) accepted for a starting trajectory.
FEASIBILITY_TOL = 1e-6


@dataclass(frozen=True, eq=False)
class Trajectory:
    """Positions, velocities and accelerations of the N slots, each (N, 2), SI units."""

    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    label: str = ""


def check_feasible(scenario: Scenario, traj: Trajectory, what: str) -> Trajectory:
    """Return ``traj`` if it satisfies eqs. (1)-(7) to ``FEASIBILITY_TOL``, else raise ValueError."""
    if traj.q.shape != (scenario.N, 2):
        raise ValueError(f"{what}: trajectory has {traj.q.shape[0]} slots, the scenario has N = {scenario.N}")
    res = model.residuals(scenario, traj.q, traj.v, traj.a)
    worst = max(res, key=res.get)
    if res[worst] > FEASIBILITY_TOL:
        raise ValueError(f"{what} is not feasible: constraint {worst} is violated by {res[worst]:.2e} (relative)")
    return traj


#: How many times :func:`respect_constraints` widens a repair (doubling each constraint's margin) before it gives up.
REPAIR_ATTEMPTS = 4


def respect_constraints(scenario: Scenario, traj: Trajectory) -> Trajectory:
    """``traj`` made to satisfy the scenario's extra constraints (:mod:`ueejam.constraints`) as a start.

    Each constraint that ``traj`` comes too near (or violates) gives reference positions out
    of it (its ``repair``); :func:`ueejam.track` makes them a feasible trajectory, the margin doubled
    until the tracked one satisfies every constraint. Unchanged without extra constraints.

    Raises
    ------
    ValueError
        If no repair within :data:`REPAIR_ATTEMPTS` satisfies them (naming the start).
    """
    if not scenario.constraints:
        return traj
    free = scenario.replace(constraints=())  # track keeps (1)-(7); the constraints are checked here
    q = traj.q
    for attempt in range(REPAIR_ATTEMPTS):
        scale, ref = 2.0**attempt, q
        for c in scenario.constraints:  # each constraint moves the positions it needs moved, in turn
            moved = c.repair(scenario, ref, scale)
            ref = ref if moved is None else moved
        if ref is traj.q:  # every constraint already keeps its margin: the start as it is
            return traj
        fixed = track(free, ref, label=traj.label)
        if max(c.residual(scenario, fixed.q) for c in scenario.constraints) <= FEASIBILITY_TOL:
            return fixed
        q = fixed.q
    raise ValueError(f"the start {traj.label or 'trajectory'} cannot be moved out of the scenario's extra constraints")


def straight_line(scenario: Scenario) -> Trajectory:
    """Fly from start to end at the constant velocity (end - start) / T.

    With fixed boundary velocities the constant velocity does not fit, and the nearest
    feasible trajectory to the line is found with :func:`~ueejam.track`.

    Raises
    ------
    ValueError
        If that speed is below v_min (T is too long for a straight flight; use
        :func:`~ueejam.over_source`).
    SolverError
        If no trajectory near the line meets fixed boundary velocities.
    """
    s = scenario
    start, end = np.array(s.start), np.array(s.end)
    u = (end - start) / s.T
    speed = float(np.linalg.norm(u))
    if speed < s.v_min:
        raise ValueError(
            f"the straight line is infeasible: its speed ||end - start|| / T = {speed:.3g} m/s is below "
            f"v_min = {s.v_min:g} m/s (T = {s.T:g} s is too long for a straight flight); use over_source()"
        )
    n = np.arange(1, s.N + 1)[:, None]
    q = start + n * s.dt * u  # q[n] = q_start + n dt u satisfies (1), (3) and (4) with a = 0
    v = np.tile(u, (s.N, 1))
    a = np.zeros((s.N, 2))
    if s.v_start is not None or s.v_end is not None:
        return track(s, q, v, label="straight line")
    return check_feasible(s, Trajectory(q, v, a, "straight line"), "the straight line")


def track(scenario: Scenario, q_ref: np.ndarray, v_ref: np.ndarray | None = None, label: str = "tracked") -> Trajectory:
    """The feasible trajectory nearest to a reference path, by convex quadratic programs.

    Minimises sum_n ||q[n] - q_ref[n]||^2 subject to eqs. (1)-(6) and fixed boundary
    velocities, with the non-convex speed floor (7) replaced by its inner approximation
    u[n]^T v[n] >= v_min, where u[n] is the direction of ``v_ref[n]``. Any solution
    therefore satisfies (7). Without ``v_ref``, the directions come from a first QP
    without the speed floor, whose velocities already respect the acceleration limit.

    Raises
    ------
    SolverError
        If no trajectory meets the constraints (e.g. the reference turns too sharply).
    """
    s = scenario
    q_ref = np.asarray(q_ref, dtype=float)
    if q_ref.shape != (s.N, 2):
        raise ValueError(f"q_ref must have shape (N, 2) = ({s.N}, 2), got {q_ref.shape}")
    what = f"the tracking problem for the {label} start (N={s.N})"
    if s.v_min == 0:  # a UAV that hovers: no speed floor (7), one QP
        qp = _tracking_qp(s, floor=False)
        qp.q_ref.value = q_ref / LENGTH_UNIT
        solve_problem(qp.problem, what)
        return check_feasible(s, Trajectory(*trajectory_values(qp.q, qp.v, qp.a), label=label), f"the {label} start")
    if v_ref is None:
        qp = _tracking_qp(s, floor=False)
        qp.q_ref.value = q_ref / LENGTH_UNIT
        solve_problem(qp.problem, what + " without the speed floor")
        v_ref = qp.v.value
    v_ref = np.array(v_ref, dtype=float)
    if s.v_start is not None:  # a fixed first or last velocity gives the direction of its slot
        v_ref[0] = s.v_start
    if s.v_end is not None:
        v_ref[-1] = s.v_end
    norms = np.linalg.norm(v_ref, axis=1, keepdims=True)
    if np.any(norms <= 0):
        raise ValueError("v_ref must be nonzero in every slot to give a direction of flight")
    qp = _tracking_qp(s, floor=True)
    qp.q_ref.value, qp.direction.value = q_ref / LENGTH_UNIT, v_ref / norms
    solve_problem(qp.problem, what)
    return check_feasible(s, Trajectory(*trajectory_values(qp.q, qp.v, qp.a), label=label), f"the {label} start")


@dataclass(frozen=True, eq=False)
class _TrackingQP:
    """The tracking QP of :func:`ueejam.track` with its reference path (and directions) as cvxpy Parameters."""

    problem: cp.Problem
    q: cp.Variable
    v: cp.Variable
    a: cp.Variable
    q_ref: cp.Parameter
    direction: cp.Parameter | None


def _tracking_key(s: Scenario, floor: bool) -> tuple:
    """What fixes the tracking QP: the kinematics' fields (eqs. (1)-(6)), v_min for the floor, and the floor."""
    fields = ("T", "dt", "kinematics", "start", "end", "a_max", "v_max", "v_start", "v_end")
    return (*(getattr(s, f) for f in fields), s.v_min if floor else None, floor)


def _tracking_qp(s: Scenario, floor: bool) -> _TrackingQP:
    """This thread's compiled tracking QP of ``s``'s kinematics (:data:`TRACKING`), its parameters to be set."""
    return TRACKING.get(_tracking_key(s, floor), lambda: compile_now(_make_tracking_qp(s, floor)))


def _make_tracking_qp(s: Scenario, floor: bool) -> _TrackingQP:
    """min sum_n ||q[n] - q_ref[n]||^2 / N s.t. (1)-(6) [and u[n]^T v[n] >= v_min], q_ref and u Parameters."""
    q, v, a = trajectory_variables(s.N)
    con = [c for group in kinematics(s, q, v, a).values() for c in group]
    q_ref = cp.Parameter((s.N, 2), name="q_ref")
    direction = None
    if floor:
        direction = cp.Parameter((s.N, 2), name="u")
        con.append(cp.sum(cp.multiply(direction, v), axis=1) >= s.v_min / SPEED_UNIT)  # inner approximation of (7)
    problem = cp.Problem(cp.Minimize(cp.sum_squares(q - q_ref) / s.N), con)
    return _TrackingQP(problem, q, v, a, q_ref, direction)


#: The compiled tracking QPs, one per kinematics (and floor), least recently used dropped first.
TRACKING = CompiledCache(COMPILED_CACHE_SIZE, namespace="tracking")
COMPILED_CACHES.append(TRACKING)


def _tangent_angle(c: np.ndarray, r: float, p: np.ndarray, leaving: bool, turn: float = 1.0) -> float:
    """Angle on the circle (c, r) where the tangent line through p touches it.

    ``leaving=False``: the path arrives from p onto the circle; ``True``: it leaves the
    circle towards p. ``turn`` is +1 for a counter-clockwise circle, -1 for clockwise.
    Requires ||p - c|| > r.
    """
    d = p - c
    dist = float(np.linalg.norm(d))
    phi, alpha = math.atan2(d[1], d[0]), math.acos(r / dist)
    for theta in (phi + alpha, phi - alpha):
        t = c + r * np.array([math.cos(theta), math.sin(theta)])
        tangent = turn * np.array([-math.sin(theta), math.cos(theta)])  # direction of flight
        along = (t - p) if not leaving else (p - t)
        if np.dot(along, tangent) > 0:
            return theta
    raise AssertionError("no tangent found")  # pragma: no cover (one of the two always matches)


def over_source(scenario: Scenario, cruise_speed: float = 30.0, turn_margin: float = 0.8) -> Trajectory:
    """Fly to the source, circle it counter-clockwise, and fly to the end point.

    The path runs along the tangent from the start to a circle around the source, round
    the circle (whole extra laps as time allows) and along the tangent to the end,
    flown at one constant speed near ``cruise_speed`` (30 m/s is the speed of minimum
    propulsion power for the paper's c1, c2). The circle's radius keeps the centripetal
    acceleration at ``turn_margin * a_max``. The path is then made exactly feasible
    with :func:`~ueejam.track`.

    Raises
    ------
    ValueError
        If T is too short to go round the source within v_max, or the start or end
        point lies inside the circle.
    """
    s = scenario
    if s.v_min <= 0:
        raise ValueError("the over-source start needs v_min > 0 (a UAV that hovers uses the 'hover-source' start)")
    c, start, end = np.array(s.source), np.array(s.start), np.array(s.end)
    hi = 0.9 * s.v_max
    r_max = min(np.linalg.norm(start - c), np.linalg.norm(end - c)) / 1.05

    def path(r: float, laps: int):
        th_in, th_out = _tangent_angle(c, r, start, False), _tangent_angle(c, r, end, True)
        p_in, p_out = (c + r * np.array([math.cos(t), math.sin(t)]) for t in (th_in, th_out))
        arc = (th_out - th_in) % (2 * math.pi) + 2 * math.pi * laps
        legs = np.array([np.linalg.norm(p_in - start), r * arc, np.linalg.norm(end - p_out)])
        return th_in, p_in, p_out, legs

    def radius(U: float) -> float:  # the turn radius at speed U
        return U**2 / (turn_margin * s.a_max)

    def excess(U: float, laps: int) -> float:  # path length minus the distance flown in T
        return path(radius(U), laps)[3].sum() - U * s.T

    # The speeds U (and turn radii r(U)) at which a path with a whole number of extra laps
    # takes exactly T: sign changes of excess() on a grid, refined by root finding.
    grid = np.linspace(1.1 * s.v_min, min(hi, math.sqrt(turn_margin * s.a_max * r_max)), 200)
    base = np.array([excess(U_, 0) for U_ in grid])  # each extra lap adds 2 pi r(U) to the path
    roots = []
    for laps in range(1000):
        h = base + 2 * math.pi * radius(grid) * laps
        if np.all(h > 0):
            break
        roots += [
            (brentq(excess, grid[j], grid[j + 1], args=(laps,)), laps)
            for j in np.flatnonzero(np.sign(h[:-1]) != np.sign(h[1:]))
        ]
    if not roots:
        raise ValueError(
            f"T = {s.T:g} s does not fit a flight over the source within 0.9 v_max = {hi:g} m/s "
            f"and turns of radius v^2 / ({turn_margin:g} a_max) that leave the start and end outside"
        )
    U, laps = min(roots, key=lambda root: abs(root[0] - cruise_speed))
    r = radius(U)
    th_in, p_in, p_out, legs = path(r, laps)
    sigma = U * s.dt * np.arange(1, s.N + 1)  # arc length flown at the end of each slot
    q_ref = np.empty((s.N, 2))
    v_ref = np.empty((s.N, 2))
    for n, x in enumerate(sigma):
        if x <= legs[0]:
            u = (p_in - start) / legs[0]
            q_ref[n], v_ref[n] = start + x * u, U * u
        elif x <= legs[0] + legs[1]:
            theta = th_in + (x - legs[0]) / r
            q_ref[n] = c + r * np.array([math.cos(theta), math.sin(theta)])
            v_ref[n] = U * np.array([-math.sin(theta), math.cos(theta)])
        else:
            u = (end - p_out) / legs[2]
            q_ref[n], v_ref[n] = p_out + min(x - legs[0] - legs[1], legs[2]) * u, U * u
    return track(s, q_ref, v_ref, label="over the source")


# ----------------------------------------------------------------- circular flight and loitering

#: Directions of flight round a circle: +1 counter-clockwise, -1 clockwise.
TURNS = {"ccw": 1.0, "cw": -1.0}


@dataclass(frozen=True)
class Circle:
    """Level flight at constant speed on a circle at height H.

    Attributes
    ----------
    center : (float, float)
        Ground point below the circle's centre (m).
    radius, speed : float
        r (m) and V (m/s).
    rate_bps : float
        The rate (8) averaged over the circle, the scenario's jammers included (bit/s).
    power_w : float
        The propulsion power of the flight, :func:`circle_power` (W).
    """

    center: tuple[float, float]
    radius: float
    speed: float
    rate_bps: float
    power_w: float

    @property
    def ee_bit_per_j(self) -> float:
        """Physical energy efficiency of the circular flight: mean rate over power (bit/J, not kbit/J).

        Bits delivered per joule over whole turns, dt sum R / E with Delta_K = 0, so it does
        not depend on the slot length: ``Metrics.energy_efficiency`` times 1e3.
        """
        return self.rate_bps / self.power_w


def circle_power(scenario: Scenario, radius, speed):
    """Propulsion power of level flight at speed V on a circle of radius r (W).

    The aircraft's own (``turn_power``): for the fixed-wing UAV eq. (9) with the centripetal
    acceleration ||a|| = V^2 / r, as in Zeng & Zhang (IEEE TWC 2017, Sec. IV),
    P(r, V) = c1 V^3 + c2 / V (1 + V^4 / (g^2 r^2)). Arrays broadcast.
    """
    return scenario.aircraft.turn_power(speed, radius)


def circle_speed(scenario: Scenario, radius):
    """The speed of least :func:`circle_power` on radius r, with v_min <= V <= v_max and V^2 / r <= a_max.

    The aircraft's own (``turn_speed``); requires r >= v_min^2 / a_max.
    """
    return scenario.aircraft.turn_speed(radius)


def circle_rate(scenario: Scenario, center, radius, n_angles: int = 360):
    """The rate (8) averaged over circles of radius r round ``center`` (bit/s), jammers included."""
    r = np.atleast_1d(np.asarray(radius, dtype=float))
    theta = np.linspace(0, 2 * np.pi, n_angles, endpoint=False)
    ring = np.column_stack([np.cos(theta), np.sin(theta)])
    points = np.asarray(center, dtype=float) + r[:, None, None] * ring[None]  # (radii, angles, 2)
    mean = model.rate(scenario, points.reshape(-1, 2)).reshape(r.size, n_angles).mean(axis=1)
    return mean if np.ndim(radius) else float(mean[0])


def min_turn_radius(scenario: Scenario) -> float:
    """The tightest circle that can be flown: v_min^2 / a_max (m)."""
    return scenario.v_min**2 / scenario.a_max


def best_circle(scenario: Scenario, center=None, r_max: float | None = None, n_grid: int = 200) -> Circle:
    """The circle round ``center`` (default: the source) of the highest energy efficiency.

    Maximises mean rate over propulsion power, :func:`circle_rate` / :func:`circle_power`,
    over the radius r in [v_min^2 / a_max, r_max] and the speed V: for each r the best
    speed is :func:`circle_speed` (closed form), and r is found numerically, on a
    geometric grid of ``n_grid`` radii refined by a bounded scalar search.

    Raises
    ------
    ValueError
        If r_max is below the tightest turn v_min^2 / a_max.
    """
    s = scenario
    center = np.array(s.source if center is None else center, dtype=float)
    r_lo = min_turn_radius(s)
    r_hi = 2 * model.length_scale(s) if r_max is None else float(r_max)
    if not r_hi >= r_lo:
        raise ValueError(f"r_max = {r_hi:.3g} m is below the tightest turn v_min^2 / a_max = {r_lo:.3g} m")

    def ee(r):
        return circle_rate(s, center, r) / circle_power(s, r, circle_speed(s, r))

    grid = np.geomspace(r_lo, r_hi, n_grid) if r_hi > r_lo else np.array([r_lo])
    j = int(np.argmax(ee(grid)))
    lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, grid.size - 1)]
    r = grid[j]
    if hi > lo:
        refined = minimize_scalar(lambda x: -ee(x), bounds=(lo, hi), method="bounded", options={"xatol": 1e-6 * hi})
        r = float(refined.x) if -refined.fun >= ee(r) else r
    V = float(circle_speed(s, r))
    return Circle(
        (float(center[0]), float(center[1])), float(r), V, circle_rate(s, center, r), float(circle_power(s, r, V))
    )


@functools.lru_cache(maxsize=64)
def source_circle(scenario: Scenario) -> Circle:
    """:func:`best_circle` round the source with the start and end points outside it (5 % margin)."""
    s = scenario
    reach = min(math.dist(s.start, s.source), math.dist(s.end, s.source))
    return best_circle(s, r_max=reach / 1.05)


@dataclass(frozen=True)
class _Leg:
    """Speed profile of a straight leg into a circle: cruise at u0, then ramp at a constant rate to W.

    The ramp, at the tangential acceleration a_t, covers the last d metres of the leg;
    when the leg is shorter than the whole ramp from U to W, it starts part-way (u0
    between U and W). A leg out of the circle is the same profile flown backwards.
    """

    length: float
    u0: float
    W: float
    t_cruise: float
    t_ramp: float

    @classmethod
    def of(cls, D: float, W: float, U: float, a_t: float) -> _Leg:
        d = min(D, abs(U * U - W * W) / (2 * a_t))
        u0 = math.sqrt(W * W + math.copysign(2 * a_t * d, U - W))
        return cls(D, u0, W, (D - d) / u0, abs(u0 - W) / a_t)

    @property
    def time(self) -> float:
        return self.t_cruise + self.t_ramp

    def at(self, tau: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Distance flown along the leg and speed, at times tau from its start."""
        acc = (self.W - self.u0) / self.t_ramp if self.t_ramp > 0 else 0.0
        x = np.clip(tau - self.t_cruise, 0.0, self.t_ramp)
        return self.u0 * np.minimum(tau, self.t_cruise) + self.u0 * x + acc * x**2 / 2, self.u0 + acc * x


def _loiter_reference(
    s: Scenario, c: np.ndarray, r: float, turn: float, th_in: float, arc: float, legs: tuple[_Leg, _Leg]
) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Positions, velocities and accelerations at the slot ends of a loiter path (start, arc, end).

    In closed form: the first leg's profile from the start, the arc at the constant speed
    W, and the second leg's profile flown backwards from the end; the slot ends n T / N
    are mapped onto the path's own duration (equal to T up to root finding).
    """
    start, end = np.array(s.start), np.array(s.end)
    leg1, leg2 = legs
    W = leg1.W
    p_in = c + r * np.array([math.cos(th_in), math.sin(th_in)])
    th_out = th_in + turn * arc
    p_out = c + r * np.array([math.cos(th_out), math.sin(th_out)])
    u1 = (p_in - start) / max(leg1.length, 1e-12)
    u2 = (end - p_out) / max(leg2.length, 1e-12)
    t1, t2 = leg1.time, leg1.time + r * arc / W
    duration = t2 + leg2.time
    t = np.arange(1, s.N + 1) * duration / s.N
    x1, sp1 = leg1.at(t)
    back, sp2 = leg2.at(duration - t)  # the second leg flown backwards from the end
    theta = th_in + turn * W * np.clip(t - t1, 0.0, t2 - t1) / r
    ring = np.column_stack([np.cos(theta), np.sin(theta)])
    on_leg1, on_leg2 = (t <= t1)[:, None], (t >= t2)[:, None]
    q = np.where(on_leg1, start + x1[:, None] * u1, np.where(on_leg2, end - back[:, None] * u2, c + r * ring))
    v = np.where(
        on_leg1, sp1[:, None] * u1, np.where(on_leg2, sp2[:, None] * u2, turn * W * ring[:, ::-1] * [-1.0, 1.0])
    )
    return q, v, np.gradient(v, s.dt, axis=0)


def loiter(
    scenario: Scenario,
    turn: str = "ccw",
    circle: Circle | None = None,
    objective: str = "ee",
    ramp_accel: float | None = None,
) -> Trajectory:
    """Fly to a circle, loiter on it, and leave it for the end point.

    The path runs along the tangent from the start to the circle, round it in the
    direction ``turn`` ("ccw" or "cw") with whole extra laps as time allows, and along
    the tangent to the end point; start = end is allowed. It loiters at the circle's
    speed and flies the legs at one speed U, ramping between the two with the
    tangential acceleration ``ramp_accel`` (default a_max / 2). Over the numbers of
    laps, U is set so that the flight takes exactly T (or, where no U in
    [1.1 v_min, 0.9 v_max] does, the loiter speed gives way, the legs flown at the
    speed of most metres per joule, (c2 / c1)^(1/4)); the reference with the best
    ``objective`` ("ee" or "throughput", from :func:`ueejam.evaluate`) is kept and made
    exactly feasible with :func:`~ueejam.track`.

    ``circle`` defaults to :func:`~ueejam.initial.source_circle`, the best circle round the source with
    the start and end outside it: Zeng & Zhang's energy-efficient circular flight (IEEE
    TWC 2017, Sec. IV).

    Raises
    ------
    ValueError
        If ``turn`` or ``objective`` is unknown, the start or end point lies inside the
        circle, or T leaves no time to loiter (too short to reach the circle and the end
        within 0.9 v_max).
    SolverError
        If the tracking problem has no solution.
    """
    s = scenario
    if s.v_min <= 0:
        raise ValueError("the loiter start needs v_min > 0 (a UAV that hovers uses the 'hover-source' start)")
    if turn not in TURNS:
        raise ValueError(f"turn must be one of {', '.join(map(repr, TURNS))}, got {turn!r}")
    if objective not in ("ee", "throughput"):
        raise ValueError(f"objective must be 'ee' or 'throughput', got {objective!r}")
    start, end = np.array(s.start), np.array(s.end)
    circle = source_circle(s) if circle is None else circle
    c, r, V, sign = np.array(circle.center), circle.radius, circle.speed, TURNS[turn]
    if min(np.linalg.norm(start - c), np.linalg.norm(end - c)) <= r:
        raise ValueError(
            f"the start and end points must lie outside the loiter circle (radius {r:.3g} m "
            f"round ({c[0]:.1f}, {c[1]:.1f}))"
        )
    a_t = s.a_max / 2 if ramp_accel is None else ramp_accel
    u_lo, u_hi = 1.1 * s.v_min, 0.9 * s.v_max
    w_hi = min(u_hi, math.sqrt(s.a_max * r))  # fastest loiter speed within the turn limit
    u_pref = min(max(s.aircraft.max_range_speed(), u_lo), u_hi) if objective == "ee" else u_hi
    th_in, th_out = _tangent_angle(c, r, start, False, sign), _tangent_angle(c, r, end, True, sign)
    p_in = c + r * np.array([math.cos(th_in), math.sin(th_in)])
    p_out = c + r * np.array([math.cos(th_out), math.sin(th_out)])
    D1, D2 = float(np.linalg.norm(p_in - start)), float(np.linalg.norm(end - p_out))
    arc0 = (sign * (th_out - th_in)) % (2 * math.pi)

    def duration(arc: float, W: float, U: float) -> float:
        return _Leg.of(D1, W, U, a_t).time + _Leg.of(D2, W, U, a_t).time + r * arc / W

    shortest = duration(arc0, w_hi, u_hi)
    if shortest > s.T:
        raise ValueError(
            f"T = {s.T:g} s leaves no time to loiter: reaching the circle of radius {r:.3g} m round "
            f"({c[0]:.1f}, {c[1]:.1f}) and the end point takes at least {shortest:.4g} s within "
            f"0.9 v_max = {u_hi:g} m/s"
        )
    best, best_score = None, -math.inf
    laps = 0
    while r * (arc0 + 2 * math.pi * laps) / w_hi <= s.T:
        arc = arc0 + 2 * math.pi * laps
        speeds = []
        if duration(arc, V, u_lo) >= s.T >= duration(arc, V, u_hi):  # the legs fill the time
            speeds.append((V, brentq(lambda U, arc: duration(arc, V, U) - s.T, u_lo, u_hi, args=(arc,))))
        if duration(arc, u_lo, u_pref) >= s.T >= duration(arc, w_hi, u_pref):  # the loiter speed does
            speeds.append((brentq(lambda W, arc: duration(arc, W, u_pref) - s.T, u_lo, w_hi, args=(arc,)), u_pref))
        for W, U in speeds:
            legs = (_Leg.of(D1, W, U, a_t), _Leg.of(D2, W, U, a_t))
            q, v, a = _loiter_reference(s, c, r, sign, th_in, arc, legs)
            m = model.evaluate(s, q, v, a)
            score = m.table1_energy_efficiency if objective == "ee" else m.table1_throughput_kbit
            if score > best_score:
                best, best_score = (q, v), score
        laps += 1
    if best is None:
        raise ValueError(
            f"T = {s.T:g} s fits no loiter on the circle of radius {r:.3g} m: no leg speed in "
            f"[{u_lo:g}, {u_hi:g}] m/s and no loiter speed up to {w_hi:.3g} m/s takes exactly T"
        )
    return track(s, *best, label=f"loiter {turn}")


def best_rate_point(scenario: Scenario) -> np.ndarray:
    """The ground point below which the rate (8) is highest, jammers included (m).

    Without jammers that is the source; jammers push it away from them. Found by a
    Nelder-Mead search from the source.
    """
    s = scenario
    scale = model.length_scale(s)
    found = minimize(
        lambda x: -model.rate(s, x * scale)[0],
        np.array(s.source) / scale,
        method="Nelder-Mead",
        options={"xatol": 1e-6, "fatol": 1e-9 * model.rate(s, np.array(s.source))[0]},
    )
    return found.x * scale


#: Relative loss of rate against the best point that the hover circle of :func:`~ueejam.initial.hover_circle` may cost
#: (the default outer threshold mu of SCA: a smaller circle gains SCA less than one step's worth).
HOVER_RATE_LOSS = 1e-3


@functools.lru_cache(maxsize=64)
def hover_circle(scenario: Scenario) -> Circle:
    """The widest circle over :func:`~ueejam.initial.best_rate_point` whose mean rate is within
    ``HOVER_RATE_LOSS`` of the point's.

    Flown at its speed of least power (:func:`circle_speed`) turning at no more than
    0.8 a_max, and wide enough to turn by at most one radian a slot. For the little
    rate it gives up, it needs far less power than the tightest turn at v_min, and SCA
    from it reaches the same sum throughput as from tighter circles.
    """
    s = scenario
    center = best_rate_point(s)
    peak = model.rate(s, center)[0]
    excess = lambda r: circle_rate(s, center, r) - (1 - HOVER_RATE_LOSS) * peak  # noqa: E731
    r_hi = s.H
    while excess(r_hi) > 0:
        r_hi *= 2
    r = max(brentq(excess, 1e-6 * s.H, r_hi, xtol=1e-9 * s.H), 0.8 * s.a_max * s.dt**2)
    V = float(np.clip(circle_speed(s, r), 1.1 * s.v_min, math.sqrt(0.8 * s.a_max * r)))
    return Circle(
        (float(center[0]), float(center[1])), float(r), V, circle_rate(s, center, r), float(circle_power(s, r, V))
    )


def hover(scenario: Scenario, turn: str = "ccw") -> Trajectory:
    """Rush to the point of highest rate, circle it, rush to the end: a start for Max Throughput.

    Max Throughput's solutions fly at v_max, brake at a_max and hover over
    :func:`~ueejam.initial.best_rate_point`. This start is :func:`~ueejam.loiter` on
    :func:`~ueejam.initial.hover_circle`, with legs flown as fast as the time allows
    (0.9 v_max) and ramps at 0.9 a_max, the reference of the highest sum throughput.

    Raises
    ------
    ValueError
        As :func:`~ueejam.loiter`.
    """
    if scenario.v_min <= 0:
        raise ValueError("the hover-ccw and hover-cw starts circle at v_min > 0 (a UAV that hovers uses 'hover-best')")
    traj = loiter(scenario, turn, hover_circle(scenario), objective="throughput", ramp_accel=0.9 * scenario.a_max)
    return dataclasses.replace(traj, label=f"hover {turn}")


def default_start(scenario: Scenario) -> Trajectory:
    """The straight line where it is feasible (speed >= v_min), else :func:`~ueejam.over_source`."""
    try:
        return straight_line(scenario)
    except (ValueError, SolverError) as straight_error:
        try:
            return over_source(scenario)
        except (ValueError, SolverError) as source_error:
            raise ValueError(f"no default start: {straight_error}; and {source_error}") from None


# ----------------------------------------------------------------- hovering (rotary-wing)


def _stop_distance(t: np.ndarray, D: float, U: float, brake: float) -> np.ndarray:
    """Distance flown by time t along a leg of length D: cruise at U, then brake at ``brake`` to stop at D.

    A leg shorter than the braking distance U^2 / (2 brake) is flown braking from sqrt(2 brake D).
    """
    U = min(U, math.sqrt(2 * brake * D))
    t_cruise = (D - U * U / (2 * brake)) / U if U > 0 else 0.0
    x = np.clip(t - t_cruise, 0.0, U / brake if brake > 0 else 0.0)
    return np.minimum(U * np.minimum(t, t_cruise) + U * x - brake * x**2 / 2, D)


def _leg_time(D: float, U: float, brake: float) -> float:
    """Duration of :func:`_stop_distance`'s leg (s)."""
    U = min(U, math.sqrt(2 * brake * D))
    return 0.0 if U <= 0 else (D - U * U / (2 * brake)) / U + U / brake


def hover_path(scenario: Scenario, point, speed: float, label: str = "hover", brake: float | None = None) -> Trajectory:
    """Fly straight to ``point`` at ``speed``, stop, hover there, and fly straight on to the end.

    The first leg cruises at ``speed`` and brakes at ``brake`` (default 0.9 a_max) to a stop
    over ``point``; the UAV hovers (v = 0) until the second leg, the first flown backwards
    from the end, takes it there at time T. Made exactly feasible with :func:`~ueejam.track`.

    Raises
    ------
    ValueError
        If the aircraft cannot hover (v_min > 0, or a fixed-wing UAV), or the two legs at
        ``speed`` take longer than T.
    """
    s = scenario
    if not s.aircraft.hovers or s.v_min > 0:
        raise ValueError(
            f"the {label} start hovers: it needs aircraft='rotary-wing' with v_min = 0, "
            f"got aircraft={s.aircraft.name!r}, v_min={s.v_min:g}"
        )
    if not 0 < speed <= s.v_max:
        raise ValueError(f"speed must be in (0, v_max] = (0, {s.v_max:g}] m/s, got {speed:g}")
    brake = 0.9 * s.a_max if brake is None else brake
    p, start, end = np.asarray(point, dtype=float), np.array(s.start), np.array(s.end)
    D1, D2 = float(np.linalg.norm(p - start)), float(np.linalg.norm(end - p))
    t1, t2 = _leg_time(D1, speed, brake), _leg_time(D2, speed, brake)
    if t1 + t2 > s.T:
        raise ValueError(
            f"T = {s.T:g} s is too short for the {label} start: its legs take {t1 + t2:.4g} s at {speed:.4g} m/s"
        )
    t = np.arange(1, s.N + 1) * s.dt
    u1 = (p - start) / D1 if D1 > 0 else np.zeros(2)
    u2 = (end - p) / D2 if D2 > 0 else np.zeros(2)
    x1 = _stop_distance(t, D1, speed, brake)
    x2 = _stop_distance(s.T - t, D2, speed, brake)  # distance still to fly, the second leg backwards
    q_ref = np.where((t <= t1)[:, None], start + x1[:, None] * u1, end - x2[:, None] * u2)
    return track(s, q_ref, label=label)


def hover_source(scenario: Scenario) -> Trajectory:
    """Fly to above the source at the max-range speed, hover, fly to the end (a UAV that hovers).

    The max-range speed (least energy per metre, :meth:`ueejam.RotaryWing.max_range_speed`)
    flies the legs with the least energy; with no jammers the source is the point of highest
    rate, so this is the "hover over the source" reference of a flight with no jammers. Where
    the legs at that speed do not fit in T, they are flown faster (the slowest speed that fits).
    """
    s = scenario
    U = s.aircraft.max_range_speed() if s.aircraft.hovers else 1.0
    return hover_path(s, s.source, _fitting_speed(s, s.source, U), label="hover over the source")


def hover_best(scenario: Scenario) -> Trajectory:
    """Rush (0.9 v_max) to above :func:`~ueejam.initial.best_rate_point`, hover, rush to the end.

    Max Throughput's hover start.
    """
    s = scenario
    p = best_rate_point(s)
    return hover_path(s, p, _fitting_speed(s, p, 0.9 * s.v_max), label="hover at the best point")


def _fitting_speed(s: Scenario, point, U: float) -> float:
    """``U``, or the least speed up to v_max whose two legs via ``point`` fit in T."""
    brake = 0.9 * s.a_max
    D1, D2 = math.dist(s.start, point), math.dist(point, s.end)
    legs = lambda V: _leg_time(D1, V, brake) + _leg_time(D2, V, brake) - s.T  # noqa: E731
    if legs(U) <= 0 or legs(s.v_max) > 0:
        return U  # fits, or nothing does (hover_path says so)
    return brentq(legs, U, s.v_max, xtol=1e-9)


def _straight_hover_ee(s: Scenario, speed: float, point: np.ndarray) -> float:
    """Physical EE (kbit/J, Delta_K left out) of the reference :func:`hover_path` via ``point`` at ``speed``.

    Before tracking: dt sum R / (dt sum P), in which dt cancels.
    """
    brake = 0.9 * s.a_max
    start, end = np.array(s.start), np.array(s.end)
    D1, D2 = float(np.linalg.norm(point - start)), float(np.linalg.norm(end - point))
    t = np.arange(1, s.N + 1) * s.dt
    t1 = _leg_time(D1, speed, brake)
    u1 = (point - start) / D1 if D1 > 0 else np.zeros(2)
    u2 = (end - point) / D2 if D2 > 0 else np.zeros(2)
    x1, x2 = _stop_distance(t, D1, speed, brake), _stop_distance(s.T - t, D2, speed, brake)
    q = np.where((t <= t1)[:, None], start + x1[:, None] * u1, end - x2[:, None] * u2)
    v = np.gradient(np.vstack([start, q]), s.dt, axis=0)[1:]
    rate = model.rate(s, q)
    return float(np.sum(rate)) / 1e3 / float(np.sum(s.aircraft.power(v, np.zeros_like(v))))


def best_straight(scenario: Scenario) -> Trajectory:
    """The best straight flight from start to end: at a constant speed V, with a hover where it is spare.

    Along the segment start -> end at speed V in [D / T, v_max] (D = ||end - start||), stopping
    for the spare time T - D / V (less the braking) at the segment's point nearest the source
    (a UAV that hovers); V maximises the EE of this reference (a grid refined by a bounded
    search), and the result is made feasible with :func:`~ueejam.track`. The constant-velocity
    :func:`~ueejam.straight_line` (V = D / T) is a candidate too; the better of the two by
    :func:`ueejam.evaluate` is returned.
    """
    s = scenario
    start, end, src = np.array(s.start), np.array(s.end), np.array(s.source)
    D = float(np.linalg.norm(end - start))
    w = float(np.clip((src - start) @ (end - start) / D**2, 0.0, 1.0)) if D > 0 else 0.0
    foot = start + w * (end - start)
    candidates = []
    try:
        candidates.append(straight_line(s))
    except (ValueError, SolverError):
        pass
    brake = 0.9 * s.a_max
    fits = lambda V: _leg_time(w * D, V, brake) + _leg_time((1 - w) * D, V, brake) <= s.T  # noqa: E731
    grid = [V for V in np.linspace(max(D / s.T, 1e-3), s.v_max, 60) if fits(V)]
    if grid and s.aircraft.hovers and s.v_min == 0:
        score = [_straight_hover_ee(s, V, foot) for V in grid]
        j = int(np.argmax(score))
        lo, hi = grid[max(j - 1, 0)], grid[min(j + 1, len(grid) - 1)]
        V = grid[j]
        if hi > lo:
            found = minimize_scalar(lambda x: -_straight_hover_ee(s, x, foot), bounds=(lo, hi), method="bounded")
            V = float(found.x) if fits(found.x) and -found.fun >= score[j] else V
        candidates.append(hover_path(s, foot, V, label=f"straight at {V:.3g} m/s"))
    if not candidates:
        raise ValueError("no straight flight from start to end exists for this scenario")
    ee = [model.evaluate(s, c.q, c.v, c.a).energy_efficiency for c in candidates]
    return candidates[int(np.argmax(ee))]


def no_jammer_references(scenario: Scenario) -> dict[str, Trajectory]:
    """The closed-form references of a hovering UAV with no jammers: hover over the source, best straight flight.

    Both are feasible trajectories of ``scenario`` (its jammers play no part in their shape);
    :func:`ueejam.evaluate` gives their EE.
    """
    return {"hover over the source": hover_source(scenario), "best straight flight": best_straight(scenario)}

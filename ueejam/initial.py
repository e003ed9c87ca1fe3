"""Feasible starting trajectories for SCA (Algorithm 1, step 1: "initialize a feasible solution").

Every function returns a :class:`Trajectory` that satisfies eqs. (1)-(7) of the
scenario exactly (to solver precision), or raises ValueError saying why it cannot.

- :func:`straight_line`: the constant-velocity flight from start to end (Zeng & Zhang
  2017); closed form, feasible when the speed ||end - start|| / T is in [v_min, v_max].
- :func:`over_source`: fly to the source, circle it, fly to the end, at a cruise speed
  near the minimum-power speed; feasible for any T long enough to get there and back.
- :func:`track`: the nearest feasible trajectory to any reference path (a convex
  quadratic program); the other two use it when the closed form does not apply.
- :func:`default_start`: the straight line where it is feasible, else over the source.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import cvxpy as cp
import numpy as np
from scipy.optimize import brentq

from . import model
from .scenario import Scenario
from .subproblem import (LENGTH_UNIT, SPEED_UNIT, SolverError, kinematics, solve_problem, trajectory_values,
                         trajectory_variables)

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


def straight_line(scenario: Scenario) -> Trajectory:
    """Fly from start to end at the constant velocity (end - start) / T.

    With fixed boundary velocities the constant velocity does not fit, and the nearest
    feasible trajectory to the line is found with :func:`track`.

    Raises
    ------
    ValueError
        If that speed is below v_min (T is too long for a straight flight; use
        :func:`over_source`).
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
    q, v, a = trajectory_variables(s.N)
    con = [c for group in kinematics(s, q, v, a).values() for c in group]
    objective = cp.Minimize(cp.sum_squares(q - q_ref / LENGTH_UNIT) / s.N)
    what = f"the tracking problem for the {label} start (N={s.N})"
    if v_ref is None:
        solve_problem(cp.Problem(objective, con), what + " without the speed floor")
        v_ref = v.value
    v_ref = np.array(v_ref, dtype=float)
    if s.v_start is not None:  # a fixed first or last velocity gives the direction of its slot
        v_ref[0] = s.v_start
    if s.v_end is not None:
        v_ref[-1] = s.v_end
    norms = np.linalg.norm(v_ref, axis=1, keepdims=True)
    if np.any(norms <= 0):
        raise ValueError("v_ref must be nonzero in every slot to give a direction of flight")
    floor = [cp.sum(cp.multiply(v_ref / norms, v), axis=1) >= s.v_min / SPEED_UNIT]  # inner approximation of (7)
    solve_problem(cp.Problem(objective, con + floor), what)
    return check_feasible(s, Trajectory(*trajectory_values(q, v, a), label=label), f"the {label} start")


def _tangent_angle(c: np.ndarray, r: float, p: np.ndarray, leaving: bool) -> float:
    """Angle on the counter-clockwise circle (c, r) where the tangent line through p touches it.

    ``leaving=False``: the path arrives from p onto the circle; ``True``: it leaves the
    circle towards p. Requires ||p - c|| > r.
    """
    d = p - c
    dist = float(np.linalg.norm(d))
    phi, alpha = math.atan2(d[1], d[0]), math.acos(r / dist)
    for theta in (phi + alpha, phi - alpha):
        t = c + r * np.array([math.cos(theta), math.sin(theta)])
        tangent = np.array([-math.sin(theta), math.cos(theta)])  # counter-clockwise direction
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
    with :func:`track`.

    Raises
    ------
    ValueError
        If T is too short to go round the source within v_max, or the start or end
        point lies inside the circle.
    """
    s = scenario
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
    roots = []
    for laps in range(0, 1000):
        h = np.array([excess(U_, laps) for U_ in grid])
        if np.all(h > 0):
            break
        roots += [(brentq(excess, grid[j], grid[j + 1], args=(laps,)), laps)
                  for j in np.flatnonzero(np.sign(h[:-1]) != np.sign(h[1:]))]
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


def default_start(scenario: Scenario) -> Trajectory:
    """The straight line where it is feasible (speed >= v_min), else :func:`over_source`."""
    try:
        return straight_line(scenario)
    except (ValueError, SolverError) as straight_error:
        try:
            return over_source(scenario)
        except (ValueError, SolverError) as source_error:
            raise ValueError(f"no default start: {straight_error}; and {source_error}") from None

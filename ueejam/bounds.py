"""The first-order bounds of Section III, each in one place.

Every function here takes the expansion ("feasible") point as numpy arrays and the
decision variables as either numpy arrays (to evaluate and plot the bound) or cvxpy
expressions (to build the convex subproblem of eq. (25)). The bounds are affine in the
variables, so they keep the subproblem convex.

LoS/NLoS channels (:mod:`ueejam.channel`, beyond the paper). The inverse gain D is no
longer rho + H^2, so the source constraint (13) and the jammer constraints (20)-(23)
need new convex surrogates. Both are written with the inverse function psi = D^{-1}
(the squared horizontal distance at which the inverse gain is x), defined for x >= D(0):

- (13) P_s g_su >= 1/L is D(rho_s) <= x with x = P_s beta0 L, i.e. rho_s(q) <= psi(x).
  The surrogate is rho_s(q) <= psi(x_f) + psi'(x_f) (x - x_f) - c/2 (x - x_f)^2, with c
  the least constant for which the right side stays below psi over the whole flight area.
  Convex quadratic <= concave quadratic: a second-order cone.
- (20) d_m <= D(rho_m) is psi(d_m) <= rho_m(q). The surrogate is
  psi(d_f) + psi'(d_f) (d_m - d_f) + c/2 (d_m - d_f)^2 <= rho^l_m(q), with rho^l_m the
  tangent of rho_m of eq. (22) and c the least constant for which the left side stays
  above psi over the flight area: (23) for this channel, again a cone.

Both surrogates are tight, with matched gradients, at the expansion point, and each is
a global restriction of its constraint over the flight area, which is what keeps
Algorithm 1's monotone climb and its KKT argument. In free space psi(x) = x - H^2 is
affine, c = 0, and both are exactly the paper's (13) and (23) (with H^2). The constant c
is computed per slot, as the supremum over a fine grid of the flight area's distances
of the ratio that defines it, times :data:`CURVATURE_MARGIN`; tests/test_channel.py
checks each bound at random points of the area (hypothesis).

Two details keep the bounds valid everywhere. The source's surrogate also requires
x >= D(0) (no position has a smaller inverse gain). Right above a node (rho_f = 0)
psi' = 0, since D has a cusp there as a function of the position (its LoS probability
changes linearly with the horizontal distance); a jammer's surrogate is then pinned to
d_m <= d_f = D(0), which holds everywhere.

A bound of the form "tangent in q plus K/2 ||q - q_f||^2" on D(rho(q)) is valid too, but
its K must be at least twice the largest slope D'(rho) over the flight area, reached far
from the node where the links are NLoS: tens of times the free-space K = 2, at every
expansion point, while the bounds on psi adapt to each expansion point.

Extensions that combine (the end of the module). The subproblem takes its (13) and (23)
from two parts of the scenario: its channel (:mod:`ueejam.channel`, whose terms are
:class:`FreeSpaceTerms` or :class:`LosNlosTerms`) and its jammers' position
uncertainty (:func:`uncertainty_set`: :class:`KnownPositions` or :class:`Disks`), which
gives the squared horizontal distance rho_m(q) to each jammer's worst point and an affine
lower bound of it. The channel's upper bound of psi at rho_m(q_f) on that lower bound is
(23) for any pair; the model evaluates D(rho_m(q)) with the same rho_m.
"""

from __future__ import annotations

from collections.abc import Callable
from dataclasses import dataclass
from functools import lru_cache
from typing import Any

import cvxpy as cp
import numpy as np

from .dpp import ParameterSet
from .parts import Setting

LOG2E = float(np.log2(np.e))

#: The computed curvature constants are multiplied by this (a grid supremum can miss
#: the true one by a little between grid points; the tests check the result).
CURVATURE_MARGIN = 1.05
#: Elevation angles of the grid over which the constants are computed (per 90 degrees).
GRID_POINTS = 1200


def _mul(c: np.ndarray, x):
    """Elementwise product of constants with numbers or cvxpy expressions."""
    return cp.multiply(c, x) if isinstance(x, cp.Expression) else c * x


def _rowdot(c: np.ndarray, x):
    """Row-wise inner product sum_k c[n, k] x[n, k], shape (N,)."""
    return cp.sum(cp.multiply(c, x), axis=1) if isinstance(x, cp.Expression) else np.sum(c * x, axis=1)


def rate_exact(L, I, bandwidth: float):
    """R~[n] = B log2(1 + 1/(L[n] I[n])), eq. (12) (numpy only)."""
    return bandwidth * np.log2(1 + 1 / (np.asarray(L) * np.asarray(I)))


def _lemma1(L_f: np.ndarray, I_f: np.ndarray, bandwidth: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """R~ at (L_f, I_f) and Lemma 1's coefficients A_su, B_su of eq. (15)."""
    A = -bandwidth * LOG2E / (L_f + L_f**2 * I_f)  # A_su of Lemma 1
    B = -bandwidth * LOG2E / (I_f + I_f**2 * L_f)  # B_su of Lemma 1
    return bandwidth * np.log2(1 + 1 / (L_f * I_f)), A, B


def rate_lower_bound(L, I, L_f: np.ndarray, I_f: np.ndarray, bandwidth: float):
    """Lemma 1: R~^l[n], the tangent plane of the convex R~ at (L_f, I_f), eq. (15).

    A global under-estimator of :func:`rate_exact`, equal to it at (L_f, I_f). It
    depends on L and I only through L / L_f, I / I_f and L_f I_f, so it is the same in
    any units in which L I = 1 / SINR.
    """
    R_f, A, B = _lemma1(L_f, I_f, bandwidth)
    return R_f + _mul(A, L - L_f) + _mul(B, I - I_f)  # (15)


def rate_tangent_coefficients(L_f: np.ndarray, I_f: np.ndarray, bandwidth: float) -> tuple[np.ndarray, ...]:
    """(R_f, A L_f, B I_f): eq. (15) as R_f + A L_f (l - 1) + B I_f (i - 1) in l = L / L_f, i = I / I_f.

    The form the subproblem uses, its three coefficients parameters (:mod:`ueejam.dpp`).
    """
    R_f, A, B = _lemma1(L_f, I_f, bandwidth)
    return R_f, A * L_f, B * I_f


def speed_sq_lower_bound(v, v_f: np.ndarray):
    """V^l[n] = ||v_f[n]||^2 + 2 v_f[n]^T (v[n] - v_f[n]), the tangent of ||v[n]||^2 (Sec. III-B).

    A global lower bound of ||v[n]||^2 (a convex function), tight at v_f; used by
    eqs. (17) and (18).
    """
    return np.sum(v_f**2, axis=1) + 2 * _rowdot(v_f, v - v_f)


def distance_sq_lower_bound(q, q_f: np.ndarray, q_m: np.ndarray, H: float):
    """q^l_{u,m}[n], the tangent of ||q_u[n] - q_m||^2 at q_f, with the UAV's height (eq. 22).

    Shape (N, M). The paper's eq. (22) omits H^2; the distance between the UAV at
    height H and a ground jammer needs it (:ref:`erratum-height`). Pass ``H=0`` for the
    bound as printed.
    """
    x, y = q[:, 0], q[:, 1]
    xf, yf = q_f[:, 0], q_f[:, 1]
    xm, ym = q_m[:, 0], q_m[:, 1]
    per_slot = 2 * _mul(xf, x) - xf**2 + 2 * _mul(yf, y) - yf**2  # (N,)
    per_jammer = xm**2 + ym**2  # (M,)
    cross = -2 * (q @ q_m.T)  # -2 x_m x[n] - 2 y_m y[n], (N, M)
    if isinstance(per_slot, cp.Expression):
        per_slot = cp.reshape(per_slot, (q_f.shape[0], 1), order="C")
    else:
        per_slot = per_slot[:, None]
    return per_slot + per_jammer[None, :] + cross + H**2  # (22) + H^2


def worst_case_distance_sq_lower_bound(q, q_f: np.ndarray, q_m: np.ndarray, H: float, radius: np.ndarray):
    """The tangent of the worst-case squared distance ((||q_u[n] - q_m|| - r_m)^+)^2 + H^2 at q_f.

    Beyond the paper (the robust extension, not in Wu et al.): jammer m lies anywhere in
    the disk of radius r_m around q_m, and its nearest point to the UAV is at squared
    distance f(q) + H^2, f(q) = ((||q - q_m|| - r_m)^+)^2. f is convex (a convex
    nondecreasing function of the convex ||q - q_m|| - r_m) and continuously
    differentiable, with gradient 2 c (q - q_m), c = (1 - r_m / ||q - q_m||)^+; so its
    tangent at q_f is a global lower bound, tight at q_f with the same gradient:

        f^l(q) = c_f [ q^l(q) - r_m ||q_f - q_m|| ],   c_f = (1 - r_m / ||q_f - q_m||)^+,

    with q^l(q) = ||q_f - q_m||^2 + 2 (q_f - q_m)^T (q - q_f) the paper's (22) without
    H^2. It replaces (22) in (23) when r_m > 0. Inside the disk or on its edge
    (||q_f - q_m|| <= r_m) c_f = 0: the bound is the constant 0 (f's value and gradient
    there). With r_m = 0, c_f = 1 and it is (22) + H^2 exactly. Shape (N, M).
    """
    radius = np.broadcast_to(np.asarray(radius, dtype=float), (q_m.shape[0],))[None, :]
    rho_f = np.sqrt(np.sum((q_f[:, None, :] - q_m[None, :, :]) ** 2, axis=-1))  # ||q_f[n] - q_m||, (N, M)
    outside = rho_f > radius
    c_f = np.where(radius == 0, 1.0, np.where(outside, 1 - radius / np.where(outside, rho_f, 1.0), 0.0))
    q_l = distance_sq_lower_bound(q, q_f, q_m, 0.0)  # (22), the tangent of ||q - q_m||^2
    return _mul(c_f, q_l - radius * rho_f) + H**2  # robust (22): tangent of ((||q - q_m|| - r_m)^+)^2, + H^2


# ================================================================== LoS/NLoS surrogates of (13) and (23)
# ------------------------------------------------------------------ the flight area
def flight_rho_max(scenario: Setting, point) -> float:
    """The largest squared horizontal distance from a ground point to any position the UAV can reach (m^2).

    A flight from start to end covers at most T (v_max + a_max dt / 2) metres (eqs. (1),
    (3), (5), (6): each slot moves at most v_max dt + a_max dt^2 / 2), so it stays in the
    ellipse with foci start and end and that major axis; the farthest point of the
    ellipse from ``point`` is at most its distance to the centre plus the semi-axis.
    """
    s = scenario
    semi = s.T * (s.v_max + 0.5 * s.a_max * s.dt) / 2
    centre = (np.array(s.start) + np.array(s.end)) / 2
    return float((np.linalg.norm(np.asarray(point, dtype=float) - centre) + semi) ** 2)


@lru_cache(maxsize=64)
def _grid(channel: Any, H: float, rho_max: float) -> tuple[np.ndarray, np.ndarray]:
    """(rho, D(rho)) on a grid uniform in the elevation angle, from above the node to rho_max."""
    theta_min = float(np.degrees(np.arctan2(H, np.sqrt(rho_max))))
    theta = np.linspace(theta_min, 90.0, int(GRID_POINTS * (90 - theta_min) / 90) + 2)
    rho = (H / np.tan(np.radians(theta))) ** 2
    rho[-1] = 0.0  # theta = 90 degrees: right above the node
    near = H**2 * np.logspace(-12, -5, 36)  # and close to it, where D has its cusp
    rho = np.unique(np.minimum(np.concatenate([rho, near]), rho_max))
    return rho, channel.inverse_gain(rho, H)


def curvature(channel: Any, H: float, rho_max: float, rho_f: np.ndarray, side: str) -> np.ndarray:
    """The least c (1/m^2) per expansion point for the bounds of the module docstring.

    ``side="below"`` (the source, (13)): psi(x) >= psi_f + psi'_f (x - x_f) - c/2 (x - x_f)^2;
    ``side="above"`` (a jammer, (23)): psi(x) <= psi_f + psi'_f (x - x_f) + c/2 (x - x_f)^2,
    for every x = D(rho), rho in [0, rho_max]. It is the supremum over the grid of
    +-2 (tangent - psi) / (x - x_f)^2 (0 if the tangent alone is a bound), times
    :data:`CURVATURE_MARGIN`. ``channel`` is a channel part (:mod:`ueejam.channel`); for one
    whose psi is affine (free space), 0.
    """
    rho_f = np.asarray(rho_f, dtype=float)
    if channel.psi_is_affine:
        return np.zeros_like(rho_f)
    if side not in ("below", "above"):
        raise ValueError(f"side must be 'below' or 'above', got {side!r}")
    rho_g, x_g = _grid(channel, H, max(float(rho_max), float(np.max(rho_f, initial=0.0))))
    x_f = channel.inverse_gain(rho_f, H)[:, None]
    slope = channel.psi_slope(rho_f, H)[:, None]
    dx = x_g[None, :] - x_f
    gap = rho_f[:, None] + slope * dx - rho_g[None, :]  # tangent - psi at every grid point
    sign = 1.0 if side == "below" else -1.0
    far = np.abs(dx) > 1e-9 * x_f  # the ratio's limit at x_f is psi'' there, which neighbours show
    ratio = np.where(far, 2 * sign * gap / np.where(far, dx, 1.0) ** 2, 0.0)
    c = CURVATURE_MARGIN * np.maximum(np.max(ratio, axis=1), 0.0)
    # Right above the node psi' = 0: the bounds are pinned instead (x >= x_f for the source,
    # d <= x_f for a jammer; both hold, as D >= D(0) everywhere), see PsiBound.
    return np.where(slope[:, 0] > 0, c, 0.0)


# ------------------------------------------------------------------ the bounds, in numbers
@dataclass(frozen=True, eq=False)
class PsiBound:
    """One node's surrogate at N expansion points, in SI units (m^2).

    psi_f + slope (x - x_f) -+ c/2 (x - x_f)^2 with x_f = D(rho_f): a lower bound of psi
    (``side="below"``, the source) or an upper bound (``side="above"``, a jammer).
    """

    side: str
    rho_f: np.ndarray
    x_f: np.ndarray
    slope: np.ndarray
    c: np.ndarray
    x_0: float  # D(0), the least inverse gain

    @property
    def pinned(self) -> np.ndarray:
        """Expansion points right above the node (psi' = 0), where a jammer's d_m is held at x_f."""
        return self.slope <= 0

    def __call__(self, x):
        """The bound at inverse gains x (numpy, broadcast against the N expansion points).

        The source's surrogate also requires x >= D(0) (-inf below); a pinned jammer's
        requires d <= x_f (+inf above).
        """
        x = np.asarray(x, dtype=float)
        dx = x - self.x_f
        if self.side == "below":
            return np.where(x >= self.x_0, self.rho_f + self.slope * dx - 0.5 * self.c * dx**2, -np.inf)
        value = self.rho_f + self.slope * dx + 0.5 * self.c * dx**2
        return np.where(self.pinned & (dx > 0), np.inf, value)

    def max_inverse_gain(self, rho) -> np.ndarray:
        """The largest x with bound(x) <= rho (a jammer's, ``side="above"``): the most (23) allows (m^2).

        ``rho`` is the lower bound of the squared horizontal distance that (23) puts on the
        right (broadcast against the N expansion points); -inf where no x is allowed.
        """
        if self.side != "above":
            raise ValueError(f"max_inverse_gain is for a jammer's bound (side='above'), not side={self.side!r}")
        gap = np.asarray(rho, dtype=float) - self.rho_f
        disc = self.slope**2 + 2 * self.c * gap
        with np.errstate(invalid="ignore", divide="ignore"):  # the root of rho_f + s dx + c/2 dx^2 = rho
            x = self.x_f + 2 * gap / (self.slope + np.sqrt(np.maximum(disc, 0.0)))
        x = np.where(disc < 0, -np.inf, x)
        return np.where(self.pinned, np.where(gap >= 0, self.x_f, -np.inf), x)


def psi_bound(scenario: Setting, point, rho_f: np.ndarray, side: str) -> PsiBound:
    """The surrogate of the module docstring for the ground ``point`` at squared horizontal distances rho_f."""
    s = scenario
    rho_f = np.asarray(rho_f, dtype=float)
    c = curvature(s.channel, s.H, flight_rho_max(s, point), rho_f, side)
    return PsiBound(
        side=side,
        rho_f=rho_f,
        x_f=s.channel.inverse_gain(rho_f, s.H),
        slope=s.channel.psi_slope(rho_f, s.H),
        c=c,
        x_0=float(s.channel.inverse_gain(0.0, s.H)),
    )


# ------------------------------------------------------------------ the bounds, in the subproblem
def source_coefficients(scenario: Setting, q_f: np.ndarray, ell: float) -> tuple[np.ndarray, ...]:
    """The numbers of :func:`source_constraint` at q_f (m): rho_f, alpha, kappa over ell^2, and D(0) / D_f."""
    src = np.array(scenario.source)
    b = psi_bound(scenario, src, np.sum((q_f - src) ** 2, axis=1), "below")
    return b.rho_f / ell**2, b.slope * b.x_f / ell**2, 0.5 * b.c * b.x_f**2 / ell**2, b.x_0 / b.x_f


def source_rows(scenario: Setting, q, l, ell: float, rho_f, alpha, kappa, least) -> list:
    """(13) for a LoS/NLoS channel from its coefficients (numbers or cvxpy Parameters, :func:`source_coefficients`)."""
    src = np.array(scenario.source)
    lhs = cp.sum(cp.square(q - src[None, :] / ell), axis=1) + cp.multiply(kappa, cp.square(l - 1))
    return [lhs <= rho_f + cp.multiply(alpha, l - 1), l >= least]  # and x >= D(0)


def source_constraint(scenario: Setting, q_f: np.ndarray, q, l, ell: float) -> list:
    """(13) for a LoS/NLoS channel, on the subproblem's scaled variables (q in ell, L = L_f l).

    rho_s(q) <= psi(x) with x = P_s beta0 L = D_f l, by the lower bound of psi:
    ||q - q_s||^2 + c D_f^2 / 2 (l - 1)^2 <= rho_f + psi'_f D_f (l - 1), all over ell^2.
    """
    return source_rows(scenario, q, l, ell, *source_coefficients(scenario, q_f, ell))


def jammer_coefficients(scenario: Setting, rho_f: np.ndarray, ell: float) -> tuple[np.ndarray, ...]:
    """The numbers of :func:`jammer_constraint` at the worst points' distances rho_f (m^2, (N, M)).

    rho_f, alpha and kappa over ell^2, and 1 where a jammer's bound is pinned (else 0).
    """
    jam = scenario.jammer_array
    bounds = [psi_bound(scenario, jam[m], rho_f[:, m], "above") for m in range(scenario.M)]
    stack = lambda f: np.column_stack([f(b) for b in bounds])
    alpha = stack(lambda b: b.slope * b.x_f) / ell**2
    kappa = stack(lambda b: 0.5 * b.c * b.x_f**2) / ell**2
    pinned = stack(lambda b: b.pinned).astype(float)  # right above a jammer's worst point: d_m <= d_f
    return rho_f / ell**2, alpha, kappa, pinned


def jammer_rows(delta, rho_l, rho_f, alpha, kappa, pinned) -> list:
    """(23) for a LoS/NLoS channel from its coefficients (numbers or cvxpy Parameters, :func:`jammer_coefficients`)."""
    return [
        rho_f + cp.multiply(alpha, delta - 1) + cp.multiply(kappa, cp.square(delta - 1)) <= rho_l,
        cp.multiply(pinned, delta - 1) <= 0,
    ]


def jammer_constraint(scenario: Setting, q_f: np.ndarray, q, delta, ell: float, rho_f=None, rho_l=None) -> list:
    """(23) for a LoS/NLoS channel, on the scaled variables (q in ell, d_m = d_f delta).

    psi(d_m) <= rho_m(q) by the upper bound of psi at rho_f and a lower bound rho^l_m of rho_m:
    rho_f + psi'_f d_f (delta - 1) + c d_f^2 / 2 (delta - 1)^2 <= rho^l_m(q), all over ell^2.
    By default rho_m is the squared horizontal distance to the listed jammer, rho_f its value at
    q_f and rho^l_m its tangent (22) without H^2; a :class:`Disks` uncertainty passes the worst
    point's rho_f (m^2) and its tangent rho_l (in ell^2) instead.
    """
    jam = scenario.jammer_array
    if rho_f is None:
        rho_f = KnownPositions().rho(q_f, jam)  # (N, M)
        rho_l = distance_sq_lower_bound(q, q_f / ell, jam / ell, 0.0)  # the tangent of rho_m, (22) without H^2
    return jammer_rows(delta, rho_l, *jammer_coefficients(scenario, rho_f, ell))


def affine_coefficients(f: Callable[[np.ndarray], np.ndarray], n: int) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """(c, g_x, g_y) with f(q) = c + g_x x + g_y y row by row, for f affine in each row q[n] = (x[n], y[n]).

    ``f`` maps (n, 2) positions to an (n,) or (n, M) array whose row n depends on q[n]
    alone (a tangent of (22)); the coefficients are its values at 0 and along each axis.
    """
    zero, ex, ey = np.zeros((n, 2)), np.tile([1.0, 0.0], (n, 1)), np.tile([0.0, 1.0], (n, 1))
    c = f(zero)
    return c, f(ex) - c, f(ey) - c


def affine_rows(q, c, g_x, g_y):
    """c + g_x x + g_y y, broadcast over the columns of ``c`` (numbers or Parameters; q a cvxpy (n, 2) expression)."""
    n = q.shape[0]
    cols = 1 if len(c.shape) == 1 else c.shape[1]
    x, y = q[:, 0], q[:, 1]
    if len(c.shape) > 1:
        x, y = (cp.reshape(z, (n, 1), order="C") @ np.ones((1, cols)) for z in (x, y))
    return c + cp.multiply(g_x, x) + cp.multiply(g_y, y)


# ================================================================== the extensions: one object each
# The subproblem asks the scenario's channel for its (13) and (23), and the scenario's jammer
# uncertainty for the squared horizontal distance rho_m(q) from the UAV to each jammer's worst
# point and a lower bound of it; no branch per extension, so every combination builds.
#
# Why the combination is valid. With any channel whose inverse gain D(rho) increases with the
# squared horizontal distance, the mean gain falls with distance, so the worst point of a
# jammer's uncertainty set is its nearest one, and (20) reads d_m <= D(rho_m(q)), i.e.
# psi(d_m) <= rho_m(q) with psi = D^{-1} increasing. The channel supplies U >= psi (its upper
# bound of psi at rho_f = rho_m(q_f)), the uncertainty set an affine rho^l_m <= rho_m, tight
# with rho_m's gradient at q_f. Then U(d_m) <= rho^l_m(q) gives psi(d_m) <= U(d_m) <= rho^l_m(q)
# <= rho_m(q): a restriction of (20), tight with matched gradients at (d_f, q_f), where d_f =
# D(rho_f). Free space (psi(x) = x - H^2, U = psi) with known positions is the printed (23).


@dataclass(frozen=True)
class KnownPositions:
    """The paper's jammers, at their listed positions: rho_m(q) = ||q - q_m||^2."""

    def rho(self, q: np.ndarray, q_m: np.ndarray) -> np.ndarray:
        """||q[n] - q_m||^2, shape (N, M) (numpy; any one length unit)."""
        q, q_m = (np.asarray(x, dtype=float).reshape(-1, 2) for x in (q, q_m))
        return np.sum((q[:, None, :] - q_m[None, :, :]) ** 2, axis=-1)

    def rho_lower_bound(self, q, q_f: np.ndarray, q_m: np.ndarray, unit: float = 1.0):
        """The tangent of rho_m at q_f: eq. (22) without H^2, in squared ``unit`` for q, q_f, q_m in ``unit``."""
        return distance_sq_lower_bound(q, q_f, q_m, 0.0)

    def tangent_coefficients(self, q_f: np.ndarray, q_m: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
        """(c, g_x, g_y) of :meth:`rho_lower_bound` = c + g_x x + g_y y, each (N, M), written out from (22).

        (22) is 2 q_f^T q - ||q_f||^2 + ||q_m||^2 - 2 q_m^T q: c = ||q_m||^2 - ||q_f||^2 and
        g = 2 (q_f - q_m), summed in the order cvxpy sums (22)'s terms (the subproblem's
        parameters; :func:`affine_coefficients` gives the same up to rounding).
        """
        xf, yf = q_f[:, 0:1], q_f[:, 1:2]
        xm, ym = q_m[None, :, 0], q_m[None, :, 1]
        c = (-(xf**2) - yf**2) + (xm**2 + ym**2)
        return c, 2 * xf + (-2 * xm), 2 * yf + (-2 * ym)


@dataclass(frozen=True)
class Disks:
    """Beyond the paper: jammer m anywhere in the disk of radius ``radii[m]`` (m) around q_m.

    rho_m(q) = ((||q - q_m|| - r_m)^+)^2, the squared horizontal distance to the disk's point
    nearest the UAV (the worst one under any channel whose gain falls with distance).
    """

    radii: np.ndarray

    def rho(self, q: np.ndarray, q_m: np.ndarray) -> np.ndarray:
        """((||q[n] - q_m|| - r_m)^+)^2, shape (N, M), in m^2 (q, q_m in m); r_m = 0 gives ||q - q_m||^2."""
        rho_sq = KnownPositions().rho(q, q_m)
        gap = np.maximum(np.sqrt(rho_sq) - self.radii[None, :], 0.0)
        return np.where(self.radii[None, :] == 0, rho_sq, gap**2)

    def rho_lower_bound(self, q, q_f: np.ndarray, q_m: np.ndarray, unit: float = 1.0):
        """The tangent of rho_m at q_f (:func:`worst_case_distance_sq_lower_bound` without H^2), in squared ``unit``."""
        return worst_case_distance_sq_lower_bound(q, q_f, q_m, 0.0, self.radii / unit)


def uncertainty_set(scenario: Setting) -> KnownPositions | Disks:
    """The jammer uncertainty of ``scenario``: :class:`Disks` if a radius is > 0, else :class:`KnownPositions`."""
    radii = scenario.jammer_radii
    return Disks(radii) if np.any(radii > 0) else KnownPositions()


@dataclass(frozen=True)
class FreeSpaceTerms:
    """The paper's channel, D = rho + H^2: (13) and (23) as printed (eq. (23) with H^2, :ref:`erratum-height`).

    ``bound_height=False`` leaves H^2 out of (23), the bound as printed in (22).
    """

    bound_height: bool = True

    def source(self, scenario: Setting, par: ParameterSet, q, l, ell: float) -> list:
        """(13) ||q[n] - q_s||^2 + H^2 <= P_s beta0 L_f[n] l[n], on the scaled variables (q in ell, L = L_f l).

        The coefficient ell^2 / (P_s beta0 L_f[n]) is a parameter (``par``).
        """
        s = scenario
        coef = par.add(lambda s, p: ell**2 / (s.P_s * s.beta0 * p.L), s.N, nonneg=True, name="(13)")
        dist_s = cp.sum(cp.square(q - np.array(s.source)[None, :] / ell), axis=1) + (s.H / ell) ** 2
        return [cp.multiply(dist_s, coef) <= l]  # (13)

    def jammer(self, scenario: Setting, par: ParameterSet, rho_l, delta, ell: float) -> list:
        """(23) d_f delta <= rho^l_m(q) + H^2, all over ell^2 (d_m = d_f delta, rho^l_m in ell^2)."""
        h_sq = (scenario.H / ell) ** 2 if self.bound_height else 0.0
        d_f = par.add(lambda s, p: p.d / ell**2, (scenario.N, scenario.M), nonneg=True, name="d_f")
        return [cp.multiply(d_f, delta) <= rho_l + h_sq]  # (23) with (22) + H^2


@dataclass(frozen=True)
class LosNlosTerms:
    """A LoS/NLoS channel (:mod:`ueejam.channel`): the psi surrogates of the module docstring."""

    def source(self, scenario: Setting, par: ParameterSet, q, l, ell: float) -> list:
        """(13) by :func:`source_constraint`, its coefficients parameters (``par``)."""
        N = scenario.N
        coef = par.add(
            lambda s, p: source_coefficients(s, p.q, ell), N, N, N, N, nonneg=(False, False, True, False), name="(13)"
        )
        return source_rows(scenario, q, l, ell, *coef)

    def jammer(self, scenario: Setting, par: ParameterSet, rho_l, delta, ell: float) -> list:
        """(23) by :func:`jammer_constraint` at the worst points of the scenario's uncertainty set."""
        shape = (scenario.N, scenario.M)

        def coefficients(s: Setting, p) -> tuple[np.ndarray, ...]:
            return jammer_coefficients(s, uncertainty_set(s).rho(p.q, s.jammer_array), ell)

        coef = par.add(coefficients, shape, shape, shape, shape, nonneg=(False, False, True, True), name="(23)")
        return jammer_rows(delta, rho_l, *coef)

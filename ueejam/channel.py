"""The air-to-ground channel: free space (the paper's) or a probabilistic LoS/NLoS model.

Every gain in the problem has the form g = beta0 / D, with D the *inverse gain* (m^2).
In free space, the paper's model, D is the squared 3-D distance rho + H^2, where rho is
the squared horizontal distance between the UAV and the ground node. The probabilistic
models of Al-Hourani, Kandeepan and Lardner ("Optimal LAP altitude for maximum
coverage", IEEE Wireless Communications Letters 3(6), 2014) give a link line of sight
with probability

    P_LoS(theta) = 1 / (1 + a exp(-b (theta - a)))          (theta: elevation angle in degrees)

and add a mean excess loss eta_LoS or eta_NLoS (dB) to the free-space loss. The *mean*
channel gain (the expectation over the LoS state) is then

    g = beta0 / (rho + H^2) * mu(rho),  mu = P_LoS 10^(-eta_LoS / 10) + (1 - P_LoS) 10^(-eta_NLoS / 10),

so D(rho) = (rho + H^2) / mu(rho), an increasing function of rho alone at a fixed height
(free space: mu = 1). The rate is eq. (8) with these gains.

The bounds of the subproblem. D is no longer rho + H^2, so the source constraint (13)
and the jammer constraints (20)-(23) need new convex surrogates. Both are written with
the inverse function psi = D^{-1} (the squared horizontal distance at which the inverse
gain is x), which is defined for x >= D(0):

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
expansion point, and SCA would crawl. The bounds on psi adapt to each expansion point.
"""

from __future__ import annotations

from dataclasses import dataclass
from functools import lru_cache
from typing import TYPE_CHECKING

import cvxpy as cp
import numpy as np

from .bounds import distance_sq_lower_bound

if TYPE_CHECKING:  # pragma: no cover
    from .scenario import Scenario


@dataclass(frozen=True)
class Environment:
    """Al-Hourani et al.'s parameters of one environment: the S-curve (a, b) and the mean excess losses (dB)."""

    a: float
    b: float
    eta_los_db: float
    eta_nlos_db: float

    @property
    def k_los(self) -> float:
        """10^(-eta_LoS/10): the LoS link's gain relative to free space."""
        return 10 ** (-self.eta_los_db / 10)

    @property
    def k_nlos(self) -> float:
        """10^(-eta_NLoS/10): the NLoS link's gain relative to free space."""
        return 10 ** (-self.eta_nlos_db / 10)


#: The channels a Scenario may name. None is free space (the paper's beta0 / d^2). The
#: Al-Hourani et al. (2014) parameters (a, b, eta_LoS, eta_NLoS) are the values for the
#: four ITU-R environments as they are widely cited from that letter (at 2 GHz).
CHANNELS: dict[str, Environment | None] = {
    "free-space": None,
    "al-hourani-suburban": Environment(4.88, 0.43, 0.1, 21.0),
    "al-hourani-urban": Environment(9.61, 0.16, 1.0, 20.0),
    "al-hourani-dense-urban": Environment(12.08, 0.11, 1.6, 23.0),
    "al-hourani-highrise": Environment(27.23, 0.08, 2.3, 34.0),
}
FREE_SPACE = "free-space"

#: The computed curvature constants are multiplied by this (a grid supremum can miss
#: the true one by a little between grid points; the tests check the result).
CURVATURE_MARGIN = 1.05
#: Elevation angles of the grid over which the constants are computed (per 90 degrees).
GRID_POINTS = 1200


def environment(channel: str) -> Environment | None:
    """The parameters of ``channel`` (None for free space); ValueError naming the allowed values."""
    if not isinstance(channel, str) or channel not in CHANNELS:
        raise ValueError(f"channel must be one of {', '.join(map(repr, CHANNELS))}, got {channel!r}")
    return CHANNELS[channel]


def elevation_deg(rho, H: float) -> np.ndarray:
    """Elevation angle (degrees) of the UAV at height H seen from a ground node rho m^2 away (horizontally)."""
    return np.degrees(np.arctan2(H, np.sqrt(np.asarray(rho, dtype=float))))


def los_probability(channel: str, rho, H: float) -> np.ndarray:
    """P_LoS = 1 / (1 + a exp(-b (theta - a))), theta the elevation in degrees (1 in free space)."""
    env = environment(channel)
    rho = np.asarray(rho, dtype=float)
    if env is None:
        return np.ones_like(rho)
    return 1 / (1 + env.a * np.exp(-env.b * (elevation_deg(rho, H) - env.a)))


def gain_factor(channel: str, rho, H: float) -> np.ndarray:
    """mu = P_LoS k_LoS + (1 - P_LoS) k_NLoS: the mean gain relative to free space (1 in free space)."""
    env = environment(channel)
    if env is None:
        return np.ones_like(np.asarray(rho, dtype=float))
    p = los_probability(channel, rho, H)
    return env.k_nlos + (env.k_los - env.k_nlos) * p


def inverse_gain_of_rho(channel: str, rho, H: float) -> np.ndarray:
    """D(rho) = (rho + H^2) / mu(rho) = beta0 / g, in m^2 (free space: rho + H^2)."""
    rho = np.asarray(rho, dtype=float)
    if environment(channel) is None:
        return rho + H**2
    return (rho + H**2) / gain_factor(channel, rho, H)


def psi_slope(channel: str, rho, H: float) -> np.ndarray:
    """psi'(D(rho)) = 1 / D'(rho), the slope of the inverse function (m^2 per m^2); 0 above a node.

    D'(rho) = 1/mu + (k_LoS - k_NLoS) b P (1 - P) (180/pi) H / (2 sqrt(rho) mu^2): the
    second term, from the elevation angle, is infinite right above the node (D has a
    cusp there as a function of the position), so the slope is computed in the form
    sqrt(rho) / (sqrt(rho) / mu + C), which is finite everywhere.
    """
    env = environment(channel)
    rho = np.asarray(rho, dtype=float)
    if env is None:
        return np.ones_like(rho)
    p = los_probability(channel, rho, H)
    mu = env.k_nlos + (env.k_los - env.k_nlos) * p
    C = (env.k_los - env.k_nlos) * env.b * p * (1 - p) * np.degrees(1.0) * H / (2 * mu**2)
    r = np.sqrt(rho)
    return r / (r / mu + C)


def inverse_gain_slope(channel: str, rho, H: float) -> np.ndarray:
    """D'(rho), the derivative of the inverse gain in the squared horizontal distance (inf above a node)."""
    with np.errstate(divide="ignore"):
        return 1 / psi_slope(channel, rho, H)


# ------------------------------------------------------------------ the flight area
def flight_rho_max(scenario: Scenario, point) -> float:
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
def _grid(channel: str, H: float, rho_max: float) -> tuple[np.ndarray, np.ndarray]:
    """(rho, D(rho)) on a grid uniform in the elevation angle, from above the node to rho_max."""
    theta_min = float(elevation_deg(rho_max, H))
    theta = np.linspace(theta_min, 90.0, int(GRID_POINTS * (90 - theta_min) / 90) + 2)
    rho = (H / np.tan(np.radians(theta))) ** 2
    rho[-1] = 0.0  # theta = 90 degrees: right above the node
    near = H**2 * np.logspace(-12, -5, 36)  # and close to it, where D has its cusp
    rho = np.unique(np.minimum(np.concatenate([rho, near]), rho_max))
    return rho, inverse_gain_of_rho(channel, rho, H)


def curvature(channel: str, H: float, rho_max: float, rho_f: np.ndarray, side: str) -> np.ndarray:
    """The least c (1/m^2) per expansion point for the bounds of the module docstring.

    ``side="below"`` (the source, (13)): psi(x) >= psi_f + psi'_f (x - x_f) - c/2 (x - x_f)^2;
    ``side="above"`` (a jammer, (23)): psi(x) <= psi_f + psi'_f (x - x_f) + c/2 (x - x_f)^2,
    for every x = D(rho), rho in [0, rho_max]. It is the supremum over the grid of
    +-2 (tangent - psi) / (x - x_f)^2 (0 if the tangent alone is a bound), times
    :data:`CURVATURE_MARGIN`. Free space: 0.
    """
    rho_f = np.asarray(rho_f, dtype=float)
    if environment(channel) is None:
        return np.zeros_like(rho_f)
    if side not in ("below", "above"):
        raise ValueError(f"side must be 'below' or 'above', got {side!r}")
    rho_g, x_g = _grid(channel, H, max(float(rho_max), float(np.max(rho_f, initial=0.0))))
    x_f = inverse_gain_of_rho(channel, rho_f, H)[:, None]
    slope = psi_slope(channel, rho_f, H)[:, None]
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


def psi_bound(scenario: Scenario, point, rho_f: np.ndarray, side: str) -> PsiBound:
    """The surrogate of the module docstring for the ground ``point`` at squared horizontal distances rho_f."""
    s = scenario
    rho_f = np.asarray(rho_f, dtype=float)
    c = curvature(s.channel, s.H, flight_rho_max(s, point), rho_f, side)
    return PsiBound(
        side=side,
        rho_f=rho_f,
        x_f=inverse_gain_of_rho(s.channel, rho_f, s.H),
        slope=psi_slope(s.channel, rho_f, s.H),
        c=c,
        x_0=float(inverse_gain_of_rho(s.channel, 0.0, s.H)),
    )


# ------------------------------------------------------------------ the bounds, in the subproblem
def source_constraint(scenario: Scenario, q_f: np.ndarray, q, l, ell: float) -> list:
    """(13) for a LoS/NLoS channel, on the subproblem's scaled variables (q in ell, L = L_f l).

    rho_s(q) <= psi(x) with x = P_s beta0 L = D_f l, by the lower bound of psi:
    ||q - q_s||^2 + c D_f^2 / 2 (l - 1)^2 <= rho_f + psi'_f D_f (l - 1), all over ell^2.
    """
    src = np.array(scenario.source)
    b = psi_bound(scenario, src, np.sum((q_f - src) ** 2, axis=1), "below")
    alpha, kappa = b.slope * b.x_f / ell**2, 0.5 * b.c * b.x_f**2 / ell**2
    lhs = cp.sum(cp.square(q - src[None, :] / ell), axis=1) + cp.multiply(kappa, cp.square(l - 1))
    return [lhs <= b.rho_f / ell**2 + cp.multiply(alpha, l - 1), l >= b.x_0 / b.x_f]  # and x >= D(0)


def jammer_constraint(scenario: Scenario, q_f: np.ndarray, q, delta, ell: float) -> list:
    """(23) for a LoS/NLoS channel, on the scaled variables (q in ell, d_m = d_f delta).

    psi(d_m) <= rho_m(q) by the upper bound of psi and the tangent rho^l_m of (22):
    rho_f + psi'_f d_f (delta - 1) + c d_f^2 / 2 (delta - 1)^2 <= rho^l_m(q), all over ell^2.
    """
    jam = scenario.jammer_array
    rho_f = np.sum((q_f[:, None, :] - jam[None, :, :]) ** 2, axis=-1)  # (N, M)
    bounds = [psi_bound(scenario, jam[m], rho_f[:, m], "above") for m in range(scenario.M)]
    stack = lambda f: np.column_stack([f(b) for b in bounds])
    alpha = stack(lambda b: b.slope * b.x_f) / ell**2
    kappa = stack(lambda b: 0.5 * b.c * b.x_f**2) / ell**2
    pinned = stack(lambda b: b.pinned).astype(float)  # right above a jammer: d_m <= d_f
    q_l = distance_sq_lower_bound(q, q_f / ell, jam / ell, 0.0)  # the tangent of rho_m, (22) without H^2
    return [
        rho_f / ell**2 + cp.multiply(alpha, delta - 1) + cp.multiply(kappa, cp.square(delta - 1)) <= q_l,
        cp.multiply(pinned, delta - 1) <= 0,
    ]

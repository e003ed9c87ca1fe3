"""The aircraft: its propulsion power, and that power's convex terms in the subproblem, in one place.

Two aircraft, one small class each, chosen by ``Scenario.aircraft``:

- :class:`FixedWing`, the paper's: P = c1 ||v||^3 + c2 / ||v|| (1 + ||a||^2 / g^2), eq. (9),
  with the slack tau of (11b), (17) and (18) in the subproblem.
- :class:`RotaryWing` (beyond the paper): Zeng, Xu and Zhang's (IEEE TWC 2019) level-flight
  power of a rotary-wing UAV at speed V::

      P(V) = P0 (1 + 3 V^2 / U_tip^2) + Pi (sqrt(1 + V^4 / (4 v0^4)) - V^2 / (2 v0^2))^(1/2)
             + 1/2 d0 rho s A V^3

  (the blade-profile, induced and parasitic powers); like that paper, no acceleration term.
  The induced term is not convex in v; the slack y[n] >= 0 with
  y^2 + ||v||^2 / v0^2 >= 1 / y^2 (the power written with Pi y) has a convex large side,
  whose tangent at (y_f, v_f) gives the inner bound :func:`slack_bound` (the pattern of
  (17)-(18)).

Each class supplies (a) ``power``, the numpy power per slot, and (b) ``terms``, the cvxpy
constraints and the power expression of the subproblem around an expansion point, so
:func:`ueejam.subproblem.build` calls one hook for either aircraft.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import TYPE_CHECKING

import cvxpy as cp
import numpy as np
from scipy.optimize import minimize_scalar

from .bounds import speed_sq_lower_bound
from .dpp import ParameterSet

if TYPE_CHECKING:  # pragma: no cover
    from .scenario import Scenario

#: The values of ``Scenario.aircraft``, the paper's first.
AIRCRAFT_NAMES = ("fixed-wing", "rotary-wing")
#: Each aircraft's name in tables, legends and widgets.
AIRCRAFT_LABELS = {"fixed-wing": "fixed-wing", "rotary-wing": "rotary-wing"}
#: The least speed v_min that each aircraft takes when the scenario gives none (m/s):
#: the paper's 3 m/s, and hovering for the rotary-wing UAV.
DEFAULT_V_MIN = {"fixed-wing": 3.0, "rotary-wing": 0.0}


@dataclass
class Terms:
    """The aircraft's part of the subproblem (scaled variables, see :mod:`ueejam.subproblem`).

    Attributes
    ----------
    speed : dict
        Constraints on the speed for every objective (the floor (17) where v_min > 0).
    energy : dict
        The slacks' constraints of the EE objective (empty for Max Throughput).
    power : cvxpy.Expression or None
        The per-slot propulsion power bound in W (shape (N,)), None for Max Throughput.
    slack : cvxpy.Variable or None
        The slack of the power model: tau (fixed-wing, in speed units) or y (rotary-wing).
    """

    speed: dict = field(default_factory=dict)
    energy: dict = field(default_factory=dict)
    power: cp.Expression | None = None
    slack: cp.Variable | None = None


def _speed_floor(s: Scenario, V_l, speed_unit: float) -> dict:
    """(17): v_min^2 <= V^l[n], the tangent of ||v[n]||^2 (none when v_min = 0: ||v||^2 >= 0 always)."""
    if s.v_min == 0:
        return {}
    return {"(17)": [V_l >= (s.v_min / speed_unit) ** 2]}


class FixedWing:
    """The paper's fixed-wing UAV: eq. (9), with the slack tau of (11b), (17), (18)."""

    name = "fixed-wing"
    hovers = False

    def power(self, s: Scenario, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """c1||v||^3 + c2/||v|| (1 + ||a||^2/g^2) per slot, in W (eq. 9)."""
        speed = np.linalg.norm(v, axis=1)
        acc_sq = np.sum(np.asarray(a) ** 2, axis=1)
        return s.c1 * speed**3 + s.c2 / speed * (1 + acc_sq / s.g**2)

    def level_power(self, s: Scenario, V) -> np.ndarray:
        """c1 V^3 + c2 / V: level, unaccelerated flight at speed V (W)."""
        V = np.asarray(V, dtype=float)
        return s.c1 * V**3 + s.c2 / V

    def max_endurance_speed(self, s: Scenario) -> float:
        """The speed of least power, (c2 / (3 c1))^(1/4), clipped to [v_min, v_max] (m/s)."""
        return min(max((s.c2 / (3 * s.c1)) ** 0.25, s.v_min), s.v_max)

    def max_range_speed(self, s: Scenario) -> float:
        """The speed of most metres per joule (least P / V), (c2 / c1)^(1/4), clipped to [v_min, v_max]."""
        return min(max((s.c2 / s.c1) ** 0.25, s.v_min), s.v_max)

    def terms(
        self, s: Scenario, v, a, V_l, par: ParameterSet, objective: str, speed_unit: float, accel_unit: float
    ) -> Terms:
        """(17) and, for the EE objective, (11b), (18) and the cone of c2/tau (1 + ||a||^2/g^2).

        ``V_l`` is V^l[n] of Sec. III-B, the tangent of ||v[n]||^2 at the expansion point
        (an affine expression of v whose coefficients are parameters); ``par`` takes any
        further parameters (none here).
        """
        N, u = s.N, speed_unit
        out = Terms(speed=_speed_floor(s, V_l, u))
        if objective != "ee":
            return out
        tau = cp.Variable(N, name="tau", pos=True)
        out.energy["(11b)"] = [tau >= s.v_min / u]  # tau[n] >= v_min
        out.energy["(18)"] = [cp.square(tau) <= V_l]  # tau[n]^2 <= V^l[n]
        # c2/tau (1 + ||a||^2/g^2) = c2 ||(1, a/g)||^2 / tau <= c2 w[n]: one rotated cone per slot
        w = cp.Variable(N, name="w")
        ga = cp.hstack([np.ones((N, 1)), a / (s.g / accel_unit)])
        out.energy["E~"] = [cp.SOC(w + tau, cp.hstack([2 * ga, cp.reshape(w - tau, (N, 1), order="C")]), axis=1)]
        out.power = s.c1 * u**3 * cp.power(cp.norm(v, 2, axis=1), 3) + s.c2 / u * w  # W
        out.slack = tau
        return out


def induced_slack(V, v0: float) -> np.ndarray:
    """y(V) = (sqrt(1 + V^4 / (4 v0^4)) - V^2 / (2 v0^2))^(1/2), the rotary-wing induced-power factor.

    The least y >= 0 with y^2 + V^2 / v0^2 >= 1 / y^2; written as 1 / (sqrt(1 + x^2) + x)
    with x = V^2 / (2 v0^2), which has no cancellation at high speed.
    """
    x = np.asarray(V, dtype=float) ** 2 / (2 * v0**2)
    return np.sqrt(1 / (np.sqrt(1 + x**2) + x))


def slack_bound(y, v, y_f, v_f, v0: float):
    """The tangent of the convex y^2 + ||v||^2 / v0^2 at (y_f, v_f), a global lower bound of it.

    y_f^2 + 2 y_f (y - y_f) + (||v_f||^2 + 2 v_f . (v - v_f)) / v0^2, shape (N,). The
    constraint 1 / y^2 <= slack_bound(...) is then an inner (safe) version of
    y^2 + ||v||^2 / v0^2 >= 1 / y^2, tight at the expansion point. ``y``, ``v`` may be
    numpy arrays or cvxpy expressions; ``v`` and ``v_f`` have shape (N, 2) in the units of ``v0``.
    """
    y_f = np.asarray(y_f, dtype=float)
    lin_y = y_f**2 + 2 * (cp.multiply(y_f, y - y_f) if isinstance(y, cp.Expression) else y_f * (y - y_f))
    return lin_y + speed_sq_lower_bound(v, np.asarray(v_f, dtype=float)) / v0**2


class RotaryWing:
    """Zeng, Xu and Zhang's (2019) rotary-wing UAV: blade profile, induced and parasitic power."""

    name = "rotary-wing"
    hovers = True

    def level_power(self, s: Scenario, V) -> np.ndarray:
        """P(V) of level flight at speed V (W), hovering included (V = 0)."""
        V = np.asarray(V, dtype=float)
        blade = s.P0 * (1 + 3 * V**2 / s.U_tip**2)
        induced = s.Pi * induced_slack(V, s.v0)
        parasitic = 0.5 * s.d0 * s.rho * s.solidity * s.rotor_area * V**3
        return blade + induced + parasitic

    def power(self, s: Scenario, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """P(||v[n]||) per slot (W); no acceleration term, as in Zeng, Xu and Zhang."""
        return self.level_power(s, np.linalg.norm(v, axis=1))

    def _least(self, s: Scenario, f) -> float:
        grid = np.linspace(s.v_min, s.v_max, 2001)
        k = int(np.argmin(f(grid)))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
        if hi <= lo:
            return float(grid[k])
        found = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-9})
        return float(found.x) if f(found.x) <= f(grid[k]) else float(grid[k])

    def max_endurance_speed(self, s: Scenario) -> float:
        """The speed of least power P(V) in [v_min, v_max] (m/s), by a grid and a bounded search."""
        return self._least(s, lambda V: self.level_power(s, V))

    def max_range_speed(self, s: Scenario) -> float:
        """The speed of least energy per metre P(V) / V in [max(v_min, 0+), v_max] (m/s)."""
        return self._least(s, lambda V: self.level_power(s, np.maximum(V, 1e-9)) / np.maximum(V, 1e-9))

    def terms(
        self, s: Scenario, v, a, V_l, par: ParameterSet, objective: str, speed_unit: float, accel_unit: float
    ) -> Terms:
        """(17) where v_min > 0 and, for the EE objective, the slack y with its bound and the power in W.

        ``V_l`` is the tangent of ||v[n]||^2 (as for :class:`FixedWing`); y_f, tight at the
        expansion point, is a parameter of ``par``.
        """
        N, u = s.N, speed_unit
        out = Terms(speed=_speed_floor(s, V_l, u))
        if objective != "ee":
            return out
        y = cp.Variable(N, name="y", pos=True)  # y[n] >= 0
        y_f = par.add(lambda s, p: induced_slack(np.linalg.norm(p.v, axis=1), s.v0), N, nonneg=True, name="y_f")
        # 1 / y^2 <= y_f^2 + 2 y_f (y - y_f) + (||v_f||^2 + 2 v_f.(v - v_f)) / v0^2: slack_bound, with
        # y_f^2 + 2 y_f (y - y_f) = 2 y_f y - y_f^2 written affinely in the parameters
        y_f_sq = par.add(lambda s, p: induced_slack(np.linalg.norm(p.v, axis=1), s.v0) ** 2, N, name="y_f^2")
        out.energy["y"] = [cp.power(y, -2) <= 2 * cp.multiply(y_f, y) - y_f_sq + V_l / (s.v0 / u) ** 2]
        speed_sq = cp.sum(cp.square(v), axis=1) * u**2  # ||v||^2 in (m/s)^2
        parasitic = 0.5 * s.d0 * s.rho * s.solidity * s.rotor_area * u**3 * cp.power(cp.norm(v, 2, axis=1), 3)
        out.power = s.P0 + 3 * s.P0 / s.U_tip**2 * speed_sq + s.Pi * y + parasitic  # W
        out.slack = y
        return out


AIRCRAFT = {"fixed-wing": FixedWing(), "rotary-wing": RotaryWing()}


def of(scenario: Scenario) -> FixedWing | RotaryWing:
    """The aircraft model of ``scenario.aircraft``."""
    return AIRCRAFT[scenario.aircraft]

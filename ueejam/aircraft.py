"""The aircraft: its limits, its propulsion power, and that power's convex terms in the subproblem.

Two aircraft, one frozen dataclass each (a part of :mod:`ueejam.parts`), given as
``Scenario(aircraft=FixedWing(...))`` or by name (``aircraft="rotary-wing"``):

- :class:`FixedWing`, the paper's: P = c1 ||v||^3 + c2 / ||v|| (1 + ||a||^2 / g^2), eq. (9),
  with the slack tau of (11b), (17) and (18) in the subproblem.
- :class:`RotaryWing` (beyond the paper): Zeng, Xu and Zhang's (IEEE TWC 2019) level-flight
  power of a rotary-wing UAV at speed V::

      P(V) = P0 (1 + 3 V^2 / U_tip^2) + Pi (sqrt(1 + V^4 / (4 v0^4)) - V^2 / (2 v0^2))^(1/2)
             + 1/2 d0 rho s A V^3

  (the blade-profile, induced and parasitic powers; here ``blade_profile_power``,
  ``induced_hover_power``, ``tip_speed``, ``hover_induced_velocity``, ``fuselage_drag_ratio``,
  ``air_density``, ``rotor_solidity`` and ``rotor_area``); like that paper, no acceleration
  term. The induced term is not convex in v; the slack y[n] >= 0 with
  y^2 + ||v||^2 / v0^2 >= 1 / y^2 (the power written with Pi y) has a convex large side,
  whose tangent at (y_f, v_f) gives the inner bound :func:`slack_bound` (the pattern of
  (17)-(18)).

Each aircraft owns its limits (v_min, v_max, a_max), its mass (J of Delta_K in eq. (9)) and
its power parameters, with their defaults: a fixed-wing UAV flies at v_min = 3 m/s or more
(the paper's), a rotary-wing one may hover (v_min = 0). Each supplies (a) ``power``, the
numpy power per slot, and (b) ``terms``, the cvxpy constraints and the power expression of
the subproblem around an expansion point, so :func:`ueejam.subproblem.build` calls one hook
for either aircraft.
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import Any

import cvxpy as cp
import numpy as np
from scipy.optimize import minimize_scalar

from . import fields
from .bounds import speed_sq_lower_bound
from .dpp import ParameterSet
from .parts import Setting

#: The aircraft's names (``Scenario(aircraft="rotary-wing")``, files, ``--set``), the paper's first.
AIRCRAFT_NAMES = ("fixed-wing", "rotary-wing")
#: Each aircraft's name in tables, legends and widgets.
AIRCRAFT_LABELS = {"fixed-wing": "fixed-wing", "rotary-wing": "rotary-wing"}
#: The fields every aircraft has, by the flat names files and ``--set`` use (they are the field names too).
COMMON_FIELDS = ("v_min", "v_max", "a_max", "mass")


@dataclass
class Terms:
    """The aircraft's part of the subproblem (scaled variables, see :mod:`ueejam.subproblem`).

    Attributes
    ----------
    speed : dict
        Constraints on the speed for every objective (the floor (17) where v_min > 0).
    energy : dict
        The slacks' constraints of the power bound (empty when the objective needs no energy).
    power : cvxpy.Expression or None
        The per-slot propulsion power bound in W (shape (N,)), None when not asked for.
    slack : cvxpy.Variable or None
        The slack of the power model: tau (fixed-wing, in speed units) or y (rotary-wing).
    """

    speed: dict = field(default_factory=dict)
    energy: dict = field(default_factory=dict)
    power: cp.Expression | None = None
    slack: cp.Variable | None = None


def _speed_floor(v_min: float, V_l, speed_unit: float) -> dict:
    """(17): v_min^2 <= V^l[n], the tangent of ||v[n]||^2 (none when v_min = 0: ||v||^2 >= 0 always)."""
    if v_min == 0:
        return {}
    return {"(17)": [V_l >= (v_min / speed_unit) ** 2]}


class _Limits:
    """The checks every aircraft shares: its limits and mass, each against its typical range."""

    def _check_limits(self, hovers: bool) -> None:
        set_ = lambda k, x: object.__setattr__(self, k, x)  # noqa: E731 (frozen dataclass)
        for name in ("v_max", "a_max"):
            set_(name, fields.number(name, getattr(self, name), positive=True))
        v_min = fields.number("v_min", self.v_min, nonnegative=hovers)
        if v_min <= 0 and not hovers:
            raise ValueError(f"v_min must be > 0 for a fixed-wing UAV (only a rotary-wing one hovers), got {v_min:g}")
        if v_min >= self.v_max:
            raise ValueError(f"v_min must be < v_max, got v_min={v_min:g} >= v_max={self.v_max:g}")
        set_("v_min", v_min)
        set_("mass", fields.number("mass", self.mass, nonnegative=True))
        for name in COMMON_FIELDS:
            fields.warn_if_atypical(name, getattr(self, name))

    def shortcuts(self) -> dict[str, Any]:
        """The fields that differ from this aircraft's defaults, by their flat names (with ``aircraft``)."""
        default = type(self)()
        out: dict[str, Any] = {"aircraft": self.name}
        for f in dataclasses.fields(self):
            if getattr(self, f.name) != getattr(default, f.name):
                out[SHORT_NAMES.get(f.name, f.name)] = getattr(self, f.name)
        return out


@dataclass(frozen=True)
class FixedWing(_Limits):
    """The paper's fixed-wing UAV: eq. (9), with the slack tau of (11b), (17), (18).

    Attributes
    ----------
    v_min, v_max, a_max : float
        Speed limits (m/s) and maximum acceleration (m/s^2), eqs. (5)-(7); v_min > 0.
    mass : float
        J of Delta_K = J/2 (||v[N]||^2 - ||v[1]||^2) in eq. (9), in kg. The paper gives no
        value; the default 0 makes Delta_K = 0, as in Zeng & Zhang's simulations
        (:ref:`erratum-delta-k`).
    c1, c2 : float
        Aerodynamic constants of the propulsion power, eq. (9).
    g : float
        Gravitational acceleration (m/s^2).
    """

    v_min: float = 3.0
    v_max: float = 100.0
    a_max: float = 5.0
    mass: float = 0.0
    c1: float = 9.26e-4
    c2: float = 2250.0
    g: float = 9.8

    name = "fixed-wing"
    hovers = False

    def __post_init__(self) -> None:
        for name in ("c1", "c2", "g"):
            object.__setattr__(self, name, fields.number(name, getattr(self, name), positive=True))
            fields.warn_if_atypical(name, getattr(self, name))
        self._check_limits(hovers=False)

    def power(self, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """c1||v||^3 + c2/||v|| (1 + ||a||^2/g^2) per slot, in W (eq. 9)."""
        speed = np.linalg.norm(v, axis=1)
        acc_sq = np.sum(np.asarray(a) ** 2, axis=1)
        return self.c1 * speed**3 + self.c2 / speed * (1 + acc_sq / self.g**2)

    #: The power of level flight, as a legend writes it.
    power_label = r"$c_1V^3 + c_2/V$"

    def power_terms(self, V) -> dict[str, np.ndarray]:
        """The terms of :meth:`level_power` by name, for the figures (W)."""
        V = np.asarray(V, dtype=float)
        return {r"parasitic $c_1V^3$": self.c1 * V**3, r"induced $c_2/V$": self.c2 / V}

    def level_power(self, V) -> np.ndarray:
        """c1 V^3 + c2 / V: level, unaccelerated flight at speed V (W)."""
        V = np.asarray(V, dtype=float)
        return self.c1 * V**3 + self.c2 / V

    def max_endurance_speed(self) -> float:
        """The speed of least power, (c2 / (3 c1))^(1/4), clipped to [v_min, v_max] (m/s)."""
        return min(max((self.c2 / (3 * self.c1)) ** 0.25, self.v_min), self.v_max)

    def max_range_speed(self) -> float:
        """The speed of most metres per joule (least P / V), (c2 / c1)^(1/4), clipped to [v_min, v_max]."""
        return min(max((self.c2 / self.c1) ** 0.25, self.v_min), self.v_max)

    def turn_power(self, V, radius) -> np.ndarray:
        """Power of a level turn at speed V on radius r (W): eq. (9) with ||a|| = V^2 / r (Zeng & Zhang 2017).

        c1 V^3 + c2 / V (1 + V^4 / (g^2 r^2)); arrays broadcast.
        """
        V, r = np.asarray(V, dtype=float), np.asarray(radius, dtype=float)
        return self.c1 * V**3 + self.c2 / V * (1 + V**4 / (self.g**2 * r**2))

    def turn_speed(self, radius) -> np.ndarray:
        """The speed of least :meth:`turn_power` on radius r, with v_min <= V <= v_max and V^2 / r <= a_max.

        P = (c1 + c2 / (g^2 r^2)) V^3 + c2 / V is convex in V > 0 with its minimum at
        V^4 = c2 / (3 (c1 + c2 / (g^2 r^2))), so the best allowed speed is that one clipped
        to [v_min, min(v_max, sqrt(a_max r))]. Requires r >= v_min^2 / a_max.
        """
        r = np.asarray(radius, dtype=float)
        free = (self.c2 / (3 * (self.c1 + self.c2 / (self.g**2 * r**2)))) ** 0.25
        return np.clip(free, self.v_min, np.minimum(self.v_max, np.sqrt(self.a_max * r)))

    def terms(
        self, s: Setting, v, a, V_l, par: ParameterSet, energy: bool, speed_unit: float, accel_unit: float
    ) -> Terms:
        """(17) and, with ``energy``, (11b), (18) and the cone of c2/tau (1 + ||a||^2/g^2).

        ``V_l`` is V^l[n] of Sec. III-B, the tangent of ||v[n]||^2 at the expansion point
        (an affine expression of v whose coefficients are parameters); ``par`` takes any
        further parameters (none here).
        """
        N, u = s.N, speed_unit
        out = Terms(speed=_speed_floor(self.v_min, V_l, u))
        if not energy:
            return out
        tau = cp.Variable(N, name="tau", pos=True)
        out.energy["(11b)"] = [tau >= self.v_min / u]  # tau[n] >= v_min
        out.energy["(18)"] = [cp.square(tau) <= V_l]  # tau[n]^2 <= V^l[n]
        # c2/tau (1 + ||a||^2/g^2) = c2 ||(1, a/g)||^2 / tau <= c2 w[n]: one rotated cone per slot
        w = cp.Variable(N, name="w")
        ga = cp.hstack([np.ones((N, 1)), a / (self.g / accel_unit)])
        out.energy["E~"] = [cp.SOC(w + tau, cp.hstack([2 * ga, cp.reshape(w - tau, (N, 1), order="C")]), axis=1)]
        out.power = self.c1 * u**3 * cp.power(cp.norm(v, 2, axis=1), 3) + self.c2 / u * w  # W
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


@dataclass(frozen=True)
class RotaryWing(_Limits):
    """Zeng, Xu and Zhang's (2019) rotary-wing UAV: blade profile, induced and parasitic power.

    The defaults are their values: the powers in hover P0 = delta/8 rho s A Omega^3 R^3 and
    Pi = (1 + k) W^(3/2) / sqrt(2 rho A), and v0 = sqrt(W / (2 rho A)), for their W = 20 N,
    R = 0.4 m, Omega = 300 rad/s, delta = 0.012, k = 0.1.

    Attributes
    ----------
    v_min, v_max, a_max, mass : float
        As for :class:`FixedWing`; v_min >= 0 (0, the default: it may hover).
    blade_profile_power : float
        P0, the blade-profile power in hover (W), 79.86.
    induced_hover_power : float
        Pi, the induced power in hover (W), 88.63.
    tip_speed : float
        U_tip, the rotor blade's tip speed (m/s), 120.
    hover_induced_velocity : float
        v0, the mean rotor induced velocity in hover (m/s), 4.03.
    fuselage_drag_ratio, air_density, rotor_solidity, rotor_area : float
        d0 (0.6), rho (1.225 kg/m^3), s (0.05) and A (0.503 m^2) of the parasitic power
        1/2 d0 rho s A V^3.
    """

    v_min: float = 0.0
    v_max: float = 100.0
    a_max: float = 5.0
    mass: float = 0.0
    blade_profile_power: float = 79.86
    induced_hover_power: float = 88.63
    tip_speed: float = 120.0
    hover_induced_velocity: float = 4.03
    fuselage_drag_ratio: float = 0.6
    air_density: float = 1.225
    rotor_solidity: float = 0.05
    rotor_area: float = 0.503

    name = "rotary-wing"
    hovers = True

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            if f.name not in COMMON_FIELDS:
                short = SHORT_NAMES[f.name]
                label = f.name if short == f.name else f"{f.name} ({short})"
                x = fields.number(label, getattr(self, f.name), positive=True)
                object.__setattr__(self, f.name, x)
                fields.warn_if_atypical(label, x, key=short)
        self._check_limits(hovers=True)

    @property
    def parasitic_coefficient(self) -> float:
        """1/2 d0 rho s A of the parasitic power 1/2 d0 rho s A V^3 (kg/m)."""
        return 0.5 * self.fuselage_drag_ratio * self.air_density * self.rotor_solidity * self.rotor_area

    #: The power of level flight, as a legend writes it.
    power_label = r"$P(V)$"

    def power_terms(self, V) -> dict[str, np.ndarray]:
        """The blade-profile, induced and parasitic terms of :meth:`level_power`, for the figures (W)."""
        V = np.asarray(V, dtype=float)
        return {
            "blade profile": self.blade_profile_power * (1 + 3 * V**2 / self.tip_speed**2),
            "induced": self.induced_hover_power * induced_slack(V, self.hover_induced_velocity),
            "parasitic": self.parasitic_coefficient * V**3,
        }

    def level_power(self, V) -> np.ndarray:
        """P(V) of level flight at speed V (W), hovering included (V = 0)."""
        V = np.asarray(V, dtype=float)
        blade = self.blade_profile_power * (1 + 3 * V**2 / self.tip_speed**2)
        induced = self.induced_hover_power * induced_slack(V, self.hover_induced_velocity)
        return blade + induced + self.parasitic_coefficient * V**3

    def power(self, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """P(||v[n]||) per slot (W); no acceleration term, as in Zeng, Xu and Zhang."""
        return self.level_power(np.linalg.norm(v, axis=1))

    def _least(self, f) -> float:
        grid = np.linspace(self.v_min, self.v_max, 2001)
        k = int(np.argmin(f(grid)))
        lo, hi = grid[max(k - 1, 0)], grid[min(k + 1, grid.size - 1)]
        if hi <= lo:
            return float(grid[k])
        found = minimize_scalar(f, bounds=(lo, hi), method="bounded", options={"xatol": 1e-9})
        return float(found.x) if f(found.x) <= f(grid[k]) else float(grid[k])

    def max_endurance_speed(self) -> float:
        """The speed of least power P(V) in [v_min, v_max] (m/s), by a grid and a bounded search."""
        return self._least(self.level_power)

    def max_range_speed(self) -> float:
        """The speed of least energy per metre P(V) / V in [max(v_min, 0+), v_max] (m/s)."""
        return self._least(lambda V: self.level_power(np.maximum(V, 1e-9)) / np.maximum(V, 1e-9))

    def turn_power(self, V, radius) -> np.ndarray:
        """Power of a level turn at speed V (W): P(V), with no acceleration term in this model."""
        V = np.asarray(V, dtype=float)
        return self.level_power(V) + 0 * np.asarray(radius, dtype=float)

    def turn_speed(self, radius) -> np.ndarray:
        """The speed of least power on radius r within [v_min, min(v_max, sqrt(a_max r))] (P(V) is unimodal)."""
        r = np.asarray(radius, dtype=float)
        return np.clip(self.max_endurance_speed(), self.v_min, np.minimum(self.v_max, np.sqrt(self.a_max * r)))

    def terms(
        self, s: Setting, v, a, V_l, par: ParameterSet, energy: bool, speed_unit: float, accel_unit: float
    ) -> Terms:
        """(17) where v_min > 0 and, with ``energy``, the slack y with its bound and the power in W.

        ``V_l`` is the tangent of ||v[n]||^2 (as for :class:`FixedWing`); y_f, tight at the
        expansion point, is a parameter of ``par``.
        """
        N, u, v0 = s.N, speed_unit, self.hover_induced_velocity
        out = Terms(speed=_speed_floor(self.v_min, V_l, u))
        if not energy:
            return out
        y = cp.Variable(N, name="y", pos=True)  # y[n] >= 0
        y_f = par.add(lambda s, p: induced_slack(np.linalg.norm(p.v, axis=1), v0), N, nonneg=True, name="y_f")
        # 1 / y^2 <= y_f^2 + 2 y_f (y - y_f) + (||v_f||^2 + 2 v_f.(v - v_f)) / v0^2: slack_bound, with
        # y_f^2 + 2 y_f (y - y_f) = 2 y_f y - y_f^2 written affinely in the parameters
        y_f_sq = par.add(lambda s, p: induced_slack(np.linalg.norm(p.v, axis=1), v0) ** 2, N, name="y_f^2")
        out.energy["y"] = [cp.power(y, -2) <= 2 * cp.multiply(y_f, y) - y_f_sq + V_l / (v0 / u) ** 2]
        speed_sq = cp.sum(cp.square(v), axis=1) * u**2  # ||v||^2 in (m/s)^2
        parasitic = self.parasitic_coefficient * u**3 * cp.power(cp.norm(v, 2, axis=1), 3)
        P0 = self.blade_profile_power
        out.power = P0 + 3 * P0 / self.tip_speed**2 * speed_sq + self.induced_hover_power * y + parasitic  # W
        out.slack = y
        return out


#: Each aircraft by its name.
AIRCRAFT_TYPES: dict[str, type] = {"fixed-wing": FixedWing, "rotary-wing": RotaryWing}
#: The flat names (files, ``--set``, ``Scenario(...)`` shortcuts) of the fields whose own names are long.
SHORT_NAMES = {
    "blade_profile_power": "P0",
    "induced_hover_power": "Pi",
    "tip_speed": "U_tip",
    "hover_induced_velocity": "v0",
    "fuselage_drag_ratio": "d0",
    "air_density": "rho",
    "rotor_solidity": "solidity",
    "rotor_area": "rotor_area",
}
_FIELD_OF_SHORT = {short: name for name, short in SHORT_NAMES.items()}


def field_names(kind: type) -> dict[str, str]:
    """The flat names of ``kind``'s fields mapped to the fields (e.g. "P0" -> "blade_profile_power")."""
    return {SHORT_NAMES.get(f.name, f.name): f.name for f in dataclasses.fields(kind)}


#: Every flat name an aircraft's field may be given by, over both aircraft.
FLAT_NAMES = tuple(dict.fromkeys(n for kind in AIRCRAFT_TYPES.values() for n in field_names(kind)))


def aircraft_from(name_or_part: Any, old: Any = None, **flat: Any):
    """An aircraft from its name (or a part) and flat fields, e.g. ``aircraft_from("rotary-wing", v_max=30)``.

    ``old`` is the aircraft being replaced: its common fields (:data:`COMMON_FIELDS`) that
    differ from *its* defaults carry over to an aircraft of another kind, the rest (its
    v_min above all) come from the new kind's defaults.

    Raises
    ------
    ValueError
        For an unknown aircraft, or a field the aircraft does not have (naming which has it).
    """
    if isinstance(name_or_part, str):
        if name_or_part not in AIRCRAFT_TYPES:
            raise ValueError(f"aircraft must be one of {', '.join(map(repr, AIRCRAFT_NAMES))}, got {name_or_part!r}")
        kind, base = AIRCRAFT_TYPES[name_or_part], {}
    elif isinstance(name_or_part, tuple(AIRCRAFT_TYPES.values())):
        kind, base = (
            type(name_or_part),
            {f.name: getattr(name_or_part, f.name) for f in dataclasses.fields(name_or_part)},
        )
    else:
        raise ValueError(
            f"aircraft must be FixedWing(...), RotaryWing(...) or one of {', '.join(map(repr, AIRCRAFT_NAMES))}, "
            f"got {name_or_part!r}"
        )
    if old is not None and not base and type(old) is not kind:
        default = type(old)()
        base = {k: getattr(old, k) for k in COMMON_FIELDS if getattr(old, k) != getattr(default, k) and k != "v_min"}
    elif old is not None and not base:
        base = {f.name: getattr(old, f.name) for f in dataclasses.fields(old)}
    names = field_names(kind)
    for key, value in flat.items():
        if key not in names:
            owner = [n for n, k in AIRCRAFT_TYPES.items() if key in field_names(k)]
            raise ValueError(f"{key} is a field of the {' and '.join(owner)} aircraft, not of {kind.name!r}")
        base[names[key]] = value
    return kind(**base)

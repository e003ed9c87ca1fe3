"""The scenario of the paper: geometry, radio and UAV parameters, with validation.

A :class:`Scenario` is a frozen record in SI units whose defaults are the values of
Section IV of Wu, Yang, Guan and Wu (IEEE WCL 2021). Every field is checked when the
record is built, so a bad value fails here, with the field's name and what is allowed,
and never inside a solver.
"""

from __future__ import annotations

import dataclasses
import json
import math
import tomllib
import warnings
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .aircraft import AIRCRAFT_NAMES, DEFAULT_V_MIN
from .channel import environment

Point = tuple[float, float]

#: Side of the square in which Fig. 5 draws jammers: x in [-500, 500] m, y in [0, 1000] m.
JAMMER_SQUARE: tuple[tuple[float, float], tuple[float, float]] = ((-500.0, 500.0), (0.0, 1000.0))


def _point(name: str, value: Any) -> Point:
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair of numbers (x, y) in metres, got {value!r}") from None
    if arr.shape != (2,):
        raise ValueError(f"{name} must be a pair of numbers (x, y) in metres, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return (float(arr[0]), float(arr[1]))


def _number(name: str, value: Any, *, positive: bool = False, nonnegative: bool = False) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float, np.integer, np.floating)):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if positive and x <= 0:
        raise ValueError(f"{name} must be > 0, got {x:g}")
    if nonnegative and x < 0:
        raise ValueError(f"{name} must be >= 0, got {x:g}")
    return x


def _is_real(x: Any) -> bool:
    return not isinstance(x, bool) and isinstance(x, (int, float, np.integer, np.floating))


#: Values far outside the physical range, most likely a slip of units: (field, low, high, the likely slip).
#: Outside [low, high] :class:`Scenario` warns (UserWarning) and goes on; the paper has H = 100 m, 0.1 W.
UNIT_SLIPS: tuple[tuple[str, float, float, str], ...] = (
    ("H", 1.0, 20e3, "H is in metres: a height in km by mistake?"),
    ("P_s", 0.0, 10.0, "P_s is in watts: a value in dBm by mistake? (20 dBm = 0.1 W)"),
    ("P_m", 0.0, 10.0, "P_m is in watts: a value in dBm by mistake? (20 dBm = 0.1 W)"),
)


def _warn_units(s: Scenario) -> None:
    """Warn (naming the field and the likely slip) about values far outside :data:`UNIT_SLIPS`' ranges."""
    for name, low, high, slip in UNIT_SLIPS:
        values = s.jammer_powers if name == "P_m" else [getattr(s, name)]
        for x in values:
            if not low <= x <= high:
                warnings.warn(f"{name} = {x:g} is far outside [{low:g}, {high:g}]: {slip}", UserWarning, stacklevel=4)
                break


#: The position update of eqs. (1) and (3), q[n] = q[n-1] + v[n] dt + c a[n] dt^2, by its c:
#: as printed ("paper"), and constant acceleration a[n] over slot n from v[n-1] ("physical").
KINEMATICS: dict[str, float] = {"paper": 0.5, "physical": -0.5}


@dataclass(frozen=True)
class Scenario:
    """One instance of the trajectory design problem, in SI units.

    Defaults are the paper's Section IV values and its case 1 geometry and flight
    time (T = 150 s, one jammer at the origin). Positions are horizontal ground
    coordinates (x, y) in metres; the UAV flies at height ``H``.

    Attributes
    ----------
    T, dt : float
        Flight time and slot length in seconds; ``T`` must be a whole number of slots.
    H : float
        Flight altitude (m).
    source, start, end : (float, float)
        Ground source s, and the UAV's start and end points (below the UAV).
    jammers : tuple of (float, float)
        Ground positions of the M jammers (may be empty).
    P_s : float
        Source transmit power (W).
    P_m : float or tuple of float
        Jammer transmit power (W): one value for all jammers, or one per jammer.
    bandwidth : float
        B in Hz.
    noise_dbm_per_hz : float
        Noise power spectral density N0 in dBm/Hz (sigma^2 = N0 B).
    beta0_db : float
        Channel power gain at the reference distance of 1 m, in dB.
    v_max, v_min, a_max : float
        Speed limits (m/s) and maximum acceleration (m/s^2), eqs. (5)-(7). ``v_min``
        None (the default) takes the aircraft's: the paper's 3 m/s for "fixed-wing",
        0 (hovering) for "rotary-wing"; a fixed-wing UAV needs v_min > 0, a
        rotary-wing one v_min >= 0. The value is resolved when the scenario is built, so
        ``replace(aircraft=...)`` keeps it: give ``v_min`` too.
    c1, c2 : float
        Aerodynamic constants of the propulsion power model, eq. (9).
    g : float
        Gravitational acceleration (m/s^2).
    mass : float
        J of Delta_K = J/2 (||v[N]||^2 - ||v[1]||^2) in eq. (9), in kg. The paper gives
        no value; the default 0 makes Delta_K = 0, as in Zeng & Zhang's simulations
        (:ref:`erratum-delta-k`).
    v_start, v_end : (float, float) or None
        Fixed velocities of the first and last slot, v[1] and v[N] (m/s); None leaves
        them free, as in the paper.
    kinematics : {"paper", "physical"}
        The position update of eqs. (1) and (3). "paper" (the default, for the
        reproduction) is the printed q[n] = q[n-1] + v[n] dt + a[n] dt^2 / 2, which with
        (2) moves v[n-1] dt + 3/2 a[n] dt^2 per slot; "physical" is constant acceleration
        over the slot, q[n] = q[n-1] + v[n-1] dt + a[n] dt^2 / 2 (Zeng & Zhang 2017),
        i.e. q[n] = q[n-1] + v[n] dt - a[n] dt^2 / 2 (:ref:`erratum-kinematics`).
    jammer_radius : float or tuple of float
        Radius r_m (m) of the disk around each listed jammer position in which the jammer
        may really be: one value for all jammers, or one per jammer. 0 (the default) is
        the paper, positions known exactly; with r_m > 0 the EE designs defend against
        the worst point of each disk (beyond the paper, see ``ueejam.evaluate_worst_case``),
        under any ``channel``.
    channel : str
        The air-to-ground channel of every link (source and jammers): "free-space" (the
        default, the paper's beta0 / d^2) or one of Al-Hourani et al.'s (2014)
        probabilistic LoS/NLoS environments, "al-hourani-suburban", "al-hourani-urban",
        "al-hourani-dense-urban", "al-hourani-highrise", with the mean channel gain
        (:mod:`ueejam.channel`).
    aircraft : {"fixed-wing", "rotary-wing"}
        The propulsion power model (:mod:`ueejam.aircraft`): the paper's fixed-wing
        eq. (9) with ``c1``, ``c2`` (default), or Zeng, Xu and Zhang's (IEEE TWC 2019)
        rotary-wing model with the fields below (beyond the paper).
    P0, Pi : float
        Rotary-wing blade-profile and induced power in hover (W); 79.86 and 88.63 by
        default, Zeng, Xu and Zhang's values (P0 = delta/8 rho s A Omega^3 R^3,
        Pi = (1 + k) W^(3/2) / sqrt(2 rho A) for their W = 20 N, R = 0.4 m,
        Omega = 300 rad/s, delta = 0.012, k = 0.1).
    U_tip, v0 : float
        Rotor blade tip speed (m/s, 120) and mean rotor induced velocity in hover
        (m/s, 4.03 = sqrt(W / (2 rho A))).
    d0, rho, solidity, rotor_area : float
        Fuselage drag ratio d0 (0.6), air density rho (1.225 kg/m^3), rotor solidity s
        (0.05) and rotor disc area A (0.503 m^2) of the parasitic power 1/2 d0 rho s A V^3.
    """

    T: float = 150.0
    dt: float = 0.5
    H: float = 100.0
    source: Point = (0.0, 1000.0)
    start: Point = (-500.0, 0.0)
    end: Point = (500.0, 0.0)
    jammers: tuple[Point, ...] = ((0.0, 0.0),)
    P_s: float = 0.1
    P_m: float | tuple[float, ...] = 0.1
    bandwidth: float = 1e5
    noise_dbm_per_hz: float = -169.0
    beta0_db: float = -60.0
    v_max: float = 100.0
    v_min: float | None = None
    a_max: float = 5.0
    c1: float = 9.26e-4
    c2: float = 2250.0
    g: float = 9.8
    mass: float = 0.0
    v_start: Point | None = None
    v_end: Point | None = None
    kinematics: str = "paper"
    jammer_radius: float | tuple[float, ...] = 0.0
    channel: str = "free-space"
    aircraft: str = "fixed-wing"
    P0: float = 79.86
    Pi: float = 88.63
    U_tip: float = 120.0
    v0: float = 4.03
    d0: float = 0.6
    rho: float = 1.225
    solidity: float = 0.05
    rotor_area: float = 0.503

    def __post_init__(self) -> None:
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731 (frozen dataclass)
        if self.aircraft not in AIRCRAFT_NAMES:
            raise ValueError(f"aircraft must be one of {', '.join(map(repr, AIRCRAFT_NAMES))}, got {self.aircraft!r}")
        rotary = ("P0", "Pi", "U_tip", "v0", "d0", "rho", "solidity", "rotor_area")
        for name in ("T", "dt", "H", "P_s", "bandwidth", "v_max", "a_max", "c1", "c2", "g", *rotary):
            set_(name, _number(name, getattr(self, name), positive=True))
        if self.v_min is None:
            set_("v_min", DEFAULT_V_MIN[self.aircraft])
        hovers = self.aircraft == "rotary-wing"
        v_min = _number("v_min", self.v_min, nonnegative=hovers)
        if v_min <= 0 and not hovers:
            raise ValueError(f"v_min must be > 0 for a fixed-wing UAV (only a rotary-wing one hovers), got {v_min:g}")
        set_("v_min", v_min)
        for name in ("noise_dbm_per_hz", "beta0_db"):
            set_(name, _number(name, getattr(self, name)))
        set_("mass", _number("mass", self.mass, nonnegative=True))
        if self.kinematics not in KINEMATICS:
            raise ValueError(f"kinematics must be one of {', '.join(map(repr, KINEMATICS))}, got {self.kinematics!r}")
        environment(self.channel)  # ValueError naming the allowed channels
        for name in ("source", "start", "end"):
            set_(name, _point(name, getattr(self, name)))

        jammers = self.jammers
        if isinstance(jammers, np.ndarray):
            jammers = jammers.tolist()
        if jammers is None or isinstance(jammers, (str, bytes)) or not hasattr(jammers, "__len__"):
            raise ValueError(f"jammers must be a list of (x, y) points in metres, got {jammers!r}")
        if len(jammers) == 2 and all(_is_real(x) for x in jammers):  # one point without the outer list
            raise ValueError(
                f"jammers must be a list of (x, y) points in metres, got the single point {tuple(jammers)!r}: "
                f"for one jammer write jammers=[{tuple(jammers)!r}]"
            )
        set_("jammers", tuple(_point(f"jammers[{i}]", j) for i, j in enumerate(jammers)))
        M = len(self.jammers)

        if isinstance(self.P_m, (list, tuple, np.ndarray)):
            if len(self.P_m) != M:
                raise ValueError(f"P_m must be one power or one per jammer ({M} values), got {len(self.P_m)}")
            set_("P_m", tuple(_number(f"P_m[{i}]", p, positive=True) for i, p in enumerate(self.P_m)))
        else:
            set_("P_m", _number("P_m", self.P_m, positive=True))
        if isinstance(self.jammer_radius, (list, tuple, np.ndarray)):
            if len(self.jammer_radius) != M:
                raise ValueError(
                    f"jammer_radius must be one radius or one per jammer ({M} values), got {len(self.jammer_radius)}"
                )
            set_(
                "jammer_radius",
                tuple(_number(f"jammer_radius[{i}]", r, nonnegative=True) for i, r in enumerate(self.jammer_radius)),
            )
        else:
            set_("jammer_radius", _number("jammer_radius", self.jammer_radius, nonnegative=True))

        _warn_units(self)

        N = self.T / self.dt
        if abs(N - round(N)) > 1e-9 * max(1.0, N) or round(N) < 2:
            raise ValueError(
                f"T must be a whole number (at least 2) of slots of dt: T/dt = {self.T:g}/{self.dt:g} = {N:g}"
            )
        if self.v_min >= self.v_max:
            raise ValueError(f"v_min must be < v_max, got v_min={self.v_min:g} >= v_max={self.v_max:g}")

        for name in ("v_start", "v_end"):
            value = getattr(self, name)
            if value is not None:
                p = _point(name, value)
                speed = math.hypot(*p)
                if not self.v_min <= speed <= self.v_max:
                    raise ValueError(
                        f"{name} must have a speed in [v_min, v_max] = [{self.v_min:g}, {self.v_max:g}] m/s, "
                        f"got {speed:g} m/s"
                    )
                set_(name, p)

        distance = math.dist(self.start, self.end)
        if distance > self.v_max * self.T * (1 + 1e-12):
            raise ValueError(
                f"T is too short: start and end are {distance:g} m apart, more than v_max * T = "
                f"{self.v_max:g} * {self.T:g} = {self.v_max * self.T:g} m; T must be >= {distance / self.v_max:g} s"
            )

    # ----------------------------------------------------------------- derived values
    @property
    def accel_term(self) -> float:
        """c of the position update q[n] = q[n-1] + v[n] dt + c a[n] dt^2 of eqs. (1) and (3)."""
        return KINEMATICS[self.kinematics]

    @property
    def N(self) -> int:
        """Number of time slots, T / dt."""
        return int(round(self.T / self.dt))

    @property
    def M(self) -> int:
        """Number of jammers."""
        return len(self.jammers)

    @property
    def noise_power(self) -> float:
        """sigma^2 = N0 B in watts (-119 dBm for the paper's values)."""
        return 10 ** ((self.noise_dbm_per_hz - 30) / 10) * self.bandwidth

    @property
    def beta0(self) -> float:
        """Reference channel gain beta0 as a linear ratio."""
        return 10 ** (self.beta0_db / 10)

    @property
    def jammer_powers(self) -> np.ndarray:
        """P_m of each jammer as an array of length M (W)."""
        if isinstance(self.P_m, tuple):
            return np.array(self.P_m, dtype=float)
        return np.full(self.M, self.P_m, dtype=float)

    @property
    def jammer_array(self) -> np.ndarray:
        """Jammer positions as an (M, 2) array (m)."""
        return np.array(self.jammers, dtype=float).reshape(self.M, 2)

    @property
    def jammer_radii(self) -> np.ndarray:
        """r_m of each jammer's position-error disk as an array of length M (m)."""
        if isinstance(self.jammer_radius, tuple):
            return np.array(self.jammer_radius, dtype=float)
        return np.full(self.M, self.jammer_radius, dtype=float)

    # ----------------------------------------------------------------- variants and I/O
    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields changed (validated like a new scenario).

        New ``jammers`` keep the per-jammer ``P_m`` and ``jammer_radius`` (jammer m keeps its
        power and radius) when their number is unchanged; when it changes, per-jammer values
        must be given with them (ValueError saying so).
        """
        if "jammers" in changes:
            try:
                count = len(changes["jammers"])
            except TypeError:
                count = None  # not a list: the check of the new scenario says what is wrong
            for name in ("P_m", "jammer_radius"):
                if name not in changes and isinstance(getattr(self, name), tuple) and count != self.M:
                    raise ValueError(
                        f"{name} has one value per jammer ({self.M} values) and the new jammers are {count}: "
                        f"give {name} together with the new jammers, e.g. replace(jammers=..., {name}=[...])"
                    )
        return dataclasses.replace(self, **changes)

    def without_jammers(self) -> Scenario:
        """The same scenario with no jammers (the "Max EE without jamming" design problem).

        With no jammer, their power and radii play no part: ``P_m`` and ``jammer_radius``
        take their defaults, so scenarios that differ only in those share this design.
        """
        return dataclasses.replace(self, jammers=(), P_m=Scenario.P_m, jammer_radius=Scenario.jammer_radius)

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form (lists and floats), the inverse of ``Scenario(**d)``."""
        out: dict[str, Any] = {}
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if isinstance(value, tuple):
                value = [list(v) if isinstance(v, tuple) else v for v in value]
            out[f.name] = value
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Scenario:
        """Build from a mapping, rejecting unknown keys by name."""
        allowed = [f.name for f in dataclasses.fields(cls)]
        unknown = sorted(set(data) - set(allowed))
        if unknown:
            raise ValueError(f"unknown scenario field(s) {', '.join(unknown)}; allowed: {', '.join(allowed)}")
        return cls(**data)

    @classmethod
    def from_file(cls, path: str | Path) -> Scenario:
        """Read a scenario from a TOML (``.toml``) or JSON (``.json``) file.

        Keys are the field names; missing keys take the paper's defaults and unknown
        keys are an error. Points are written as two-element arrays, e.g.
        ``jammers = [[0, 0], [500, 500]]``.
        """
        path = Path(path)
        text = path.read_text()
        if path.suffix.lower() == ".toml":
            data = tomllib.loads(text)
        elif path.suffix.lower() == ".json":
            data = json.loads(text)
        else:
            raise ValueError(f"scenario file must end in .toml or .json, got {path.name!r}")
        if not isinstance(data, dict):
            raise ValueError(f"{path.name}: the scenario must be a table of fields")
        return cls.from_dict(data)


#: Table I's four cases (Section IV), with their flight times and jammer positions.
PAPER_CASES: dict[int, dict[str, Any]] = {
    1: dict(T=150.0, jammers=((0.0, 0.0),)),
    2: dict(T=200.0, jammers=((0.0, 0.0),)),
    3: dict(T=200.0, jammers=((0.0, 0.0), (500.0, 500.0))),
    4: dict(T=200.0, jammers=((0.0, 0.0), (500.0, 500.0), (300.0, 800.0))),
}


def paper_case(k: int, **overrides: Any) -> Scenario:
    """Table I's case ``k`` (1..4), with the paper's Section IV parameters.

    Keyword arguments override fields, e.g. ``paper_case(2, dt=2.0)``.
    """
    if k not in PAPER_CASES:
        raise ValueError(f"case must be one of 1, 2, 3, 4 (Table I), got {k!r}")
    return Scenario(**{**PAPER_CASES[k], **overrides})

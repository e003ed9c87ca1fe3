"""The scenario of the paper, composed of parts: geometry and radio, aircraft, channel, jammers, constraints.

A :class:`Scenario` is a frozen record in SI units whose defaults are the values of
Section IV of Wu, Yang, Guan and Wu (IEEE WCL 2021). Its own fields are the mission (the
flight time and slots, the height, the source, start and end points, the boundary
velocities, the kinematics) and the source's radio; the rest is parts
(:mod:`ueejam.parts`), each owning its parameters, defaults and checks: the aircraft
(:mod:`ueejam.aircraft`), the channel (:mod:`ueejam.channel`), the jammers
(:mod:`ueejam.jammers`) and extra constraints (:mod:`ueejam.constraints`). Every value
is checked when the record is built, so a bad value fails here, with the field's name
and what is allowed, and never inside a solver; a value outside its typical range
(:data:`ueejam.fields.TYPICAL_RANGES`) warns once, naming the likely slip.

Parts may be given by name and flat fields, the form files, the command line and
:meth:`Scenario.replace` use: ``Scenario(aircraft="rotary-wing", v_max=30)``,
``Scenario(channel="al-hourani-urban")``, ``Scenario(jammers=[(0, 0)], P_m=0.2)``.
"""

from __future__ import annotations

import dataclasses
import json
import math
import tomllib
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from . import fields
from .aircraft import FLAT_NAMES as AIRCRAFT_FIELDS
from .aircraft import FixedWing, RotaryWing, aircraft_from
from .channel import AlHourani, FreeSpace, channel_from
from .constraints import NoFlyZone, constraint_from
from .jammers import DEFAULT_POWER, Jammers

Point = fields.Point

#: Side of the square in which Fig. 5 draws jammers: x in [-500, 500] m, y in [0, 1000] m.
JAMMER_SQUARE: tuple[tuple[float, float], tuple[float, float]] = ((-500.0, 500.0), (0.0, 1000.0))

#: The position update of eqs. (1) and (3), q[n] = q[n-1] + v[n] dt + c a[n] dt^2, by its c:
#: as printed ("paper"), and constant acceleration a[n] over slot n from v[n-1] ("physical").
KINEMATICS: dict[str, float] = {"paper": 0.5, "physical": -0.5}

#: The flat names of the jammers' fields beside ``jammers`` (the positions).
JAMMER_FIELDS = ("P_m", "jammer_radius")


@dataclass(frozen=True, init=False)
class Scenario:
    """One instance of the trajectory design problem, in SI units, composed of parts.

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
    jammers : Jammers
        The M jammers (:class:`ueejam.jammers.Jammers`): positions, powers P_m (W) and the
        radius r_m (m) of each position's uncertainty; given as a part or as a list of
        (x, y) points with the shortcuts ``P_m`` and ``jammer_radius``.
    P_s : float
        Source transmit power (W).
    bandwidth : float
        B in Hz.
    noise_dbm_per_hz : float
        Noise power spectral density N0 in dBm/Hz (sigma^2 = N0 B).
    beta0_db : float
        Channel power gain at the reference distance of 1 m, in dB.
    aircraft : FixedWing or RotaryWing
        The UAV (:mod:`ueejam.aircraft`): its limits v_min, v_max, a_max (eqs. (5)-(7)),
        its mass and its propulsion power: the paper's fixed-wing eq. (9) (default), or
        Zeng, Xu and Zhang's (IEEE TWC 2019) rotary-wing model (beyond the paper). Given as
        a part, or as "fixed-wing" / "rotary-wing" with its fields as shortcuts
        (``v_min``, ``c1``, ``P0``, ...; :data:`ueejam.aircraft.FLAT_NAMES`).
    channel : FreeSpace or AlHourani
        The air-to-ground channel of every link (:mod:`ueejam.channel`): free space (the
        paper's beta0 / d^2, default) or Al-Hourani et al.'s (2014) LoS/NLoS mean gain in
        one environment; or its name ("free-space", "al-hourani-urban", ...).
    constraints : tuple
        Extra constraints on the trajectory (:mod:`ueejam.constraints`, e.g. ``NoFlyZone``).
    v_start, v_end : (float, float) or None
        Fixed velocities of the first and last slot, v[1] and v[N] (m/s); None leaves
        them free, as in the paper.
    free_end_velocities : bool
        With a mass > 0, free v[1] and v[N] let a design harvest kinetic energy (Delta_K < 0
        in eq. (9)), so they are refused unless this is True (the paper's free ones, by
        name). Without a mass it plays no part.
    kinematics : {"paper", "physical"}
        The position update of eqs. (1) and (3). "paper" (the default, for the
        reproduction) is the printed q[n] = q[n-1] + v[n] dt + a[n] dt^2 / 2, which with
        (2) moves v[n-1] dt + 3/2 a[n] dt^2 per slot; "physical" is constant acceleration
        over the slot, q[n] = q[n-1] + v[n-1] dt + a[n] dt^2 / 2 (Zeng & Zhang 2017),
        i.e. q[n] = q[n-1] + v[n] dt - a[n] dt^2 / 2 (:ref:`erratum-kinematics`).
    """

    T: float
    dt: float
    H: float
    source: Point
    start: Point
    end: Point
    jammers: Jammers
    P_s: float
    bandwidth: float
    noise_dbm_per_hz: float
    beta0_db: float
    aircraft: FixedWing | RotaryWing
    channel: FreeSpace | AlHourani
    constraints: tuple[NoFlyZone, ...]
    v_start: Point | None
    v_end: Point | None
    free_end_velocities: bool
    kinematics: str

    def __init__(
        self,
        T: float = 150.0,
        dt: float = 0.5,
        H: float = 100.0,
        source: Point = (0.0, 1000.0),
        start: Point = (-500.0, 0.0),
        end: Point = (500.0, 0.0),
        jammers: Any = ((0.0, 0.0),),
        P_s: float = 0.1,
        bandwidth: float = 1e5,
        noise_dbm_per_hz: float = -169.0,
        beta0_db: float = -60.0,
        aircraft: Any = "fixed-wing",
        channel: Any = "free-space",
        constraints: Any = (),
        v_start: Point | None = None,
        v_end: Point | None = None,
        free_end_velocities: bool = False,
        kinematics: str = "paper",
        **shortcuts: Any,
    ) -> None:
        unknown = sorted(set(shortcuts) - set(AIRCRAFT_FIELDS) - set(JAMMER_FIELDS))
        if unknown:
            raise ValueError(f"unknown scenario field(s) {', '.join(unknown)}; allowed: {', '.join(setting_names())}")
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731 (frozen dataclass)
        for name, value in (("T", T), ("dt", dt), ("H", H), ("P_s", P_s), ("bandwidth", bandwidth)):
            set_(name, fields.number(name, value, positive=True))
        set_("noise_dbm_per_hz", fields.number("noise_dbm_per_hz", noise_dbm_per_hz))
        set_("beta0_db", fields.number("beta0_db", beta0_db))
        for name in ("source", "start", "end"):
            set_(name, fields.point(name, locals()[name]))
        air = {k: v for k, v in shortcuts.items() if k in AIRCRAFT_FIELDS}
        set_(
            "aircraft",
            aircraft if isinstance(aircraft, (FixedWing, RotaryWing)) and not air else aircraft_from(aircraft, **air),
        )
        set_("channel", channel_from(channel))
        set_("jammers", _jammers(jammers, **{k: v for k, v in shortcuts.items() if k in JAMMER_FIELDS}))
        if isinstance(constraints, (str, bytes, dict)) or not hasattr(constraints, "__iter__"):
            raise ValueError(f"constraints must be a list of constraint parts (e.g. NoFlyZone), got {constraints!r}")
        set_("constraints", tuple(constraint_from(c) for c in constraints))
        if kinematics not in KINEMATICS:
            raise ValueError(f"kinematics must be one of {', '.join(map(repr, KINEMATICS))}, got {kinematics!r}")
        set_("kinematics", kinematics)
        if not isinstance(free_end_velocities, bool):
            raise ValueError(f"free_end_velocities must be True or False, got {free_end_velocities!r}")
        set_("free_end_velocities", free_end_velocities)
        for name, value in (("v_start", v_start), ("v_end", v_end)):
            set_(name, None if value is None else fields.point(name, value))
        for name in ("T", "dt", "H", "P_s", "bandwidth", "noise_dbm_per_hz", "beta0_db"):
            fields.warn_if_atypical(name, getattr(self, name))
        self._check()

    def _check(self) -> None:
        """What no one part can check alone: the slots, the boundary velocities, the reach, the mass."""
        N = self.T / self.dt
        if abs(N - round(N)) > 1e-9 * max(1.0, N) or round(N) < 2:
            raise ValueError(
                f"T must be a whole number (at least 2) of slots of dt: T/dt = {self.T:g}/{self.dt:g} = {N:g}"
            )
        for name in ("v_start", "v_end"):
            value = getattr(self, name)
            if value is not None and not self.v_min <= math.hypot(*value) <= self.v_max:
                raise ValueError(
                    f"{name} must have a speed in [v_min, v_max] = [{self.v_min:g}, {self.v_max:g}] m/s, "
                    f"got {math.hypot(*value):g} m/s"
                )
        distance = math.dist(self.start, self.end)
        if distance > self.v_max * self.T * (1 + 1e-12):
            raise ValueError(
                f"T is too short: start and end are {distance:g} m apart, more than v_max * T = "
                f"{self.v_max:g} * {self.T:g} = {self.v_max * self.T:g} m; T must be >= {distance / self.v_max:g} s"
            )
        free = [name for name in ("v_start", "v_end") if getattr(self, name) is None]
        if self.mass > 0 and free and not self.free_end_velocities:
            raise ValueError(
                f"mass = {self.mass:g} kg with free {' and '.join(free)}: the design can start fast and end slow and "
                f"harvest the kinetic energy (Delta_K < 0 in eq. (9)), which the paper's EE counts as saved "
                f"propulsion energy. Fix the boundary velocities, e.g. v_start=(30, 0), v_end=(30, 0) (m/s), "
                f"or opt in to the paper's free ones with free_end_velocities=True"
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

    # the aircraft's limits and mass, which every aircraft has
    @property
    def v_min(self) -> float:
        """The aircraft's least speed (m/s), eq. (7)."""
        return self.aircraft.v_min

    @property
    def v_max(self) -> float:
        """The aircraft's greatest speed (m/s), eq. (6)."""
        return self.aircraft.v_max

    @property
    def a_max(self) -> float:
        """The aircraft's greatest acceleration (m/s^2), eq. (5)."""
        return self.aircraft.a_max

    @property
    def mass(self) -> float:
        """The aircraft's mass J of Delta_K in eq. (9) (kg)."""
        return self.aircraft.mass

    # the jammers' data as arrays
    @property
    def P_m(self) -> float | tuple[float, ...]:
        """The jammers' power as given: one value, or one per jammer (W)."""
        return self.jammers.powers

    @property
    def jammer_radius(self) -> float | tuple[float, ...]:
        """The jammers' uncertainty radius as given: one value, or one per jammer (m)."""
        return self.jammers.radius

    @property
    def jammer_powers(self) -> np.ndarray:
        """P_m of each jammer as an array of length M (W)."""
        return self.jammers.power_array

    @property
    def jammer_array(self) -> np.ndarray:
        """Jammer positions as an (M, 2) array (m)."""
        return self.jammers.array

    @property
    def jammer_radii(self) -> np.ndarray:
        """r_m of each jammer's position-error disk as an array of length M (m)."""
        return self.jammers.radii

    # ----------------------------------------------------------------- variants and I/O
    def replace(self, **changes: Any) -> Scenario:
        """A copy with some fields changed (validated like a new scenario), shortcuts included.

        ``replace(v_max=30)`` changes the aircraft's field; ``replace(aircraft="rotary-wing")``
        takes the new aircraft's defaults (its v_min of 0 above all) and keeps the limits
        this one changed from its own defaults. New ``jammers`` keep the per-jammer ``P_m``
        and ``jammer_radius`` (jammer m keeps its power and radius) when their number is
        unchanged; when it changes, per-jammer values must be given with them (ValueError
        saying so).
        """
        unknown = sorted(set(changes) - set(setting_names()))
        if unknown:
            raise ValueError(f"unknown scenario field(s) {', '.join(unknown)}; allowed: {', '.join(setting_names())}")
        own = {f.name: getattr(self, f.name) for f in dataclasses.fields(self)}
        air = {k: changes.pop(k) for k in list(changes) if k in AIRCRAFT_FIELDS}
        if "aircraft" in changes or air:
            own["aircraft"] = aircraft_from(changes.pop("aircraft", self.aircraft), old=self.aircraft, **air)
        jam = {k: changes.pop(k) for k in list(changes) if k in JAMMER_FIELDS}
        if "jammers" in changes or jam:
            own["jammers"] = _jammers(changes.pop("jammers", self.jammers), old=self.jammers, **jam)
        return Scenario(**{**own, **changes})

    def without_jammers(self) -> Scenario:
        """The same scenario with no jammers (the "Max EE without jamming" design problem).

        With no jammer, their power and radii play no part: they take their defaults, so
        scenarios that differ only in those share this design.
        """
        return self.replace(jammers=Jammers(()))

    def to_dict(self) -> dict[str, Any]:
        """Plain-data form, the inverse of ``Scenario(**d)``: the mission's fields, and each part's differences.

        A part writes its name and only the fields that differ from its own defaults, so a
        file read with another aircraft (``--set aircraft=rotary-wing``) takes that
        aircraft's defaults.
        """
        out: dict[str, Any] = {}
        for name in ("T", "dt", "H", "source", "start", "end", "P_s", "bandwidth", "noise_dbm_per_hz", "beta0_db"):
            value = getattr(self, name)
            out[name] = list(value) if isinstance(value, tuple) else value
        for part in (self.aircraft, self.channel, self.jammers):
            out.update(part.shortcuts())
        if self.constraints:
            out["constraints"] = [c.shortcuts() for c in self.constraints]
        for name in ("v_start", "v_end"):
            if getattr(self, name) is not None:
                out[name] = list(getattr(self, name))
        if self.free_end_velocities:
            out["free_end_velocities"] = True
        out["kinematics"] = self.kinematics
        return out

    @classmethod
    def from_dict(cls, data: dict[str, Any]) -> Scenario:
        """Build from a mapping, rejecting unknown keys by name."""
        unknown = sorted(set(data) - set(setting_names()))
        if unknown:
            raise ValueError(f"unknown scenario field(s) {', '.join(unknown)}; allowed: {', '.join(setting_names())}")
        return cls(**data)

    @classmethod
    def from_file(cls, path: str | Path) -> Scenario:
        """Read a scenario from a TOML (``.toml``) or JSON (``.json``) file.

        Keys are the field names and the parts' shortcuts; missing keys take the paper's
        defaults and unknown keys are an error. Points are written as two-element arrays,
        e.g. ``jammers = [[0, 0], [500, 500]]``; constraints as tables,
        ``constraints = [{kind = "no-fly-zone", center = [-250, 500], radius = 150}]``.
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


def setting_names() -> tuple[str, ...]:
    """Every name ``Scenario(...)``, ``replace``, files and ``--set`` accept: the fields and the parts' shortcuts."""
    own = tuple(f.name for f in dataclasses.fields(Scenario))
    return own + tuple(n for n in (*AIRCRAFT_FIELDS, *JAMMER_FIELDS) if n not in own)


def _jammers(value: Any, old: Jammers | None = None, **flat: Any) -> Jammers:
    """The jammers part from a part or a list of points, with the shortcuts ``P_m`` and ``jammer_radius``.

    ``old`` (in :meth:`Scenario.replace`) gives the powers and radii that are not given: kept
    per jammer when the number of jammers is unchanged (:meth:`Jammers.moved`).
    """
    if isinstance(value, Jammers):
        base = value
    elif old is None:
        base = Jammers(value)
    else:  # the old powers and radii that are not given anew, kept per jammer when the count is unchanged
        powers = DEFAULT_POWER if "P_m" in flat else old.powers
        radius = 0.0 if "jammer_radius" in flat else old.radius
        base = Jammers(old.positions, powers, radius).moved(value)
    return Jammers(base.positions, flat.get("P_m", base.powers), flat.get("jammer_radius", base.radius))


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

"""The interfaces of the model's parts, stated once: what a scenario is made of, and what each part offers.

A :class:`ueejam.Scenario` is composed of parts, each a frozen dataclass that owns its
parameters, their defaults and their checks:

- an **aircraft** (:mod:`ueejam.aircraft`: ``FixedWing``, ``RotaryWing``): its limits and
  propulsion power, in numpy and as its terms of the subproblem (25);
- a **channel** (:mod:`ueejam.channel`: ``FreeSpace``, ``AlHourani``): the inverse gain of
  a link and its bounds (13) and (23);
- the **jammers** (:mod:`ueejam.jammers`: ``Jammers``): positions, powers, the radius of
  each position's uncertainty, and their terms (19)-(23);
- extra **constraints** (:mod:`ueejam.constraints`: ``NoFlyZone``): a restriction of their
  own in (25), a residual in :func:`ueejam.evaluate`, a drawing, and a repair of a start;
- the **objective** of a solve (:mod:`ueejam.objectives`: ``MaxEE``, ``MaxThroughput``,
  ``LeastEnergy``), given to :func:`ueejam.solve`.

Every part offers a numpy side (what :mod:`ueejam.model` evaluates) and a cvxpy side
(its terms of (25), declared with their parameters so the subproblem stays DPP,
:mod:`ueejam.dpp`). The subproblem iterates over the parts; nothing outside a part
branches on which part it is. The protocols below are the contract a new part meets.

A part reads the rest of the scenario through :class:`Setting`, the attributes every
scenario has; this module imports nothing of the package above :mod:`ueejam.dpp`.
"""

from __future__ import annotations

from typing import Any, Protocol, runtime_checkable

import numpy as np

from .dpp import ParameterSet


class Setting(Protocol):
    """What a part may read of the scenario it is in (``ueejam.Scenario`` has all of it)."""

    T: float
    dt: float
    H: float
    source: tuple[float, float]
    start: tuple[float, float]
    end: tuple[float, float]
    P_s: float
    bandwidth: float

    @property
    def N(self) -> int: ...
    @property
    def M(self) -> int: ...
    @property
    def beta0(self) -> float: ...
    @property
    def noise_power(self) -> float: ...
    @property
    def v_max(self) -> float: ...
    @property
    def a_max(self) -> float: ...
    @property
    def aircraft(self) -> Aircraft: ...
    @property
    def channel(self) -> Channel: ...


@runtime_checkable
class Part(Protocol):
    """Every part: a name for files and the command line, and its fields that differ from its defaults."""

    name: str

    def shortcuts(self) -> dict[str, Any]:
        """The part's fields that differ from its defaults, by the flat names files and ``--set`` use."""
        ...


@runtime_checkable
class Aircraft(Part, Protocol):
    """An aircraft: its speed and acceleration limits, mass, and propulsion power."""

    hovers: bool
    v_min: float
    v_max: float
    a_max: float
    mass: float

    def power(self, v: np.ndarray, a: np.ndarray) -> np.ndarray:
        """Propulsion power per slot (W) for velocities and accelerations of shape (N, 2)."""
        ...

    def level_power(self, V) -> np.ndarray:
        """Power of level, unaccelerated flight at speeds V (W)."""
        ...

    def power_terms(self, V) -> dict[str, np.ndarray]:
        """The terms of the level-flight power by name, for the figures (W)."""
        ...

    def turn_power(self, V, radius) -> np.ndarray:
        """Power of a level turn at speed V on radius r (W), for the circular starts."""
        ...

    def turn_speed(self, radius) -> np.ndarray:
        """The speed of least turn power on radius r within the limits (m/s)."""
        ...

    def max_endurance_speed(self) -> float:
        """The speed of least power in [v_min, v_max] (m/s)."""
        ...

    def max_range_speed(self) -> float:
        """The speed of least energy per metre in [v_min, v_max] (m/s)."""
        ...

    def terms(self, s: Setting, v, a, V_l, par: ParameterSet, energy: bool, speed_unit: float, accel_unit: float):
        """Its terms of (25): ``ueejam.aircraft.Terms`` (the speed floor; with ``energy`` the power bound)."""
        ...


@runtime_checkable
class Channel(Part, Protocol):
    """An air-to-ground channel: the inverse gain D(rho) = beta0 / g, increasing in rho."""

    def inverse_gain(self, rho, H: float) -> np.ndarray:
        """D(rho) in m^2 at squared horizontal distances rho (m^2) and height H (m)."""
        ...

    def psi_slope(self, rho, H: float) -> np.ndarray:
        """1 / D'(rho), finite everywhere."""
        ...

    def source_terms(self, s: Setting, par: ParameterSet, q, l, ell: float, bound_height: bool) -> list:
        """(13) on the scaled variables."""
        ...

    def jammer_terms(self, s: Setting, par: ParameterSet, rho_l, delta, ell: float, bound_height: bool) -> list:
        """(23) on the scaled variables, from an affine lower bound ``rho_l`` of each jammer's distance."""
        ...


@runtime_checkable
class Constraint(Part, Protocol):
    """An extra constraint on the trajectory, beyond (1)-(7)."""

    label: str

    def terms(self, s: Setting, par: ParameterSet, q, ell: float) -> list:
        """Its convex restriction in (25) around the expansion point, on q in units of ``ell``."""
        ...

    def residual(self, s: Setting, q: np.ndarray) -> float:
        """Its relative violation by the positions q (m), shape (N, 2); 0 when satisfied."""
        ...

    def repair(self, s: Setting, q: np.ndarray, scale: float = 1.0) -> np.ndarray | None:
        """Reference positions near q that satisfy it with ``scale`` times its margin (for a start), or None."""
        ...

    def draw(self, ax) -> None:
        """Draw it on a matplotlib axis of the (x, y) plane."""
        ...

"""Checks of a part's fields, and the typical range of every physical field, defined once.

Each model part (the scenario, an aircraft, a channel, the jammers, an extra constraint)
validates its own fields with these helpers, so a bad value fails when the part is
built, with the field's name and what is allowed, and never inside a solver.

:data:`TYPICAL_RANGES` is the one table of what each physical field usually is (the
book's contributor page prints it). A value outside its range is allowed, since a
study may need it, but it is most likely a slip of units, so :func:`warn_if_atypical`
warns once per field and value in a process, naming the likely slip.
"""

from __future__ import annotations

import math
import warnings
from typing import Any, NamedTuple

import numpy as np

Point = tuple[float, float]


def is_real(x: Any) -> bool:
    """True for a real number (bool excluded)."""
    return not isinstance(x, bool) and isinstance(x, (int, float, np.integer, np.floating))


def number(name: str, value: Any, *, positive: bool = False, nonnegative: bool = False) -> float:
    """``value`` as a finite float; ValueError naming ``name`` and the allowed range otherwise."""
    if not is_real(value):
        raise ValueError(f"{name} must be a real number, got {value!r}")
    x = float(value)
    if not math.isfinite(x):
        raise ValueError(f"{name} must be finite, got {value!r}")
    if positive and x <= 0:
        raise ValueError(f"{name} must be > 0, got {x:g}")
    if nonnegative and x < 0:
        raise ValueError(f"{name} must be >= 0, got {x:g}")
    return x


def point(name: str, value: Any) -> Point:
    """``value`` as a finite pair (x, y) in metres; ValueError naming ``name`` otherwise."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a pair of numbers (x, y) in metres, got {value!r}") from None
    if arr.shape != (2,):
        raise ValueError(f"{name} must be a pair of numbers (x, y) in metres, got shape {arr.shape}")
    if not np.all(np.isfinite(arr)):
        raise ValueError(f"{name} must be finite, got {value!r}")
    return (float(arr[0]), float(arr[1]))


def per_item(name: str, value: Any, count: int, *, kind: str, what: str, **checks: bool) -> float | tuple[float, ...]:
    """One number, or one per item (``count`` of them) as a tuple; ValueError naming ``name`` otherwise.

    ``kind`` is what one value is ("power"), ``what`` what the items are ("jammer").
    """
    if isinstance(value, (list, tuple, np.ndarray)):
        if len(value) != count:
            raise ValueError(f"{name} must be one {kind} or one per {what} ({count} values), got {len(value)}")
        return tuple(number(f"{name}[{i}]", x, **checks) for i, x in enumerate(value))
    return number(name, value, **checks)


class TypicalRange(NamedTuple):
    """What a physical field usually is, its unit, and the slip a value outside it most likely is."""

    low: float
    high: float
    unit: str
    slip: str


#: The typical range of every physical field, by the name files and the command line use. A value
#: outside warns once (:func:`warn_if_atypical`); the paper's values are inside every range.
TYPICAL_RANGES: dict[str, TypicalRange] = {
    "T": TypicalRange(1.0, 1e5, "s", "T is in seconds: a flight time in minutes or hours by mistake?"),
    "dt": TypicalRange(0.01, 60.0, "s", "dt is in seconds: a slot length in minutes or milliseconds by mistake?"),
    "H": TypicalRange(1.0, 20e3, "m", "H is in metres: a height in km by mistake?"),
    "P_s": TypicalRange(0.0, 10.0, "W", "P_s is in watts: a value in dBm by mistake? (20 dBm = 0.1 W)"),
    "P_m": TypicalRange(0.0, 10.0, "W", "P_m is in watts: a value in dBm by mistake? (20 dBm = 0.1 W)"),
    "bandwidth": TypicalRange(1e3, 1e10, "Hz", "bandwidth is in Hz: a value in kHz or MHz by mistake?"),
    "noise_dbm_per_hz": TypicalRange(
        -200.0,
        -140.0,
        "dBm/Hz",
        "noise_dbm_per_hz is a density (dBm per Hz, -174 at room temperature): the total noise power "
        "N0 B in dBm by mistake?",
    ),
    "beta0_db": TypicalRange(
        -100.0, -20.0, "dB", "beta0_db is the gain at 1 m in dB (the paper's -60): its sign lost, or a linear value?"
    ),
    "v_max": TypicalRange(1.0, 400.0, "m/s", "v_max is in m/s: a speed in km/h by mistake?"),
    "v_min": TypicalRange(0.0, 100.0, "m/s", "v_min is in m/s: a speed in km/h by mistake?"),
    "a_max": TypicalRange(0.1, 100.0, "m/s^2", "a_max is in m/s^2: a value in g by mistake, or km/h per s?"),
    "mass": TypicalRange(0.0, 1e3, "kg", "mass is in kg: a value in grams by mistake?"),
    "c1": TypicalRange(1e-6, 1e-1, "kg/m", "c1 is about 1e-4 to 1e-3 (the paper's 9.26e-4): a power of ten lost?"),
    "c2": TypicalRange(10.0, 1e5, "kg m^3/s^4", "c2 is about 1e3 (the paper's 2250): a power of ten lost?"),
    "g": TypicalRange(9.0, 10.5, "m/s^2", "g is the gravitational acceleration in m/s^2 (9.8)"),
    "P0": TypicalRange(1.0, 1e4, "W", "P0 (blade-profile power in hover) is in watts"),
    "Pi": TypicalRange(1.0, 1e4, "W", "Pi (induced power in hover) is in watts"),
    "U_tip": TypicalRange(20.0, 400.0, "m/s", "U_tip (the rotor's tip speed) is in m/s"),
    "v0": TypicalRange(0.5, 50.0, "m/s", "v0 (the mean induced velocity in hover) is in m/s"),
    "d0": TypicalRange(0.01, 10.0, "1", "d0 (the fuselage drag ratio) is a ratio near 0.6"),
    "rho": TypicalRange(0.1, 2.0, "kg/m^3", "rho (the air density) is in kg/m^3 (1.225 at sea level)"),
    "solidity": TypicalRange(0.01, 0.5, "1", "solidity (the rotor solidity) is a ratio near 0.05"),
    "rotor_area": TypicalRange(0.01, 100.0, "m^2", "rotor_area (the rotor disc area) is in m^2"),
    "jammer_radius": TypicalRange(0.0, 5e3, "m", "jammer_radius is in metres: a value in km by mistake?"),
    "radius": TypicalRange(0.1, 1e5, "m", "a no-fly zone's radius is in metres: a value in km by mistake?"),
}

_WARNED: set[tuple[str, float]] = set()


def warn_if_atypical(name: str, values: Any, *, key: str | None = None) -> None:
    """Warn (UserWarning), once per field and value in this process, for values outside ``TYPICAL_RANGES[key]``.

    ``name`` is what the message calls the field (e.g. "P_m[1]" or "FixedWing.c1"); ``key``
    its row of the table (default ``name``).
    """
    typical = TYPICAL_RANGES[key or name]
    for x in np.atleast_1d(np.asarray(values, dtype=float)):
        x = float(x)
        if typical.low <= x <= typical.high or (name, x) in _WARNED:
            continue
        _WARNED.add((name, x))
        warnings.warn(
            f"{name} = {x:g} is far outside [{typical.low:g}, {typical.high:g}]: {typical.slip}",
            UserWarning,
            stacklevel=3,
        )


def forget_warnings() -> None:
    """Warn again for values already warned about (for tests and notebooks that show the warning)."""
    _WARNED.clear()

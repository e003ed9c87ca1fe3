"""The jammers: where they are (known, or within a disk each), how loud, and their terms (19)-(23).

:class:`Jammers` is a part (:mod:`ueejam.parts`) of a scenario:
``Scenario(jammers=Jammers([(0, 0), (500, 500)], powers=0.1, radius=0.0))``, or by the
shortcuts ``jammers=[(0, 0), ...]``, ``P_m=`` and ``jammer_radius=`` (files, ``--set``).
It is also the sequence of its positions (``len``, iteration and indexing give the (x, y)
points), so code that lists the jammers reads as before.

Its numpy side is the uncertainty set of the positions (:func:`ueejam.bounds.uncertainty_set`:
the listed points, or disks of radius r_m > 0, beyond the paper); its cvxpy side is
:meth:`ueejam.Jammers.terms`, (19), (21) and (23) of the subproblem with the channel's bound, or
(14) without jammers.
"""

from __future__ import annotations

from collections.abc import Iterator
from dataclasses import dataclass
from typing import Any

import cvxpy as cp
import numpy as np

from . import bounds, fields
from .dpp import ParameterSet
from .fields import Point
from .parts import Setting

#: The default jammer power (W), the paper's P_m = 0.1 W.
DEFAULT_POWER = 0.1


@dataclass(frozen=True, eq=False)
class Jammers:
    """M ground jammers: positions (m), transmit powers (W) and position uncertainty radii (m).

    Attributes
    ----------
    positions : tuple of (float, float)
        Ground positions of the M jammers (may be empty).
    powers : float or tuple of float
        P_m (W): one value for all jammers, or one per jammer.
    radius : float or tuple of float
        r_m (m) of the disk around each listed position in which the jammer may really be:
        one value for all, or one per jammer. 0 (the default) is the paper, positions known
        exactly; with r_m > 0 the EE designs defend against the worst point of each disk.
    """

    positions: tuple[Point, ...] = ((0.0, 0.0),)
    powers: float | tuple[float, ...] = DEFAULT_POWER
    radius: float | tuple[float, ...] = 0.0

    name = "jammers"

    def __post_init__(self) -> None:
        set_ = lambda k, v: object.__setattr__(self, k, v)  # noqa: E731 (frozen dataclass)
        set_("positions", _positions(self.positions))
        M = len(self.positions)
        set_("powers", fields.per_item("P_m", self.powers, M, kind="power", what="jammer", positive=True))
        set_("radius", fields.per_item("jammer_radius", self.radius, M, kind="radius", what="jammer", nonnegative=True))
        fields.warn_if_atypical("P_m", self.powers)
        fields.warn_if_atypical("jammer_radius", self.radius)

    # ----------------------------------------------------------------- the positions as a sequence
    def __eq__(self, other: object) -> bool:
        """Equal to jammers with the same fields, or to a plain sequence of the same positions."""
        if isinstance(other, Jammers):
            return (self.positions, self.powers, self.radius) == (other.positions, other.powers, other.radius)
        if isinstance(other, (list, tuple)):
            return self.positions == tuple(tuple(float(x) for x in p) for p in other)
        return NotImplemented

    def __hash__(self) -> int:
        return hash((self.positions, self.powers, self.radius))

    def __len__(self) -> int:
        return len(self.positions)

    def __iter__(self) -> Iterator[Point]:
        return iter(self.positions)

    def __getitem__(self, k):
        return self.positions[k]

    # ----------------------------------------------------------------- numpy side
    @property
    def array(self) -> np.ndarray:
        """Positions as an (M, 2) array (m)."""
        return np.array(self.positions, dtype=float).reshape(len(self), 2)

    @property
    def power_array(self) -> np.ndarray:
        """P_m of each jammer, length M (W)."""
        return np.broadcast_to(np.asarray(self.powers, dtype=float), (len(self),)).copy()

    @property
    def radii(self) -> np.ndarray:
        """r_m of each jammer, length M (m)."""
        return np.broadcast_to(np.asarray(self.radius, dtype=float), (len(self),)).copy()

    def moved(self, positions: Any) -> Jammers:
        """The same jammers at new positions: per-jammer powers and radii kept when the count is unchanged.

        Raises
        ------
        ValueError
            When the count changes and powers or radii are given per jammer (they must be given anew).
        """
        try:
            count = len(positions)
        except TypeError:
            count = None  # not a list: the check of the new jammers says what is wrong
        for field_name, value in (("P_m", self.powers), ("jammer_radius", self.radius)):
            if isinstance(value, tuple) and count != len(self):
                raise ValueError(
                    f"{field_name} has one value per jammer ({len(self)} values) and the new jammers are {count}: "
                    f"give {field_name} together with the new jammers, e.g. replace(jammers=..., {field_name}=[...])"
                )
        return Jammers(positions, self.powers, self.radius)

    def shortcuts(self) -> dict[str, Any]:
        """The fields that differ from the defaults, by their flat names (``jammers``, ``P_m``, ``jammer_radius``)."""
        out: dict[str, Any] = {"jammers": [list(p) for p in self.positions]}
        for flat, value, default in (("P_m", self.powers, DEFAULT_POWER), ("jammer_radius", self.radius, 0.0)):
            if value != default:
                out[flat] = list(value) if isinstance(value, tuple) else value
        return out

    # ----------------------------------------------------------------- cvxpy side
    def terms(self, s: Setting, par: ParameterSet, q, i, noise, ell: float, bound_height: bool):
        """(19), (21) and (23) on the scaled variables (or (14) without jammers); returns (constraints, delta).

        ``i`` is the scaled slack I[n] / I_f[n] and ``noise`` the parameter sigma^2 / I_f[n];
        ``delta`` (N, M) is d_m[n] / d_f[n, m], None without jammers. The coefficients are
        parameters computed from the scenario the problem is moved to (its jammers may move).
        """
        N, M = s.N, len(self)
        if not M:
            return {"(14)": [noise <= i]}, None  # no jammers: sigma^2 <= I[n]
        delta = cp.Variable((N, M), name="delta")
        # (19) sum_m P_m beta0 / d_m[n] + sigma^2 <= I[n], divided by I_f[n]
        jam_coef = par.add(_jammer_coefficient, (N, M), nonneg=True, name="(19)")
        con = {"(19)": [cp.sum(cp.multiply(jam_coef, cp.inv_pos(delta)), axis=1) + noise <= i]}
        con["(21)"] = [delta >= 0]  # d_m[n] >= 0
        # (23) d_m[n] <= q^l_{u,m}[n]: the channel's bound on the uncertainty set's lower bound rho^l_m of (22),
        # an affine function of q whose coefficients (each jammer's worst point at q_f) are parameters
        rho = par.add(lambda s, p: _rho_tangent(s, p, ell), (N, M), (N, M), (N, M), name="(22)")
        con["(23)"] = s.channel.jammer_terms(s, par, bounds.affine_rows(q, *rho), delta, ell, bound_height)
        return con, delta


def _positions(value: Any) -> tuple[Point, ...]:
    if isinstance(value, np.ndarray):
        value = value.tolist()
    if value is None or isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
        raise ValueError(f"jammers must be a list of (x, y) points in metres, got {value!r}")
    if len(value) == 2 and all(fields.is_real(x) for x in value):  # one point without the outer list
        raise ValueError(
            f"jammers must be a list of (x, y) points in metres, got the single point {tuple(value)!r}: "
            f"for one jammer write jammers=[{tuple(value)!r}]"
        )
    return tuple(fields.point(f"jammers[{i}]", j) for i, j in enumerate(value))


def _jammer_coefficient(s: Setting, p) -> np.ndarray:
    """P_m beta0 / (d_f[n, m] I_f[n]): the coefficient of 1 / delta in (19) divided by I_f[n]."""
    return s.jammer_powers[None, :] * s.beta0 / (p.d * p.I[:, None])


def _rho_tangent(s: Setting, p, ell: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """The affine lower bound rho^l_m of (22) (the uncertainty set's, in ell^2) as (c, g_x, g_y) at q_f."""
    jammers, jam, q_f = bounds.uncertainty_set(s), s.jammer_array / ell, p.q / ell
    if hasattr(jammers, "tangent_coefficients"):  # written out, as (22) is for known positions
        return jammers.tangent_coefficients(q_f, jam)
    return bounds.affine_coefficients(lambda q: jammers.rho_lower_bound(q, q_f, jam, ell), s.N)

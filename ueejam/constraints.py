"""Extra constraints on the trajectory, beyond (1)-(7): parts a scenario lists in ``constraints``.

A constraint (the :class:`ueejam.parts.Constraint` protocol) brings its convex restriction
of the subproblem (25) around the expansion point (declared with its parameters, so the
subproblem stays DPP), its residual in :func:`ueejam.evaluate`, a drawing for the plots,
and a repair that moves a start's positions where it holds.

The worked example is :class:`NoFlyZone`: ``Scenario(constraints=(NoFlyZone((x, y), r),))``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import cvxpy as cp
import numpy as np

from . import fields
from .dpp import ParameterSet
from .fields import Point
from .parts import Setting


@dataclass(frozen=True)
class NoFlyZone:
    """A ground disk the UAV must stay out of: ||q[n] - c|| >= r in every slot.

    The outside of a disk is not convex. Its restriction is the pattern of (22): the
    convex ||q - c||^2 lies above its tangent at the expansion point q_f, so

        ||q_f[n] - c||^2 + 2 (q_f[n] - c)^T (q[n] - q_f[n]) >= r^2

    implies the constraint, is affine in q, and holds with equality of the tangent at
    q_f, so every feasible expansion point is feasible for it and SCA keeps climbing.

    Attributes
    ----------
    center : (float, float)
        The disk's centre c (m).
    radius : float
        Its radius r (m), > 0.
    margin : float
        How far beyond r (m) :meth:`repair` pushes a start's positions (then tracked by a
        feasible trajectory); default r / 2.
    """

    center: Point
    radius: float
    margin: float | None = None

    name = "no-fly-zone"

    def __post_init__(self) -> None:
        object.__setattr__(self, "center", fields.point("NoFlyZone.center", self.center))
        object.__setattr__(self, "radius", fields.number("NoFlyZone.radius", self.radius, positive=True))
        fields.warn_if_atypical("NoFlyZone.radius", self.radius, key="radius")
        margin = 0.5 * self.radius if self.margin is None else self.margin
        object.__setattr__(self, "margin", fields.number("NoFlyZone.margin", margin, positive=True))

    @property
    def label(self) -> str:
        """Its key in residuals and constraint groups."""
        return f"no-fly zone ({self.center[0]:g}, {self.center[1]:g}) r={self.radius:g}"

    # ----------------------------------------------------------------- numpy side
    def clearance(self, q: np.ndarray) -> np.ndarray:
        """||q[n] - c|| - r per slot (m): negative inside the disk."""
        return np.linalg.norm(np.asarray(q, dtype=float) - np.array(self.center), axis=1) - self.radius

    def residual(self, s: Setting, q: np.ndarray) -> float:
        """How deep the deepest slot is inside the disk, relative to r (0 when outside)."""
        return max(0.0, -float(np.min(self.clearance(q)))) / self.radius

    def repair(self, s: Setting, q: np.ndarray, scale: float = 1.0) -> np.ndarray | None:
        """Positions near q out of the disk (every slot within r + margin pushed out radially to it), or None.

        None when q already keeps ``margin`` (times ``scale``) outside. The result is a reference for
        :func:`ueejam.track`, which makes it a feasible trajectory.
        """
        q = np.asarray(q, dtype=float)
        reach = self.radius + self.margin * scale
        if np.min(self.clearance(q)) >= self.margin * scale:
            return None
        out = q - np.array(self.center)
        dist = np.linalg.norm(out, axis=1, keepdims=True)
        away = np.where(dist > 0, out / np.where(dist > 0, dist, 1.0), np.array([[0.0, 1.0]]))
        return np.where(dist < reach, np.array(self.center) + away * reach, q)

    def draw(self, ax, **style: Any) -> None:
        """The disk on a matplotlib axis of the (x, y) plane (m), hatched."""
        from matplotlib.patches import Circle

        kw = dict(facecolor="none", edgecolor="0.3", hatch="//", linewidth=1.0, label="no-fly zone")
        ax.add_patch(Circle(self.center, self.radius, **{**kw, **style}))

    # ----------------------------------------------------------------- cvxpy side
    def terms(self, s: Setting, par: ParameterSet, q, ell: float) -> list:
        """The tangent restriction, 2 e[n]^T q[n] >= r^2 + ||e[n]||^2 + 2 e[n]^T c, e = q_f - c (in ell)."""
        c, r = np.array(self.center) / ell, self.radius / ell

        def coefficients(s, p):
            e = p.q / ell - c
            return 2 * e, r**2 + np.sum(e**2, axis=1) + 2 * e @ c

        g, rhs = par.add(coefficients, (s.N, 2), s.N, name=self.label)
        return [cp.sum(cp.multiply(g, q), axis=1) >= rhs]

    def shortcuts(self) -> dict[str, Any]:
        """Its fields as plain data, for a scenario file's ``constraints`` list."""
        out: dict[str, Any] = {"kind": self.name, "center": list(self.center), "radius": self.radius}
        if self.margin != 0.5 * self.radius:
            out["margin"] = self.margin
        return out


#: Every constraint by the ``kind`` a scenario file names it with.
CONSTRAINTS: dict[str, type] = {"no-fly-zone": NoFlyZone}


def constraint_from(value: Any):
    """A constraint part from itself or from its plain-data form ``{"kind": "no-fly-zone", ...}``."""
    if isinstance(value, tuple(CONSTRAINTS.values())):
        return value
    if isinstance(value, dict) and value.get("kind") in CONSTRAINTS:
        data = {k: v for k, v in value.items() if k != "kind"}
        try:
            return CONSTRAINTS[value["kind"]](**data)
        except TypeError as exc:
            raise ValueError(f"constraint {value['kind']!r}: {exc}") from None
    raise ValueError(
        f"constraints must be parts such as NoFlyZone(center, radius) or tables with kind = one of "
        f"{', '.join(map(repr, CONSTRAINTS))}, got {value!r}"
    )

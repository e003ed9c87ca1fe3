"""Beyond the paper: jammers known only within a disk, checked by Monte Carlo.

:func:`ueejam.evaluate_worst_case` gives the EE of a trajectory with every jammer at
the point of its disk nearest the UAV in every slot, a lower bound for any placement.
Here the jammers stay put somewhere in their disks: :func:`sample_placements` draws
placements uniformly in the disks and :func:`placement_efficiency` evaluates one
trajectory under all of them at once (vectorised; the energy does not depend on the
jammers, so only the rates are recomputed). Its EE is physical (dt sum_n R[n] / E, as
``Metrics.energy_efficiency``); :func:`table1_placement_efficiency` is Table I's convention.
"""

from __future__ import annotations

import numpy as np

from . import model
from .scenario import Scenario


def sample_placements(scenario: Scenario, n: int, seed: int | np.random.Generator | None = None) -> np.ndarray:
    """``n`` placements of the jammers, each uniform in its disk, shape (n, M, 2) in m.

    Jammer m is drawn uniformly (by area) in the disk of radius ``scenario.jammer_radii[m]``
    around its listed position: radius r_m sqrt(U), angle 2 pi U'.
    """
    if isinstance(n, bool) or not isinstance(n, (int, np.integer)) or n < 1:
        raise ValueError(f"n must be an integer >= 1, got {n!r}")
    rng = np.random.default_rng(seed)
    M = scenario.M
    rho = scenario.jammer_radii[None, :] * np.sqrt(rng.uniform(size=(n, M)))
    phi = rng.uniform(0.0, 2 * np.pi, size=(n, M))
    return scenario.jammer_array[None, :, :] + rho[..., None] * np.stack([np.cos(phi), np.sin(phi)], axis=-1)


def placement_efficiency(
    scenario: Scenario, q: np.ndarray, v: np.ndarray, a: np.ndarray, placements: np.ndarray
) -> np.ndarray:
    """The physical EE (kbit/J) of the trajectory (q, v, a) with the jammers at each placement, shape (n,).

    dt sum_n R[n] / E, independent of the slot length, as
    ``Metrics.energy_efficiency`` and ``Solution.worst_case_metrics.energy_efficiency``,
    which bounds every entry from below. Table I's convention (sum_n R[n] / E, 1/dt times this)
    is :func:`table1_placement_efficiency`.

    Parameters
    ----------
    scenario : Scenario
    q, v, a : array_like, shape (N, 2)
        The trajectory, as for :func:`ueejam.evaluate`.
    placements : array_like, shape (n, M, 2)
        The jammers' positions (m), e.g. from :func:`sample_placements`.

    Returns
    -------
    ndarray, shape (n,)
        Entry k is ``ueejam.evaluate(scenario.replace(jammers=placements[k]), q, v, a).energy_efficiency``.
    """
    return scenario.dt * table1_placement_efficiency(scenario, q, v, a, placements)


def table1_placement_efficiency(
    scenario: Scenario, q: np.ndarray, v: np.ndarray, a: np.ndarray, placements: np.ndarray
) -> np.ndarray:
    """The EE in Table I's convention (sum_n R[n] / E, kbit/J) at each placement, shape (n,).

    1/dt times :func:`placement_efficiency`; entry k is
    ``ueejam.evaluate(scenario.replace(jammers=placements[k]), q, v, a).table1_energy_efficiency``,
    to compare with ``table1_energy_efficiency`` of :func:`ueejam.evaluate_worst_case`.
    Arguments as for :func:`placement_efficiency`.
    """
    s = scenario
    placements = np.asarray(placements, dtype=float)
    if placements.ndim != 3 or placements.shape[1:] != (s.M, 2):
        raise ValueError(f"placements must have shape (n, M, 2) = (n, {s.M}, 2), got {placements.shape}")
    metrics = model.evaluate(s, q, v, a)  # checks the trajectory; its energy serves every placement
    r = model.placement_rates(s, q, placements)  # (n, N), the scenario's channel
    return np.sum(r, axis=1) / 1e3 / metrics.energy_j

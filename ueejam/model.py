"""The physical model of Section II and the metrics of Table I, as pure numpy functions.

Trajectories are arrays: ``q``, ``v`` and ``a`` of shape (N, 2) hold the horizontal
position (m), velocity (m/s) and acceleration (m/s^2) of slots n = 1..N (row n-1).
"""

from __future__ import annotations

from dataclasses import dataclass, field

import numpy as np

from . import bounds
from .scenario import Scenario


def distance_sq(q: np.ndarray, points: np.ndarray, H: float) -> np.ndarray:
    """Squared 3-D distance between the UAV at height H and ground points, shape (N, K)."""
    q = np.asarray(q, dtype=float).reshape(-1, 2)
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    diff = q[:, None, :] - points[None, :, :]
    return np.sum(diff**2, axis=-1) + H**2


def inverse_gain(scenario: Scenario, q: np.ndarray, points: np.ndarray) -> np.ndarray:
    """beta0 / g[n] from ground points to the UAV at q (N, 2): m^2, shape (..., N, K) for points (..., K, 2).

    The squared 3-D distance in free space, D of :mod:`ueejam.channel` for a LoS/NLoS
    channel. Leading axes of ``points`` (e.g. many placements of the jammers) broadcast.
    """
    q = np.asarray(q, dtype=float).reshape(-1, 2)
    points = np.asarray(points, dtype=float)
    points = points.reshape(-1, 2) if points.ndim < 2 else points
    rho = np.sum((q[:, None, :] - points[..., None, :, :]) ** 2, axis=-1)
    return scenario.channel.inverse_gain(rho, scenario.H)


def channel_gain(scenario: Scenario, q: np.ndarray, points: np.ndarray) -> np.ndarray:
    """g[n] = beta0 / ||q_u[n] - q||^2 from ground points to the UAV (Section II), shape (N, K).

    For a LoS/NLoS ``scenario.channel``, the mean gain beta0 / D of :mod:`ueejam.channel`.
    """
    return scenario.beta0 / inverse_gain(scenario, q, points)


def signal_power(scenario: Scenario, q: np.ndarray) -> np.ndarray:
    """P_s g_su[n] received from the source (W), shape (N,)."""
    return scenario.P_s * channel_gain(scenario, q, np.array(scenario.source))[:, 0]


def worst_case_distance_sq(q: np.ndarray, points: np.ndarray, radius: np.ndarray, H: float) -> np.ndarray:
    """Squared distance from the UAV to the nearest point of each ground disk, shape (N, K).

    ((||q[n] - q_k|| - r_k)^+)^2 + H^2: the disk of radius r_k around q_k (a jammer's
    position error, beyond the paper). A radius of 0 gives :func:`distance_sq` exactly.
    """
    points = np.asarray(points, dtype=float).reshape(-1, 2)
    radius = np.broadcast_to(np.asarray(radius, dtype=float), (points.shape[0],))
    return bounds.Disks(radius).rho(q, points) + H**2


def jammer_distance_sq(scenario: Scenario, q: np.ndarray, worst_case: bool = False) -> np.ndarray:
    """Inverse gains beta0 / g_mu[n] of the jammers (m^2), shape (N, M): at the listed positions, or the worst case.

    The channel's D (:mod:`ueejam.channel`; the squared 3-D distance in free space) of the
    squared horizontal distance to each jammer. With ``worst_case`` each jammer sits at
    the point of its disk (radius ``scenario.jammer_radii``) nearest the UAV, in every
    slot: D(((||q - q_m|| - r_m)^+)^2), the least gain's inverse, as D increases with the
    distance (:func:`ueejam.bounds.uncertainty_set`).
    """
    jammers = bounds.uncertainty_set(scenario) if worst_case else bounds.KnownPositions()
    rho = jammers.rho(q, scenario.jammer_array)
    return scenario.channel.inverse_gain(rho, scenario.H)


def jamming_plus_noise(scenario: Scenario, d: np.ndarray) -> np.ndarray:
    """sum_m P_m beta0 / d_m[n] + sigma^2 (W) from the jammers' inverse gains d, shape (..., N, M) -> (..., N)."""
    d = np.asarray(d, dtype=float)
    jam = (scenario.beta0 / d) @ scenario.jammer_powers if scenario.M else 0.0
    return jam + scenario.noise_power


def interference_power(scenario: Scenario, q: np.ndarray, worst_case: bool = False) -> np.ndarray:
    """sum_m P_m g_mu[n] + sigma^2, jamming plus noise (W), shape (N,).

    ``worst_case``: every jammer at its disk's point nearest the UAV (see :func:`jammer_distance_sq`).
    """
    return jamming_plus_noise(scenario, jammer_distance_sq(scenario, q, worst_case))


def rate_under(scenario: Scenario, q: np.ndarray, interference: np.ndarray) -> np.ndarray:
    """R_su[n] = B log2(1 + P_s g_su[n] / I[n]) in bit/s, eq. (8), for an interference I of shape (..., N)."""
    return scenario.bandwidth * np.log2(1 + signal_power(scenario, q) / interference)


def sinr(scenario: Scenario, q: np.ndarray, worst_case: bool = False) -> np.ndarray:
    """Signal to interference-plus-noise ratio at the UAV, shape (N,)."""
    return signal_power(scenario, q) / interference_power(scenario, q, worst_case)


def rate(scenario: Scenario, q: np.ndarray, worst_case: bool = False) -> np.ndarray:
    """Achievable rate R_su[n] = B log2(1 + SINR[n]) in bit/s, eq. (8).

    ``worst_case``: every jammer at its disk's point nearest the UAV.
    """
    return rate_under(scenario, q, interference_power(scenario, q, worst_case))


def placement_rates(scenario: Scenario, q: np.ndarray, placements: np.ndarray) -> np.ndarray:
    """The rate (8) of every slot with the jammers at each placement (bit/s), shape (n, N).

    ``placements`` has shape (n, M, 2); row k equals ``rate(scenario.replace(jammers=placements[k]), q)``
    under the scenario's channel.
    """
    return rate_under(scenario, q, jamming_plus_noise(scenario, inverse_gain(scenario, q, placements)))


def propulsion_power(scenario: Scenario, v: np.ndarray, a: np.ndarray) -> np.ndarray:
    """Propulsion power per slot in W, the scenario's aircraft's: fixed-wing c1||v||^3 + c2/||v|| (1 + ||a||^2/g^2)
    (eq. 9), or the rotary-wing P(||v||) of :mod:`ueejam.aircraft`."""
    return scenario.aircraft.power(v, a)


def delta_k(scenario: Scenario, v: np.ndarray) -> float:
    """Change of kinetic energy Delta_K = J/2 (||v[N]||^2 - ||v[1]||^2) in J (eq. 9)."""
    v = np.asarray(v, dtype=float)
    return kinetic_change(scenario, float(v[0] @ v[0]), float(v[-1] @ v[-1]))


def kinetic_change(scenario: Scenario, start_sq, end_sq):
    """Delta_K = J/2 (end_sq - start_sq) of eq. (9) from the squared speeds of v[1] and v[N] (numbers or cvxpy)."""
    return 0.5 * scenario.mass * (end_sq - start_sq)


def energy(scenario: Scenario, v: np.ndarray, a: np.ndarray) -> float:
    """Propulsion energy E_UAV = dt sum_n P[n] + Delta_K in J, eq. (9)."""
    return scenario.dt * float(np.sum(propulsion_power(scenario, v, a))) + delta_k(scenario, v)


def energy_lower_bound(scenario: Scenario) -> float:
    """A lower bound of E_UAV over all trajectories: N dt min_V P(V) plus the least Delta_K (J).

    Level flight at the speed of least power (fixed-wing: V* = (c2 / (3 c1))^(1/4) clipped to
    [v_min, v_max]), and Delta_K at its least: the largest ||v[1]|| and the smallest
    ||v[N]|| the boundary conditions allow. The bound is not always reached (a flight
    cannot cruise at V* and start at v_max), but where it is not positive nothing
    keeps the energy away from 0, and "maximise bits per joule" may have no answer
    (:ref:`erratum-delta-k`).
    """
    s = scenario
    V = s.aircraft.max_endurance_speed()
    p_min = float(propulsion_power(s, np.array([[V, 0.0]]), np.zeros((1, 2)))[0])  # level flight at V
    v1_sq = float(np.dot(s.v_start, s.v_start)) if s.v_start is not None else s.v_max**2
    vN_sq = float(np.dot(s.v_end, s.v_end)) if s.v_end is not None else s.v_min**2
    return s.T * p_min + kinetic_change(s, v1_sq, vN_sq)


def length_scale(scenario: Scenario) -> float:
    """The metre scale that position residuals are relative to: the largest coordinate norm or H."""
    return max(
        np.linalg.norm(scenario.start), np.linalg.norm(scenario.end), np.linalg.norm(scenario.source), scenario.H
    )


def residuals(scenario: Scenario, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> dict[str, float]:
    """Relative violation of each constraint of eqs. (1)-(7), of fixed boundary velocities and of extra constraints.

    Equalities report max ||lhs - rhs|| and inequalities the largest excess, each divided
    by its natural scale (:func:`length_scale` for positions, v_max for velocities,
    a_max and v_min for their bounds). Zero means satisfied exactly.
    """
    s, dt, c = scenario, scenario.dt, scenario.accel_term
    L = length_scale(s)
    start, end = np.array(s.start), np.array(s.end)
    speed, acc = np.linalg.norm(v, axis=1), np.linalg.norm(a, axis=1)
    out = {
        "eq1": float(np.max(np.linalg.norm(q[1:] - q[:-1] - v[1:] * dt - c * a[1:] * dt**2, axis=1))) / L,
        "eq2": float(np.max(np.linalg.norm(v[1:] - v[:-1] - a[1:] * dt, axis=1))) / s.v_max,
        "eq3": float(np.linalg.norm(q[0] - start - v[0] * dt - c * a[0] * dt**2)) / L,
        "eq4": float(np.linalg.norm(q[-1] - end)) / L,
        "eq5": max(0.0, float(np.max(acc)) - s.a_max) / s.a_max,
        "eq6": max(0.0, float(np.max(speed)) - s.v_max) / s.v_max,
        "eq7": max(0.0, s.v_min - float(np.min(speed))) / s.v_min if s.v_min > 0 else 0.0,
    }
    if s.v_start is not None:
        out["v_start"] = float(np.linalg.norm(v[0] - np.array(s.v_start))) / s.v_max
    if s.v_end is not None:
        out["v_end"] = float(np.linalg.norm(v[-1] - np.array(s.v_end))) / s.v_max
    for extra in s.constraints:  # each extra constraint's own relative violation
        out[extra.label] = extra.residual(s, q)
    return out


@dataclass(frozen=True, eq=False)
class Metrics:
    """Performance of one trajectory under one scenario: physical quantities, and Table I's columns.

    The plain names are physical and do not depend on the slot length: ``throughput_kbit``
    is the data delivered, dt sum_n R[n], and ``energy_efficiency`` is bits per joule.
    Table I's convention, rates summed over the slots without dt (:ref:`erratum-units`), has its
    own names, ``table1_throughput_kbit`` and ``table1_energy_efficiency``: the objective
    (24) of the paper and the numbers of its Table I. The two EEs differ by the factor dt.

    Attributes
    ----------
    average_speed : float
        Mean of ||v[n]|| over the slots (m/s).
    throughput_kbit : float
        dt * sum_n R[n] / 1e3: the data delivered (kbit).
    energy_j : float
        E_UAV of eq. (9), Delta_K included (J).
    energy_efficiency : float
        throughput_kbit / energy_j: the physical EE (kbit/J), independent of dt.
    table1_throughput_kbit : float
        sum_n R[n] / 1e3: Table I's "sum throughput (kbits)", which omits dt (:ref:`erratum-units`).
    table1_energy_efficiency : float
        table1_throughput_kbit / energy_j: Table I's "kbits/joule", the objective (24)
        (1/dt times the physical EE).
    delta_k_j : float
        The Delta_K part of the energy (J).
    rate_bps, power_w, speed : ndarray
        Per-slot rate (bit/s), propulsion power (W) and speed (m/s).
    residuals : dict
        Relative constraint violations of eqs. (1)-(7), see :func:`residuals`.
    """

    average_speed: float
    throughput_kbit: float
    energy_j: float
    energy_efficiency: float
    table1_throughput_kbit: float
    table1_energy_efficiency: float
    delta_k_j: float
    rate_bps: np.ndarray = field(repr=False)
    power_w: np.ndarray = field(repr=False)
    speed: np.ndarray = field(repr=False)
    residuals: dict = field(repr=False)

    @property
    def max_residual(self) -> float:
        """The largest relative violation over eqs. (1)-(7)."""
        return max(self.residuals.values())

    def summary(self) -> dict[str, float]:
        """The scalar metrics as a plain dict: :data:`~ueejam.model.SUMMARY_KEYS`, the attributes' own names."""
        return {key: float(getattr(self, key)) for key in SUMMARY_KEYS}


#: The keys of :meth:`ueejam.Metrics.summary` (and the metric columns of :func:`ueejam.sweep`): the names of
#: the scalar attributes of :class:`ueejam.Metrics`, units in :data:`SUMMARY_LABELS`.
SUMMARY_KEYS = (
    "average_speed",
    "throughput_kbit",
    "energy_j",
    "energy_efficiency",
    "table1_throughput_kbit",
    "table1_energy_efficiency",
    "delta_k_j",
    "max_residual",
)
#: A short heading for each key of :meth:`ueejam.Metrics.summary` (tables, the CLI, the explorer): ΣR is Table I's
#: sum of R[n] without dt (:ref:`erratum-units`), dt·ΣR the data delivered.
SUMMARY_LABELS = {
    "average_speed": "speed (m/s)",
    "throughput_kbit": "throughput dt·ΣR (kbit)",
    "energy_j": "energy (J)",
    "energy_efficiency": "EE dt·ΣR/E (kbit/J)",
    "table1_throughput_kbit": "Table I throughput ΣR (kbit)",
    "table1_energy_efficiency": "Table I EE ΣR/E (kbit/J)",
    "delta_k_j": "ΔK (J)",
    "max_residual": "max violation of (1)-(7)",
}


def evaluate(scenario: Scenario, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> Metrics:
    """Metrics of the trajectory (q, v, a) under ``scenario`` (its jammers at their listed positions).

    Parameters
    ----------
    scenario : Scenario
    q, v, a : array_like, shape (N, 2)
        Positions (m), velocities (m/s) and accelerations (m/s^2) of the N slots.
    """
    return _evaluate(scenario, q, v, a, worst_case=False)


def evaluate_worst_case(scenario: Scenario, q: np.ndarray, v: np.ndarray, a: np.ndarray) -> Metrics:
    """Metrics of (q, v, a) with every jammer at the point of its disk nearest the UAV, in every slot.

    Beyond the paper: jammer m lies somewhere in the disk of radius r_m =
    ``scenario.jammer_radii[m]`` around its listed position, and slot n sees it at
    squared distance ((||q[n] - q_m|| - r_m)^+)^2 + H^2. Each slot's rate is then the
    least over every placement, so the EE is a lower bound on the EE of any placement
    of the jammers in their disks. With every radius 0 it equals :func:`evaluate`.
    """
    return _evaluate(scenario, q, v, a, worst_case=True)


def _evaluate(scenario: Scenario, q: np.ndarray, v: np.ndarray, a: np.ndarray, worst_case: bool) -> Metrics:
    q, v, a = (np.asarray(x, dtype=float) for x in (q, v, a))
    for name, x in (("q", q), ("v", v), ("a", a)):
        if x.shape != (scenario.N, 2):
            raise ValueError(f"{name} must have shape (N, 2) = ({scenario.N}, 2), got {x.shape}")
        if not np.all(np.isfinite(x)):
            raise ValueError(f"{name} must be finite")
    speed = np.linalg.norm(v, axis=1)
    if np.any(speed <= 0) and not scenario.aircraft.hovers:
        raise ValueError("v must be nonzero in every slot: the propulsion power c2/||v|| is infinite at rest")
    r = rate(scenario, q, worst_case)
    e = energy(scenario, v, a)
    sum_kbit = float(np.sum(r)) / 1e3  # Table I's sum of R[n] (kbit/s summed over the slots)
    kbit = scenario.dt * sum_kbit  # the data delivered
    return Metrics(
        average_speed=float(np.mean(speed)),
        throughput_kbit=kbit,
        energy_j=e,
        energy_efficiency=kbit / e,
        table1_throughput_kbit=sum_kbit,
        table1_energy_efficiency=sum_kbit / e,
        delta_k_j=delta_k(scenario, v),
        rate_bps=r,
        power_w=propulsion_power(scenario, v, a),
        speed=speed,
        residuals=residuals(scenario, q, v, a),
    )

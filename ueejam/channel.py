"""The air-to-ground channel: free space (the paper's) or a probabilistic LoS/NLoS model.

Every gain in the problem has the form g = beta0 / D, with D the *inverse gain* (m^2).
In free space, the paper's model, D is the squared 3-D distance rho + H^2, where rho is
the squared horizontal distance between the UAV and the ground node. The probabilistic
models of Al-Hourani, Kandeepan and Lardner ("Optimal LAP altitude for maximum
coverage", IEEE Wireless Communications Letters 3(6), 2014) give a link line of sight
with probability

    P_LoS(theta) = 1 / (1 + a exp(-b (theta - a)))          (theta: elevation angle in degrees)

and add a mean excess loss eta_LoS or eta_NLoS (dB) to the free-space loss. The *mean*
channel gain (the expectation over the LoS state) is then

    g = beta0 / (rho + H^2) * mu(rho),  mu = P_LoS 10^(-eta_LoS / 10) + (1 - P_LoS) 10^(-eta_NLoS / 10),

so D(rho) = (rho + H^2) / mu(rho), an increasing function of rho alone at a fixed height
(free space: mu = 1). The rate is eq. (8) with these gains.

The first-order surrogates of (13) and (23) for these channels are in :mod:`ueejam.bounds`;
this module holds the gains only (numpy). A channel model is an object of :data:`CHANNELS`
with ``inverse_gain(rho, H)``, increasing in rho, and ``psi_slope(rho, H)`` = 1 / D'(rho)
(as :class:`Environment`); the surrogates need nothing else.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Environment:
    """Al-Hourani et al.'s parameters of one environment: the S-curve (a, b) and the mean excess losses (dB)."""

    a: float
    b: float
    eta_los_db: float
    eta_nlos_db: float

    @property
    def k_los(self) -> float:
        """10^(-eta_LoS/10): the LoS link's gain relative to free space."""
        return 10 ** (-self.eta_los_db / 10)

    @property
    def k_nlos(self) -> float:
        """10^(-eta_NLoS/10): the NLoS link's gain relative to free space."""
        return 10 ** (-self.eta_nlos_db / 10)

    def los_probability(self, rho: np.ndarray, H: float) -> np.ndarray:
        """P_LoS = 1 / (1 + a exp(-b (theta - a))), theta the elevation in degrees."""
        return 1 / (1 + self.a * np.exp(-self.b * (elevation_deg(rho, H) - self.a)))

    def gain_factor(self, rho: np.ndarray, H: float) -> np.ndarray:
        """mu = P_LoS k_LoS + (1 - P_LoS) k_NLoS: the mean gain relative to free space."""
        return self.k_nlos + (self.k_los - self.k_nlos) * self.los_probability(rho, H)

    def inverse_gain(self, rho: np.ndarray, H: float) -> np.ndarray:
        """D(rho) = (rho + H^2) / mu(rho), m^2: increasing in rho (what :mod:`ueejam.bounds` needs)."""
        return (rho + H**2) / self.gain_factor(rho, H)

    def psi_slope(self, rho: np.ndarray, H: float) -> np.ndarray:
        """psi'(D(rho)) = 1 / D'(rho), finite everywhere (0 right above the node), see :func:`psi_slope`."""
        p = self.los_probability(rho, H)
        mu = self.k_nlos + (self.k_los - self.k_nlos) * p
        C = (self.k_los - self.k_nlos) * self.b * p * (1 - p) * np.degrees(1.0) * H / (2 * mu**2)
        r = np.sqrt(rho)
        return r / (r / mu + C)


#: The channels a Scenario may name. None is free space (the paper's beta0 / d^2). The
#: Al-Hourani et al. (2014) parameters (a, b, eta_LoS, eta_NLoS) are the values for the
#: four ITU-R environments as they are widely cited from that letter (at 2 GHz).
CHANNELS: dict[str, Environment | None] = {
    "free-space": None,
    "al-hourani-suburban": Environment(4.88, 0.43, 0.1, 21.0),
    "al-hourani-urban": Environment(9.61, 0.16, 1.0, 20.0),
    "al-hourani-dense-urban": Environment(12.08, 0.11, 1.6, 23.0),
    "al-hourani-highrise": Environment(27.23, 0.08, 2.3, 34.0),
}
FREE_SPACE = "free-space"


def environment(channel: str) -> Environment | None:
    """The parameters of ``channel`` (None for free space); ValueError naming the allowed values."""
    if not isinstance(channel, str) or channel not in CHANNELS:
        raise ValueError(f"channel must be one of {', '.join(map(repr, CHANNELS))}, got {channel!r}")
    return CHANNELS[channel]


def elevation_deg(rho, H: float) -> np.ndarray:
    """Elevation angle (degrees) of the UAV at height H seen from a ground node rho m^2 away (horizontally)."""
    return np.degrees(np.arctan2(H, np.sqrt(np.asarray(rho, dtype=float))))


def los_probability(channel: str, rho, H: float) -> np.ndarray:
    """P_LoS = 1 / (1 + a exp(-b (theta - a))), theta the elevation in degrees (1 in free space)."""
    env = environment(channel)
    rho = np.asarray(rho, dtype=float)
    return np.ones_like(rho) if env is None else env.los_probability(rho, H)


def gain_factor(channel: str, rho, H: float) -> np.ndarray:
    """mu = P_LoS k_LoS + (1 - P_LoS) k_NLoS: the mean gain relative to free space (1 in free space)."""
    env = environment(channel)
    rho = np.asarray(rho, dtype=float)
    return np.ones_like(rho) if env is None else env.gain_factor(rho, H)


def inverse_gain_of_rho(channel: str, rho, H: float) -> np.ndarray:
    """D(rho) = (rho + H^2) / mu(rho) = beta0 / g, in m^2 (free space: rho + H^2)."""
    env = environment(channel)
    rho = np.asarray(rho, dtype=float)
    return rho + H**2 if env is None else env.inverse_gain(rho, H)


def psi_slope(channel: str, rho, H: float) -> np.ndarray:
    """psi'(D(rho)) = 1 / D'(rho), the slope of the inverse function (m^2 per m^2); 0 above a node.

    D'(rho) = 1/mu + (k_LoS - k_NLoS) b P (1 - P) (180/pi) H / (2 sqrt(rho) mu^2): the
    second term, from the elevation angle, is infinite right above the node (D has a
    cusp there as a function of the position), so the slope is computed in the form
    sqrt(rho) / (sqrt(rho) / mu + C), which is finite everywhere.
    """
    env = environment(channel)
    rho = np.asarray(rho, dtype=float)
    return np.ones_like(rho) if env is None else env.psi_slope(rho, H)


def inverse_gain_slope(channel: str, rho, H: float) -> np.ndarray:
    """D'(rho), the derivative of the inverse gain in the squared horizontal distance (inf above a node)."""
    with np.errstate(divide="ignore"):
        return 1 / psi_slope(channel, rho, H)

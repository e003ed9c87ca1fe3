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

Two parts (:mod:`ueejam.parts`), ``Scenario(channel=FreeSpace())`` (the default) or
``Scenario(channel=AlHourani("urban"))``, or by name (``channel="al-hourani-urban"``). Each has
``inverse_gain(rho, H)``, increasing in rho, and ``psi_slope(rho, H)`` = 1 / D'(rho) (numpy),
and its terms (13) and (23) of the subproblem, from the first-order surrogates of
:mod:`ueejam.bounds`, which need nothing else of the channel.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from . import bounds
from .dpp import ParameterSet
from .parts import Setting

#: Al-Hourani et al.'s (2014) parameters (a, b, eta_LoS dB, eta_NLoS dB) of the four ITU-R environments,
#: as they are widely cited from that letter (at 2 GHz).
AL_HOURANI_ENVIRONMENTS: dict[str, tuple[float, float, float, float]] = {
    "suburban": (4.88, 0.43, 0.1, 21.0),
    "urban": (9.61, 0.16, 1.0, 20.0),
    "dense-urban": (12.08, 0.11, 1.6, 23.0),
    "highrise": (27.23, 0.08, 2.3, 34.0),
}


@dataclass(frozen=True)
class FreeSpace:
    """The paper's channel: g = beta0 / d^2, so D = rho + H^2 and psi(x) = x - H^2 is affine."""

    name = "free-space"
    #: psi = D^{-1} is affine: its surrogates of :mod:`ueejam.bounds` need no curvature.
    psi_is_affine = True

    def los_probability(self, rho, H: float) -> np.ndarray:
        """1: every link is line of sight."""
        return np.ones_like(np.asarray(rho, dtype=float))

    def gain_factor(self, rho, H: float) -> np.ndarray:
        """1: the free-space gain itself."""
        return np.ones_like(np.asarray(rho, dtype=float))

    def inverse_gain(self, rho, H: float) -> np.ndarray:
        """D(rho) = rho + H^2, the squared 3-D distance (m^2)."""
        return np.asarray(rho, dtype=float) + H**2

    def psi_slope(self, rho, H: float) -> np.ndarray:
        """1 / D'(rho) = 1."""
        return np.ones_like(np.asarray(rho, dtype=float))

    def source_terms(self, s: Setting, par: ParameterSet, q, l, ell: float, bound_height: bool = True) -> list:
        """(13) as printed (:class:`ueejam.bounds.FreeSpaceTerms`)."""
        return bounds.FreeSpaceTerms(bound_height).source(s, par, q, l, ell)

    def jammer_terms(self, s: Setting, par: ParameterSet, rho_l, delta, ell: float, bound_height: bool = True) -> list:
        """(23) with H^2 (``bound_height=False``: as printed, :ref:`erratum-height`)."""
        return bounds.FreeSpaceTerms(bound_height).jammer(s, par, rho_l, delta, ell)

    def shortcuts(self) -> dict[str, Any]:
        """Its name, the one field of a scenario file it needs."""
        return {"channel": self.name}


@dataclass(frozen=True)
class AlHourani:
    """Al-Hourani et al.'s probabilistic LoS/NLoS channel in one environment, with the mean gain.

    ``environment`` is one of :data:`ueejam.channel.AL_HOURANI_ENVIRONMENTS` ("suburban", "urban",
    "dense-urban", "highrise"), which gives the S-curve (a, b) and the mean excess losses (dB).
    """

    environment: str = "urban"

    psi_is_affine = False

    def __post_init__(self) -> None:
        if self.environment not in AL_HOURANI_ENVIRONMENTS:
            raise ValueError(
                f"AlHourani.environment must be one of {', '.join(map(repr, AL_HOURANI_ENVIRONMENTS))}, "
                f"got {self.environment!r}"
            )

    @property
    def name(self) -> str:
        """The channel's name in files and on the command line, "al-hourani-<environment>"."""
        return f"al-hourani-{self.environment}"

    @property
    def a(self) -> float:
        """a of the S-curve."""
        return AL_HOURANI_ENVIRONMENTS[self.environment][0]

    @property
    def b(self) -> float:
        """b of the S-curve."""
        return AL_HOURANI_ENVIRONMENTS[self.environment][1]

    @property
    def eta_los_db(self) -> float:
        """The mean excess loss of a LoS link (dB)."""
        return AL_HOURANI_ENVIRONMENTS[self.environment][2]

    @property
    def eta_nlos_db(self) -> float:
        """The mean excess loss of an NLoS link (dB)."""
        return AL_HOURANI_ENVIRONMENTS[self.environment][3]

    @property
    def k_los(self) -> float:
        """10^(-eta_LoS/10): the LoS link's gain relative to free space."""
        return 10 ** (-self.eta_los_db / 10)

    @property
    def k_nlos(self) -> float:
        """10^(-eta_NLoS/10): the NLoS link's gain relative to free space."""
        return 10 ** (-self.eta_nlos_db / 10)

    def los_probability(self, rho, H: float) -> np.ndarray:
        """P_LoS = 1 / (1 + a exp(-b (theta - a))), theta the elevation in degrees."""
        return 1 / (1 + self.a * np.exp(-self.b * (elevation_deg(rho, H) - self.a)))

    def gain_factor(self, rho, H: float) -> np.ndarray:
        """mu = P_LoS k_LoS + (1 - P_LoS) k_NLoS: the mean gain relative to free space."""
        return self.k_nlos + (self.k_los - self.k_nlos) * self.los_probability(rho, H)

    def inverse_gain(self, rho, H: float) -> np.ndarray:
        """D(rho) = (rho + H^2) / mu(rho), m^2: increasing in rho (what :mod:`ueejam.bounds` needs)."""
        rho = np.asarray(rho, dtype=float)
        return (rho + H**2) / self.gain_factor(rho, H)

    def psi_slope(self, rho, H: float) -> np.ndarray:
        """psi'(D(rho)) = 1 / D'(rho), finite everywhere (0 right above the node), see :func:`psi_slope`."""
        rho = np.asarray(rho, dtype=float)
        p = self.los_probability(rho, H)
        mu = self.k_nlos + (self.k_los - self.k_nlos) * p
        C = (self.k_los - self.k_nlos) * self.b * p * (1 - p) * np.degrees(1.0) * H / (2 * mu**2)
        r = np.sqrt(rho)
        return r / (r / mu + C)

    def source_terms(self, s: Setting, par: ParameterSet, q, l, ell: float, bound_height: bool = True) -> list:
        """(13) by the psi surrogate (:class:`ueejam.bounds.LosNlosTerms`)."""
        _no_printed_bound(self, bound_height)
        return bounds.LosNlosTerms().source(s, par, q, l, ell)

    def jammer_terms(self, s: Setting, par: ParameterSet, rho_l, delta, ell: float, bound_height: bool = True) -> list:
        """(23) by the psi surrogate at each jammer's worst point."""
        _no_printed_bound(self, bound_height)
        return bounds.LosNlosTerms().jammer(s, par, rho_l, delta, ell)

    def shortcuts(self) -> dict[str, Any]:
        """Its name, the one field of a scenario file it needs."""
        return {"channel": self.name}


def _no_printed_bound(channel: AlHourani, bound_height: bool) -> None:
    if not bound_height:
        raise ValueError(
            "bound_height=False (the printed eq. (22)) is for the free-space channel only, "
            f"not channel={channel.name!r}"
        )


Channel = FreeSpace | AlHourani
#: Every channel by its name (``Scenario(channel="al-hourani-urban")``, files, ``--set``).
CHANNELS: dict[str, Channel] = {
    "free-space": FreeSpace(),
    **{f"al-hourani-{env}": AlHourani(env) for env in AL_HOURANI_ENVIRONMENTS},
}
FREE_SPACE = "free-space"


def channel_from(channel: Any) -> Channel:
    """The channel part of a name or a part; ValueError naming the allowed values."""
    if isinstance(channel, (FreeSpace, AlHourani)):
        return channel
    if not isinstance(channel, str) or channel not in CHANNELS:
        raise ValueError(
            f"channel must be FreeSpace(), AlHourani(environment) or one of {', '.join(map(repr, CHANNELS))}, "
            f"got {channel!r}"
        )
    return CHANNELS[channel]


def elevation_deg(rho, H: float) -> np.ndarray:
    """Elevation angle (degrees) of the UAV at height H seen from a ground node rho m^2 away (horizontally)."""
    return np.degrees(np.arctan2(H, np.sqrt(np.asarray(rho, dtype=float))))


def los_probability(channel: Any, rho, H: float) -> np.ndarray:
    """P_LoS of ``channel`` (a name or a part) at squared horizontal distances rho (1 in free space)."""
    return channel_from(channel).los_probability(rho, H)


def gain_factor(channel: Any, rho, H: float) -> np.ndarray:
    """mu = P_LoS k_LoS + (1 - P_LoS) k_NLoS: the mean gain relative to free space (1 in free space)."""
    return channel_from(channel).gain_factor(rho, H)


def inverse_gain_of_rho(channel: Any, rho, H: float) -> np.ndarray:
    """D(rho) = (rho + H^2) / mu(rho) = beta0 / g, in m^2 (free space: rho + H^2)."""
    return channel_from(channel).inverse_gain(rho, H)


def psi_slope(channel: Any, rho, H: float) -> np.ndarray:
    """psi'(D(rho)) = 1 / D'(rho), the slope of the inverse function (m^2 per m^2); 0 above a node.

    D'(rho) = 1/mu + (k_LoS - k_NLoS) b P (1 - P) (180/pi) H / (2 sqrt(rho) mu^2): the
    second term, from the elevation angle, is infinite right above the node (D has a
    cusp there as a function of the position), so the slope is computed in the form
    sqrt(rho) / (sqrt(rho) / mu + C), which is finite everywhere.
    """
    return channel_from(channel).psi_slope(rho, H)


def inverse_gain_slope(channel: Any, rho, H: float) -> np.ndarray:
    """D'(rho), the derivative of the inverse gain in the squared horizontal distance (inf above a node)."""
    with np.errstate(divide="ignore"):
        return 1 / psi_slope(channel, rho, H)

"""What a design maximises or minimises: objectives as parts, given to :func:`ueejam.solve`.

- :class:`MaxEE`: the paper's energy efficiency (24), by SCA with Dinkelbach's method on
  (25) (Algorithm 1); ``MaxEE(jamming=False)`` designs as if there were no jammers ("Max EE
  without jamming", a benchmark of Section IV).
- :class:`MaxThroughput`: the sum rate alone (the other benchmark), by SCA.
- :class:`LeastEnergy` (beyond the paper): the least propulsion energy that delivers at
  least ``min_kbit`` kbit (physical, dt sum R), by SCA on the same bounds, no Dinkelbach:
  minimise E~ subject to dt sum R~^l >= min_kbit.

The algorithm names stay as shortcuts: ``solve(s, "max-ee")`` is ``solve(s, MaxEE())``.
Each objective states its ``kind``, which fixes how :func:`ueejam.subproblem.template` forms
the subproblem's objective from the bounds of (24) (F(lambda) of (25), the rate sum, or E~ with
the floor), and what number ranks its designs (``rank``, larger is better).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

from . import fields


@dataclass(frozen=True)
class MaxEE:
    """Maximise the energy efficiency sum R / E of (24) (Table I's convention; the physical one is dt times it).

    ``jamming=False`` designs on the scenario without its jammers ("Max EE without
    jamming"), and the design is then evaluated with them.
    """

    jamming: bool = True

    #: The subproblem's kind: which terms (25) needs (the compiled problem's shape).
    kind = "ee"
    #: Whether the subproblem needs the propulsion energy's bound E~.
    needs_energy = True

    @property
    def name(self) -> str:
        """The algorithm's name ("max-ee" or "max-ee-no-jamming")."""
        return "max-ee" if self.jamming else "max-ee-no-jamming"

    def rank(self, metrics: Any) -> float:
        """Table I's EE (the objective (24), kbit/J)."""
        return metrics.table1_energy_efficiency


@dataclass(frozen=True)
class MaxThroughput:
    """Maximise the sum throughput sum R of (24)'s numerator alone (the "Max Throughput" benchmark)."""

    kind = "throughput"
    needs_energy = False
    name = "max-throughput"

    def rank(self, metrics: Any) -> float:
        """Table I's sum throughput (kbit, sum of R[n] without dt)."""
        return metrics.table1_throughput_kbit


@dataclass(frozen=True)
class LeastEnergy:
    """Minimise the propulsion energy E (J) of a flight that delivers at least ``min_kbit`` kbit.

    ``min_kbit`` is physical: dt sum_n R[n] / 1e3, ``Metrics.throughput_kbit``. Each SCA
    step solves min E~ s.t. dt sum R~^l >= min_kbit on the bounds of (25); its expansion point
    is feasible (every bound is tight there), so the energy falls monotonically. A start
    that delivers less first climbs by Max-Throughput steps until it delivers the floor.
    """

    min_kbit: float

    kind = "energy"
    needs_energy = True
    name = "least-energy"

    def __post_init__(self) -> None:
        object.__setattr__(self, "min_kbit", fields.number("LeastEnergy.min_kbit", self.min_kbit, positive=True))

    def delivers(self, metrics: Any) -> bool:
        """Whether the design delivers the floor (to a relative 1e-9)."""
        return metrics.throughput_kbit >= self.min_kbit * (1 - 1e-9)

    def rank(self, metrics: Any) -> float:
        """-E (J) for a design that delivers the floor; below every such design, by its shortfall, otherwise."""
        if self.delivers(metrics):
            return -metrics.energy_j
        return -1e12 * (1 + (self.min_kbit - metrics.throughput_kbit) / self.min_kbit)


Objective = MaxEE | MaxThroughput | LeastEnergy
#: The algorithms' names, each an objective.
BY_NAME: dict[str, Objective] = {
    "max-ee": MaxEE(),
    "max-throughput": MaxThroughput(),
    "max-ee-no-jamming": MaxEE(jamming=False),
}
#: The kinds of subproblem (``MaxEE.kind`` ...), each with the terms it needs.
KINDS = ("ee", "throughput", "energy")


def objective_from(value: Any) -> Objective:
    """The objective of a name ("max-ee", ...) or an objective part; ValueError naming the allowed ones."""
    if isinstance(value, (MaxEE, MaxThroughput, LeastEnergy)):
        return value
    if isinstance(value, str) and value in BY_NAME:
        return BY_NAME[value]
    raise ValueError(
        f"unknown algorithm {value!r}; choose one of {', '.join(BY_NAME)}, or an objective: "
        "ueejam.MaxEE(), ueejam.MaxThroughput(), ueejam.LeastEnergy(min_kbit=...)"
    )

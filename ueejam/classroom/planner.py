"""The classroom explorer's planner: how each algorithm's result is obtained after a change (pure).

:func:`plan_solve` compares the new scenario with the previous result and returns a
:class:`SolvePlan`, which holds the values of the solve itself (the previous solution, its
path re-timed to the new slots, the benchmark solutions) and prints as the library call that
repeats it. :class:`SolveRecord` keeps a result with the plan that obtained it. The state
that carries the plans out is :class:`ueejam.classroom.explorer.Explorer`.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from ..algorithms import BENCHMARKS, Solution, design_scenario, resample
from ..initial import Trajectory
from ..options import SolveOptions
from ..scenario import Scenario
from ..subproblem import SolverError

#: The options of the explorer's solves: the library's defaults (robust with a radius > 0).
OPTIONS = SolveOptions()
#: The printed form of a start re-timed to the new slots, in :attr:`SolvePlan.call`.
RESAMPLED_CALL = "ueejam.resample(previous.trajectory, previous.scenario, scenario)"
#: The printed form of a result kept or evaluated again, in :attr:`SolvePlan.call`.
EVALUATE_CALL = "ueejam.evaluate(scenario, previous.q, previous.v, previous.a)"


@dataclass(frozen=True)
class SolvePlan:
    """How the explorer obtains one algorithm's result after a change (see :func:`plan_solve`).

    Both the solve's keyword arguments (:meth:`kwargs`) and its printed form (:attr:`call`)
    are derived from these fields.

    Attributes
    ----------
    algorithm : str
    how : str
        "unchanged" (keep the previous result), "re-evaluated" (the previous trajectory
        under the new jammers), "warm" (start from the previous solution), "warm
        (resampled)" (start from it re-timed to the new slots) or "cold".
    guaranteed : bool
        For Max EE: solved with both benchmarks, so its EE is at least theirs.
    start : Solution, Trajectory or None
        The start of a warm solve: the previous solution ("warm") or its path re-timed to the
        new slots ("warm (resampled)"); None for the automatic starts.
    benchmarks : tuple of Solution
        For a guaranteed Max EE: the benchmark solutions of the new scenario.
    previous : Solution or None
        The result kept ("unchanged") or evaluated again ("re-evaluated").
    """

    algorithm: str
    how: str
    guaranteed: bool = False
    start: Solution | Trajectory | None = None
    benchmarks: tuple[Solution, ...] = ()
    previous: Solution | None = None

    @property
    def solves(self) -> bool:
        """Whether the plan calls ``solve`` (False: the previous trajectory is kept or evaluated again)."""
        return self.how not in ("unchanged", "re-evaluated")

    def kwargs(self) -> dict[str, Any]:
        """The keyword arguments of the solve beyond its options: ``start``, ``benchmarks`` or ``guarantee=False``.

        Raises
        ------
        ValueError
            For a plan that does not solve (:attr:`solves` False).
        """
        if not self.solves:
            raise ValueError(f'a plan "{self.how}" evaluates the previous trajectory; it has no solve')
        out: dict[str, Any] = {} if self.start is None else {"start": self.start}
        if self.algorithm == "max-ee":
            out.update({"benchmarks": self.benchmarks} if self.guaranteed else {"guarantee": False})
        return out

    @property
    def call(self) -> str:
        """The library call that gives this result, to repeat it outside the explorer."""
        if not self.solves:
            return EVALUATE_CALL
        args = [f'"{self.algorithm}"', *(f"{k}={_spelled(k, v)}" for k, v in self.kwargs().items())]
        return f"ueejam.solve(scenario, {', '.join(args)})"


def _spelled(keyword: str, value: Any) -> str:
    """A keyword value of :meth:`SolvePlan.kwargs` as :attr:`SolvePlan.call` writes it for the reader."""
    if keyword == "start":
        return "previous" if isinstance(value, Solution) else RESAMPLED_CALL
    if keyword == "benchmarks":
        return f"[{', '.join(b.algorithm for b in value)}]"
    return repr(value)


def plan_solve(
    scenario: Scenario,
    algorithm: str,
    previous: Solution | None = None,
    previous_guaranteed: bool = False,
    benchmarks: Sequence[Solution] = (),
) -> SolvePlan:
    """Decide how to obtain ``algorithm``'s result for ``scenario`` from the ``previous`` one (pure).

    - no previous result, or another aircraft: "cold", ``ueejam.solve(scenario, alg)`` from the
      automatic starts;
    - the same scenario (and no guarantee to add): "unchanged";
    - a new scenario with the same design problem (Max EE without jamming when only the
      jammers, their power or radius changed): "re-evaluated", the previous trajectory under the
      new jammers, since neither the problem nor its solution changes;
    - the same slots (a jammer moved, added or removed, P_m or the jammer radius
      changed): "warm", ``start=previous``;
    - T or dt changed: "warm (resampled)", ``start=ueejam.resample(...)``, or "cold" when the
      previous path cannot be re-timed to the new slots.

    Max EE is ``guaranteed`` (solved with ``benchmarks=``) when ``benchmarks`` holds both
    benchmarks' solutions of ``scenario`` (the explorer solves them first when both are shown),
    and with ``guarantee=False`` otherwise.

    Parameters
    ----------
    scenario : Scenario
        The validated scenario to show.
    algorithm : str
    previous : Solution, optional
        The algorithm's previous result (None: solve from scratch).
    previous_guaranteed : bool
        Whether ``previous`` was a guaranteed Max EE.
    benchmarks : sequence of Solution
        The solutions obtained for ``scenario`` so far (those of other algorithms are ignored).
    """
    shown = tuple(b for name in BENCHMARKS for b in benchmarks if b.algorithm == name and b.scenario == scenario)
    guaranteed = algorithm == "max-ee" and len(shown) == len(BENCHMARKS)
    bench = shown if guaranteed else ()
    how = _how(scenario, algorithm, previous, previous_guaranteed or not guaranteed)
    if how in ("unchanged", "re-evaluated"):
        return SolvePlan(algorithm, how, guaranteed and how == "unchanged", previous=previous)
    if how == "warm":
        return SolvePlan(algorithm, how, guaranteed, start=previous, benchmarks=bench)
    start = _resampled(previous, scenario) if how == "warm (resampled)" else None
    return SolvePlan(algorithm, how if start is not None else "cold", guaranteed, start=start, benchmarks=bench)


def _how(scenario: Scenario, algorithm: str, previous: Solution | None, keeps_guarantee: bool) -> str:
    """How :func:`plan_solve` obtains the result, before any re-timing ("cold" ... "warm (resampled)")."""
    if previous is None or previous.scenario.aircraft != scenario.aircraft:  # another power model: start afresh
        return "cold"
    if previous.scenario == scenario and keeps_guarantee:
        return "unchanged"
    if previous.scenario != scenario and design_scenario(previous.scenario, algorithm, OPTIONS) == design_scenario(
        scenario, algorithm, OPTIONS
    ):
        return "re-evaluated"
    jammers = dict(jammers=scenario.jammers, P_m=scenario.P_m, jammer_radius=scenario.jammer_radius)
    return "warm" if previous.scenario.replace(**jammers) == scenario else "warm (resampled)"


def _resampled(previous: Solution, scenario: Scenario) -> Trajectory | None:
    """The previous path re-timed to the slots of ``scenario``, or None when it cannot be."""
    try:
        return resample(previous.trajectory, previous.scenario, scenario)
    except (ValueError, SolverError):
        return None


@dataclass(frozen=True)
class SolveRecord:
    """One algorithm's result in the explorer, and the plan that obtained it.

    Attributes
    ----------
    solution : Solution
    plan : SolvePlan
    shared : bool
        Loaded from the class's results (another student solved it; see ``ueejam.classroom.server``).
    """

    solution: Solution
    plan: SolvePlan
    shared: bool = False

    @property
    def how(self) -> str:
        """ "cold", "warm", "warm (resampled)" or "re-evaluated" (see :func:`plan_solve`)."""
        return self.plan.how

    @property
    def call(self) -> str:
        """The library call that produced ``solution``."""
        return self.plan.call

    @property
    def guaranteed(self) -> bool:
        """For Max EE: solved with both benchmarks, so its EE is at least theirs."""
        return self.plan.guaranteed

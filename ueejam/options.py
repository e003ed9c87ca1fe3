"""The options of :func:`ueejam.solve`, defined, checked and documented in one place.

:class:`SolveOptions` is a frozen, validated, hashable dataclass like
:class:`~ueejam.scenario.Scenario`. ``solve(s, "max-ee", mu=1e-4)`` and
``solve(s, "max-ee", options=SolveOptions(mu=1e-4))`` are the same call; the result
cache keys on the options and ``Solution.options`` is them.

Adding an option is one place: a field of :class:`SolveOptions` with its default and its
check (``_option(default, check)``) and a line in the class's docstring; the stage of
:func:`ueejam.solve` that needs it then reads ``options.<name>``. The keyword of
``solve``, the cache key, the sweeps and ``Solution.options`` follow by themselves.
"""

from __future__ import annotations

import dataclasses
import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

from .initial import Trajectory, hover, hover_best, hover_source, loiter, over_source, straight_line
from .subproblem import SOLVER_OPTIONS

#: Named starting points, each name with the function that builds the start for a scenario.
NAMED_STARTS: Mapping[str, Callable] = {
    "straight": straight_line,
    "over-source": over_source,
    "loiter-ccw": functools.partial(loiter, turn="ccw"),
    "loiter-cw": functools.partial(loiter, turn="cw"),
    "hover-ccw": functools.partial(hover, turn="ccw"),
    "hover-cw": functools.partial(hover, turn="cw"),
    "hover-source": hover_source,
    "hover-best": hover_best,
}
#: What ``start="auto"`` ranks, for each objective: every one of these that exists.
AUTO_STARTS = {
    "ee": ("straight", "over-source", "loiter-ccw", "loiter-cw", "hover-source"),
    "throughput": ("hover-ccw", "hover-cw", "over-source", "straight", "hover-best"),
    "energy": ("straight", "over-source", "loiter-ccw", "loiter-cw", "hover-source"),
}
#: SCA iterations from each start of "auto" on the first stage's slots before they are ranked (0:
#: ranked by the start's own objective); the best one goes on. Whether these counts pick the same
#: starts as longer rankings in Table I's cases is measured, not stated here: rank each start of
#: ``AUTO_STARTS`` yourself (``solve(s, alg, start=name)``), as the book's "beyond Algorithm 1" page
#: does, and ``python -m benchmarks solver`` times the default against Algorithm 1 as printed.
AUTO_RANK_ITERATIONS = {"ee": 1, "throughput": 0, "energy": 1}
#: Values of ``strategy``; see :class:`SolveOptions`.
STRATEGIES = ("coarse-to-fine", "merged", "algorithm1")


def _option(default: Any, check: Callable[[str, Any], Any]) -> Any:
    """A field of :class:`SolveOptions`: its default and the function that checks (and normalises) a value."""
    return field(default=default, metadata={"check": check})


def _positive(name: str, value: Any) -> float:
    if isinstance(value, bool) or not isinstance(value, (int, float)) or not (math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def _count(name: str, value: Any) -> int:
    if isinstance(value, bool) or not isinstance(value, int) or value < 1:
        raise ValueError(f"{name} must be an integer >= 1, got {value!r}")
    return value


def _flag(name: str, value: Any) -> bool:
    if not isinstance(value, bool):
        raise ValueError(f"{name} must be True or False, got {value!r}")
    return value


def _strategy(name: str, value: Any) -> str:
    if value not in STRATEGIES:
        raise ValueError(f"unknown {name} {value!r}; choose one of {', '.join(STRATEGIES)}")
    return value


def _start(name: str, value: Any) -> str | Trajectory | tuple:
    """A start name, "auto", a Trajectory or Solution, or a non-empty list of names and trajectories (a tuple)."""
    if isinstance(value, (list, tuple)):
        if not value:
            raise ValueError(f"{name} must name at least one starting point")
        if "auto" in value:
            raise ValueError(f'{name}="auto" cannot be combined with other starts')
        return tuple(_start(name, v) for v in value)
    if value == "auto" or (isinstance(value, str) and value in NAMED_STARTS) or hasattr(value, "q"):
        return value  # a Trajectory or a Solution has q, v, a (checked against the scenario when solving)
    raise ValueError(
        f"{name} must be one of {', '.join(('auto', *NAMED_STARTS))}, a Trajectory, a Solution, "
        f"or a list of these; got {value!r}"
    )


def _solver_options(name: str, value: Any) -> tuple[tuple[str, Any], ...]:
    """Clarabel settings as sorted (name, value) pairs, so that the options stay hashable."""
    if value is None:
        return ()
    items = value.items() if isinstance(value, Mapping) else value
    try:
        pairs = tuple(sorted((str(k), v) for k, v in items))
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be a dict of Clarabel settings, got {value!r}") from None
    return pairs


@dataclass(frozen=True)
class SolveOptions:
    """How :func:`ueejam.solve` runs: starts, strategy, thresholds and the guarantee.

    Every field is checked when the options are made (ValueError naming it); a value
    is normalised (numbers to float, lists to tuples, ``solver_options`` to sorted
    pairs), so equal options compare and hash equal.

    Attributes
    ----------
    start : str, Trajectory, Solution, or a list of them
        Starting point(s): "straight" (the constant-velocity line, the initial point of
        the paper's reference, :ref:`erratum-start`), "over-source" (see
        :func:`ueejam.over_source`), "loiter-ccw" and "loiter-cw" (the most
        energy-efficient circle round the source, flown either way, see
        ``ueejam.initial.loiter``), "hover-ccw" and "hover-cw" (a small circle over
        the point of highest rate, see ``ueejam.initial.hover``), "hover-source" and
        "hover-best" (a UAV that hovers: stop and hover over the source, or over the point of
        highest rate, see ``ueejam.initial.hover_path``), a
        feasible trajectory, or "auto" (default). Several starts each run SCA and the
        best result is returned; a given trajectory is itself a candidate. "auto" ranks
        every start of :data:`~ueejam.options.AUTO_STARTS` that exists on the first stage's
        slots (the coarse ones of "coarse-to-fine"), after
        :data:`~ueejam.options.AUTO_RANK_ITERATIONS` SCA
        iterations from each, and only the best goes on to convergence and refinement.
    strategy : {"coarse-to-fine", "merged", "algorithm1"}
        "algorithm1" is the paper's nested loops: SCA outside, Dinkelbach's loop on (25)
        inside. "merged" makes one convex solve per SCA iteration, with lambda the EE of
        the current point (each step still cannot lower the EE). "coarse-to-fine"
        (default) is "merged" that first converges on ``coarse_dt`` slots, maps the
        result to the scenario's slots (:func:`ueejam.resample`) and converges there;
        where that first stage does not apply it is "merged", and the solution's options
        say so.
    mu : float
        Outer threshold: relative change of the objective of (24); the paper's 1e-3.
    eta : float
        Inner threshold on ``|F(lambda)|`` of (25) in kbit; the paper's 10.
    max_outer, max_inner : int
        Iteration caps; hitting one leaves ``Solution.converged`` False.
    coarse_dt : float
        Slot length of the first stage of "coarse-to-fine", for the EE algorithms
        (skipped when it is not coarser than the scenario's dt or T is not a whole number
        of coarse slots).
    guarantee : bool
        For "max-ee": never return a trajectory worse than the two benchmarks (solved
        with the same options, or given as ``benchmarks=``), which are feasible points of
        the Max-EE problem (:ref:`erratum-benchmarks`). If the better of them under jamming has a
        higher EE than the SCA results, SCA runs from it too; no SCA step lowers the EE of
        its start, which stays a candidate.
    solver_options : dict
        Extra Clarabel settings, over ueejam's own ({clarabel}, from
        :data:`ueejam.subproblem.SOLVER_OPTIONS`, which says why) and Clarabel's defaults.
    bound_height : bool
        Keep H^2 in the jammer-distance bound (22) (default); False uses the bound as
        printed in the paper (:ref:`erratum-height`).
    robust : bool
        Beyond the paper: with jammer radii > 0 (``Scenario.jammer_radius``), "max-ee" and
        "max-throughput" design for the worst case, every jammer at the point of its disk
        nearest the UAV, and the guarantee compares the benchmarks' worst-case EE (default).
        False designs for the listed positions (the paper's design). A design with no
        radius > 0 has nothing to be robust against, and its options say False.
    """

    start: Any = _option("auto", _start)
    strategy: str = _option("coarse-to-fine", _strategy)
    mu: float = _option(1e-3, _positive)
    eta: float = _option(10.0, _positive)
    max_outer: int = _option(200, _count)
    max_inner: int = _option(50, _count)
    coarse_dt: float = _option(2.0, _positive)
    guarantee: bool = _option(True, _flag)
    solver_options: tuple[tuple[str, Any], ...] = _option((), _solver_options)
    bound_height: bool = _option(True, _flag)
    robust: bool = _option(True, _flag)

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            object.__setattr__(self, f.name, f.metadata["check"](f.name, getattr(self, f.name)))

    def replace(self, **changes: Any) -> SolveOptions:
        """A copy with some options changed (checked; an unknown name is a ValueError listing the allowed ones)."""
        unknown = sorted(set(changes) - set(option_names()))
        if unknown:
            raise ValueError(
                f"unknown option(s) {', '.join(unknown)} of ueejam.solve; allowed: {', '.join(option_names())}"
            )
        return dataclasses.replace(self, **changes) if changes else self

    @property
    def named_start(self) -> bool:
        """True when every start is a name ("auto" included), not a given trajectory."""
        starts = self.start if isinstance(self.start, tuple) else (self.start,)
        return all(isinstance(s, str) for s in starts)

    @property
    def clarabel(self) -> dict[str, Any]:
        """``solver_options`` as the dict of keyword arguments for the solver."""
        return dict(self.solver_options)


SolveOptions.__doc__ = SolveOptions.__doc__.replace(
    "{clarabel}", ", ".join(f"``{k}={v:g}``" for k, v in SOLVER_OPTIONS.items())
)


#: Table I's options, every one written out, so that a change of a default of :class:`SolveOptions`
#: does not change Table I unseen: every named start ranked after one SCA step ("auto"), the paper's
#: straight line among them; coarse-to-fine on 2 s slots; the paper's thresholds; the benchmark
#: guarantee; H^2 kept in (22). ``solver_options=()`` is ueejam's own Clarabel settings
#: (:data:`ueejam.subproblem.SOLVER_OPTIONS`), which Table I depends on too.
TABLE1_SETTINGS: Mapping[str, Any] = {
    "start": "auto",
    "strategy": "coarse-to-fine",
    "mu": 1e-3,
    "eta": 10.0,
    "max_outer": 200,
    "max_inner": 50,
    "coarse_dt": 2.0,
    "guarantee": True,
    "solver_options": (),
    "bound_height": True,
    "robust": True,
}
#: The options of Table I's runs, every one pinned (:data:`TABLE1_SETTINGS`).
TABLE1_OPTIONS = SolveOptions(**TABLE1_SETTINGS)
#: Algorithm 1 as printed: the nested loops from the straight-line start, at the scenario's slots
#: only, with no guarantee (the straightforward strategy of ``python -m benchmarks solver``).
AS_PRINTED = SolveOptions(strategy="algorithm1", start="straight", guarantee=False)


def option_names() -> tuple[str, ...]:
    """The names of the options, in the order of :class:`SolveOptions`."""
    return tuple(f.name for f in dataclasses.fields(SolveOptions))


def solve_options(options: SolveOptions | None = None, **changes: Any) -> SolveOptions:
    """``options`` (default ``SolveOptions()``) with keyword ``changes``: the options of one solve call."""
    if options is not None and not isinstance(options, SolveOptions):
        raise ValueError(f"options must be a SolveOptions, got {type(options).__name__}")
    return (options or SolveOptions()).replace(**changes)


def _start_words(start: Any) -> str:
    """A named start, a trajectory or a solution, in words."""
    if isinstance(start, str):
        return f'"{start}"'
    label = getattr(start, "label", None) or getattr(start, "algorithm", None)
    return f"the given trajectory ({label})" if label else "the given trajectory"


def describe_start(options: SolveOptions | None = None, objective: str = "ee") -> str:
    """The start that ``options`` (default ``SolveOptions()``) give SCA, as a sentence for the book.

    Generated from the options and from :data:`AUTO_STARTS`, :data:`AUTO_RANK_ITERATIONS`
    and ``coarse_dt``, so a page that glues it cannot contradict what ``solve`` does.
    ``objective`` is "ee" (Max EE, Max EE without jamming), "throughput" (Max Throughput) or
    "energy" (the least energy).

    Examples
    --------
    >>> describe_start(SolveOptions(start="straight"))
    'start="straight": SCA runs from "straight" alone'
    """
    if objective not in AUTO_STARTS:
        raise ValueError(f"objective must be one of {', '.join(AUTO_STARTS)}, got {objective!r}")
    options = options or SolveOptions()
    start = options.start
    if start == "auto":
        names = AUTO_STARTS[objective]
        listed = ", ".join(f'"{n}"' for n in names[:-1]) + f' and "{names[-1]}"'
        k = min(AUTO_RANK_ITERATIONS[objective], options.max_outer)
        measure = {"ee": "EE", "throughput": "sum throughput", "energy": "energy"}[objective]
        stage = (
            f"on {options.coarse_dt:g} s slots (the first stage of coarse-to-fine, where it applies)"
            if options.strategy == "coarse-to-fine"
            else "on the scenario's slots"
        )
        if k:
            ranked = f"each take {k} SCA iteration{'s' if k > 1 else ''} {stage}, are ranked by their {measure}"
        else:
            ranked = f"are ranked by their own {measure} {stage}, before any SCA iteration"
        return (
            f'start="auto": the {len(names)} named starts {listed} (each where it exists) {ranked}, '
            "and only the best goes on to convergence"
        )
    if isinstance(start, tuple):
        return f"SCA runs from each of {', '.join(_start_words(s) for s in start)}, and the best result is kept"
    if isinstance(start, str):
        return f'start="{start}": SCA runs from "{start}" alone'
    return f"SCA runs from {_start_words(start)} alone"

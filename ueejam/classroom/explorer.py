"""The classroom explorer's state, without widgets: parameters, warm-started solves, the result on show.

:class:`Explorer` holds the current parameters (T, dt, jammers, P_m, jammer radius, algorithms);
:meth:`Explorer.update` solves them synchronously, each algorithm as
:func:`~ueejam.classroom.planner.plan_solve` decides from the previous result, and keeps the
records; :meth:`Explorer.metrics` and :meth:`Explorer.draw` show them through
:mod:`ueejam.classroom.render`. A test or a script drives it directly; the ipywidgets front end
(:mod:`ueejam.classroom.widgets`) runs it in a :class:`~ueejam.classroom.worker.LatestWorker`.

With a jammer radius > 0 (beyond the paper) the designs are robust. ``python -m benchmarks
explorer`` times the re-solves (``benchmarks/solver.py``, outside the package).
"""

from __future__ import annotations

import dataclasses
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from typing import Any

from matplotlib.figure import Figure

from ..aircraft import AIRCRAFT_NAMES
from ..algorithms import ALGORITHMS, TABLE_ORDER, Solution, solve, with_scenario
from ..scenario import Scenario
from ..subproblem import SolverError
from . import render
from .planner import OPTIONS, SolvePlan, SolveRecord, plan_solve
from .render import COLUMNS as COLUMNS  # re-exported: the explorer's names before its split stay importable here
from .render import EE_LABEL as EE_LABEL
from .render import TABLE1_LABEL as TABLE1_LABEL
from .render import WORST_COLUMN as WORST_COLUMN
from .worker import Superseded

#: The explorer's default slot length in s, coarse enough to re-solve live.
LIVE_DT = 2.0
#: Slot lengths offered by the widget, as (label, seconds).
DT_CHOICES = (("2 s (live)", 2.0), ("1 s", 1.0), ("0.5 s (the paper's; slow)", 0.5))
#: Where "add jammer" puts the next jammer, the paper's positions first (Table I, Fig. 5's square).
_NEW_JAMMER_SPOTS = ((0.0, 0.0), (500.0, 500.0), (300.0, 800.0), (-300.0, 500.0), (-500.0, 900.0), (0.0, 500.0))


class Explorer:
    """Parameters of the classroom explorer, their warm-started solutions, metrics and figure.

    The scenario is ``base`` (default ``Scenario()``, the paper's values) with the
    explorer's flight time ``T``, slot length ``dt`` (default 2 s for live use; 0.5 s is
    the paper's), jammer positions, one power ``P_m`` and one position-error radius
    ``jammer_radius`` for all jammers (0, the paper: positions known). Nothing is
    validated until :meth:`update` (or :meth:`scenario`) builds the Scenario, so a
    refused value leaves the last good result in place with its message in ``error``.

    :meth:`update` solves each shown algorithm as :func:`~ueejam.classroom.planner.plan_solve`
    decides: cold at first (or with ``cold=True``), then warm from the previous result, re-timed
    when T or dt changed, or only re-evaluated when the algorithm's design problem did not change.
    The call is kept in ``records[alg].call``. Max EE keeps the library's guarantee
    (never worse than the benchmarks) when both benchmarks are shown: they are solved
    first, for the same scenario, and passed as ``benchmarks=``. With a benchmark hidden,
    Max EE is solved with ``guarantee=False`` rather than paying for hidden benchmark
    solves on every change.

    A warm start follows the previous local optimum, so after a change its result can
    differ from a cold solve of the same scenario, either way; ``update(cold=True)``
    solves from scratch.

    Parameters
    ----------
    base : Scenario, optional
        Everything the explorer does not change (geometry, radio, UAV limits).
    T, dt : float, optional
        Flight time (default ``base.T``) and slot length (default :data:`LIVE_DT`), s.
    jammers : iterable of (x, y), optional
        Jammer positions in metres (default ``base.jammers``).
    P_m : float, optional
        Power of every jammer in W (default ``base.P_m``).
    jammer_radius : float, optional
        Radius in m of every jammer's position-error disk (default ``base.jammer_radius``);
        with a radius > 0 "max-ee" and "max-throughput" design for the worst case.
    aircraft : {"fixed-wing", "rotary-wing"}, optional
        The UAV's power model (default ``base.aircraft``); another aircraft than the base's
        takes that aircraft's least speed v_min (3 m/s fixed-wing, 0 rotary-wing).
    algorithms : iterable of str
        Algorithms to show, from ``ueejam.ALGORITHMS``.
    shared : object, optional
        The class this explorer belongs to (a ``ueejam.classroom.server.SharedSolves``): results
        shared with the other students and solves queued with theirs (``SharedSolves.solve``); None (default) alone.
    """

    def __init__(
        self,
        base: Scenario | None = None,
        *,
        T: float | None = None,
        dt: float = LIVE_DT,
        jammers: Iterable[Sequence[float]] | None = None,
        P_m: float | None = None,
        jammer_radius: float | None = None,
        aircraft: str | None = None,
        algorithms: Iterable[str] = ALGORITHMS,
        shared=None,
    ):
        self.base = base if base is not None else Scenario()
        power = self.base.P_m if P_m is None else P_m
        if isinstance(power, (tuple, list)):
            raise ValueError("the explorer uses one jammer power P_m for all jammers; give a single number")
        self.T = self.base.T if T is None else T
        self.dt = dt
        self.P_m = power
        radius = self.base.jammer_radius if jammer_radius is None else jammer_radius
        if isinstance(radius, (tuple, list)):
            raise ValueError("the explorer uses one jammer_radius for all jammers; give a single number")
        self.jammer_radius = radius
        self.aircraft = self.base.aircraft.name if aircraft is None else aircraft
        self.jammers = [tuple(j) for j in (self.base.jammers if jammers is None else jammers)]
        self.algorithms = _check_algorithms(algorithms)
        self.error: str | None = None
        self.last_update_s: float | None = None
        self._records: dict[str, SolveRecord] = {}
        self._shown: tuple[str, ...] = ()
        self._scenario: Scenario | None = None
        self._lock = threading.Lock()
        self.shared = shared

    # ----------------------------------------------------------------- parameters
    def set(self, **changes: Any) -> None:
        """Change parameters: any of
        ``T``, ``dt``, ``P_m``, ``jammer_radius``, ``aircraft``, ``jammers``, ``algorithms``."""
        allowed = ("T", "dt", "P_m", "jammer_radius", "aircraft", "jammers", "algorithms")
        unknown = sorted(set(changes) - set(allowed))
        if unknown:
            raise ValueError(f"unknown explorer parameter(s) {', '.join(unknown)}; allowed: {', '.join(allowed)}")
        if "algorithms" in changes:
            changes["algorithms"] = _check_algorithms(changes["algorithms"])
        if "jammers" in changes:
            changes["jammers"] = [tuple(j) for j in changes["jammers"]]
        with self._lock:
            for name, value in changes.items():
                setattr(self, name, value)

    def add_jammer(self, x: float | None = None, y: float | None = None) -> int:
        """Add a jammer at (x, y), by default at the first free paper position; returns its index."""
        with self._lock:
            if x is None or y is None:
                free = [p for p in _NEW_JAMMER_SPOTS if p not in self.jammers]
                x, y = free[0] if free else (0.0, 500.0)
            self.jammers = [*self.jammers, (x, y)]
            return len(self.jammers) - 1

    def remove_jammer(self, index: int) -> None:
        """Remove the jammer at ``index``."""
        with self._lock:
            self._check_index(index)
            self.jammers = [j for i, j in enumerate(self.jammers) if i != index]

    def move_jammer(self, index: int, x: float | None = None, y: float | None = None) -> None:
        """Move jammer ``index`` to a new x and/or y (m)."""
        with self._lock:
            self._check_index(index)
            old = self.jammers[index]
            new = (old[0] if x is None else x, old[1] if y is None else y)
            self.jammers = [new if i == index else j for i, j in enumerate(self.jammers)]

    def _check_index(self, index: int) -> None:
        if not 0 <= index < len(self.jammers):
            raise IndexError(f"no jammer {index}: there are {len(self.jammers)}")

    def scenario(self) -> Scenario:
        """The validated Scenario of the current parameters (raises ValueError as the library does)."""
        with self._lock:
            return self.base.replace(**self._params())

    def _params(self) -> dict[str, Any]:
        """The fields of the scenario that the explorer sets (call with the lock held)."""
        params = dict(T=self.T, dt=self.dt, jammers=tuple(self.jammers), P_m=self.P_m, jammer_radius=self.jammer_radius)
        if self.aircraft != self.base.aircraft.name:
            if self.aircraft not in AIRCRAFT_NAMES:
                raise ValueError(
                    f"aircraft must be one of {', '.join(map(repr, AIRCRAFT_NAMES))}, got {self.aircraft!r}"
                )
            params.update(aircraft=self.aircraft)  # another aircraft, with its own defaults (v_min above all)
        return params

    # ----------------------------------------------------------------- solving
    def update(self, stop: Callable[[], bool] | None = None, cold: bool = False) -> bool:
        """Solve the current parameters for every shown algorithm (synchronously).

        Parameters
        ----------
        stop : callable, optional
            Polled between algorithms and after every SCA iteration; when it returns
            True the update raises :class:`~ueejam.classroom.worker.Superseded` and changes nothing.
        cold : bool
            Solve from scratch instead of warm-starting.

        Returns
        -------
        bool
            True with a new result; False when the library refused the scenario or a
            solve failed: ``error`` then holds the library's message and the previous
            result stays.
        """
        t0 = time.perf_counter()
        stop = stop or (lambda: False)
        with self._lock:
            algorithms, records = self.algorithms, dict(self._records)
        try:
            with self._lock:
                params = self._params()
            scenario = self.base.replace(**params)
            if self.shared is None:
                new = self._solve_all(scenario, algorithms, records, stop, cold)
            else:  # through the class: its results, else a solve in turn (None: superseded while queued)
                new = self.shared.solve(
                    scenario,
                    algorithms,
                    cold or not any(a in records for a in algorithms),
                    lambda: self._solve_all(scenario, algorithms, records, stop, cold),
                    stop,
                )
                if new is None:
                    raise Superseded()
        except (ValueError, SolverError) as exc:
            if stop():
                raise Superseded() from exc
            with self._lock:
                self.error = str(exc)
            return False
        if stop():
            raise Superseded()
        with self._lock:
            self._records.update(new)  # hidden algorithms keep theirs, for later warm starts
            self._shown = tuple(new)
            self._scenario = scenario
            self.error = None
            self.last_update_s = time.perf_counter() - t0
        return True

    def _solve_all(
        self,
        scenario: Scenario,
        algorithms: tuple[str, ...],
        records: dict[str, SolveRecord],
        stop: Callable[[], bool],
        cold: bool,
    ) -> dict[str, SolveRecord]:
        """Plan and carry out each shown algorithm's solve, benchmarks first (Max EE's guarantee uses them)."""
        new: dict[str, SolveRecord] = {}
        for alg in (a for a in TABLE_ORDER if a in algorithms):
            if stop():
                raise Superseded()
            prev = None if cold else records.get(alg)
            done = [r.solution for r in new.values()]
            plan = plan_solve(scenario, alg, prev and prev.solution, bool(prev and prev.guaranteed), done)
            new[alg] = prev if plan.how == "unchanged" else SolveRecord(_carry_out(plan, scenario, stop), plan)
        return new

    # ----------------------------------------------------------------- results
    @property
    def records(self) -> dict[str, SolveRecord]:
        """The shown algorithms' records from the last good update."""
        return self._on_show()[1]

    @property
    def results(self) -> dict[str, Solution]:
        """The shown algorithms' solutions from the last good update."""
        return {alg: r.solution for alg, r in self.records.items()}

    def _on_show(self) -> tuple[Scenario | None, dict[str, SolveRecord]]:
        """The result on show, read at once: its scenario and the shown algorithms' records."""
        with self._lock:
            return self._scenario, {alg: self._records[alg] for alg in self._shown}

    @property
    def shown_scenario(self) -> Scenario | None:
        """The scenario of the result on show (None before the first good update)."""
        return self._scenario

    def metrics(self) -> list[dict[str, Any]]:
        """One row per shown algorithm (:func:`ueejam.classroom.render.metric_rows`)."""
        return render.metric_rows(self.records)

    def metrics_html(self) -> str:
        """The metrics as an HTML table, with a sentence on what they mean above it.

        See :func:`ueejam.classroom.render.metrics_html`; with a jammer radius > 0 the
        worst-case EE follows the EE column.
        """
        scenario, records = self._on_show()
        return render.metrics_html(scenario, render.metric_rows(records))

    def draw(self, fig: Figure | None = None) -> Figure:
        """Draw the map with the trajectories (left) and the speed profiles (right) into ``fig``.

        The figure's size and text follow the current matplotlib style (:meth:`figure_png`
        draws in the projector style). Before the first good update the map shows the
        current parameters' scenario, if it is valid.
        """
        scenario, records = self._on_show()
        drawn = scenario if scenario is not None else self._valid_scenario()
        return render.draw(fig if fig is not None else Figure(), drawn, {alg: r.solution for alg, r in records.items()})

    def figure_png(self, dpi: float | None = None) -> bytes:
        """:meth:`draw` in the projector style, as PNG bytes (:func:`ueejam.classroom.render.figure_png`).

        In a class (``shared``), a figure that a kernel has drawn already comes from the
        class: the same bytes, without drawing them again.
        """
        scenario, records = self._on_show()
        if scenario is None:  # nothing on show yet: the parameters' map, drawn here
            return render.figure_png(self._valid_scenario(), {}, dpi)
        return render.figure_png(scenario, {alg: r.solution for alg, r in records.items()}, dpi, self.shared)

    def _valid_scenario(self) -> Scenario | None:
        """:meth:`scenario`, or None when the library refuses the current parameters."""
        try:
            return self.scenario()
        except ValueError:
            return None


def _carry_out(plan: SolvePlan, scenario: Scenario, stop: Callable[[], bool]) -> Solution:
    """The solution that ``plan`` obtains for ``scenario``: the previous trajectory evaluated again, or a solve."""
    if plan.how == "re-evaluated":
        t0 = time.perf_counter()
        sol = with_scenario(plan.previous, scenario)
        return dataclasses.replace(sol, wall_time=time.perf_counter() - t0, total_solves=0, total_solver_time=0.0)

    def callback(iteration, trajectory) -> None:
        if stop():
            raise Superseded()

    return solve(scenario, plan.algorithm, options=OPTIONS, callback=callback, **plan.kwargs())


def _check_algorithms(algorithms: Iterable[str]) -> tuple[str, ...]:
    if isinstance(algorithms, str):
        algorithms = [algorithms]
    algorithms = tuple(algorithms)
    unknown = [a for a in algorithms if a not in ALGORITHMS]
    if unknown:
        raise ValueError(f"unknown algorithm(s) {', '.join(map(repr, unknown))}; choose from {', '.join(ALGORITHMS)}")
    return tuple(a for a in ALGORITHMS if a in algorithms)

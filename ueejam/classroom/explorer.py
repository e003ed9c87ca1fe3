"""The classroom explorer's logic, without widgets: parameters, warm-started solves, metrics, figure.

:class:`Explorer` holds the current parameters (T, dt, jammers, P_m, jammer radius, algorithms);
:meth:`Explorer.update` solves them synchronously, each algorithm as
:func:`plan_solve` decides from the previous result; :meth:`Explorer.metrics` and
:meth:`Explorer.draw` show the result. A test or a script drives it directly; the
ipywidgets front end (:mod:`ueejam.classroom.widgets`) runs it in a :class:`~ueejam.classroom.worker.LatestWorker`.

EE is shown in physical kbit per joule, dt * sum R / E, which does not depend on the slot
length (:ref:`erratum-units`); Table I's sum R / E appears only under the label
:data:`TABLE1_LABEL`. With a jammer radius > 0 (beyond the paper) the designs are robust,
the map shades the disks, and the worst-case EE (``ueejam.evaluate_worst_case``) is shown
beside the EE at the listed positions. ``python -m benchmarks explorer`` times the re-solves
(``benchmarks/solver.py``, outside the package).
"""

from __future__ import annotations

import dataclasses
import html
import io
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..aircraft import AIRCRAFT_NAMES, DEFAULT_V_MIN
from ..algorithms import (
    ALGORITHMS,
    BENCHMARKS,
    LABELS,
    TABLE_ORDER,
    Solution,
    design_scenario,
    resample,
    solve,
    with_scenario,
)
from ..model import SUMMARY_LABELS, evaluate_worst_case
from ..options import SolveOptions
from ..plotting import ee_sentence, plot_speeds, plot_trajectories, shared_legend, style
from ..scenario import Scenario
from ..subproblem import SolverError
from .worker import Superseded

#: The explorer's default slot length in s, coarse enough to re-solve live.
LIVE_DT = 2.0
#: Slot lengths offered by the widget, as (label, seconds).
DT_CHOICES = (("2 s (live)", 2.0), ("1 s", 1.0), ("0.5 s (the paper's; slow)", 0.5))
#: Label of the physical energy efficiency, the one the explorer compares.
EE_LABEL = SUMMARY_LABELS["energy_efficiency"]
#: Label of Table I's energy efficiency wherever the explorer shows it.
TABLE1_LABEL = SUMMARY_LABELS["table1_energy_efficiency"]
#: Columns of :meth:`Explorer.metrics_html`: key of :meth:`Explorer.metrics`, a short header
#: (one line on a projector) and the header's tooltip. One EE column, the physical one;
#: Table I's convention is in the EE cells' tooltips and the table's note.
COLUMNS = {
    "label": ("design", "the algorithm that designed the trajectory"),
    "energy_efficiency": ("EE (kbit/J)", f"{EE_LABEL}: kilobits delivered per joule, for any slot length"),
    "throughput_mbit": ("data (Mbit)", "throughput dt·ΣR, megabits delivered in the flight"),
    "energy_kj": ("energy (kJ)", "propulsion energy of the flight, eq. (9)"),
    "average_speed": ("speed (m/s)", "average speed"),
}
#: The column shown after the EE column when a jammer radius is > 0 (key, (header, tooltip)).
WORST_COLUMN = (
    "worst_energy_efficiency",
    (
        "worst case",
        "worst-case EE (kbit/J): every jammer at the point of its disk nearest the UAV in "
        "every slot (ueejam.evaluate_worst_case), at most the EE of any placement",
    ),
)
#: Number formats of the columns in :meth:`Explorer.metrics_html` (the rest as text).
_FORMATS = dict(
    energy_efficiency="{:.4f}",
    worst_energy_efficiency="{:.4f}",
    throughput_mbit="{:.2f}",
    energy_kj="{:.1f}",
    average_speed="{:.1f}",
)
#: The options of the explorer's solves: the library's defaults (robust with a radius > 0).
OPTIONS = SolveOptions()
#: Where "add jammer" puts the next jammer, the paper's positions first (Table I, Fig. 5's square).
_NEW_JAMMER_SPOTS = ((0.0, 0.0), (500.0, 500.0), (300.0, 800.0), (-300.0, 500.0), (-500.0, 900.0), (0.0, 500.0))


#: How each keyword of a planned solve is printed in :attr:`SolvePlan.call`.
_SHOWN = {
    "previous": "previous",
    "benchmarks": "[max-throughput, max-ee-no-jamming]",
    "False": "False",
    "resampled": "ueejam.resample(previous.trajectory, previous.scenario, scenario)",
}


@dataclass(frozen=True)
class SolvePlan:
    """How the explorer obtains one algorithm's result after a change (see :func:`plan_solve`).

    Both the call that :meth:`Explorer.update` makes (:meth:`keywords`) and its printed form
    (:attr:`call`) are derived from these fields.

    Attributes
    ----------
    algorithm : str
    how : str
        "unchanged" (keep the previous result), "re-evaluated" (the previous trajectory
        under the new jammers), "warm" (start from the previous solution), "warm
        (resampled)" (start from it re-timed to the new slots) or "cold".
    guaranteed : bool
        For Max EE: solved with both benchmarks, so its EE is at least theirs.
    """

    algorithm: str
    how: str
    guaranteed: bool = False

    def keywords(self) -> dict[str, str]:
        """The keyword arguments of the solve, each as a name: "previous", "resampled", "benchmarks" or "False"."""
        start = {"warm": "previous", "warm (resampled)": "resampled"}.get(self.how)
        out = {"start": start} if start else {}
        if self.algorithm == "max-ee":
            out.update({"benchmarks": "benchmarks"} if self.guaranteed else {"guarantee": "False"})
        return out

    @property
    def call(self) -> str:
        """The library call that gives this result, to repeat it outside the explorer."""
        if self.how in ("unchanged", "re-evaluated"):
            return "ueejam.evaluate(scenario, previous.q, previous.v, previous.a)"
        args = [f'"{self.algorithm}"', *(f"{k}={_SHOWN[v]}" for k, v in self.keywords().items())]
        return f"ueejam.solve(scenario, {', '.join(args)})"


def plan_solve(
    scenario: Scenario,
    algorithm: str,
    previous: Solution | None,
    previous_guaranteed: bool = False,
    benchmarks_shown: bool = True,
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
    - T or dt changed: "warm (resampled)", ``start=ueejam.resample(...)``.

    Max EE is ``guaranteed`` (solved with ``benchmarks=``) when both benchmarks are shown,
    and with ``guarantee=False`` otherwise.
    """
    guaranteed = algorithm == "max-ee" and benchmarks_shown
    if previous is None or previous.scenario.aircraft != scenario.aircraft:  # another power model: start afresh
        how = "cold"
    elif previous.scenario == scenario and (previous_guaranteed or not guaranteed):
        how = "unchanged"
    elif previous.scenario != scenario and design_scenario(previous.scenario, algorithm, OPTIONS) == design_scenario(
        scenario, algorithm, OPTIONS
    ):
        how = "re-evaluated"
    elif (
        previous.scenario.replace(jammers=scenario.jammers, P_m=scenario.P_m, jammer_radius=scenario.jammer_radius)
        == scenario
    ):
        how = "warm"
    else:
        how = "warm (resampled)"
    return SolvePlan(algorithm, how, guaranteed and how != "re-evaluated")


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


class Explorer:
    """Parameters of the classroom explorer, their warm-started solutions, metrics and figure.

    The scenario is ``base`` (default ``Scenario()``, the paper's values) with the
    explorer's flight time ``T``, slot length ``dt`` (default 2 s for live use; 0.5 s is
    the paper's), jammer positions, one power ``P_m`` and one position-error radius
    ``jammer_radius`` for all jammers (0, the paper: positions known). Nothing is
    validated until :meth:`update` (or :meth:`scenario`) builds the Scenario, so a
    refused value leaves the last good result in place with its message in ``error``.

    :meth:`update` solves each shown algorithm as :func:`plan_solve` decides: cold at
    first (or with ``cold=True``), then warm from the previous result, re-timed when T or
    dt changed, or only re-evaluated when the algorithm's design problem did not change.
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
        self.aircraft = self.base.aircraft if aircraft is None else aircraft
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
        if self.aircraft != self.base.aircraft:
            if self.aircraft not in AIRCRAFT_NAMES:
                raise ValueError(
                    f"aircraft must be one of {', '.join(map(repr, AIRCRAFT_NAMES))}, got {self.aircraft!r}"
                )
            params.update(aircraft=self.aircraft, v_min=DEFAULT_V_MIN[self.aircraft])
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
        new: dict[str, SolveRecord] = {}
        shown = all(b in algorithms for b in BENCHMARKS)
        for alg in (a for a in TABLE_ORDER if a in algorithms):  # benchmarks first: Max EE's guarantee uses them
            if stop():
                raise Superseded()
            prev = None if cold else records.get(alg)
            plan = plan_solve(scenario, alg, prev and prev.solution, bool(prev and prev.guaranteed), shown)
            new[alg] = prev if plan.how == "unchanged" else _run_plan(plan, scenario, prev, new, stop)
        return new

    # ----------------------------------------------------------------- results
    @property
    def records(self) -> dict[str, SolveRecord]:
        """The shown algorithms' records from the last good update."""
        with self._lock:
            return {alg: self._records[alg] for alg in self._shown}

    @property
    def results(self) -> dict[str, Solution]:
        """The shown algorithms' solutions from the last good update."""
        return {alg: r.solution for alg, r in self.records.items()}

    def _on_show(self) -> tuple[Scenario | None, dict[str, Solution]]:
        """The result on show, read at once: its scenario and the shown algorithms' solutions."""
        with self._lock:
            return self._scenario, {alg: self._records[alg].solution for alg in self._shown}

    @property
    def shown_scenario(self) -> Scenario | None:
        """The scenario of the result on show (None before the first good update)."""
        return self._scenario

    def metrics(self) -> list[dict[str, Any]]:
        """One row per shown algorithm: ``algorithm``, the keys of :data:`COLUMNS` and of ``Metrics.summary()``.

        ``energy_efficiency`` is the physical EE (``Metrics.energy_efficiency``);
        ``table1_energy_efficiency`` is Table I's sum R / E (``Metrics.table1_energy_efficiency``);
        ``worst_energy_efficiency`` is the physical EE with the jammers at their worst
        points (``evaluate_worst_case``; equal to the EE with radius 0).
        """
        rows = []
        for alg, rec in self.records.items():
            sol, m = rec.solution, rec.solution.metrics
            worst = evaluate_worst_case(sol.scenario, sol.q, sol.v, sol.a).energy_efficiency
            rows.append(
                dict(
                    algorithm=alg,
                    label=LABELS[alg],
                    **m.summary(),
                    throughput_mbit=m.throughput_kbit / 1e3,
                    energy_kj=m.energy_j / 1e3,
                    how=rec.how,
                    solve_s=rec.solution.wall_time,
                    worst_energy_efficiency=worst,
                )
            )
        return rows

    def metrics_html(self) -> str:
        """The metrics as an HTML table, with a sentence on what they mean above it.

        Each row carries ``data-algorithm`` and the full-precision ``data-ee``; each EE
        cell's tooltip gives Table I's convention, and the note under the table explains it.
        With a jammer radius > 0, :data:`WORST_COLUMN` follows the EE column.
        """
        cell = 'style="padding: 2px 10px; white-space: nowrap"'
        robust = self._scenario is not None and bool(np.any(self._scenario.jammer_radii > 0))
        columns = _columns(robust)
        th = cell.replace("nowrap", "normal") if robust else cell  # the wider table wraps its headers to fit
        head = "".join(f'<th {th} title="{html.escape(tip)}">{html.escape(h)}</th>' for h, tip in columns.values())
        body, rows = [], self.metrics()
        for row in rows:
            tips = {"energy_efficiency": f"{TABLE1_LABEL}, Table I's convention: {row['table1_energy_efficiency']:.3f}"}
            cells = "".join(
                f'<td {cell} title="{html.escape(tips.get(k, ""))}">'
                f"{html.escape(_FORMATS.get(k, '{}').format(row[k]))}</td>"
                for k in columns
            )
            body.append(f'<tr data-algorithm="{row["algorithm"]}" data-ee="{row["energy_efficiency"]!r}">{cells}</tr>')
        if not body:
            body.append(f'<tr><td colspan="{len(columns)}">no algorithm shown</td></tr>')
        ee = {r["algorithm"]: r["energy_efficiency"] for r in rows}
        meaning = f'<p class="ueejam-meaning">{html.escape(ee_sentence(ee))}.</p>' if ee else ""
        note = (
            f"EE is {html.escape(EE_LABEL)}: bits per joule, the same for any slot length. Table I prints "
            f"{html.escape(TABLE1_LABEL)}, which is EE / dt (hover over an EE value to see it)."
        )
        if robust:
            note += (
                " EE is at the listed jammer positions; the worst-case EE has every jammer at the point of "
                "its disk nearest the UAV, a lower bound for any placement in the disks."
            )
        return (
            f'{meaning}<table class="ueejam-metrics-table" style="border-collapse: collapse; text-align: right">'
            f"<thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>"
            f'<p class="ueejam-note">{note}</p>'
        )

    def draw(self, fig: Figure | None = None) -> Figure:
        """Draw the map with the trajectories (left) and the speed profiles (right) into ``fig``.

        The figure's size and text follow the current matplotlib style (:meth:`figure_png`
        draws in the projector style).
        """
        scenario, results = self._on_show()
        return self._draw(fig if fig is not None else Figure(), scenario, results)

    def _draw(self, fig: Figure, scenario: Scenario | None, results: dict[str, Solution]) -> Figure:
        fig.clear()
        ax_map, ax_speed = fig.subplots(1, 2)
        if scenario is None:
            try:
                scenario = self.scenario()
            except ValueError:
                scenario = None
        if scenario is not None:
            jammers = f"{scenario.M} jammer{'s' if scenario.M != 1 else ''}"
            power = f", P_m = {scenario.jammer_powers[0]:g} W" if scenario.M else ""
            radius = f", r = {scenario.jammer_radii[0]:g} m" if np.any(scenario.jammer_radii > 0) else ""
            plot_trajectories(
                scenario,
                results,
                ax_map,
                title=f"T = {scenario.T:g} s, dt = {scenario.dt:g} s\n{jammers}{power}{radius}",
            )  # its disks too, when a radius is > 0
            _frame_map(ax_map, scenario, results.values())
        if results:
            plot_speeds(results, ax_speed, title="speed profile")
            ax_speed.get_legend().remove()
        else:
            ax_speed.text(0.5, 0.5, "no result yet", ha="center", va="center", transform=ax_speed.transAxes)
            ax_speed.set_axis_off()
        legend = ax_map.get_legend()
        if legend is not None:  # one legend for both panels, under them
            legend.remove()
            shared_legend(fig, ax_map, ncol=4, inside=True)
        else:
            fig.tight_layout()
        return fig

    def figure_png(self, dpi: float | None = None) -> bytes:
        """:meth:`draw` in the projector style (``plotting.style("projector")``), as PNG bytes; no pyplot.

        ``dpi`` defaults to the style's, which shows the figure at its natural size
        :data:`ueejam.plotting.PROJECTOR_PX` wide. In a class (``shared``), a figure that a
        kernel has drawn already comes from the class (``SharedSolves.figure``): the same
        bytes, without drawing them again.
        """
        scenario, results = self._on_show()
        if self.shared is None or scenario is None:
            return self._png(scenario, results, dpi)
        shown = (scenario.to_dict(), list(results.items()))  # everything the figure draws
        return self.shared.figure(shown, dpi, lambda: self._png(scenario, results, dpi))

    def _png(self, scenario: Scenario | None, results: dict[str, Solution], dpi: float | None) -> bytes:
        buf = io.BytesIO()
        with style("projector"):
            self._draw(Figure(), scenario, results).savefig(buf, format="png", dpi=dpi)
        return buf.getvalue()


def _run_plan(
    plan: SolvePlan,
    scenario: Scenario,
    prev: SolveRecord | None,
    done: dict[str, SolveRecord],
    stop: Callable[[], bool],
) -> SolveRecord:
    """Carry out ``plan`` (cold instead when the previous path cannot be re-timed to the new slots)."""
    t0 = time.perf_counter()
    old = prev.solution if prev is not None else None
    if plan.how == "re-evaluated":
        sol = dataclasses.replace(
            with_scenario(old, scenario), wall_time=time.perf_counter() - t0, total_solves=0, total_solver_time=0.0
        )
        return SolveRecord(sol, plan)
    names: dict[str, Any] = {
        "previous": old,
        "False": False,
        "benchmarks": [done[b].solution for b in BENCHMARKS if b in done],
    }
    if plan.how == "warm (resampled)":
        try:
            names["resampled"] = resample(old.trajectory, old.scenario, scenario)
        except (ValueError, SolverError):  # the old path cannot be re-timed to the new T: solve from scratch
            plan = dataclasses.replace(plan, how="cold")

    def callback(iteration, trajectory) -> None:
        if stop():
            raise Superseded()

    kwargs = {k: names[v] for k, v in plan.keywords().items()}
    return SolveRecord(solve(scenario, plan.algorithm, options=OPTIONS, callback=callback, **kwargs), plan)


def _frame_map(ax, scenario: Scenario, solutions: Iterable[Solution], margin: float = 80.0) -> None:
    """Equal-aspect limits around the nodes and the trajectories."""
    disks = scenario.jammer_array.reshape(-1, 2)[:, None, :] + scenario.jammer_radii[:, None, None] * [[-1, -1], [1, 1]]
    points = np.vstack(
        [[scenario.source, scenario.start, scenario.end], disks.reshape(-1, 2), *[sol.q for sol in solutions]]
    )
    lo, hi = points.min(axis=0) - margin, points.max(axis=0) + margin
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal", adjustable="box")


def _columns(robust: bool) -> dict[str, tuple[str, str]]:
    """:data:`COLUMNS`, with :data:`WORST_COLUMN` after the EE column when ``robust``."""
    out: dict[str, tuple[str, str]] = {}
    for key, column in COLUMNS.items():
        out[key] = column
        if robust and key == "energy_efficiency":
            out[WORST_COLUMN[0]] = WORST_COLUMN[1]
    return out


def _check_algorithms(algorithms: Iterable[str]) -> tuple[str, ...]:
    if isinstance(algorithms, str):
        algorithms = [algorithms]
    algorithms = tuple(algorithms)
    unknown = [a for a in algorithms if a not in ALGORITHMS]
    if unknown:
        raise ValueError(f"unknown algorithm(s) {', '.join(map(repr, unknown))}; choose from {', '.join(ALGORITHMS)}")
    return tuple(a for a in ALGORITHMS if a in algorithms)

"""The classroom explorer: change the flight time, the jammers and their power, and watch
the trajectories, the speed profiles and the metrics re-solve live.

Three layers, each usable on its own:

:class:`Explorer`
    Plain Python, no widgets: the current parameters (T, dt, jammers, P_m, algorithms),
    :meth:`Explorer.update` that solves them synchronously, warm-started from the
    previous result, :meth:`Explorer.metrics` and :meth:`Explorer.draw`. A test or a
    script drives it directly.
:class:`LatestWorker`
    A background thread where the newest request wins: a request that a newer one
    supersedes is stopped at its next SCA iteration or, if it finishes, discarded.
:class:`ExplorerApp` and :func:`explorer`
    The ipywidgets front end (sliders, a jammer editor, check boxes, the slot length),
    served by Voila or shown in JupyterLab. It re-solves in a :class:`LatestWorker` and
    keeps the previous result on screen, with a "solving" status line, until the new one
    is ready; a scenario the library refuses shows the library's message instead.

EE is shown in physical kbit per joule, dt * sum R / E, which does not depend on the slot
length (reproduction note 1); Table I's sum R / E appears only under the label
:data:`TABLE1_LABEL`. ``python -m ueejam bench-explorer`` runs :func:`bench_explorer`.
"""

from __future__ import annotations

import dataclasses
import html
import io
import statistics
import threading
import time
from collections.abc import Callable, Iterable, Sequence
from dataclasses import dataclass
from typing import Any

import ipywidgets as widgets
import numpy as np
from matplotlib.figure import Figure

from .algorithms import ALGORITHMS, Solution, design_scenario, resample, solve, with_scenario
from .plotting import STYLE, plot_speeds, plot_trajectories
from .scenario import Scenario
from .subproblem import SolverError

#: The explorer's default slot length (s): coarse enough to re-solve live.
LIVE_DT = 2.0
#: Slot lengths offered by the widget: (label, seconds).
DT_CHOICES = (("2 s (live)", 2.0), ("1 s", 1.0), ("0.5 s (the paper's; slow)", 0.5))
#: Label of the physical energy efficiency, the one the explorer compares.
EE_LABEL = "EE (kbit/J, physical: dt·ΣR / E)"
#: Label of Table I's energy efficiency wherever the explorer shows it.
TABLE1_LABEL = "Table I convention (sum R / E, depends on dt)"
#: Columns of :meth:`Explorer.metrics` (keys) and their headers in the table.
COLUMNS = {
    "label": "algorithm",
    "ee_kbit_per_j": EE_LABEL,
    "throughput_mbit": "throughput (Mbit, dt·ΣR)",
    "energy_kj": "energy (kJ)",
    "average_speed_m_s": "average speed (m/s)",
    "ee_table1": TABLE1_LABEL,
    "how": "start",
    "solve_s": "solve (s)",
}
_BENCHMARKS = ("max-throughput", "max-ee-no-jamming")
_ORDER = (*_BENCHMARKS, "max-ee")  # benchmarks first: Max EE's guarantee uses them
#: Where "add jammer" puts the next jammer: the paper's positions first (Table I, Fig. 5's square).
_NEW_JAMMER_SPOTS = ((0.0, 0.0), (500.0, 500.0), (300.0, 800.0), (-300.0, 500.0), (-500.0, 900.0), (0.0, 500.0))


class Superseded(Exception):
    """Raised inside :meth:`Explorer.update` when its ``stop`` callback says a newer request is waiting."""


@dataclass(frozen=True)
class SolveRecord:
    """One algorithm's result in the explorer, and how it was obtained.

    Attributes
    ----------
    solution : Solution
    how : str
        "cold", "warm", "warm (resampled)" or "re-evaluated" (see :class:`Explorer`).
    call : str
        The library call that produced ``solution``, to repeat it outside the explorer.
    guaranteed : bool
        For Max EE: solved with both benchmarks, so its EE is at least theirs.
    """

    solution: Solution
    how: str
    call: str
    guaranteed: bool = False


class Explorer:
    """Parameters of the classroom explorer, their warm-started solutions, metrics and figure.

    The scenario is ``base`` (default ``Scenario()``, the paper's values) with the
    explorer's flight time ``T``, slot length ``dt`` (default 2 s for live use; 0.5 s is
    the paper's), jammer positions and one power ``P_m`` for all jammers. Nothing is
    validated until :meth:`update` (or :meth:`scenario`) builds the Scenario, so a
    refused value leaves the last good result in place with its message in ``error``.

    How :meth:`update` solves each shown algorithm (the call is kept in
    ``records[alg].call``):

    - no previous result (or ``cold=True``): ``ueejam.solve(scenario, alg)``, a cold solve
      from the library's automatic starts;
    - previous result with the same slots (a jammer moved, added or removed, or P_m
      changed): ``ueejam.solve(scenario, alg, start=previous)``, warm;
    - T or dt changed: ``start=ueejam.resample(previous.trajectory, previous.scenario,
      scenario)``, warm (cold if the path cannot be re-timed);
    - Max EE without jamming when only the jammers or their power changed: its design
      problem has no jammers, so neither it nor its solution changes; the previous
      trajectory is evaluated under the new jammers ("re-evaluated").

    Max EE keeps the library's guarantee (never worse than the benchmarks) when both
    benchmarks are shown: they are solved first, for the same scenario, and passed as
    ``benchmarks=``. With a benchmark hidden, Max EE is solved with ``guarantee=False``
    rather than paying for hidden benchmark solves on every change.

    A warm start follows the previous local optimum, so after a change its result can
    differ from a cold solve of the same scenario, either way (measured at dt = 2 s from
    T = 200 s: +0.5% after T + 10 s, +1.9% after T - 10 s, -11% after halving T);
    ``update(cold=True)`` solves from scratch.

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
    algorithms : iterable of str
        Algorithms to show, from ``ueejam.ALGORITHMS``.
    """

    def __init__(self, base: Scenario | None = None, *, T: float | None = None, dt: float = LIVE_DT,
                 jammers: Iterable[Sequence[float]] | None = None, P_m: float | None = None,
                 algorithms: Iterable[str] = ALGORITHMS):
        self.base = base if base is not None else Scenario()
        power = self.base.P_m if P_m is None else P_m
        if isinstance(power, (tuple, list)):
            raise ValueError("the explorer uses one jammer power P_m for all jammers; give a single number")
        self.T = self.base.T if T is None else T
        self.dt = dt
        self.P_m = power
        self.jammers = [tuple(j) for j in (self.base.jammers if jammers is None else jammers)]
        self.algorithms = _check_algorithms(algorithms)
        self.error: str | None = None
        self.last_update_s: float | None = None
        self._records: dict[str, SolveRecord] = {}
        self._shown: tuple[str, ...] = ()
        self._scenario: Scenario | None = None
        self._lock = threading.Lock()

    # ----------------------------------------------------------------- parameters
    def set(self, **changes: Any) -> None:
        """Change parameters: any of ``T``, ``dt``, ``P_m``, ``jammers``, ``algorithms``."""
        allowed = ("T", "dt", "P_m", "jammers", "algorithms")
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
            return self.base.replace(T=self.T, dt=self.dt, jammers=tuple(self.jammers), P_m=self.P_m)

    # ----------------------------------------------------------------- solving
    def update(self, stop: Callable[[], bool] | None = None, cold: bool = False) -> bool:
        """Solve the current parameters for every shown algorithm (synchronously).

        Parameters
        ----------
        stop : callable, optional
            Polled between algorithms and after every SCA iteration; when it returns
            True the update raises :class:`Superseded` and changes nothing.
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
            params = dict(T=self.T, dt=self.dt, jammers=tuple(self.jammers), P_m=self.P_m)
        try:
            scenario = self.base.replace(**params)
            new = self._solve_all(scenario, algorithms, records, stop, cold)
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

    def _solve_all(self, scenario: Scenario, algorithms: tuple[str, ...], records: dict[str, SolveRecord],
                   stop: Callable[[], bool], cold: bool) -> dict[str, SolveRecord]:
        new: dict[str, SolveRecord] = {}
        for alg in (a for a in _ORDER if a in algorithms):
            if stop():
                raise Superseded()
            new[alg] = self._solve_one(scenario, alg, None if cold else records.get(alg), new, stop)
        return new

    @staticmethod
    def _solve_one(scenario: Scenario, alg: str, prev: SolveRecord | None, done: dict[str, SolveRecord],
                   stop: Callable[[], bool]) -> SolveRecord:
        benchmarks = [done[b].solution for b in _BENCHMARKS if b in done] if alg == "max-ee" else []
        guaranteed = len(benchmarks) == 2
        if prev is not None and prev.solution.scenario == scenario and (prev.guaranteed or not guaranteed):
            return prev  # nothing changed for this algorithm
        kwargs: dict[str, Any] = {}
        extra = ""
        if alg == "max-ee":
            kwargs = {"benchmarks": benchmarks} if guaranteed else {"guarantee": False}
            extra = ", benchmarks=[max-throughput, max-ee-no-jamming]" if guaranteed else ", guarantee=False"

        def callback(iteration, trajectory) -> None:
            if stop():
                raise Superseded()

        t0 = time.perf_counter()
        old = prev.solution if prev is not None else None
        same_slots = old is not None and old.scenario.replace(jammers=scenario.jammers, P_m=scenario.P_m) == scenario
        if old is not None and old.scenario != scenario and design_scenario(old.scenario, alg) == design_scenario(
                scenario, alg):
            # the scenario changed but not its design problem (Max EE without jamming when only the jammers
            # did): nor does the solution
            sol = dataclasses.replace(with_scenario(old, scenario), wall_time=time.perf_counter() - t0,
                                      total_solves=0, total_solver_time=0.0)
            return SolveRecord(sol, "re-evaluated", "ueejam.evaluate(scenario, previous.q, previous.v, previous.a)")
        if same_slots:
            sol = solve(scenario, alg, start=old, callback=callback, **kwargs)
            return SolveRecord(sol, "warm", f'ueejam.solve(scenario, "{alg}", start=previous{extra})', guaranteed)
        if old is not None:
            try:
                start = resample(old.trajectory, old.scenario, scenario)
            except (ValueError, SolverError):
                start = None  # the old path cannot be re-timed to the new T: solve from scratch
            if start is not None:
                sol = solve(scenario, alg, start=start, callback=callback, **kwargs)
                call = (f'ueejam.solve(scenario, "{alg}", start=ueejam.resample(previous.trajectory, '
                        f"previous.scenario, scenario){extra})")
                return SolveRecord(sol, "warm (resampled)", call, guaranteed)
        sol = solve(scenario, alg, callback=callback, **kwargs)
        return SolveRecord(sol, "cold", f'ueejam.solve(scenario, "{alg}"{extra})', guaranteed)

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

    @property
    def shown_scenario(self) -> Scenario | None:
        """The scenario of the result on show (None before the first good update)."""
        return self._scenario

    def metrics(self) -> list[dict[str, Any]]:
        """One row per shown algorithm, with the keys of :data:`COLUMNS` and ``algorithm``.

        ``ee_kbit_per_j`` is the physical EE (``Metrics.ee_kbit_per_j``); ``ee_table1``
        is Table I's sum R / E (``Metrics.energy_efficiency``).
        """
        rows = []
        for alg, rec in self.records.items():
            m = rec.solution.metrics
            rows.append(dict(algorithm=alg, label=STYLE[alg]["label"], ee_kbit_per_j=m.ee_kbit_per_j,
                             throughput_mbit=m.throughput_bits / 1e6, energy_kj=m.energy_j / 1e3,
                             average_speed_m_s=m.average_speed, ee_table1=m.energy_efficiency, how=rec.how,
                             solve_s=rec.solution.wall_time))
        return rows

    def metrics_html(self) -> str:
        """The metrics as an HTML table; each row carries ``data-algorithm`` and the full-precision ``data-ee``."""
        formats = dict(ee_kbit_per_j="{:.4f}", throughput_mbit="{:.3f}", energy_kj="{:.2f}",
                       average_speed_m_s="{:.1f}", ee_table1="{:.3f}", solve_s="{:.2f}")
        pad, cell = 'style="padding: 2px 8px"', 'style="padding: 2px 8px; white-space: nowrap"'
        head = "".join(f"<th {pad}>{html.escape(h)}</th>" for h in COLUMNS.values())
        body = []
        for row in self.metrics():
            cells = "".join(f"<td {cell}>{html.escape(formats.get(k, '{}').format(row[k]))}</td>" for k in COLUMNS)
            body.append(f'<tr data-algorithm="{row["algorithm"]}" data-ee="{row["ee_kbit_per_j"]!r}">{cells}</tr>')
        if not body:
            body.append(f'<tr><td colspan="{len(COLUMNS)}">no algorithm shown</td></tr>')
        return ('<table class="ueejam-metrics-table" style="border-collapse: collapse; text-align: right">'
                f"<thead><tr>{head}</tr></thead><tbody>{''.join(body)}</tbody></table>")

    def draw(self, fig: Figure | None = None) -> Figure:
        """Draw the map with the trajectories (left) and the speed profiles (right) into ``fig``."""
        fig = fig if fig is not None else Figure(figsize=(11, 4.8))
        fig.clear()
        ax_map, ax_speed = fig.subplots(1, 2)
        results = self.results
        scenario = self._scenario
        if scenario is None:
            try:
                scenario = self.scenario()
            except ValueError:
                scenario = None
        if scenario is not None:
            jammers = f"{scenario.M} jammer{'s' if scenario.M != 1 else ''}"
            power = f", P_m = {scenario.jammer_powers[0]:g} W" if scenario.M else ""
            plot_trajectories(scenario, results, ax_map, title=f"T = {scenario.T:g} s, dt = {scenario.dt:g} s, "
                                                                f"{jammers}{power}")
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
            handles, labels = ax_map.get_legend_handles_labels()
            fig.legend(handles, labels, loc="lower center", ncols=len(labels), fontsize="small", frameon=False)
        fig.tight_layout(rect=(0, 0.07, 1, 1))
        return fig

    def figure_png(self, dpi: int = 90) -> bytes:
        """:meth:`draw` rendered to PNG bytes (thread-safe: no pyplot)."""
        buf = io.BytesIO()
        self.draw().savefig(buf, format="png", dpi=dpi)
        return buf.getvalue()


def _frame_map(ax, scenario: Scenario, solutions: Iterable[Solution], margin: float = 80.0) -> None:
    """Equal-aspect limits around the nodes and the trajectories."""
    points = np.vstack([[scenario.source, scenario.start, scenario.end], scenario.jammer_array.reshape(-1, 2),
                        *[sol.q for sol in solutions]])
    lo, hi = points.min(axis=0) - margin, points.max(axis=0) + margin
    ax.set_xlim(lo[0], hi[0])
    ax.set_ylim(lo[1], hi[1])
    ax.set_aspect("equal", adjustable="box")


def _check_algorithms(algorithms: Iterable[str]) -> tuple[str, ...]:
    if isinstance(algorithms, str):
        algorithms = [algorithms]
    algorithms = tuple(algorithms)
    unknown = [a for a in algorithms if a not in ALGORITHMS]
    if unknown:
        raise ValueError(f"unknown algorithm(s) {', '.join(map(repr, unknown))}; choose from {', '.join(ALGORITHMS)}")
    return tuple(a for a in ALGORITHMS if a in algorithms)


class LatestWorker:
    """Run ``job(stop)`` in a background thread; the newest request wins.

    :meth:`submit` raises a generation counter and wakes the thread. The thread always
    runs the newest generation: requests submitted while a job runs collapse into one.
    ``stop()`` returns True once a newer request exists (the job may raise
    :class:`Superseded` then); a job that returns anyway is discarded. Only the result of
    the newest request is passed to ``publish(generation, value)``, called under the
    worker's lock, so a :meth:`submit` (and its ``on_submit``) never interleaves with it.

    Parameters
    ----------
    job : callable
        ``job(stop) -> value``, run in the worker thread.
    publish : callable
        ``publish(generation, value)`` for the result of the newest request.
    on_submit : callable, optional
        ``on_submit(generation)``, called in the submitting thread (e.g. to show "solving").
    """

    def __init__(self, job: Callable[[Callable[[], bool]], Any], publish: Callable[[int, Any], None],
                 on_submit: Callable[[int], None] | None = None):
        self._job, self._publish, self._on_submit = job, publish, on_submit
        self._cond = threading.Condition()
        self._generation = 0  # newest request
        self._taken = 0  # newest request the thread has started
        self._running = False
        self._closed = False
        self.runs = self.published = self.discarded = 0
        self._thread = threading.Thread(target=self._loop, name="ueejam-explorer-worker", daemon=True)
        self._thread.start()

    @property
    def generation(self) -> int:
        """The newest request's number."""
        return self._generation

    @property
    def busy(self) -> bool:
        """True while a request is running or waiting."""
        with self._cond:
            return self._running or self._taken != self._generation

    def submit(self) -> int:
        """Request a new run; returns its generation."""
        with self._cond:
            if self._closed:
                raise RuntimeError("the worker is closed")
            self._generation += 1
            if self._on_submit is not None:
                self._on_submit(self._generation)
            self._cond.notify_all()
            return self._generation

    def wait(self, timeout: float | None = None) -> bool:
        """Block until no request is running or waiting; False if ``timeout`` (s) passed first."""
        with self._cond:
            return self._cond.wait_for(lambda: not self._running and self._taken == self._generation, timeout)

    def close(self) -> None:
        """Stop the thread (a running job is told to stop)."""
        with self._cond:
            self._closed = True
            self._cond.notify_all()
        if threading.current_thread() is not self._thread:
            self._thread.join(timeout=30)

    def _loop(self) -> None:
        while True:
            with self._cond:
                self._cond.wait_for(lambda: self._closed or self._taken != self._generation)
                if self._closed:
                    return
                gen = self._taken = self._generation
                self._running = True
                self.runs += 1

            def stop(gen=gen) -> bool:
                return self._closed or self._generation != gen

            try:
                value, stale = self._job(stop), False
            except Superseded:
                value, stale = None, True
            except Exception:  # a bug in the job must not kill the thread: report it, keep serving
                import traceback

                traceback.print_exc()
                value, stale = None, True
            with self._cond:
                self._running = False
                if not stale and not stop():
                    self._publish(gen, value)
                    self.published += 1
                else:
                    self.discarded += 1
                self._cond.notify_all()


@dataclass(frozen=True)
class _Outcome:
    ok: bool
    png: bytes | None
    table: str | None
    message: str
    seconds: float


class ExplorerApp:
    """The explorer's widgets around an :class:`Explorer`, re-solving in a :class:`LatestWorker`.

    Every control change updates the Explorer and submits a request; the status line
    says "solving" at once, and the figure and the metrics of the previous result stay
    until the new result replaces them. A refused scenario or a failed solve shows the
    library's message in the status line and keeps the last good result.

    Attributes
    ----------
    widget : ipywidgets.HBox
        The whole explorer (displaying the app displays it).
    T, dt, P_m : ipywidgets widgets
        Flight time slider, slot length dropdown, jammer power (log) slider.
    algorithm_boxes : dict of str to ipywidgets.Checkbox
    jammer_rows : ipywidgets.VBox
        One row per jammer: x and y sliders and a remove button.
    add_jammer_button, cold_button : ipywidgets.Button
    status, metrics : ipywidgets.HTML
        The status line (``data-state`` is "idle", "solving", "ready" or "error") and the metrics table.
    figure : ipywidgets.Image
        The PNG of :meth:`Explorer.draw`.
    worker : LatestWorker
    """

    def __init__(self, explorer: Explorer | None = None, *, start: bool = True):
        self.explorer = explorer if explorer is not None else Explorer()
        ex = self.explorer
        self._want_cold = False
        self._state, self._message = "idle", ""
        slider = dict(continuous_update=False, style={"description_width": "70px"}, layout={"width": "330px"})
        self.T = widgets.FloatSlider(value=float(ex.T), min=2.0, max=max(400.0, float(ex.T)), step=2.0,
                                     description="T (s)", readout_format=".0f", **slider)
        self.dt = widgets.Dropdown(options=list(DT_CHOICES), value=_dt_choice(ex.dt), description="slot dt",
                                   style=slider["style"], layout=slider["layout"])
        self.P_m = widgets.FloatLogSlider(value=float(ex.P_m), base=10, min=-3, max=1, step=0.1,
                                          description="P_m (W)", readout_format=".3g", **slider)
        self.algorithm_boxes = {alg: widgets.Checkbox(value=alg in ex.algorithms, description=STYLE[alg]["label"],
                                                      indent=False, layout={"width": "330px"})
                                for alg in ALGORITHMS}
        self.jammer_rows = widgets.VBox()
        self.add_jammer_button = widgets.Button(description="add jammer", icon="plus")
        self.cold_button = widgets.Button(description="solve from scratch", icon="refresh",
                                          tooltip="a cold solve instead of a warm start from the previous result")
        self.status = widgets.HTML()
        self.figure = widgets.Image(format="png", layout={"width": "100%", "max_width": "1000px"})
        self.metrics = widgets.HTML()
        for w, name in ((self.T, "T"), (self.dt, "dt"), (self.P_m, "P-m"), (self.status, "status"),
                        (self.figure, "figure"), (self.metrics, "metrics"), (self.add_jammer_button, "add-jammer"),
                        (self.cold_button, "cold")):
            w.add_class(f"ueejam-{name}")
        for alg, box in self.algorithm_boxes.items():
            box.add_class(f"ueejam-show-{alg}")
        self._rebuild_jammer_rows()

        self.T.observe(lambda c: self._changed(T=c.new), "value")
        self.dt.observe(lambda c: self._changed(dt=c.new), "value")
        self.P_m.observe(lambda c: self._changed(P_m=c.new), "value")
        for box in self.algorithm_boxes.values():
            box.observe(lambda c: self._changed(algorithms=[a for a, b in self.algorithm_boxes.items() if b.value]),
                        "value")
        self.add_jammer_button.on_click(self._on_add_jammer)
        self.cold_button.on_click(lambda _: self.request(cold=True))

        controls = widgets.VBox([
            widgets.HTML("<b>Flight</b>"), self.T, self.dt,
            widgets.HTML("<b>Jammers</b>"), self.P_m, self.jammer_rows, self.add_jammer_button,
            widgets.HTML("<b>Show</b>"), *self.algorithm_boxes.values(), self.cold_button,
        ], layout={"width": "360px", "flex": "0 0 360px"})
        results = widgets.VBox([self.status, self.figure, self.metrics], layout={"flex": "1 1 auto"})
        self.widget = widgets.HBox([controls, results], layout={"align_items": "flex-start"})
        self.widget.add_class("ueejam-explorer")
        self.figure.value = ex.figure_png()
        self.metrics.value = ex.metrics_html()
        self._set_status("ready" if ex.results else "idle", 0, "shown" if ex.results else "no result yet")
        self.worker = LatestWorker(self._job, self._publish, self._on_submit)
        if start:
            self.request()

    def _repr_mimebundle_(self, **kwargs):
        return self.widget._repr_mimebundle_(**kwargs)

    # ----------------------------------------------------------------- requests
    def request(self, cold: bool = False) -> int:
        """Re-solve the current parameters in the background; returns the request's generation."""
        self._want_cold = self._want_cold or cold
        return self.worker.submit()

    def wait(self, timeout: float | None = 600) -> bool:
        """Block until the newest request is on screen (or refused); False on timeout."""
        return self.worker.wait(timeout)

    def close(self) -> None:
        """Stop the worker and close the widgets."""
        self.worker.close()
        for w in self._all_widgets():
            w.close()

    def _all_widgets(self) -> list[widgets.Widget]:
        out, todo = [], [self.widget]
        while todo:
            w = todo.pop()
            out.append(w)
            todo.extend(getattr(w, "children", ()))
        return out

    def _changed(self, **changes: Any) -> None:
        self.explorer.set(**changes)
        self.request()

    def _on_add_jammer(self, _button=None) -> None:
        self.explorer.add_jammer()
        self._rebuild_jammer_rows()
        self.request()

    def _rebuild_jammer_rows(self) -> None:
        old = list(self.jammer_rows.children)
        rows = []
        for i, (x, y) in enumerate(self.explorer.jammers):
            common = dict(continuous_update=False, readout_format=".0f", style={"description_width": "50px"},
                          layout={"width": "290px"})
            sx = widgets.FloatSlider(value=x, min=min(-800, x), max=max(800, x), step=10, description=f"J{i + 1} x",
                                     **common)
            sy = widgets.FloatSlider(value=y, min=min(-300, y), max=max(1300, y), step=10, description="y",
                                     **common)
            rm = widgets.Button(icon="trash", tooltip=f"remove jammer {i + 1}", layout={"width": "40px"})
            sx.observe(lambda c, i=i: self._move(i, x=c.new), "value")
            sy.observe(lambda c, i=i: self._move(i, y=c.new), "value")
            rm.on_click(lambda _b, i=i: self._remove(i))
            for w, name in ((sx, "x"), (sy, "y"), (rm, "remove")):
                w.add_class(f"ueejam-jammer-{name}")
            row = widgets.HBox([widgets.VBox([sx, sy]), rm], layout={"align_items": "center"})
            row.add_class("ueejam-jammer")
            rows.append(row)
        self.jammer_rows.children = rows
        for row in old:
            for w in (*row.children[0].children, *row.children, row):
                w.close()

    def _move(self, index: int, x: float | None = None, y: float | None = None) -> None:
        self.explorer.move_jammer(index, x=x, y=y)
        self.request()

    def _remove(self, index: int) -> None:
        self.explorer.remove_jammer(index)
        self._rebuild_jammer_rows()
        self.request()

    # ----------------------------------------------------------------- the worker's side
    def _on_submit(self, generation: int) -> None:
        self._set_status("solving", generation, "solving… (the previous result stays until the new one is ready)")

    def _job(self, stop: Callable[[], bool]) -> _Outcome:
        cold = self._want_cold
        t0 = time.perf_counter()
        try:
            ok = self.explorer.update(stop=stop, cold=cold)
        except Superseded:
            raise
        except Exception as exc:  # not the library's refusal: show it rather than lose it in a thread
            return _Outcome(False, None, None, f"unexpected error: {exc!r}", time.perf_counter() - t0)
        if not ok:
            return _Outcome(False, None, None, self.explorer.error or "", time.perf_counter() - t0)
        if cold:
            self._want_cold = False
        png, table = self.explorer.figure_png(), self.explorer.metrics_html()
        hows = ", ".join(f"{STYLE[a]['label']}: {r.how}" for a, r in self.explorer.records.items())
        return _Outcome(True, png, table, hows, time.perf_counter() - t0)

    def _publish(self, generation: int, outcome: _Outcome) -> None:
        if outcome.ok:
            self.figure.value = outcome.png
            self.metrics.value = outcome.table
            s = self.explorer.shown_scenario
            text = f"ready: T = {s.T:g} s, dt = {s.dt:g} s, M = {s.M}; solved in {outcome.seconds:.2f} s"
            self._set_status("ready", generation, text + (f" ({outcome.message})" if outcome.message else ""))
        else:
            self._set_status("error", generation,
                             f"not solved: {outcome.message}. The last good result stays on screen.")

    def _set_status(self, state: str, generation: int, text: str) -> None:
        self._state, self._message = state, text
        color = {"idle": "#555555", "solving": "#8a6d00", "ready": "#1b5e20", "error": "#b71c1c"}[state]
        icon = {"idle": "·", "solving": "⏳", "ready": "✔", "error": "⚠"}[state]
        self.status.value = (f'<div class="ueejam-state" data-state="{state}" data-generation="{generation}" '
                             f'style="color: {color}">{icon} {html.escape(text)}</div>')

    @property
    def state(self) -> str:
        """"idle" (nothing requested yet), "solving", "ready" or "error", as the status line shows."""
        return self._state

    @property
    def message(self) -> str:
        """The status line's text."""
        return self._message


def _dt_choice(dt: float) -> float:
    for _, value in DT_CHOICES:
        if abs(value - float(dt)) < 1e-12:
            return value
    raise ValueError(f"dt must be one of {', '.join(f'{v:g}' for _, v in DT_CHOICES)} s in the widget, got {dt!r}")


def explorer(base: Scenario | None = None, **params: Any) -> ExplorerApp:
    """Build the explorer app (see :class:`Explorer` for ``params``) and start its first solve.

    Examples
    --------
    >>> app = explorer(T=200.0, dt=2.0)   # doctest: +SKIP
    >>> app                               # doctest: +SKIP  (displays the widgets)
    """
    return ExplorerApp(Explorer(base, **params))


def bench_explorer(changes: int = 12, dt: float = LIVE_DT, T: float | None = None, verbose: bool = True) -> dict:
    """Time the explorer's re-solve after small changes (the live-speed target: median <= 2 s at dt = 2 s).

    Starts from the default explorer (cold first solve, timed apart), then makes
    ``changes`` small changes in turn: a jammer moved by 50 m, T by 10 s, P_m doubled or
    halved, a jammer added and removed, an algorithm hidden and shown again. Each
    re-solve (:meth:`Explorer.update`) and each figure render are timed.

    Returns
    -------
    dict
        ``solve_s`` and ``render_s`` (lists, one per change), ``median_s``, ``worst_s``
        (of the solves), ``first_s`` (the cold first solve) and ``rows``.
    """
    if isinstance(changes, bool) or not isinstance(changes, int) or changes < 1:
        raise ValueError(f"changes must be an integer >= 1, got {changes!r}")
    ex = Explorer(T=T, dt=dt)
    say = print if verbose else (lambda *a, **k: None)

    def shift(i: int, dx: float = 0.0, dy: float = 0.0) -> None:
        x, y = ex.jammers[i]
        ex.move_jammer(i, x=x + dx, y=y + dy)

    def show(alg: str, on: bool) -> None:
        ex.set(algorithms=[a for a in ALGORITHMS if (a in ex.algorithms or a == alg) and (on or a != alg)])

    steps: list[tuple[str, Callable[[], Any]]] = [
        ("jammer 1: x + 50 m", lambda: shift(0, dx=50)),
        ("T + 10 s", lambda: ex.set(T=ex.T + 10)),
        ("P_m x 2", lambda: ex.set(P_m=ex.P_m * 2)),
        ("jammer 1: y + 50 m", lambda: shift(0, dy=50)),
        ("add jammer", ex.add_jammer),
        ("hide Max Throughput", lambda: show("max-throughput", False)),
        ("jammer 2: x - 50 m", lambda: shift(len(ex.jammers) - 1, dx=-50)),
        ("show Max Throughput", lambda: show("max-throughput", True)),
        ("T - 10 s", lambda: ex.set(T=ex.T - 10)),
        ("P_m / 2", lambda: ex.set(P_m=ex.P_m / 2)),
        ("remove jammer 2", lambda: ex.remove_jammer(len(ex.jammers) - 1)),
        ("jammer 1: x - 50 m", lambda: shift(0, dx=-50)),
    ]
    t0 = time.perf_counter()
    if not ex.update():
        raise ValueError(f"the explorer's default scenario was refused: {ex.error}")
    first = time.perf_counter() - t0
    say(f"explorer re-solve after small changes: T = {ex.T:g} s, dt = {ex.dt:g} s, "
        f"first (cold) solve of {len(ex.algorithms)} algorithms {first:.2f} s\n")
    say(f"{'#':>3}  {'change':<22}{'solve (s)':>10}{'render (s)':>11}  {'Max EE EE (kbit/J)':>18}  starts")
    solve_s, render_s, rows = [], [], []
    for k in range(changes):
        name, change = steps[k % len(steps)]
        change()
        t0 = time.perf_counter()
        ok = ex.update()
        t1 = time.perf_counter()
        ex.figure_png()
        t2 = time.perf_counter()
        solve_s.append(t1 - t0)
        render_s.append(t2 - t1)
        ee = ex.results.get("max-ee")
        hows = ", ".join(f"{a}: {r.how}" for a, r in ex.records.items()) if ok else f"refused: {ex.error}"
        rows.append(dict(change=name, solve_s=t1 - t0, render_s=t2 - t1, ok=ok,
                         ee_kbit_per_j=ee.metrics.ee_kbit_per_j if ee else None))
        say(f"{k + 1:>3}  {name:<22}{t1 - t0:>10.2f}{t2 - t1:>11.2f}  "
            f"{ee.metrics.ee_kbit_per_j if ee else float('nan'):>18.4f}  {hows}")
    median, worst = statistics.median(solve_s), max(solve_s)
    total = [a + b for a, b in zip(solve_s, render_s)]
    say(f"\nre-solve over {changes} changes: median {median:.2f} s, worst {worst:.2f} s; with the figure "
        f"render: median {statistics.median(total):.2f} s, worst {max(total):.2f} s")
    if dt == LIVE_DT:
        say(f"target (median re-solve <= 2 s at dt = {LIVE_DT:g} s): {'met' if median <= 2.0 else 'NOT met'}")
    return dict(solve_s=solve_s, render_s=render_s, median_s=median, worst_s=worst, first_s=first, rows=rows)

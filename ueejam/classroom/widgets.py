"""The classroom explorer's ipywidgets front end: change the flight time, the jammers and
their power, and watch the trajectories, the speed profiles and the metrics re-solve live.

:class:`ExplorerApp` and :func:`explorer` put sliders, a jammer editor, check boxes and
the slot length around an :class:`~ueejam.classroom.explorer.Explorer` (the plain-Python logic),
served by Voila or shown in JupyterLab. It re-solves in a
:class:`~ueejam.classroom.worker.LatestWorker` and keeps the previous result on screen, with a
"solving" status line, until the new one is ready; a scenario the library refuses shows
the library's message instead.

This is the only module that needs ipywidgets (``pip install ueejam[explorer]``). The
names of :mod:`ueejam.classroom.explorer` (with those of :mod:`ueejam.classroom.planner` and
:mod:`ueejam.classroom.render` it shows) and :mod:`ueejam.classroom.worker` are importable from here too.
"""

from __future__ import annotations

import html
import math
import time
from collections.abc import Callable
from dataclasses import dataclass
from typing import Any

import ipywidgets as widgets

from ..aircraft import AIRCRAFT_LABELS, AIRCRAFT_NAMES
from ..algorithms import ALGORITHMS, LABELS
from ..plotting import PROJECTOR_PX
from ..scenario import Scenario
from .explorer import DT_CHOICES, LIVE_DT, Explorer
from .planner import SolvePlan, SolveRecord, plan_solve
from .render import COLUMNS, EE_LABEL, TABLE1_LABEL
from .settings import explorer_settings, load_settings, save_settings, settings_file
from .worker import LatestWorker, Superseded

__all__ = [
    "COLUMNS",
    "DT_CHOICES",
    "EE_LABEL",
    "LIVE_DT",
    "TABLE1_LABEL",
    "Explorer",
    "ExplorerApp",
    "LatestWorker",
    "SolvePlan",
    "SolveRecord",
    "Superseded",
    "explorer",
    "plan_solve",
]


#: The flight-time slider's high end (s; a multiple of every slot length offered, :data:`DT_CHOICES`).
T_SLIDER_MAX_S = 400.0
#: How each result was obtained (``SolveRecord.how``), in plain words for the status line.
PLAIN_HOW = {
    "cold": "solved from scratch",
    "warm": "started from its last result",
    "warm (resampled)": "started from its last path, re-timed to the new flight",
    "re-evaluated": "same path (its design ignores the jammers), scored again",
    "unchanged": "unchanged",
}
#: The app's stylesheet: readable from the back of a room; the stale figure dimmed while solving.
_CSS = """<style>
.ueejam-explorer { font-size: 16px; }
.ueejam-explorer .widget-label, .ueejam-explorer .widget-readout, .ueejam-explorer .widget-checkbox label,
.ueejam-explorer .widget-dropdown select, .ueejam-explorer button { font-size: 15px; }
.ueejam-state { font-size: 16px; padding: 2px 0 6px 0; }
.ueejam-stale .ueejam-figure { opacity: 0.35; }
.ueejam-meaning { font-size: 19px; font-weight: bold; margin: 6px 0; }
.ueejam-status .widget-html-content, .ueejam-metrics .widget-html-content { white-space: normal; line-height: 1.35; }
.ueejam-metrics-table { font-size: 15px; }
.ueejam-metrics-table th { border-bottom: 1px solid #999; }
.ueejam-metrics-table td:first-child, .ueejam-metrics-table th:first-child {
  text-align: left; white-space: normal !important; }
.ueejam-note { font-size: 13px; color: #444; margin: 4px 0; max-width: 640px; }
</style>"""


@dataclass(frozen=True)
class _Outcome:
    ok: bool
    png: bytes | None
    table: str | None
    message: str
    seconds: float


class ExplorerApp:
    """The explorer's widgets around an :class:`~ueejam.classroom.explorer.Explorer`, re-solving in a worker thread.

    The worker is a :class:`~ueejam.classroom.worker.LatestWorker`.

    Every control change updates the Explorer and submits a request; the status line
    says "solving" at once, and the figure and the metrics of the previous result stay
    until the new result replaces them. A refused scenario or a failed solve shows the
    library's message in the status line and keeps the last good result.

    Attributes
    ----------
    widget : ipywidgets.HBox
        The whole explorer (displaying the app displays it).
    T, dt, aircraft, P_m, jammer_radius : ipywidgets widgets
        Flight time slider, slot length dropdown, aircraft dropdown, jammer power (log) slider, and the
        slider of the jammers' position-error radius (m; 0 is the paper, > 0 designs robustly).
    algorithm_boxes : dict of str to ipywidgets.Checkbox
    jammer_rows : ipywidgets.VBox
        One row per jammer: x and y sliders and a remove button.
    add_jammer_button, cold_button : ipywidgets.Button
    status, metrics : ipywidgets.HTML
        The status line (``data-state`` is "idle", "queued" (waiting for the class's solver,
        ``ueejam.classroom.server``), "solving", "ready" or "error") and the metrics table.
    figure : ipywidgets.Image
        The PNG of :meth:`~ueejam.classroom.explorer.Explorer.figure_png`, in ``figure_box`` (which has the class
        ``ueejam-stale`` while solving).
    worker : LatestWorker
    """

    def __init__(self, explorer: Explorer | None = None, *, start: bool = True, settings_path=None):
        self.explorer = explorer if explorer is not None else Explorer()
        #: where each solved setting is kept for a reload (``ueejam.classroom.settings``), or None
        self.settings_path = settings_path
        ex = self.explorer
        self._want_cold = False
        self._state, self._message = "idle", ""
        slider = dict(continuous_update=False, style={"description_width": "70px"}, layout={"width": "330px"})
        # whole slots only: the slider's step and low end are the slot length (:meth:`_on_dt`), and a typed
        # value between two slots is moved to the nearer one (:meth:`_on_T`) before anything is solved
        self.T = widgets.FloatSlider(
            value=whole_slots(float(ex.T), float(ex.dt)),
            min=float(ex.dt),
            max=max(T_SLIDER_MAX_S, whole_slots(float(ex.T), float(ex.dt))),
            step=float(ex.dt),
            description="T (s)",
            readout_format=".0f",
            **slider,
        )
        self.dt = widgets.Dropdown(
            options=list(DT_CHOICES),
            value=_dt_choice(ex.dt),
            description="slot dt",
            style=slider["style"],
            layout=slider["layout"],
        )
        self.aircraft = widgets.Dropdown(
            options=[(AIRCRAFT_LABELS[a], a) for a in AIRCRAFT_NAMES],
            value=ex.aircraft,
            description="aircraft",
            style=slider["style"],
            layout=slider["layout"],
        )
        self.aircraft.tooltip = "fixed-wing: the paper's power model; rotary-wing: Zeng, Xu and Zhang's (it can hover)"
        self.P_m = widgets.FloatLogSlider(
            value=float(ex.P_m), base=10, min=-3, max=1, step=0.1, description="P_m (W)", readout_format=".3g", **slider
        )
        self.jammer_radius = widgets.FloatSlider(
            value=float(ex.jammer_radius),
            min=0.0,
            max=max(300.0, float(ex.jammer_radius)),
            step=10.0,
            description="r (m)",
            readout_format=".0f",
            **slider,
        )
        self.jammer_radius.tooltip = (
            "jammer position error r: each jammer is somewhere within r of its position; "
            "0 = the paper (positions known), > 0 = designs for the worst case"
        )
        self.algorithm_boxes = {
            alg: widgets.Checkbox(
                value=alg in ex.algorithms, description=LABELS[alg], indent=False, layout={"width": "330px"}
            )
            for alg in ALGORITHMS
        }
        self.jammer_rows = widgets.VBox()
        # the buttons are words, no icons: an icon is FontAwesome's, which the app's page does not load
        self.add_jammer_button = widgets.Button(description="+ add jammer", layout={"width": "auto"})
        self.cold_button = widgets.Button(
            description="solve from scratch",
            layout={"width": "auto"},
            tooltip="a cold solve instead of a warm start from the previous result",
        )
        self.status = widgets.HTML()
        # shown at its natural size beside the controls in a 1024 px window, larger on a wider one
        self.figure = widgets.Image(format="png", layout={"width": "100%", "max_width": f"{int(1.5 * PROJECTOR_PX)}px"})
        self.metrics = widgets.HTML()
        for w, name in (
            (self.T, "T"),
            (self.dt, "dt"),
            (self.aircraft, "aircraft"),
            (self.P_m, "P-m"),
            (self.jammer_radius, "jammer-radius"),
            (self.status, "status"),
            (self.figure, "figure"),
            (self.metrics, "metrics"),
            (self.add_jammer_button, "add-jammer"),
            (self.cold_button, "cold"),
        ):
            w.add_class(f"ueejam-{name}")
        for alg, box in self.algorithm_boxes.items():
            box.add_class(f"ueejam-show-{alg}")
        self._rebuild_jammer_rows()

        self.T.observe(self._on_T, "value")
        self.dt.observe(self._on_dt, "value")
        self.aircraft.observe(lambda c: self._changed(aircraft=c.new), "value")
        self.P_m.observe(lambda c: self._changed(P_m=c.new), "value")
        self.jammer_radius.observe(lambda c: self._changed(jammer_radius=c.new), "value")
        for box in self.algorithm_boxes.values():
            box.observe(
                lambda c: self._changed(algorithms=[a for a, b in self.algorithm_boxes.items() if b.value]), "value"
            )
        self.add_jammer_button.on_click(self._on_add_jammer)
        self.cold_button.on_click(lambda _: self.request(cold=True))

        controls = widgets.VBox(
            [
                widgets.HTML("<b>Flight</b>"),
                self.T,
                self.dt,
                self.aircraft,
                widgets.HTML("<b>Jammers</b>"),
                self.P_m,
                self.jammer_radius,
                self.jammer_rows,
                self.add_jammer_button,
                widgets.HTML("<b>Show</b>"),
                *self.algorithm_boxes.values(),
                self.cold_button,
            ],
            layout={"width": "360px", "flex": "0 0 360px"},
        )
        # the box around the figure is dimmed while solving (the image itself stays untouched)
        self.figure_box = widgets.Box([self.figure], layout={"width": "100%"})
        self.figure_box.add_class("ueejam-figure-box")
        results = widgets.VBox(
            [self.status, self.figure_box, self.metrics], layout={"flex": "1 1 auto", "min_width": "0"}
        )
        self.widget = widgets.HBox([widgets.HTML(_CSS), controls, results], layout={"align_items": "flex-start"})
        self.widget.add_class("ueejam-explorer")
        self.figure.value = ex.figure_png()
        self.metrics.value = ex.metrics_html()
        self._set_status("ready" if ex.results else "idle", 0, "shown" if ex.results else "no result yet")
        self.worker = LatestWorker(self._job, self._publish, self._on_submit)
        if ex.shared is not None:
            ex.shared.on_wait = self._on_wait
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
        if self.explorer.shared is not None:
            self.explorer.shared.turn.leave()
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

    def _on_T(self, change) -> None:
        whole = whole_slots(change.new, self.dt.value)
        if whole != change.new:  # between two slots (typed): to the nearer one, whose own change solves it
            self.T.value = whole
            return
        self._changed(T=whole)

    def _on_dt(self, change) -> None:
        dt = float(change.new)
        whole = whole_slots(self.T.value, dt)
        self.explorer.set(dt=dt, T=whole)
        with self.T.hold_trait_notifications():
            self.T.min, self.T.step = dt, dt
            self.T.max = whole_slots(self.T.max, dt)
        if whole != self.T.value:
            self.T.value = whole  # its change asks for the solve
        else:
            self.request()

    def _on_add_jammer(self, _button=None) -> None:
        self.explorer.add_jammer()
        self._rebuild_jammer_rows()
        self.request()

    def _rebuild_jammer_rows(self) -> None:
        old = list(self.jammer_rows.children)
        rows = []
        for i, (x, y) in enumerate(self.explorer.jammers):
            common = dict(
                continuous_update=False,
                readout_format=".0f",
                style={"description_width": "50px"},
                layout={"width": "290px"},
            )
            sx = widgets.FloatSlider(
                value=x, min=min(-800, x), max=max(800, x), step=10, description=f"J{i + 1} x", **common
            )
            sy = widgets.FloatSlider(value=y, min=min(-300, y), max=max(1300, y), step=10, description="y", **common)
            rm = widgets.Button(description="\u00d7", tooltip=f"remove jammer {i + 1}", layout={"width": "40px"})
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
        self.figure_box.add_class("ueejam-stale")
        self._set_status("solving", generation, "solving… (the dimmed result stays until the new one is ready)")

    def _on_wait(self, ahead: int | None) -> None:
        if ahead is None:
            self._on_submit(self.worker.generation)
        else:
            who = "you are next" if ahead == 0 else f"{ahead} student{'s' if ahead > 1 else ''} ahead of you"
            self._set_status(
                "queued",
                self.worker.generation,
                f"queued: the class solves {self.explorer.shared.classroom.queue.slots} at a time, {who}",
            )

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
        if self.settings_path is not None:  # a solved setting only: a refused one stays on this page
            save_settings(explorer_settings(self.explorer), self.settings_path)
        png, table = self.explorer.figure_png(), self.explorer.metrics_html()
        hows = {a: PLAIN_HOW[r.how] + (" (class cache)" if r.shared else "") for a, r in self.explorer.records.items()}
        if len(set(hows.values())) == 1:
            words = f"each design {next(iter(hows.values()))}"
        else:
            words = "; ".join(f"{LABELS[a]} {how}" for a, how in hows.items())
        return _Outcome(True, png, table, words, time.perf_counter() - t0)

    def _publish(self, generation: int, outcome: _Outcome) -> None:
        if outcome.ok:
            self.figure.value = outcome.png
            self.metrics.value = outcome.table
            s = self.explorer.shown_scenario
            jammers = f"{s.M} jammer{'' if s.M == 1 else 's'}"
            if s.M and s.jammer_radii[0] > 0:
                jammers += f" within {s.jammer_radii[0]:g} m"
            text = f"ready: T = {s.T:g} s, dt = {s.dt:g} s, {jammers}; {outcome.seconds:.1f} s"
            message = text + (f", {outcome.message}" if outcome.message else "")
            self._set_status("ready", generation, message, seconds=outcome.seconds)
        else:
            self._set_status(
                "error", generation, f"not solved: {outcome.message}. The last good result stays on screen."
            )

    def _set_status(self, state: str, generation: int, text: str, seconds: float | None = None) -> None:
        self._state, self._message = state, text
        if state not in ("solving", "queued"):
            self.figure_box.remove_class("ueejam-stale")
        color = {"idle": "#555555", "queued": "#6a4c93", "solving": "#8a6d00", "ready": "#1b5e20", "error": "#b71c1c"}[
            state
        ]
        icon = {"idle": "·", "queued": "⌛", "solving": "⏳", "ready": "✔", "error": "⚠"}[state]
        took = "" if seconds is None else f' data-seconds="{seconds:.3f}"'  # the kernel's time, for the bench
        self.status.value = (
            f'<div class="ueejam-state" data-state="{state}" data-generation="{generation}"{took} '
            f'style="color: {color}">{icon} {html.escape(text)}</div>'
        )

    @property
    def state(self) -> str:
        """ "idle" (nothing requested yet), "queued", "solving", "ready" or "error", as the status line shows."""
        return self._state

    @property
    def message(self) -> str:
        """The status line's text."""
        return self._message


def whole_slots(T: float, dt: float) -> float:
    """The flight time nearest ``T`` that is a whole number (>= 1) of slots of ``dt`` s (half a slot rounds up)."""
    return max(1, math.floor(T / dt + 0.5)) * dt


def _dt_choice(dt: float) -> float:
    for _, value in DT_CHOICES:
        if abs(value - float(dt)) < 1e-12:
            return value
    raise ValueError(f"dt must be one of {', '.join(f'{v:g}' for _, v in DT_CHOICES)} s in the widget, got {dt!r}")


def explorer(base: Scenario | None = None, **params: Any) -> ExplorerApp:
    """Build the explorer app (see :class:`Explorer` for ``params``) and start its first solve.

    In a kernel started by ``python -m ueejam classroom`` the explorer joins the class
    (``ueejam.classroom.server.Classroom.from_environment``): shared results, queued solves.
    With a settings file (``ueejam.classroom.settings.ENV_SETTINGS``, set on a hub for each
    student) it starts from the student's last solved settings and keeps each new one there.

    Examples
    --------
    >>> app = explorer(T=200.0, dt=2.0)   # doctest: +SKIP
    >>> app                               # doctest: +SKIP  (displays the widgets)
    """
    from .server import Classroom

    classroom = Classroom.from_environment()
    path = settings_file()
    kept = load_settings(path) if path is not None else {}
    shared = classroom.student() if classroom else None
    try:
        explorer = Explorer(base, shared=shared, **{**params, **kept})
    except ValueError:  # kept by another version of the explorer: start from the notebook's values
        explorer = Explorer(base, shared=shared, **params)
    return ExplorerApp(explorer, settings_path=path)

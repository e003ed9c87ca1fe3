"""The classroom explorer's table and figure, as pure functions of what it has on show.

:func:`metric_rows` and :func:`metrics_html` make the metrics table of the shown records;
:func:`draw` and :func:`figure_png` draw the map with the trajectories and the speed
profiles. :class:`ueejam.classroom.explorer.Explorer` calls them with its result on show.

EE is shown in physical kbit per joule, dt * sum R / E, which does not depend on the slot
length (:ref:`erratum-units`); Table I's sum R / E appears only under the label
:data:`TABLE1_LABEL`. With a jammer radius > 0 the map shades the disks and the table shows
the worst-case EE (``ueejam.evaluate_worst_case``) beside the EE at the listed positions.
"""

from __future__ import annotations

import html
import io
from collections.abc import Iterable, Mapping, Sequence
from typing import Any

import numpy as np
from matplotlib.figure import Figure

from ..algorithms import LABELS, Solution
from ..model import SUMMARY_LABELS, evaluate_worst_case
from ..plotting import ee_sentence, plot_speeds, plot_trajectories, shared_legend, style
from ..scenario import Scenario
from .planner import SolveRecord

#: Label of the physical energy efficiency, the one the explorer compares.
EE_LABEL = SUMMARY_LABELS["energy_efficiency"]
#: Label of Table I's energy efficiency wherever the explorer shows it.
TABLE1_LABEL = SUMMARY_LABELS["table1_energy_efficiency"]
#: Columns of :func:`metrics_html`: key of :func:`metric_rows`, a short header (one line on a
#: projector) and the header's tooltip. One EE column, the physical one; Table I's convention
#: is in the EE cells' tooltips and the table's note.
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
#: The explorer's panels in the projector style, as fractions of its figure: what ``tight_layout`` finds for
#: every scenario (``tests/test_classroom.py`` checks), fixed, since finding it is 40 % of a figure's time.
#: The bottom is the legend's height plus ``bottom``.
PROJECTOR_LAYOUT = dict(left=0.14, right=0.965, top=0.826, wspace=0.35, bottom=0.186)

#: Number formats of the columns in :func:`metrics_html` (the rest as text).
_FORMATS = dict(
    energy_efficiency="{:.4f}",
    worst_energy_efficiency="{:.4f}",
    throughput_mbit="{:.2f}",
    energy_kj="{:.1f}",
    average_speed="{:.1f}",
)


def metric_rows(records: Mapping[str, SolveRecord]) -> list[dict[str, Any]]:
    """One row per record: ``algorithm``, the keys of :data:`COLUMNS` and of ``Metrics.summary()``.

    ``energy_efficiency`` is the physical EE (``Metrics.energy_efficiency``);
    ``table1_energy_efficiency`` is Table I's sum R / E (``Metrics.table1_energy_efficiency``);
    ``worst_energy_efficiency`` is the physical EE with the jammers at their worst
    points (``evaluate_worst_case``; equal to the EE with radius 0); ``how`` and ``solve_s``
    say how the result was obtained and in how many seconds.
    """
    rows = []
    for alg, rec in records.items():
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
                solve_s=sol.wall_time,
                worst_energy_efficiency=worst,
            )
        )
    return rows


def metrics_html(scenario: Scenario | None, rows: Sequence[dict[str, Any]]) -> str:
    """The rows of :func:`metric_rows` for ``scenario`` as an HTML table, with a sentence on what they mean above it.

    Each row carries ``data-algorithm`` and the full-precision ``data-ee``; each EE
    cell's tooltip gives Table I's convention, and the note under the table explains it.
    With a jammer radius > 0, :data:`WORST_COLUMN` follows the EE column.
    """
    cell = 'style="padding: 2px 10px; white-space: nowrap"'
    robust = scenario is not None and bool(np.any(scenario.jammer_radii > 0))
    columns = _columns(robust)
    th = cell.replace("nowrap", "normal") if robust else cell  # the wider table wraps its headers to fit
    head = "".join(f'<th {th} title="{html.escape(tip)}">{html.escape(h)}</th>' for h, tip in columns.values())
    body = []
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


def draw(fig: Figure, scenario: Scenario | None, solutions: Mapping[str, Solution], projector: bool = False) -> Figure:
    """Draw the map of ``scenario`` with the trajectories (left) and the speed profiles (right) into ``fig``.

    ``fig`` is cleared first; its size and text follow the current matplotlib style. With
    ``scenario`` None the map stays empty. ``projector=True`` (the projector style's figure of
    :func:`figure_png`) lays the panels out by :data:`PROJECTOR_LAYOUT` instead of measuring.
    """
    fig.clear()
    ax_map, ax_speed = fig.subplots(1, 2)
    if scenario is not None:
        jammers = f"{scenario.M} jammer{'s' if scenario.M != 1 else ''}"
        power = f", P_m = {scenario.jammer_powers[0]:g} W" if scenario.M else ""
        radius = f", r = {scenario.jammer_radii[0]:g} m" if np.any(scenario.jammer_radii > 0) else ""
        plot_trajectories(
            scenario,
            solutions,
            ax_map,
            title=f"T = {scenario.T:g} s, dt = {scenario.dt:g} s\n{jammers}{power}{radius}",
        )  # its disks too, when a radius is > 0
        _frame_map(ax_map, scenario, solutions.values())
    if solutions:
        plot_speeds(solutions, ax_speed, title="speed profile")
        ax_speed.get_legend().remove()
    else:
        ax_speed.text(0.5, 0.5, "no result yet", ha="center", va="center", transform=ax_speed.transAxes)
        ax_speed.set_axis_off()
    legend = ax_map.get_legend()
    if legend is not None:  # one legend for both panels, under them
        legend.remove()
        legend = shared_legend(fig, ax_map, ncol=4, inside=True, tight=not projector)
        if projector:
            layout = dict(PROJECTOR_LAYOUT)
            layout["bottom"] += legend.get_window_extent().height / fig.bbox.height
            fig.subplots_adjust(**layout)
    else:
        fig.tight_layout()
    return fig


def figure_png(
    scenario: Scenario | None, solutions: Mapping[str, Solution], dpi: float | None = None, shared=None
) -> bytes:
    """:func:`draw` in the projector style (``plotting.style("projector")``), as PNG bytes; no pyplot.

    ``dpi`` defaults to the style's, which shows the figure at its natural size
    :data:`ueejam.plotting.PROJECTOR_PX` wide. With ``shared`` (a class's
    ``ueejam.classroom.server.SharedSolves``) and a scenario, a figure that a kernel has drawn
    already comes from the class (``SharedSolves.figure``): the same bytes, without drawing
    them again.
    """
    if shared is None or scenario is None:
        return _png(scenario, solutions, dpi)
    shown = (scenario.to_dict(), list(solutions.items()))  # everything the figure draws
    return shared.figure(shown, dpi, lambda: _png(scenario, solutions, dpi))


def _png(scenario: Scenario | None, solutions: Mapping[str, Solution], dpi: float | None) -> bytes:
    buf = io.BytesIO()
    with style("projector"):
        draw(Figure(), scenario, solutions, projector=True).savefig(buf, format="png", dpi=dpi)
    return buf.getvalue()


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

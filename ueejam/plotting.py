"""Figures with matplotlib: the system (Fig. 1), trajectories (Figs. 2 and 4), speeds (Fig. 3),
the rate over the plane, the power curve, and an animation of SCA.

Every function draws on an ``ax`` it is given (or a new one) and returns the axes, so
notebooks and the classroom explorer compose them freely.

Figures are drawn for the place they are shown in. :func:`use_style` ``("book")`` sizes
text for the book's content column (:data:`COLUMN_PX` pixels wide at a 1280 px window):
:func:`book_figsize` gives a figure that fills the column, and every text is at least
:data:`MIN_TEXT_PX` pixels tall as displayed. ``"projector"`` is larger, for the classroom
explorer on a projector. :func:`smallest_text_px` measures a figure's smallest text as it
will be displayed; in IPython the book style also checks every figure it renders and
writes the measured size into the PNG (text chunk :data:`TEXT_PX_KEY`), so the book's
browser test can check the size at which each figure is shown.
"""

from __future__ import annotations

import contextlib
import re
import tempfile
import warnings
from collections.abc import Iterator, Mapping, Sequence
from pathlib import Path

import matplotlib as mpl
import matplotlib.pyplot as plt
import numpy as np
from matplotlib import animation
from matplotlib.figure import Figure
from matplotlib.text import Text

from . import model
from .algorithms import LABELS
from .scenario import Scenario

#: Line styles of the three algorithms, used by every figure.
STYLE = {
    "max-ee": dict(color="tab:red", label="Max EE", lw=1.8),
    "max-ee-no-jamming": dict(color="tab:green", label="Max EE without jamming", lw=1.5, ls="--"),
    "max-throughput": dict(color="tab:blue", label="Max Throughput", lw=1.2, ls="-."),
}

#: Line styles of other lines (a researcher's own designs, a sweep's series): a dash pattern each.
LINE_STYLES = (  # none of them the solid, dashed or dash-dotted lines of STYLE
    dict(color="black", lw=1.6, ls=":"),
    dict(color="tab:orange", lw=1.6, ls=(0, (8, 2))),
    dict(color="tab:purple", lw=1.6, ls=(0, (5, 1, 1, 1, 1, 1))),
    dict(color="tab:brown", lw=1.6, ls=(0, (1, 3))),
    dict(color="tab:gray", lw=1.6, ls=(0, (10, 3, 3, 3))),
    dict(color="tab:olive", lw=1.6, ls=(0, (3, 1))),
)
#: Markers of jammers with different powers, one each.
JAMMER_MARKERS = ("X", "P", "D", "v", "*", "h")

#: Width (px) of the book's content column at a 1280 px browser window (sphinx-book-theme).
COLUMN_PX = 688
#: Screen pixels per inch of a figure drawn for the book: a figure COLUMN_PX / DPI inches
#: wide is shown at its natural size in the column.
DPI = 100
#: The smallest text (px, as displayed) any figure may have.
MIN_TEXT_PX = 9.0
#: PNG text chunk where the book style records a figure's smallest text, in image pixels.
TEXT_PX_KEY = "ueejam:smallest-text-px"
#: Width (px) at which the explorer's figure is drawn for the classroom app: beside the
#: controls in a 1024 px wide projector window, shown at its natural size.
PROJECTOR_PX = 640
#: The smallest figure text (px) of the projector style at PROJECTOR_PX, for the back of a room.
MIN_PROJECTOR_TEXT_PX = 15.0

_COMMON = {
    "figure.dpi": DPI,
    "savefig.dpi": DPI,
    "savefig.bbox": "tight",
    "savefig.pad_inches": 0.05,
    "axes.grid": False,
    "legend.framealpha": 0.9,
    "figure.facecolor": "white",
    "savefig.facecolor": "white",
}
#: rcParams of each style: text sizes in points (1 pt = DPI / 72 px as displayed at full size).
STYLES = {
    # 10 pt = 13.9 px; the smallest relative size used here, x-small, is 6.9 pt = 9.6 px
    "book": {
        **_COMMON,
        "font.size": 10,
        "axes.titlesize": 11,
        "axes.labelsize": 10,
        "legend.fontsize": 9,
        "xtick.labelsize": 9,
        "ytick.labelsize": 9,
        "figure.figsize": (COLUMN_PX / DPI, 0.62 * COLUMN_PX / DPI),
        "lines.linewidth": 1.6,
        "lines.markersize": 6,
    },
    # for a projector: 12 pt = 16.7 px and 11 pt = 15.3 px at full size, figures PROJECTOR_PX wide
    "projector": {
        **_COMMON,
        "font.size": 12,
        "axes.titlesize": 12,
        "axes.labelsize": 12,
        "legend.fontsize": 11,
        "xtick.labelsize": 11,
        "ytick.labelsize": 11,
        "figure.figsize": (PROJECTOR_PX / DPI, 0.55 * PROJECTOR_PX / DPI),
        "lines.linewidth": 2.4,
        "lines.markersize": 8,
        "axes.linewidth": 1.1,
    },
}


def book_figsize(aspect: float = 0.62, width: float = 1.0) -> tuple[float, float]:
    """A figure size (inches) for the book's content column.

    Parameters
    ----------
    aspect : float
        Height over width.
    width : float
        Share of the column's width, in (0, 1].

    Returns
    -------
    (width, height) in inches: a figure that is shown at ``width`` of the column, at its
    natural size (1 inch = :data:`DPI` px).
    """
    if not 0 < width <= 1:
        raise ValueError(f"width is the share of the column, in (0, 1]; got {width}")
    if not 0 < aspect <= 3:
        raise ValueError(f"aspect is height over width, in (0, 3]; got {aspect}")
    w = width * COLUMN_PX / DPI
    return (w, aspect * w)


def _texts(fig: Figure) -> list[Text]:
    return [t for t in fig.findobj(Text) if t.get_visible() and t.get_text().strip() and t.figure is not None]


def smallest_text_px(fig: Figure, display_px: float = COLUMN_PX) -> float:
    """The height (px) of the figure's smallest visible text as displayed at most ``display_px`` wide.

    The figure is measured as saved (``bbox_inches="tight"`` with the style's padding), then
    scaled down to ``display_px`` if it is wider, as a browser shows an image in a column.
    A figure without text gives infinity.
    """
    fig.draw_without_rendering()  # lay the figure out, as saving it would
    texts = _texts(fig)
    if not texts:
        return float("inf")
    bbox = fig.get_tightbbox()
    width_px = (bbox.width + 2 * mpl.rcParams["savefig.pad_inches"]) * fig.dpi
    scale = min(1.0, display_px / width_px)
    return min(t.get_fontsize() for t in texts) * fig.dpi / 72 * scale


def check_text_size(fig: Figure, display_px: float = COLUMN_PX, min_px: float = MIN_TEXT_PX) -> float:
    """:func:`smallest_text_px`, with a ValueError if it is below ``min_px``."""
    px = smallest_text_px(fig, display_px)
    if px < min_px:
        w, h = fig.get_size_inches()
        raise ValueError(
            f"the smallest text of a {w:.2f} x {h:.2f} in figure is {px:.1f} px when it is shown "
            f"{display_px:g} px wide; it must be at least {min_px:g} px: draw the figure narrower "
            f"(plotting.book_figsize) or its text larger"
        )
    return px


def _book_png(fig: Figure) -> str | None:
    """IPython's PNG of ``fig`` (base64), with its smallest displayed text recorded and checked."""
    from IPython.core.pylabtools import print_figure

    px = smallest_text_px(fig, display_px=float("inf"))  # in image pixels, before any scaling
    shown = smallest_text_px(fig, COLUMN_PX)
    if shown < MIN_TEXT_PX:
        w, h = fig.get_size_inches()
        warnings.warn(
            f"a {w:.2f} x {h:.2f} in figure shows its smallest text at {shown:.1f} px in the book's "
            f"{COLUMN_PX} px column (at least {MIN_TEXT_PX:g} px): use plotting.book_figsize()",
            stacklevel=2,
        )
    meta = {TEXT_PX_KEY: f"{px:.2f}"} if np.isfinite(px) else {}
    return print_figure(fig, fmt="png", base64=True, bbox_inches="tight", metadata=meta)


def use_style(name: str = "book") -> None:
    """Set matplotlib's rcParams for figures shown in the book (``"book"``) or on a projector (``"projector"``).

    In IPython (a notebook, the book's build), ``"book"`` also renders each figure with
    its smallest text checked against :data:`MIN_TEXT_PX` in the column (a warning if
    smaller) and recorded in the PNG.
    """
    if name not in STYLES:
        raise ValueError(f"style must be one of {sorted(STYLES)}; got {name!r}")
    mpl.rcParams.update(STYLES[name])
    try:
        from IPython import get_ipython
    except ImportError:  # pragma: no cover - IPython is installed with the book's dependencies
        return
    ip = get_ipython()
    if ip is not None and name == "book":
        # load the backend now: the inline backend registers its own PNG formatter when it loads
        plt.switch_backend(mpl.get_backend())
        ip.display_formatter.formatters["image/png"].for_type(Figure, _book_png)


@contextlib.contextmanager
def style(name: str) -> Iterator[None]:
    """A context in which figures are drawn in the style ``name`` (see :func:`use_style`); rcParams only."""
    if name not in STYLES:
        raise ValueError(f"style must be one of {sorted(STYLES)}; got {name!r}")
    with mpl.rc_context(STYLES[name]):
        yield


def style_figsize(aspect: float, share: float = 1.0) -> tuple[float, float]:
    """A figure size (inches): ``share`` of the current style's width (rcParams ``figure.figsize``), ``aspect`` high."""
    w = share * mpl.rcParams["figure.figsize"][0]
    return (w, aspect * w)


def _path(scenario: Scenario, q: np.ndarray) -> np.ndarray:
    """The flown path: the start point, then q[1..N] (q holds the position at the end of each slot)."""
    return np.vstack([scenario.start, q])


def _ax(ax=None, aspect: float = 0.62, share: float = 1.0):
    if ax is None:
        _, ax = plt.subplots(figsize=style_figsize(aspect, share))
    return ax


def plot_nodes(scenario: Scenario, ax=None, legend: bool = True):
    """The ground nodes seen from above: source s, jammers, start and end points, and any extra constraint."""
    ax = _ax(ax)
    s = scenario
    ax.plot(*s.source, marker="^", ms=11, color="black", ls="none", label="source $s$", zorder=5)
    if s.M:
        jam, powers = s.jammer_array, s.jammer_powers
        if np.all(powers == powers[0]):  # one power: one legend entry
            label = f"jammers ({powers[0]:.3g} W)" if s.M > 1 else f"jammer ({powers[0]:.3g} W)"
            ax.plot(jam[:, 0], jam[:, 1], marker="X", ms=11, color="tab:purple", ls="none", label=label, zorder=5)
        else:  # each jammer its power and its own marker (told apart without colour)
            for m, (xy, power) in enumerate(zip(jam, powers)):
                marker = JAMMER_MARKERS[m % len(JAMMER_MARKERS)]
                ax.plot(
                    *xy, marker=marker, ms=11, color="tab:purple", ls="none", label=f"jammer {m + 1} ({power:.3g} W)"
                )
    ax.plot(*s.start, marker="o", ms=8, color="tab:gray", ls="none", label="start", zorder=5)
    ax.plot(*s.end, marker="s", ms=8, color="tab:gray", ls="none", label="end", zorder=5)
    for extra in s.constraints:  # each extra constraint draws itself (a no-fly zone: a hatched disk)
        extra.draw(ax)
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_aspect("equal", adjustable="datalim")
    if legend:
        ax.legend(loc="best")
    return ax


def plot_system(scenario: Scenario, ax=None, q: np.ndarray | None = None):
    """Figure 1: the source and jammers on the ground, the UAV's path at height H, the links.

    ``q`` is a trajectory to draw at height H (default: the straight line from start to end).
    """
    if ax is None:
        fig = plt.figure(figsize=style_figsize(0.6))
        # the 3-D axes on the left, the legend beside it (a legend inside 3-D axes covers the box)
        ax = fig.add_axes((0.0, 0.0, 0.64, 1.0), projection="3d")
    s = scenario
    if q is None:
        q = np.linspace(s.start, s.end, 50)
    H = s.H
    ax.plot(q[:, 0], q[:, 1], np.full(len(q), H), color="tab:red", lw=1.5, label=f"UAV path at H = {H:g} m")
    uav = q[len(q) // 2]
    ax.scatter(*uav, H, marker="P", s=90, color="tab:red", label="UAV $u$", depthshade=False)
    ax.scatter(*s.source, 0, marker="^", s=90, color="black", label="source $s$", depthshade=False)
    ax.plot([s.source[0], uav[0]], [s.source[1], uav[1]], [0, H], color="black", lw=1, label="data link")
    for i, j in enumerate(s.jammers):
        ax.scatter(*j, 0, marker="X", s=90, color="tab:purple", label="jammers" if i == 0 else None, depthshade=False)
        ax.plot(
            [j[0], uav[0]],
            [j[1], uav[1]],
            [0, H],
            color="tab:purple",
            lw=1,
            ls=":",
            label="jamming" if i == 0 else None,
        )
    for p, name in ((s.start, "start"), (s.end, "end")):
        ax.plot([p[0], p[0]], [p[1], p[1]], [0, H], color="tab:gray", lw=0.8, ls="--")
        ax.text(p[0], p[1], H * 1.15, name, ha="center", fontsize="small")
    ax.set_xlabel("x (m)")
    ax.set_ylabel("y (m)")
    ax.set_zlabel("height (m)")
    ax.set_zlim(0, 2.5 * H)
    ax.legend(loc="center left", bbox_to_anchor=(1.16, 0.5), frameon=False)
    return ax


def line_style(key: str, k: int = 0) -> dict:
    """Line ``key``'s style: :data:`STYLE` for an algorithm, else the k-th of :data:`LINE_STYLES`, labelled ``key``.

    Every style has its own dash pattern, so lines stay apart in grayscale.
    """
    return STYLE.get(key) or dict(label=str(key), **LINE_STYLES[k % len(LINE_STYLES)])


def plot_trajectories(
    scenario: Scenario,
    solutions: Mapping[str, object],
    ax=None,
    title: str | None = None,
    legend: bool = True,
    disks: bool = True,
):
    """Figures 2 and 4: trajectories (``{name: Solution or q array}``) over the nodes.

    Parameters
    ----------
    scenario : Scenario
        Its nodes are drawn, jammers with their powers in the legend.
    solutions : mapping
        ``{name: Solution or (N, 2) array q}``; each path is drawn from the start point
        through q[1..N]. An algorithm's name takes its style of :data:`STYLE`, any other
        name the next of :data:`LINE_STYLES` (a dash pattern each, for grayscale).
    ax : matplotlib Axes, optional
    title : str, optional
    legend : bool
        False leaves the legend out, for panels that share one (:func:`shared_legend`).
    disks : bool
        Shade each jammer's position-error disk (``scenario.jammer_radius`` > 0), in the legend.
    """
    ax = _ax(ax, aspect=0.95, share=0.8)
    others = 0
    for name, sol in solutions.items():
        path = _path(scenario, getattr(sol, "q", sol))
        style = line_style(name, others)
        others += name not in STYLE
        ax.plot(path[:, 0], path[:, 1], **style)
    if disks and np.any(scenario.jammer_radii > 0):
        plot_jammer_disks(scenario, ax)
    plot_nodes(scenario, ax, legend=False)
    if legend:
        ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.13), ncol=2)
    if title:
        ax.set_title(title)
    return ax


def shared_legend(fig: Figure, axes, ncol: int = 4, inside: bool = False, tight: bool = True):
    """One legend under all the panels of ``fig``, with each label of ``axes`` once (in order).

    By default the legend hangs below the figure, which grows to hold it when saved with
    ``bbox_inches="tight"`` (as the book shows figures). ``inside=True`` puts it at the
    bottom of the figure and lays the panels out above it, for a figure saved at its own
    size (animation frames); with ``tight=False`` the caller lays them out.
    """
    handles: dict[str, object] = {}
    for ax in np.atleast_1d(axes).ravel():
        for h, label in zip(*ax.get_legend_handles_labels()):
            handles.setdefault(label, h)
    if not inside:
        return fig.legend(
            list(handles.values()), list(handles), loc="upper center", bbox_to_anchor=(0.5, 0.0), ncol=ncol
        )
    legend = fig.legend(list(handles.values()), list(handles), loc="lower center", ncol=ncol)
    if tight:  # the legend's height is measured by the figure's renderer: no draw of the whole figure first
        fig.tight_layout(rect=(0, legend.get_window_extent().height / fig.bbox.height, 1, 1))
    return legend


def plot_speeds(
    solutions: Mapping[str, object], ax=None, title: str | None = None, dt: float | None = None, legend: bool = True
):
    """Figure 3: speed ||v[n]|| against time, for Solutions or (N, 2) velocity arrays (then give ``dt``).

    ``legend=False`` leaves the legend out, for panels that share one (:func:`shared_legend`).
    """
    ax = _ax(ax, aspect=0.55)
    for alg, sol in solutions.items():
        v = getattr(sol, "v", sol)
        if dt is None and not hasattr(sol, "scenario"):
            raise ValueError("plot_speeds needs dt (the slot length in s) to plot velocity arrays")
        step = dt if dt is not None else sol.scenario.dt
        t = step * np.arange(1, len(v) + 1)
        ax.plot(t, np.linalg.norm(v, axis=1), **STYLE.get(alg, dict(label=str(alg))))
    ax.set_xlabel("time (s)")
    ax.set_ylabel("speed (m/s)")
    ax.grid(alpha=0.3)
    if legend:
        ax.legend()
    if title:
        ax.set_title(title)
    return ax


def plot_rate_map(scenario: Scenario, ax=None, extent: Sequence[float] = (-700, 700, -200, 1200), n: int = 141):
    """The rate B log2(1 + SINR) a UAV at height H would get at each point of the plane (Mbit/s)."""
    ax = _ax(ax, aspect=0.85, share=0.85)
    x = np.linspace(extent[0], extent[1], n)
    y = np.linspace(extent[2], extent[3], n)
    X, Y = np.meshgrid(x, y)
    R = model.rate(scenario, np.column_stack([X.ravel(), Y.ravel()])).reshape(X.shape) / 1e6
    mesh = ax.pcolormesh(X, Y, R, shading="auto", cmap="viridis")
    ax.figure.colorbar(mesh, ax=ax, label="rate (Mbit/s)")
    ax.contour(X, Y, R, levels=8, colors="white", linewidths=0.5, alpha=0.6)
    plot_nodes(scenario, ax, legend=True)
    return ax


def plot_power_curve(scenario: Scenario, ax=None, speeds: np.ndarray | None = None):
    """Propulsion power of level flight against speed (fixed-wing c1 V^3 + c2 / V), its terms, its minimum marked."""
    ax = _ax(ax, aspect=0.6)
    V = np.linspace(scenario.v_min, scenario.v_max, 400) if speeds is None else np.asarray(speeds)
    v = np.column_stack([V, np.zeros_like(V)])
    P = model.propulsion_power(scenario, v, np.zeros_like(v))
    ax.plot(V, P, color="black", label=scenario.aircraft.power_label)
    styles = (("--", "tab:orange"), (":", "tab:blue"), ("-.", "tab:green"))
    for (label, term), (ls, color) in zip(scenario.aircraft.power_terms(V).items(), styles, strict=False):
        ax.plot(V, term, ls=ls, color=color, label=label)
    k = int(np.argmin(P))
    ax.plot(V[k], P[k], "o", color="tab:red", label=f"minimum {P[k]:.0f} W at {V[k]:.1f} m/s")
    ax.set_ylim(0, min(P.max(), 8 * P[k]))
    ax.set_xlabel("speed V (m/s)")
    ax.set_ylabel("power (W)")
    ax.grid(alpha=0.3)
    ax.legend()
    return ax


#: Matplotlib's animation buttons use Font Awesome 4 icons from a CDN; these glyphs (in the
#: common DejaVu fonts) need nothing.
_BUTTON_GLYPHS = {
    "fa fa-minus": "&minus;",
    "fa fa-plus": "+",
    "fa fa-pause": "&#x275A;&#x275A;",
    "fa fa-fast-backward": "|&#x25C0;&#x25C0;",
    "fa fa-fast-forward": "&#x25B6;&#x25B6;|",
    "fa fa-step-backward": "|&#x25C0;",
    "fa fa-step-forward": "&#x25B6;|",
    "fa fa-play": "&#x25B6;",
    "fa fa-play fa-flip-horizontal": "&#x25C0;",
}


def animation_html(anim: animation.Animation) -> str:
    """The animation as self-contained HTML (like ``to_jshtml``) that needs no network at all.

    The frames are embedded as PNG data, each with its smallest text recorded (text chunk
    :data:`TEXT_PX_KEY`, in image pixels) as the book style records it for figures; the
    stylesheet link to a CDN that matplotlib adds for its button icons is removed and the
    icons are replaced by Unicode glyphs.
    """
    fig = anim._fig  # the animation's figure and frame interval, as its own to_jshtml reads them
    meta = {TEXT_PX_KEY: f"{smallest_text_px(fig, display_px=float('inf')):.2f}"}
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "animation.html"
        writer = animation.HTMLWriter(fps=1000.0 / anim._interval, embed_frames=True, default_mode="loop")
        anim.save(str(path), writer=writer, savefig_kwargs={"metadata": meta})
        html = path.read_text()
    html = re.sub(r'<link rel="stylesheet"\s+href="https?://[^"]*font-awesome[^"]*">', "", html)
    for icon, glyph in _BUTTON_GLYPHS.items():
        html = html.replace(f'<i class="{icon}"></i>', glyph)
    return html


def animation_bundle(anim: animation.Animation, still: int = -1) -> dict[str, str]:
    """The animation for ``IPython.display.display(..., raw=True)``: its HTML, and one frame for print.

    The HTML (:func:`animation_html`) plays in the book's pages; the PNG of frame ``still``
    (default the last) is what a PDF of the book, which cannot play it, shows instead.
    """
    html = animation_html(anim)
    frames = re.findall(r'data:image/png;base64,([^"]+)"', html)
    if not -len(frames) <= still < len(frames):
        raise ValueError(f"still must be a frame index in [{-len(frames)}, {len(frames) - 1}]; got {still}")
    return {"text/html": html, "image/png": re.sub(r"[^A-Za-z0-9+/=]", "", frames[still])}


def animate_iterations(
    scenario: Scenario, trajectories: Sequence[np.ndarray], labels: Sequence[str] | None = None, interval: int = 500
) -> animation.FuncAnimation:
    """An animation of the trajectory as SCA iterates (one frame per iterate).

    :func:`animation_html` turns it into HTML that plays in a static page without
    network access. The frame has room for the longest of ``labels`` as its title.
    """
    labels = list(labels) if labels else [f"iterate {k}" for k in range(len(trajectories))]
    if len(labels) != len(trajectories):
        raise ValueError(f"labels needs one label per trajectory ({len(trajectories)}); got {len(labels)}")
    fig, ax = plt.subplots(figsize=style_figsize(1.0, 0.8))
    plot_nodes(scenario, ax, legend=False)
    ax.set_aspect("equal", adjustable="box")
    allq = np.vstack(trajectories)
    pad = 60
    ax.set_xlim(allq[:, 0].min() - pad, allq[:, 0].max() + pad)
    ax.set_ylim(
        min(allq[:, 1].min(), min(p[1] for p in [scenario.start, scenario.end])) - pad,
        max(allq[:, 1].max(), scenario.source[1]) + pad,
    )
    (ghost,) = ax.plot([], [], color="tab:gray", lw=0.8, alpha=0.5, label="previous iterate")
    (line,) = ax.plot([], [], color="tab:red", lw=1.8, label="current iterate")
    title = ax.set_title(max(labels, key=len))  # the layout makes room for the longest title
    ax.legend(loc="upper center", bbox_to_anchor=(0.5, -0.12), ncol=3)
    fig.tight_layout()

    def frame(k: int):
        q = _path(scenario, trajectories[k])
        line.set_data(q[:, 0], q[:, 1])
        if k:
            prev = _path(scenario, trajectories[k - 1])
            ghost.set_data(prev[:, 0], prev[:, 1])
        title.set_text(labels[k])
        return line, ghost, title

    anim = animation.FuncAnimation(fig, frame, frames=len(trajectories), interval=interval, blit=False)
    plt.close(fig)
    return anim


def plot_jammer_disks(scenario: Scenario, ax=None, radius: float | Sequence[float] | None = None, **style):
    """Each jammer's position-error disk (radius ``scenario.jammer_radii``, or ``radius``), shaded.

    Beyond the paper (the robust design): the jammer may be anywhere in its disk. Disks
    of radius 0 are not drawn. ``style`` overrides the patch style (e.g. ``color``).
    """
    from matplotlib.patches import Circle

    ax = _ax(ax)
    s = scenario
    radii = s.jammer_radii if radius is None else np.broadcast_to(np.asarray(radius, dtype=float), (s.M,))
    kw = dict(color="tab:purple", alpha=0.15, lw=1.0, zorder=1) | style
    drawn = radii[radii > 0]
    label = f"jammer within {drawn[0]:g} m" if drawn.size and np.all(drawn == drawn[0]) else "jammer within its disk"
    for m, (centre, r) in enumerate(zip(s.jammer_array, radii)):
        if r > 0:
            ax.add_patch(Circle(tuple(centre), r, label=label if m == np.argmax(radii > 0) else None, **kw))
    ax.autoscale_view()
    return ax


def ee_sentence(ee: Mapping[str, float], best: str = "max-ee", other: str = "max-throughput") -> str:
    """One sentence on what the EEs (physical kbit/J per algorithm) mean: ``best``'s, and how many times ``other``'s.

    "Max EE delivers 3.49 kbit per joule, 3.7 times Max Throughput"; with only one of the
    two, that one's EE; empty without either.
    """
    if best not in ee:
        best, other = other, best
    if best not in ee:
        return ""
    text = f"{LABELS[best]} delivers {ee[best]:.2f} kbit per joule"
    if other in ee and ee[other] > 0:
        text += f", {ee[best] / ee[other]:.1f} times {LABELS[other]}"
    return text


def plot_sweep(
    rows: Sequence[Mapping],
    x: str,
    y: str = "energy_efficiency",
    ax=None,
    by: str = "algorithm",
    title: str | None = None,
):
    """A metric of a sweep against the swept field: one line per ``by`` value (default: per algorithm).

    Parameters
    ----------
    rows : sequence of dict
        Rows of :func:`ueejam.sweep` (or any with the columns ``x``, ``y`` and ``by``).
    x : str
        The swept column (a params key of the sweep, or ``T``, ``M``, ``dt``).
    y : str
        A metric column (default the physical EE), labelled by :data:`ueejam.model.SUMMARY_LABELS`.
    by : str
        The column whose values are the lines; algorithms take their :data:`STYLE`, others
        :data:`LINE_STYLES`. Each line has markers and a dash pattern of its own.
    title : str, optional

    Failed runs (NaN in ``y``) are left out. Raises ValueError naming a missing column.
    """
    rows = list(rows)
    for column in (x, y, by):
        if rows and column not in rows[0]:
            raise ValueError(f"column {column!r} is not in the rows; they have {', '.join(rows[0])}")
    ax = _ax(ax)
    series: dict = {}
    for r in rows:
        if not np.isnan(float(r[y])):
            series.setdefault(r[by], []).append((float(r[x]), float(r[y])))
    others = 0
    for key, points in series.items():
        style = line_style(key, others)
        others += key not in STYLE
        xs, ys = np.array(sorted(points)).T
        ax.plot(xs, ys, marker="o", ms=4, **style)
    ax.set_xlabel(x)
    ax.set_ylabel(model.SUMMARY_LABELS.get(y, y))
    ax.legend(loc="best")
    if title:
        ax.set_title(title)
    return ax

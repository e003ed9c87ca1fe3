"""The static book's explorer: the three designs solved over a grid of jammer positions,
shown behind a slider that plays in the browser without a server.

:func:`solve_jammer_grid` solves every algorithm with the jammer at each grid position
(through the result cache, in parallel); :func:`jammer_slider` draws one frame per
position (the trajectories on the map, and each design's EE against the position with
the current one marked) as a matplotlib animation, which
:func:`ueejam.plotting.animation_html` turns into a page with a slider.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import matplotlib.pyplot as plt
import numpy as np
from matplotlib import animation

from .. import plotting
from ..algorithms import ALGORITHMS, Solution
from ..cache import ResultCache
from ..scenario import Scenario
from ..subproblem import SolverError
from ..sweeps import Task, run_tasks


@dataclass(frozen=True)
class GridPoint:
    """The designs of one grid position: the scenario and each algorithm's Solution."""

    jammer: tuple[float, float]
    scenario: Scenario
    solutions: dict[str, Solution]

    def ee(self, algorithm: str) -> float:
        """Physical EE (kbit/J) of ``algorithm``'s design here."""
        return self.solutions[algorithm].metrics.energy_efficiency


def solve_jammer_grid(
    base: Scenario,
    positions: Sequence[tuple[float, float]],
    algorithms: Sequence[str] = ALGORITHMS,
    *,
    cache: ResultCache | None = None,
    jobs: int | None = None,
) -> list[GridPoint]:
    """Every algorithm on ``base`` with its single jammer at each of ``positions``.

    Parameters
    ----------
    base : Scenario
        The flight (T, dt, nodes, powers); its jammers are replaced by one at each position.
    positions : sequence of (x, y)
        Jammer positions (m), one grid point each (at least two).
    algorithms : sequence of str
    cache : ResultCache, optional
        Where solutions are kept: the caching policy of :mod:`ueejam.cache` (default
        ``$UEEJAM_CACHE_DIR`` when it is set).
    jobs : int, optional
        Processes (default: the machine's cores).

    Raises
    ------
    ValueError
        Fewer than two positions, or an unknown algorithm.
    SolverError
        A run failed; the message names the position and the solver's status.
    """
    positions = [(float(x), float(y)) for x, y in positions]
    if len(positions) < 2:
        raise ValueError(f"positions needs at least two jammer positions for a slider; got {len(positions)}")
    scenarios = [base.replace(jammers=(p,)) for p in positions]
    tasks = [Task(s, alg, {"jammer": p}) for p, s in zip(positions, scenarios) for alg in algorithms]
    results = run_tasks(tasks, cache=cache, jobs=jobs, progress=False, desc="jammer grid")
    for task, (sol, status, message) in zip(tasks, results):
        if sol is None:
            raise SolverError(f"{task.algorithm} with the jammer at {task.params['jammer']} failed: {message}", status)
    it = iter(results)
    return [GridPoint(p, s, {alg: next(it)[0] for alg in algorithms}) for p, s in zip(positions, scenarios)]


def summary(point: GridPoint) -> str:
    """:func:`ueejam.plotting.ee_sentence` for one grid point."""
    return plotting.ee_sentence({alg: point.ee(alg) for alg in point.solutions})


def jammer_slider(points: Sequence[GridPoint], axis: int = 1, interval: int = 900) -> animation.FuncAnimation:
    """One frame per grid point: the designs' trajectories, and each design's EE along the grid.

    Parameters
    ----------
    points : sequence of GridPoint
        From :func:`solve_jammer_grid`, in slider order.
    axis : int
        The coordinate of the jammer that the grid varies (0: x, 1: y), the EE panel's x-axis.
    interval : int
        Milliseconds per frame when played.
    """
    if axis not in (0, 1):
        raise ValueError(f"axis is the jammer coordinate the grid varies, 0 (x) or 1 (y); got {axis}")
    algorithms = list(points[0].solutions)
    along = np.array([p.jammer[axis] for p in points])
    fig, (ax_map, ax_ee) = plt.subplots(
        1, 2, figsize=plotting.style_figsize(0.56), gridspec_kw=dict(width_ratios=(1.1, 1))
    )
    nodes = [np.array([p.jammer, p.scenario.source, p.scenario.start, p.scenario.end]) for p in points]
    every = np.vstack([sol.q for p in points for sol in p.solutions.values()] + nodes)
    pad = 80
    limits = ((every[:, 0].min() - pad, every[:, 0].max() + pad), (every[:, 1].min() - pad, every[:, 1].max() + pad))
    for alg in algorithms:
        ax_ee.plot(along, [p.ee(alg) for p in points], marker="o", ms=4, **plotting.STYLE[alg])
    ax_ee.set_xlabel(f"jammer {'xy'[axis]} (m)")
    ax_ee.set_ylabel("EE (kbit/J)")
    ax_ee.grid(alpha=0.3)
    cursor = ax_ee.axvline(along[0], color="tab:purple", lw=1.2, ls=":")
    title = fig.suptitle(max((summary(p) for p in points), key=len))  # room for the longest title

    def frame(k: int):
        p = points[k]
        ax_map.clear()
        plotting.plot_trajectories(p.scenario, p.solutions, ax=ax_map, legend=False)
        ax_map.set_aspect("equal", adjustable="box")  # the same map in every frame
        ax_map.set_xlim(*limits[0])
        ax_map.set_ylim(*limits[1])
        ax_map.set_title(f"jammer at ({p.jammer[0]:g}, {p.jammer[1]:g}) m")
        cursor.set_xdata([along[k], along[k]])
        title.set_text(summary(p))
        return ()

    frame(0)
    plotting.shared_legend(fig, ax_map, ncol=4, inside=True)
    anim = animation.FuncAnimation(fig, frame, frames=len(points), interval=interval, blit=False)
    plt.close(fig)
    return anim

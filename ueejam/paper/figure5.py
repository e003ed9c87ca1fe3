"""Figure 5 of the paper: EE against the number of jammers M and the flight time T.

The paper draws jammers uniformly in the square x in [-500, 500] m, y in [0, 1000] m
and shows the average EE of the three algorithms, (a) against M at T = 200 s and (b)
against T with one jammer. It gives neither the number of draws nor the grids; ours
are the fields of :class:`Figure5Setup`. Placement d with M jammers is drawn from
``numpy.random.default_rng((seed, M, d))``, so the one-jammer placements of panel (b)
are those of panel (a) at M = 1 whatever the grids, and a larger grid only adds runs.

Every run is :func:`ueejam.solve` with its defaults (both named starts, the better kept,
and for Max EE the benchmark guarantee) through :func:`ueejam.sweep` and the cache.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np

from ..algorithms import ALGORITHMS
from ..cache import ResultCache
from ..scenario import Scenario
from ..sweeps import random_jammers, sweep

#: The order of the algorithms in the figure and its tables.
FIGURE5_ALGORITHMS = ("max-ee", "max-ee-no-jamming", "max-throughput")
#: The benchmarks whose solutions the guarantee of "max-ee" may start from.
BENCHMARKS = tuple(a for a in ALGORITHMS if a != "max-ee")


@dataclass(frozen=True)
class Figure5Setup:
    """The grids and draws of the experiment (our choices; the paper states none).

    Attributes
    ----------
    draws : int
        Random jammer placements per grid point.
    seed : int
        Seed of the placements (see the module docstring).
    M_grid : tuple of int
        Numbers of jammers of panel (a).
    T_grid : tuple of float
        Flight times of panel (b), in s.
    T_a : float
        Flight time of panel (a), in s.
    dt : float
        Slot length, in s.
    """

    draws: int = 10
    seed: int = 2021
    M_grid: tuple[int, ...] = (1, 2, 3, 4, 5)
    T_grid: tuple[float, ...] = (100.0, 150.0, 200.0, 250.0, 300.0)
    T_a: float = 200.0
    dt: float = 0.5

    def __post_init__(self) -> None:
        def whole(name: str, value, least: int) -> None:
            if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < least:
                raise ValueError(f"{name} must be an integer >= {least}, got {value!r}")

        whole("draws", self.draws, 1)
        whole("seed", self.seed, 0)
        object.__setattr__(self, "M_grid", tuple(self.M_grid))
        object.__setattr__(self, "T_grid", tuple(float(T) for T in self.T_grid))
        if len(self.M_grid) < 2 or len(self.T_grid) < 2:
            raise ValueError(f"M_grid and T_grid need at least two values each, got {self.M_grid} and {self.T_grid}")
        for M in self.M_grid:
            whole("every value of M_grid", M, 1)
        for name, values in (("M_grid", self.M_grid), ("T_grid", self.T_grid)):
            if list(values) != sorted(set(values)):
                raise ValueError(f"{name} must be increasing without repeats, got {values}")
        # the scenarios validate T, T_a and dt (a whole number of slots, > 0)
        for T in (*self.T_grid, self.T_a):
            Scenario(T=T, dt=self.dt)


def placements(setup: Figure5Setup, M: int) -> list[tuple[tuple[float, float], ...]]:
    """The ``setup.draws`` placements of M jammers, draw d from ``default_rng((seed, M, d))``."""
    return [random_jammers(M, np.random.default_rng((setup.seed, M, d))) for d in range(setup.draws)]


def scenarios(setup: Figure5Setup) -> list[tuple[dict, Scenario]]:
    """Every (params, Scenario) of both panels; params hold ``panel``, ``M``, ``T`` and ``draw``."""
    out = []
    for M in setup.M_grid:
        for d, jam in enumerate(placements(setup, M)):
            out.append(
                ({"panel": "a", "M": M, "T": setup.T_a, "draw": d}, Scenario(T=setup.T_a, dt=setup.dt, jammers=jam))
            )
    for T in setup.T_grid:
        for d, jam in enumerate(placements(setup, 1)):
            out.append(({"panel": "b", "M": 1, "T": T, "draw": d}, Scenario(T=T, dt=setup.dt, jammers=jam)))
    return out


def run_figure5(
    setup: Figure5Setup, *, cache: ResultCache | None = None, jobs: int | None = None, progress: bool = False
) -> list[dict]:
    """Solve every run of the figure; one row per run (see :func:`ueejam.sweep`, also for ``cache``).

    Each Max-EE row also gets ``start`` (the start that produced its trajectory) and
    ``guarantee_changed``: True when that start is a benchmark's solution, i.e. the
    guarantee of :func:`ueejam.solve` replaced what SCA from the named starts found.
    """
    items = scenarios(setup)
    rows = sweep(items, FIGURE5_ALGORITHMS, cache=cache, jobs=jobs, progress=progress)
    by_params = {tuple(p.values()): s for p, s in items}
    for r in rows:
        if r["algorithm"] == "max-ee" and r["status"] == "optimal":
            sol = cache.solve(by_params[(r["panel"], r["M"], r["T"], r["draw"])], "max-ee")  # read from the cache
            r["start"] = sol.start
            r["guarantee_changed"] = any(b in sol.start for b in BENCHMARKS)
    return rows


def _values(setup: Figure5Setup, panel: str) -> tuple[str, tuple]:
    return ("M", setup.M_grid) if panel == "a" else ("T", setup.T_grid)


def per_point(
    rows: Sequence[dict], setup: Figure5Setup, panel: str, algorithm: str, key: str = "table1_energy_efficiency"
) -> list[list[float]]:
    """The values of ``key`` of every successful run, per grid value of ``panel``, in draw order."""
    by, values = _values(setup, panel)
    return [
        [
            r[key]
            for r in sorted(rows, key=lambda r: r["draw"])
            if r["panel"] == panel and r[by] == v and r["algorithm"] == algorithm and r["status"] == "optimal"
        ]
        for v in values
    ]


def statistics(rows: Sequence[dict], setup: Figure5Setup, key: str = "table1_energy_efficiency") -> dict:
    """``{(panel, algorithm): (grid values, mean, standard deviation)}`` of ``key`` over the draws."""
    out = {}
    for panel in ("a", "b"):
        _, values = _values(setup, panel)
        for alg in FIGURE5_ALGORITHMS:
            per = per_point(rows, setup, panel, alg, key)
            out[(panel, alg)] = (
                np.array(values, dtype=float),
                np.array([np.mean(p) for p in per]),
                np.array([np.std(p) for p in per]),
            )
    return out


def claims(rows: Sequence[dict], setup: Figure5Setup) -> dict[str, object]:
    """The numbers behind Section IV's claims about Figure 5, by name (for the book's glue).

    EE in Table I's convention (kbit/J without dt); energies in J. Short names: "ee" is
    Max EE, "nj" Max EE without jamming, "thr" Max Throughput.
    """
    short = dict(zip(FIGURE5_ALGORITHMS, ("ee", "nj", "thr")))
    ee = statistics(rows, setup)
    energy = statistics(rows, setup, "energy_j")
    out: dict[str, object] = {
        "runs": len(rows),
        "failed": sum(r["status"] != "optimal" for r in rows),
        "draws": setup.draws,
        "M_first": setup.M_grid[0],
        "M_last": setup.M_grid[-1],
        "T_first": setup.T_grid[0],
        "T_last": setup.T_grid[-1],
    }
    best = [a for a in FIGURE5_ALGORITHMS[1:]]
    out["best_mean"] = all(np.all(ee[(p, a)][1] < ee[(p, "max-ee")][1]) for p in "ab" for a in best)
    out["best_runs"] = all(
        x <= y * (1 + 1e-9)
        for p in "ab"
        for a in best
        for xs, ys in zip(per_point(rows, setup, p, a), per_point(rows, setup, p, "max-ee"))
        for x, y in zip(xs, ys)
    )
    max_ee = [r for r in rows if r["algorithm"] == "max-ee" and r["status"] == "optimal"]
    out["ee_runs"] = len(max_ee)
    out["guarantee_changed"] = sum(bool(r.get("guarantee_changed")) for r in max_ee)
    for alg, s in short.items():
        mean_a, mean_b = ee[("a", alg)][1], ee[("b", alg)][1]
        out[f"drop_{s}"] = float(mean_a[0] - mean_a[-1])
        out[f"reldrop_{s}"] = float(100 * (mean_a[0] - mean_a[-1]) / mean_a[0])
        out[f"b_first_{s}"], out[f"b_last_{s}"] = float(mean_b[0]), float(mean_b[-1])
        e = energy[("a", alg)][1]  # the premise of panel (a): the energy stays stable as M grows
        out[f"energy_spread_{s}"] = float(100 * np.ptp(e) / np.mean(e))
        out[f"energy_mean_{s}"] = float(np.mean(e))
    for alg in best:
        gap = ee[("b", "max-ee")][1] - ee[("b", alg)][1]
        steps = np.abs(np.diff(gap))
        out[f"gapstep_first_{short[alg]}"], out[f"gapstep_last_{short[alg]}"] = float(steps[0]), float(steps[-1])
    out["ee_increasing_T"] = bool(np.all(np.diff(ee[("b", "max-ee")][1]) > 0))
    return out

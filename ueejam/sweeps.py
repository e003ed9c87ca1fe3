"""Many runs at once: scenarios x algorithms on a concurrent.futures executor.

:func:`ueejam.sweep` runs every algorithm on every scenario, in parallel, through the result
cache (so an interrupted sweep resumes where it stopped), with a progress bar, and
returns a tidy table: one row per run with its parameters, metrics and status (with
``return_solutions=True``, a :class:`SweepResult` holding the solutions too).
:func:`ueejam.write_sweep` writes a sweep as records: one CSV, its sidecar JSON (the grid, the
versions, the units of every column) and one solution file per run.

The executor is any :class:`concurrent.futures.Executor`: by default a local process
pool over the machine's cores; with a dask cluster, pass ``client.get_executor()``.
"Max EE" runs are submitted once their scenario's benchmark runs are done, so that
the guarantee of :func:`ueejam.solve` reads them from the cache instead of solving
them again.
"""

from __future__ import annotations

import csv
import json
import os
import tempfile
from collections.abc import Iterable, Mapping, Sequence
from concurrent.futures import FIRST_COMPLETED, Executor, Future, ProcessPoolExecutor, wait
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
from tqdm.auto import tqdm

from .algorithms import ALGORITHMS, Solution, design_scenario, with_scenario
from .cache import ResultCache, resolve_cache
from .model import SUMMARY_KEYS
from .options import SolveOptions, solve_options
from .provenance import column_units, provenance
from .scenario import JAMMER_SQUARE, Scenario
from .solution_file import write_solution
from .subproblem import SolverError


def random_jammers(M: int, rng: np.random.Generator | int | None = None) -> tuple[tuple[float, float], ...]:
    """M jammer positions drawn uniformly in Fig. 5's square, x in [-500, 500], y in [0, 1000] m.

    Parameters
    ----------
    M : int
        Number of jammers (>= 0).
    rng : numpy Generator or seed
    """
    if isinstance(M, bool) or not isinstance(M, (int, np.integer)) or M < 0:
        raise ValueError(f"M must be an integer >= 0, got {M!r}")
    rng = np.random.default_rng(rng)
    (x0, x1), (y0, y1) = JAMMER_SQUARE
    xy = np.column_stack([rng.uniform(x0, x1, M), rng.uniform(y0, y1, M)])
    return tuple((float(x), float(y)) for x, y in xy)


@dataclass(frozen=True)
class Task:
    """One run of a sweep: a scenario, an algorithm, and labels for the table."""

    scenario: Scenario
    algorithm: str
    params: Mapping = field(default_factory=dict)


def _run(cache_dir: str, task: Task, options: SolveOptions) -> tuple[Solution | None, str, str]:
    """Worker: solve one task through the cache; return (solution, status, message)."""
    try:
        return ResultCache(cache_dir).solve(task.scenario, task.algorithm, options=options), "optimal", ""
    except SolverError as exc:
        return None, f"solver: {exc.status}", str(exc)
    except ValueError as exc:
        return None, "invalid", str(exc)


def computation(task: Task, options: SolveOptions | None = None) -> tuple[Scenario, str]:
    """What a task computes with ``options`` (default ``SolveOptions()``): its design scenario and algorithm.

    Max EE without jamming depends only on the scenario without jammers, and a design
    with ``robust=False`` does not depend on the jammers' radii.
    """
    return design_scenario(task.scenario, task.algorithm, options), task.algorithm


def run_tasks(
    tasks: Sequence[Task],
    *,
    executor: Executor | None = None,
    jobs: int | None = None,
    cache: ResultCache | str | Path | bool | None = None,
    progress: bool = True,
    desc: str = "runs",
    options: SolveOptions | None = None,
    **option_values,
) -> list[tuple[Solution | None, str, str]]:
    """Run tasks on an executor through the cache; results in the order of ``tasks``.

    Each distinct computation runs once (tasks that share it read it from the cache).
    Benchmark runs go first; a "max-ee" task is submitted when the benchmark tasks of its
    scenario are done. Failures are returned as (None, status, message). ``options`` and
    ``option_values`` are those of :func:`ueejam.solve`, for every task; ``cache`` follows
    the caching policy (:func:`ueejam.cache.resolve_cache`).
    """
    tasks = list(tasks)
    for t in tasks:
        if t.algorithm not in ALGORITHMS:
            raise ValueError(f"unknown algorithm {t.algorithm!r}; choose one of {', '.join(ALGORITHMS)}")
    options = solve_options(options, **option_values)  # a bad option fails here, not in every worker
    cache = resolve_cache(cache)  # the caching policy of ueejam.cache
    tmp = tempfile.TemporaryDirectory(prefix="ueejam-cache-") if cache is None else None
    cache = cache if tmp is None else ResultCache(tmp.name)  # runs share computations even without a cache
    own = executor is None
    if own:
        executor = ProcessPoolExecutor(max_workers=jobs or os.cpu_count() or 1)
    results: list = [None] * len(tasks)
    followers: dict[tuple, list[int]] = {}  # computation -> the tasks that need it
    pending: dict[Future, tuple] = {}
    gated = options.guarantee
    waiting = [i for i, t in enumerate(tasks) if gated and t.algorithm == "max-ee"]
    bar = tqdm(total=len(tasks), desc=desc, disable=not progress)

    done: dict[tuple, tuple] = {}  # computation -> its result

    def resolve(j: int, result: tuple) -> None:
        sol, status, message = result
        if sol is not None:  # the same design serves other jammers (Max EE without jamming)
            sol = with_scenario(sol, tasks[j].scenario)
        results[j] = (sol, status, message)
        bar.update(1)

    def submit(i: int) -> None:
        comp = computation(tasks[i], options)
        if comp in done:
            resolve(i, done[comp])
        elif comp in followers:
            followers[comp].append(i)
        else:
            followers[comp] = [i]
            pending[executor.submit(_run, str(cache.directory), tasks[i], options)] = comp

    bench_of: dict[Scenario, list[int]] = {}  # scenario -> its benchmark tasks
    for i, t in enumerate(tasks):
        if t.algorithm != "max-ee":
            bench_of.setdefault(t.scenario, []).append(i)

    def benchmarks_done(j: int) -> bool:
        return all(results[i] is not None for i in bench_of.get(tasks[j].scenario, ()))

    try:
        for i in range(len(tasks)):
            if i not in waiting:
                submit(i)
        while pending or waiting:
            if pending:
                finished, _ = wait(list(pending), return_when=FIRST_COMPLETED)
                for fut in finished:
                    comp = pending.pop(fut)
                    done[comp] = fut.result()
                    for j in followers.pop(comp):
                        resolve(j, done[comp])
            for j in [j for j in waiting if not pending or benchmarks_done(j)]:
                waiting.remove(j)
                submit(j)
    finally:
        bar.close()
        if own:
            executor.shutdown()
        if tmp is not None:
            tmp.cleanup()
    return results


def sweep(
    scenarios: Iterable[Scenario] | Iterable[tuple[Mapping, Scenario]],
    algorithms: str | Sequence[str] = ALGORITHMS,
    *,
    executor: Executor | None = None,
    jobs: int | None = None,
    cache: ResultCache | str | Path | bool | None = None,
    progress: bool = True,
    options: SolveOptions | None = None,
    return_solutions: bool = False,
    **option_values,
) -> list[dict] | SweepResult:
    """Run every algorithm on every scenario, in parallel, through the result cache.

    Parameters
    ----------
    scenarios : iterable of Scenario, or of (params, Scenario)
        ``params`` (a mapping, e.g. ``{"M": 2, "draw": 7}``) become columns of the table.
    algorithms : str or sequence of str
        One name of :data:`~ueejam.algorithms.ALGORITHMS` (``"max-ee"``) or several (default: all three).
    executor : concurrent.futures.Executor, optional
        Default: a process pool with ``jobs`` workers (default: the machine's cores).
        For a dask.distributed cluster, pass ``client.get_executor()``.
    cache : ResultCache, path, bool, optional
        Where results are kept; a rerun (or an interrupted sweep) loads what is there.
        The caching policy of :mod:`ueejam.cache`: default ``$UEEJAM_CACHE_DIR`` when it
        is set, else a temporary cache for this call only; ``False``: the temporary one.
    progress : bool
        Show a tqdm progress bar.
    options : SolveOptions, optional
        The options of :func:`ueejam.solve` for every run.
    return_solutions : bool
        Return a :class:`SweepResult` (the rows and the solutions) instead of the rows alone.
    **option_values
        Fields of :class:`ueejam.SolveOptions` changing ``options``, as for :func:`ueejam.solve`.

    Returns
    -------
    list of dict, or SweepResult
        One row per run, with the columns (in this order): the params; ``algorithm``;
        ``T`` (s), ``M``, ``dt`` (s); ``status`` ("optimal", or why the run failed) and
        ``message`` (the failure's text, else ""); the scalar metrics under the names of
        :class:`ueejam.Metrics` (:data:`~ueejam.model.SUMMARY_KEYS`: ``average_speed`` m/s,
        ``throughput_kbit`` and ``energy_efficiency`` physical, ``energy_j``,
        ``table1_throughput_kbit`` and ``table1_energy_efficiency`` in Table I's convention,
        ``delta_k_j``, ``max_residual``; NaN for a failed run); ``solves``, ``converged``
        and ``from_cache`` (loaded from the cache, not solved, in this call); ``note``
        (:func:`ueejam.sweeps.run_note`: :data:`ueejam.sweeps.ZERO_SOLVES` when the design is a
        start returned unchanged, else ""). With ``return_solutions=True``, a :class:`SweepResult` of these rows and
        the solutions, in the same order (None for a failed run). The units of the columns
        are :func:`ueejam.provenance.column_units`.
    """
    if isinstance(algorithms, str):
        algorithms = (algorithms,)
    items = [({}, x) if isinstance(x, Scenario) else (dict(x[0]), x[1]) for x in scenarios]
    for _, s in items:
        if not isinstance(s, Scenario):
            raise ValueError(f"scenarios must be Scenario objects or (params, Scenario) pairs, got {s!r}")
    tasks = [Task(s, alg, p) for p, s in items for alg in algorithms]
    results = run_tasks(
        tasks,
        executor=executor,
        jobs=jobs,
        cache=cache,
        progress=progress,
        desc="sweep",
        options=options,
        **option_values,
    )
    rows = [_row(t, r) for t, r in zip(tasks, results)]
    return SweepResult(rows, [sol for sol, _, _ in results]) if return_solutions else rows


@dataclass(frozen=True)
class SweepResult:
    """A sweep with its solutions: :func:`ueejam.sweep` with ``return_solutions=True``.

    Attributes
    ----------
    rows : list of dict
        The table, as :func:`ueejam.sweep` returns it.
    solutions : list of Solution or None
        The solution of each row, in the order of ``rows``; None where the run failed.
    """

    rows: list[dict]
    solutions: list[Solution | None]

    def __post_init__(self) -> None:
        if len(self.rows) != len(self.solutions):
            raise ValueError(f"rows and solutions differ in length: {len(self.rows)} and {len(self.solutions)}")


#: The ``note`` of a run whose design is one of its starts returned unchanged (a benchmark, by the
#: guarantee of :func:`ueejam.solve`): it converged without a convex solve of its own, so its time and
#: solve counts are those of the other starts and benchmarks.
ZERO_SOLVES = "converged, 0 convex solves"


def run_note(sol: Solution | None) -> str:
    """:data:`ZERO_SOLVES` with the start when ``sol`` is a start returned unchanged (no convex solve), else ""."""
    if sol is None or sol.solves > 0:
        return ""
    return f"{ZERO_SOLVES}: its start ({sol.start}) returned unchanged"


def _row(task: Task, result: tuple[Solution | None, str, str]) -> dict:
    sol, status, message = result
    s = task.scenario
    row = {
        **task.params,
        "algorithm": task.algorithm,
        "T": s.T,
        "M": s.M,
        "dt": s.dt,
        "status": status,
        "message": message,
    }
    if sol is None:
        row.update({k: float("nan") for k in SUMMARY_KEYS}, solves=0, converged=False, from_cache=False)
    else:
        row.update(sol.metrics.summary(), solves=sol.solves, converged=sol.converged, from_cache=sol.from_cache)
    row["note"] = run_note(sol)
    return row


def write_csv(rows: Sequence[dict], path: str | Path) -> None:
    """Write table rows (sweep or Table I) as CSV, columns in first-seen order."""
    columns: list[str] = []
    for r in rows:
        columns += [k for k in r if k not in columns]
    with open(path, "w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=columns)
        w.writeheader()
        w.writerows(rows)


#: The ``format`` entry of a sweep's sidecar JSON, and its version.
SWEEP_FORMAT = ("ueejam-sweep", 1)


def write_sweep(
    out: str | Path,
    result: SweepResult,
    *,
    grid: Mapping[str, Sequence[Any]] | None = None,
    base: Scenario | None = None,
) -> list[Path]:
    """Write a sweep as ``out/sweep.csv``, ``out/sweep.json`` and ``out/trajectories/<row>-<algorithm>.npz/.json``.

    Each row of the CSV gets a ``solution`` column naming its solution file's JSON (relative to
    ``out``; "" for a failed run), written by :func:`ueejam.write_solution`. ``sweep.json`` holds
    the format, the CSV's name, the ``grid`` (each swept setting and its values), the ``base``
    scenario, the columns, and :func:`ueejam.provenance.provenance`: the versions of ueejam
    and the solver libraries and the unit of every column.

    Returns
    -------
    list of Path
        The CSV, the JSON, then the solution files (``.npz`` and ``.json`` of each run).
    """
    out = Path(out)
    out.mkdir(parents=True, exist_ok=True)
    rows, written = [], []
    for i, (row, sol) in enumerate(zip(result.rows, result.solutions)):
        name = ""
        if sol is not None:
            npz, meta = write_solution(sol, out / "trajectories" / f"{i:03d}-{row['algorithm']}")
            written += [npz, meta]
            name = meta.relative_to(out).as_posix()
        rows.append({**row, "solution": name})
    csv_path, json_path = out / "sweep.csv", out / "sweep.json"
    write_csv(rows, csv_path)
    columns = list(dict.fromkeys(k for r in rows for k in r))
    sidecar = {
        "format": SWEEP_FORMAT[0],
        "version": SWEEP_FORMAT[1],
        "csv": csv_path.name,
        "grid": {k: list(v) for k, v in (grid or {}).items()},
        "base": None if base is None else base.to_dict(),
        "columns": columns,
        **provenance(column_units(columns)),
    }
    json_path.write_text(json.dumps(sidecar, indent=1, default=str) + "\n")
    return [csv_path, json_path, *written]

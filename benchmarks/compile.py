"""``python -m benchmarks compile``: where a cold solve's time goes, this tree against a base tree, in one run.

Three comparisons, each run in fresh processes, one tree after the other, and the host
gauge (:mod:`benchmarks.host`) beside each:

1. Table I's cases 1 and 4, Max EE, cold (no result cache; a fresh process whose only
   earlier solve is a 10-slot warm-up of the imports): the wall of ``ueejam.solve``, the
   seconds inside Clarabel's ``solve()`` (its own clock, ``solver_stats.solve_time``), in
   Clarabel's setup (the rest of cvxpy's ``solve_via_data``: the new solver object and its
   factorisation's analysis), in cvxpy's compilation (``get_problem_data`` of a problem
   whose compiled form it does not hold yet) and in its parameter path (``get_problem_data``
   of one it does: the parameters into the solver's matrices), and the rest (the starts'
   construction, the model's evaluation, the algorithms' bookkeeping).
2. Table I from the command line, cold: ``python -m ueejam table1 --no-cache`` (the median
   of as many runs of each tree, in turn).

Both are run for this tree twice (:data:`VARIANTS`): "new", with an empty store of compiled
problems (:mod:`ueejam.compiled_store`: a machine's first process), and "stored", with the
store an earlier, untimed run of the same work filled (every later process: the next
student's kernel, notebook, test worker or run).
3. The classroom explorer's re-solve after small changes: ``python -m benchmarks explorer``.

And, in this process, the memory one compiled subproblem holds (Table I's case 4, N = 400,
M = 3): the bound of :data:`ueejam.subproblem.COMPILED_CACHE_SIZE`.

``--record`` keeps the figures in :data:`RECORD` (the book's performance page reads them).
The base tree is a worktree of the commit to compare against, e.g. ``git worktree add
../wt-base 93138c5``; its own ``ueejam`` and ``benchmarks`` are the ones run.
"""

from __future__ import annotations

import gc
import json
import os
import platform
import re
import statistics
import subprocess
import sys
import tempfile
import time
from contextlib import contextmanager
from pathlib import Path

from ueejam.compiled_store import STORE_ENV

from .host import host_loop_s, with_provenance

ROOT = Path(__file__).resolve().parents[1]
#: Where ``--record`` keeps the run (the book's performance page reads it, as
#: ``ueejam.paper.booktools.COMPILE_RECORD``).
RECORD = ROOT / "benchmarks" / "results" / "compile-bench.json"
#: Table I's cases of the breakdown (the issue's: the smallest and the largest).
CASES = (1, 4)
#: The parts of a solve's wall time, in the order printed.
PARTS = ("clarabel", "setup", "compile", "parameters", "rest")
PART_LABELS = {
    "clarabel": "Clarabel solve()",
    "setup": "Clarabel setup",
    "compile": "cvxpy compile",
    "parameters": "cvxpy parameters",
    "rest": "rest",
}

# The worker runs in a fresh interpreter with the tree's ueejam first on the path; it uses only what
# both trees have (ueejam.solve, ueejam.paper_case) and wraps cvxpy's own methods to time them.
WORKER = r"""
import json, sys, time
import cvxpy as cp
from cvxpy.reductions.solvers.conic_solvers.clarabel_conif import CLARABEL
import ueejam

case = int(sys.argv[1])
ueejam.solve(ueejam.paper_case(1, T=20.0, dt=2.0), "max-ee", cache=False)  # imports, first compile
clock = dict(compile=0.0, parameters=0.0, via_data=0.0, compiles=0)
get_data, via_data = cp.Problem.get_problem_data, CLARABEL.solve_via_data

def timed_get_data(self, *args, **kwargs):
    fresh = self._cache.param_prog is None
    t0 = time.perf_counter()
    try:
        return get_data(self, *args, **kwargs)
    finally:
        clock["compile" if fresh else "parameters"] += time.perf_counter() - t0
        clock["compiles"] += fresh

def timed_via_data(self, *args, **kwargs):
    t0 = time.perf_counter()
    try:
        return via_data(self, *args, **kwargs)
    finally:
        clock["via_data"] += time.perf_counter() - t0

cp.Problem.get_problem_data, CLARABEL.solve_via_data = timed_get_data, timed_via_data
t0 = time.perf_counter()
sol = ueejam.solve(ueejam.paper_case(case), "max-ee", cache=False)
wall = time.perf_counter() - t0
print(json.dumps(dict(
    wall=wall, clarabel=sol.total_solver_time, setup=clock["via_data"] - sol.total_solver_time,
    compile=clock["compile"], parameters=clock["parameters"], compiles=clock["compiles"],
    solves=sol.total_solves, ee=sol.metrics.table1_energy_efficiency, module=ueejam.__file__,
)))
"""


# Table I's floor at --jobs 1: the seconds a process needs before its first solve (the interpreter and the
# imports) and inside Clarabel's solve() for Table I's solves, by this tree's code in a fresh process.
FLOOR_WORKER = r"""
import json, time
t0 = time.perf_counter()
import ueejam
from ueejam.paper.table1 import run_table1
imports = time.perf_counter() - t0
t0 = time.perf_counter()
solutions = run_table1(jobs=1, cache=False, progress=False)
print(json.dumps(dict(
    imports=imports, solve=time.perf_counter() - t0, solves=sum(s.total_solves for s in solutions.values()),
    clarabel=sum(s.total_solver_time for s in solutions.values()),
)))
"""


def table1_floor(tree: Path, store: Path | None) -> dict:
    """Table I at ``--jobs 1`` in one fresh process: its imports, its solves' wall and Clarabel's time in them."""
    t0 = time.perf_counter()
    out, _ = _run(tree, ["-c", "pass"])
    startup = time.perf_counter() - t0
    out, _ = _run(tree, ["-c", FLOOR_WORKER], store)
    row = json.loads(out.strip().splitlines()[-1])
    row["startup"] = startup
    return row


def _env(tree: Path, store: Path | None) -> dict:
    """The environment of a run of ``tree``: its code first on the path, no result cache, the compiled problems'
    store ``store`` (:mod:`ueejam.compiled_store`; None: none, which a base tree without a store ignores)."""
    return {**os.environ, "PYTHONPATH": str(tree), "UEEJAM_CACHE_DIR": "", STORE_ENV: str(store or "off")}


def _run(tree: Path, args: list[str], store: Path | None = None, timeout: float = 1800) -> tuple[str, float]:
    """Run ``python args`` in ``tree``; (stdout, wall seconds). RuntimeError with its stderr if it fails."""
    t0 = time.perf_counter()
    done = subprocess.run(
        [sys.executable, *args], cwd=tree, env=_env(tree, store), capture_output=True, text=True, timeout=timeout
    )
    wall = time.perf_counter() - t0
    if done.returncode != 0:
        raise RuntimeError(f"{' '.join(args[:3])} in {tree} failed:\n{done.stderr[-2000:]}")
    return done.stdout, wall


@contextmanager
def _store(kind: str | None, filled: Path):
    """The compiled problems' store of a run: a new empty one ("empty"), ``filled`` ("filled"), or none (None)."""
    if kind == "empty":
        with tempfile.TemporaryDirectory(prefix="ueejam-compiled-") as empty:
            yield Path(empty)
    else:
        yield filled if kind == "filled" else None


def breakdown(tree: Path, case: int, store: Path | None = None) -> dict:
    """One cold Max-EE solve of Table I's ``case`` by ``tree``'s code in a fresh process, its time in parts."""
    out, _ = _run(tree, ["-c", WORKER, str(case)], store)
    row = json.loads(out.strip().splitlines()[-1])
    if not str(row.pop("module")).startswith(str(tree)):
        raise RuntimeError(f"the worker for {tree} imported another ueejam")
    row["rest"] = row["wall"] - sum(row[p] for p in PARTS[:-1])
    row["share"] = row["clarabel"] / row["wall"]
    return row


def _median_row(rows: list[dict]) -> dict:
    """The run of median wall among ``rows`` (its parts add up), with every run's wall and share kept."""
    ordered = sorted(rows, key=lambda r: r["wall"])
    row = dict(ordered[len(ordered) // 2])
    row["walls"] = [r["wall"] for r in rows]
    row["shares"] = [r["share"] for r in rows]
    return row


def table1_cli(tree: Path, jobs: int, store: Path | None = None) -> tuple[float, list[dict]]:
    """Seconds of ``python -m ueejam table1 --no-cache`` by ``tree``'s code (a new process, so cold), and its rows."""
    with tempfile.TemporaryDirectory(prefix="ueejam-table1-") as out:
        _, wall = _run(tree, ["-m", "ueejam", "table1", "--no-cache", "--jobs", str(jobs), "--out", out], store)
        rows = json.loads((Path(out) / "table1.json").read_text())
    return wall, rows


def largest_difference(new: list[dict], base: list[dict]) -> float:
    """The largest relative difference between two Table I runs over every number of ours (``ours_*``)."""
    worst = 0.0
    for a, b in zip(new, base, strict=True):
        for key, value in a.items():
            if key.startswith("ours_") and isinstance(value, (int, float)) and value != b[key]:
                worst = max(worst, abs(value - b[key]) / max(abs(b[key]), 1e-300))
    return worst


def explorer(tree: Path, changes: int) -> dict:
    """The median and worst re-solve of ``python -m benchmarks explorer`` by ``tree``'s code, and its slowest change."""
    out, _ = _run(tree, ["-m", "benchmarks", "explorer", "--changes", str(changes)])
    found = re.search(r"re-solve over \d+ changes: median ([\d.]+) s, worst ([\d.]+) s", out)
    first = re.search(r"first \(cold\) solve of \d+ algorithms ([\d.]+) s", out)
    # each change's line: its number, its name in 22 columns, then the solve and render seconds
    rows = re.findall(r"^\s*\d+  (.{22})\s*([\d.]+)\s+([\d.]+)", out, flags=re.MULTILINE)
    if not found or not first or not rows:
        raise RuntimeError(f"no re-solve figures in the explorer benchmark of {tree}:\n{out[-1000:]}")
    slowest = max(rows, key=lambda r: float(r[1]))[0].strip()
    return dict(median_s=float(found[1]), worst_s=float(found[2]), first_s=float(first[1]), slowest=slowest)


def cone_ordering() -> dict:
    """The first compilation of the case-4 subproblem (N = 400, M = 3) with cvxpy's cone ordering and with ours.

    Also the size of cvxpy's parameter map: variables x parameters, the column count of
    the sparse product cvxpy's ordering takes.
    """
    import cvxpy as cp

    import ueejam
    from ueejam.subproblem import SOLVER, ExpansionPoint, build

    s = ueejam.paper_case(4)
    line = ueejam.straight_line(s)
    out = {}
    for name, solver in (("ours", SOLVER), ("cvxpy", cp.CLARABEL)):
        sp = build(s, ExpansionPoint.at(s, line.q, line.v))
        sp.lam.value = 3.0
        t0 = time.perf_counter()
        sp.problem.get_problem_data(solver)
        out[f"{name}_s"] = time.perf_counter() - t0
    prog = sp.problem._cache.param_prog
    out.update(variables=int(prog.x.size), parameters=int(prog.total_param_size))
    out["columns"] = (out["variables"] + 1) * (out["parameters"] + 1)
    return out


def compiled_memory(copies: int = 3) -> dict:
    """Memory of ``copies`` compiled subproblems of Table I's case 4 (N = 400 + k, M = 3), each solved once.

    ``traced_mb``: Python's allocations per problem (tracemalloc: the parameter tensor, cvxpy's
    compiled data); ``rss_mb``: the process's resident memory per problem, beyond the first.
    """
    import tracemalloc

    import psutil

    import ueejam
    from ueejam.subproblem import ExpansionPoint, clear_compiled, compiled

    def one(k: int) -> None:
        s = ueejam.paper_case(4, T=ueejam.paper_case(4).T + k * 0.5)
        line = ueejam.straight_line(s)
        compiled(s, ExpansionPoint.at(s, line.q, line.v)).solve(3.0)

    clear_compiled()
    one(copies)  # allocator warm-up, then dropped
    clear_compiled()
    gc.collect()
    proc = psutil.Process()
    tracemalloc.start()
    rss = []
    for k in range(copies):
        one(k)
        gc.collect()
        rss.append(proc.memory_info().rss)
    traced = tracemalloc.get_traced_memory()[0]
    tracemalloc.stop()
    clear_compiled()
    return dict(problems=copies, traced_mb=traced / copies / 1e6, rss_mb=(rss[-1] - rss[0]) / max(copies - 1, 1) / 1e6)


#: Alternatives of item 3 of issue 31, each a change to one solve of the case-4 subproblem (label, change).
ALTERNATIVES = (
    ("the project's settings", {}),
    ("Clarabel: iterative_refinement_enable=False", {"iterative_refinement_enable": False}),
    ("Clarabel: direct_solve_method='faer'", {"direct_solve_method": "faer"}),
    ("Clarabel: equilibrate_enable=False", {"equilibrate_enable": False}),
    ("Clarabel: presolve_enable=False", {"presolve_enable": False}),
    ("Clarabel: its data update (warm_start=True)", {"warm_start": True}),
    ("without (21), implied by (19)'s 1/delta", "drop (21)"),
)


def alternatives(repeat: int = 5) -> list[dict]:
    """Clarabel's time (median of ``repeat`` rounds), iterations and optimum for each of :data:`ALTERNATIVES`.

    On the subproblem (25) of Table I's case 4 at the straight line (N = 400, M = 3), lambda = 3.
    Each round solves every alternative once, in turn, so that the machine's changing load
    falls on all of them alike. ``value_change`` is the optimum's relative change from the
    project's settings. ``slack_gap`` is the largest relative gap of the slack L to its bound
    (13), 1 / (P_s g_su) at the solution's q, in the first solve of the book's slack-variables
    page (case 1, dt = 0.5 s, from the straight line at its EE): the objective of (25) presses L
    onto the bound, so the gap is how accurate the solution is in a direction that moves the
    optimum little, and the page asserts it below ``ueejam.paper.booktools.TIGHT_GAP``.
    """

    import cvxpy as cp
    import numpy as np

    import ueejam
    from ueejam import model
    from ueejam.subproblem import ExpansionPoint, build, solve_problem, trajectory_values

    def problems(s: ueejam.Scenario, lam: float):
        line = ueejam.straight_line(s)
        sp = build(s, ExpansionPoint.at(s, line.q, line.v))
        sp.lam.value = lam
        for label, change in ALTERNATIVES:
            if change == "drop (21)":
                kept = [c for key, group in sp.constraints.items() if key != "(21)" for c in group]
                yield label, sp, cp.Problem(sp.problem.objective, kept), {}
            else:
                yield label, sp, sp.problem, change

    runs = list(problems(ueejam.paper_case(4), 3.0))
    times: dict[str, list[float]] = {label: [] for label, *_ in runs}
    values, iterations = {}, {}
    for _ in range(repeat):
        for label, _, problem, options in runs:
            solve_problem(problem, label, **options)
            times[label].append(problem.solver_stats.solve_time)
            values[label], iterations[label] = problem.value, problem.solver_stats.num_iters
    s1 = ueejam.paper_case(1, dt=0.5)
    line = ueejam.straight_line(s1)
    gaps = {}
    for label, sp, problem, options in problems(
        s1, ueejam.evaluate(s1, line.q, line.v, line.a).table1_energy_efficiency
    ):
        solve_problem(problem, label, **options)
        q = trajectory_values(sp.variables["q"], sp.variables["v"], sp.variables["a"])[0]
        gaps[label] = float(np.max(np.abs(sp.variables["L"].value * model.signal_power(s1, q) - 1)))  # L vs (13)
    reference = values[runs[0][0]]
    return [
        dict(
            label=label,
            clarabel_s=statistics.median(times[label]),
            iterations=iterations[label],
            value_change=values[label] / reference - 1,
            slack_gap=gaps[label],
        )
        for label, *_ in runs
    ]


#: The runs of the cold comparisons: (tree, store of compiled problems: "empty", "filled" or None).
VARIANTS = {"new": ("new", "empty"), "stored": ("new", "filled"), "base": ("base", None)}


def _cold_runs(trees: dict[str, Path], filled: Path, jobs: int, repeat: int):
    """Comparisons 1 and 2 for each of :data:`VARIANTS`, taken in turn; (cases, CLI medians, CLI runs, difference)."""
    cases = {}
    head = f"{'case':>4} {'run':<7}{'wall':>7}" + "".join(f"{PART_LABELS[p]:>18}" for p in PARTS)
    print(f"1. Max EE, cold, the median of {repeat} runs of each, taken in turn (s; share of the wall)\n" + head)
    for case in CASES:
        runs = {name: [] for name in VARIANTS}
        for _ in range(repeat):
            for name, (tree, kind) in VARIANTS.items():
                with _store(kind, filled) as store:
                    runs[name].append(breakdown(trees[tree], case, store))
        for name in VARIANTS:
            row = _median_row(runs[name])
            cases.setdefault(str(case), {})[name] = row
            parts = "".join(f"{row[p]:>9.2f} ({row[p] / row['wall']:>4.0%})  " for p in PARTS)
            print(f"{case:>4} {name:<7}{row['wall']:>7.2f}{parts}")
        new, stored, old = (cases[str(case)][name] for name in ("new", "stored", "base"))
        print(
            f"     case {case}: Clarabel's share {old['share']:.0%} -> {new['share']:.0%} ({stored['share']:.0%} "
            f"stored); wall {old['wall'] / new['wall']:.2f}x faster ({old['wall'] / stored['wall']:.2f}x stored); "
            f"{new['compiles']} compilations ({stored['compiles']} stored, base {old['compiles']}); "
            f"EE {new['ee']:.6f} (stored {stored['ee']:.6f}, base {old['ee']:.6f})"
        )
    cli_runs, cli_rows = {name: [] for name in VARIANTS}, {}
    for _ in range(repeat):
        for name, (tree, kind) in VARIANTS.items():
            with _store(kind, filled) as store:
                wall, cli_rows[name] = table1_cli(trees[tree], jobs, store)
            cli_runs[name].append(wall)
    cli = {name: statistics.median(walls) for name, walls in cli_runs.items()}
    diff = max(largest_difference(cli_rows[name], cli_rows["base"]) for name in ("new", "stored"))
    print(
        f"\n2. Table I from the CLI, cold (--no-cache --jobs {jobs}), the median of {repeat} runs of each, in turn: "
        f"new {cli['new']:.1f} s, stored {cli['stored']:.1f} s, base {cli['base']:.1f} s: "
        f"{cli['base'] / cli['new']:.2f}x faster ({cli['base'] / cli['stored']:.2f}x stored) "
        f"(runs: " + "; ".join(f"{n} {', '.join(f'{w:.1f}' for w in cli_runs[n])}" for n in VARIANTS) + "); "
        f"the largest relative difference of any of our numbers in the table: {diff:.1e}"
    )
    return cases, cli, cli_runs, diff


def _git_head(tree: Path) -> str:
    done = subprocess.run(["git", "-C", str(tree), "rev-parse", "--short", "HEAD"], capture_output=True, text=True)
    return done.stdout.strip() or "unknown"


def run_bench_compile(base: Path, jobs: int = 1, changes: int = 12, repeat: int = 3, record: Path | None = None) -> int:
    """Run the three comparisons, the memory figure and the alternatives, print them with the gauge; returns 0."""
    base = Path(base).resolve()
    if not (base / "ueejam" / "__init__.py").exists():
        raise ValueError(f"base must be a worktree of ueejam (with ueejam/__init__.py), got {base}")
    trees = {"new": ROOT, "base": base}
    heads = {name: _git_head(tree) for name, tree in trees.items()}
    print(f"trees: new = {ROOT} ({heads['new']}), base = {base} ({heads['base']}); {os.cpu_count()} cores")
    print(
        "'new' runs with an empty store of compiled problems (a machine's first run), 'stored' with one that an "
        "earlier run of the same command filled (every later process: another student, notebook or run)\n"
    )
    gauges, cases = [host_loop_s()], {}
    with tempfile.TemporaryDirectory(prefix="ueejam-compiled-") as filled:
        filled = Path(filled)
        for case in CASES:  # fill the store: one run of each, untimed
            breakdown(ROOT, case, filled)
        table1_cli(ROOT, jobs, filled)
        cases, cli, cli_runs, table1_diff = _cold_runs(trees, filled, jobs, repeat)
        floor = table1_floor(ROOT, filled)
        base_floor = table1_floor(base, None)
    for name, row in (("this tree, stored", floor), ("the base", base_floor)):
        print(
            f"   Table I's floor ({name}): the interpreter {row['startup']:.1f} s, the imports "
            f"{row['imports']:.1f} s, Clarabel's solve() {row['clarabel']:.1f} s of the solves' "
            f"{row['solve']:.1f} s ({row['solves']} solves): at most "
            f"{cli['base'] / (row['startup'] + row['imports'] + row['clarabel']):.2f}x as fast as the base's "
            f"{cli['base']:.1f} s with these solves"
        )
    gauges.append(host_loop_s())
    gauges.append(host_loop_s())
    exp = {name: explorer(tree, changes) for name, tree in trees.items()}
    print(
        f"\n3. explorer re-solve over {changes} changes: median new {exp['new']['median_s']:.2f} s, base "
        f"{exp['base']['median_s']:.2f} s ({exp['base']['median_s'] / exp['new']['median_s']:.2f}x); worst new "
        f"{exp['new']['worst_s']:.2f} s, base {exp['base']['worst_s']:.2f} s; first (cold) new "
        f"{exp['new']['first_s']:.2f} s, base {exp['base']['first_s']:.2f} s"
    )
    gauges.append(host_loop_s())
    memory = compiled_memory()
    print(
        f"\n4. one compiled subproblem of Table I's case 4 (N = 400, M = 3): {memory['traced_mb']:.1f} MB of Python "
        f"allocations, {memory['rss_mb']:.1f} MB of resident memory"
    )
    gauges.append(host_loop_s())
    alts = alternatives()
    print("\n5. the case-4 subproblem (N = 400, M = 3) with the alternatives of item 3 (median of 5 rounds):")
    for row in alts:
        print(
            f"   {row['label']:<46} Clarabel {row['clarabel_s']:.3f} s, {row['iterations']} iterations, "
            f"optimum {row['value_change']:+.1e}, L's gap to (13) {row['slack_gap']:.1e}"
        )
    gauges.append(host_loop_s())
    cones = cone_ordering()
    print(
        f"\n6. the first compilation of the case-4 subproblem: {cones['ours_s']:.2f} s with ueejam.conic's cone "
        f"ordering, {cones['cvxpy_s']:.2f} s with cvxpy's ({cones['variables']} variables x {cones['parameters']} "
        f"parameters: a product with {cones['columns']:.2e} columns)"
    )
    print("\nhost gauge before and after each part (s): " + ", ".join(f"{g:.2f}" for g in gauges))
    if record is not None:
        data = dict(
            host_loop_s=gauges,
            host=dict(cores=os.cpu_count(), python=platform.python_version(), machine=platform.machine()),
            commits=heads,
            date=time.strftime("%Y-%m-%d", time.gmtime()),
            jobs=jobs,
            repeat=repeat,
            cases=cases,
            table1_cli_s=cli,
            table1_cli_runs_s=cli_runs,
            table1_largest_difference=table1_diff,
            table1_floor=floor,
            table1_base_floor=base_floor,
            variants={name: tree for name, (tree, _) in VARIANTS.items()},
            explorer=dict(changes=changes, **exp),
            compiled_memory=memory,
            alternatives=alts,
            cone_ordering=cones,
        )
        record.parent.mkdir(parents=True, exist_ok=True)
        record.write_text(json.dumps(with_provenance(data), indent=1) + "\n")
        print(f"recorded in {record}")
    return 0

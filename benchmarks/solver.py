"""Benchmarks: ``python -m benchmarks solver`` (Table I's 12 runs, our strategy against the
straightforward one) and ``python -m benchmarks explorer`` (the classroom explorer's
re-solve after small changes, :func:`bench_explorer`), and ``python -m benchmarks robust``
(a robust solve against today's Max EE, :func:`run_bench_robust`).

Ours: the default of :func:`ueejam.solve` (every start ranked, the loiter and hover
starts among them, one convex solve per SCA iteration, coarse-to-fine continuation from
2 s slots, the benchmark guarantee for Max EE), the 12 runs spread over the machine's
cores, each distinct computation done once. CPU-seconds count every process, so they
compare the two strategies even on a loaded machine, where wall times do not.

Straightforward: what a first implementation of the paper does, run after run in one
process: straight-line start, the paper's nested SCA and Dinkelbach loops, the cvxpy
problem built again for every convex solve, each run solved on its own.

Both start from an empty cache. Speed is measured here, not in the tests: the figures
vary with the machine's load.
"""

from __future__ import annotations

import os
import resource
import statistics
import tempfile
import time
from collections.abc import Callable
from typing import Any

import cvxpy as cp

from ueejam import model
from ueejam.algorithms import ALGORITHMS, solve_with
from ueejam.channel import CHANNELS, FREE_SPACE
from ueejam.classroom.explorer import LIVE_DT, Explorer
from ueejam.initial import straight_line
from ueejam.options import AS_PRINTED, SolveOptions
from ueejam.paper.table1 import check_table1, run_table1, table1_rows, table1_tasks
from ueejam.scenario import paper_case
from ueejam.subproblem import ExpansionPoint, build
from ueejam.sweeps import computation


class _BuiltEverySolve:
    """A subproblem whose cvxpy problem is built again for every solve, as a first implementation does."""

    def __init__(self, *args):
        self._args = args

    def solve(self, *args, **kwargs):
        return build(*self._args).solve(*args, **kwargs)


def _one_subproblem(case: int = 4) -> dict:
    """Build, compile and solve one subproblem at the straight line of Table I's case (N = 400, M = 3)."""
    s = paper_case(case)
    t = straight_line(s)
    t0 = time.perf_counter()
    sp = build(s, ExpansionPoint.at(s, t.q, t.v), "ee")
    t_build = time.perf_counter() - t0
    sp.lam.value = model.evaluate(s, t.q, t.v, t.a).table1_energy_efficiency
    t0 = time.perf_counter()
    sp.problem.get_problem_data(cp.CLARABEL)
    t_compile = time.perf_counter() - t0
    sol = sp.solve(sp.lam.value)
    return dict(
        N=s.N,
        M=s.M,
        build=t_build,
        compile=t_compile,
        solve=sol.solve_time,
        wall=sol.wall_time,
        iterations=sol.solver_iterations,
    )


def _cpu_seconds() -> float:
    """CPU seconds of this process and of its finished children (the worker processes of a pool)."""
    own, children = resource.getrusage(resource.RUSAGE_SELF), resource.getrusage(resource.RUSAGE_CHILDREN)
    return own.ru_utime + own.ru_stime + children.ru_utime + children.ru_stime


def run_bench(jobs: int | None = None, large: bool = True) -> int:
    """Run both strategies and print the figures side by side; returns 0."""
    jobs = jobs or os.cpu_count() or 1
    tasks = table1_tasks()
    print(f"Table I, 12 runs at dt = 0.5 s, on {os.cpu_count()} cores\n")
    with tempfile.TemporaryDirectory(prefix="ueejam-bench-") as tmp:
        t0, cpu0 = time.perf_counter(), _cpu_seconds()
        ours = run_table1(jobs=jobs, cache=tmp, progress=False)
        wall_ours, cpu_ours = time.perf_counter() - t0, _cpu_seconds() - cpu0
    t0, cpu0 = time.perf_counter(), _cpu_seconds()
    plain = {
        (t.algorithm, t.params["case"]): solve_with(t.scenario, t.algorithm, AS_PRINTED, builder=_BuiltEverySolve)
        for t in tasks
    }
    wall_plain, cpu_plain = time.perf_counter() - t0, _cpu_seconds() - cpu0

    tot, worst = _print_runs(tasks, ours, plain)
    print(
        f"\nwall clock: ours {wall_ours:.1f} s ({jobs} processes), straightforward {wall_plain:.1f} s (1 process); "
        f"ratio {wall_plain / wall_ours:.1f}x"
    )
    print(
        f"CPU-seconds (all processes): ours {cpu_ours:.1f} s, straightforward {cpu_plain:.1f} s; "
        f"ratio {cpu_plain / cpu_ours:.1f}x"
    )
    print(
        f"time inside the solver: ours {tot['ot']:.1f} s of {tot['ow']:.1f} s run time "
        f"({tot['ow'] - tot['ot']:.1f} s outside: cvxpy, starts, evaluation); straightforward {tot['pt']:.1f} s "
        f"of {tot['pw']:.1f} s ({tot['pw'] - tot['pt']:.1f} s outside)"
    )
    print(f"convex solves: ours {tot['os']}, straightforward {tot['ps']} ({tot['ps'] / max(tot['os'], 1):.1f}x)")
    print(f"worst EE difference, ours against straightforward: {worst:+.2%}")
    failures = check_table1(table1_rows(ours))
    print("Table I checks (ours): " + ("all hold" if not failures else "; ".join(failures)))
    if large:
        _print_large(ours, plain)
    return 0


def _print_runs(tasks, ours: dict, plain: dict) -> tuple[dict, float]:
    """One line per run, ours beside the straightforward one; returns the column sums and the worst EE difference.

    Ours solves each computation once (Max EE without jamming of cases 2-4 share one): a
    shared run counts zero.
    """
    head = (
        f"{'algorithm':<18}{'case':>5} | {'ours: wall':>10} {'solves':>6} {'solver':>7} {'EE':>7} "
        f"| {'plain: wall':>11} {'solves':>6} {'solver':>7} {'EE':>7} | {'EE diff':>7}"
    )
    print(head + "\n" + "-" * len(head))
    worst, seen = 0.0, set()
    tot = dict(ow=0.0, os=0, ot=0.0, pw=0.0, ps=0, pt=0.0)
    for task in tasks:
        key = (task.algorithm, task.params["case"])
        o, p = ours[key], plain[key]
        diff = o.metrics.table1_energy_efficiency / p.metrics.table1_energy_efficiency - 1
        worst = min(worst, diff)
        shared = computation(task) in seen
        seen.add(computation(task))
        mine = (0.0, 0, 0.0) if shared else (o.wall_time, o.total_solves, o.total_solver_time)
        for name, value in zip(
            ("ow", "os", "ot", "pw", "ps", "pt"), (*mine, p.wall_time, p.total_solves, p.total_solver_time)
        ):
            tot[name] += value
        print(
            f"{key[0]:<18}{key[1]:>5} | {mine[0]:>9.1f}s {mine[1]:>6} {mine[2]:>6.1f}s "
            f"{o.metrics.table1_energy_efficiency:>7.3f} | {p.wall_time:>10.1f}s {p.total_solves:>6} "
            f"{p.total_solver_time:>6.1f}s {p.metrics.table1_energy_efficiency:>7.3f} | {diff:>+7.2%}"
            + (" (shared)" if shared else "")
        )
    print("-" * len(head))
    print(
        f"{'sum over runs':<23} | {tot['ow']:>9.1f}s {tot['os']:>6} {tot['ot']:>6.1f}s {'':>7} "
        f"| {tot['pw']:>10.1f}s {tot['ps']:>6} {tot['pt']:>6.1f}s"
    )
    return tot, worst


def _print_large(ours: dict, plain: dict) -> None:
    """The per-run figures of Table I's largest case, and one subproblem's build, compile and solve times."""
    f = _one_subproblem()
    print(
        f"\nper run at N = {f['N']}, M = {f['M']} (Table I case 4, figures above): "
        + "; ".join(
            f"{alg} ours {ours[(alg, 4)].wall_time:.1f} s / {ours[(alg, 4)].total_solves} solves, "
            f"straightforward {plain[(alg, 4)].wall_time:.1f} s / {plain[(alg, 4)].total_solves} solves"
            for alg in ("max-throughput", "max-ee")
        )
    )
    print(
        f"one subproblem at N = {f['N']}, M = {f['M']}: cvxpy build {1e3 * f['build']:.0f} ms, "
        f"compile {1e3 * f['compile']:.0f} ms, Clarabel {1e3 * f['solve']:.0f} ms "
        f"({f['iterations']} iterations)"
    )


def bench_explorer(changes: int = 12, dt: float = LIVE_DT, T: float | None = None, verbose: bool = True) -> dict:
    """Time the classroom explorer's re-solve after small changes, and print the figures.

    Starts from the default explorer (cold first solve, timed apart), then makes
    ``changes`` small changes in turn: a jammer moved by 50 m, T by 10 s, P_m doubled or
    halved, a jammer added and removed, an algorithm hidden and shown again. Each
    re-solve (:meth:`ueejam.classroom.explorer.Explorer.update`) and each figure render are timed.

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

    steps = _explorer_changes(ex)
    t0 = time.perf_counter()
    if not ex.update():
        raise ValueError(f"the explorer's default scenario was refused: {ex.error}")
    first = time.perf_counter() - t0
    say(
        f"explorer re-solve after small changes: T = {ex.T:g} s, dt = {ex.dt:g} s, "
        f"first (cold) solve of {len(ex.algorithms)} algorithms {first:.2f} s\n"
    )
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
        rows.append(
            dict(
                change=name,
                solve_s=t1 - t0,
                render_s=t2 - t1,
                ok=ok,
                energy_efficiency=ee.metrics.energy_efficiency if ee else None,
            )
        )
        say(
            f"{k + 1:>3}  {name:<22}{t1 - t0:>10.2f}{t2 - t1:>11.2f}  "
            f"{ee.metrics.energy_efficiency if ee else float('nan'):>18.4f}  {hows}"
        )
    median, worst = statistics.median(solve_s), max(solve_s)
    total = [a + b for a, b in zip(solve_s, render_s)]
    say(
        f"\nre-solve over {changes} changes: median {median:.2f} s, worst {worst:.2f} s; with the figure "
        f"render: median {statistics.median(total):.2f} s, worst {max(total):.2f} s"
    )
    return dict(solve_s=solve_s, render_s=render_s, median_s=median, worst_s=worst, first_s=first, rows=rows)


def _explorer_changes(ex: Explorer) -> list[tuple[str, Callable[[], Any]]]:
    """The small changes of :func:`bench_explorer`, in order: (name, function that makes it)."""

    def shift(i: int, dx: float = 0.0, dy: float = 0.0) -> None:
        x, y = ex.jammers[i]
        ex.move_jammer(i, x=x + dx, y=y + dy)

    def show(alg: str, on: bool) -> None:
        ex.set(algorithms=[a for a in ALGORITHMS if (a in ex.algorithms or a == alg) and (on or a != alg)])

    return [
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


def run_bench_robust(case: int = 3, radius: float = 100.0, channel: str | None = None, dt: float | None = None) -> int:
    """``python -m benchmarks robust``: a robust Max-EE solve against today's, side by side; returns 0.

    Both are full :func:`ueejam.solve` calls with the default options (benchmarks and the
    guarantee included, no result cache), after a short warm-up solve: today's Max EE on
    Table I's case, and the robust design with every jammer somewhere in a disk of
    ``radius`` m. Each design is scored at the listed positions and in the worst case of
    the disks. With a LoS/NLoS ``channel`` the two rows are the robust design in free space
    and the robust design under ``channel`` (each scored under its own channel). ``dt``
    replaces the case's slot length (s).
    """
    if channel is not None and (channel not in CHANNELS or channel == FREE_SPACE):
        raise ValueError(
            f"channel must be a LoS/NLoS channel, one of "
            f"{', '.join(repr(c) for c in CHANNELS if c != FREE_SPACE)}; got {channel!r}"
        )
    slots = {} if dt is None else {"dt": dt}
    robust = paper_case(case, jammer_radius=radius, **slots)
    solve_with(
        paper_case(1, T=40.0, dt=1.0), "max-ee", SolveOptions(guarantee=False)
    )  # warm-up: imports, first compile
    if channel is None:
        rows = (("today's Max EE (r = 0)", paper_case(case, **slots)), (f"robust Max EE (r = {radius:g} m)", robust))
    else:
        rows = (
            (f"robust, {FREE_SPACE}", robust),
            (f"robust, {channel}", paper_case(case, jammer_radius=radius, channel=channel, **slots)),
        )
    runs = {label: (scenario, solve_with(scenario, "max-ee", SolveOptions())) for label, scenario in rows}
    print(f"Table I case {case}, dt = {robust.dt:g} s (N = {robust.N}, M = {robust.M}), on {os.cpu_count()} cores\n")
    worst_head = f"EE worst (r = {radius:g} m)"
    head = f"{'design':<34} | {'wall':>7} {'solves':>6} {'solver':>7} | {'EE listed':>9} {worst_head:>22}"
    print(head)
    print("-" * len(head))
    for label, (scenario, sol) in runs.items():
        judged = robust if channel is None else scenario  # today's design is judged in the disks too
        worst = model.evaluate_worst_case(judged, sol.q, sol.v, sol.a).table1_energy_efficiency
        print(
            f"{label:<34} | {sol.wall_time:>6.1f}s {sol.total_solves:>6} {sol.total_solver_time:>6.1f}s "
            f"| {sol.metrics.table1_energy_efficiency:>9.3f} {worst:>22.3f}"
        )
    (_, first), (_, second) = runs.values()
    ratio = second.wall_time / first.wall_time
    names = ("robust", "today") if channel is None else (channel, FREE_SPACE)
    print(f"\n{names[0]} / {names[1]}'s wall time: {ratio:.2f}x")
    return 0

"""Command line: ``python -m ueejam COMMAND`` (or ``ueejam COMMAND``).

- table1: reproduce Table I (12 runs at dt = 0.5 s), paper against ours; writes CSV, JSON, trajectories
- solve: solve one scenario from a TOML or JSON file
- scenario: print a Table I case as a scenario file
- classroom: serve the classroom explorer to a class (``ueejam[explorer]``)

The benchmarks (solver, explorer, robust, channel, classroom) are ``python -m benchmarks`` (repository root).
"""

from __future__ import annotations

import argparse
import sys
import time
from pathlib import Path

import numpy as np

from .algorithms import ALGORITHMS, solve
from .cache import ResultCache, default_directory
from .model import SUMMARY_LABELS
from .options import NAMED_STARTS, STRATEGIES, SolveOptions
from .scenario import PAPER_CASES, Scenario, paper_case


def positive_int(text: str) -> int:
    """argparse type: an integer >= 1."""
    value = int(text)
    if value < 1:
        raise argparse.ArgumentTypeError(f"must be an integer >= 1, got {text}")
    return value


def _cache(args) -> ResultCache | None:
    return None if args.no_cache else ResultCache(args.cache or default_directory())


def _add_cache_args(p: argparse.ArgumentParser) -> None:
    p.add_argument("--cache", metavar="DIR", help=f"result cache directory (default {default_directory()})")
    p.add_argument("--no-cache", action="store_true", help="do not read or keep cached results")


def cmd_table1(args) -> int:
    from .paper.table1 import CHECKS, check_table1, format_table1, run_table1, table1_rows, write_table1

    t0 = time.perf_counter()
    solutions = run_table1(jobs=args.jobs, cache=_cache(args), strategy=args.strategy)
    wall = time.perf_counter() - t0
    rows = table1_rows(solutions)
    print(format_table1(rows))
    print(
        f"\n{len(rows)} runs in {wall:.1f} s wall with {args.jobs or 'all'} job(s); convex solves per run: "
        + ", ".join(f"{r['algorithm']} {r['case']}: {r['solves']}" for r in rows)
    )
    for path in write_table1(args.out, rows, solutions)[:2]:
        print(f"wrote {path}")
    print(f"wrote {Path(args.out) / 'trajectories'}/<algorithm>-case<k>.npz")
    failures = check_table1(rows)
    if failures:
        print("\nChecks that fail:\n  " + "\n  ".join(failures))
        return 1
    print(f"\nAll checks hold: {CHECKS}.")
    return 0


def cmd_solve(args) -> int:
    scenario = Scenario.from_file(args.scenario)
    options = SolveOptions(strategy=args.strategy, start=args.start, robust=not args.no_robust)
    cache = _cache(args)
    t0 = time.perf_counter()
    sol = (
        cache.solve(scenario, args.algorithm, options=options)
        if cache
        else solve(scenario, args.algorithm, options=options)
    )
    wall = time.perf_counter() - t0
    print(
        f"{args.algorithm} on {args.scenario} (N = {scenario.N}, M = {scenario.M}): "
        f"{sol.solves} convex solves, {wall:.1f} s, start: {sol.start}, converged: {sol.converged}"
    )
    for key, value in sol.metrics.summary().items():
        print(f"  {SUMMARY_LABELS[key]:<28} {value:.6g}")
    if np.any(scenario.jammer_radii > 0):  # jammers known within disks (beyond the paper)
        from .model import evaluate_worst_case

        worst = evaluate_worst_case(scenario, sol.q, sol.v, sol.a).table1_energy_efficiency
        print(
            f"  {'EE, jammers at their worst':<28} {worst:.6g}   "
            f"(radii {', '.join(f'{r:g}' for r in scenario.jammer_radii)} m; "
            f"{'robust design' if not args.no_robust else 'designed for the listed positions'})"
        )
    if args.out:
        np.savez(args.out, q=sol.q, v=sol.v, a=sol.a)
        print(f"wrote {args.out}")
    return 0


def cmd_scenario(args) -> int:
    s = paper_case(args.case)
    lines = [f"# Table I case {args.case} (Wu, Yang, Guan, Wu 2021, Section IV); units: SI"]
    for key, value in s.to_dict().items():
        if value is None:
            continue
        lines.append(f"{key} = {value!r}")
    print("\n".join(lines))
    return 0


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(
        prog="python -m ueejam", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = parser.add_subparsers(dest="command", required=True)

    p = sub.add_parser("table1", help="reproduce Table I (12 runs at dt = 0.5 s)")
    p.add_argument("--out", default="table1-out", metavar="DIR", help="output directory (default table1-out)")
    p.add_argument("--jobs", type=positive_int, default=None, help="parallel processes (default: all cores)")
    p.add_argument("--strategy", choices=STRATEGIES, default=SolveOptions().strategy)
    _add_cache_args(p)
    p.set_defaults(func=cmd_table1)

    p = sub.add_parser("solve", help="solve one scenario from a TOML or JSON file")
    p.add_argument("scenario", help="scenario file (.toml or .json); see `python -m ueejam scenario`")
    p.add_argument("--algorithm", choices=ALGORITHMS, default="max-ee")
    p.add_argument("--strategy", choices=STRATEGIES, default=SolveOptions().strategy)
    p.add_argument("--start", choices=("auto", *NAMED_STARTS), default=SolveOptions().start)
    p.add_argument("--out", metavar="FILE.npz", help="write the trajectory (arrays q, v, a)")
    p.add_argument(
        "--no-robust",
        action="store_true",
        help="with jammer_radius > 0, design for the listed jammer positions (the paper's design)",
    )
    _add_cache_args(p)
    p.set_defaults(func=cmd_solve)

    p = sub.add_parser("scenario", help="print a Table I case as a TOML scenario file")
    p.add_argument("case", type=int, choices=tuple(PAPER_CASES))
    p.set_defaults(func=cmd_scenario)

    from .classroom.server import add_commands as add_classroom_commands

    add_classroom_commands(sub, positive_int)

    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, OSError, RuntimeError) as exc:  # bad input, files, and solver failures (with status)
        print(f"error: {exc}", file=sys.stderr)
        return 2

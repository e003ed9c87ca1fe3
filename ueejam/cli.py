"""Command line: ``python -m ueejam COMMAND`` (or ``ueejam COMMAND``).

- table1: reproduce Table I (12 runs at dt = 0.5 s), paper against ours; writes CSV, JSON, trajectories
- solve: solve a scenario file (--set overrides) by one or more algorithms; write the records
- sweep: a grid of designs (--set NAME=V1,V2,...) by one or more algorithms; one CSV and every trajectory
- scenario: print a Table I case as a scenario file
- classroom: serve the classroom explorer to a class (``ueejam[explorer]``)
- homework: an otter-grader assignment from notebooks: student notebooks and an autograder (``ueejam[book]``)

The benchmarks (solver, explorer, robust, channel, classroom) are ``python -m benchmarks`` (repository root).
"""

from __future__ import annotations

import argparse
import itertools
import os
import sys
import time
import tomllib
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path
from typing import Any

import numpy as np

from .algorithms import ALGORITHMS, Solution
from .cache import CACHE_ENV, resolve_cache, solve
from .model import SUMMARY_LABELS
from .options import NAMED_STARTS, STRATEGIES, SolveOptions, option_names, solve_options
from .scenario import PAPER_CASES, Scenario, paper_case, setting_names
from .solution_file import write_solution
from .sweeps import SweepResult, run_note, sweep, write_sweep


def int_at_least(low: int) -> Callable[[str], int]:
    """An argparse type: an integer >= ``low``."""

    def parse(text: str) -> int:
        value = int(text)
        if value < low:
            raise argparse.ArgumentTypeError(f"must be an integer >= {low}, got {text}")
        return value

    parse.__name__ = f"integer >= {low}"  # argparse's "invalid <name> value" for a non-integer
    return parse


#: argparse type: an integer >= 1.
positive_int = int_at_least(1)


def _cache(args) -> str | bool | None:
    """The ``cache=`` of a command under the caching policy of :mod:`ueejam.cache`: ``--cache DIR``, ``--no-cache``
    (False), or None: ``$UEEJAM_CACHE_DIR`` when it is set."""
    return False if args.no_cache else args.cache


def _add_cache_args(p: argparse.ArgumentParser) -> None:
    p.add_argument(
        "--cache", metavar="DIR", help=f"keep and reuse results in DIR (default: ${CACHE_ENV} when it is set)"
    )
    p.add_argument(
        "--no-cache", action="store_true", help=f"do not read or keep cached results (even with ${CACHE_ENV})"
    )


def parse_setting(text: str) -> tuple[str, Any]:
    """``NAME=VALUE`` of ``--set``: VALUE read as a TOML value (``dt=1``, ``jammers=[[0, 0], [300, 800]]``,
    ``guarantee=false``), else as a string (``start=straight``)."""
    name, sep, value = text.partition("=")
    name = name.strip()
    if not sep or not name:
        raise ValueError(f"--set takes NAME=VALUE (a scenario field or an option), got {text!r}")
    try:
        return name, tomllib.loads(f"value = {value.strip()}")["value"]
    except tomllib.TOMLDecodeError:
        return name, value.strip()


def split_settings(settings: list[str]) -> tuple[dict[str, Any], dict[str, Any]]:
    """``--set`` values as (scenario fields, options); an unknown name is a ValueError listing both.

    ``start`` is both: a point (``start=[-500, 0]``) is the scenario's start, a name (``start=straight``)
    the option; ``scenario.NAME=`` and ``options.NAME=`` say which.
    """
    fields = setting_names()  # the scenario's fields and its parts' shortcuts (v_max, c1, P_m, ...)
    scenario, options = {}, {}
    for text in settings:
        name, value = parse_setting(text)
        where, _, bare = name.rpartition(".")
        if where in ("scenario", "options"):
            name = bare
        elif name in fields and name in option_names():  # start: the option for names, the field for points
            where = "options" if isinstance(value, str) or (value and isinstance(value[0], str)) else "scenario"
        if name in fields and where != "options":
            scenario[name] = value
        elif name in option_names() and where != "scenario":
            options[name] = value
        else:
            raise ValueError(
                f"--set {name}: not a scenario field ({', '.join(fields)}) nor an option ({', '.join(option_names())})"
            )
    return scenario, options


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
    for r in rows:
        if r["note"]:  # its time and solves are those of the other starts and the benchmarks
            print(f"{r['algorithm']} case {r['case']}: {r['note']}")
    loaded = sum(sol.from_cache for sol in solutions.values())
    print(f"{loaded} of {len(solutions)} runs loaded from the result cache, {len(solutions) - loaded} solved")
    for path in write_table1(args.out, rows, solutions)[:3]:
        print(f"wrote {path}")
    print(f"wrote {Path(args.out) / 'trajectories'}/<algorithm>-case<k>.npz")
    failures = check_table1(rows)
    if failures:
        print("\nChecks that fail:\n  " + "\n  ".join(failures))
        return 1
    print(f"\nAll checks hold: {CHECKS}.")
    return 0


def cmd_solve(args) -> int:
    fields, values = split_settings(args.set or [])
    scenario = Scenario.from_file(args.scenario).replace(**fields)
    shortcuts = {"strategy": args.strategy, "start": args.start, "robust": False if args.no_robust else None}
    options = solve_options(**{**{k: v for k, v in shortcuts.items() if v is not None}, **values})
    cache = resolve_cache(_cache(args))  # one cache (or none) for every algorithm
    algorithms = list(dict.fromkeys(args.algorithm or ["max-ee"]))
    for algorithm in algorithms:
        t0 = time.perf_counter()
        sol = solve(scenario, algorithm, options=options, cache=cache if cache is not None else False)
        wall = time.perf_counter() - t0
        print(f"{algorithm} on {args.scenario} (N = {scenario.N}, M = {scenario.M}): {run_summary(sol, wall)}")
        for key, value in sol.metrics.summary().items():
            print(f"  {SUMMARY_LABELS[key]:<30} {value:.6g}")
        if np.any(scenario.jammer_radii > 0):  # jammers known within disks (beyond the paper)
            worst = sol.worst_case_metrics.energy_efficiency
            print(
                f"  {'EE, jammers at their worst':<30} {worst:.6g}   "
                f"(kbit/J; radii {', '.join(f'{r:g}' for r in scenario.jammer_radii)} m; "
                f"{'robust design' if options.robust else 'designed for the listed positions'})"
            )
        if args.out:
            out = Path(args.out) if len(algorithms) == 1 else _per_algorithm(Path(args.out), algorithm)
            for path in write_solution(sol, out):
                print(f"  wrote {path}")
    return 0


def run_summary(sol: Solution, wall: float) -> str:
    """How one run went, in words: where it came from, its time, its convex solves, its start.

    A design that is one of its starts returned unchanged (a benchmark, by the guarantee;
    ``sol.solves == 0``) says so (:func:`ueejam.sweeps.run_note`) instead of giving the call's
    time as its own: that time went to the other starts and the benchmarks.
    """
    note = run_note(sol)
    if note:
        where = f"loaded from the cache in {wall:.1f} s" if sol.from_cache else "solved"
        spent = "" if sol.from_cache else f" (the call's {wall:.1f} s went to the other starts and the benchmarks)"
        return f"{where}, {note}{spent}"
    how = (
        f"loaded from the cache in {wall:.1f} s (solved earlier in {sol.wall_time:.1f} s)"
        if sol.from_cache
        else f"solved in {wall:.1f} s"
    )
    return f"{how}, {sol.solves} convex solves, start: {sol.start}, converged: {sol.converged}"


def split_values(text: str) -> list[str]:
    """The comma-separated values of a sweep's ``--set NAME=V1,V2,...``: ``V1``, ``V2``, ... as texts.

    Commas inside brackets, braces or quotes belong to one value, so ``P_m=[0.1, 0.5],[0.2, 0.2]`` is two
    values (two lists) and ``jammers=[[0, 0], [300, 800]]`` one.
    """
    values, depth, quote, current = [], 0, "", ""
    for ch in text:
        if quote:
            quote = "" if ch == quote else quote
        elif ch in "\"'":
            quote = ch
        elif ch in "[{":
            depth += 1
        elif ch in "]}":
            depth -= 1
        elif ch == "," and depth == 0:
            values.append(current.strip())
            current = ""
            continue
        current += ch
    values.append(current.strip())
    return values


def sweep_grid(settings: list[str]) -> dict[str, list[str]]:
    """The ``--set`` of a sweep as ``{NAME: [VALUE texts]}``, each name once; refused with the name if bad."""
    grid: dict[str, list[str]] = {}
    for text in settings:
        name, sep, value = text.partition("=")
        name = name.strip()
        if not sep or not name:
            raise ValueError(f"--set takes NAME=V1,V2,... (a scenario field or an option), got {text!r}")
        if name in grid:
            raise ValueError(f"--set {name}: given twice; give its values once, separated by commas")
        values = split_values(value)
        if any(v == "" for v in values):
            raise ValueError(f"--set {name}: an empty value in {value!r}; separate the values by single commas")
        split_settings([f"{name}={v}" for v in values])  # an unknown name fails here, listing the known ones
        grid[name] = values
    return grid


def _column(setting: str) -> tuple[str, Any]:
    """A swept setting ``NAME=VALUE`` as its table column and value: ``scenario.start`` for a start point."""
    fields, options = split_settings([setting])
    ((name, value),) = (fields or options).items()
    return ("scenario." + name if fields and name in option_names() else name), value


def sweep_designs(
    base: Scenario, grid: dict[str, list[str]], shortcuts: dict[str, Any] | None = None
) -> list[tuple[dict[str, Any], Scenario, SolveOptions]]:
    """Every design of the grid (its cartesian product, the first setting slowest) as (params, scenario, options).

    Each design's scenario and options are built (and so checked) here, before anything is solved;
    a bad value is a ValueError naming the design's settings and the field.
    """
    designs = []
    for values in itertools.product(*grid.values()):
        texts = [f"{name}={value}" for name, value in zip(grid, values)]
        fields, option_values = split_settings(texts)
        try:
            scenario = base.replace(**fields)
            options = solve_options(**{**(shortcuts or {}), **option_values})
        except ValueError as exc:
            raise ValueError(f"design {', '.join(texts)}: {exc}") from None
        designs.append((dict(_column(t) for t in texts), scenario, options))
    return designs


def cmd_sweep(args) -> int:
    base = Scenario.from_file(args.scenario) if args.scenario else paper_case(args.case or 1)
    grid = sweep_grid(args.set or [])
    shortcuts = {"strategy": args.strategy, "start": args.start, "robust": False if args.no_robust else None}
    designs = sweep_designs(base, grid, {k: v for k, v in shortcuts.items() if v is not None})
    algorithms = list(dict.fromkeys(args.algorithm or ALGORITHMS))
    print(f"{len(designs)} design(s) x {len(algorithms)} algorithm(s) = {len(designs) * len(algorithms)} runs")
    groups: dict[SolveOptions, list[int]] = {}  # sweep runs one options for all its scenarios
    for i, (_, _, options) in enumerate(designs):
        groups.setdefault(options, []).append(i)
    rows: list = [None] * len(designs) * len(algorithms)
    sols: list = [None] * len(rows)
    with ProcessPoolExecutor(max_workers=args.workers or os.cpu_count() or 1) as executor:
        for options, members in groups.items():
            part = sweep(
                [(designs[i][0], designs[i][1]) for i in members],
                algorithms,
                executor=executor,
                cache=_cache(args),
                progress=sys.stderr.isatty(),
                options=options,
                return_solutions=True,
            )
            for k, (row, sol) in enumerate(zip(part.rows, part.solutions)):
                at = members[k // len(algorithms)] * len(algorithms) + k % len(algorithms)
                rows[at], sols[at] = row, sol
    parsed = {name: [_column(f"{name}={v}")[1] for v in values] for name, values in grid.items()}
    written = write_sweep(args.out, SweepResult(rows, sols), grid=parsed, base=base)
    for i, row in enumerate(rows):
        params = ", ".join(f"{k}={v}" for k, v in designs[i // len(algorithms)][0].items()) or "base"
        if row["status"] != "optimal":
            print(f"{i:3d} {params} {row['algorithm']}: {row['status']}: {row['message']}")
            continue
        how = row["note"] or f"{row['solves']} convex solves"
        print(f"{i:3d} {params} {row['algorithm']}: EE {row['energy_efficiency']:.6g} kbit/J, {how}")
    print(f"wrote {written[0]}\nwrote {written[1]}")
    print(f"wrote {len(written) - 2} solution files in {Path(args.out) / 'trajectories'}")
    failed = sum(r["status"] != "optimal" for r in rows)
    if failed:
        print(f"{failed} of {len(rows)} runs failed (status and message in the CSV)")
    return 1 if failed else 0


def _per_algorithm(path: Path, algorithm: str) -> Path:
    """``runs/x.npz`` -> ``runs/x-max-ee`` (the files of one algorithm of several)."""
    stem = path.with_suffix("") if path.suffix in (".npz", ".json") else path
    return stem.with_name(f"{stem.name}-{algorithm}")


def cmd_scenario(args) -> int:
    s = paper_case(args.case)
    lines = [f"# Table I case {args.case} (Wu, Yang, Guan, Wu 2021, Section IV); units: SI"]
    for key, value in s.to_dict().items():
        if value is None:
            continue
        lines.append(f"{key} = {value!r}")
    print("\n".join(lines))
    return 0


def cmd_homework(args) -> int:
    from .paper.homework import make_assignment

    out = Path(args.out)
    zip_path = make_assignment([Path(p) for p in args.notebooks], out, args.requirements)
    print(f"wrote {out / 'student'} (the student notebooks) and {zip_path} (the autograder)")
    print(f"grade a submission: mkdir -p results && otter run -a {zip_path} -o results SUBMISSION.ipynb")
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

    p = sub.add_parser(
        "solve",
        help="solve a scenario file (with --set overrides) by one or more algorithms; write the records",
        description="Solve the scenario of a TOML or JSON file, with fields and options changed by --set, by "
        "each algorithm given; print the metrics (and where each result came from) and, with --out, write "
        "each solution as FILE.npz (t, q with the start point, v, a, rate_bps, power_w) and FILE.json "
        "(scenario, options, metrics): ueejam.read_solution reads them back.",
    )
    p.add_argument("scenario", help="scenario file (.toml or .json); see `python -m ueejam scenario`")
    p.add_argument(
        "--algorithm", choices=ALGORITHMS, nargs="+", metavar="ALG", help=f"one or more of {', '.join(ALGORITHMS)}"
    )
    p.add_argument(
        "--set",
        action="append",
        metavar="NAME=VALUE",
        help="change a scenario field or an option of ueejam.solve, e.g. --set dt=1 --set start=straight "
        "--set 'jammers=[[0, 0], [300, 800]]' (repeatable; VALUE is read as TOML)",
    )
    p.add_argument("--strategy", choices=STRATEGIES, default=None, help="the option strategy (as --set strategy=)")
    p.add_argument("--start", choices=("auto", *NAMED_STARTS), default=None, help="the option start (as --set start=)")
    p.add_argument(
        "--out",
        metavar="FILE",
        help="write FILE.npz and FILE.json (with several algorithms FILE-<algorithm>.npz and .json)",
    )
    p.add_argument(
        "--no-robust",
        action="store_true",
        help="with jammer_radius > 0, design for the listed jammer positions (the paper's design)",
    )
    _add_cache_args(p)
    p.set_defaults(func=cmd_solve)

    p = sub.add_parser(
        "sweep",
        help="a grid of designs (--set NAME=V1,V2,...) by one or more algorithms; one CSV and every trajectory",
        description="Solve every design of a grid: the cartesian product of the values of every --set "
        "(NAME=V1,V2,...; one value is a fixed setting), each changing the base scenario (--case or "
        "--scenario) or an option of ueejam.solve, by each algorithm given (default all three). Writes "
        "DIR/sweep.csv (one row per design and algorithm: the settings, the metrics, how it was solved, "
        "the file of its solution), DIR/sweep.json (the grid, the base scenario, the versions of ueejam "
        "and the solvers, the unit of every column) and DIR/trajectories/<row>-<algorithm>.npz and .json "
        "(ueejam.read_solution reads them). Every design is checked before anything is solved.",
    )
    where = p.add_mutually_exclusive_group()
    where.add_argument("--case", type=int, choices=tuple(PAPER_CASES), help="the base scenario: a Table I case")
    where.add_argument("--scenario", metavar="FILE", help="the base scenario: a file (.toml or .json)")
    p.add_argument(
        "--set",
        action="append",
        metavar="NAME=V1,V2,...",
        help="sweep a scenario field or an option over comma-separated values (each read as TOML), e.g. "
        "--set P_m=0.05,0.1,0.2 --set dt=1 --set start=straight,auto (repeatable; one value: a fixed setting)",
    )
    p.add_argument(
        "--algorithm", choices=ALGORITHMS, nargs="+", metavar="ALG", help=f"one or more of {', '.join(ALGORITHMS)}"
    )
    p.add_argument("--strategy", choices=STRATEGIES, default=None, help="the option strategy (as --set strategy=)")
    p.add_argument("--start", choices=("auto", *NAMED_STARTS), default=None, help="the option start (as --set start=)")
    p.add_argument(
        "--no-robust",
        action="store_true",
        help="with jammer_radius > 0, design for the listed jammer positions (the paper's design)",
    )
    p.add_argument(
        "--out", required=True, metavar="DIR", help="output directory (sweep.csv, sweep.json, trajectories/)"
    )
    p.add_argument("--workers", type=positive_int, default=None, help="parallel processes (default: all cores)")
    _add_cache_args(p)
    p.set_defaults(func=cmd_sweep)

    p = sub.add_parser("scenario", help="print a Table I case as a TOML scenario file")
    p.add_argument("case", type=int, choices=tuple(PAPER_CASES))
    p.set_defaults(func=cmd_scenario)

    p = sub.add_parser(
        "homework",
        help="an otter-grader assignment from notebooks: student notebooks and an autograder",
        description="Write DIR/student/*.ipynb (each notebook without its solutions, with its exercises' "
        "public checks) and DIR/autograder.zip (otter-grader's autograder, the checks' hidden cases "
        "included); grade a submission with `otter run -a DIR/autograder.zip SUBMISSION.ipynb`.",
    )
    p.add_argument("notebooks", nargs="+", metavar="NOTEBOOK", help="notebooks with check cells (tag check)")
    p.add_argument("--out", default="homework", metavar="DIR", help="output directory (default homework)")
    p.add_argument(
        "--requirements", metavar="FILE", help="pip requirements for otter's grading image (not for otter run)"
    )
    p.set_defaults(func=cmd_homework)

    from .classroom.server import add_commands as add_classroom_commands

    add_classroom_commands(sub, int_at_least)

    args = parser.parse_args(argv)
    try:
        return args.func(args)
    except (ValueError, OSError, RuntimeError) as exc:  # bad input, files, and solver failures (with status)
        print(f"error: {exc}", file=sys.stderr)
        return 2

"""``python -m benchmarks {solver,compile,explorer,robust,channel,rotary,classroom,arrivals}``: ueejam's benchmarks.

Run from the root of the repository.

- solver: Table I's 12 runs, our strategy against the straightforward one (:mod:`benchmarks.solver`)
- compile: where a cold solve's time goes (Clarabel, cvxpy's compilation, the rest), Table I from the CLI and
  the explorer's re-solve, this tree against a base tree in one run (:mod:`benchmarks.compile`)
- explorer: the classroom explorer's re-solve after small changes
- robust: a robust Max-EE solve (jammers within disks) against today's; with --channel, under a LoS/NLoS channel
  against free space
- channel: a LoS/NLoS Max-EE solve of a Table I case against the free-space one (:mod:`benchmarks.channel`)
- rotary: a rotary-wing Max-EE solve of each Table I case against the fixed-wing one (:mod:`benchmarks.rotary`)
- classroom: a class of students in headless Chromium against a classroom server (:mod:`benchmarks.classroom`),
  or against a JupyterHub with a server per student (``--server hub``, :mod:`benchmarks.hub`)
- arrivals: a class opening the link at the same moment, the CPU of each arrival by part (:mod:`benchmarks.arrivals`)

Each prints the host gauge first (:mod:`benchmarks.host`).
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

from ueejam.channel import CHANNELS, FREE_SPACE
from ueejam.classroom.records import BEHAVIOURS
from ueejam.classroom.server import SPARES
from ueejam.cli import int_at_least, positive_int
from ueejam.scenario import PAPER_CASES

from .host import gauge_line, with_provenance


def _solver(args) -> int:
    from .solver import run_bench

    return run_bench(jobs=args.jobs, large=not args.skip_large)


def _compile(args) -> int:
    from .compile import RECORD, run_bench_compile

    record = None if args.record is None else (Path(args.record) if args.record else RECORD)
    return run_bench_compile(args.base, jobs=args.jobs, changes=args.changes, repeat=args.repeat, record=record)


def _explorer(args) -> int:
    from .solver import bench_explorer

    bench_explorer(changes=args.changes, dt=args.dt)
    return 0


def _robust(args) -> int:
    from .solver import run_bench_robust

    return run_bench_robust(case=args.case, radius=args.radius, channel=args.channel, dt=args.dt)


def _channel(args) -> int:
    from .channel import run_bench_channel

    return run_bench_channel(case=args.case, channel=args.channel, every=args.all)


def _rotary(args) -> int:
    from .rotary import run_bench_rotary

    return run_bench_rotary(cases=tuple(args.case or PAPER_CASES), dt=args.dt)


def _arrivals(args) -> int:
    from .arrivals import bench_arrivals

    bench_arrivals(students=args.students, profile=args.profile)
    return 0


def _classroom(args) -> int:
    from ueejam.classroom.records import save_record

    from .classroom import RECORDS, SERVERS
    from .hub import HUB_RECORDS, save_comparison

    servers = SERVERS if args.server == "both" else (args.server,)
    records = [_classroom_runs(args, server) for server in servers]
    if args.record is not None:
        records = [with_provenance(r) for r in records]  # the versions and units, in every record kept
        if args.server == "classroom":
            path = Path(args.record) if args.record else RECORDS
            save_record(records[0], path)
        else:  # the hub's runs, beside the class server's of the same command when both ran
            path = Path(args.record) if args.record else HUB_RECORDS
            save_comparison(records, path)
        print(f"recorded in {path}")
    return 1 if any(r["errors"] for r in records) else 0


def _classroom_runs(args, server: str) -> dict:
    """``args.repeat`` runs of the class on ``server``, as one record."""
    from .classroom import bench_classroom, record_of

    outs = []
    for run in range(args.repeat):
        if args.repeat > 1 or args.server == "both":
            print(f"\n{server}: run {run + 1} of {args.repeat}")
        try:
            outs.append(
                bench_classroom(
                    students=args.students,
                    minutes=args.minutes,
                    seed=args.seed,
                    invalid=args.invalid,
                    slots=args.slots,
                    behaviour=args.behaviour,
                    spares=args.spares,
                    server=server,
                    prestart=not args.hub_cold,
                )
            )
        except BaseException:
            if outs:  # the runs before it are shown, never recorded: a record holds every run it was asked for
                kept = "; nothing recorded" if args.record is not None else ""
                print(f"\nrun {run + 1} of {args.repeat} failed{kept}. The runs before it (p95 of each run, s):")
                _print_runs(record_of(outs, args.minutes, args.seed, args.invalid))
            raise
    record = record_of(outs, args.minutes, args.seed, args.invalid)
    if args.repeat > 1:
        print(f"\n{args.repeat} runs of {args.students} students on {server} (p95 of each run, s):")
        _print_runs(record)
    return record


def _print_runs(record: dict) -> None:
    """Each run's p95s and the errors of a :func:`~benchmarks.classroom.record_of` record."""
    for name, label in (
        ("first", "time to first figure"),
        ("first_page", "  by the page's clock"),
        ("update", "change to updated figure"),
        ("update_page", "  by the page's clock"),
    ):
        print(f"  {label:<26} " + ", ".join(f"{r[name]['p95']:.2f}" for r in record["runs"]))
    print("  host gauge's loop (s)      " + ", ".join(f"{r['host_loop_s']:.2f}" for r in record["runs"]))
    print("  steal                      " + ", ".join(f"{r['steal']:.1%}" for r in record["runs"]))
    print("  console errors             " + ", ".join(str(r["console_errors"]) for r in record["runs"]))
    print(f"  errors                     {record['errors']}; the median run is run {record['median_run'] + 1}")


def parser() -> argparse.ArgumentParser:
    """The command line of ``python -m benchmarks``."""
    from ueejam.classroom.explorer import DT_CHOICES, LIVE_DT

    from .channel import DEFAULT_CHANNEL

    top = argparse.ArgumentParser(
        prog="python -m benchmarks", description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter
    )
    sub = top.add_subparsers(dest="command", required=True)
    p = sub.add_parser("solver", help="time Table I: our strategy against the straightforward one")
    p.add_argument("--jobs", type=positive_int, default=None, help="parallel processes for ours (default: all cores)")
    p.add_argument("--skip-large", action="store_true", help="skip the N = 400, M = 3 per-run figures")
    p.set_defaults(func=_solver)

    p = sub.add_parser("compile", help="a cold solve's time in parts, Table I and the explorer: this tree vs a base")
    p.add_argument("--base", required=True, help="a worktree of the commit to compare against (e.g. 93138c5)")
    p.add_argument("--jobs", type=positive_int, default=1, help="processes of the Table I run (default 1)")
    p.add_argument("--changes", type=positive_int, default=12, help="the explorer's small changes (default 12)")
    p.add_argument("--repeat", type=positive_int, default=3, help="cold solves of each case and tree (default 3)")
    p.add_argument(
        "--record",
        nargs="?",
        const="",
        default=None,
        metavar="PATH",
        help="keep the figures in PATH (default: benchmarks/results/compile-bench.json, which the book shows)",
    )
    p.set_defaults(func=_compile)

    p = sub.add_parser("explorer", help="time the classroom explorer's re-solve after small changes")
    p.add_argument("--changes", type=positive_int, default=12, help="number of small changes (default 12)")
    p.add_argument(
        "--dt",
        type=float,
        choices=[dt for _, dt in DT_CHOICES],
        default=LIVE_DT,
        help=f"slot length in s (default {LIVE_DT:g})",
    )
    p.set_defaults(func=_explorer)

    p = sub.add_parser("robust", help="time a robust Max-EE solve (jammers in disks) against today's")
    p.add_argument("--case", type=int, choices=tuple(PAPER_CASES), default=3, help="Table I case (default 3)")
    p.add_argument("--radius", type=float, default=100.0, help="radius of every jammer's disk in m (default 100)")
    p.add_argument(
        "--channel", default=None, help="a LoS/NLoS channel: the robust design under it against free space's"
    )
    p.add_argument("--dt", type=float, default=None, help="slot length in s (default: the case's)")
    p.set_defaults(func=_robust)

    p = sub.add_parser("channel", help="time a LoS/NLoS Max-EE solve against the free-space one")
    p.add_argument("--case", type=int, choices=tuple(PAPER_CASES), default=4, help="Table I case (default 4)")
    los = [c for c in CHANNELS if c != FREE_SPACE]
    p.add_argument("--channel", choices=los, default=DEFAULT_CHANNEL, help=f"LoS/NLoS (default {DEFAULT_CHANNEL})")
    p.add_argument("--all", action="store_true", help="also compare EEs in every case and environment")
    p.set_defaults(func=_channel)

    p = sub.add_parser("rotary", help="time a rotary-wing Max-EE solve against the fixed-wing one")
    p.add_argument(
        "--case", type=int, choices=tuple(PAPER_CASES), action="append", help="Table I case (repeatable; default all)"
    )
    p.add_argument("--dt", type=float, default=2.0, help="slot length in s (default 2)")
    p.set_defaults(func=_rotary)

    p = sub.add_parser("arrivals", help="a class opening the link at once: the CPU of each arriving student, by part")
    p.add_argument("--students", type=positive_int, default=8, help="students opening at once (default 8)")
    p.add_argument("--profile", action="store_true", help="sample Voila's process with py-spy meanwhile")
    p.set_defaults(func=_arrivals)

    p = sub.add_parser("classroom", help="load test: students in headless Chromium against a classroom server")
    p.add_argument("--students", type=positive_int, default=30, help="simulated students (default 30)")
    p.add_argument("--minutes", type=float, default=3.0, help="length of the run (default 3)")
    p.add_argument("--seed", type=int, default=0, help="seed of the arrivals and changes (default 0)")
    p.add_argument("--invalid", type=int, default=0, help="students who first try an invalid T (default 0)")
    p.add_argument(
        "--behaviour",
        choices=BEHAVIOURS,
        default="steady",
        help="steady: each student opens one page and keeps it (default); real: each also reloads once at a "
        "random time, a tenth open a second tab, and a tenth arrive two minutes late",
    )
    p.add_argument(
        "--spares",
        type=int_at_least(0),
        default=SPARES,
        help=f"kernels the server keeps ready once the class has started (default {SPARES}, refilled as pages "
        "take them; 0: none, each page past the pool starts a kernel of its own, on demand)",
    )
    p.add_argument("--slots", type=positive_int, default=None, help="solves at a time (default: one per CPU core)")
    p.add_argument(
        "--server",
        choices=("classroom", "hub", "both"),
        default="classroom",
        help="classroom: python -m ueejam classroom (default); hub: a JupyterHub with a server per student "
        "(deploy/jupyterhub_config.py; pip install -r deploy/requirements-hub.txt); both: the two, one after "
        "the other, recorded side by side",
    )
    p.add_argument(
        "--hub-cold",
        action="store_true",
        help="on the hub, no pre-start: each student's server spawns at their login (default: the lecturer starts "
        "every server before the class, python -m ueejam.classroom.hub --prestart, as the class server its kernels)",
    )
    p.add_argument(
        "--repeat",
        type=positive_int,
        default=1,
        help="runs of the same class, one after the other (default 1): a shared machine's noise shows as their spread",
    )
    p.add_argument(
        "--record",
        nargs="?",
        const="",
        default=None,
        metavar="PATH",
        help="keep the run's figures in PATH (default: benchmarks/results/classroom-bench.json, which the book "
        "shows; with --server hub or both, benchmarks/results/hub-bench.json)",
    )
    p.set_defaults(func=_classroom)
    return top


def main(argv: list[str] | None = None) -> int:
    args = parser().parse_args(argv)
    print(gauge_line(), flush=True)
    try:
        return args.func(args)
    except (ValueError, OSError, RuntimeError) as exc:
        print(f"error: {exc}", file=sys.stderr)
        return 2


if __name__ == "__main__":
    sys.exit(main())

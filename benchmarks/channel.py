"""``python -m benchmarks channel``: a LoS/NLoS Max-EE solve against the free-space one, side by side.

Both run :func:`ueejam.solve` with its defaults (benchmarks for the guarantee included)
on one Table I case, with no result cache. ``--all`` also compares, in every case and
environment, the design for the channel (:func:`ueejam.algorithms.design_max_ee`) with the free-space
design evaluated under it.
Speed is measured here, not in the tests: the figures vary with the machine's load.
"""

from __future__ import annotations

import time

from ueejam.algorithms import design_max_ee, solve
from ueejam.channel import CHANNELS, FREE_SPACE
from ueejam.model import evaluate
from ueejam.scenario import PAPER_CASES, paper_case

#: The LoS/NLoS environment of the chapter and the default of the benchmark.
DEFAULT_CHANNEL = "al-hourani-urban"


def _timed(scenario):
    t0 = time.perf_counter()
    sol = solve(scenario, "max-ee")
    return sol, time.perf_counter() - t0


def compare(case: int, channel: str, free=None) -> dict:
    """The Max-EE design for ``channel`` against the free-space design, both evaluated under ``channel``.

    The EEs are Table I's (``table1_*``: the objective (24), 1/dt times the physical EE).
    """
    free = free or solve(paper_case(case), "max-ee")
    s = paper_case(case, channel=channel)
    sol = design_max_ee(s, free)
    under = evaluate(s, free.q, free.v, free.a)
    return dict(
        case=case,
        channel=channel,
        table1_ee_channel=sol.metrics.table1_energy_efficiency,
        table1_ee_free_under_channel=under.table1_energy_efficiency,
        feasible=max(sol.metrics.max_residual, under.max_residual) <= 1e-6,
    )


def run_bench_channel(case: int = 4, channel: str = DEFAULT_CHANNEL, every: bool = False) -> int:
    """Print the timings (and with ``every`` the EE comparison of every case and environment); 0 if the targets hold."""
    if channel == FREE_SPACE or channel not in CHANNELS:
        raise ValueError(
            f"channel must be a LoS/NLoS channel, one of "
            f"{', '.join(repr(c) for c in CHANNELS if c != FREE_SPACE)}; got {channel!r}"
        )
    free, t_free = _timed(paper_case(case))
    los, t_los = _timed(paper_case(case, channel=channel))
    print(f"Table I case {case} (N = {los.scenario.N}, M = {los.scenario.M}), Max EE with its defaults, no cache\n")
    print(f"{'channel':<24} {'wall (s)':>9} {'solves':>7} {'solver (s)':>11} {'Table I EE':>12} {'converged':>10}")
    for name, sol, wall in ((FREE_SPACE, free, t_free), (channel, los, t_los)):
        print(
            f"{name:<24} {wall:>9.1f} {sol.total_solves:>7} {sol.total_solver_time:>11.1f} "
            f"{sol.metrics.table1_energy_efficiency:>12.4f} {sol.converged!s:>10}"
        )
    ratio = t_los / t_free
    ok = ratio <= 3.0
    print(f"\nwall-time ratio {channel} / free-space: {ratio:.2f} (target <= 3: {ok})")
    if every:
        print(f"\n{'case':>4} {'channel':<24} {'EE, design for it':>18} {'EE, free-space design':>22} {'feasible':>9}")
        for k in PAPER_CASES:
            free_k = free if k == case else solve(paper_case(k), "max-ee")
            for name in (c for c in CHANNELS if c != FREE_SPACE):
                r = compare(k, name, free_k)
                good = r["table1_ee_channel"] >= r["table1_ee_free_under_channel"] and r["feasible"]
                ok = ok and good
                print(
                    f"{k:>4} {name:<24} {r['table1_ee_channel']:>18.4f} {r['table1_ee_free_under_channel']:>22.4f} "
                    f"{r['feasible']!s:>9}" + ("" if good else "  <- below the free-space design"),
                    flush=True,
                )
    return 0 if ok else 1

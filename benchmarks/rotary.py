"""``python -m benchmarks rotary``: a rotary-wing Max-EE solve against the fixed-wing one, side by side.

Both run :func:`ueejam.solve` with its defaults (benchmarks for the guarantee included) on
one Table I case at the same slots, with no result cache; the target is a rotary-wing
wall time of at most twice the fixed-wing one. Speed is measured here, not in the tests:
the figures vary with the machine's load.
"""

from __future__ import annotations

import time

from ueejam.algorithms import solve
from ueejam.scenario import paper_case

#: The done-when target of issue 25: rotary-wing wall time / fixed-wing wall time.
TARGET_RATIO = 2.0


def _timed(scenario):
    t0 = time.perf_counter()
    sol = solve(scenario, "max-ee")
    return sol, time.perf_counter() - t0


def run_bench_rotary(cases: tuple[int, ...] = (1, 2, 3, 4), dt: float = 2.0) -> int:
    """Print the timings of each case for both aircraft; 0 if every ratio is within :data:`TARGET_RATIO`."""
    print(f"Max EE with its defaults, dt = {dt:g} s, no cache\n")
    print(
        f"{'case':>4} {'aircraft':<12} {'wall (s)':>9} {'solves':>7} {'solver (s)':>11} "
        f"{'EE dt*sum R/E (kbit/J)':>23} {'converged':>10}"
    )
    ok = True
    for case in cases:
        walls = {}
        for aircraft in ("fixed-wing", "rotary-wing"):
            sol, wall = _timed(paper_case(case, dt=dt, aircraft=aircraft))
            walls[aircraft] = wall
            print(
                f"{case:>4} {aircraft:<12} {wall:>9.2f} {sol.total_solves:>7} {sol.total_solver_time:>11.2f} "
                f"{sol.metrics.energy_efficiency:>23.4f} {sol.converged!s:>10}",
                flush=True,
            )
        ratio = walls["rotary-wing"] / walls["fixed-wing"]
        ok = ok and ratio <= TARGET_RATIO
        verdict = ratio <= TARGET_RATIO
        print(f"{'':>4} wall-time ratio rotary / fixed: {ratio:.2f} (target <= {TARGET_RATIO:g}: {verdict})")
    return 0 if ok else 1

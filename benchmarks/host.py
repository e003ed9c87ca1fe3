"""The host gauge: how fast this machine was when a benchmark ran."""

from __future__ import annotations

import time

#: Rounds of the gauge's loop (10^7: about half a second on a quick day here).
GAUGE_LOOP = 10_000_000


def host_loop_s(n: int = GAUGE_LOOP) -> float:
    """Seconds this process takes for ``n`` rounds of a fixed pure-Python loop (the host's speed gauge)."""
    t0 = time.perf_counter()
    s = 0
    for i in range(n):
        s += i * i
    return time.perf_counter() - t0


def steal_share(before, after) -> float:
    """The share of all CPU time between two ``psutil.cpu_times()`` readings that the machine's
    hypervisor gave to others (steal); 0 where the kernel reports no steal."""
    total = sum(after) - sum(before)
    return (getattr(after, "steal", 0.0) - getattr(before, "steal", 0.0)) / total if total > 0 else 0.0


def gauge_line(n: int = GAUGE_LOOP) -> str:
    """The gauge, timed now, as the line every benchmark prints first."""
    return f"host gauge: {n:.0e} rounds of a Python loop in {host_loop_s(n):.2f} s"

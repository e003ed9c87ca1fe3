"""The host gauge: how fast this machine was when a benchmark ran; what every ``--record`` carries."""

from __future__ import annotations

import time
from collections.abc import Mapping
from typing import Any

from ueejam.provenance import provenance

#: Rounds of the gauge's loop (10^7; its time on this machine is every record's ``host_loop_s``).
GAUGE_LOOP = 10_000_000
#: Units of a benchmark record's figures by the ending of their names, the benchmarks' convention.
UNIT_SUFFIXES = {"_s": "s", "_mb": "MB", "_gb": "GB"}
#: Units of the figures named otherwise: the classroom bench's time statistics (median, p95, worst, n of
#: seconds), shares, counts.
NAMED_UNITS = {
    **dict.fromkeys(
        ("first", "update", "update_settled", "update_kernel", "first_page", "update_page", "connected_page")
        + ("html_page", "first_reload", "first_arrival", "start_lag", "seen_lag"),
        "s",
    ),
    **dict.fromkeys(("steal", "hit_rate", "table1_largest_difference"), "1"),
    **dict.fromkeys(("students", "errors", "hits", "misses", "figures_reused", "figures_drawn", "reloads"), "1"),
    **dict.fromkeys(("tabs", "kernels_left", "servers_left", "spares", "slots", "jobs", "repeat", "invalid"), "1"),
    "cpu_per_student": "CPU-s per student-minute",
    "minutes": "min",
}


def record_units(record: Mapping[str, Any]) -> dict[str, str | None]:
    """The unit of each figure of a benchmark record (None for labels, dates and parts of their own)."""
    out: dict[str, str | None] = {}
    for key in record:
        unit = NAMED_UNITS.get(key)
        for suffix, by_suffix in UNIT_SUFFIXES.items():
            if unit is None and key.endswith(suffix):
                unit = by_suffix
        out[key] = unit
    return out


def with_provenance(record: Mapping[str, Any]) -> dict[str, Any]:
    """``record`` with :func:`ueejam.provenance.provenance`: the versions of ueejam and the solvers, and its units."""
    return {**record, **provenance(record_units(record))}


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

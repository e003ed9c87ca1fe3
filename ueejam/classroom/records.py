"""The classroom bench's recorded runs, as the book and a lecturer read them.

``python -m benchmarks classroom --record`` (``benchmarks/classroom.py``, in the
repository) keeps its measurements in its ``RECORDS`` file and passes that path here;
the book's explorer page reads them (:data:`RECORDS`, the file by its name), and
:func:`class_needs` scales one of them to another class size. The package does not know
where the repository is: the caller passes a path, or sets
:data:`ueejam.paper.booktools.BENCH_RESULTS_ENV` (the book's build and the tests do).
"""

from __future__ import annotations

import json
from pathlib import Path

from ..paper.booktools import BenchResult

#: The classroom bench's records (one per class size, behaviour and spare kernels) by their file name,
#: found in ``$UEEJAM_BENCH_RESULTS`` (the repository's benchmarks/results/, not in the wheel) when read.
RECORDS = BenchResult("classroom-bench.json")
#: Kernels started beyond one per student (a reload takes a fresh kernel).
SPARE_KERNELS = 2
#: How the bench's students behave: "steady" (each opens one page and keeps it) or "real" (they
#: also reload, open second tabs and arrive late); a record says which.
BEHAVIOURS = ("steady", "real")


def _record_key(record: dict) -> tuple[int, int, int]:
    spares = record.get("spares")
    return record["students"], BEHAVIOURS.index(record["behaviour"]), 1 if spares is None else -spares


def save_record(record: dict, path: str | Path) -> None:
    """Add ``record`` to the records at ``path``, replacing the one of the same class size, behaviour and
    spare kernels (``spares``, the server's kernels kept ready: 0, on demand)."""
    path = Path(path)
    key = _record_key(record)
    records = [r for r in load_records(path) if _record_key(r) != key] if path.is_file() else []
    records = sorted([*records, record], key=_record_key)
    path.write_text(json.dumps(records, indent=1) + "\n")


def load_records(path: str | Path = RECORDS) -> list[dict]:
    """The recorded runs at ``path``, smallest class first, steady before real, the most spare kernels
    first (a record without a ``behaviour``, from before the behaviours, is "steady"; one without
    ``spares``, from before the pool was refilled, has ``spares`` None)."""
    records = [{"behaviour": "steady", "spares": None, **r} for r in json.loads(Path(path).read_text())]
    return sorted(records, key=_record_key)


def class_needs(record: dict, students: int, spare: int = SPARE_KERNELS) -> dict:
    """What a class of ``students`` would need, scaled per student from one recorded run.

    Memory is one kernel's resident size (the median kernel of the run) per student and
    spare; the proportional size (shared pages counted once, as on one machine) gives the
    lower figure. CPU is the run's server CPU-seconds per student-minute, as cores busy on
    average; a re-solve wants one core while it runs (its time: ``python -m benchmarks explorer``).

    Returns
    -------
    dict
        ``kernels``, ``memory_gb`` (resident), ``memory_pss_gb`` (proportional) and ``cores`` (average busy).
    """
    if isinstance(students, bool) or not isinstance(students, int) or students < 1:
        raise ValueError(f"students must be an integer >= 1, got {students!r}")
    kernels = students + spare
    pss_per_kernel = record["pss_gb"] / (record["students"] + spare)
    return dict(
        kernels=kernels,
        memory_gb=kernels * record["kernel_rss_mb"] / 1e3,
        memory_pss_gb=kernels * pss_per_kernel,
        cores=students * record["cpu_per_student"] / 60,
    )

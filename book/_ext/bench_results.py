"""Sphinx extension: the notebooks read the benchmarks' recorded runs from this repository.

The package names the records the book shows (``ueejam.paper.booktools.BenchResult``) without
knowing where the repository is; this sets ``$UEEJAM_BENCH_RESULTS``
(``ueejam.paper.booktools.BENCH_RESULTS_ENV``) to its ``benchmarks/results/`` for the build, whose
notebook kernels inherit it. A value already set (another record directory) is kept.
"""

from __future__ import annotations

import os
from pathlib import Path

from ueejam.paper.booktools import BENCH_RESULTS_ENV

#: The repository's recorded benchmark runs.
RESULTS = Path(__file__).resolve().parents[2] / "benchmarks" / "results"


def setup(app):
    os.environ.setdefault(BENCH_RESULTS_ENV, str(RESULTS))
    return {"parallel_read_safe": True, "parallel_write_safe": True}

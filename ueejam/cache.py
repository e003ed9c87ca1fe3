"""A persistent on-disk cache of solutions, built on joblib.Memory.

A result is keyed by the design scenario (every field), the algorithm, the options of
:func:`ueejam.solve`, and :func:`code_version` (a hash of the library's own source and
the versions of cvxpy, Clarabel and numpy), so a change to the code never serves a stale
result. joblib recomputes an entry that fails to load, so a damaged file costs a
solve, not a crash.

"Max EE without jamming" is keyed by the scenario without its jammers: cases 2-4 of
Table I share one design and one solve, and each is evaluated under its own jammers.
"""

from __future__ import annotations

import dataclasses
import hashlib
import os
import warnings
from importlib import metadata
from pathlib import Path

import joblib

from . import model
from .algorithms import Solution, solve
from .scenario import Scenario

_CODE_VERSION: str | None = None


def code_version() -> str:
    """A hash of the ueejam sources and the numerical libraries' versions."""
    global _CODE_VERSION
    if _CODE_VERSION is None:
        h = hashlib.sha256()
        for path in sorted(Path(__file__).parent.glob("*.py")):
            h.update(path.name.encode())
            h.update(path.read_bytes())
        for dist in ("cvxpy", "clarabel", "numpy"):
            h.update(f"{dist}=={metadata.version(dist)}".encode())
        _CODE_VERSION = h.hexdigest()[:16]
    return _CODE_VERSION


def default_directory() -> Path:
    """``$UEEJAM_CACHE_DIR``, else ``~/.cache/ueejam``."""
    return Path(os.environ.get("UEEJAM_CACHE_DIR") or Path.home() / ".cache" / "ueejam")


def _compute(design: dict, algorithm: str, options: dict, code: str, cache_dir: str) -> Solution:
    """The cached function: solve the design scenario (``code`` only keys the entry)."""
    scenario = Scenario.from_dict(design)
    if algorithm == "max-ee" and options.get("guarantee", True):
        # the benchmarks as solve() would run them: same options, a named start or "auto"
        bench = {k: v for k, v in options.items() if k != "guarantee"}
        if not isinstance(bench.get("start", "auto"), str):
            bench["start"] = "auto"
        cache = ResultCache(cache_dir)
        options = {**options, "benchmarks": [cache.solve(scenario, alg, **bench)
                                             for alg in ("max-throughput", "max-ee-no-jamming")]}
    return solve(scenario, algorithm, **options)


class ResultCache:
    """Solutions of :func:`ueejam.solve`, kept on disk between runs and processes.

    Parameters
    ----------
    directory : path, optional
        Where to keep the results (default :func:`default_directory`).

    Examples
    --------
    >>> cache = ResultCache("/tmp/ueejam-cache")          # doctest: +SKIP
    >>> sol = cache.solve(paper_case(1), "max-ee")         # doctest: +SKIP
    """

    def __init__(self, directory: str | Path | None = None):
        self.directory = Path(directory) if directory is not None else default_directory()
        self._memory = joblib.Memory(self.directory, verbose=0)
        self._solve = self._memory.cache(_compute, ignore=["cache_dir"])

    def solve(self, scenario: Scenario, algorithm: str = "max-ee", **options) -> Solution:
        """:func:`ueejam.solve` through the cache (same arguments, except ``callback``).

        For "max-ee" with the guarantee, the benchmark solutions come from the cache too.
        """
        for name in ("callback", "benchmarks"):
            if name in options:
                raise ValueError(f"{name} cannot be used with the result cache")
        design = scenario.without_jammers() if algorithm == "max-ee-no-jamming" else scenario
        with warnings.catch_warnings():
            # joblib warns, then recomputes, when an entry cannot be loaded (a damaged file)
            warnings.filterwarnings("ignore", message=".*Exception while loading results", category=UserWarning)
            sol = self._solve(design.to_dict(), algorithm, options, code_version(), cache_dir=str(self.directory))
        if sol.scenario != scenario:
            sol = dataclasses.replace(sol, scenario=scenario, metrics=model.evaluate(scenario, sol.q, sol.v, sol.a))
        return sol

    def is_cached(self, scenario: Scenario, algorithm: str = "max-ee", **options) -> bool:
        """Whether :meth:`solve` with these arguments would load instead of compute."""
        design = scenario.without_jammers() if algorithm == "max-ee-no-jamming" else scenario
        return self._solve.check_call_in_cache(design.to_dict(), algorithm, options, code_version(),
                                               cache_dir=str(self.directory))

    def clear(self) -> None:
        """Delete every cached result."""
        self._memory.clear(warn=False)

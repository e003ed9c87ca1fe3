"""A persistent on-disk cache of solutions, built on joblib.Memory.

A result is keyed by the design scenario (every field), the algorithm, the options of
:func:`ueejam.solve` as they apply (:func:`ueejam.algorithms.effective_options`), and
:func:`code_version`: a hash of the sources of the modules that determine a solution
(:data:`SOLUTION_MODULES` and the ueejam modules they import) and the versions of cvxpy,
Clarabel, numpy and scipy. Editing those modules keys new entries; editing a figure,
the explorer or the command line does not. An entry that fails to load is solved again,
with one warning line.

"Max EE without jamming" is keyed by the scenario without its jammers: cases 2-4 of
Table I share one design and one solve, and each is evaluated under its own jammers.
"""

from __future__ import annotations

import ast
import hashlib
import os
import warnings
from importlib import metadata
from pathlib import Path

import joblib

from .algorithms import (
    ALGORITHMS,
    BENCHMARKS,
    Solution,
    benchmark_options,
    design_scenario,
    effective_options,
    solve_with,
    with_scenario,
)
from .options import SolveOptions, solve_options
from .scenario import Scenario

#: The modules whose code determines a solution; the sources of these and of every ueejam module they
#: import are hashed into the cache key.
SOLUTION_MODULES = ("scenario", "model", "bounds", "subproblem", "initial", "options", "algorithms", "cache")
#: Libraries whose versions are part of the cache key.
SOLVER_LIBRARIES = ("cvxpy", "clarabel", "numpy", "scipy")

_CODE_VERSION: str | None = None


def _package_imports(path: Path) -> set[str]:
    """The ueejam modules that the module at ``path`` imports (``from .x import``, ``from . import x``)."""
    names = set()
    for node in ast.walk(ast.parse(path.read_text(), str(path))):
        if isinstance(node, ast.ImportFrom) and node.level == 1:
            names.update([node.module.split(".")[0]] if node.module else [a.name for a in node.names])
    return names


def solution_modules(package: Path | None = None) -> list[str]:
    """:data:`SOLUTION_MODULES` and every ueejam module they import, directly or not (sorted)."""
    package = Path(package) if package is not None else Path(__file__).parent
    todo, seen = list(SOLUTION_MODULES), set()
    while todo:
        name = todo.pop()
        if name not in seen and (package / f"{name}.py").exists():
            seen.add(name)
            todo.extend(_package_imports(package / f"{name}.py"))
    return sorted(seen)


def source_hash(package: Path | None = None) -> str:
    """A hash of the sources of :func:`solution_modules` in ``package`` (default: this package)."""
    package = Path(package) if package is not None else Path(__file__).parent
    h = hashlib.sha256()
    for name in solution_modules(package):
        h.update(name.encode())
        h.update((package / f"{name}.py").read_bytes())
    return h.hexdigest()


def solver_versions() -> dict[str, str]:
    """The installed versions of :data:`SOLVER_LIBRARIES` (cvxpy, Clarabel, numpy, scipy) and Python."""
    import platform

    return {**{dist: metadata.version(dist) for dist in SOLVER_LIBRARIES}, "python": platform.python_version()}


def code_version() -> str:
    """:func:`source_hash` with the versions of cvxpy, Clarabel, numpy and scipy (16 hex digits)."""
    global _CODE_VERSION
    if _CODE_VERSION is None:
        h = hashlib.sha256(source_hash().encode())
        for dist, version in solver_versions().items():
            if dist in SOLVER_LIBRARIES:
                h.update(f"{dist}=={version}".encode())
        _CODE_VERSION = h.hexdigest()[:16]
    return _CODE_VERSION


def default_directory() -> Path:
    """``$UEEJAM_CACHE_DIR``, else ``~/.cache/ueejam``."""
    return Path(os.environ.get("UEEJAM_CACHE_DIR") or Path.home() / ".cache" / "ueejam")


def private_directory(path: str | Path) -> Path:
    """``path`` as a directory only this user can write, created (mode 0700) if missing.

    The result cache holds pickles, and loading a pickle can run code: whoever can write
    the cache directory can run code in every process that reads it.

    Raises
    ------
    ValueError
        If ``path`` is not a directory, belongs to another user, or is writable by the
        group or by others.
    """
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    try:
        path.mkdir(mode=0o700)
    except FileExistsError:
        pass
    st = path.stat()
    if not path.is_dir():
        raise ValueError(f"the cache directory {path} is not a directory")
    if st.st_uid != os.getuid():
        raise ValueError(
            f"the cache directory {path} belongs to another user (uid {st.st_uid}); the cache is "
            "pickled, so it must be a directory only this user can write"
        )
    if st.st_mode & 0o022:
        raise ValueError(
            f"the cache directory {path} is writable by others (mode {st.st_mode & 0o777:04o}): the "
            f"cache is pickled, and anyone who can write there can run code in the processes that "
            f"read it; use a directory only this user can write (chmod 700 {path})"
        )
    return path


def _compute(design: dict, algorithm: str, options: SolveOptions, code: str, cache_dir: str) -> Solution:
    """The cached function: solve the design scenario (``code`` only keys the entry)."""
    scenario = Scenario.from_dict(design)
    benchmarks = None
    if algorithm == "max-ee" and options.guarantee:
        cache = ResultCache(cache_dir)
        benchmarks = [cache.solve(scenario, alg, options=benchmark_options(options)) for alg in BENCHMARKS]
    return solve_with(scenario, algorithm, options, benchmarks=benchmarks)


class ResultCache:
    """Solutions of :func:`ueejam.solve`, kept on disk between runs and processes.

    Parameters
    ----------
    directory : path, optional
        Where to keep the results (default :func:`~ueejam.cache.default_directory`); see
        :func:`~ueejam.cache.private_directory` for who may write there.

    Examples
    --------
    >>> cache = ResultCache("/tmp/ueejam-cache")          # doctest: +SKIP
    >>> sol = cache.solve(paper_case(1), "max-ee")         # doctest: +SKIP
    """

    def __init__(self, directory: str | Path | None = None):
        self.directory = private_directory(directory if directory is not None else default_directory())
        self._memory = joblib.Memory(self.directory, verbose=0)
        self._solve = self._memory.cache(_compute, ignore=["cache_dir"])

    def solve(
        self, scenario: Scenario, algorithm: str = "max-ee", *, options: SolveOptions | None = None, **option_values
    ) -> Solution:
        """:func:`ueejam.solve` through the cache (same arguments, except ``benchmarks`` and ``callback``).

        For "max-ee" with the guarantee, the benchmark solutions come from the cache too.
        """
        for name in ("callback", "benchmarks"):
            if name in option_values:
                raise ValueError(f"{name} cannot be used with the result cache")
        key = self._key(scenario, algorithm, solve_options(options, **option_values))
        return with_scenario(self._load_or_compute(key), scenario)

    def _load_or_compute(self, key: tuple) -> Solution:
        """The entry of ``key``, computed first if missing; a damaged one is cleared and computed again."""
        where = dict(cache_dir=str(self.directory))
        entry = self._solve.call_and_shelve(*key, **where)  # computes and stores it if missing
        try:
            return entry.get()
        except Exception as exc:  # a truncated or foreign file: whatever unpickling raises
            reason = (str(exc).splitlines() or [""])[0]
            warnings.warn(
                f"ueejam: damaged cache entry in {self.directory} ({type(exc).__name__}: {reason}); solving again",
                stacklevel=3,
            )
            entry.clear()
            return self._solve(*key, **where)

    @staticmethod
    def _key(scenario: Scenario, algorithm: str, options: SolveOptions) -> tuple:
        if algorithm not in ALGORITHMS:
            raise ValueError(f"unknown algorithm {algorithm!r}; choose one of {', '.join(ALGORITHMS)}")
        design = design_scenario(scenario, algorithm, options)
        return design.to_dict(), algorithm, effective_options(scenario, algorithm, options), code_version()

    def is_cached(
        self, scenario: Scenario, algorithm: str = "max-ee", *, options: SolveOptions | None = None, **option_values
    ) -> bool:
        """Whether :meth:`solve` with these arguments would load instead of compute."""
        key = self._key(scenario, algorithm, solve_options(options, **option_values))
        return self._solve.check_call_in_cache(*key, cache_dir=str(self.directory))

    def clear(self) -> None:
        """Delete every cached result."""
        self._memory.clear(warn=False)

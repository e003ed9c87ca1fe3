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

The caching policy
------------------
One rule for every entry point (:func:`ueejam.solve`, :func:`ueejam.sweep`, Table I and
Fig. 5, the command line), applied by :func:`resolve_cache`: a call keeps and reuses
results on disk when it is given a cache (``cache=ResultCache(...)`` or a directory,
``cache=True`` for :func:`default_directory`, ``--cache DIR`` on the command line) or,
when it is given none, when the environment variable ``UEEJAM_CACHE_DIR`` names a
directory. ``cache=False`` (``--no-cache``) turns it off for one call; leaving
``UEEJAM_CACHE_DIR`` unset (or empty) turns it off everywhere. Without a cache on disk a
sweep still shares computations among its own runs through a temporary cache, deleted
when it returns. A solve with ``callback`` or ``benchmarks`` needs the run itself and is
never cached. Every result says where it came from: ``Solution.from_cache`` is True when
the call loaded it instead of solving (``wall_time`` is then the original solve's), a
sweep row has the column ``from_cache``, and the command line prints it.
"""

from __future__ import annotations

import ast
import dataclasses
import hashlib
import os
import warnings
from collections.abc import Callable, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import joblib

from .algorithms import (
    BENCHMARKS,
    Iteration,
    Solution,
    benchmark_options,
    design_scenario,
    effective_options,
    solve_with,
    with_scenario,
)
from .algorithms import solve as _solve
from .initial import Trajectory
from .objectives import BY_NAME, objective_from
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


#: The environment variable of the caching policy: a directory turns the cache on everywhere.
CACHE_ENV = "UEEJAM_CACHE_DIR"


def default_directory() -> Path:
    """``$UEEJAM_CACHE_DIR``, else ``~/.cache/ueejam``: where ``ResultCache()`` and ``cache=True`` keep results."""
    return Path(os.environ.get(CACHE_ENV) or Path.home() / ".cache" / "ueejam")


def resolve_cache(cache: ResultCache | str | Path | bool | None = None) -> ResultCache | None:
    """The cache a call uses under the caching policy (module docstring); None: no cache on disk.

    Parameters
    ----------
    cache : ResultCache, path, bool or None
        A cache or its directory: that one. True: :func:`default_directory`. False: none.
        None (the default of every entry point): ``$UEEJAM_CACHE_DIR`` if it is set and
        not empty, else none.
    """
    if cache is False:
        return None
    if isinstance(cache, ResultCache):
        return cache
    if cache is True:
        return ResultCache(default_directory())
    if cache is None:
        directory = os.environ.get(CACHE_ENV)
        return ResultCache(directory) if directory else None
    if isinstance(cache, (str, Path)):
        return ResultCache(cache)
    raise ValueError(f"cache must be a ResultCache, a directory, True, False or None, got {cache!r}")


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


def _compute(design: dict, algorithm: Any, options: SolveOptions, code: str, cache_dir: str) -> Solution:
    """The cached function: solve the design scenario (``code`` only keys the entry).

    ``algorithm`` is an algorithm's name or an objective (:mod:`ueejam.objectives`, its
    parameters, e.g. a floor, in the key).
    """
    scenario = Scenario.from_dict(design)
    benchmarks = None
    if algorithm == "max-ee" and options.guarantee:
        cache = ResultCache(cache_dir)
        benchmarks = [cache.solve(scenario, alg, options=benchmark_options(options)) for alg in BENCHMARKS]
    return solve_with(scenario, algorithm, options, benchmarks=benchmarks)


# joblib notes it when hashing a call's arguments took over half a second (a busy machine: the key is a
# scenario's dict, the options and a code hash); the results are correct, and a page would print the note
warnings.filterwarnings("ignore", message="Persisting input arguments took", category=UserWarning)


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
        hit = self._solve.check_call_in_cache(*key, cache_dir=str(self.directory))
        return dataclasses.replace(with_scenario(self._load_or_compute(key), scenario), from_cache=hit)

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
    def _key(scenario: Scenario, algorithm: Any, options: SolveOptions) -> tuple:
        objective = objective_from(algorithm)  # ValueError naming the algorithms and objectives
        key = objective.name if objective.name in BY_NAME else objective  # a name for the paper's three
        design = design_scenario(scenario, objective, options)
        return design.to_dict(), key, effective_options(scenario, objective, options), code_version()

    def is_cached(
        self, scenario: Scenario, algorithm: str = "max-ee", *, options: SolveOptions | None = None, **option_values
    ) -> bool:
        """Whether :meth:`solve` with these arguments would load instead of compute."""
        key = self._key(scenario, algorithm, solve_options(options, **option_values))
        return self._solve.check_call_in_cache(*key, cache_dir=str(self.directory))

    def clear(self) -> None:
        """Delete every cached result."""
        self._memory.clear(warn=False)


def solve(
    scenario: Scenario,
    algorithm: str = "max-ee",
    *,
    options: SolveOptions | None = None,
    benchmarks: Sequence[Solution] | None = None,
    callback: Callable[[Iteration, Trajectory], None] | None = None,
    cache: ResultCache | str | Path | bool | None = None,
    **option_values: Any,
) -> Solution:
    """Design the UAV trajectory with one of the paper's three algorithms, through the cache policy.

    ``ueejam.algorithms.solve`` (every argument, see there and :class:`ueejam.SolveOptions`),
    read from and kept in the result cache that :func:`~ueejam.cache.resolve_cache` gives for ``cache``:
    by default ``$UEEJAM_CACHE_DIR`` when it is set, else no cache (the policy of :mod:`ueejam.cache`).

    Parameters
    ----------
    scenario : Scenario
    algorithm : {"max-ee", "max-throughput", "max-ee-no-jamming"}
    options : SolveOptions, optional
        How to solve (default ``SolveOptions()``).
    benchmarks : sequence of Solution, optional
        Already solved benchmark runs for the guarantee of "max-ee" (not cached).
    callback : callable, optional
        ``callback(iteration, trajectory)`` after every outer iteration (not cached).
    cache : ResultCache, path, bool or None
        See :func:`~ueejam.cache.resolve_cache`; ``False`` always solves.
    **option_values
        Fields of :class:`ueejam.SolveOptions`: ``solve(s, "max-ee", start="straight", mu=1e-4)``.

    Returns
    -------
    Solution
        ``from_cache`` says whether it was loaded instead of solved.

    Raises
    ------
    ValueError
        For an unknown algorithm or option, a bad option value, or a start that does not
        exist for this scenario; before anything is solved.
    SolverError
        If a convex solve does not end "optimal".
    """
    store = resolve_cache(cache) if benchmarks is None and callback is None else None
    if store is None:
        return _solve(scenario, algorithm, options=options, benchmarks=benchmarks, callback=callback, **option_values)
    return store.solve(scenario, algorithm, options=options, **option_values)

"""Sphinx extension: run the book's stale notebooks in parallel before myst-nb reads them.

In the "cache" execution mode, myst-nb executes a notebook when Sphinx reads it, so the
notebooks run one after another, each mostly on one core. Before Sphinx reads anything,
this finds the notebooks it is about to read whose code jupyter-cache holds no result for,
and runs them with jupyter-cache's own parallel executor ("temp-parallel": one process per
core, each notebook in a temporary directory, the book's timeout and allow_errors). myst-nb
then finds each of them in the cache, as after an earlier build.

Nothing else changes: a notebook that fails here has no cached result, so myst-nb executes
it again when it reads it and reports the error as it always does; the notebooks excluded
from execution, and every other execution mode, are left alone.
"""

from __future__ import annotations

import time
from pathlib import Path, PurePosixPath

import nbformat
from jupyter_cache import get_cache
from jupyter_cache.executors import load_executor
from sphinx.util import logging

logger = logging.getLogger(__name__)


def _excluded(path: Path, patterns) -> bool:
    posix = PurePosixPath(path.as_posix())
    return any(posix.match(pattern) for pattern in patterns)


def stale_notebooks(cache, paths: list[Path], patterns=()) -> list[Path]:
    """The notebooks among ``paths`` that are executed (not excluded) and have no result in ``cache``."""
    stale = []
    for path in paths:
        if _excluded(path, patterns):
            continue
        try:
            cache.match_cache_notebook(nbformat.read(path, as_version=4))
        except KeyError:
            stale.append(path)
    return stale


def _execute_stale(app, env, docnames) -> None:
    config = env.mystnb_config
    if config.execution_mode != "cache":
        return
    paths = [Path(env.doc2path(name)) for name in sorted(docnames)]
    cache = get_cache(config.execution_cache_path)
    stale = stale_notebooks(cache, [p for p in paths if p.suffix == ".ipynb"], config.execution_excludepatterns)
    if len(stale) < 2:
        return  # nothing to run side by side: myst-nb runs it as it reads it
    records = [cache.add_nb_to_project(str(path)) for path in stale]
    executor = load_executor("temp-parallel" if config.execution_in_temp else "local-parallel", cache=cache)
    logger.info(f"executing {len(stale)} notebook(s) in parallel before reading them")
    t0 = time.perf_counter()
    result = executor.run_and_cache(
        filter_pks=[r.pk for r in records],
        timeout=config.execution_timeout,
        allow_errors=config.execution_allow_errors,
    )
    failed = [*result.excepted, *result.errored]
    logger.info(
        f"executed {len(result.succeeded)} notebook(s) in {time.perf_counter() - t0:.0f} s"
        + (f"; {len(failed)} failed and run again as they are read: {failed}" if failed else "")
    )


def setup(app):
    app.connect("env-before-read-docs", _execute_stale)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

"""Shared fixtures: short scenarios keep the unit tests fast."""

from __future__ import annotations

import os
from pathlib import Path

import pytest

import ueejam
from ueejam.paper.booktools import BENCH_RESULTS_ENV

# the benchmarks' recorded runs that the book and the classroom read: the repository's, for every test and the
# notebooks' kernels (which inherit the environment), as the book's build sets them (book/_ext/bench_results.py)
os.environ.setdefault(BENCH_RESULTS_ENV, str(Path(__file__).resolve().parents[1] / "benchmarks" / "results"))

#: The marks of the tests left to the full run: they run notebooks or build the book, drive a
#: browser, serve a class or install the wheel, or reproduce the paper at full size.
FULL_RUN_ONLY = ("notebook", "browser", "server", "slow")
#: The notebooks that take longest to run (Figure 5's sweep is about a third of all the
#: notebooks' time), started first, so that both cores stay busy until the last one ends.
LONGEST_FIRST = ("figure5", "modelling-choices", "table1")
#: The fixtures of the book's builds (tests/book_support.py) and the build each needs; the builds start
#: in the background when the notebooks end, if the session has a test that asks for one.
BOOK_FIXTURES = {"built_book": "html", "student_book": "student", "book_pdf": "pdf"}
#: Notebooks run at a time (each in a kernel of its own, one per core of the 2-core machines CI runs on).
NOTEBOOK_WORKERS = 2


def pytest_addoption(parser):
    parser.addoption(
        "--fast",
        action="store_true",
        help=f"the fast tier: leave out the tests marked {', '.join(FULL_RUN_ONLY)} (the full run has them all)",
    )


def pytest_collection_modifyitems(config, items):
    """``--fast`` leaves out the tests of :data:`FULL_RUN_ONLY`; the tests that read an executed notebook
    (fixture ``executed``) or are marked slow run last, in their order, while the notebooks run."""
    if config.getoption("--fast"):
        kept, left = [], []
        for item in items:
            (left if any(item.get_closest_marker(m) for m in FULL_RUN_ONLY) else kept).append(item)
        if left:
            config.hook.pytest_deselected(items=left)
            items[:] = kept
    items.sort(key=lambda item: "executed" in item.fixturenames or item.get_closest_marker("slow") is not None)


@pytest.fixture(scope="session")
def small() -> ueejam.Scenario:
    """Case 1's geometry and jammer, flown in T = 40 s with 1 s slots (N = 40)."""
    return ueejam.Scenario(T=40.0, dt=1.0)


@pytest.fixture(scope="session")
def small_two_jammers() -> ueejam.Scenario:
    """A 60 s flight with two jammers, one of them near the source."""
    return ueejam.Scenario(T=60.0, dt=1.0, jammers=((0.0, 0.0), (200.0, 800.0)))


@pytest.fixture(scope="session")
def small_solutions(small) -> dict[str, ueejam.Solution]:
    """The three algorithms on the small scenario (solved once per test session)."""
    bench = {alg: ueejam.solve(small, alg) for alg in ueejam.BENCHMARKS}
    bench["max-ee"] = ueejam.solve(small, "max-ee", benchmarks=list(bench.values()))
    return bench


@pytest.fixture(scope="session")
def shared_cache(tmp_path_factory):
    """One result cache for the session: the Table I runs are solved once and reused.

    Exported as UEEJAM_CACHE_DIR, so notebooks run by papermill (in their own kernels)
    use it too.
    """
    import os

    path = os.environ.get("UEEJAM_TEST_CACHE") or str(tmp_path_factory.mktemp("ueejam-cache"))
    os.environ["UEEJAM_CACHE_DIR"] = path
    return path


@pytest.fixture(scope="session")
def executed(tmp_path_factory, shared_cache):
    """name -> (executed notebook, its working directory); each notebook runs on first use, or is
    waited for if it runs in the background already (``executed.prefetch(names)`` starts those not
    started yet, :data:`NOTEBOOK_WORKERS` at a time, each in a kernel of its own)."""
    from concurrent.futures import ThreadPoolExecutor

    from notebook_support import NOTEBOOKS, PARAMETERS, run_notebook

    root = tmp_path_factory.mktemp("notebooks")
    runs = {}  # name -> its run (a Future)
    pool = ThreadPoolExecutor(max_workers=NOTEBOOK_WORKERS, thread_name_prefix="notebook")

    def run(name: str):
        workdir = root / name
        return run_notebook(NOTEBOOKS / f"{name}.ipynb", workdir, PARAMETERS.get(name)), workdir

    def prefetch(names) -> None:
        """Start the notebooks of ``names`` not started yet, the longest first (:data:`LONGEST_FIRST`)."""
        rank = {name: i for i, name in enumerate(LONGEST_FIRST)}
        for name in sorted(dict.fromkeys(names), key=lambda name: rank.get(name, len(rank))):  # stable
            if name not in runs:
                runs[name] = pool.submit(run, name)

    def get(name: str):
        prefetch([name])
        return runs[name].result()  # a notebook that raised fails the test that reads it, with the cell's error

    get.prefetch = prefetch
    yield get
    pool.shutdown(cancel_futures=True)


@pytest.fixture(scope="session")
def book_builds(request, executed, tmp_path_factory):
    """The book, its PDF and its student edition (:class:`book_support.BookBuilds`), those the session's
    tests ask for, started in the background when the last notebook ends."""
    import shutil

    from book_support import BookBuilds

    wanted = {kind for item in request.session.items for f, kind in BOOK_FIXTURES.items() if f in item.fixturenames}
    if "pdf" in wanted and not all(shutil.which(tool) for tool in ("latexmk", "xelatex")):
        wanted.discard("pdf")  # the PDF's test skips (or fails in CI) without TeX
    builds = BookBuilds(executed, tmp_path_factory.mktemp("book"), kinds=wanted)
    yield builds
    builds.stop()


@pytest.fixture(scope="session")
def built_book(book_builds):
    """The book's HTML folder, built in the background (:func:`book_builds`), warnings as errors, with
    every notebook read from the execution cache."""
    import re

    from book_support import not_from_cache

    out, code, log = book_builds.wait("html")
    warnings = "\n".join(line for line in log.splitlines() if "WARNING" in line or "ERROR" in line)
    assert code == 0, f"{warnings}\n...\n{log[-3000:]}"  # the warnings first: the log's tail lists images
    assert not re.search(r": WARNING: ", log), warnings
    assert not not_from_cache(log, book_builds.tree), "executed again instead of read from the cache"
    print(f"\nthe book: {log.strip().splitlines()[-1]}")
    return out / "html"


@pytest.fixture(scope="session", autouse=True)
def _notebooks_in_background(request):
    """When the book is built in this session (it needs every notebook of _toc.yml), its notebooks
    start at the session's start and run while the tests that need none run (those that read
    them go last: :func:`pytest_collection_modifyitems`); the book's builds start as soon as they end."""
    if any(f in item.fixturenames for item in request.session.items for f in BOOK_FIXTURES):
        from notebook_support import toc_notebooks

        request.getfixturevalue("executed").prefetch(toc_notebooks())
        request.getfixturevalue("book_builds")


@pytest.fixture(autouse=True)
def _warn_again():
    """Each test sees the typical-range warnings of its own scenarios (they warn once per process otherwise)."""
    ueejam.fields.forget_warnings()

"""The book's builds in the tests: the book, its PDF and its student edition, from one execution cache.

The notebooks run once, with papermill (``conftest.executed``). Their outputs fill a
jupyter-cache, keyed, as myst-nb keys it, on each committed notebook's code; the book,
the PDF and the student edition are then built from the committed sources with execution
on ("cache" mode, as ``jupyter-book build .`` does), each finding every notebook in that
cache: nothing executes twice. The three builds start in the background as soon as the last
notebook ends (:class:`BookBuilds`), while the other tests run.
"""

from __future__ import annotations

import os
import re
import shutil
import subprocess
import sys
import threading
import time
from pathlib import Path

import nbformat
import yaml
from jupyter_cache import get_cache
from jupyter_cache.base import CacheBundleIn
from notebook_support import NOTEBOOKS, ROOT, toc_notebooks

#: myst-nb's line for a notebook found in the execution cache.
CACHED = re.compile(r"(\S+\.ipynb): Using cached notebook")


def jupyter_book() -> str:
    jb = shutil.which("jupyter-book", path=str(Path(sys.executable).parent)) or shutil.which("jupyter-book")
    assert jb, "the jupyter-book command is not installed"
    return jb


def with_outputs(name: str, executed) -> nbformat.NotebookNode:
    """The committed notebook ``name`` with the outputs of its papermill run ``executed`` (the cell that
    papermill injects for the test's parameters left out, so that the code is the committed one)."""
    committed = nbformat.read(NOTEBOOKS / f"{name}.ipynb", as_version=4)
    ran = [c for c in executed.cells if "injected-parameters" not in c.metadata.get("tags", [])]
    assert [c.source for c in ran] == [c.source for c in committed.cells], f"{name}: papermill's cells differ"
    for cell, run in zip(committed.cells, ran, strict=True):
        if cell.cell_type == "code":
            cell.outputs, cell.execution_count = run.outputs, run.get("execution_count")
    return committed


def fill_cache(cache_dir: Path, notebooks: dict[str, nbformat.NotebookNode]) -> Path:
    """A jupyter-cache at ``cache_dir`` holding each notebook's outputs under its committed code."""
    cache = get_cache(str(cache_dir))
    for name, nb in notebooks.items():
        bundle = CacheBundleIn(nb=nb, uri=str(NOTEBOOKS / f"{name}.ipynb"))
        cache.cache_notebook_bundle(bundle, check_validity=False, overwrite=True)
    return cache_dir


def book_tree(dst: Path, cache_dir: Path) -> Path:
    """A copy of the book's sources (as committed) whose execution reads the cache ``cache_dir``."""
    dst.mkdir(parents=True, exist_ok=True)
    shutil.copy(ROOT / "_toc.yml", dst / "_toc.yml")
    for name in ("book", "notebooks"):
        shutil.copytree(ROOT / name, dst / name, ignore=shutil.ignore_patterns("*-out", ".ipynb*", ".OTTER_LOG"))
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    config["execute"]["execute_notebooks"] = "cache"
    config["execute"]["cache"] = str(cache_dir)
    (dst / "_config.yml").write_text(yaml.safe_dump(config))
    return dst


class Build:
    """One ``jupyter-book build`` of a tree, run in the background; :meth:`result` waits for it."""

    def __init__(self, tree: Path, out: Path, args: list[str], student: bool = False):
        env = {k: v for k, v in os.environ.items() if k != "UEEJAM_STUDENT_EDITION"}
        if student:
            env["UEEJAM_STUDENT_EDITION"] = "1"
        self.out, self.log_path, self.started = out, out.with_suffix(".log"), time.time()
        out.mkdir(parents=True, exist_ok=True)
        with self.log_path.open("w") as log:
            self.process = subprocess.Popen(
                [jupyter_book(), "build", str(tree), "--path-output", str(out), *args],
                stdout=log,
                stderr=subprocess.STDOUT,
                env=env,
            )

    def result(self) -> tuple[int, str]:
        """(return code, log) once the build has ended; the log ends with the build's wall time (to its
        log's last line, not to this call)."""
        code = self.process.wait()
        took = self.log_path.stat().st_mtime - self.started
        return code, self.log_path.read_text() + f"\nbuilt in {took:.0f} s\n"

    def stop(self) -> None:
        if self.process.poll() is None:
            self.process.kill()
            self.process.wait()


def not_from_cache(log: str, tree: Path) -> list[str]:
    """The book's notebooks that a build's log does not report as found in the execution cache."""
    found = {Path(p).resolve() for p in CACHED.findall(log)}
    return [name for name in toc_notebooks() if (tree / "notebooks" / f"{name}.ipynb").resolve() not in found]


class BookBuilds:
    """The book (HTML, warnings as errors), its PDF and its student edition, built in the background
    from one execution cache as soon as every notebook of _toc.yml has run (``executed``)."""

    def __init__(self, executed, root: Path, kinds: set[str]):
        self.root, self.kinds = root, kinds
        self.notebooks: dict[str, nbformat.NotebookNode] = {}
        self.tree: Path | None = None
        self.builds: dict[str, Build] = {}
        self.error: BaseException | None = None
        self._ready = threading.Event()
        self._thread = threading.Thread(target=self._start, args=(executed,), name="book-builds", daemon=True)
        self._thread.start()

    def _start(self, executed) -> None:
        try:
            for name in toc_notebooks():
                self.notebooks[name] = with_outputs(name, executed(name)[0])
            cache = fill_cache(self.root / "jupyter-cache", self.notebooks)
            self.tree = book_tree(self.root / "src", cache)
            args = {"html": ["-W", "-n", "--keep-going"], "student": [], "pdf": ["--builder", "pdflatex"]}
            for kind in sorted(self.kinds):
                self.builds[kind] = Build(self.tree, self.root / kind, args[kind], student=kind == "student")
        except BaseException as exc:  # noqa: BLE001 - a notebook's failure (pytest's Failed) is reported by the test
            self.error = exc
        finally:
            self._ready.set()

    def wait(self, kind: str) -> tuple[Path, int, str]:
        """(the build's output folder, its return code, its log); raises the notebook's error if one failed."""
        self._ready.wait()
        if self.error is not None:
            raise self.error
        build = self.builds[kind]
        code, log = build.result()
        return build.out / "_build", code, log

    def stop(self) -> None:
        for build in self.builds.values():
            build.stop()

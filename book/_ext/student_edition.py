"""Sphinx extension: the student edition, the book with every solution removed.

``UEEJAM_STUDENT_EDITION=1 jupyter-book build . --path-output _build/student`` builds it
(the default build keeps the solutions). With execution on it takes every notebook's
outputs from the default build's execution cache (``_build/.jupyter_cache`` of the book,
unless ``execute: cache:`` names another), so after ``jupyter-book build .`` it executes
nothing again. It

- sets sphinx-exercise's ``hide_solutions``, which drops each ``solution`` directive;
- removes the gated solutions (``solution-start`` ... ``solution-end``, used for solutions
  with code): sphinx-exercise 1.2.1 drops the ``solution-start`` directive but leaves the
  cells between it and ``solution-end`` on the page, code and outputs. So this extension
  replaces ``solution-start`` by a directive that leaves a marker, and a transform removes
  the marker, everything after it up to the matching ``solution-end``, and the end;
- keeps each exercise's check cell (tagged ``check``, ``grader.check(label)``) but not its
  output: in the full build it ran on the solution's answer, and says "passed";
- replaces each page's source in ``_sources`` (what the page's download button serves) by
  the page without its solutions (:func:`ueejam.paper.exercises.student_notebook`).
"""

from __future__ import annotations

import os
from pathlib import Path

import nbformat
from docutils import nodes
from sphinx.transforms import SphinxTransform
from sphinx.util import logging
from sphinx_exercise.directive import SolutionStartDirective
from sphinx_exercise.nodes import solution_end_node

from ueejam.paper.exercises import CHECK_TAG, strip_markdown, student_notebook

logger = logging.getLogger(__name__)

#: The environment variable that turns the student edition on ("1").
ENV_VAR = "UEEJAM_STUDENT_EDITION"


class hidden_solution(nodes.Element):
    """Where a gated solution started, in the student edition (removed before writing)."""


class StudentSolutionStart(SolutionStartDirective):
    """``solution-start``: as sphinx-exercise's, or a marker when solutions are hidden."""

    def run(self):
        nodes_ = super().run()
        if self.env.app.config.hide_solutions:
            return [hidden_solution()]
        return nodes_


def _is_check_cell(node) -> bool:
    return isinstance(node, nodes.container) and f"tag_{CHECK_TAG}" in node["classes"]


class RemoveGatedSolutions(SphinxTransform):
    """Remove each marker and the siblings that follow it up to and including the next ``solution-end``;
    in the student edition, also the outputs of the check cells."""

    default_priority = 5  # before sphinx-exercise's merge of the gated directives (10)

    def apply(self, **kwargs) -> None:
        for marker in list(self.document.findall(hidden_solution)):
            parent = marker.parent
            start = parent.index(marker)
            end = next(
                (i for i in range(start + 1, len(parent)) if isinstance(parent[i], solution_end_node)),
                None,
            )
            if end is None:
                raise ValueError(f"{self.env.docname}: a solution-start without its solution-end")
            for child in list(parent.children[start : end + 1]):
                parent.remove(child)
        if self.config.hide_solutions:
            for cell in list(self.document.findall(_is_check_cell)):
                for child in list(cell.children):
                    if isinstance(child, nodes.container) and "cell_output" in child["classes"]:
                        cell.remove(child)


def _student(config) -> bool:
    return bool(config.hide_solutions)


def _hide(app, config) -> None:
    if os.environ.get(ENV_VAR, "") not in ("", "0"):
        config.hide_solutions = True
        if not config.nb_execution_cache_path:  # the default build's cache: nothing runs twice
            config.nb_execution_cache_path = str(Path(app.srcdir) / "_build" / ".jupyter_cache")


def _strip_sources(app, exception) -> None:
    """Overwrite each page's copy in ``_sources`` by the page without its solutions."""
    if exception is not None or not _student(app.config) or app.builder.format != "html":
        return
    sources = Path(app.outdir) / "_sources"
    for docname in app.env.found_docs:
        source = Path(app.env.doc2path(docname))
        for copy in sources.parent.glob(f"_sources/{docname}{source.suffix}*"):
            if source.suffix == ".ipynb":
                nbformat.write(student_notebook(nbformat.read(source, as_version=4)), copy)
            elif source.suffix == ".md":
                copy.write_text(strip_markdown(source.read_text()))
    logger.info("student edition: the downloadable sources hold no solution")


def setup(app):
    app.setup_extension("sphinx_exercise")  # its directive first, then ours over it
    app.connect("config-inited", _hide, priority=400)  # before myst-nb reads its configuration
    app.connect("build-finished", _strip_sources)
    app.add_directive("solution-start", StudentSolutionStart, override=True)
    app.add_transform(RemoveGatedSolutions)
    app.add_node(hidden_solution)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

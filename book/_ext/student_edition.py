"""Sphinx extension: the student edition, the book with every solution removed.

``UEEJAM_STUDENT_EDITION=1 jupyter-book build . --path-output _build/student`` builds it
(the default build keeps the solutions). It sets sphinx-exercise's ``hide_solutions``,
which drops each ``solution`` directive. That is not enough for the gated form
(``solution-start`` ... ``solution-end``, used for solutions with code): sphinx-exercise
1.2.1 drops the ``solution-start`` directive but leaves the cells between it and
``solution-end`` on the page, code and outputs. So this extension replaces
``solution-start`` by a directive that leaves a marker, and a transform removes the
marker, everything after it up to the matching ``solution-end``, and the end.
"""

from __future__ import annotations

import os

from docutils import nodes
from sphinx.transforms import SphinxTransform
from sphinx_exercise.directive import SolutionStartDirective
from sphinx_exercise.nodes import solution_end_node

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


class RemoveGatedSolutions(SphinxTransform):
    """Remove each marker and the siblings that follow it up to and including the next ``solution-end``."""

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


def _hide(app, config) -> None:
    if os.environ.get(ENV_VAR, "") not in ("", "0"):
        config.hide_solutions = True


def setup(app):
    app.setup_extension("sphinx_exercise")  # its directive first, then ours over it
    app.connect("config-inited", _hide)
    app.add_directive("solution-start", StudentSolutionStart, override=True)
    app.add_transform(RemoveGatedSolutions)
    app.add_node(hidden_solution)
    return {"parallel_read_safe": True, "parallel_write_safe": True}

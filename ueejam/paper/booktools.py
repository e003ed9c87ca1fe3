"""Small helpers for the book's notebooks: glue named values, show a table, say a verdict.

The book's prose quotes computed numbers with ``{glue:text}`name` `` roles; a notebook
glues a whole dict of them in one call, so the names read as the prose uses them::

    from ueejam.paper.booktools import glue_all, show_table
    glue_all({"ee": sol.metrics.table1_energy_efficiency, "solves": sol.solves}, prefix="a1_")

``myst_nb`` (and IPython) are imported only when a function needs them, so ``import
ueejam`` does not require the book's dependencies.
"""

from __future__ import annotations

import html
from collections.abc import Mapping, Sequence

import numpy as np


def plain(value):
    """``value`` as a plain Python object: numpy scalars become int, float or bool."""
    if isinstance(value, np.generic):
        return value.item()
    return value


def verdict(holds: bool, yes: str = "yes", no: str = "no") -> str:
    """The word the prose shows for a checked claim: ``yes`` if it holds, else ``no``.

    A verdict is glued as a string, so a rerun with other parameters that overturns a
    claim changes the sentence instead of contradicting it.
    """
    return yes if bool(holds) else no


def glue_all(values: Mapping[str, object], prefix: str = "") -> None:
    """Glue every ``name: value`` of ``values`` as ``prefix + name``, without displaying it.

    Values are converted with :func:`plain` (numpy scalars to Python numbers), so the
    glued text form is the number itself and ``{glue:text}`name:.2f` `` formats it.
    """
    from myst_nb import glue

    for name, value in values.items():
        glue(f"{prefix}{name}", plain(value), display=False)


def html_table(rows: Sequence[Mapping], columns: Sequence[tuple[str, str, str]], caption: str = "") -> str:
    """An HTML table of ``rows``; ``columns`` lists (key, heading, format spec) in order.

    A format spec is any of Python's (``".2f"``, ``"+.1%"``, ``"d"``, or ``""`` for
    ``str``); a missing or NaN value is shown as a dash.
    """

    def cell(value, spec: str) -> str:
        value = plain(value)
        if value is None or (isinstance(value, float) and np.isnan(value)):
            return "–"
        return html.escape(format(value, spec) if spec else str(value))

    head = "".join(f"<th>{html.escape(title)}</th>" for _, title, _ in columns)
    body = "".join(
        "<tr>" + "".join(f"<td>{cell(r.get(key), spec)}</td>" for key, _, spec in columns) + "</tr>" for r in rows
    )
    cap = f"<caption>{html.escape(caption)}</caption>" if caption else ""
    return f'<table class="ueejam-table">{cap}<thead><tr>{head}</tr></thead><tbody>{body}</tbody></table>'


def show_table(rows: Sequence[Mapping], columns: Sequence[tuple[str, str, str]], caption: str = "") -> None:
    """Display :func:`html_table` in the notebook (and so in the book)."""
    from IPython.display import HTML, display

    display(HTML(html_table(rows, columns, caption)))

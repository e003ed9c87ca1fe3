"""Small helpers for the book's notebooks: glue named values, show a table, say a verdict.

The book's prose quotes computed numbers with ``{glue:text}`name` `` roles; a notebook
glues a whole dict of them in one call, so the names read as the prose uses them::

    from ueejam.paper.booktools import glue_all, show_table
    glue_all({"ee": sol.metrics.energy_efficiency, "solves": sol.solves}, prefix="a1_")

A table or a computed sentence is displayed as :class:`Shown`: HTML for the web pages and
Markdown for the PDF (myst-nb's LaTeX builder takes no ``text/html``; it would print the
placeholder ``<IPython.core.display.HTML object>``), the Markdown made from the same HTML
(:func:`html_to_markdown`), so the two cannot differ.

``myst_nb`` (and IPython) are imported only when a function needs them, so ``import
ueejam`` does not require the book's dependencies.
"""

from __future__ import annotations

import html
import os
import re
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from html.parser import HTMLParser
from pathlib import Path

import numpy as np

#: The environment variable naming the directory of the benchmarks' recorded runs: the repository's
#: ``benchmarks/results/`` (not in the wheel). The book's build (``book/_ext/bench_results.py``) and the
#: tests (``tests/conftest.py``) set it; a caller outside them passes a record's path instead.
BENCH_RESULTS_ENV = "UEEJAM_BENCH_RESULTS"
#: The largest relative gap of a slack to its bound at which the book calls the slack on the bound
#: (tight): the slack-variables page's checks, and the performance page's weighing of a looser solve.
TIGHT_GAP = 1e-3


@dataclass(frozen=True)
class BenchResult(os.PathLike):
    """A recorded benchmark run by its file name, found in ``$UEEJAM_BENCH_RESULTS`` when it is read.

    A path-like (``Path(BenchResult("compile-bench.json"))``), so the package names the records the
    book reads without knowing where the repository is: the caller says so, by
    :data:`BENCH_RESULTS_ENV` or by passing a path of its own.

    Raises
    ------
    ValueError
        When read with :data:`BENCH_RESULTS_ENV` unset, naming the file and the variable.
    """

    name: str

    def path(self) -> Path:
        """The record's path: ``$UEEJAM_BENCH_RESULTS/<name>``."""
        where = os.environ.get(BENCH_RESULTS_ENV)
        if not where:
            raise ValueError(
                f"{self.name} is a benchmark record of the repository (benchmarks/results/, not in the wheel): "
                f"pass its path, or set ${BENCH_RESULTS_ENV} to that directory"
            )
        return Path(where) / self.name

    def __fspath__(self) -> str:
        return str(self.path())


#: The compile bench's record (``python -m benchmarks compile --record``), which the performance page reads.
COMPILE_RECORD = BenchResult("compile-bench.json")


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
    """Display :func:`html_table` in the notebook (and so in the book, web page and PDF)."""
    show_html(html_table(rows, columns, caption))


def show_html(markup: str) -> None:
    """Display HTML (a table or a sentence) as :class:`Shown`, so the PDF shows it too."""
    from IPython.display import display

    display(Shown(markup))


#: LaTeX font size of a table in the PDF by its number of columns (at least), widest first.
LATEX_SIZES = ((9, "scriptsize"), (7, "footnotesize"))
#: A hyphen used as the sign of a number in a table cell.
MINUS = re.compile(r"(?<![\w.])-(?=\d)")


class _TableParser(HTMLParser):
    """The cells of the HTML tables in a fragment, and the text outside them, in order."""

    def __init__(self) -> None:
        super().__init__(convert_charrefs=True)
        self.parts: list = []  # str (text) or dict (a table: caption, head and body rows of cells)
        self.table: dict | None = None
        self.row: list | None = None
        self.cell: dict | None = None
        self.caption: list | None = None
        self.skip = 0  # inside <style> or <script>

    def _text(self, text: str) -> None:
        if self.skip:
            return
        if self.cell is not None:
            self.cell["text"] += text
        elif self.caption is not None:
            self.caption.append(text)
        elif self.table is None:
            self.parts.append(text)

    def handle_starttag(self, tag, attrs):
        attrs = dict(attrs)
        if tag in ("style", "script"):
            self.skip += 1
        elif tag == "table":
            self.table = {"caption": "", "head": [], "body": []}
        elif tag == "caption":
            self.caption = []
        elif tag == "tr" and self.table is not None:
            self.row = []
        elif tag in ("td", "th") and self.row is not None:
            span = {k: int(attrs.get(k) or 1) for k in ("colspan", "rowspan")}
            self.cell = {"text": "", "head": tag == "th", **span}
        elif tag == "br":
            self._text("\n" if self.cell is not None else " ")  # a heading's line break, kept for LaTeX
        elif tag in ("b", "strong"):
            self._text("**")
        elif tag in ("i", "em"):
            self._text("*")
        elif tag == "code":
            self._text("`")

    def handle_endtag(self, tag):
        if tag in ("style", "script"):
            self.skip -= 1
        elif tag in ("b", "strong"):
            self._text("**")
        elif tag in ("i", "em"):
            self._text("*")
        elif tag == "code":
            self._text("`")
        elif tag in ("td", "th") and self.cell is not None:
            self.row.append(self.cell)
            self.cell = None
        elif tag == "tr" and self.row is not None:
            is_head = all(c["head"] for c in self.row) and not self.table["body"]
            self.table["head" if is_head else "body"].append(self.row)
            self.row = None
        elif tag == "caption" and self.caption is not None:
            self.table["caption"] = "".join(self.caption).strip()
            self.caption = None
        elif tag == "table" and self.table is not None:
            self.parts.append(self.table)
            self.table = None
        elif tag in ("p", "div", "li"):
            self._text("\n\n")

    def handle_data(self, data):
        self._text(data)


def _grid(rows: list[list[dict]]) -> list[list[str]]:
    """Rows of cells with colspan/rowspan, as a full grid of texts (a spanned cell repeated, marked None)."""
    grid: list[list] = []
    for i, row in enumerate(rows):
        while len(grid) <= i:
            grid.append([])
        j = 0
        for cell in row:
            while j < len(grid[i]) and grid[i][j] is not None:
                j += 1
            for di in range(cell["rowspan"]):
                while len(grid) <= i + di:
                    grid.append([])
                for dj in range(cell["colspan"]):
                    line = grid[i + di]
                    while len(line) <= j + dj:
                        line.append(None)
                    first = di == 0 and dj == 0
                    line[j + dj] = " ".join(cell["text"].split()) if first or di == 0 else ""
            j += cell["colspan"]
    return [[c or "" for c in line] for line in grid]


#: LaTeX's special characters in text, and what stands for each.
_LATEX_ESCAPES = {
    "\\": r"\textbackslash{}",
    "&": r"\&",
    "%": r"\%",
    "$": r"\$",
    "#": r"\#",
    "_": r"\_",
    "{": r"\{",
    "}": r"\}",
    "~": r"\textasciitilde{}",
    "^": r"\textasciicircum{}",
}
#: A table cell that holds a number (right-aligned in the PDF).
_NUMBER = re.compile(r"\**[-+−]?[\d.,]+\s*%?\**|–|")


def _latex(text: str) -> str:
    """A cell's text (with the parser's ``**bold**``) as LaTeX."""
    parts = re.split(r"\*\*(.+?)\*\*", MINUS.sub("\u2212", " ".join(text.split())))
    escaped = ["".join(_LATEX_ESCAPES.get(ch, ch) for ch in part) for part in parts]
    return "".join(rf"\textbf{{{e}}}" if i % 2 else e for i, e in enumerate(escaped))


def _latex_heading(rows: list[list[dict]], width: int) -> list[str]:
    """Heading rows with spanned cells as LaTeX rows: a column group's title over its columns (with a
    rule under it), a cell spanning rows set line by line at the bottom of its rows."""
    texts: dict[tuple[int, int], tuple[int, str]] = {}  # (row, column) -> (colspan, text)
    taken: set[tuple[int, int]] = set()
    for i, row in enumerate(rows):
        j = 0
        for cell in row:
            while (i, j) in taken:
                j += 1
            taken |= {(i + di, j + dj) for di in range(cell["rowspan"]) for dj in range(cell["colspan"])}
            lines = [t.strip() for t in cell["text"].split("\n") if t.strip()] or [""]
            lines = [" ".join(lines[: len(lines) - cell["rowspan"] + 1]), *lines[len(lines) - cell["rowspan"] + 1 :]]
            for k, line in enumerate(lines):
                texts[(i + cell["rowspan"] - len(lines) + k, j)] = (cell["colspan"], line)
            j += cell["colspan"]
    out = []
    for i in range(len(rows)):
        cells, rules, j = [], [], 0
        while j < width:
            span, text = texts.get((i, j), (1, ""))
            cells.append(rf"\multicolumn{{{span}}}{{c}}{{{_latex(text)}}}" if span > 1 else _latex(text))
            if span > 1:
                rules.append(rf"\cline{{{j + 1}-{j + span}}}")
            j += span
        out.append(" & ".join(cells) + r" \\" + "".join(f" {r}" for r in rules))
    return out


def _latex_table(table: dict) -> str:
    """A table with grouped columns (several heading rows) as a LaTeX tabular: each group's title spans
    its columns, as on the web page; the text does not wrap; a rule where the first column changes."""
    body = _grid(table["body"])
    width = max(len(r) for r in _grid(table["head"]) + body)
    align = "".join("r" if all(_NUMBER.fullmatch(r[j]) for r in body if j < len(r)) else "l" for j in range(width))
    lines = [r"\hline", *_latex_heading(table["head"], width), r"\hline"]
    for k, row in enumerate(body):
        if k and row[0] != body[k - 1][0]:
            lines.append(r"\hline")
        lines.append(" & ".join(_latex(c) for c in (row + [""] * width)[:width]) + r" \\")
    lines.append(r"\hline")
    size = next((size for columns, size in LATEX_SIZES if width >= columns), "small")
    caption = f"{_latex(table['caption'])}\n\n" if table["caption"] else ""
    tabular = "\n".join(lines)
    return (
        f"```{{raw}} latex\n{caption}\\begin{{center}}\\{size}\\setlength{{\\tabcolsep}}{{3pt}}\n"
        f"\\begin{{tabular}}{{{align}}}\n{tabular}\n\\end{{tabular}}\n\\end{{center}}\n```"
    )


def _markdown_table(table: dict) -> str:
    """One parsed table as MyST: a pipe table (in a ``table`` directive when it has a caption); a table
    with grouped columns (several heading rows) as a LaTeX tabular that keeps the groups (the PDF
    is the only reader of this form)."""
    if len(table["head"]) > 1:
        return _latex_table(table)
    head, body = _grid(table["head"]), _grid(table["body"])
    width = max((len(r) for r in head + body), default=0)
    if head:  # several heading rows (colspan/rowspan) become one: the texts of each column, top to bottom
        titles = []
        for j in range(width):
            words = []
            for r in head:
                t = r[j] if j < len(r) else ""
                if t and t not in words:
                    words.append(t)
            titles.append(" ".join(words))
    else:
        titles, body = (body[0] + [""] * width)[:width], body[1:]

    def line(cells):
        # a minus sign, not a hyphen, before a number: LaTeX breaks a line after a hyphen ("-" / "0.4 %")
        cells = [MINUS.sub("\u2212", c) for c in (list(cells) + [""] * width)[:width]]
        return "| " + " | ".join(c.replace("|", "\\|") for c in cells) + " |"

    lines = [line(titles), "|" + "|".join(["---"] * width) + "|", *(line(r) for r in body)]
    text = "\n".join(lines)
    if table["caption"]:
        text = f"```{{table}} {table['caption']}\n{text}\n```"
    size = next((size for columns, size in LATEX_SIZES if width >= columns), None)
    if size:  # a wide table in a smaller font in the PDF, so that its columns fit the page (the web page has the HTML)
        text = f"```{{raw}} latex\n\\begingroup\\{size}\n```\n\n{text}\n\n```{{raw}} latex\n\\endgroup\n```"
    return text


def html_to_markdown(markup: str) -> str:
    """The Markdown (MyST) form of an HTML fragment: its tables as pipe tables, its text as text.

    Handles what the book's HTML outputs use: tables with a caption and ``colspan`` or
    ``rowspan`` headings (merged into one heading row), ``<b>``, ``<i>``, ``<code>``,
    ``<br>``, paragraphs; ``<style>`` and ``<script>`` are dropped.
    """
    parser = _TableParser()
    parser.feed(markup)
    parser.close()
    out = []
    for part in parser.parts:
        out.append(f"\n\n{_markdown_table(part)}\n\n" if isinstance(part, dict) else part)
    text = re.sub(r"[ \t]+\n", "\n", "".join(out))
    return re.sub(r"\n{3,}", "\n\n", text).strip()


class Shown:
    """An HTML output that every builder can show: ``_repr_html_`` for the web pages and
    ``_repr_markdown_`` (its :func:`html_to_markdown`) for the PDF, which skips HTML.

    Parameters
    ----------
    markup : str
        The HTML.
    markdown : str, optional
        The Markdown form, if :func:`html_to_markdown` is not the one wanted.
    """

    def __init__(self, markup: str, markdown: str | None = None) -> None:
        self.markup = markup
        self.markdown = html_to_markdown(markup) if markdown is None else markdown

    def _repr_html_(self) -> str:
        return self.markup

    def _repr_markdown_(self) -> str:
        return self.markdown

    def __repr__(self) -> str:
        return self.markdown

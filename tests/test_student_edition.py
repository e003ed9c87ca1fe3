"""The student edition (book/_ext/student_edition.py), checked where a lecturer would publish it.

It is built as the README says (``UEEJAM_STUDENT_EDITION=1``) with execution on, every
notebook read from the execution cache that the book's own build reads (tests/book_support.py:
nothing runs twice), in the background while the other tests run. Then the whole output
folder, ``_build/html`` with ``_sources`` (what the pages' download buttons serve),
``_downloads``, ``_images``, the search index and every page, is searched for what a student
must not see there:

- the text of every solution: the lines of each ``solution`` directive and of each gated
  solution (``solution-start`` ... ``solution-end``), its code cells included, as far as
  the page does not show the same words outside its solutions;
- every glue value computed in a solution's cells: its name (a page that cites it) and its
  value as rendered (in the formats the book's glue roles give it), where the value is
  distinctive enough to be found only where it leaked, and the committed pages do not show
  the same words outside their solutions (a table's heading, the statement's own wording);
- the outputs of the check cells (in the full build they ran on the solution's answer).

Nothing is planted: the secrets come from the committed notebooks and their executed
outputs. Each leak is reported with the page of its solution, the exercise's label and the
file of the edition that shows it. The same search over the full book finds every solution,
so the search would see a solution that stays.
"""

from __future__ import annotations

import ast
import html
import json
import re
from dataclasses import dataclass
from pathlib import Path

import nbformat
import pytest
from book_support import not_from_cache
from notebook_support import GLUE_MIME, ROOT

from ueejam.paper import exercises

pytestmark = pytest.mark.notebook  # it builds the book

#: A piece of a solution's text long enough to be found only where the solution is shown.
MIN_SNIPPET = 24
#: Roles, math, inline code and markup characters: what a page shows differently from its source.
MARKUP = re.compile(r"\{[^}]*\}`[^`]*`|\$[^$]*\$|`[^`]*`|\[[^]]*\]\([^)]*\)|[{}$`*\\<>&|#\[\]]|^\s*(?:-|\d+\.)\s")
#: A glue role of the book's text: ``{glue:text}`key:.2f```, ``{glue:}`page.ipynb::key```.
GLUE_ROLE = re.compile(r"\{glue(?::\w+)?\}`(?:[^`]*::)?([\w-]+)(?::([^`]*))?`")
#: The shortest piece of a solution's text looked for on the other pages (shorter ones are common phrases).
CROSS_PAGE_SNIPPET = 40
#: Files of the output folder that are not text.
BINARY = {".png", ".jpg", ".jpeg", ".gif", ".ico", ".woff", ".woff2", ".ttf", ".eot", ".otf", ".pdf", ".zip"}


@dataclass(frozen=True)
class Secret:
    """Something of a solution that the student edition must not show."""

    page: str  #: the source page of the solution
    label: str  #: the exercise it solves
    kind: str  #: "text", "glue name" or "glue value"
    text: str  #: what to look for


def toc_pages() -> list[str]:
    """The book's pages with their suffixes, as _toc.yml lists them."""
    found = []
    for name in re.findall(r"(?:file|root):\s*(\S+)", (ROOT / "_toc.yml").read_text()):
        found += [f"{name}{ext}" for ext in (".ipynb", ".md") if (ROOT / f"{name}{ext}").exists()]
    return found


def as_notebook(page: str, executed: dict) -> nbformat.NotebookNode:
    """A page as a notebook: its executed notebook (outputs included), or a Markdown page as one cell."""
    path = ROOT / page
    if path.suffix == ".ipynb":
        return executed[path.stem]
    return nbformat.v4.new_notebook(cells=[nbformat.v4.new_markdown_cell(path.read_text())])


#: Typographic quotes (MyST's smart quotes on the pages) as typed in the sources.
QUOTES = str.maketrans({"\u2019": "'", "\u2018": "'", "\u201c": '"', "\u201d": '"'})
#: HTML elements that separate words; the other tags (spans of highlighted code, emphasis) do not.
BLOCK_TAG = re.compile(
    r"</?(?:p|div|li|ul|ol|td|th|tr|table|thead|tbody|br|h\d|section|pre|summary|details|dt|dd)\b[^>]*>"
)


def normal(text: str) -> str:
    return " ".join(text.translate(QUOTES).split())


def snippets(lines) -> list[str]:
    """Pieces of a solution's Markdown lines that a page shows verbatim: the plain text between roles,
    math and markup (and not a directive's options). A code line is shown whole."""
    found = []
    for line in lines:
        if line.strip().startswith(":"):
            continue
        for piece in MARKUP.split(line):
            piece = piece.strip(" .,;:()")
            if len(piece) >= MIN_SNIPPET and " " in piece:
                found.append(normal(piece))
    return found


def glue_formats(pages: dict[str, nbformat.NotebookNode]) -> dict[str, set[str]]:
    """Glue key -> the format specs the book's roles render it with ("" for the plain form)."""
    formats: dict[str, set[str]] = {}
    for nb in pages.values():
        for cell in nb.cells:
            if cell.cell_type == "markdown":
                for key, spec in GLUE_ROLE.findall(cell.source):
                    formats.setdefault(key, {""}).add(spec)
    return formats


def glued(cell) -> dict[str, str]:
    """The glue outputs of a cell: name -> its text/plain form."""
    return {
        out["metadata"]["scrapbook"]["name"]: out["data"][GLUE_MIME]
        for out in cell.get("outputs", [])
        if out.get("metadata", {}).get("scrapbook") and GLUE_MIME in out.get("data", {})
    }


def renderings(text: str, specs: set[str]) -> set[str]:
    """A glued value's text/plain form as the book renders it with each format spec."""
    try:
        value = ast.literal_eval(text)
    except (ValueError, SyntaxError):
        value = text
    shown = {str(value) if isinstance(value, str) else text}
    for spec in specs - {""}:
        try:
            shown.add(format(value, spec))
        except (TypeError, ValueError):
            pass
    return {s.strip() for s in shown}


def distinctive(text: str) -> bool:
    """A rendered value found only where it is shown: a number with 4 significant digits or more (3 with a
    decimal point), or a phrase of three words or more (not a count, a flag or a verdict)."""
    if re.fullmatch(r"[-+−]?[\d.,]+(e[-+]?\d+)?\s*%?", text):
        digits = len(re.sub(r"\D", "", text.split("e")[0]).strip("0"))
        return digits >= 4 or (digits >= 3 and "." in text)
    return len(text.split()) >= 3


def secrets(pages: dict[str, nbformat.NotebookNode]) -> list[Secret]:
    """Every solution's text, and the names and rendered values of the glue its cells compute."""
    formats, found = glue_formats(pages), []
    # what any page shows outside its solutions is no solution's own text
    shown = normal(" ".join(c.source for nb in pages.values() for c in exercises.student_notebook(nb).cells))
    for page, nb in pages.items():
        outside = {  # what the page glues outside its solutions shows anyway
            r
            for i, cell in enumerate(nb.cells)
            if not any(i in s.cells for s in exercises.solutions(nb))
            for name, text in glued(cell).items()
            for r in renderings(text, formats.get(name, {""}))
        }
        for sol in exercises.solutions(nb):
            code = [normal(line) for source in sol.code for line in source.splitlines()]
            pieces = snippets(sol.text) + [line for line in code if len(line) >= MIN_SNIPPET and " " in line]
            found += [Secret(page, sol.label, "text", s) for s in pieces if s not in shown]
            for i in sol.cells:
                for name, text in glued(nb.cells[i]).items():
                    found.append(Secret(page, sol.label, "glue name", name))
                    found += [
                        Secret(page, sol.label, "glue value", r)
                        for r in renderings(text, formats.get(name, {""}))
                        if distinctive(r) and r not in outside and normal(r) not in shown  # shown: no leak
                    ]
    return found


def folder_texts(folder: Path) -> dict[str, str]:
    """Every text file of a built book's folder: relative path -> its text as a reader gets it (a page's
    tags removed and entities decoded, a notebook's cells and outputs), whitespace collapsed."""
    texts = {}
    for path in sorted(p for p in folder.rglob("*") if p.is_file() and p.suffix.lower() not in BINARY):
        try:
            raw = path.read_text()
        except UnicodeDecodeError:
            continue
        if path.suffix == ".html":
            raw = re.sub(r"<(script|style)\b.*?</\1>", " ", raw, flags=re.S)
            raw = html.unescape(re.sub(r"<[^>]+>", "", BLOCK_TAG.sub(" ", raw)))
        elif path.suffix == ".ipynb":
            nb = json.loads(raw)
            parts = ["".join(c.get("source", "")) for c in nb.get("cells", [])]
            parts += [json.dumps(o) for c in nb.get("cells", []) for o in c.get("outputs", [])]
            raw = "\n".join(parts)
        texts[str(path.relative_to(folder))] = normal(raw)
    return texts


def _pattern(secret: Secret) -> re.Pattern:
    text = re.escape(normal(secret.text))
    if secret.kind == "glue name":
        return re.compile(rf"(?<![\w-]){text}(?![\w-])")
    if secret.kind == "glue value":
        return re.compile(rf"(?<![\w.]){text}(?![\d])")
    return re.compile(text)


def _own(rel: str, page: str) -> bool:
    """Whether the output file ``rel`` shows the source page ``page`` (the page, or its download)."""
    stem = str(Path(page).with_suffix(""))
    return rel == f"{stem}.html" or rel.startswith(f"_sources/{stem}.")


def _searched(secret: Secret, rel: str) -> bool:
    """Where a secret is looked for: a solution's text and a glue name everywhere (a long enough piece of
    text on another page), a glued value on its own page (elsewhere the same number is a coincidence;
    a page that cites the value cites its name)."""
    if secret.kind == "glue value":
        return _own(rel, secret.page)
    return secret.kind == "glue name" or len(secret.text) >= CROSS_PAGE_SNIPPET or _own(rel, secret.page)


def leaks(found: list[Secret], texts: dict[str, str]) -> list[str]:
    """Each secret found in the folder's files: "page, exercise: kind 'text' in file"."""
    out = []
    for secret in found:
        needle, pattern = normal(secret.text), _pattern(secret)
        where = [
            rel for rel, text in texts.items() if _searched(secret, rel) and needle in text and pattern.search(text)
        ]
        out += [f"{secret.page}, {secret.label}: {secret.kind} {secret.text!r} in {rel}" for rel in where]
    return out


@pytest.fixture(scope="module")
def student_book(book_builds) -> Path:
    """The student edition's HTML folder, built in the background (conftest.book_builds)."""
    out, code, log = book_builds.wait("student")
    assert code == 0, log[-5000:]
    assert not not_from_cache(log, book_builds.tree), "executed again instead of read from the book's cache"
    print(f"\nthe student edition: {log.strip().splitlines()[-1]}")
    return out / "html"


@pytest.fixture(scope="module")
def pages(book_builds, student_book) -> dict[str, nbformat.NotebookNode]:
    """The book's pages with their executed outputs (the cache's), by source path."""
    return {page: as_notebook(page, book_builds.notebooks) for page in toc_pages()}


def test_student_edition_shows_every_exercise_and_leaks_no_solution(student_book, pages):
    texts = folder_texts(student_book)
    problems, counts = [], {}
    for page, nb in pages.items():
        labels = exercises.exercise_labels(nb)
        if not labels:
            continue
        counts[page] = len(labels)
        built = (student_book / page).with_suffix(".html").read_text()
        problems += [f"{page}, {label}: the exercise is missing" for label in labels if f'id="{label}"' not in built]
        if re.search(r'class="solution[ "]', built):
            problems.append(f"{page}: a solution admonition is on the page")
        for label in exercises.checked_labels(nb):
            if re.search(rf"{re.escape(label)}(</pre></strong>)? (passed|results)", built):
                problems.append(f"{page}, {label}: the check cell shows the full build's output")
    for path in sorted(student_book.rglob("*.ipynb")):  # the downloads
        sols = exercises.solutions(nbformat.read(path, as_version=4))
        problems += [f"{path.relative_to(student_book)}: serves the solution of {s.label}" for s in sols]
    problems += [f"{p}: otter's log in the edition" for p in texts if Path(p).name == ".OTTER_LOG"]
    problems += leaks(secrets(pages), texts)
    print(f"\nexercises per page in the student edition: {counts}; {len(texts)} files searched")
    assert sum(counts.values()) >= 20, counts
    assert not problems, f"{len(problems)} leaks:\n" + "\n".join(problems)


def test_the_search_finds_every_solution_in_the_full_book(built_book, pages):
    """The same search over the book with its solutions finds each one, on its own page; each check
    cell there says its solution passed."""
    found, problems = secrets(pages), []
    texts = {rel: text for rel, text in folder_texts(built_book).items() if rel.endswith(".html")}
    for page, nb in pages.items():
        own = {rel: text for rel, text in texts.items() if _own(rel, page)}
        for sol in exercises.solutions(nb):
            mine = [s for s in found if s.page == page and s.label == sol.label and s.kind == "text"]
            if not mine:
                problems.append(f"{page}, {sol.label}: a solution with no text of its own to look for")
            elif not leaks(mine, own):
                problems.append(f"{page}, {sol.label}: not found in the full book: {mine[0].text!r}")
        built = (built_book / page).with_suffix(".html").read_text()
        for label in exercises.checked_labels(nb):
            if not re.search(rf"{re.escape(label)}(</pre></strong>)? passed", built):
                problems.append(f"{page}, {label}: the check does not say passed in the full book")
    problems += [f"{p}: otter's log in the book" for p in built_book.rglob(".OTTER_LOG")]
    assert not problems, "\n".join(problems)

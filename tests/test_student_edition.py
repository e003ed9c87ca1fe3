"""The student edition: the book built with every solution removed (book/_ext/student_edition.py).

The whole book is built from a copy of its sources with ``UEEJAM_STUDENT_EDITION=1``, as the
README's command does, but with execution off (the notebooks as committed, without outputs:
the glued numbers are missing, the pages' exercises and solutions are not). Each page must
hold every exercise its source declares and none of its solutions: no solution admonition,
and none of the solutions' lines, whether a ``solution`` directive's text or the cells
between ``solution-start`` and ``solution-end``. The same check on a default build of two
pages finds those lines, so the test would see a solution that stays.
"""

from __future__ import annotations

import html
import os
import re
import shutil
import subprocess
import sys
from pathlib import Path

import nbformat
import pytest
import yaml
from notebook_support import ROOT

#: A line of a solution long enough to be found only where the solution is shown.
MIN_SNIPPET = 24
pytestmark = pytest.mark.notebook  # it builds the book

#: Roles, math, inline code and markup characters: what a page shows differently from its source.
MARKUP = re.compile(r"\{[^}]*\}`[^`]*`|\$[^$]*\$|`[^`]*`|\[[^]]*\]\([^)]*\)|[{}$`*\\<>&|#\[\]]|^\s*(?:-|\d+\.)\s")
OPEN_FENCE = re.compile(r"^(`{3,}|:{3,})\{(exercise|solution|solution-start|solution-end)\}\s*(\S*)")


def jupyter_book() -> str:
    jb = shutil.which("jupyter-book", path=str(Path(sys.executable).parent)) or shutil.which("jupyter-book")
    assert jb, "the jupyter-book command is not installed"
    return jb


def _cells(page: str) -> list[tuple[str, str]]:
    """(cell type, source) of a page: a notebook's cells, or a Markdown page as one cell."""
    path = ROOT / page
    if path.suffix == ".ipynb":
        return [(c.cell_type, c.source) for c in nbformat.read(path, as_version=4).cells]
    return [("markdown", path.read_text())]


def exercises_and_solutions(page: str) -> tuple[list[str], list[list[str]]]:
    """The exercise labels of a page, and for each solution the pieces of text (:func:`snippets`) that
    show it and that nothing else on the page shows."""
    labels, solutions, outside = [], [], set()
    gated = None  # the lines of the gated solution being read
    for kind, source in _cells(page):
        if kind == "code":
            if gated is not None:
                gated += source.splitlines()
            else:
                outside.update(line.strip() for line in source.splitlines())
            continue
        lines = source.splitlines()
        i = 0
        while i < len(lines):
            m = OPEN_FENCE.match(lines[i])
            if not m:
                (gated.append if gated is not None else outside.add)(lines[i].strip())
                i += 1
                continue
            fence, name = m.group(1), m.group(2)
            body = []
            i += 1
            while i < len(lines) and lines[i].strip() != fence:
                body.append(lines[i])
                i += 1
            i += 1  # the closing fence
            if name == "exercise":
                labels += [b.split(":label:", 1)[1].strip() for b in body if b.startswith(":label:")]
                outside.update(b.strip() for b in body)  # the exercise's own words stay on the student's page
            elif name == "solution":
                solutions.append(body)
            elif name == "solution-start":
                gated = []
            elif name == "solution-end":
                solutions.append(gated)
                gated = None
    # what also stands outside the solutions (a skeleton's code, the exercise's own words) is not solution text
    shown = " ".join(" ".join(o.split()) for o in outside if o)
    return labels, [[s for s in snippets(sol) if s not in shown] for sol in solutions]


def snippets(lines: list[str]) -> list[str]:
    """Pieces of a solution's lines that its page shows verbatim: the plain text between roles, math
    and markup (and not a directive's options)."""
    found = []
    for line in lines:
        if line.strip().startswith(":"):
            continue
        for piece in MARKUP.split(line):
            piece = piece.strip(" .,;:()")
            if len(piece) >= MIN_SNIPPET and " " in piece:
                found.append(piece)
    return found


def page_text(path: Path) -> str:
    """A built page's article text, tags removed, whitespace collapsed."""
    page = path.read_text()
    article = page.split('<article class="bd-article"', 1)[-1].split("</article>", 1)[0]
    article = re.sub(r"<(script|style)\b.*?</\1>", " ", article, flags=re.S)
    return " ".join(html.unescape(re.sub(r"<[^>]+>", "", article)).split())


def build(src: Path, pages: list[str] | None, student: bool) -> Path:
    """Build a copy of the book's sources (only ``pages`` if given), execution off; the HTML's folder."""
    shutil.copytree(ROOT / "book", src / "book")
    shutil.copytree(ROOT / "notebooks", src / "notebooks", ignore=shutil.ignore_patterns("*-out", ".ipynb*"))
    config = yaml.safe_load((ROOT / "_config.yml").read_text())
    config["execute"]["execute_notebooks"] = "off"
    (src / "_config.yml").write_text(yaml.safe_dump(config))
    if pages:
        toc = {"format": "jb-book", "root": "book/intro", "chapters": [{"file": p.rsplit(".", 1)[0]} for p in pages]}
        (src / "_toc.yml").write_text(yaml.safe_dump(toc))
    else:
        shutil.copy(ROOT / "_toc.yml", src / "_toc.yml")
    env = {k: v for k, v in os.environ.items() if k != "UEEJAM_STUDENT_EDITION"}
    if student:
        env["UEEJAM_STUDENT_EDITION"] = "1"
    out = src / "out"
    res = subprocess.run(
        [jupyter_book(), "build", str(src), "--path-output", str(out)], capture_output=True, text=True, env=env
    )
    assert res.returncode == 0, (res.stdout + res.stderr)[-5000:]
    return out / "_build" / "html"


def toc_pages() -> list[str]:
    """The book's pages with their suffixes, as _toc.yml lists them."""
    found = []
    for name in re.findall(r"(?:file|root):\s*(\S+)", (ROOT / "_toc.yml").read_text()):
        found += [f"{name}{ext}" for ext in (".ipynb", ".md") if (ROOT / f"{name}{ext}").exists()]
    return found


@pytest.fixture(scope="module")
def student_book(tmp_path_factory) -> Path:
    return build(tmp_path_factory.mktemp("student"), None, student=True)


def test_student_edition_holds_every_exercise_and_no_solution(student_book):
    counts, problems = {}, []
    for page in toc_pages():
        labels, solutions = exercises_and_solutions(page)
        if not labels and not solutions:
            continue
        built = student_book / page.rsplit(".", 1)[0]
        markup = built.with_suffix(".html").read_text()
        text = page_text(built.with_suffix(".html"))
        counts[page] = len(labels)
        problems += [f"{page}: exercise {label} missing" for label in labels if f'id="{label}"' not in markup]
        if re.search(r'class="solution[ "]', markup):
            problems.append(f"{page}: a solution admonition is on the page")
        problems += [f"{page}: solution text on the page: {s!r}" for sol in solutions for s in sol if s in text]
    print("\nexercises per page in the student edition:", counts)
    assert sum(counts.values()) >= 20, counts
    assert not problems, "\n".join(problems)


def test_default_build_shows_the_solutions_the_student_edition_removes(tmp_path):
    pages = ["notebooks/robust.ipynb", "notebooks/los-nlos.ipynb"]  # gated and plain solutions
    book = build(tmp_path, pages, student=False)
    for page in pages:
        _, solutions = exercises_and_solutions(page)
        assert solutions, page
        text = page_text(book / page.replace(".ipynb", ".html"))
        for found in solutions:
            assert found, f"{page}: a solution with no text of its own to look for"
            assert any(s in text for s in found), f"{page}: solution not shown in the default build: {found[:2]}"

"""The built book, checked in headless Chromium as a student sees it, and as a PDF.

The book is built (``jupyter-book build -W -n --keep-going``, warnings are errors) with
execution on, every notebook read from an execution cache that the papermill tests' runs
filled (tests/book_support.py; nothing runs twice), in the background, then served on
loopback and opened page by page at 1280 px and at 800 px: nothing in the main column is
wider than the column (no sideways scrolling), no script logs an error, every image loads
with no request leaving the machine, and each figure's smallest text is at least
``plotting.MIN_TEXT_PX`` as displayed. Dark mode keeps table text readable and figures dark.
Table I shows our numbers, Algorithm 1's animation plays, and the static explorer's slider
changes the trajectory shown. The PDF is built with Jupyter Book's LaTeX builder.

Screenshots of every page go to ``test-artifacts/book/<width>/`` (and ``dark/``); the PDF to
``test-artifacts/book/ueejam.pdf``.
"""

from __future__ import annotations

import base64
import io
import json
import os
import re
import shutil
import subprocess
import urllib.parse
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import numpy as np
import pytest
from browser_support import chromium_page, overflowing, serve_directory, text_contrasts
from notebook_support import ROOT
from PIL import Image

from ueejam import plotting
from ueejam.paper import table1

pytestmark = [pytest.mark.browser, pytest.mark.notebook]
ARTIFACTS = ROOT / "test-artifacts" / "book"
#: Browser window widths: a laptop, and a narrow window (the sidebar folds away).
WIDTHS = (1280, 800)
#: WCAG's contrast ratio for body text (AA).
MIN_CONTRAST = 4.5
#: JavaScript: resolves once MathJax (if the page loads it) has typeset the page.
#: Pages whose notebooks show no figure.
NO_FIGURE = (  # pages of tables
    "notebooks/table1.html",
    "notebooks/performance.html",
    "notebooks/modelling-choices.html",
    "notebooks/roadmap.html",
    "notebooks/beyond-algorithm1.html",
)
#: JavaScript: each image's source, whether it loaded, its displayed width and its natural width.
IMAGES_JS = (
    "els => els.map(e => ({src: e.currentSrc || e.src, ok: e.complete && e.naturalWidth > 0,"
    " shown: e.getBoundingClientRect().width, natural: e.naturalWidth}))"
)
#: A page whose equations must be typeset (MathJax is served by the book: offline).
MATH_PAGE = "notebooks/system-model.html"
MATHJAX_DONE = """() => new Promise(done => {
  if (window.MathJax && MathJax.Hub) MathJax.Hub.Register.StartupHook('End', done); else done();
})"""


@pytest.fixture(scope="module")
def server(built_book):
    with serve_directory(built_book) as url:
        yield url


def _pages(built_book: Path) -> list[str]:
    return sorted(
        str(p.relative_to(built_book)) for p in built_book.glob("*/*.html") if p.parent.name in ("book", "notebooks")
    )


def _open(page, url: str) -> None:
    page.goto(url, wait_until="load")
    page.evaluate(MATHJAX_DONE)


def _shot(page, *parts: str) -> None:
    path = ARTIFACTS.joinpath(*parts)
    path.parent.mkdir(parents=True, exist_ok=True)
    page.screenshot(path=str(path), full_page=True)


def _png_name(rel: str) -> str:
    return rel.replace("/", "-").replace(".html", ".png")


def _visit(built_book: Path, server: str, width: int) -> dict:
    """Every page opened once at ``width``, as a reader opens it, and screenshot (one browser of its own)."""
    seen = {}
    with chromium_page(width=width, height=900) as page:
        for rel in _pages(built_book):
            _open(page, f"{server}/{rel}")
            math = page.locator(".MathJax, .MathJax_Display, mjx-container").count() > 0
            seen[rel] = dict(layout=overflowing(page), images=page.eval_on_selector_all("article img", IMAGES_JS))
            seen[rel]["math"] = math
            _shot(page, str(width), _png_name(rel))
        return dict(
            pages=seen, console_errors=list(page.console_errors), blocked_requests=sorted(set(page.blocked_requests))
        )


@pytest.fixture(scope="module")
def visits(built_book, server) -> dict:
    """Every page opened once at each width of :data:`WIDTHS`, as a reader opens it, and screenshot.

    The widths are visited at once, each in a browser of its own (a thread each: Playwright's sync API
    allows one instance per thread), so that the two browsers share the machine's cores.

    Returns width -> dict with ``pages`` (page -> its ``layout`` (``overflowing``), ``images``
    (:data:`IMAGES_JS`) and ``math`` (typeset equations found)), ``console_errors`` and
    ``blocked_requests`` of the whole visit.
    """
    with ThreadPoolExecutor(max_workers=len(WIDTHS), thread_name_prefix="visit") as pool:
        return dict(zip(WIDTHS, pool.map(lambda width: _visit(built_book, server, width), WIDTHS)))


def test_every_page_fits_its_column_loads_its_images_and_logs_no_error(visits, server):
    problems = []
    for width, visit in visits.items():
        assert len(visit["pages"]) >= 15, sorted(visit["pages"])
        for rel, seen in visit["pages"].items():
            layout, imgs = seen["layout"], seen["images"]
            for o in layout["found"]:
                scrolls = "" if o["scroll"] is None else f" (scrolls to {o['scroll']} px)"
                problems.append(
                    f"{width} px, {rel}: {o['tag']}.{o['cls']} is {o['width']} px wide{scrolls} in a "
                    f"{layout['column']} px column: {o['text']!r}"
                )
            problems += [f"{width} px, {rel}: image did not load: {i['src'][:80]}" for i in imgs if not i["ok"]]
            problems += [
                f"{width} px, {rel}: image from outside the book: {i['src'][:80]}"
                for i in imgs
                if not i["src"].startswith((server, "data:"))
            ]
            if rel.startswith("notebooks/") and rel not in NO_FIGURE and not imgs:
                problems.append(f"{width} px, {rel} shows no figure")
        if not visit["pages"][MATH_PAGE]["math"]:
            problems.append(f"{width} px, {MATH_PAGE}: no typeset equation")
        problems += [f"{width} px, {url}: console error: {text}" for url, text in visit["console_errors"]]
        problems += [f"{width} px: request left the machine: {u}" for u in visit["blocked_requests"]]
    assert not problems, "\n".join(problems)


def _smallest_text(server: str, built_book: Path, src: str) -> float | None:
    """The smallest text (image px) that the book style recorded in a figure's PNG, None if not recorded."""
    if src.startswith("data:"):
        data = base64.b64decode(src.split(",", 1)[1])
    else:
        data = (built_book / urllib.parse.unquote(urllib.parse.urlsplit(src).path).lstrip("/")).read_bytes()
    if data.lstrip()[:5] in (b"<?xml", b"<svg ", b"<!DOC"):  # a drawing in SVG: its fonts
        return _smallest_svg_text(data.decode())
    value = Image.open(io.BytesIO(data)).info.get(plotting.TEXT_PX_KEY)
    return None if value is None else float(value)


def _smallest_svg_text(svg: str) -> float | None:
    """The smallest font of an SVG, in the px of its natural width (1 pt = 4/3 px, as browsers draw it)."""
    unit = re.search(r"<svg\b[^>]*\swidth=\"[\d.]+(pt|px)?\"", svg)
    sizes = [float(x) for x in re.findall(r'font-size="([\d.]+)', svg)]
    if not sizes or unit is None:
        return None
    return min(sizes) * (4 / 3 if unit.group(1) == "pt" else 1.0)


def test_every_figure_shows_its_smallest_text_at_9_px_or_more(visits, built_book, server):
    sizes, problems = [], []
    for rel, seen in visits[WIDTHS[0]]["pages"].items():  # the laptop's width
        for img in seen["images"]:
            recorded = _smallest_text(server, built_book, img["src"])
            if recorded is None:
                problems.append(f"{rel}: a figure without its text size (not drawn with use_style('book'))")
                continue
            px = recorded * img["shown"] / img["natural"]
            sizes.append((px, rel))
            if px < plotting.MIN_TEXT_PX:
                problems.append(
                    f"{rel}: a figure shown {img['shown']:.0f} px wide (drawn {img['natural']} px) "
                    f"has text of {px:.1f} px"
                )
    if sizes:
        px, rel = min(sizes)
        print(f"\nsmallest figure text as displayed at {WIDTHS[0]} px: {px:.1f} px ({rel}); {len(sizes)} figures")
    assert not problems, "\n".join(problems)


def _dark(page) -> None:
    """Switch the theme to dark with the theme button (as a reader does)."""
    for _ in range(3):
        if page.evaluate("document.documentElement.dataset.theme") == "dark":
            return
        page.locator("button.theme-switch-button").first.click()
    assert page.evaluate("document.documentElement.dataset.theme") == "dark"


def _median_luminance(png: bytes) -> float:
    return float(np.median(np.asarray(Image.open(io.BytesIO(png)).convert("L")))) / 255


def test_dark_mode_keeps_tables_and_figures_readable(built_book, server):
    table_pages = [rel for rel in _pages(built_book) if "<table" in (built_book / rel).read_text()]
    assert "notebooks/table1.html" in table_pages
    with chromium_page(width=1280, height=900) as page:
        _open(page, f"{server}/notebooks/figure1.html")
        figure = page.locator("article .cell_output img").first
        light = _median_luminance(figure.screenshot())
        _dark(page)
        dark = _median_luminance(figure.screenshot())
        assert light > 0.8 and dark < 0.3, (light, dark)  # not a bright box on the dark page
        for rel in table_pages:
            _open(page, f"{server}/{rel}")
            for theme in ("dark", "light"):
                page.evaluate(f"document.documentElement.dataset.theme = '{theme}'")
                low = [
                    (t, round(c, 1))
                    for t, c in text_contrasts(page, "article table th, article table td")
                    if c < MIN_CONTRAST
                ]
                assert not low, f"{rel}, {theme} mode: table text below contrast {MIN_CONTRAST}: {low[:5]}"
            page.evaluate("document.documentElement.dataset.theme = 'dark'")
            _shot(page, "dark", _png_name(rel))
        assert not page.console_errors, page.console_errors


def test_table1_page_shows_our_numbers(executed, server):
    _, workdir = executed("table1")
    rows = json.loads((workdir / "table1-out" / "table1.json").read_text())
    with chromium_page() as page:
        page.goto(f"{server}/notebooks/table1.html", wait_until="load")
        cells = page.eval_on_selector_all("table.table1 td", "els => els.map(e => e.innerText.trim())")
        # per row: algorithm, case, paper / ours / diff of each of Table I's columns, our physical EE
        # two tables: the default runs, and Algorithm 1 as printed
        assert len(cells) == 2 * 12 * (2 + 3 * len(table1.COLUMNS) + 1), len(cells)
        for r in rows:
            for key, fmt in (
                ("table1_energy_efficiency", ".2f"),
                ("energy_j", ".0f"),
                ("table1_throughput_kbit", ".0f"),
            ):
                assert f"{r[f'ours_{key}']:{fmt}}" in cells, (r["algorithm"], r["case"], key)
            assert f"{r[f'ours_{table1.PHYSICAL_EE}']:.3f}" in cells, (r["algorithm"], r["case"], "physical EE")
        assert "6.34" in cells and "175528" in cells  # the paper's, beside ours
        text = page.inner_text("article")
        ee2 = next(r["ours_table1_energy_efficiency"] for r in rows if r["algorithm"] == "max-ee" and r["case"] == 2)
        assert f"{ee2:.2f}" in text  # the prose quotes the computed value (glue)


def test_algorithm1_animation_has_controls_and_plays(server):
    with chromium_page() as page:
        page.goto(f"{server}/notebooks/algorithm1.html", wait_until="load")
        slider = page.locator("input[type=range]").first
        assert slider.count() == 1
        buttons = page.locator(".anim-buttons button")
        assert buttons.count() >= 5, buttons.count()
        frame = page.locator("img[id^=_anim_img]").first
        first = frame.get_attribute("src")
        page.locator(".anim-buttons button[title='Next frame']").first.click()
        page.wait_for_function("([el, src]) => el.src !== src", arg=[frame.element_handle(), first])
        assert frame.evaluate("e => e.naturalWidth") > 0
        page.screenshot(path=str(ARTIFACTS / "algorithm1-animation.png"), full_page=False)


def test_static_explorer_slider_changes_the_trajectory(server):
    with chromium_page(width=1280, height=1000) as page:
        page.goto(f"{server}/notebooks/explorer.html", wait_until="load")
        slider = page.locator("article .animation input[type=range]")
        assert slider.count() == 1
        frame = page.locator("article .animation img[id^=_anim_img]")
        last = int(slider.get_attribute("max"))
        assert last >= 4, f"the slider has {last + 1} positions"
        seen = {frame.get_attribute("src")}
        for k in (last // 2, last):
            before = frame.get_attribute("src")
            slider.fill(str(k))  # sets the value and fires "input", as dragging does
            page.wait_for_function("([el, src]) => el.src !== src", arg=[frame.element_handle(), before])
            seen.add(frame.get_attribute("src"))
        assert len(seen) == 3  # three positions, three different pictures
        assert frame.evaluate("e => e.complete && e.naturalWidth") > 0
        frame.screenshot(path=str(ARTIFACTS / "explorer-slider-last.png"))
        assert not page.console_errors and not page.blocked_requests


def _pdf_pages(pdf: Path) -> int:
    info = subprocess.run(["pdfinfo", str(pdf)], capture_output=True, text=True, check=True).stdout
    return int(re.search(r"^Pages:\s+(\d+)", info, re.M).group(1))


def _pdf_text(pdf: Path) -> str:
    """The PDF's text (poppler's pdftotext), whitespace collapsed."""
    text = subprocess.run(["pdftotext", "-layout", str(pdf), "-"], capture_output=True, text=True, check=True).stdout
    return " ".join(text.split())


@pytest.fixture(scope="module")
def book_pdf(book_builds) -> Path:
    """The book's PDF, built in the background (conftest.book_builds), or a skip without TeX."""
    missing = [tool for tool in ("latexmk", "xelatex", "pdfinfo", "pdftotext") if not shutil.which(tool)]
    if missing:
        reason = f"{', '.join(missing)} missing (.ci/run installs the Debian TeX packages)"
        if os.environ.get("UEEJAM_REQUIRE_LATEX") == "1":
            pytest.fail(f"UEEJAM_REQUIRE_LATEX=1 but {reason}", pytrace=False)
        pytest.skip(reason)
    out, code, log = book_builds.wait("pdf")
    pdfs = sorted((out / "latex").glob("*.pdf"))
    assert code == 0 and pdfs, log[-5000:]
    print(f"\nthe PDF: {log.strip().splitlines()[-1]}")
    return pdfs[0]


def test_pdf_of_the_book(book_pdf, executed):
    pages = _pdf_pages(book_pdf)
    ARTIFACTS.mkdir(parents=True, exist_ok=True)
    shutil.copy(book_pdf, ARTIFACTS / "ueejam.pdf")
    print(f"\nthe book's PDF: {pages} pages, {book_pdf.stat().st_size / 1e6:.1f} MB")
    assert 40 <= pages <= 400, pages
    # every output has a form LaTeX renders (booktools.Shown): no "<IPython.core.display.HTML object>"
    text = _pdf_text(book_pdf)
    placeholders = re.findall(r"<?IPython\.core\.display\.\w+ object>?", text)
    assert not placeholders, f"{len(placeholders)} outputs printed as placeholders: {placeholders[:3]}"
    # Table I as the book computed it: each of our numbers, and the paper's beside them
    _, workdir = executed("table1")
    rows = json.loads((workdir / "table1-out" / "table1.json").read_text())
    missing_numbers = [
        (r["algorithm"], r["case"], key, f"{r[f'ours_{key}']:{fmt}}")
        for r in rows
        for key, fmt in (("table1_energy_efficiency", ".2f"), ("energy_j", ".0f"), ("table1_throughput_kbit", ".0f"))
        if f"{r[f'ours_{key}']:{fmt}}" not in text
    ]
    assert not missing_numbers, f"Table I's numbers missing from the PDF: {missing_numbers[:5]}"
    assert "175528" in text and "6.34" in text  # the paper's, beside ours

"""Headless Chromium for the browser tests: launch (Debian's /usr/bin/chromium-headless-shell,
never a downloaded browser), skip or fail when it is missing, and small helpers for local
servers.

Tests that import this are marked ``@pytest.mark.browser``. Without it they
are skipped, unless ``UEEJAM_REQUIRE_BROWSER=1`` (CI), where they fail with the reason.

The pages are served from loopback only: :func:`chromium_page` aborts every request to
another host (there is no network here, and a page must not need one), and records them in
``page.blocked_requests``; it also records the page's console errors and uncaught script
errors in ``page.console_errors``. :func:`serve_directory` serves a directory on loopback;
:func:`overflowing`, :func:`contrast_ratio` and :func:`text_contrasts` measure a page's
layout and colours.
"""

from __future__ import annotations

import functools
import http.server
import os
import socket
import tempfile
import threading
import time
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

# the browser (Debian's headless Chromium), its flags and the loopback-only rule, shared with the classroom bench
from benchmarks.classroom import CHROMIUM, CHROMIUM_ARGS, CHROMIUM_MISSING
from benchmarks.classroom import is_local as _is_local


def require_chromium() -> Path:
    """The Chromium executable; skips the test if it is missing (fails if UEEJAM_REQUIRE_BROWSER=1)."""
    if CHROMIUM.is_file() and os.access(CHROMIUM, os.X_OK):
        return CHROMIUM
    reason = CHROMIUM_MISSING
    if os.environ.get("UEEJAM_REQUIRE_BROWSER") == "1":
        pytest.fail(f"UEEJAM_REQUIRE_BROWSER=1 but {reason}", pytrace=False)
    pytest.skip(reason)


@contextmanager
def chromium_page(
    tmp_path: Path | str | None = None, *, width: int = 1400, height: int = 1000, timeout_ms: float = 60_000
) -> Iterator:
    """A Playwright page in headless Chromium, closed (with the browser) on exit.

    Parameters
    ----------
    tmp_path : path, optional
        Directory for the browser's config and cache (default: a temporary directory).
    width, height : int
        Viewport size in pixels.
    timeout_ms : float
        Default timeout of the page's waits and navigations.

    Yields
    ------
    playwright.sync_api.Page
        With ``page.blocked_requests``: the URLs to other hosts that were aborted, and
        ``page.console_errors``: (url, message) of each console error, uncaught exception or
        response with an HTTP error status (its URL named).
    """
    executable = require_chromium()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory(prefix="ueejam-chromium-") as scratch:
        home = Path(tmp_path if tmp_path is not None else scratch)
        env = {
            **os.environ,
            "HOME": str(home),
            "XDG_CONFIG_HOME": str(home / "config"),
            "XDG_CACHE_HOME": str(home / "cache"),
        }
        with sync_playwright() as pw:
            browser = pw.chromium.launch(
                executable_path=str(executable), headless=True, args=list(CHROMIUM_ARGS), env=env
            )
            try:
                page = browser.new_page(viewport={"width": width, "height": height})
                page.set_default_timeout(timeout_ms)
                watch(page)
                yield page
            finally:
                browser.close()


def free_port() -> int:
    """A TCP port on 127.0.0.1 that nothing listens on now."""
    with socket.socket(socket.AF_INET, socket.SOCK_STREAM) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def wait_for_port(port: int, timeout: float = 60.0, alive=lambda: True) -> None:
    """Block until 127.0.0.1:``port`` accepts connections; ``alive()`` False (the server died) or timeout raise."""
    deadline = time.monotonic() + timeout
    while time.monotonic() < deadline:
        if not alive():
            raise RuntimeError(f"the server on port {port} exited before it answered")
        try:
            with socket.create_connection(("127.0.0.1", port), timeout=1.0):
                return
        except OSError:
            time.sleep(0.1)  # polling interval of the condition, not a synchronisation delay
    raise TimeoutError(f"nothing answered on 127.0.0.1:{port} within {timeout:g} s")


@contextmanager
def serve_directory(directory: Path | str) -> Iterator[str]:
    """Serve ``directory`` over HTTP on 127.0.0.1 (a thread); yields the base URL."""

    class Quiet(http.server.SimpleHTTPRequestHandler):
        def log_message(self, *args) -> None:  # keep the test output to the failures
            pass

    httpd = http.server.ThreadingHTTPServer(
        ("127.0.0.1", free_port()), functools.partial(Quiet, directory=str(directory))
    )
    thread = threading.Thread(target=httpd.serve_forever, daemon=True)
    thread.start()
    try:
        yield f"http://127.0.0.1:{httpd.server_address[1]}"
    finally:
        httpd.shutdown()


#: JavaScript: the elements of ``root`` that reach outside its content box (its width less
#: its padding) or scroll sideways; the outermost such element only, not its descendants,
#: and not MathJax's invisible copy of each formula for screen readers.
_OVERFLOW_JS = """root => {
  const box = root.getBoundingClientRect(), st = getComputedStyle(root);
  const left = box.left + parseFloat(st.paddingLeft), right = box.right - parseFloat(st.paddingRight);
  const found = [];
  for (const el of root.querySelectorAll('*')) {
    if (found.some(f => f.el.contains(el))) continue;
    if (el.closest('.MJX_Assistive_MathML')) continue;  // MathJax's copy for screen readers, clipped to 1 px
    const r = el.getBoundingClientRect(), cs = getComputedStyle(el);
    if (r.width === 0 || r.height === 0 || cs.visibility === 'hidden') continue;
    const scrolls = (cs.overflowX === 'auto' || cs.overflowX === 'scroll') && el.scrollWidth > el.clientWidth + 1;
    if (r.left < left - 1 || r.right > right + 1 || scrolls) {
      found.push({el, tag: el.tagName.toLowerCase(), cls: String(el.className.baseVal ?? el.className),
                  width: Math.round(r.width), scroll: scrolls ? el.scrollWidth : null,
                  text: (el.innerText || el.getAttribute('src') || '').slice(0, 80)});
    }
  }
  return {column: Math.round(right - left), found: found.map(({el, ...rest}) => rest)};
}"""


def overflowing(page, selector: str = "article.bd-article") -> dict:
    """The column width (px) of ``selector`` and its elements wider than the column or scrolling sideways."""
    return page.eval_on_selector(selector, _OVERFLOW_JS)


def _luminance(rgb) -> float:
    """WCAG relative luminance of an (r, g, b) colour in 0..255."""

    def lin(c: float) -> float:
        c = c / 255
        return c / 12.92 if c <= 0.03928 else ((c + 0.055) / 1.055) ** 2.4

    r, g, b = (lin(c) for c in rgb[:3])
    return 0.2126 * r + 0.7152 * g + 0.0722 * b


def contrast_ratio(fg, bg) -> float:
    """WCAG contrast ratio of two (r, g, b) colours: 1 (none) to 21 (black on white)."""
    hi, lo = sorted((_luminance(fg), _luminance(bg)), reverse=True)
    return (hi + 0.05) / (lo + 0.05)


#: JavaScript: the text colour and the effective background (the first opaque one of the
#: element and its ancestors) of each element matched by the selector.
_COLOURS_JS = r"""els => els.filter(e => e.innerText.trim()).map(e => {
  const rgb = c => c.match(/[\d.]+/g).map(Number);
  let bg = null;
  for (let a = e; a; a = a.parentElement) {
    const c = rgb(getComputedStyle(a).backgroundColor);
    if (c.length < 4 || c[3] > 0.5) { bg = c; break; }
  }
  return {text: e.innerText.trim().slice(0, 40), fg: rgb(getComputedStyle(e).color), bg: bg || [255, 255, 255]};
})"""


def text_contrasts(page, selector: str) -> list[tuple[str, float]]:
    """(text, contrast ratio of its colour against its background) of each non-empty element matched."""
    return [(c["text"], contrast_ratio(c["fg"], c["bg"])) for c in page.eval_on_selector_all(selector, _COLOURS_JS)]


def watch(page):
    """Record ``page``'s console errors, failed responses (``page.console_errors``) and its requests to other
    hosts, which are refused (``page.blocked_requests``); returns the page."""
    page.blocked_requests, page.console_errors = [], []
    page.on("console", lambda m: m.type == "error" and page.console_errors.append((page.url, m.text)))
    page.on("pageerror", lambda exc: page.console_errors.append((page.url, str(exc))))
    page.on(  # the console's "Failed to load resource" does not say which: name it
        "response",
        lambda r: r.status >= 400 and page.console_errors.append((page.url, f"HTTP {r.status}: {r.url}")),
    )

    def route(r) -> None:
        if _is_local(r.request.url):
            r.continue_()
        else:
            page.blocked_requests.append(r.request.url)
            r.abort()

    page.route("**/*", route)
    return page

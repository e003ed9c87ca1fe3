"""Headless Chromium for the browser tests: launch (Debian's /usr/bin/chromium, never a
downloaded browser), skip or fail when it is missing, and small helpers for local servers.

Tests that import this are marked ``@pytest.mark.browser``. Without /usr/bin/chromium they
are skipped, unless ``UEEJAM_REQUIRE_BROWSER=1`` (CI), where they fail with the reason.

The pages are served from loopback only: :func:`chromium_page` aborts every request to
another host (there is no network here, and a page must not need one), and records them in
``page.blocked_requests``.
"""

from __future__ import annotations

import os
import socket
import tempfile
import time
import urllib.parse
from collections.abc import Iterator
from contextlib import contextmanager
from pathlib import Path

import pytest

#: The browser the tests drive (Debian's package; Playwright's own downloads are never used).
CHROMIUM = Path("/usr/bin/chromium")
#: Chromium flags that keep it from hanging on a closed network or needing a sandbox or GPU.
CHROMIUM_ARGS = ("--headless", "--no-sandbox", "--disable-gpu", "--disable-quic", "--no-first-run",
                 "--disable-background-networking", "--disable-component-update", "--disable-sync")
_LOCAL_HOSTS = {"127.0.0.1", "localhost", "::1", "[::1]"}


def require_chromium() -> Path:
    """The Chromium executable; skips the test if it is missing (fails if UEEJAM_REQUIRE_BROWSER=1)."""
    if CHROMIUM.is_file() and os.access(CHROMIUM, os.X_OK):
        return CHROMIUM
    reason = f"{CHROMIUM} is missing (install Debian's chromium: apt-get install chromium)"
    if os.environ.get("UEEJAM_REQUIRE_BROWSER") == "1":
        pytest.fail(f"UEEJAM_REQUIRE_BROWSER=1 but {reason}", pytrace=False)
    pytest.skip(reason)


def _is_local(url: str) -> bool:
    parts = urllib.parse.urlsplit(url)
    return parts.scheme in ("data", "blob", "about") or parts.hostname in _LOCAL_HOSTS


@contextmanager
def chromium_page(tmp_path: Path | str | None = None, *, width: int = 1400, height: int = 1000,
                  timeout_ms: float = 60_000) -> Iterator:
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
        With ``page.blocked_requests``: the URLs to other hosts that were aborted.
    """
    executable = require_chromium()
    from playwright.sync_api import sync_playwright

    with tempfile.TemporaryDirectory(prefix="ueejam-chromium-") as scratch:
        home = Path(tmp_path if tmp_path is not None else scratch)
        env = {**os.environ, "HOME": str(home), "XDG_CONFIG_HOME": str(home / "config"),
               "XDG_CACHE_HOME": str(home / "cache")}
        with sync_playwright() as pw:
            browser = pw.chromium.launch(executable_path=str(executable), headless=True, args=list(CHROMIUM_ARGS),
                                         env=env)
            try:
                page = browser.new_page(viewport={"width": width, "height": height})
                page.set_default_timeout(timeout_ms)
                page.blocked_requests = []

                def route(r) -> None:
                    if _is_local(r.request.url):
                        r.continue_()
                    else:
                        page.blocked_requests.append(r.request.url)
                        r.abort()

                page.route("**/*", route)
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

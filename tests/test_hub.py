"""A real JupyterHub on this machine (``deploy/jupyterhub_config.py``), two students in headless Chromium.

The hub, its proxy and the idle culler run as the deployment sets them up (benchmarks.hub.start_hub:
loopback ports, a fresh directory, a short cull timeout). Each student signs in with an account of
their own; the hub spawns their server, which opens on the explorer (Voila's extension). One changes
T and gets the figure; the other types a refused T and sees the library's message, while the first
student's page goes on working. A reload gets the student's own kernel back (the server's pre-run
kernel, ueejam.classroom.hub_kernels), the page as they left it; a refused setting is never kept
for a new kernel. No request leaves the machine and no page logs a console error. While they work, the
test marks their servers active, as the lecturer's pre-start does; when the tabs close, the culler stops
both servers. The hub's bench (``python -m benchmarks classroom --server hub``)
prints the times; this test asserts none.
"""

from __future__ import annotations

import json
import os
import threading
import time

import pytest
from browser_support import chromium_page, require_chromium, watch

from benchmarks.classroom import _STATE, _STATE_JS, HUB_CULL_S, INVALID, _free_ports, server_log_errors
from benchmarks.hub import HUB_MISSING, PASSWORD, hub_installed, hub_servers, start_hub, stop_hub, wait_for_hub
from ueejam.classroom.hub import mark_active, settings_path

pytestmark = [pytest.mark.server, pytest.mark.browser]

#: Seconds a page may take (a spawn, the notebook's run and a solve on two shared cores).
APP_TIMEOUT_MS = 300_000
#: The test hub's idle timeout: short, so that the culler's work is seen within the test. While the
#: students work, the test marks their servers active every :data:`IN_SESSION_S` seconds, as the lecturer's
#: pre-start does (``ueejam.classroom.hub.mark_active``): a kernel busy solving sends no message, and a
#: first figure on a fresh machine (an empty store of compiled problems, the book building beside it) has
#: taken longer than 30 s, long enough for a short culler to take a server whose page still waited.
CULL_S = 20
#: How often the test marks the running servers active while the students work.
IN_SESSION_S = 5.0


def require_hub() -> None:
    """Skip without the hub's packages (fail in CI, UEEJAM_REQUIRE_BROWSER=1)."""
    if hub_installed():
        return
    if os.environ.get("UEEJAM_REQUIRE_BROWSER") == "1":
        pytest.fail(f"UEEJAM_REQUIRE_BROWSER=1 but {HUB_MISSING}", pytrace=False)
    pytest.skip(HUB_MISSING)


def _second_student(page):
    """A page in a browser context of its own (its own cookies: another account), watched as ``page`` is."""
    other = page.context.browser.new_context(viewport=page.viewport_size).new_page()
    other.set_default_timeout(APP_TIMEOUT_MS)
    return watch(other)


def _sign_in(page, hub, student: str) -> None:
    page.goto(f"{hub.url}/hub/login")
    page.fill("#username_input", student)
    page.fill("#password_input", PASSWORD)
    page.click("#login_submit")


def _wait(page, log, what: str, generation: int = 0, state: str = "ready") -> int:
    """Wait for the app's status past ``generation`` in ``state``; returns its generation."""
    t0 = time.monotonic()
    try:
        handle = page.wait_for_function(_STATE_JS, arg=[generation, None], timeout=APP_TIMEOUT_MS, polling=200)
    except Exception as error:
        tail = log.read_text()[-6000:]
        raise AssertionError(f"{what}: no app after {time.monotonic() - t0:.0f} s\n{tail}") from error
    assert handle.json_value() == state, f"{what}: {page.inner_text(_STATE)}"
    print(f"{what}: {state} in {time.monotonic() - t0:.1f} s")
    return int(page.get_attribute(_STATE, "data-generation"))


def _set_T(page, value: float) -> None:
    readout = page.locator(".ueejam-T .widget-readout").first
    readout.click()
    page.keyboard.press("Control+A")
    page.keyboard.type(f"{value:g}")
    page.keyboard.press("Enter")
    readout.evaluate("el => el.blur()")


class _InSession:
    """Marks every running server of ``hub`` active each :data:`IN_SESSION_S` s until :meth:`end` (a thread)."""

    def __init__(self, hub):
        self.hub, self.refused, self._end = hub, [], threading.Event()
        self._thread = threading.Thread(target=self._run, name="in-session", daemon=True)
        self._thread.start()

    def _run(self) -> None:
        while not self._end.wait(IN_SESSION_S):
            self.refused += mark_active(self.hub.url, self.hub.lecturer_token, sorted(hub_servers(self.hub)))

    def stop(self) -> None:
        """Stop marking: the culler's clock runs from the servers' own last activity."""
        self._end.set()
        self._thread.join()

    def end(self) -> None:
        """Stop marking, and check that no mark was refused."""
        self.stop()
        assert not self.refused, f"the hub refused to mark {sorted(set(self.refused))} active"


def _kernel_of(page) -> str:
    return page.evaluate("() => JSON.parse(document.getElementById('jupyter-config-data').textContent).kernelId")


def _T(page) -> float:
    return float(page.locator(".ueejam-T .widget-readout").first.inner_text())


def test_two_students_on_a_real_hub_each_in_their_own_server_until_the_culler_frees_them(tmp_path):
    require_chromium()
    require_hub()
    assert CULL_S < HUB_CULL_S  # the test's own, shorter than the bench's
    t_start = time.monotonic()
    log = tmp_path / "hub.log"
    with open(log, "w") as out:
        hub = start_hub(tmp_path / "hub", _free_ports(3), CULL_S, out)
    session = None
    try:
        wait_for_hub(hub)
        session = _InSession(hub)
        with chromium_page(tmp_path, timeout_ms=APP_TIMEOUT_MS) as alice:
            bob = _second_student(alice)
            _sign_in(alice, hub, "alice")
            a = _wait(alice, log, "alice's first figure (her server spawned)")
            assert alice.url.startswith(hub.app_url("alice"))  # her own server, on the explorer
            _sign_in(bob, hub, "bob")
            b = _wait(bob, log, "bob's first figure")
            assert bob.url.startswith(hub.app_url("bob"))
            assert set(hub_servers(hub)) == {"alice", "bob"}

            _set_T(alice, 180)
            a = _wait(alice, log, "alice: T = 180 s", a)
            css, value, message = INVALID
            assert css == "ueejam-T"
            _set_T(bob, value)
            b = _wait(bob, log, f"bob: T = {value:g} s refused", b, state="error")
            assert message in bob.inner_text(_STATE)
            assert "error" not in alice.get_attribute(_STATE, "data-state")  # the refusal stays with bob
            _set_T(alice, 220)
            _wait(alice, log, "alice: T = 220 s, after bob's refusal", a)

            kernels = {"alice": _kernel_of(alice), "bob": _kernel_of(bob)}
            alice.reload()
            _wait(alice, log, "alice's reload")
            assert _T(alice) == 220.0  # her last solved setting, kept in her home
            bob.reload()
            # his own kernel back, so his page as he left it: the refusal and its message, his T still typed
            _wait(bob, log, "bob's reload", state="error")
            assert message in bob.inner_text(_STATE) and _T(bob) == value
            # each reload got its own kernel back (ueejam.classroom.hub_kernels), not a new run of the notebook
            assert {"alice": _kernel_of(alice), "bob": _kernel_of(bob)} == kernels

            kept = json.loads(settings_path(hub.directory / "homes" / "alice").read_text())
            assert kept["T"] == 220.0
            # the refused T was never kept: a new kernel (a culled server's) starts from his last good setting
            assert not settings_path(hub.directory / "homes" / "bob").is_file() or (
                json.loads(settings_path(hub.directory / "homes" / "bob").read_text())["T"] == 200.0
            )
            session.end()
            for page in (alice, bob):
                assert page.blocked_requests == []  # nothing asked of another host
                assert page.console_errors == []
                page.close(run_before_unload=True)
        t_closed = time.monotonic()
        deadline = t_closed + 2 * CULL_S + 90
        while (running := hub_servers(hub)) and time.monotonic() < deadline:
            time.sleep(2.0)  # polling interval of the condition
        assert running == {}, f"the culler left {sorted(running)} running\n{log.read_text()[-4000:]}"
        print(f"both servers culled {time.monotonic() - t_closed:.0f} s after the tabs closed")
    finally:
        if session is not None:
            session.stop()
        stop_hub(hub)
    errors = server_log_errors(log.read_text(), hub=True)
    assert errors == [], "\n".join(errors)
    print(f"the hub test took {time.monotonic() - t_start:.0f} s")

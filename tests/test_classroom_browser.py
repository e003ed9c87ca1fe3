"""A short class in headless Chromium: 3 students for 30 s against ``python -m ueejam classroom``.

The load test of ``python -m benchmarks classroom`` (:func:`benchmarks.classroom.bench_classroom`),
small: one student first sets an invalid flight time, the others only valid ones. Every
student must see a first figure and at least one updated figure, the invalid setting
must show that student the library's message, and every other student must get an
updated figure after it (their pages kept working); the student's own page recovers.
Closing the tabs must free their kernels. Timings are printed by the bench command,
never asserted here.
"""

from __future__ import annotations

import json
import time
from contextlib import contextmanager

import pytest
from browser_support import chromium_page, free_port, require_chromium

from benchmarks.classroom import (
    _STATE,
    _STATE_JS,
    _wait_kernels,
    bench_classroom,
    record_of,
    server_log_errors,
    wait_until_warm,
)
from ueejam.classroom.server import ClassResults, ServerSettings, start_server, stop_server
from ueejam.classroom.voila_kernels import CLASS_FULL, KERNEL_PARAMETER

pytestmark = pytest.mark.browser


def test_a_short_class_in_chromium():
    require_chromium()
    out = bench_classroom(students=3, minutes=0.5, seed=0, invalid=1, verbose=False)
    assert out["errors"] == []
    students = out["students"]
    assert all(s.first_s is not None for s in students)
    assert all(0 < s.first_page_s <= s.first_s + 0.05 for s in students)  # the page's clock: within the bench's
    for s in students:  # on the page's way: its HTML, then its kernel's websocket, then the figure
        assert 0 < s.html_page_s < s.connected_page_s < s.first_page_s
        # the page's clock placed on the bench's: its navigation starts after the bench's goto, and it
        # shows the figure before the bench sees it (Unix time on both sides, within a few ms)
        assert s.start_lag_s > -0.05 and s.seen_lag_s > -0.05
    assert all(len(s.updates_s) >= 1 for s in students)
    for s in students:  # the kernel's part is within the page's time, which is within the bench's (from Enter)
        assert len(s.updates_page_s) == len(s.updates_kernel_s) == len(s.updates_s)
        for kernel, page, seen in zip(s.updates_kernel_s, s.updates_page_s, s.updates_s, strict=True):
            assert 0 < kernel < page <= seen + 0.05
    refused = students[0]
    assert refused.invalid_at is not None
    for other in students[1:]:
        assert any(done > refused.invalid_at for done in other.update_done_at)
    assert any(done > refused.invalid_at for done in refused.update_done_at)  # and that page recovered
    assert out["hits"] + out["misses"] >= 4
    assert out["kernels_left"] <= out["spares"]  # closed tabs shut their kernels down: the pool's spares are left
    record = json.loads(json.dumps(record_of(out, 0.5, 0, invalid=1)))  # what --record keeps, as it keeps it
    assert record["students"] == 3 and record["errors"] == 0
    assert record["runs"][0]["first"] == record["first"] == pytest.approx(out["first"], rel=1e-12)
    assert record["first_page"]["n"] == record["connected_page"]["n"] == record["seen_lag"]["n"] == 3
    assert record["figures_drawn"] + record["figures_reused"] >= out["hits"] + out["misses"]
    assert record["host_loop_s"] == out["host_loop_s"] > 0 and 0 <= record["steal"] < 1  # the host's gauge


# ----------------------------------------------------------------------------- reloads and a full class
APP_TIMEOUT_MS = 120_000


@contextmanager
def class_server(tmp_path, **settings):
    """A class server on loopback (``ServerSettings(**settings)``), warm; yields (url, settings, log path)."""
    port = free_port()
    st = ServerSettings(port=port, directory=tmp_path / "class", **settings)
    log_path = tmp_path / "voila.log"
    with open(log_path, "w") as log:
        proc = start_server(st, log)
    try:
        wait_until_warm(proc, port, st.kernels, ClassResults(st.directory / "results"), timeout=120 + 60 * st.kernels)
        yield f"http://127.0.0.1:{port}/", st, log_path, proc
    finally:
        stop_server(proc)


def _wait_ready(page, log_path, what: str, generation: int = 0) -> int:
    """Wait for the app's figure (past ``generation``); returns the status line's generation. A page that
    hangs fails with what it was, how long it waited, and the server log's tail."""
    t0 = time.monotonic()
    try:
        page.wait_for_function(_STATE_JS, arg=[generation, None], timeout=APP_TIMEOUT_MS, polling=100)
    except Exception as error:
        tail = log_path.read_text()[-6000:]
        raise AssertionError(f"{what}: no app after {time.monotonic() - t0:.1f} s\n{tail}") from error
    assert page.locator(".ueejam-T").count() == 1, f"{what}: no app"
    print(f"{what}: the app and its figure in {time.monotonic() - t0:.1f} s")
    return int(page.get_attribute(_STATE, "data-generation"))


def _kernel_of(page) -> str:
    return page.evaluate("() => JSON.parse(document.getElementById('jupyter-config-data').textContent).kernelId")


def _flight_time(page) -> float:
    return float(page.locator(".ueejam-T .widget-readout").first.inner_text())


def test_a_class_of_2_kernels_shows_the_app_on_reloads_and_new_arrivals_from_this_machine_only(tmp_path):
    """5 reloads in a row, each of which gets its own kernel back, with the student's setting; then 5 new
    arrivals take the pool's kernels (2, then the refills): before the refills, the third page load found
    none (it hung)."""
    require_chromium()
    server = class_server(tmp_path, kernels=2)
    with server as (url, st, log_path, proc), chromium_page(timeout_ms=APP_TIMEOUT_MS) as page:
        page.goto(url)
        generation = _wait_ready(page, log_path, "the first load")
        readout = page.locator(".ueejam-T .widget-readout").first
        readout.click()
        page.keyboard.press("Control+A")
        page.keyboard.type("180")
        page.keyboard.press("Enter")
        readout.evaluate("el => el.blur()")
        _wait_ready(page, log_path, "T = 180 s", generation)
        kernel = _kernel_of(page)
        assert f"{KERNEL_PARAMETER}={kernel}" in page.url  # the page keeps its kernel in its address
        for reload in range(1, 6):
            page.reload()
            _wait_ready(page, log_path, f"reload {reload}")
            assert _kernel_of(page) == kernel and _flight_time(page) == 180.0  # its own kernel, as it was left
        kernels = {kernel}
        for arrival in range(1, 6):  # a new student each time (the address without a kernel): the pool's
            page.goto(url)
            _wait_ready(page, log_path, f"new arrival {arrival}")
            assert _kernel_of(page) not in kernels and _flight_time(page) == 200.0
            kernels.add(_kernel_of(page))
        assert page.blocked_requests == []  # nothing asked of another host (FontAwesome's CDN before)
        assert page.console_errors == []  # and no console error (the unload beacon's 403 before)
        page.close(run_before_unload=True)  # the tab closes: its kernel is shut down after the grace
        freed_within = st.disconnect_grace_s + 2 * st.cull_interval_s + 30
        assert _wait_kernels(proc.pid, st.spares, timeout=freed_within) <= st.spares  # only the pool's spares left
    log = log_path.read_text()
    assert log.count("handed back to its reloaded page") == 5
    assert server_log_errors(log) == []


def test_a_full_class_says_so_at_once_and_a_closed_tab_frees_its_kernel(tmp_path):
    """Memory for one kernel: a second tab gets the words "the class is full", not a page that hangs."""
    require_chromium()
    with class_server(tmp_path, kernels=1, memory_limit_gb=0.3) as (url, st, log_path, proc):
        assert st.max_kernels == 1
        with chromium_page(timeout_ms=APP_TIMEOUT_MS) as first:
            first.goto(url)
            _wait_ready(first, log_path, "the first tab")
            second = first.context.browser.new_page()  # another tab, another student
            t0 = time.monotonic()
            response = second.goto(url)
            assert response.status == 503 and time.monotonic() - t0 < 10  # at once
            assert CLASS_FULL + ": this server runs 1 kernels" in second.inner_text("body")
            second.close()
            first.close(run_before_unload=True)  # the tab closes: its beacon shuts its kernel down at once
            third = first.context.browser.new_page()
            deadline = time.monotonic() + st.disconnect_grace_s + 4 * st.cull_interval_s + 60
            while True:  # the kernel freed, the pool refilled at the next cull pass: the app again
                response = third.goto(url)
                if response.status == 200 or time.monotonic() > deadline:
                    break
                time.sleep(st.cull_interval_s)
            assert response.status == 200, third.inner_text("body")
            _wait_ready(third, log_path, "a tab after the first closed")
        log = log_path.read_text()
    assert CLASS_FULL + ": this server runs 1 kernels" in log
    assert [e for e in server_log_errors(log) if CLASS_FULL not in e] == []

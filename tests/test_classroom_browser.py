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

import pytest
from browser_support import require_chromium

from benchmarks.classroom import bench_classroom, record_of
from ueejam.classroom.records import SPARE_KERNELS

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
    assert out["kernels_left"] <= SPARE_KERNELS  # closed tabs shut their kernels down
    record = json.loads(json.dumps(record_of(out, 0.5, 0, invalid=1)))  # what --record keeps, as it keeps it
    assert record["students"] == 3 and record["errors"] == 0
    assert record["runs"][0]["first"] == record["first"] == pytest.approx(out["first"], rel=1e-12)
    assert record["first_page"]["n"] == record["connected_page"]["n"] == record["seen_lag"]["n"] == 3
    assert record["figures_drawn"] + record["figures_reused"] >= out["hits"] + out["misses"]
    assert record["host_loop_s"] == out["host_loop_s"] > 0 and 0 <= record["steal"] < 1  # the host's gauge

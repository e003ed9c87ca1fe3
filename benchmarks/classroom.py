"""A class under load: students in headless Chromium against the classroom server, measured.

``python -m benchmarks classroom --students N --minutes M [--seed S]`` runs
:func:`bench_classroom`. It starts the class's server (:mod:`ueejam.classroom.server`) on a
loopback port with a fresh shared directory and one pre-started kernel per student plus
:data:`SPARE_KERNELS`, waits until every kernel has run the notebook (the lecturer
starts the server before the class), then lets N students arrive within the first
:data:`ARRIVAL_S` seconds, each in a page and a browser context of its own, in headless
Chromiums of :data:`STUDENTS_PER_BROWSER` students each (Debian's :data:`CHROMIUM`
driven by Playwright, at niceness :data:`GENERATOR_NICE`; every request to another host
is refused).
Each student waits for the first figure, then every 10-30 s (seeded random) sets the
flight time T or jammer 1's x or y to another value of a coarse grid (:data:`GRID`), as
students dragging sliders with coarse steps, and waits for the updated figure. A
student who has made no change when the time is up makes one then. A change is typed
into the slider's readout and made with Enter (as a dragged slider makes it when
released): the update is timed from that Enter to the new figure and its status line,
as Playwright sees them and by the page's own clock, and the kernel's part of it (the
class's queue, the solve and the figure) is read off the status line. The first figure is
timed from the start of the page's navigation, as Playwright sees it and by the page's clock
too (whose origin is that start): the bench's own view adds the time it takes, through
Playwright on the same loaded cores, to start the page and to see the figure.

With ``--server hub`` the same class runs against a JupyterHub on this machine
(``deploy/jupyterhub_config.py``, started by :mod:`benchmarks.hub`): each student signs in with an
account of their own, their first load is timed from the sign-in (the hub spawns their server), and
after the run the bench waits for the hub's culler to stop every server; ``--server both`` runs the
class server and then the hub, one after the other.

Printed and returned: time to first figure and time from a change to the updated figure
(median, 95th percentile, worst), the class's cache hit rate over the run, errors (an
error state, a timeout, a script error or a traceback on a page, and the lines of the
server's log in :data:`SERVER_LOG_ERRORS`), the server's memory at the end and at its
peak (the sum of the resident set sizes of the server and its kernels, and their
proportional set size, which counts shared pages once), and its CPU time per student; and
how fast the host was: :func:`host_loop_s` timed before the run, and the share of CPU time
stolen by the hypervisor during it (:func:`steal_share`).
"""

from __future__ import annotations

import asyncio
import functools
import math
import os
import random
import re
import socket
import statistics
import subprocess
import tempfile
import threading
import time
import urllib.parse
import warnings
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np
import psutil

from ueejam.classroom.records import BEHAVIOURS, SPARE_KERNELS
from ueejam.classroom.server import SPARES, ClassResults, ServerSettings, start_server, stop_server

from .host import GAUGE_LOOP, host_loop_s, steal_share

#: Debian's package of the browser the load test and the browser tests drive: Chromium's
#: headless build (the same Blink and V8 as ``chromium``, without the desktop browser's
#: layers; the build Playwright itself runs headless). Playwright's downloads are never used.
#: These browsers share the server's cores (in a class they would be the students' own), and
#: a cold explorer page costs this build about half the CPU of ``chromium --headless``
#: (measured one cold page at a time against a warm server: 2.2-2.5 CPU-s against 4.1-4.9).
CHROMIUM_PACKAGE = "chromium-headless-shell"
#: Its executable.
CHROMIUM = Path("/usr/bin") / CHROMIUM_PACKAGE
#: What to say when it is missing.
CHROMIUM_MISSING = f"{CHROMIUM} is missing (install Debian's {CHROMIUM_PACKAGE}: apt-get install {CHROMIUM_PACKAGE})"
#: Chromium flags that keep it from hanging on a closed network or needing a sandbox or GPU.
CHROMIUM_ARGS = (
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-quic",
    "--no-first-run",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
)
#: Hosts a page may load from: this machine only.
LOCAL_HOSTS = frozenset({"127.0.0.1", "localhost", "::1", "[::1]"})
#: Chromium flag: every host name but this machine's fails to resolve (no request leaves it).
LOOPBACK_ONLY = "--host-resolver-rules=MAP * ~NOTFOUND, EXCLUDE localhost, EXCLUDE 127.0.0.1"
#: Niceness of the load generator (Playwright's driver and Chromium). In a class the students'
#: browsers run on their own machines; here they share the server's cores, so the server's
#: work goes first and the browsers take the cores it leaves.
GENERATOR_NICE = 10
#: Students per Chromium (each in a context of its own). In a class every student has a
#: browser of their own; here one Chromium for a whole class makes its browser process, which
#: carries every page's network and IPC, the bottleneck of the updates, and one Chromium
#: per student takes the machine's memory (a record's ``machine`` and ``memory_gb`` say what a
#: run of this bench had and took), so a few share one.
STUDENTS_PER_BROWSER = 5
#: In a "real" class (``ueejam.classroom.records.BEHAVIOURS``) each student also reloads their page
#: once, at a random time; SECOND_TAB_SHARE of them open a second tab and close it after its
#: figure; LATE_SHARE of them arrive LATE_S late.
#: In a "real" class: the share of students who arrive late, and how late (s; or at two thirds of
#: a shorter run).
LATE_SHARE, LATE_S = 0.1, 120.0
#: In a "real" class: the share of students who open a second tab of the app (and close it).
SECOND_TAB_SHARE = 0.1
#: Students arrive within this many seconds of the start (or the first third of a shorter run).
ARRIVAL_S = 60.0
#: Seconds between a student's changes: uniform in this range.
INTERVAL_S = (10.0, 30.0)
#: The values a student picks from: slider (CSS class of the widget) -> grid.
GRID = {
    "ueejam-T": (160.0, 180.0, 200.0, 220.0, 240.0),
    "ueejam-jammer-x": (-200.0, -100.0, 0.0, 100.0, 200.0),
    "ueejam-jammer-y": (0.0, 100.0, 200.0, 300.0, 400.0),
}
#: An invalid setting (a flight too short to reach the end point) and the library's message for it.
INVALID = ("ueejam-T", 6.0, "T is too short")
#: The bench's idle time before a closed page's kernel is shut down (short, to check it within the run).
CULL_S = 20.0
#: Seconds a page may take for its first figure, and a change for its update, before it counts as an error.
FIRST_TIMEOUT_S, UPDATE_TIMEOUT_S = 180.0, 120.0
#: Lines of the server's log that mean a page was served wrong or a kernel failed; each counts as an error.
SERVER_LOG_ERRORS = ("Timeout waiting for IOPub output", "ERROR |", "Traceback (most recent call last)")
#: What Voila logs when it is told to stop (SIGTERM or SIGINT): the end of the class in its log.
SERVER_STOPPING = "] Handle signal "
#: On a hub's log (the hub's, the proxy's and every student's server's): the lines of an error.
HUB_LOG_ERRORS = ("[E ",)
#: What the hub logs once it serves: the start of the class in its log.
HUB_RUNNING = "JupyterHub is now running at"
#: What the hub logs when it is told to stop: the end of the class in its log.
HUB_STOPPING = "initiating shutdown"
#: Where ``--record`` keeps the class server's runs (the book's explorer page reads them, as
#: ``ueejam.classroom.records.RECORDS``).
RECORDS = Path(__file__).resolve().parent / "results" / "classroom-bench.json"
#: The hub's idle time before the culler stops a student's server: longer than a student's pause between
#: two changes (:data:`INTERVAL_S`), which the hub does not see as activity, and than a server's first
#: page takes when a class arrives at once (a shorter cull stops servers under pages still loading:
#: "424" on the page; ``python -m benchmarks classroom --server hub`` counts those as errors).
HUB_CULL_S = 120
#: Where a class is served: the class server (``python -m ueejam classroom``), or a JupyterHub with a server
#: per student (``deploy/jupyterhub_config.py``).
SERVERS = ("classroom", "hub")
_STATE = ".ueejam-status .ueejam-state"
_STATE_JS = """([gen, notSrc]) => {
    const el = document.querySelector('.ueejam-status .ueejam-state');
    const img = document.querySelector('.ueejam-figure');
    if (!el || Number(el.dataset.generation) <= gen) return false;
    if (el.dataset.state === 'error') return 'error';
    if (el.dataset.state !== 'ready') return false;
    return img && img.complete && img.naturalWidth > 0 && img.src !== notSrc ? 'ready' : false;
}"""
#: Installed in every page before its scripts run: the page's own clock (``performance.now()``, ms) at
#: each Enter (a slider's typed value is committed), each figure loaded (by ``src``) and each status
#: line shown (by generation and state).
_CLOCK_JS = """(() => {
    const t = window.__ueejamClock = {enter: null, img: {}, status: {}, connected: null};
    const WS = window.WebSocket;  // the kernel's websocket: when it opened (the app's scripts had run)
    window.WebSocket = class extends WS {
        constructor(...args) {
            super(...args);
            if (String(args[0]).includes('/channels'))
                this.addEventListener('open', () => { if (t.connected === null) t.connected = performance.now(); });
        }
    };
    document.addEventListener('keydown', e => { if (e.key === 'Enter') t.enter = performance.now(); }, true);
    document.addEventListener('load', e => {
        const el = e.target;
        if (el.classList && el.classList.contains('ueejam-figure')) t.img[el.src] = performance.now();
    }, true);
    new MutationObserver(() => {
        const el = document.querySelector('.ueejam-status .ueejam-state');
        const key = el && el.dataset.generation + ':' + el.dataset.state;
        if (key && !(key in t.status)) t.status[key] = performance.now();
    }).observe(document, {childList: true, subtree: true});
    // when generation gen's figure (src) and its "ready" status line were both shown
    t.shown = (gen, src) => Math.max(t.status[gen + ':ready'], t.img[src]);
})()"""
#: An update by the page's clock (s, from the last Enter to its figure and status line both shown),
#: and the kernel's part of it (the status line's ``data-seconds``).
_CLOCK_READ_JS = """([gen, src]) => {
    const t = window.__ueejamClock;
    const el = document.querySelector('.ueejam-status .ueejam-state');
    return [(t.shown(gen, src) - t.enter) / 1000, Number(el.dataset.seconds)];
}"""
#: The first figure by the page's clock (s, from the start of the page's navigation, the clock's
#: origin, to its figure and status line both shown): what the student waits, without the time
#: the bench (through Playwright, on the same loaded cores) takes to start the page and to see it;
#: on the way, when the page's HTML had arrived and when its websocket to the kernel opened; and the
#: clock's origin as Unix time, which places the page's clock on the bench's.
_FIRST_READ_JS = """([gen, src]) => {
    const t = window.__ueejamClock, nav = performance.getEntriesByType('navigation')[0];
    return [t.shown(gen, src), nav ? nav.responseEnd : NaN, t.connected === null ? NaN : t.connected,
            performance.timeOrigin].map(x => x / 1000);
}"""


def is_local(url: str) -> bool:
    """Whether a page's request stays on this machine."""
    parts = urllib.parse.urlsplit(url)
    return parts.scheme in ("data", "blob", "about") or parts.hostname in LOCAL_HOSTS


@dataclass
class Student:
    """What one simulated student saw."""

    index: int
    first_s: float | None = None
    first_at: float | None = None  # monotonic time of the first figure
    first_page_s: float | None = None  # the same by the page's own clock (None: not timed on the page)
    html_page_s: float | None = None  # by the page's clock: its HTML arrived (the server's first answer)
    connected_page_s: float | None = None  # by the page's clock: its websocket to the kernel opened
    start_lag_s: float | None = None  # from the bench's goto to the page's navigation starting
    seen_lag_s: float | None = None  # from the page showing its first figure to the bench seeing it
    updates_s: list[float] = field(default_factory=list)  # from the Enter that commits a change to its figure
    updates_page_s: list[float] = field(default_factory=list)  # the same by the page's own clock
    updates_kernel_s: list[float] = field(default_factory=list)  # the kernel's part: queue, solve and figure
    update_done_at: list[float] = field(default_factory=list)  # monotonic time of each completed update
    invalid_at: float | None = None  # monotonic time the invalid setting showed its error
    left_at: float | None = None  # monotonic time the student closed the page
    loads_s: list[float] = field(default_factory=list)  # every page load to its first figure: first, reload, tab
    loads_page_s: list[float] = field(default_factory=list)  # the same by the page's clock
    loads_kind: list[str] = field(default_factory=list)  # "first", "reload" or "tab"
    console_errors: int = 0  # the console's errors on every page of the student
    errors: list[str] = field(default_factory=list)
    console: list[str] = field(default_factory=list)  # the page's console errors and warnings, and its websockets


def _tree(proc: psutil.Process) -> list[psutil.Process]:
    try:
        return [proc, *proc.children(recursive=True)]
    except psutil.NoSuchProcess:
        return []


def server_usage(pid: int, pss: bool = False) -> dict:
    """Memory (bytes; RSS sum, and PSS sum if ``pss``), CPU seconds and kernel count of a server's process tree."""
    rss = pss_sum = cpu = 0.0
    kernels, singleusers = [], []
    for p in _tree(psutil.Process(pid)):
        try:
            with p.oneshot():
                mem = p.memory_full_info() if pss else p.memory_info()
                t = p.cpu_times()
                cmd = " ".join(p.cmdline())
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
        rss += mem.rss
        pss_sum += getattr(mem, "pss", 0)
        cpu += t.user + t.system
        if "ipykernel" in cmd:
            kernels.append(mem.rss)
        elif "jupyterhub.singleuser" in cmd:
            singleusers.append(mem.rss)
    return dict(
        rss=rss,
        pss=pss_sum if pss else None,
        cpu_s=cpu,
        kernels=len(kernels),
        kernel_rss_median=statistics.median(kernels) if kernels else 0.0,
        singleusers=len(singleusers),
        singleuser_rss_median=statistics.median(singleusers) if singleusers else 0.0,
    )


class _Sampler(threading.Thread):
    """Every ``period`` s: the server's peak memory (RSS sum; PSS sum at that moment), and the
    CPU seconds of the load generator (this process, Playwright's driver and Chromium)."""

    def __init__(self, pid: int, period: float = 5.0):
        super().__init__(daemon=True)
        self.pid, self.period = pid, period
        self.peak = self.peak_pss = self.kernel_rss_median = self.singleuser_rss_median = 0.0
        self._generator: dict[int, float] = {}
        self._server: dict[int, float] = {}  # CPU seconds of each process seen, kept after it exits
        self._halt = threading.Event()
        self._sample_generator()
        self._generator0, self._server0 = self.generator_cpu_s, self.server_cpu_s

    @property
    def generator_cpu_s(self) -> float:
        return sum(self._generator.values())

    @property
    def server_cpu_s(self) -> float:
        return sum(self._server.values())

    def _sample_generator(self) -> None:
        server = _tree(psutil.Process(self.pid))
        pids = {p.pid for p in server}
        for group, procs in (
            (self._server, server),
            (self._generator, [p for p in _tree(psutil.Process()) if p.pid not in pids]),
        ):
            for p in procs:
                try:
                    t = p.cpu_times()
                except (psutil.NoSuchProcess, psutil.AccessDenied):
                    continue
                group[p.pid] = max(group.get(p.pid, 0.0), t.user + t.system)

    def run(self) -> None:
        while not self._halt.is_set():
            usage = server_usage(self.pid, pss=True)
            if usage["rss"] > self.peak:
                self.peak, self.peak_pss = usage["rss"], usage["pss"]
                self.kernel_rss_median = usage["kernel_rss_median"]
                self.singleuser_rss_median = usage["singleuser_rss_median"]
            self._sample_generator()
            self._halt.wait(self.period)

    def stop(self) -> None:
        self._halt.set()
        self.join(timeout=30)


def _wait_kernels(pid: int, target: int, timeout: float) -> int:
    """Wait (up to ``timeout`` s) until at most ``target`` kernels run; returns how many do."""
    deadline = time.monotonic() + timeout
    while (n := server_usage(pid)["kernels"]) > target and time.monotonic() < deadline:
        time.sleep(1.0)
    return n


def wait_until_warm(proc, port: int, kernels: int, results: ClassResults, timeout: float) -> float:
    """Block until the server answers, all ``kernels`` exist and have asked for their first result, and the
    server is quiet (under 10% of a core for 3 s); returns the seconds it took."""
    t0 = time.monotonic()
    deadline = t0 + timeout
    while True:
        if proc.poll() is not None:
            raise RuntimeError(f"the server exited (status {proc.returncode}) while warming up")
        if time.monotonic() > deadline:
            raise TimeoutError(f"the server was not warm within {timeout:g} s")
        try:
            socket.create_connection(("127.0.0.1", port), timeout=1.0).close()
            answers = True
        except OSError:
            answers = False
        usage = server_usage(proc.pid)
        asked = sum(results.lookups().values())
        if answers and usage["kernels"] >= kernels and asked >= kernels:
            before = usage["cpu_s"]
            time.sleep(3.0)
            if server_usage(proc.pid)["cpu_s"] - before < 0.3:
                return time.monotonic() - t0
        else:
            time.sleep(1.0)


async def _set_slider(page, css: str, value: float) -> float:
    """Type ``value`` into a slider's readout and commit it with Enter; returns the monotonic time of the Enter."""
    readout = page.locator(f".{css} .widget-readout").first
    await readout.click()
    await page.keyboard.press("Control+A")
    await page.keyboard.type(f"{value:g}")
    t = time.monotonic()
    await page.keyboard.press("Enter")
    # and leaves the field, as a dragged slider would: a caret left blinking in 30 pages repaints
    # them all twice a second, work a student's own laptop does in a class, not these shared cores
    await readout.evaluate("el => el.blur()")
    return t


async def _slider_value(page, css: str) -> float:
    text = await page.locator(f".{css} .widget-readout").first.inner_text()
    return float(text.replace("\u2212", "-"))  # the readout writes a minus sign, not a hyphen


async def _wait_state(page, generation: int, not_src: str | None, timeout_s: float) -> tuple[str, int, str]:
    handle = await page.wait_for_function(_STATE_JS, arg=[generation, not_src], timeout=timeout_s * 1000, polling=100)
    state = await handle.json_value()
    el = page.locator(_STATE)
    return state, int(await el.get_attribute("data-generation")), await page.get_attribute(".ueejam-figure", "src")


async def _load(page, st: Student, kind: str, url: str | None, enter=None) -> tuple[int, str] | None:
    """Open (``url``, or ``await enter(page)``: a hub's login) or reload the page and wait for its first
    figure, timed; (generation, src), or None (error)."""
    t0, t0_unix = time.monotonic(), time.time()
    if enter is not None:
        await enter(page)
    elif url is None:
        await page.reload(timeout=FIRST_TIMEOUT_S * 1000)
    else:
        await page.goto(url, timeout=FIRST_TIMEOUT_S * 1000)
    state, gen, src = await _wait_state(page, 0, None, FIRST_TIMEOUT_S)
    if state != "ready":
        st.errors.append(f"first figure ({kind}): {await page.inner_text(_STATE)}")
        return None
    seen, seen_unix = time.monotonic(), time.time()
    shown, html, connected, origin = (
        float(x) if isinstance(x, int | float) and math.isfinite(x) else None
        for x in await page.evaluate(_FIRST_READ_JS, [gen, src])
    )
    st.loads_s.append(seen - t0)
    st.loads_kind.append(kind)
    if shown is not None:
        st.loads_page_s.append(shown)
    if kind == "first":
        st.first_at, st.first_s = seen, seen - t0
        st.first_page_s, st.html_page_s, st.connected_page_s = shown, html, connected
        if shown is not None and origin is not None:
            st.start_lag_s, st.seen_lag_s = origin - t0_unix, seen_unix - (origin + shown)
    return gen, src


def _count_console(page, st: Student, t_open: float) -> None:
    """Keep a page's console errors and warnings in ``st.console``; count its errors and script errors."""

    def console(msg) -> None:
        if msg.type == "error":
            st.console_errors += 1
        if msg.type in ("error", "warning"):
            st.console.append(f"{time.monotonic() - t_open:6.1f} s {msg.type}: {msg.text[:300]}")

    page.on("pageerror", lambda exc: st.errors.append(f"script error: {exc}"))
    page.on("console", console)


async def _second_tab(context, url: str, st: Student) -> None:
    """The student opens the app in a second tab, waits for its figure and closes it (its beforeunload runs)."""
    tab = await context.new_page()
    _count_console(tab, st, time.monotonic())
    try:
        await _load(tab, st, "tab", url)
    finally:
        await tab.close(run_before_unload=True)


def _events(behaviour: str, index: int, rng: random.Random, students: int, start: float, end: float) -> list:
    """A "real" student's reload and second tab: (monotonic time, kind), between ``start`` and 30 s before ``end``."""
    if behaviour == "steady" or end - 30.0 <= start:
        return []
    events = [(rng.uniform(start, end - 30.0), "reload")]
    if index in _chosen(students, SECOND_TAB_SHARE, salt=1):
        events.append((rng.uniform(start, end - 30.0), "tab"))
    return sorted(events)


def _chosen(students: int, share: float, salt: int) -> set[int]:
    """``round(share * students)`` of the students, the same ones for a given class size."""
    count = round(share * students)
    return set(random.Random(f"{students}:{salt}").sample(range(students), count))


async def _student(
    browser,
    url: str,
    st: Student,
    arrive_s: float,
    end: float,
    rng: random.Random,
    invalid: bool,
    interval: tuple[float, float],
    behaviour: str = "steady",
    students: int = 1,
    enter=None,
) -> None:
    await asyncio.sleep(arrive_s)
    context = await browser.new_context(viewport={"width": 1400, "height": 1000})  # a browser of its own
    await context.add_init_script(_CLOCK_JS)
    page = await context.new_page()
    t_open = time.monotonic()
    _count_console(page, st, t_open)
    frames = {"sent": 0, "received": 0, "last": ""}  # the kernel's websocket: what a stalled page last heard

    def frame(kind: str, payload: str | bytes) -> None:
        frames[kind] += 1
        text = payload if isinstance(payload, str) else payload.decode("utf-8", "replace")
        m = re.search(r'"msg_type":\s*"([a-z_]+)"', text)
        frames["last"] = f"{time.monotonic() - t_open:.1f} s: {kind} {m.group(1) if m else f'{len(text)} bytes'}"

    def websocket(ws) -> None:
        st.console.append(f"{time.monotonic() - t_open:6.1f} s websocket {ws.url}")
        ws.on("framesent", lambda p: frame("sent", p))
        ws.on("framereceived", lambda p: frame("received", p))
        ws.on("close", lambda _ws: st.console.append(f"{time.monotonic() - t_open:6.1f} s websocket closed"))

    page.on("websocket", websocket)
    pending: dict = {}  # requests in flight -> when they started: what a page that never loads waits for
    page.on("request", lambda r: pending.__setitem__(r, time.monotonic() - t_open))
    page.on("requestfinished", lambda r: pending.pop(r, None))
    page.on("requestfailed", lambda r: pending.pop(r, None))
    try:
        loaded = await _load(page, st, "first", url, enter)
        if loaded is None:
            return
        gen, src = loaded
        events = _events(behaviour, st.index, rng, students, st.first_at + 5.0, end)
        if invalid:
            css, value, message = INVALID
            await _set_slider(page, css, value)
            state, gen, _ = await _wait_state(page, gen, None, UPDATE_TIMEOUT_S)
            text = await page.inner_text(_STATE)
            if state != "error" or message not in text:
                st.errors.append(f"invalid setting not refused: {text}")
            st.invalid_at = time.monotonic()
            await _set_slider(page, css, GRID[css][2])  # back to a valid value, then as everyone else
            state, gen, src = await _wait_state(page, gen, None, UPDATE_TIMEOUT_S)
        while True:
            now = time.monotonic()
            wait = rng.uniform(*interval)
            if events and events[0][0] < now + wait:  # a reload or a second tab comes first
                at, kind = events.pop(0)
                await asyncio.sleep(max(0.0, at - now))
                if kind == "tab":
                    await _second_tab(context, url, st)
                    continue
                loaded = await _load(page, st, "reload", None)
                if loaded is None:
                    break
                gen, src = loaded
                continue
            if now + wait > end:
                if st.updates_s:
                    break
                wait = max(0.0, end - now)  # no change yet: one at the end
            await asyncio.sleep(wait)
            css = rng.choice(sorted(GRID))
            current = await _slider_value(page, css)
            value = rng.choice([v for v in GRID[css] if abs(v - current) > 1e-9])
            t1 = await _set_slider(page, css, value)
            state, gen, src = await _wait_state(page, gen, src, UPDATE_TIMEOUT_S)
            if state != "ready":
                st.errors.append(f"update: {await page.inner_text(_STATE)}")
                break
            done = time.monotonic()
            page_s, kernel_s = await page.evaluate(_CLOCK_READ_JS, [gen, src])
            if not (math.isfinite(page_s) and math.isfinite(kernel_s)):  # a missed Enter, figure or status line
                st.errors.append(f"update not timed on the page (page clock {page_s}, kernel {kernel_s})")
                break
            st.update_done_at.append(done)
            st.updates_s.append(done - t1)
            st.updates_page_s.append(page_s)
            st.updates_kernel_s.append(kernel_s)
        if "Traceback" in await page.inner_text("body"):
            st.errors.append("a traceback on the page")
    except Exception as exc:  # a timeout or a closed page: this student's error, the others go on
        st.console.extend(f"{t:6.1f} s still waiting for {r.method} {r.url[:200]}" for r, t in pending.items())
        st.console.append(f"websocket: {frames['sent']} frames sent, {frames['received']} in, last {frames['last']}")
        try:
            status = await page.locator(_STATE).inner_text(timeout=5_000)
        except Exception:
            status = "no status line"
        st.errors.append(f"{type(exc).__name__}: {str(exc).splitlines()[0] if str(exc) else ''} (page: {status})")
    finally:
        st.left_at = time.monotonic()
        await context.close()  # the tab closes: its websocket too, and the server frees the kernel


def _autogroup(pid: int) -> str | None:
    """The scheduler's autogroup of a process (Linux with ``sched_autogroup``), or None."""
    try:
        return Path(f"/proc/{pid}/autogroup").read_text().split()[0]
    except (OSError, IndexError):
        return None


def lower_priority(server_pid: int, niceness: int = GENERATOR_NICE) -> int:
    """Renice the load generator: this process's children outside the server's tree; returns how many.

    Chromium's renderers are forked from its zygote, reniced here, so pages opened later
    inherit the niceness. Each Chromium runs in a session of its own, and so, where Linux
    groups the scheduler's tasks by session (``sched_autogroup``), in an autogroup of its
    own, where a process's niceness counts only against the rest of its group: each
    Chromium would get as much CPU as the whole server. So the autogroup of every
    generator process outside the server's is given the niceness too.
    """
    server = {p.pid for p in _tree(psutil.Process(server_pid))}
    lowered = {_autogroup(server_pid)}  # the server's group is never lowered; None: no autogroups
    count = 0
    for p in psutil.Process().children(recursive=True):
        if p.pid in server:
            continue
        try:
            p.nice(max(p.nice(), niceness))
            count += 1
        except (psutil.NoSuchProcess, psutil.AccessDenied):
            continue
        group = _autogroup(p.pid)
        if group not in lowered and group is not None:
            try:
                Path(f"/proc/{p.pid}/autogroup").write_text(str(niceness))
            except OSError as exc:
                warnings.warn(f"could not lower the scheduler group {group} of the load generator: {exc}", stacklevel=2)
            lowered.add(group)
    return count


async def _run_students(
    url: str,
    students: int,
    seconds: float,
    seed: int,
    invalid: int,
    interval: tuple[float, float],
    home: Path,
    server_pid: int,
    behaviour: str = "steady",
    hub=None,
) -> list[Student]:
    """The class in Chromium against ``url`` (a class server), or each student's own server on ``hub``
    (a :class:`benchmarks.hub.Hub`: each signs in first, with an account of their own)."""
    from playwright.async_api import async_playwright

    from .hub import login, student_name

    rng = random.Random(seed)
    spread = min(ARRIVAL_S, seconds / 3)
    arrivals = sorted(rng.uniform(0, spread) for _ in range(students))
    arrivals[0] = 0.0
    late, late_at = _late(students, behaviour, seconds)
    for i in sorted(late):  # the late ones arrive within 10 s of late_at
        arrivals[i] = late_at + rng.uniform(0.0, 10.0)
    env = {
        **os.environ,
        "HOME": str(home),
        "XDG_CONFIG_HOME": str(home / "config"),
        "XDG_CACHE_HOME": str(home / "cache"),
    }
    roster = [Student(i) for i in range(students)]
    async with async_playwright() as pw:
        # other hosts are refused by Chromium's resolver itself: no request handler in Python between
        # 30 pages and the server
        browsers = [
            await pw.chromium.launch(
                executable_path=str(CHROMIUM), headless=True, args=[*CHROMIUM_ARGS, LOOPBACK_ONLY], env=env
            )
            for _ in range(-(-students // STUDENTS_PER_BROWSER))
        ]
        lower_priority(server_pid)  # the students' browsers would run on their own machines
        try:
            # a browser context per student (one profile for all would share its 6 connections per host),
            # and a few browsers, so that no one browser process carries every page
            end = time.monotonic() + seconds
            await asyncio.gather(
                *(
                    _student(
                        browsers[st.index % len(browsers)],
                        url if hub is None else hub.app_url(student_name(st.index)),
                        st,
                        arrivals[st.index],
                        end,
                        random.Random(rng.random()),
                        st.index < invalid,
                        interval,
                        behaviour,
                        students,
                        None if hub is None else functools.partial(_hub_login, hub, student_name(st.index), login),
                    )
                    for st in roster
                )
            )
        finally:
            for browser in browsers:
                await browser.close()
    return roster


def _late(students: int, behaviour: str, seconds: float) -> tuple[set[int], float]:
    """The students who arrive late in a "real" class (none but in one), and when: LATE_S, or two thirds of
    a shorter run (each within 10 s of it)."""
    if behaviour != "real":
        return set(), 0.0
    return _chosen(students, LATE_SHARE, salt=2) - {0}, min(LATE_S, 2 * seconds / 3)


def _prestarted(students: int, behaviour: str, seconds: float) -> list[int]:
    """The students whose hub server the lecturer starts before the class (:func:`benchmarks.hub.prestart_class`).

    Every one but those who arrive after the culler would have stopped their pre-started server: the
    pre-start marks each server active once the class is ready, and the hub sees a student's traffic up
    to its activity interval (HUB_CULL_S / 4) late, so a student arriving later than HUB_CULL_S less that
    interval may find their server culled under their page loading. With the bench's short cull (HUB_CULL_S,
    120 s) those are the late tenth (LATE_S, 120 s): their servers start at their login, as without a
    pre-start. A deployment's cull (``UEEJAM_HUB_CULL_S``, 600 s by default) keeps theirs.
    """
    late, late_at = _late(students, behaviour, seconds)
    if late_at + 10.0 <= HUB_CULL_S - HUB_CULL_S / 4:
        late = set()
    return [i for i in range(students) if i not in late]


def _free_ports(n: int) -> int:
    """The first of ``n`` consecutive TCP ports on 127.0.0.1 that nothing listens on now."""
    while True:
        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            first = s.getsockname()[1]
        if first + n > 65535:
            continue
        try:
            socks = []
            for p in range(first, first + n):
                sock = socket.socket()
                socks.append(sock)
                sock.bind(("127.0.0.1", p))
            return first
        except OSError:
            continue
        finally:
            for sock in socks:
                sock.close()


def _wait_culled(hub, hub_servers, timeout: float) -> int:
    """Wait (up to ``timeout`` s) until the hub's culler has stopped every student's server; returns how many run."""
    deadline = time.monotonic() + timeout
    while (n := len(hub_servers(hub))) and time.monotonic() < deadline:
        time.sleep(2.0)
    return n


async def _hub_login(hub, student: str, login, page) -> None:
    await login(page, hub, student, FIRST_TIMEOUT_S)


def server_log_errors(log: str, hub: bool = False) -> list[str]:
    """The lines of a server's log that report an error (:data:`SERVER_LOG_ERRORS`, and on a hub's log
    :data:`HUB_LOG_ERRORS`) while it served (before :data:`SERVER_STOPPING`, or :data:`HUB_STOPPING`).

    What follows :data:`SERVER_STOPPING` is the server's stop, not the class's: jupyter_client
    interrupts each kernel before it shuts it down, and a refill still importing its modules
    prints a KeyboardInterrupt's traceback.
    """
    served = log.split(HUB_STOPPING if hub else SERVER_STOPPING, 1)[0]
    if hub:  # before the hub runs, its proxy answers the first looks at the login page with a 404
        served = served.split(HUB_RUNNING, 1)[-1]
    marks = SERVER_LOG_ERRORS + (HUB_LOG_ERRORS if hub else ())
    return [line.strip() for line in served.splitlines() if any(mark in line for mark in marks)]


def _stats(values: list[float]) -> dict:
    if not values:
        return dict(n=0, median=float("nan"), p95=float("nan"), worst=float("nan"))
    return dict(
        n=len(values), median=float(np.median(values)), p95=float(np.percentile(values, 95)), worst=float(max(values))
    )


def bench_classroom(
    students: int = 30,
    minutes: float = 3.0,
    seed: int = 0,
    invalid: int = 0,
    interval: tuple[float, float] = INTERVAL_S,
    slots: int | None = None,
    verbose: bool = True,
    cull_idle_s: float = CULL_S,
    log_path: str | Path | None = None,
    behaviour: str = "steady",
    spares: int = SPARES,
    server: str = "classroom",
    prestart: bool = True,
) -> dict:
    """Serve a class of ``students`` on loopback and drive them in headless Chromium for ``minutes``.

    Parameters
    ----------
    students : int
        Simulated students (>= 1), each with a page and a kernel of their own.
    minutes : float
        Length of the run (> 0); the server's warm-up comes before it.
    seed : int
        Seeds the arrivals, the intervals and the changes.
    invalid : int
        The first ``invalid`` students first set an invalid T (refused with the
        library's message), then go on as the others.
    interval : (float, float)
        Seconds between a student's changes (uniform).
    slots : int, optional
        Solves at a time across the class (default: one per core).
    cull_idle_s : float
        The server's :attr:`~ueejam.classroom.server.ServerSettings.cull_idle_s`; after the run
        the bench waits for the kernels of the closed pages to be shut down.
    log_path : path, optional
        Where to keep the server's log (default: a temporary file, printed on failure).
    behaviour : str
        One of ``ueejam.classroom.records.BEHAVIOURS``: "steady" (one page each) or "real" (reloads, second tabs and
        late arrivals).
    spares : int
        The server's :attr:`~ueejam.classroom.server.ServerSettings.spares`: kernels kept ready once the
        class has started (0: none, a page past the pool starts a kernel of its own).
    server : {"classroom", "hub"}
        Where the class is served (:data:`SERVERS`): the class server, or a JupyterHub with a server per
        student (its culler's idle timeout :data:`HUB_CULL_S`; ``spares`` and ``cull_idle_s`` do not apply).
    prestart : bool
        On the hub: the lecturer starts the students' servers before the class (:func:`_prestarted`; the
        hub's analogue of the class server's pool of kernels started before the class), in its warm-up;
        False: each student's server spawns at their login (``--hub-cold``).

    Returns
    -------
    dict
        ``first`` and ``update`` (dicts with n, median, p95, worst, in s; ``first`` over every page
        load: first loads, reloads and second tabs), ``first_page`` (the same by the page's clock),
        ``first_reload`` and ``first_arrival`` (``first`` of the reloads, and of the other loads),
        ``reloads`` and ``tabs`` (how many of those loads were reloads and second tabs),
        ``console_errors`` (the pages' console errors), ``behaviour``, ``html_page`` and
        ``connected_page`` (of the first loads, by the page's clock, when its HTML had arrived and
        when its websocket to the kernel opened), ``start_lag`` and ``seen_lag`` (of the first
        loads, the bench's part of ``first``: from its goto to the page's navigation starting,
        and from the figure shown to the bench seeing it), ``update_settled``
        (the changes made once every student had their first figure), ``update_page`` (the
        updates by the page's clock), ``update_kernel`` (their kernel's part), ``hit_rate``,
        ``hits``, ``misses``, ``figures_reused`` and ``figures_drawn`` (the figures sent, as
        the class had drawn them or drawn), ``errors`` (list of str), ``memory_gb`` (RSS sum at the end),
        ``peak_memory_gb``, ``pss_gb``, ``kernel_rss_mb`` (median), ``cpu_per_student``
        (server CPU seconds per student per minute), ``warmup_s``, ``host_loop_s`` (the host's
        speed gauge before the run, :func:`host_loop_s`), ``steal`` (the share of CPU time
        stolen by the hypervisor from the warm-up to the end), ``prestarted`` (on the hub: the student
        servers started in the warm-up) and ``students`` (the :class:`Student` records).
    """
    if isinstance(students, bool) or not isinstance(students, int) or students < 1:
        raise ValueError(f"students must be an integer >= 1, got {students!r}")
    if not minutes > 0:
        raise ValueError(f"minutes must be > 0, got {minutes!r}")
    if not 0 <= invalid <= students:
        raise ValueError(f"invalid must be between 0 and students ({students}), got {invalid!r}")
    if behaviour not in BEHAVIOURS:
        raise ValueError(f"behaviour must be one of {', '.join(BEHAVIOURS)}, got {behaviour!r}")
    if server not in SERVERS:
        raise ValueError(f"server must be one of {', '.join(SERVERS)}, got {server!r}")
    if not (0 < interval[0] <= interval[1]):
        raise ValueError(f"interval must be (low, high) with 0 < low <= high, got {interval!r}")
    if not (CHROMIUM.is_file() and os.access(CHROMIUM, os.X_OK)):
        raise RuntimeError(CHROMIUM_MISSING)
    say = print if verbose else (lambda *a, **k: None)
    from ueejam.classroom.solvequeue import default_slots

    with tempfile.TemporaryDirectory(prefix="ueejam-class-") as scratch:
        scratch = Path(scratch)
        slots = slots or default_slots()
        if server == "hub":
            port = _free_ports(3)  # the hub's public port, its API's and its proxy's
            kernels = 0
        else:
            port = _free_ports(1)
            kernels = students + SPARE_KERNELS
            settings = ServerSettings(
                port=port,
                kernels=kernels,
                directory=scratch / "class",
                slots=slots,
                cull_idle_s=cull_idle_s,
                spares=spares,
            )
        log_file = Path(log_path) if log_path else scratch / f"{server}.log"
        say(
            f"classroom bench: {students} {behaviour} students for {minutes:g} min (seed {seed}) on "
            + ("a JupyterHub (a server per student)" if server == "hub" else f"the class server, {kernels} kernels")
            + f", {slots} solve(s) at a time, port {port}"
        )
        loop_s = host_loop_s()
        say(f"host gauge: {GAUGE_LOOP:.0e} rounds of a Python loop in {loop_s:.2f} s")
        cpu_times0 = psutil.cpu_times()
        with open(log_file, "w") as log:
            if server == "hub":
                from .hub import hub_servers, prestart_class, start_hub, stop_hub, wait_for_hub

                hub = start_hub(scratch / "hub", port, HUB_CULL_S, log)
                proc = hub.proc
                results = ClassResults(hub.class_dir / "results")
            else:
                hub = None
                proc = start_server(settings, log)
                results = ClassResults(settings.directory / "results")
        sampler = None
        servers_left = None
        prestarted = None
        try:
            if hub is not None:
                warmup = wait_for_hub(hub)
                early = _prestarted(students, behaviour, minutes * 60) if prestart else []
                if early:  # as the lecturer does before a lecture: the servers, not yet their kernels
                    warmup += prestart_class(hub, early, log=say)
                prestarted = len(early)
            else:
                warmup = wait_until_warm(proc, port, kernels, results, timeout=120 + 30 * kernels)
            base = server_usage(proc.pid)
            lookups0 = results.lookups()
            ready = "" if hub is None else f"{prestarted} student servers pre-started ({students - prestarted} not), "
            say(f"ready after {warmup:.0f} s: {ready}{base['kernels']} kernels, {base['rss'] / 1e9:.2f} GB (RSS sum)")
            sampler = _Sampler(proc.pid)
            sampler.start()
            t0 = time.monotonic()
            roster = asyncio.run(
                _run_students(
                    f"http://127.0.0.1:{port}/",
                    students,
                    minutes * 60,
                    seed,
                    invalid,
                    tuple(interval),
                    scratch,
                    proc.pid,
                    behaviour,
                    hub,
                )
            )
            wall = time.monotonic() - t0
            sampler._sample_generator()
            sampler.stop()
            if hub is not None:  # the culler stops each server whose tabs closed, with its kernels
                servers_left = _wait_culled(hub, hub_servers, timeout=2 * HUB_CULL_S + 60)
                kernels_left = server_usage(proc.pid)["kernels"]
            else:
                kernels_left = _wait_kernels(
                    proc.pid, settings.spares, timeout=settings.disconnect_grace_s + 2 * settings.cull_interval_s + 30
                )
        except BaseException:
            if log_file.is_file():
                print(log_file.read_text()[-4000:])
            raise
        finally:
            try:
                if sampler is not None:
                    sampler.stop()
            finally:
                stop_hub(hub) if hub is not None else stop_server(proc)
        lookups1 = results.lookups()
        server_errors = server_log_errors(log_file.read_text(), hub=hub is not None)
    hits, misses, figures_reused, figures_drawn = (
        lookups1[k] - lookups0[k] for k in ("hits", "misses", "figures_reused", "figures_drawn")
    )
    first = _stats([t for s in roster for t in s.loads_s])  # every page load, reloads and second tabs too
    first_page = _stats([t for s in roster for t in s.loads_page_s])
    kinds = [k for s in roster for k in s.loads_kind]
    # by kind of load: a reload gets its own kernel back, a first load or a second tab takes one from the pool
    first_reload, first_arrival = (
        _stats([t for s in roster for t, k in zip(s.loads_s, s.loads_kind, strict=True) if (k == "reload") == want])
        for want in (True, False)
    )
    console_errors = sum(s.console_errors for s in roster)
    html_page = _stats([s.html_page_s for s in roster if s.html_page_s is not None])
    connected_page = _stats([s.connected_page_s for s in roster if s.connected_page_s is not None])
    start_lag = _stats([s.start_lag_s for s in roster if s.start_lag_s is not None])
    seen_lag = _stats([s.seen_lag_s for s in roster if s.seen_lag_s is not None])
    update = _stats([u for s in roster for u in s.updates_s])
    update_page = _stats([u for s in roster for u in s.updates_page_s])
    update_kernel = _stats([u for s in roster for u in s.updates_kernel_s])
    # the changes made once every student had their first figure: no page still loading on these cores
    settled_at = max((s.first_at for s in roster if s.first_at is not None), default=float("inf"))
    update_settled = _stats(
        [u for s in roster for u, done in zip(s.updates_s, s.update_done_at, strict=True) if done - u >= settled_at]
    )
    errors = [f"student {s.index}: {e}" for s in roster for e in s.errors] + [f"server: {e}" for e in server_errors]
    missing = [s.index for s in roster if s.first_s is None]
    cpu = (sampler.server_cpu_s - sampler._server0) / students / (wall / 60)
    out = dict(
        behaviour=behaviour,
        reloads=kinds.count("reload"),
        tabs=kinds.count("tab"),
        console_errors=console_errors,
        server=server,
        spares=settings.spares if hub is None else 0,
        first=first,
        first_page=first_page,
        first_reload=first_reload,
        first_arrival=first_arrival,
        html_page=html_page,
        connected_page=connected_page,
        start_lag=start_lag,
        seen_lag=seen_lag,
        update=update,
        update_settled=update_settled,
        update_page=update_page,
        update_kernel=update_kernel,
        hits=hits,
        misses=misses,
        hit_rate=hits / (hits + misses) if hits + misses else float("nan"),
        figures_reused=figures_reused,
        figures_drawn=figures_drawn,
        errors=errors,
        memory_gb=sampler.peak / 1e9,
        pss_gb=sampler.peak_pss / 1e9,
        kernel_rss_mb=sampler.kernel_rss_median / 1e6,
        kernels_left=kernels_left,
        generator_cpu_s=sampler.generator_cpu_s - sampler._generator0,
        load_average=os.getloadavg(),
        cpu_per_student=cpu,
        warmup_s=warmup,
        host_loop_s=loop_s,
        steal=steal_share(cpu_times0, psutil.cpu_times()),
        wall_s=wall,
        students=roster,
        slots=slots,
        servers_left=servers_left,
        prestarted=prestarted,
        singleuser_rss_mb=sampler.singleuser_rss_median / 1e6 if hub is not None else None,
        memory_per_student_mb=sampler.peak / 1e6 / students,
    )
    say(
        f"\n{students} {behaviour} students, {wall:.0f} s: {len(kinds)} page loads "
        f"({out['reloads']} reloads, {out['tabs']} second tabs)"
    )
    for name, st in (
        ("time to first figure", first),
        ("  by the page's clock", first_page),
        ("  first loads, second tabs", first_arrival),
        ("  reloads (own kernel back)", first_reload),
        ("    its HTML had arrived", html_page),
        ("    its kernel connected", connected_page),
        ("  the bench: to start it", start_lag),
        ("    to see its figure", seen_lag),
        ("change to updated figure", update),
        ("  once every page had loaded", update_settled),
        ("  by the page's clock", update_page),
        ("  the kernel's part", update_kernel),
    ):
        say(
            f"  {name:<26} median {st['median']:.2f} s, p95 {st['p95']:.2f} s, worst {st['worst']:.2f} s "
            f"({st['n']} measured)"
        )
    say(f"  cache hit rate             {out['hit_rate']:.0%} ({hits} hits, {misses} solves)")
    say(f"  figures                    {figures_drawn} drawn, {figures_reused} sent as the class had drawn them")
    say(f"  errors                     {len(errors)}" + "".join(f"\n    {e}" for e in errors[:20]))
    say(f"  console errors             {console_errors}")
    for failed in [st for st in roster if st.errors][:3]:  # what the first failing pages logged
        say(f"  student {failed.index}'s page logged:" + "".join(f"\n    {line}" for line in failed.console[-8:]))
    if missing:
        say(f"  no first figure            students {missing}")
    say(
        f"  server memory (peak)       {out['memory_gb']:.2f} GB, sum of RSS of the server and its kernels "
        f"({out['pss_gb']:.2f} GB PSS, shared pages counted once); median kernel {out['kernel_rss_mb']:.0f} MB RSS"
    )
    if hub is None:
        say(
            f"  kernels after the tabs closed: {kernels_left} (the pool's {settings.spares} spare(s) and any not shut "
            f"down within {settings.disconnect_grace_s:g} s + the cull interval)"
        )
    else:
        say(
            f"  after the tabs closed: {servers_left} student servers and {kernels_left} kernels left once the "
            f"culler had had {2 * HUB_CULL_S + 60} s (idle timeout {HUB_CULL_S} s); median student server "
            f"{out['singleuser_rss_mb']:.0f} MB RSS without its kernel"
        )
    say(f"  memory per student         {out['memory_per_student_mb']:.0f} MB (peak RSS sum / students)")
    say(f"  server CPU per student     {cpu:.2f} CPU-s per minute ({cpu / 60:.1%} of a core)")
    say(
        f"  load generator CPU         {out['generator_cpu_s']:.0f} CPU-s over the run (Chromium and Playwright, on "
        f"the same cores, at niceness {GENERATOR_NICE}); machine load average at the end "
        f"{out['load_average'][0]:.1f} (1 min), {os.cpu_count()} cores"
    )
    say(
        f"  host                       the gauge's loop in {loop_s:.2f} s before the run; steal "
        f"{out['steal']:.1%} of the CPU time from the warm-up to the end"
    )
    return out


# --------------------------------------------------------------------------- recorded measurements
#: The figures of a run kept in a record (the rest of :func:`bench_classroom`'s result is per student).
_RECORDED = (
    "spares",
    "reloads",
    "tabs",
    "console_errors",
    "first",
    "first_page",
    "first_reload",
    "first_arrival",
    "html_page",
    "connected_page",
    "start_lag",
    "seen_lag",
    "update",
    "update_settled",
    "update_page",
    "update_kernel",
    "hit_rate",
    "hits",
    "misses",
    "figures_reused",
    "figures_drawn",
    "memory_gb",
    "pss_gb",
    "kernel_rss_mb",
    "cpu_per_student",
    "warmup_s",
    "host_loop_s",
    "steal",
    "wall_s",
    "slots",
    "kernels_left",
    "generator_cpu_s",
)


#: Kept too where a run has them: where it served (:data:`SERVERS`), and a hub's figures.
_RECORDED_IF_ANY = ("server", "servers_left", "prestarted", "singleuser_rss_mb", "memory_per_student_mb")


def _run_figures(out: dict) -> dict:
    """The figures of one :func:`bench_classroom` run that a record keeps."""
    extra = {name: out[name] for name in _RECORDED_IF_ANY if name in out}
    return dict(errors=len(out["errors"]), **{name: out[name] for name in _RECORDED}, **extra)


def browser_version() -> str:
    """The bench's browser as ``"<package> (<its --version>)"``, e.g. for a record's machine."""
    try:
        out = subprocess.run([str(CHROMIUM), "--version"], capture_output=True, text=True, timeout=60)
        version = out.stdout.strip() or f"--version exited {out.returncode}"
    except (OSError, subprocess.SubprocessError) as exc:
        version = f"no version: {exc}"
    return f"{CHROMIUM_PACKAGE} ({version})"


def record_of(outs: dict | Sequence[dict], minutes: float, seed: int, invalid: int = 0) -> dict:
    """A JSON-able record of repeated :func:`bench_classroom` runs of one class: figures, runs and machine.

    The record's figures are those of its median run by time to first figure on the page's
    clock, what the students waited (p95; of an even number of runs, the slower of the
    middle two), ``runs`` has every run's figures, and ``errors`` counts the errors of all runs.
    """
    import platform
    from datetime import UTC, datetime
    from importlib.metadata import version

    outs = [outs] if isinstance(outs, dict) else list(outs)
    if not outs:
        raise ValueError("record_of needs one or more runs of one class size, got no run")
    sizes = [len(o["students"]) for o in outs]
    if len(set(sizes)) != 1:
        raise ValueError(f"record_of needs one or more runs of one class size, got runs of {sizes} students")
    behaviours = {o["behaviour"] for o in outs}
    if len(behaviours) != 1:
        raise ValueError(f"record_of needs runs of one behaviour, got {sorted(behaviours)}")
    behaviour = behaviours.pop()
    servers = {o.get("server", "classroom") for o in outs}
    if len(servers) != 1:
        raise ValueError(f"record_of needs runs of one server, got {sorted(servers)}")
    server = servers.pop()
    spares = {o["spares"] for o in outs}
    if len(spares) != 1:
        raise ValueError(f"record_of needs runs with one number of spare kernels, got {sorted(spares)}")
    runs = [_run_figures(o) for o in outs]
    median = sorted(range(len(runs)), key=lambda i: runs[i]["first_page"]["p95"])[len(runs) // 2]
    students = sizes[0]
    return dict(
        students=students,
        behaviour=behaviour,
        minutes=minutes,
        seed=seed,
        **{**runs[median], "errors": sum(r["errors"] for r in runs)},
        median_run=median,
        runs=runs,
        machine=dict(
            cores=os.cpu_count(),
            memory_gb=psutil.virtual_memory().total / 1e9,
            python=platform.python_version(),
            voila=version("voila"),
            chromium=browser_version(),
            load_average_at_end=[o["load_average"][0] for o in outs],
        ),
        invalid=invalid,
        command=(
            f"python -m benchmarks classroom --students {students} --minutes {minutes:g} "
            f"--seed {seed} --invalid {invalid} --behaviour {behaviour} --spares {spares.pop()} --repeat {len(runs)}"
            + (f" --server {server}" if server != "classroom" else "")
            + (" --hub-cold" if server == "hub" and not runs[median].get("prestarted") else "")
        ),
        date=datetime.now(UTC).isoformat(timespec="seconds"),
    )

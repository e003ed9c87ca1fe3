"""A class that opens the link at the same moment: where the CPU of each arriving student goes.

``python -m benchmarks arrivals --students N`` starts the class server (:mod:`ueejam.classroom.server`)
with N + 2 pre-started kernels, waits until it is warm, then opens N pages in headless Chromium at
the same moment (two browsers, as the class bench's generator, at its lower priority) and waits for
every first figure. It prints the first figures' median and worst, and the CPU-seconds each part
used from the moment the pages opened to the last figure: Voila's process (the page's HTML, its
static files, the websockets), the kernels (the widgets' state the pages ask for, and any refill of
the pool), and the browsers with Playwright (which in a class run on the students' own machines).
With ``--profile`` it samples Voila's process with py-spy meanwhile and prints where it was busy.
"""

from __future__ import annotations

import asyncio
import collections
import shutil
import signal
import subprocess
import tempfile
import time
from pathlib import Path

import psutil

from ueejam.classroom.server import ClassResults, ServerSettings, start_server, stop_server

from .classroom import (
    _STATE_JS,
    CHROMIUM,
    CHROMIUM_ARGS,
    FIRST_TIMEOUT_S,
    LOOPBACK_ONLY,
    _free_ports,
    _tree,
    lower_priority,
    wait_until_warm,
)
from .host import host_loop_s

#: py-spy's sampling rate (Hz) for ``--profile``.
PROFILE_HZ = 50


def _cpu_by_part(server_pid: int) -> dict[str, float]:
    """CPU-seconds so far of Voila's process, the kernels, and this process's other children (the browsers)."""
    server = _tree(psutil.Process(server_pid))
    ids = {p.pid for p in server}
    parts = collections.Counter()
    for p in server:
        try:
            t, cmd = p.cpu_times(), " ".join(p.cmdline())
        except psutil.Error:
            continue
        parts["kernels" if "ipykernel" in cmd else "voila"] += t.user + t.system
    for p in _tree(psutil.Process())[1:]:
        if p.pid not in ids:
            try:
                t = p.cpu_times()
            except psutil.Error:
                continue
            parts["browsers"] += t.user + t.system
    return dict(parts)


def _busiest(raw: Path, top: int = 8) -> list[tuple[str, int]]:
    """py-spy's raw samples: the innermost frame of ueejam, Voila, jupyter_server, tornado or zmq in each."""
    counts = collections.Counter()
    for line in raw.read_text().splitlines():
        stack, _, n = line.rpartition(" ")
        frames = stack.split(";")
        named = next((f for f in reversed(frames) if any(m in f for m in ("voila", "jupyter", "tornado", "zmq"))), "")
        counts[named or frames[-1]] += int(n)
    return counts.most_common(top)


async def _open_together(url: str, students: int, server_pid: int) -> tuple[list[float], dict, dict]:
    """The first figures (s from the moment the pages opened), and the CPU by part before and after them."""
    from playwright.async_api import async_playwright

    async with async_playwright() as pw:
        browsers = [
            await pw.chromium.launch(executable_path=str(CHROMIUM), args=[*CHROMIUM_ARGS, LOOPBACK_ONLY])
            for _ in range(2)
        ]
        lower_priority(server_pid)
        try:
            pages = [await (await browsers[i % 2].new_context()).new_page() for i in range(students)]
            before = _cpu_by_part(server_pid)
            t0 = time.monotonic()

            async def first(page) -> float:
                await page.goto(url, timeout=FIRST_TIMEOUT_S * 1000)
                await page.wait_for_function(_STATE_JS, arg=[0, None], timeout=FIRST_TIMEOUT_S * 1000, polling=100)
                return time.monotonic() - t0

            firsts = await asyncio.gather(*(first(p) for p in pages))
            return firsts, before, _cpu_by_part(server_pid)  # the browsers' too, before they close
        finally:
            for b in browsers:
                await b.close()


def bench_arrivals(students: int = 8, profile: bool = False) -> dict:
    """Open ``students`` pages at once against a warm class server; the first figures and the CPU by part."""
    if isinstance(students, bool) or not isinstance(students, int) or students < 1:
        raise ValueError(f"students must be an integer >= 1, got {students!r}")
    if profile and shutil.which("py-spy") is None:
        raise RuntimeError("--profile needs py-spy (pip install py-spy)")
    gauge = host_loop_s()
    with tempfile.TemporaryDirectory(prefix="ueejam-arrivals-") as scratch:
        scratch = Path(scratch)
        st = ServerSettings(port=_free_ports(1), kernels=students + 2, directory=scratch / "class")
        with open(scratch / "voila.log", "w") as log:
            proc = start_server(st, log)
        try:
            wait_until_warm(proc, st.port, st.kernels, ClassResults(st.directory / "results"), 120 + 30 * st.kernels)
            spy = None
            if profile:
                spy = subprocess.Popen(
                    ["py-spy", "record", "-p", str(proc.pid), "-d", "60", "-r", str(PROFILE_HZ), "-f", "raw"]
                    + ["--nonblocking", "-o", str(scratch / "voila.txt")],
                    stdout=subprocess.DEVNULL,
                    stderr=subprocess.DEVNULL,
                )
                time.sleep(1.0)  # py-spy attached
            firsts, before, after = asyncio.run(_open_together(f"http://127.0.0.1:{st.port}/", students, proc.pid))
            busiest = []
            if spy is not None:
                spy.send_signal(signal.SIGINT)  # py-spy writes its samples when interrupted
                spy.wait(timeout=60)
                if (scratch / "voila.txt").is_file():
                    busiest = _busiest(scratch / "voila.txt")
        finally:
            stop_server(proc)
    cpu = {part: after.get(part, 0.0) - before.get(part, 0.0) for part in ("voila", "kernels", "browsers")}
    firsts = sorted(firsts)
    out = dict(students=students, firsts=firsts, cpu=cpu, busiest=busiest, host_loop_s=gauge)
    print(f"host gauge: the loop in {gauge:.2f} s before the run")
    print(
        f"{students} students at once: first figure median {firsts[len(firsts) // 2]:.1f} s, worst {firsts[-1]:.1f} s"
    )
    for part, label in (
        ("voila", "Voila's process"),
        ("kernels", "the kernels"),
        ("browsers", "the browsers and Playwright"),
    ):
        print(f"  {label:<28} {cpu[part]:5.1f} CPU-s, {cpu[part] / students:.2f} per student")
    for frame, samples in busiest:
        print(f"  {samples / PROFILE_HZ:5.2f} s in {frame[:110]}")
    return out

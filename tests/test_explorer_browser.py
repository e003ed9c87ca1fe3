"""The classroom explorer served by Voila and driven in headless Chromium.

Voila runs ueejam/classroom/explorer-app.ipynb on a loopback port, with the repository's voila.json
(a pre-heated kernel: the app is built and its first result solved before anyone opens the
page); the page must render its widgets
with every request to another host aborted (Voila serves the widget JavaScript itself), and
show the app only: no notebook figure, table or text besides it. The time from opening the
page to its first picture (the map before the first solve) and to the first result is
printed (not asserted: timings are not tests).
The test changes T in the slider's text box, waits for the new figure and metrics, and
checks the EE on the page against ``ueejam.solve``: the explorer's first result is the
cold solve, and after the change it is the warm-started call the explorer records
(``ueejam.solve(..., start=ueejam.resample(previous...))``), repeated here; that result
is also within 2% of a cold solve of the new scenario. Screenshots go to
test-artifacts/explorer*.png, one of them at a projector's 1024 x 768.
"""

from __future__ import annotations

import os
import subprocess
import sys
import time
from pathlib import Path

import nbformat
import pytest
from browser_support import chromium_page, free_port, require_chromium, wait_for_port

import ueejam
from ueejam.algorithms import LABELS
from ueejam.classroom.widgets import EE_LABEL, TABLE1_LABEL

pytestmark = pytest.mark.browser

ROOT = Path(__file__).resolve().parents[1]
NOTEBOOK = ROOT / "ueejam" / "classroom" / "explorer-app.ipynb"
ARTIFACTS = ROOT / "test-artifacts"
PAGE_TIMEOUT_MS = 180_000  # kernel start, imports and the first cold solve
SOLVE_TIMEOUT_MS = 120_000
MAX_EE_ROW = ".ueejam-metrics tr[data-algorithm='max-ee']"


def notebook_parameters() -> dict:
    """The values of the notebook's ``parameters`` cell (what Voila runs with)."""
    nb = nbformat.read(NOTEBOOK, as_version=4)
    cell = next(c for c in nb.cells if "parameters" in c.metadata.get("tags", []))
    values: dict = {}
    exec(cell.source, {}, values)
    return values


@pytest.fixture(scope="module")
def voila_url(tmp_path_factory):
    require_chromium()  # skip (or fail in CI) before starting a server nobody will visit
    port = free_port()
    log_path = tmp_path_factory.mktemp("voila") / "voila.log"
    env = {**os.environ, "JUPYTER_PLATFORM_DIRS": "1"}
    with open(log_path, "w") as log:
        proc = subprocess.Popen(
            [sys.executable, "-m", "voila", str(NOTEBOOK), "--no-browser", f"--port={port}", "--Voila.ip=127.0.0.1"],
            cwd=ROOT,
            env=env,
            stdout=log,
            stderr=subprocess.STDOUT,
        )
    try:
        try:
            wait_for_port(port, timeout=60, alive=lambda: proc.poll() is None)
        except (RuntimeError, TimeoutError) as exc:
            pytest.fail(f"voila did not start: {exc}\n{log_path.read_text()}")
        yield f"http://127.0.0.1:{port}/"
    finally:
        proc.terminate()  # voila shuts its kernels down on SIGTERM
        try:
            proc.wait(timeout=30)
        except subprocess.TimeoutExpired:
            proc.kill()
            proc.wait(timeout=30)


def set_slider_text(page, selector: str, value: float) -> None:
    """Type a value into an ipywidgets slider's editable readout and press Enter."""
    readout = page.locator(f"{selector} .widget-readout")
    readout.click()
    page.keyboard.press("Control+A")
    page.keyboard.type(f"{value:g}")
    page.keyboard.press("Enter")


def wait_for_state(page, state: str, after_generation: int) -> int:
    """Wait until the status line is in ``state`` for a request newer than ``after_generation``."""
    page.wait_for_function(
        """([state, gen]) => {
            const el = document.querySelector('.ueejam-status .ueejam-state');
            return el && el.dataset.state === state && Number(el.dataset.generation) > gen;
        }""",
        arg=[state, after_generation],
        timeout=SOLVE_TIMEOUT_MS,
    )
    return int(page.get_attribute(".ueejam-status .ueejam-state", "data-generation"))


def wait_for_figure(page, not_src: str | None = None) -> str:
    """Wait until the explorer's figure has loaded (and differs from ``not_src``); returns its src."""
    page.wait_for_function(
        """notSrc => {
            const img = document.querySelector('.ueejam-figure');
            return img && img.complete && img.naturalWidth > 0 && img.src !== notSrc;
        }""",
        arg=not_src,
        timeout=SOLVE_TIMEOUT_MS,
    )
    return page.get_attribute(".ueejam-figure", "src")


def open_app(page, url: str, who: str) -> tuple[float, float]:
    """Open the app; print (and return) the seconds to its first picture and to its first result."""
    t0 = time.monotonic()
    page.goto(url, timeout=PAGE_TIMEOUT_MS, wait_until="commit")
    wait_for_figure(page)
    picture = time.monotonic() - t0
    wait_for_state(page, "ready", 0)
    result = time.monotonic() - t0
    print(f"\nVoila explorer, {who}: first picture {picture:.1f} s, first result {result:.1f} s after opening")
    return picture, result


def page_ee(page) -> float:
    return float(page.get_attribute(MAX_EE_ROW, "data-ee"))


def test_explorer_in_chromium(voila_url, tmp_path):
    params = notebook_parameters()
    s0 = ueejam.Scenario(T=params["T"], dt=params["dt"])
    T1 = params["T"] + 10
    s1 = s0.replace(T=T1)
    with chromium_page(tmp_path, width=1024, height=768) as page:
        open_app(page, voila_url, "the first visitor, right after voila started")
        generation = int(page.get_attribute(".ueejam-status .ueejam-state", "data-generation"))
        figure0, ee0 = wait_for_figure(page), page_ee(page)
        ARTIFACTS.mkdir(exist_ok=True)
        page.screenshot(path=str(ARTIFACTS / "explorer-1024x768.png"))
        # the app only: no notebook output besides the widgets, no book text
        outputs = page.eval_on_selector_all(".jp-OutputArea-output", "els => els.map(e => e.innerText.slice(0, 80))")
        assert len(outputs) == 1, outputs
        assert page.locator(".jp-RenderedImage img, .jp-MarkdownOutput, .jp-RenderedMarkdown").count() == 0
        assert "static book" not in page.inner_text("body")
        # one EE column (physical), Table I's convention in its tooltip and the note
        headers = page.eval_on_selector_all(".ueejam-metrics th", "els => els.map(e => e.innerText)")
        assert [h for h in headers if "EE" in h] == ["EE (kbit/J)"], headers
        assert EE_LABEL in page.get_attribute(".ueejam-metrics th:nth-child(2)", "title")
        assert TABLE1_LABEL in page.get_attribute(f"{MAX_EE_ROW} td:nth-child(2)", "title")
        assert TABLE1_LABEL in page.inner_text(".ueejam-metrics .ueejam-note")
        heights = page.eval_on_selector_all(
            ".ueejam-metrics th", "els => els.map(e => e.getBoundingClientRect().height)"
        )
        assert max(heights) < 1.8 * min(heights), heights  # every header on one line
        meaning = page.inner_text(".ueejam-meaning")
        ee_tp = float(page.get_attribute(".ueejam-metrics tr[data-algorithm='max-throughput']", "data-ee"))
        assert (
            meaning == f"{LABELS['max-ee']} delivers {ee0:.2f} kbit per joule, {ee0 / ee_tp:.1f} times "
            f"{LABELS['max-throughput']}."
        ), meaning

        bench0 = [ueejam.solve(s0, alg) for alg in ("max-throughput", "max-ee-no-jamming")]
        cold0 = ueejam.solve(s0, "max-ee", benchmarks=bench0)
        assert ee0 == pytest.approx(cold0.metrics.energy_efficiency, rel=1e-6)
        assert f"{ee0:.4f}" in page.inner_text(MAX_EE_ROW)

        set_slider_text(page, ".ueejam-T", T1)
        page.wait_for_selector(".ueejam-stale .ueejam-figure", state="attached")  # the old result, dimmed
        generation = wait_for_state(page, "ready", generation)
        figure1 = wait_for_figure(page, not_src=figure0)
        assert page.locator(".ueejam-stale .ueejam-figure").count() == 0
        status = page.inner_text(".ueejam-status")
        assert f"T = {T1:g} s" in status and "started from its last path, re-timed" in status, status
        ee1 = page_ee(page)
        assert ee1 != ee0
        page.screenshot(path=str(ARTIFACTS / "explorer.png"), full_page=True)

        bench1 = [ueejam.solve(s1, b.algorithm, start=ueejam.resample(b.trajectory, s0, s1)) for b in bench0]
        warm1 = ueejam.solve(s1, "max-ee", start=ueejam.resample(cold0.trajectory, s0, s1), benchmarks=bench1)
        assert ee1 == pytest.approx(warm1.metrics.energy_efficiency, rel=1e-6)
        assert ee1 == pytest.approx(ueejam.solve(s1, "max-ee").metrics.energy_efficiency, rel=0.02)

        # a jammer radius (beyond the paper): robust designs, the disks, the worst-case EE beside the EE
        set_slider_text(page, ".ueejam-jammer-radius", 100)
        generation = wait_for_state(page, "ready", generation)
        figure1 = wait_for_figure(page, not_src=figure1)
        assert "within 100 m" in page.inner_text(".ueejam-status")
        headers = page.eval_on_selector_all(".ueejam-metrics th", "els => els.map(e => e.innerText)")
        assert headers[1:3] == ["EE (kbit/J)", "worst case"], headers
        right = page.eval_on_selector_all(
            ".ueejam-metrics, .ueejam-metrics-table", "els => els.map(e => e.getBoundingClientRect().right)"
        )
        assert right[1] <= right[0] + 1, right  # the wider table still fits beside the controls
        ee1 = page_ee(page)
        assert float(page.inner_text(f"{MAX_EE_ROW} td:nth-child(3)")) < ee1
        page.screenshot(path=str(ARTIFACTS / "explorer-radius.png"), full_page=True)

        set_slider_text(page, ".ueejam-T", 6)
        wait_for_state(page, "error", generation)
        assert "T is too short" in page.inner_text(".ueejam-status")
        assert page.get_attribute(".ueejam-figure", "src") == figure1 and page_ee(page) == ee1
        assert "Traceback" not in page.inner_text("body")
        scripts = [u for u in page.blocked_requests if u.split("?")[0].endswith(".js")]
        assert not scripts, f"the page wanted scripts from the network: {scripts}"
    # the next visitor gets the kernel that voila pre-heated meanwhile (voila.json)
    with chromium_page(tmp_path, width=1024, height=768) as page:
        open_app(page, voila_url, "the next visitor, with a pre-heated kernel")

"""A class on one machine without a browser: the private cache directory, the solve queue
(slots, order, superseded requests keep their place, dead processes), the class's shared
results, explorers sharing a class, the "queued" state and the server's settings.

Short flights (T = 60 s, 2 s slots) keep each cold solve near a second.
"""

from __future__ import annotations

import concurrent.futures
import os
import subprocess
import sys
import threading
import time
from datetime import UTC, datetime, timedelta
from pathlib import Path
from types import SimpleNamespace

import pytest

import ueejam
from ueejam.cache import ResultCache, private_directory
from ueejam.classroom.explorer import Explorer
from ueejam.classroom.server import ENV_DIR, ENV_SLOTS, ClassResults, Classroom, ServerSettings, start_server
from ueejam.classroom.solvequeue import SolveQueue
from ueejam.subproblem import SolverError

T, DT = 60.0, 2.0
TIMEOUT = 120  # s, for waits on threads and workers


# ----------------------------------------------------------------------------- the directory
def test_a_new_cache_directory_is_private(tmp_path):
    path = private_directory(tmp_path / "a" / "cache")
    assert path.is_dir() and (path.stat().st_mode & 0o777) == 0o700


@pytest.mark.parametrize("mode", [0o777, 0o775, 0o757])
def test_a_directory_others_can_write_is_refused(tmp_path, mode):
    shared = tmp_path / "shared"
    shared.mkdir()
    shared.chmod(mode)
    with pytest.raises(ValueError, match=rf"writable by others \(mode {mode:04o}\).*pickled.*chmod 700"):
        private_directory(shared)
    with pytest.raises(ValueError, match="writable by others"):
        ResultCache(shared)
    with pytest.raises(ValueError, match="writable by others"):
        Classroom(shared)


def test_a_directory_only_we_can_write_is_accepted(tmp_path):
    mine = tmp_path / "mine"
    mine.mkdir()
    mine.chmod(0o755)
    assert private_directory(mine) == mine


def test_a_file_is_not_a_cache_directory(tmp_path):
    f = tmp_path / "f"
    f.write_text("")
    with pytest.raises(ValueError, match="not a directory"):
        private_directory(f)


def test_the_server_refuses_a_shared_directory_before_starting(tmp_path):
    shared = tmp_path / "class"
    shared.mkdir()
    shared.chmod(0o777)
    with pytest.raises(ValueError, match="writable by others"):
        start_server(ServerSettings(port=1, directory=shared))


# ----------------------------------------------------------------------------- the queue
def _overlap(intervals: list[tuple[float, float]]) -> int:
    """The largest number of intervals that are open at one time."""
    events = sorted([(a, 1) for a, _ in intervals] + [(b, -1) for _, b in intervals])
    most = now = 0
    for _, step in events:
        now += step
        most = max(most, now)
    return most


_HOLDER = """
import sys, time
from ueejam.classroom.solvequeue import SolveQueue
q = SolveQueue(sys.argv[1], slots=2)
with q.turn().hold() as granted:
    t0 = time.time()
    time.sleep(0.3)
    print(granted, t0, time.time())
"""


def test_at_most_slots_solves_at_a_time_across_processes(tmp_path):
    procs = [
        subprocess.Popen([sys.executable, "-c", _HOLDER, str(tmp_path / "q")], stdout=subprocess.PIPE, text=True)
        for _ in range(4)
    ]
    rows = [p.communicate(timeout=TIMEOUT)[0].split() for p in procs]
    assert all(r[0] == "True" for r in rows)
    intervals = [(float(r[1]), float(r[2])) for r in rows]
    assert _overlap(intervals) == 2  # two at a time (all four ran, 0.3 s each)
    assert not list((tmp_path / "q").glob("*.ticket"))  # every ticket was removed


def _hold_in_thread(turn, release: threading.Event, order: list, name: str, **kwargs) -> threading.Thread:
    def run():
        with turn.hold(**kwargs) as granted:
            order.append((name, granted))
            if granted:
                release.wait(TIMEOUT)

    t = threading.Thread(target=run, daemon=True)
    t.start()
    return t


def _wait_until(condition, timeout=TIMEOUT) -> None:
    deadline = time.monotonic() + timeout
    while not condition():
        assert time.monotonic() < deadline, "condition not met in time"
        time.sleep(0.01)


def test_waiting_students_are_served_in_the_order_they_asked(tmp_path):
    q = SolveQueue(tmp_path, slots=1)
    order: list = []
    gates = {name: threading.Event() for name in "abc"}
    threads = {"a": _hold_in_thread(q.turn(), gates["a"], order, "a")}
    _wait_until(lambda: order == [("a", True)])
    for waiting, name in enumerate("bc", start=1):  # b, then c, wait while a holds the slot
        threads[name] = _hold_in_thread(q.turn(), gates[name], order, name)
        _wait_until(lambda n=waiting: len(q.tickets()) == n)
    for name in "abc":
        gates[name].set()
        threads[name].join(TIMEOUT)
    assert order == [("a", True), ("b", True), ("c", True)]


def test_a_superseded_request_keeps_its_place(tmp_path):
    q = SolveQueue(tmp_path, slots=1)
    holder, student, later = q.turn(), q.turn(), q.turn()
    release, order = threading.Event(), []
    _hold_in_thread(holder, release, order, "holder")
    _wait_until(lambda: order == [("holder", True)])
    waits: list = []
    superseded = threading.Event()
    t = _hold_in_thread(student, threading.Event(), order, "old request", stop=superseded.is_set, on_wait=waits.append)
    _wait_until(lambda: waits == [0])  # queued, next in line
    superseded.set()
    t.join(TIMEOUT)
    assert ("old request", False) in order and student.queued  # left the wait, kept the ticket
    done = threading.Event()
    t_later = _hold_in_thread(later, done, order, "later")
    _wait_until(lambda: len(q.tickets()) == 2)
    t_new = _hold_in_thread(student, done, order, "newer request")
    time.sleep(0.2)  # both wait while the slot is held
    release.set()
    done.set()
    t_new.join(TIMEOUT)
    t_later.join(TIMEOUT)
    granted = [name for name, ok in order if ok]
    assert granted == ["holder", "newer request", "later"]
    assert not student.queued and not q.tickets()


def test_on_wait_counts_the_students_ahead_and_says_when_the_wait_ends(tmp_path):
    q = SolveQueue(tmp_path, slots=1)
    release, order = threading.Event(), []
    _hold_in_thread(q.turn(), release, order, "holder")
    _wait_until(lambda: order == [("holder", True)])
    first_waits, second_waits = [], []
    first_done = threading.Event()
    t1 = _hold_in_thread(q.turn(), first_done, order, "first", on_wait=first_waits.append)
    _wait_until(lambda: first_waits == [0])
    done = threading.Event()
    t2 = _hold_in_thread(q.turn(), done, order, "second", on_wait=second_waits.append)
    _wait_until(lambda: second_waits == [1])
    release.set()
    _wait_until(lambda: ("first", True) in order)
    _wait_until(lambda: 0 in second_waits)  # now next in line
    first_done.set()
    done.set()
    t1.join(TIMEOUT)
    t2.join(TIMEOUT)
    assert first_waits == [0, None]
    assert second_waits[0] == 1 and second_waits[-1] is None and 0 in second_waits


def test_a_dead_process_ticket_is_dropped_and_leave_frees_the_place(tmp_path):
    q = SolveQueue(tmp_path, slots=1)
    dead = subprocess.Popen([sys.executable, "-c", "pass"])
    dead.wait()
    stale = tmp_path / f"{1:020d}-{dead.pid}-1.ticket"
    stale.touch()
    turn = q.turn()
    with turn.hold() as granted:  # the stale ticket is older, but its process is gone
        assert granted
    assert not stale.exists()
    turn._take_ticket()
    assert q.tickets()
    turn.leave()
    assert not q.tickets() and not turn.queued


def test_slots_must_be_a_positive_integer(tmp_path):
    for bad in (0, -1, 1.5, True):
        with pytest.raises(ValueError, match="slots must be an integer >= 1"):
            SolveQueue(tmp_path, slots=bad)


# ----------------------------------------------------------------------------- shared results
def test_keys_name_the_setting_and_nothing_else(tmp_path):
    s = ueejam.Scenario(T=T, dt=DT)
    algs = ueejam.ALGORITHMS
    key = ClassResults.key(s, algs, cold=True)
    assert len(key) == 64 and set(key) <= set("0123456789abcdef")  # a SHA-256: nothing a student types names a file
    assert key == ClassResults.key(ueejam.Scenario(T=T, dt=DT), algs, cold=True)
    others = {
        ClassResults.key(s.replace(T=T + 2), algs, True),
        ClassResults.key(s, algs, False),
        ClassResults.key(s, algs[:2], True),
        ClassResults.key(s.replace(P_m=0.2), algs, True),
    }
    assert key not in others and len(others) == 4


def test_an_entry_round_trips_and_a_damaged_one_is_missing(tmp_path):
    results = ClassResults(tmp_path)
    results.put("k", {"a": 1})
    assert results.get("k") == {"a": 1} and results.get("other") is None
    (tmp_path / "k.pkl").write_bytes(b"not a pickle")
    assert results.get("k") is None


@pytest.fixture
def classroom(tmp_path) -> Classroom:
    return Classroom(tmp_path / "class", slots=1)


def test_the_second_student_gets_the_first_ones_result_from_the_cache(classroom):
    a = Explorer(T=T, dt=DT, shared=classroom.student())
    assert a.update(), a.error
    b = Explorer(T=T, dt=DT, shared=classroom.student())
    assert b.update(), b.error
    assert a.shared.last == "solved" and b.shared.last == "cache"
    for alg in ueejam.ALGORITHMS:
        assert b.results[alg].metrics.energy_efficiency == a.results[alg].metrics.energy_efficiency
        assert a.records[alg].how == b.records[alg].how == "cold"
        assert b.records[alg].shared and not a.records[alg].shared
    assert classroom.results.lookups() == dict(hits=1, misses=1, figures_reused=0, figures_drawn=0)
    # a warm request for a setting someone solved from scratch uses that entry too
    a.set(T=T + 10)
    assert a.update() and a.shared.last == "solved" and a.records["max-ee"].how == "warm (resampled)"
    b.set(T=T + 10)
    assert b.update() and b.shared.last == "cache"
    assert b.records["max-ee"].how == "warm (resampled)" and b.records["max-ee"].shared
    assert b.results["max-ee"].metrics.energy_efficiency == a.results["max-ee"].metrics.energy_efficiency
    names = {p.name for p in classroom.results.directory.iterdir()}
    assert all(n == "lookups.log" or (n.endswith(".pkl") and len(n) == 68) for n in names)


def test_a_figure_is_drawn_once_for_the_class_and_sent_as_the_same_bytes(classroom):
    a = Explorer(T=T, dt=DT, shared=classroom.student())
    b = Explorer(T=T, dt=DT, shared=classroom.student())
    assert a.update() and b.update() and b.shared.last == "cache"
    png = a.figure_png()
    assert png.startswith(b"\x89PNG")
    assert b.figure_png() == png  # b's records came from the class (shared=True): the figure shows the same
    alone = Explorer(T=T, dt=DT)
    alone._records, alone._shown, alone._scenario = b._records, b._shown, b._scenario
    assert alone.figure_png() == png  # the class's copy is what b would have drawn itself
    figures = {k: v for k, v in classroom.results.lookups().items() if k.startswith("figures")}
    assert figures == dict(figures_reused=1, figures_drawn=1)
    assert a.figure_png(dpi=50) != png  # another resolution is another figure
    a.set(T=T + 10)
    assert a.update() and a.figure_png() != png  # and so is another result
    lookups = classroom.results.lookups()
    assert (lookups["figures_reused"], lookups["figures_drawn"]) == (1, 3)
    pngs = sorted(p.name for p in classroom.results.directory.glob("*.png"))
    assert len(pngs) == 3 and all(len(n) == 36 and set(n[:32]) <= set("0123456789abcdef") for n in pngs)


def test_a_refused_setting_or_a_failed_solve_stays_with_its_student(classroom, monkeypatch):
    a = Explorer(T=T, dt=DT, shared=classroom.student())
    b = Explorer(T=T, dt=DT, shared=classroom.student())
    assert a.update() and b.update()
    a.set(T=6.0)
    assert not a.update() and "T is too short" in a.error
    assert a.shown_scenario.T == T  # the last good result stays
    import ueejam.classroom.explorer as explorer_module

    def fail(*args, **kwargs):
        raise SolverError("solver status: infeasible (injected)")

    a.set(T=T + 4)
    monkeypatch.setattr(explorer_module, "solve", fail)
    assert not a.update() and "injected" in a.error
    monkeypatch.undo()
    # nothing was shared, the slot was freed: b goes on
    b.set(T=T + 4)
    assert b.update() and b.shared.last == "solved" and b.error is None
    assert not classroom.queue.tickets()


def test_the_widget_says_queued_while_the_class_solver_is_busy(classroom):
    pytest.importorskip("ipywidgets")
    from ueejam.classroom.widgets import ExplorerApp

    holder = classroom.queue.turn()
    with holder.hold() as granted:
        assert granted
        app = ExplorerApp(Explorer(T=T, dt=DT, shared=classroom.student()))
        _wait_until(lambda: app.state == "queued")
        assert "queued" in app.message and "you are next" in app.message
        assert 'data-state="queued"' in app.status.value
    assert app.wait(TIMEOUT) and app.state == "ready", app.message
    second = ExplorerApp(Explorer(T=T, dt=DT, shared=classroom.student()))
    assert second.wait(TIMEOUT) and second.state == "ready" and "(class cache)" in second.message, second.message
    assert second.figure.value == app.figure.value and classroom.results.lookups()["figures_reused"] >= 1
    second.close()
    app.close()
    assert not classroom.queue.tickets()


def test_a_kernel_finds_its_class_in_the_environment(tmp_path, monkeypatch):
    monkeypatch.delenv(ENV_DIR, raising=False)
    assert Classroom.from_environment() is None
    monkeypatch.setenv(ENV_DIR, str(tmp_path / "class"))
    monkeypatch.setenv(ENV_SLOTS, "3")
    c = Classroom.from_environment()
    assert c.directory == tmp_path / "class" and c.queue.slots == 3


# ----------------------------------------------------------------------------- the server's settings
def _voila_config(settings: ServerSettings):
    """The server's command line as Voila reads it (its own parser), after checking that every option
    names a configurable trait of the class it configures (traitlets accepts any name silently)."""
    from jupyter_client.manager import KernelManager
    from jupyter_server.services.kernels.kernelmanager import MappingKernelManager
    from traitlets.config.loader import DeferredConfigString
    from voila.app import Voila
    from voila.configuration import VoilaConfiguration
    from voila.execute import VoilaExecutor
    from voila.voila_kernel_manager import voila_kernel_manager_factory

    from ueejam.classroom.voila_kernels import ClassKernelManager

    argv = settings.argv()
    assert argv[:4] == [sys.executable, "-m", "voila", str(settings.notebook)]
    app = Voila()
    app.parse_command_line(argv[4:])
    pooled = voila_kernel_manager_factory(ClassKernelManager, True, 1)
    classes = [Voila, VoilaConfiguration, VoilaExecutor, KernelManager, MappingKernelManager, ClassKernelManager]
    traits = {c.__name__: c.class_traits(config=True) for c in classes}
    traits["VoilaKernelManager"] = pooled.class_traits(config=True)
    for section, values in app.config.items():
        unknown = set(values) - set(traits.get(section, {}))
        assert not unknown, f"--{section}.{sorted(unknown)[0]} configures nothing"
        for name, value in values.items():  # a class Voila has not loaded yet keeps the text: read it as its trait does
            if isinstance(value, DeferredConfigString):
                values[name] = traits[section][name].from_string(value)
    return app.config


def test_the_server_listens_on_loopback_unless_told_otherwise(tmp_path):
    s = ServerSettings(directory=tmp_path)
    assert s.host == "127.0.0.1" and _voila_config(s).Voila.ip == "127.0.0.1"
    with pytest.raises(ValueError, match=r"not loopback: pass room_network=True \(--room-network\)"):
        ServerSettings(host="0.0.0.0", directory=tmp_path)
    room = ServerSettings(room_network=True, directory=tmp_path)
    assert room.host == "0.0.0.0" and _voila_config(room).Voila.ip == "0.0.0.0"


def test_the_server_preheats_a_pool_culls_and_shares_one_directory(tmp_path):
    s = ServerSettings(kernels=12, slots=2, directory=tmp_path / "class", port=9000, spares=4)
    config = _voila_config(s)
    assert config.Voila.port == 9000
    assert config.VoilaConfiguration.preheat_kernel is True and config.VoilaConfiguration.default_pool_size == 12
    manager = config.VoilaConfiguration.multi_kernel_manager_class
    assert manager == "ueejam.classroom.voila_kernels.ClassKernelManager"
    assert config.ClassKernelManager.spare_kernels == 4 and config.ClassKernelManager.max_kernels == s.max_kernels
    assert config.VoilaKernelManager.fill_delay == s.refill_after_s
    assert config.MappingKernelManager.cull_idle_timeout == s.cull_idle_s
    assert config.MappingKernelManager.cull_connected is False
    assert config.KernelManager.transport == "ipc"  # Unix sockets: no TCP ports for a pool to race for
    env = s.environment({})
    assert env[ENV_DIR] == env["UEEJAM_CACHE_DIR"] == str(tmp_path / "class") and env[ENV_SLOTS] == "2"
    assert env["OMP_NUM_THREADS"] == "1"
    import ueejam as package

    assert env["PYTHONPATH"].split(os.pathsep)[0] == str(os.path.dirname(os.path.dirname(package.__file__)))


def test_a_flag_that_configures_nothing_is_caught(tmp_path, monkeypatch):
    """The check of :func:`_voila_config` can fail: a misspelt trait is named."""
    s = ServerSettings(directory=tmp_path)
    argv = s.argv()
    monkeypatch.setattr(ServerSettings, "argv", lambda self: [*argv, "--ClassKernelManager.spare_kernel=3"])
    with pytest.raises(AssertionError, match=r"--ClassKernelManager.spare_kernel configures nothing"):
        _voila_config(s)


def test_a_pool_kernel_waits_for_its_notebook_s_output_and_fails_loudly_past_the_wait(tmp_path):
    """Voila's 4 s wait for a cell's last output lost outputs while a whole pool started on two
    cores (pages with no widgets); the server waits IOPUB_TIMEOUT_S and then fails the cell."""
    from voila.execute import VoilaExecutor

    from ueejam.classroom.server import IOPUB_TIMEOUT_S

    config = _voila_config(ServerSettings(directory=tmp_path / "class"))
    assert config.VoilaExecutor.iopub_timeout == IOPUB_TIMEOUT_S and config.VoilaExecutor.raise_on_iopub_timeout
    assert IOPUB_TIMEOUT_S > VoilaExecutor.iopub_timeout.default_value  # longer than Voila's own wait


def test_the_single_visitor_voila_json_waits_for_the_notebook_s_output_as_the_class_server_does():
    """``voila ueejam/classroom/explorer-app.ipynb`` from the repository reads voila.json: its pre-heated kernel
    lost the widgets' output after Voila's 4 s wait on a slow host (a page with no figure), as a class's did."""
    from voila.app import Voila

    from ueejam.classroom.server import IOPUB_TIMEOUT_S

    app = Voila()
    app.load_config_file("voila", path=[str(Path(__file__).resolve().parents[1])])
    assert app.config.VoilaConfiguration.preheat_kernel is True
    assert app.config.VoilaExecutor.iopub_timeout == IOPUB_TIMEOUT_S
    assert app.config.VoilaExecutor.raise_on_iopub_timeout is True


@pytest.mark.parametrize(
    "field, value, message",
    [
        ("kernels", 0, "kernels must be an integer >= 1"),
        ("port", 70000, "port must be at most 65535"),
        ("slots", 0, "slots must be an integer >= 1"),
        ("cull_idle_s", 0, "cull_idle_s must be > 0"),
        ("spares", -1, "spares must be an integer >= 0"),
        ("memory_limit_gb", 0.0, "memory_limit_gb must be > 0 GB"),
        ("disconnect_grace_s", -1.0, "disconnect_grace_s must be > 0 s"),
        ("memory_limit_gb", 1.0, r"kernels must be at most 4 \(memory_limit_gb 1.00 GB at 210 MB a kernel\), got 32"),
    ],
)
def test_bad_server_settings_are_refused(tmp_path, field, value, message):
    with pytest.raises(ValueError, match=message):
        ServerSettings(directory=tmp_path, **{field: value})


def test_the_kernel_limit_comes_from_the_machine_s_memory_and_the_measured_kernel_size(tmp_path):
    import psutil

    from ueejam.classroom.records import load_records
    from ueejam.classroom.server import KERNEL_RSS_MB, MEMORY_SHARE, TEMPLATE, machine_memory_gb

    s = ServerSettings(directory=tmp_path, kernels=2)
    assert s.memory_limit_gb == pytest.approx(MEMORY_SHARE * psutil.virtual_memory().total / 1e9, rel=1e-9)
    assert s.max_kernels == int(MEMORY_SHARE * machine_memory_gb() * 1e3 // KERNEL_RSS_MB)
    assert ServerSettings(directory=tmp_path, kernels=1, memory_limit_gb=0.3).max_kernels == 1
    measured = [run["kernel_rss_mb"] for record in load_records() for run in record["runs"]]
    assert max(measured) <= KERNEL_RSS_MB <= 1.05 * max(measured)  # the recorded kernels' size, rounded up
    config = _voila_config(s)
    assert config.ClassKernelManager.max_kernels == s.max_kernels and config.VoilaConfiguration.template == TEMPLATE
    assert config.ClassKernelManager.memory_limit_gb == pytest.approx(s.memory_limit_gb, rel=1e-5)
    assert config.Voila.tornado_settings == {"disable_check_xsrf": "True"}
    template = Path(s.environment({})["JUPYTER_PATH"].split(os.pathsep)[0]) / "voila" / "templates" / TEMPLATE
    assert (template / "index.html.j2").is_file() and (template / "conf.json").is_file()


def test_a_kernel_past_the_limit_is_refused_in_words_and_the_log_says_so(caplog):
    """What a page that finds no kernel and no room gets: Voila's error page with these words, at once."""
    pytest.importorskip("jupyter_server")
    import asyncio

    from ueejam.classroom.voila_kernels import CLASS_FULL, ClassFull, ClassKernelManager

    km = ClassKernelManager(max_kernels=2, memory_limit_gb=0.42)
    km._kernels = {"a": object()}
    assert not km.is_full()
    km._kernels["b"] = object()
    assert km.is_full() and km.kernel_count() == 2
    with pytest.raises(ClassFull) as refused:
        asyncio.run(km.start_kernel(kernel_name="python3"))
    assert refused.value.status_code == 503
    assert refused.value.reason.startswith(f"{CLASS_FULL}: this server runs 2 kernels")
    assert "memory limit (0.4 GB)" in refused.value.reason
    assert refused.value.log_message % refused.value.args == refused.value.reason  # the error page's message
    assert ClassKernelManager().max_kernels == 0 and not ClassKernelManager().is_full()  # 0: no limit


def test_a_kernel_whose_page_left_is_shut_down_after_the_grace_unless_the_page_reconnects():
    pytest.importorskip("jupyter_server")
    from ueejam.classroom.voila_kernels import ClassKernelManager

    km = ClassKernelManager(disconnect_grace=10.0)
    km._kernels = {"a": object(), "b": object()}
    km._kernel_connections = {"a": 0, "b": 0}
    assert not km.page_left("a")  # never connected: jupyter_server's idle rule
    km.notify_connect("a")
    km.notify_connect("a")  # two tabs' sockets: one closing is not the page leaving
    km.notify_disconnect("a")
    assert "a" not in km._disconnected_at and not km.page_left("a")
    km.notify_disconnect("a")
    assert not km.page_left("a")  # within the grace
    km._disconnected_at["a"] -= timedelta(seconds=11)
    assert km.page_left("a")
    km.notify_connect("a")  # the page came back
    assert not km.page_left("a")
    km.notify_disconnect("a")
    km._disconnected_at["a"] -= timedelta(seconds=11)
    assert km.page_left("a") and not km.page_left("b")
    km.disconnect_grace = 0.0
    assert not km.page_left("a")  # 0: jupyter_server's idle culler only
    import asyncio

    # a kernel shut down during a cull pass (by its page's unload beacon) is skipped, not looked up (a KeyError
    # and a traceback in the server's log, in a class of 30 with reloads)
    del km._kernels["a"]
    assert asyncio.run(km.cull_kernel_if_idle("a")) is None and "a" not in km._disconnected_at


def test_a_reloaded_page_gets_its_kernel_back_and_a_second_tab_does_not():
    """A page keeps its kernel's id in its address; the kernel goes back only to a page that asks for it
    after the first page left, within the grace, and only once; the page's shutdown request waits."""
    pytest.importorskip("jupyter_server")
    import asyncio

    from ueejam.classroom.server import JUPYTER_DATA, TEMPLATE
    from ueejam.classroom.voila_kernels import KERNEL_PARAMETER, ClassKernelManager, requested_kernel

    assert requested_kernel(f"http://127.0.0.1:8866/?{KERNEL_PARAMETER}=abc-1") == "abc-1"
    assert requested_kernel("http://127.0.0.1:8866/") is None
    assert requested_kernel(f"http://h/?{KERNEL_PARAMETER}=a&{KERNEL_PARAMETER}=b") is None  # which one? neither
    template = (JUPYTER_DATA / "voila" / "templates" / TEMPLATE / "index.html.j2").read_text()
    assert f'searchParams.set("{KERNEL_PARAMETER}", kernelId)' in template  # the page writes the same name

    km = ClassKernelManager(disconnect_grace=10.0)
    km._kernels = {"a": object()}
    km._kernel_connections = {"a": 0}
    km._pages["a"] = "<html>a's page</html>"
    assert not km.can_hand_back("a")  # no page has connected yet
    km.notify_connect("a")
    assert not km.can_hand_back("a")  # its page is still there: a second tab gets another kernel
    assert asyncio.run(km.shutdown_kernel("a")) is None and "a" in km._kernels  # the page's request waits
    km.notify_disconnect("a")  # the page left (a reload, or a closed tab)
    assert km.can_hand_back("a")

    async def hand_back():
        task, cached, kernel_id = km._hand_back("a")
        rendered, rest = await task
        return rendered, [snippet async for snippet in rest], cached, kernel_id

    assert asyncio.run(hand_back()) == (["<html>a's page</html>"], [], [], "a")  # the kept page, as Voila's
    assert not km.can_hand_back("a") and not km.page_left("a")  # taken: not twice, and not culled meanwhile,
    assert km.awaits_its_page("a")  # even when its kernel has been idle for long, until the new page connects
    km.notify_connect("a")
    km.notify_disconnect("a")
    km._disconnected_at["a"] -= timedelta(seconds=11)
    assert km.page_left("a") and not km._page_may_return("a")  # gone past the grace: shut down for good


def _ready(kernel_id: str) -> concurrent.futures.Future:
    item = concurrent.futures.Future()
    item.set_result({"kernel_id": kernel_id})
    return item


def test_a_kernel_handed_to_a_page_is_not_culled_before_the_page_connects():
    """The culler must not shut down a kernel that a page took but has not connected to yet."""
    pytest.importorskip("jupyter_server")
    from ueejam.classroom.voila_kernels import ClassKernelManager

    km = ClassKernelManager(page_connect_timeout=300.0)
    long_ago = datetime.now(UTC) - timedelta(hours=1)
    km._kernels = {k: SimpleNamespace(last_activity=long_ago) for k in ("a", "b", "c")}
    km._kernel_connections = dict.fromkeys(km._kernels, 0)
    starting = concurrent.futures.Future()  # a kernel still running the notebook: not in the pool yet
    km._pools = {"explorer-app.ipynb": [_ready("a"), _ready("b"), starting]}
    assert km.pooled_kernels() == {"a", "b"}
    assert km.note_handed_out() == set()  # nothing has left the pool
    assert not km.awaits_its_page("c")

    km._pools["explorer-app.ipynb"].pop(0)  # a page takes kernel a
    assert km.note_handed_out() == {"a"}
    assert km.awaits_its_page("a") and not km.awaits_its_page("b")
    assert km.note_handed_out() == set()  # noted once

    km.notify_connect("a")  # the page connected: the culler's own rules from now on
    assert not km.awaits_its_page("a")
    km.notify_disconnect("a")
    assert not km.awaits_its_page("a")

    km._pools["explorer-app.ipynb"].pop(0)  # a page takes kernel b and never connects
    km.note_handed_out()
    km._awaiting_page["b"] -= timedelta(seconds=301)
    assert not km.awaits_its_page("b")  # given up after page_connect_timeout


def _record(students: int, **over) -> dict:
    base = dict(students=students, pss_gb=2.0 * (students + 2) / 10, kernel_rss_mb=250.0, cpu_per_student=1.2)
    return {**base, **over}


def test_recorded_runs_replace_the_run_of_the_same_class_size_behaviour_and_spares(tmp_path):
    import json

    from ueejam.classroom.records import load_records, save_record

    path = tmp_path / "runs.json"
    path.write_text(json.dumps([_record(30, errors=3)]))  # recorded before the behaviours: steady
    save_record(_record(10, behaviour="steady"), path)
    save_record(_record(30, errors=1, behaviour="real"), path)
    save_record(_record(30, errors=0, behaviour="steady"), path)
    save_record(_record(30, errors=2, behaviour="real", spares=3), path)
    save_record(_record(30, errors=4, behaviour="real", spares=0), path)  # on demand: a record of its own
    save_record(_record(30, errors=5, behaviour="real", spares=3), path)  # replaces the one with 2 errors
    runs = load_records(path)
    assert [(r["students"], r["behaviour"], r["spares"]) for r in runs] == [
        (10, "steady", None),
        (30, "steady", None),
        (30, "real", 3),
        (30, "real", 0),
        (30, "real", None),
    ]
    assert [r["errors"] for r in runs[1:]] == [0, 5, 4, 1]


def _run(students: int, first_p95: float, errors: int = 0, seen: float = 0.0) -> dict:
    """One bench run's result as :func:`bench_classroom` returns it, with made-up figures: the first
    figure's p95 by the page's clock, and by the bench's, ``seen`` s later."""
    from benchmarks.classroom import _RECORDED

    out = {name: dict(n=students, median=i, p95=i, worst=i) for i, name in enumerate(_RECORDED)}
    out["first_page"] = dict(n=students, median=first_p95 / 2, p95=first_p95, worst=first_p95 + 1)
    out["first"] = {k: v + seen for k, v in out["first_page"].items() if k != "n"} | {"n": students}
    out["host_loop_s"], out["steal"] = 1.25, 0.02
    out["reloads"], out["tabs"], out["console_errors"] = students, 0, 0
    out["behaviour"], out["spares"], out["load_average"] = "steady", 3, (1.0, 1.0, 1.0)
    return {**out, "students": [None] * students, "errors": ["e"] * errors}


def test_a_record_keeps_every_run_and_the_figures_of_its_median_run():
    from benchmarks.classroom import record_of

    # the median run by what the students waited (the page's clock), not by the bench's view
    record = record_of([_run(30, 23.3), _run(30, 14.8, errors=1, seen=20.0), _run(30, 16.3)], 3.0, 0)
    assert record["median_run"] == 2 and record["first_page"]["p95"] == 16.3 and record["first"]["p95"] == 16.3
    assert [r["first_page"]["p95"] for r in record["runs"]] == [23.3, 14.8, 16.3]
    assert [r["first"]["p95"] for r in record["runs"]] == [23.3, 34.8, 16.3]
    assert record["errors"] == 1  # of all runs, not only the median one
    assert record["command"].endswith("--behaviour steady --spares 3 --repeat 3") and record["behaviour"] == "steady"
    with pytest.raises(ValueError, match=r"runs of one behaviour, got \['real', 'steady'\]"):
        record_of([_run(10, 2.0), {**_run(10, 2.0), "behaviour": "real"}], 3.0, 0)
    with pytest.raises(ValueError, match=r"runs with one number of spare kernels, got \[0, 3\]"):
        record_of([_run(10, 2.0), {**_run(10, 2.0), "spares": 0}], 3.0, 0)
    two = record_of([_run(10, 2.0), _run(10, 3.0)], 3.0, 0)
    assert two["first_page"]["p95"] == 3.0  # of two, the slower
    assert record_of(_run(10, 2.0), 3.0, 0)["runs"][0]["first_page"]["p95"] == 2.0
    with pytest.raises(ValueError, match=r"one class size, got runs of \[10, 20\] students"):
        record_of([_run(10, 2.0), _run(20, 2.0)], 3.0, 0)
    with pytest.raises(ValueError, match="one or more runs of one class size, got no run"):
        record_of([], 3.0, 0)


def test_bench_classroom_repeat_shows_the_runs_before_a_failed_one_and_records_nothing(monkeypatch, tmp_path, capsys):
    import benchmarks.classroom as cb
    from benchmarks.__main__ import main

    done = []

    def bench(**kwargs):
        if done:
            raise RuntimeError("the server never warmed")
        done.append(kwargs)
        return {
            **_run(3, 2.5, seen=1.0),
            "update": dict(n=3, median=1.0, p95=1.5, worst=2.0),
            "update_page": dict(n=3, median=0.5, p95=1.25, worst=1.5),
        }

    monkeypatch.setattr(cb, "bench_classroom", bench)
    path = tmp_path / "record.json"
    assert main(["classroom", "--students", "3", "--repeat", "3", "--record", str(path)]) == 2
    out, err = capsys.readouterr()
    assert err.strip() == "error: the server never warmed"
    assert "run 2 of 3 failed; nothing recorded" in out
    lines = out.splitlines()
    at = lines.index("  time to first figure       3.50")  # the bench's view, then the page's clock
    assert lines[at : at + 7] == [
        "  time to first figure       3.50",
        "    by the page's clock      2.50",
        "  change to updated figure   1.50",
        "    by the page's clock      1.25",
        "  host gauge's loop (s)      1.25",
        "  steal                      2.0%",
        "  console errors             0",
    ]
    assert not path.exists()


def test_a_class_of_200_is_scaled_per_student_from_a_run():
    """Scaled to its own class size a run gives back what it measured; each student adds one kernel's memory
    and the same CPU, so 200 students need what one more student needs, 170 times over, beyond the run's 30."""
    from ueejam.classroom.records import class_needs

    run = _record(30)
    own = class_needs(run, 30)
    assert own["memory_pss_gb"] == pytest.approx(run["pss_gb"], rel=1e-12)  # the run's own proportional size
    one_more = {k: class_needs(run, 31)[k] - own[k] for k in own}
    assert one_more["kernels"] == 1 and one_more["memory_gb"] == pytest.approx(run["kernel_rss_mb"] / 1e3)
    big = class_needs(run, 200)
    for key in ("kernels", "memory_gb", "memory_pss_gb", "cores"):
        assert big[key] == pytest.approx(own[key] + 170 * one_more[key], rel=1e-9), key
    with pytest.raises(ValueError, match="students must be an integer >= 1"):
        class_needs(run, 0)


def test_the_packaged_runs_are_complete():
    """The runs the book's explorer page shows: one per class size, each with what the page reads."""
    from ueejam.classroom.records import RECORDS, load_records

    runs = load_records(RECORDS)
    assert len({(r["students"], r["behaviour"], r["spares"]) for r in runs}) == len(runs) >= 1
    for r in runs:
        read = {"first", "update", "update_settled", "update_kernel", "hit_rate", "errors", "memory_gb"}
        read |= {"cpu_per_student", "machine", "warmup_s", "kernel_rss_mb", "pss_gb", "date", "minutes"}
        read |= {"runs", "median_run"}
        assert read <= set(r)
        assert all(run["host_loop_s"] > 0 and 0 <= run["steal"] < 1 for run in r["runs"])  # the host's gauge
        assert r["first"]["n"] >= 1 and r["update"]["n"] >= 1
        assert r["runs"][r["median_run"]]["first"] == r["first"]


def test_the_host_gauge_times_its_loop_and_steal_is_the_stolen_share_of_all_cpu_time():
    from collections import namedtuple

    from benchmarks.host import host_loop_s, steal_share

    assert host_loop_s(1000) < host_loop_s(1_000_000)  # the loop's time grows with its rounds
    times = namedtuple("scputimes", "user system idle steal")
    before, after = times(10.0, 5.0, 80.0, 5.0), times(40.0, 10.0, 130.0, 20.0)
    assert steal_share(before, after) == pytest.approx(15.0 / 100.0, rel=1e-12)  # 15 s of steal in 100 s of CPU time
    no_steal = namedtuple("scputimes", "user system idle")  # a kernel that reports no steal
    assert steal_share(no_steal(1.0, 1.0, 1.0), no_steal(2.0, 2.0, 2.0)) == 0.0


def test_the_bench_counts_the_server_s_errors_not_its_warnings():
    from benchmarks.classroom import server_log_errors

    log = "\n".join(
        [
            "[Voila] WARNING | Notebook explorer-app.ipynb is not trusted",
            "[Voila] WARNING | Timeout waiting for IOPub output",
            "[Voila] ERROR | Uncaught exception GET /api/kernels/x",
            "Traceback (most recent call last):",
            "[Voila] Using pre-heated kernel: 1234 for explorer-app.ipynb",
            "[Voila] Handle signal 15.",  # the server stops: a kernel interrupted while it starts is not an error
            "Traceback (most recent call last):",
            "KeyboardInterrupt",
        ]
    )
    assert server_log_errors(log) == [
        "[Voila] WARNING | Timeout waiting for IOPub output",
        "[Voila] ERROR | Uncaught exception GET /api/kernels/x",
        "Traceback (most recent call last):",
    ]


@pytest.mark.skipif(not os.path.exists("/proc/self/autogroup"), reason="Linux without sched_autogroup")
def test_the_generator_s_own_sessions_are_lowered_and_the_server_s_is_not():
    """A browser in a session of its own has an autogroup of its own, where a process's niceness
    does not count against the server: lower_priority lowers that group, not the server's."""
    from benchmarks.classroom import GENERATOR_NICE, _autogroup, lower_priority

    sleep = [sys.executable, "-c", "import time; time.sleep(60)"]
    server = subprocess.Popen(sleep)
    browser = subprocess.Popen(sleep, start_new_session=True)  # as Playwright starts Chromium
    try:
        assert _autogroup(browser.pid) != _autogroup(server.pid) == _autogroup(os.getpid())
        before = open(f"/proc/{server.pid}/autogroup").read()
        lower_priority(server.pid)
        assert open(f"/proc/{browser.pid}/autogroup").read().split()[-1] == str(GENERATOR_NICE)
        assert os.getpriority(os.PRIO_PROCESS, browser.pid) == GENERATOR_NICE
        assert open(f"/proc/{server.pid}/autogroup").read() == before  # the server's group (and ours) untouched
        assert os.getpriority(os.PRIO_PROCESS, server.pid) == 0
    finally:
        for p in (server, browser):
            p.kill()
            p.wait()


#: How far (figure fraction) a fixed panel edge may lie on the tight side of what tight_layout finds,
#: and the most it may give away on the roomy side.
LAYOUT_TOLERANCE, LAYOUT_ROOM = 0.01, 0.05
#: Each edge's roomy direction: +1 when a larger value leaves the texts more room.
ROOMY = dict(left=1, right=-1, top=-1, bottom=1, wspace=1)


@pytest.mark.parametrize("case,radius", [(1, 0.0), (4, 0.0), (4, 60.0)])
def test_the_projector_layout_is_what_tight_layout_finds_and_keeps_the_panels_apart(case, radius):
    from matplotlib.backends.backend_agg import FigureCanvasAgg
    from matplotlib.figure import Figure

    from ueejam.classroom import render
    from ueejam.plotting import style

    s = ueejam.paper_case(case, dt=5.0, jammer_radius=radius)
    sols = {alg: ueejam.solve(s, alg) for alg in ueejam.ALGORITHMS}
    with style("projector"):
        fixed = render.draw(Figure(), s, sols, projector=True)
        measured = render.draw(Figure(), s, sols)
        for edge, roomy in ROOMY.items():
            room = roomy * (getattr(fixed.subplotpars, edge) - getattr(measured.subplotpars, edge))
            assert -LAYOUT_TOLERANCE <= room <= LAYOUT_ROOM, edge
        gaps = []
        for fig in (fixed, measured):
            renderer = FigureCanvasAgg(fig).get_renderer()
            map_box, speed_box = (ax.get_tightbbox(renderer) for ax in fig.axes)  # titles, labels: pixels
            gaps.append(speed_box.x0 - map_box.x1)  # < 0 where the map's title reaches over the speed panel's label
        renderer = FigureCanvasAgg(fixed).get_renderer()
        for ax in fixed.axes:
            box = ax.get_tightbbox(renderer)
            assert box.x0 >= 0 and box.x1 <= fixed.bbox.width and box.y1 <= fixed.bbox.height
            assert box.y0 >= fixed.legends[0].get_window_extent(renderer).y1  # above the legend
        assert gaps[0] >= gaps[1] - 1  # the panels at least as far apart as tight_layout puts them (px)


def test_a_page_that_finds_the_pool_empty_gets_a_kernel_even_with_no_spares_kept():
    """A hub student's server keeps no spare (``spare_kernels=0``): Voila fills a pool only up to its size,
    so a second tab found an empty pool and an error page; the page asking gets one kernel all the same."""
    from types import SimpleNamespace

    from ueejam.classroom.voila_kernels import ClassKernelManager

    sizes = []
    manager = SimpleNamespace(kernel_pools_config={"default": {"pool_size": 0}}, _watch_pools=lambda: None)

    def voila_fill(delay, notebook_name):
        sizes.append((manager.kernel_pools_config["default"]["pool_size"], delay, notebook_name))

    ClassKernelManager._fill_one(manager, voila_fill, "explorer-app.ipynb")
    assert sizes == [(1, 0, "explorer-app.ipynb")]  # one kernel, now
    assert manager.kernel_pools_config == {"default": {"pool_size": 0}}  # and still no spare kept after it
    manager.kernel_pools_config = {"default": {"pool_size": 3}}  # the class server's spares: as they are
    ClassKernelManager._fill_one(manager, voila_fill, "explorer-app.ipynb")
    assert sizes[-1] == (3, 0, "explorer-app.ipynb")

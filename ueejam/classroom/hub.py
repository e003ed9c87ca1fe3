"""The explorer on a JupyterHub: Voila inside each student's own single-user server.

``deploy/jupyterhub_config.py`` (one machine) and ``deploy/z2jh/config.yaml`` (Kubernetes,
the Zero to JupyterHub chart) build on the pieces here, so the hub serves the explorer as
``python -m ueejam classroom`` does:

- **The same page.** Every student's server opens on :data:`DEFAULT_URL`, the app notebook
  (:data:`ueejam.classroom.server.NOTEBOOK`, copied into the student's home at each spawn by
  :func:`install_app`) rendered by Voila's jupyter_server extension with the class's template
  (:data:`ueejam.classroom.server.TEMPLATE`: no request to another host), found through
  ``JUPYTER_PATH`` (:func:`singleuser_environment`), and Voila's settings of the class server
  (:func:`singleuser_args`).
- **A kernel that has run the explorer before its student comes, and a reload that gets it
  back** (:mod:`ueejam.classroom.hub_kernels`): Voila's extension alone would start a kernel and
  run the notebook for every page. The explorer also keeps the student's last solved settings
  in a file of their own (:data:`ENV_SETTINGS`, in their home: :mod:`ueejam.classroom.settings`)
  and starts from them, so a server started again shows them. A refused setting is never kept:
  it stays in that student's page only.
- **Servers started before the lecture** (:func:`prestart`, ``python -m ueejam.classroom.hub
  --prestart``), as the class server starts its kernels before the class: a hub that spawns every
  student's server at their login spawns the whole class in the lecture's first minute.
- **Limits per student from the bench's measurements** (:func:`student_limits`): memory for
  the single-user server and two explorer kernels (the page's, and a second tab's), CPU for
  one solve at a time.

On one machine every student's server runs as the hub's user
(``SimpleLocalProcessSpawner``), so the class shares one result directory and one solve
queue (:data:`ueejam.classroom.server.ENV_DIR`), as under ``ueejam classroom``; see
``book/classroom.md`` for what that trusts the students with, and the Kubernetes choice.
"""

from __future__ import annotations

import json
import math
import os
import shutil
from dataclasses import dataclass
from pathlib import Path

from ..paper.booktools import BenchResult
from .server import (
    _THREAD_VARS,
    CULL_IDLE_S,
    DISCONNECT_GRACE_S,
    ENV_DIR,
    ENV_SLOTS,
    IOPUB_TIMEOUT_S,
    JUPYTER_DATA,
    LAB_ONLY_EXTENSIONS,
    NOTEBOOK,
    TEMPLATE,
)
from .settings import ENV_SETTINGS, SETTINGS_NAME

#: The app's file name in a student's home (and so in the Voila address).
APP_NAME = NOTEBOOK.name
#: Where each student's server opens: the app, rendered by Voila's server extension.
DEFAULT_URL = f"/voila/render/{APP_NAME}"
#: Explorer kernels a student may hold at once: the page's (a reload gets it back), and a second tab's.
KERNELS_PER_STUDENT = 2
#: Headroom on a student's measured memory for the limit (a larger figure, a second tab).
MEMORY_HEADROOM = 1.5


def singleuser_args() -> list[str]:
    """The single-user server's command-line options: Voila's extension set as the class server sets Voila."""
    return [
        f"--ServerApp.default_url={DEFAULT_URL}",
        f"--VoilaConfiguration.template={TEMPLATE}",
        "--VoilaConfiguration.show_tracebacks=False",
        # JupyterLab extensions that expect JupyterLab's shell fail on Voila's page (console errors)
        f"--VoilaConfiguration.extension_denylist={json.dumps(list(LAB_ONLY_EXTENSIONS))}",
        f"--VoilaExecutor.iopub_timeout={IOPUB_TIMEOUT_S:g}",
        "--VoilaExecutor.raise_on_iopub_timeout=True",
        # the explorer run in a kernel of the student's own before they arrive, and a reload given that kernel
        # back (ueejam.classroom.hub_kernels): no kernel start nor notebook run while a class arrives
        "--ServerApp.kernel_manager_class=ueejam.classroom.hub_kernels.HubKernelManager",
        "--ServerApp.jpserver_extensions=ueejam.classroom.hub_kernels=True",
        "--ClassKernelManager.spare_kernels=0",
        f"--ClassKernelManager.disconnect_grace={DISCONNECT_GRACE_S:g}",
        # a closed tab's kernel (a second tab's) is shut down, as on the class server; the server's own
        # end is the hub's idle culler's
        f"--MappingKernelManager.cull_idle_timeout={CULL_IDLE_S:g}",
        f"--MappingKernelManager.cull_interval={max(1, int(DISCONNECT_GRACE_S // 2))}",
        "--MappingKernelManager.cull_connected=False",
    ]


def singleuser_environment(class_dir: str | Path | None, slots: int) -> dict[str, str]:
    """Environment of every student's server (so of their kernels): the template's path, one thread
    per kernel, and the class's shared directory and solve slots (``class_dir`` None: none shared)."""
    if isinstance(slots, bool) or not isinstance(slots, int) or slots < 1:
        raise ValueError(f"slots must be an integer >= 1, got {slots!r}")
    env = {name: "1" for name in _THREAD_VARS}
    env["JUPYTER_PATH"] = os.pathsep.join(p for p in (str(JUPYTER_DATA), os.environ.get("JUPYTER_PATH")) if p)
    package_root = str(Path(__file__).resolve().parents[2])  # the kernels import this ueejam, as the hub does
    env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, os.environ.get("PYTHONPATH")) if p)
    if class_dir is not None:
        env.update({ENV_DIR: str(class_dir), ENV_SLOTS: str(slots), "UEEJAM_CACHE_DIR": str(class_dir)})
    return env


def settings_path(home: str | Path) -> Path:
    """Where a student's explorer keeps its last solved settings: ``.ueejam/`` in their home."""
    return Path(home) / ".ueejam" / SETTINGS_NAME


def install_app(home: str | Path) -> Path:
    """Copy the app notebook into a student's home (replacing an older copy); returns its path."""
    home = Path(home)
    home.mkdir(parents=True, exist_ok=True)
    target = home / APP_NAME
    shutil.copyfile(NOTEBOOK, target)
    return target


def student_environment(home: str | Path) -> dict[str, str]:
    """The variables of one student's server: where their explorer keeps its settings (:data:`ENV_SETTINGS`)."""
    return {ENV_SETTINGS: str(settings_path(home))}


@dataclass(frozen=True)
class StudentLimits:
    """One student's guarantee and limit of memory (bytes) and CPU (cores), and where they come from."""

    mem_guarantee: int
    mem_limit: int
    cpu_guarantee: float
    cpu_limit: float
    kernel_mb: float
    server_mb: float
    cpu_cores_average: float

    def spawner_config(self) -> dict:
        """As JupyterHub's ``Spawner`` traits (``mem_limit``... ), for ``c.Spawner``."""
        return dict(
            mem_guarantee=self.mem_guarantee,
            mem_limit=self.mem_limit,
            cpu_guarantee=self.cpu_guarantee,
            cpu_limit=self.cpu_limit,
        )


def student_limits(record: dict | None = None) -> StudentLimits:
    """Memory and CPU per student, from a recorded class on a hub (default: :func:`hub_record`).

    - memory guarantee: the student's single-user server (the run's median, ``singleuser_rss_mb``)
      and one explorer kernel (the run's median, ``kernel_rss_mb``), rounded up to 16 MiB: what a
      student uses;
    - memory limit: the server and :data:`KERNELS_PER_STUDENT` kernels, times :data:`MEMORY_HEADROOM`,
      rounded up to 64 MiB: a second tab's kernel, and a larger figure;
    - CPU guarantee: the run's CPU per student (``cpu_per_student``, CPU-s per minute, the hub and
      every server and kernel) as cores, rounded up to 0.05: what a student used on average;
    - CPU limit: one core, what one solve uses (one thread per kernel): a student never waits for
      their own share while the machine has cores free.
    """
    if record is None:
        record = hub_record()
    kernel_mb = float(record["kernel_rss_mb"])
    server_mb = float(record["singleuser_rss_mb"])
    average = float(record["cpu_per_student"]) / 60
    mib = 1024**2
    server, kernel = server_mb * 1e6 / mib, kernel_mb * 1e6 / mib  # the bench's MB (10^6 bytes) in MiB
    limit_mib = 64 * math.ceil(MEMORY_HEADROOM * (server + KERNELS_PER_STUDENT * kernel) / 64)
    return StudentLimits(
        mem_guarantee=int(16 * math.ceil((server + kernel) / 16) * mib),
        mem_limit=int(limit_mib * mib),
        cpu_guarantee=round(math.ceil(average / 0.05) * 0.05, 2),
        cpu_limit=1.0,
        kernel_mb=kernel_mb,
        server_mb=server_mb,
        cpu_cores_average=average,
    )


#: The hub bench's records (``python -m benchmarks classroom --server both --record``) by their file name,
#: found in ``$UEEJAM_BENCH_RESULTS`` when read (:class:`ueejam.paper.booktools.BenchResult`: the
#: repository's benchmarks/results/, not in the wheel), beside the class server's.
HUB_RECORDS = BenchResult("hub-bench.json")
#: The share of a node's cores and memory kept for the system rather than for students' pods.
NODE_RESERVED = 0.1


def hub_record(path: str | Path = HUB_RECORDS, server: str = "hub") -> dict:
    """The largest recorded class of ``server`` ("hub" or "classroom") without an error in the hub bench's records."""
    records = [
        r for r in json.loads(Path(path).read_text()) if r.get("server", "classroom") == server and r["errors"] == 0
    ]
    if not records:
        raise ValueError(f"no {server} run without errors recorded in {path}")
    return max(records, key=lambda r: (r["students"], r["behaviour"] == "real"))


@dataclass(frozen=True)
class ClusterSizing:
    """What a class needs on Kubernetes (one pod per student), from :class:`StudentLimits`."""

    students: int
    memory_guaranteed_gib: float
    memory_limits_gib: float
    cpu_guaranteed: float
    cpu_busy_average: float
    nodes: int
    node_cores: float
    node_memory_gib: float


def cluster_sizing(
    students: int, limits: StudentLimits, node_cores: float = 4.0, node_memory_gib: float = 16.0
) -> ClusterSizing:
    """Nodes of ``node_cores`` and ``node_memory_gib`` for ``students`` pods, each with its guarantees.

    Kubernetes places a pod where its guarantees fit, so the nodes must hold every student's memory
    and CPU guarantee; :data:`NODE_RESERVED` of each node is left to the system (the kubelet, the
    image puller). The busy cores on average are the measured CPU per student times the class.
    """
    if isinstance(students, bool) or not isinstance(students, int) or students < 1:
        raise ValueError(f"students must be an integer >= 1, got {students!r}")
    gib = 1024**3
    memory = students * limits.mem_guarantee / gib
    cpu = students * limits.cpu_guarantee
    usable_cores, usable_gib = node_cores * (1 - NODE_RESERVED), node_memory_gib * (1 - NODE_RESERVED)
    return ClusterSizing(
        students=students,
        memory_guaranteed_gib=memory,
        memory_limits_gib=students * limits.mem_limit / gib,
        cpu_guaranteed=cpu,
        cpu_busy_average=students * limits.cpu_cores_average,
        nodes=max(math.ceil(memory / usable_gib), math.ceil(cpu / usable_cores), 1),
        node_cores=node_cores,
        node_memory_gib=node_memory_gib,
    )


def sizing_table(students: int = 200, record: dict | None = None) -> str:
    """The Markdown table of ``book/hub-sizing.md``: one student's limits, and a class of ``students``."""
    record = record if record is not None else hub_record()
    lim = student_limits(record)
    size = cluster_sizing(students, lim)
    mib = 1024**2
    rows = [
        ("one student's server, without its kernel (median RSS)", f"{lim.server_mb:.0f} MB"),
        ("one explorer kernel (median RSS)", f"{lim.kernel_mb:.0f} MB"),
        ("CPU per student (average over the run)", f"{lim.cpu_cores_average:.3f} cores"),
        ("memory guarantee / limit per student", f"{lim.mem_guarantee / mib:.0f} MiB / {lim.mem_limit / mib:.0f} MiB"),
        ("CPU guarantee / limit per student", f"{lim.cpu_guarantee:g} / {lim.cpu_limit:g} cores"),
        (
            f"{students} students: memory guaranteed (sum of the limits)",
            f"{size.memory_guaranteed_gib:.0f} GiB ({size.memory_limits_gib:.0f} GiB)",
        ),
        (
            f"{students} students: cores guaranteed (busy on average)",
            f"{size.cpu_guaranteed:.0f} ({size.cpu_busy_average:.1f})",
        ),
        (f"nodes of {size.node_cores:g} cores and {size.node_memory_gib:g} GiB", f"{size.nodes}"),
    ]
    source = f"the hub's run of {record['students']} {record['behaviour']} students ({record['date'][:10]})"
    lines = [f"| measured in {source} | |", "| --- | --- |", *(f"| {a} | {b} |" for a, b in rows)]
    return "\n".join(lines) + "\n"


def side_by_side(path: str | Path = HUB_RECORDS) -> tuple[dict, dict]:
    """The last hub run of the hub bench's records and the class server's run of the same class before it
    (students, minutes, behaviour and seed): ``python -m benchmarks classroom --server both`` records both."""
    records = json.loads(Path(path).read_text())
    same = ("students", "minutes", "behaviour", "seed")
    for i in range(len(records) - 1, 0, -1):
        hub = records[i]
        if hub.get("server") != "hub":
            continue
        for before in reversed(records[:i]):
            if before.get("server") == "classroom" and all(before[k] == hub[k] for k in same):
                return before, hub
    raise ValueError(f"no hub run with the class server's run of the same class before it in {path}")


def _median_p95(stats: dict, digits: int) -> str:
    return f"{stats['median']:.{digits}f} s / {stats['p95']:.{digits}f} s"


def servers_table(path: str | Path = HUB_RECORDS) -> str:
    """The Markdown table of ``book/hub-servers.md``: :func:`side_by_side`'s two runs, figure by figure."""
    runs = side_by_side(path)
    rows = [
        ("time to the first figure, median / p95", lambda r: _median_p95(r["first"], 1)),
        ("a change to its figure, median / p95", lambda r: _median_p95(r["update"], 2)),
        ("page loads (reloads, second tabs)", lambda r: f"{r['first']['n']} ({r['reloads']}, {r['tabs']})"),
        ("errors / console errors", lambda r: f"{r['errors']} / {r['console_errors']}"),
        ("memory per student (peak RSS sum / students)", lambda r: f"{r['memory_per_student_mb']:.0f} MB"),
        ("server CPU per student", lambda r: f"{r['cpu_per_student']:.2f} CPU-s per minute"),
        ("warm-up before the class", lambda r: f"{r['warmup_s']:.0f} s"),
        ("host gauge (a fixed loop, before the run)", lambda r: f"{r['host_loop_s']:.2f} s"),
    ]
    c = runs[0]
    head = f"{c['students']} {c['behaviour']} students for {c['minutes']:g} min ({c['date'][:10]})"
    lines = [
        f"| {head} | `ueejam classroom` | JupyterHub |",
        "| --- | --- | --- |",
        *(f"| {label} | {cell(runs[0])} | {cell(runs[1])} |" for label, cell in rows),
    ]
    return "\n".join(lines) + "\n"


#: Flight times pre-warmed for an image (``--prewarm``): the app's own and a coarse grid around it.
PREWARM_T = (160.0, 180.0, 200.0, 220.0, 240.0)


def prewarm(directory: str | Path, flight_times: tuple[float, ...] = PREWARM_T) -> dict[str, int]:
    """Solve the app's first setting and ``flight_times`` into a class directory (results and figures).

    Run once where an image is built (``deploy/z2jh/Dockerfile``); each student's server copies the
    directory into a class directory of their own at start (``deploy/z2jh/config.yaml``), so no
    student's first figure, nor a change of T on that grid, needs a solve. Returns the lookups counted.
    """
    os.environ[ENV_DIR] = str(directory)
    from .server import Classroom
    from .widgets import explorer

    app = explorer(T=flight_times[len(flight_times) // 2], dt=2.0)
    try:
        if not app.wait(timeout=1800) or app.state != "ready":
            raise RuntimeError(f"pre-warming failed: {app.message}")
        for T in flight_times:
            app.T.value = T
            if not app.wait(timeout=1800) or app.state != "ready":
                raise RuntimeError(f"pre-warming T = {T:g} s failed: {app.message}")
    finally:
        app.close()
    return Classroom(directory).results.lookups()


def start_student(home: str | Path, prewarmed: str | Path) -> Path:
    """At a student's server start: the app in their home, and a class directory of their own (returned)
    seeded with the pre-warmed results and figures (``prewarmed``, read only; none is replaced)."""
    from ..cache import private_directory

    install_app(home)
    target = private_directory(Path(home) / ".ueejam" / "class")
    results = target / "results"
    results.mkdir(mode=0o700, exist_ok=True)
    for entry in sorted((Path(prewarmed) / "results").glob("*")):
        if entry.suffix in (".pkl", ".png") and not (results / entry.name).exists():
            shutil.copyfile(entry, results / entry.name)
    return target


#: The environment variable of the lecturer's API token (``deploy/jupyterhub_config.py``'s
#: "ueejam-lecturer" service, and :func:`prestart`'s command line).
ENV_LECTURER_TOKEN = "UEEJAM_HUB_LECTURER_TOKEN"
#: The lecturer service's scopes (JupyterHub 6): create the class's accounts ("admin:users": the
#: only scope of POST /hub/api/users), start their servers ("start:servers", not "servers", which
#: could stop them too), read whether each is ready ("read:servers") and start the culler's clock
#: once the class is ready ("users:activity"), and ask each server whether its explorer has run
#: ("access:servers": :func:`pool_warm`; it reaches the students' servers, as the lecturer's own token would).
LECTURER_SCOPES = ("admin:users", "start:servers", "read:servers", "users:activity", "access:servers")
#: Seconds :func:`prestart` waits for every server: a class spawning at once on a small machine is slow.
PRESTART_TIMEOUT_S = 900.0
#: Seconds between :func:`prestart`'s marks of the ready servers as active while the others start: well
#: under any idle timeout of the culler, so no server is culled before the class arrives.
MARK_ACTIVE_EVERY_S = 15.0


def _hub_api(hub_url: str, token: str, method: str, path: str, body=None, timeout: float = 60.0):
    """One request to the hub's REST API: (status, decoded JSON or None); an HTTP error's status too."""
    import urllib.error
    import urllib.request

    data = None if body is None else json.dumps(body).encode()
    req = urllib.request.Request(
        f"{hub_url.rstrip('/')}/hub/api{path}",
        data=data,
        method=method,
        headers={"Authorization": f"token {token}", **({"Content-Type": "application/json"} if data else {})},
    )
    try:
        with urllib.request.urlopen(req, timeout=timeout) as r:
            status, text = r.status, r.read()
    except urllib.error.HTTPError as e:
        status, text = e.code, e.read()
    try:
        return status, json.loads(text) if text else None
    except ValueError:
        return status, None


def prestart(
    hub_url: str,
    token: str,
    students,
    timeout_s: float = PRESTART_TIMEOUT_S,
    poll_s: float = 2.0,
    log=print,
) -> float:
    """Start every student's server on the hub at ``hub_url`` before a lecture; returns the seconds it took.

    The hub's analogue of the class server's warm-up (its pool of kernels started before the class):
    a hub spawns a server when its student logs in, so a class logging in at once starts every
    server and every kernel in the lecture's first minute, on the cores the class is using.
    With ``token`` (of the "ueejam-lecturer" service, :data:`LECTURER_SCOPES`) this creates the
    accounts of ``students`` (names) that do not exist, asks for each one's server (the hub
    spawns them, ``concurrent_spawn_limit`` at a time: the rest are asked again), waits until every one is ready
    and has run the explorer in its student's kernel (:func:`pool_warm`), then
    marks each server active now: the idle culler counts a server nobody has opened as idle since
    its last activity, so the class has the culler's timeout from the end of this call to arrive
    (and while the others start, every :data:`MARK_ACTIVE_EVERY_S` seconds, the ready ones are
    marked too: a slow start would otherwise see its first servers culled).
    Raises TimeoutError naming the students whose server was not ready within ``timeout_s``,
    and RuntimeError on a refused request.
    """
    import time
    from urllib.parse import quote

    names = list(dict.fromkeys(students))
    if not names:
        raise ValueError("no students to pre-start")
    t0 = time.monotonic()
    missing = []
    for name in names:
        status, answer = _hub_api(hub_url, token, "GET", f"/users/{quote(name)}")
        if status == 404:
            missing.append(name)
        elif status != 200:  # 403: not the lecturer's token, or not its scopes
            raise RuntimeError(f"the hub refused to read {name} ({status}): {answer}")
    if missing:
        status, answer = _hub_api(hub_url, token, "POST", "/users", {"usernames": missing})
        if status not in (201, 409):  # 409: every one exists (created meanwhile)
            raise RuntimeError(f"the hub refused to create {len(missing)} users ({status}): {answer}")
        log(f"created {len(missing)} accounts")
    to_start, waiting = list(names), set(names)
    marked = time.monotonic()

    def keep_ready_alive() -> None:
        nonlocal marked
        if time.monotonic() - marked > MARK_ACTIVE_EVERY_S:
            if refused := mark_active(hub_url, token, [n for n in names if n not in waiting]):
                log(f"could not mark {len(refused)} ready servers active (the token's scopes?): {', '.join(refused)}")
            marked = time.monotonic()

    def next_look(left: set, what: str) -> None:
        """Wait ``poll_s`` for the students ``left`` (``what`` they are not yet), or raise past the timeout."""
        if time.monotonic() - t0 > timeout_s:
            raise TimeoutError(
                f"{len(left)} of {len(names)} student {what} within {timeout_s:g} s: " + ", ".join(sorted(left))
            )
        keep_ready_alive()
        time.sleep(poll_s)  # polling interval of the hub's user models and of the servers' pools

    while True:
        for name in list(to_start):
            status, answer = _hub_api(hub_url, token, "POST", f"/users/{quote(name)}/server")
            if status == 429:  # the hub's concurrent_spawn_limit: the rest at the next look
                break
            # 201 started, 202 spawning, 400 already running (or pending): each is on its way or ready
            if status not in (201, 202, 400):
                raise RuntimeError(f"the hub refused to start {name}'s server ({status}): {answer}")
            to_start.remove(name)
            if status == 201:
                waiting.discard(name)
            keep_ready_alive()  # each request waits for a spawn's first seconds: a class's take minutes
        for name in sorted(waiting.difference(to_start)):
            status, user = _hub_api(hub_url, token, "GET", f"/users/{quote(name)}")
            server = (user.get("servers") or {}).get("") if status == 200 else None
            if server and server.get("ready"):
                waiting.discard(name)
            elif status == 200 and server is None:  # its spawn failed, or it was stopped: ask again
                to_start.append(name)
        if not waiting:
            break
        next_look(waiting, "servers not ready")
    log(f"{len(names)} student servers up after {time.monotonic() - t0:.0f} s; waiting for their explorers")
    cold = set(names)  # each server's explorer kernel runs the notebook before its student comes
    while True:
        cold.difference_update([name for name in sorted(cold) if pool_warm(hub_url, token, name)])
        if not cold:
            break
        next_look(cold, "explorers not run")
    unmarked = mark_active(hub_url, token, names)
    if unmarked:  # not fatal: their culler's clock runs from the server's start
        log(f"could not mark {len(unmarked)} servers active (the token's scopes?): {', '.join(unmarked)}")
    took = time.monotonic() - t0
    log(f"{len(names)} student servers ready after {took:.0f} s")
    return took


def mark_active(hub_url: str, token: str, names: list[str]) -> list[str]:
    """Mark the servers of ``names`` active now (the idle culler's clock starts again); the names refused."""
    from datetime import UTC, datetime
    from urllib.parse import quote

    now = datetime.now(UTC).isoformat().replace("+00:00", "Z")
    body = {"servers": {"": {"last_activity": now}}}
    return [n for n in names if _hub_api(hub_url, token, "POST", f"/users/{quote(n)}/activity", body)[0] != 200]


def pool_warm(hub_url: str, token: str, name: str) -> bool:
    """Whether ``name``'s server has run the explorer in its kernel (:mod:`ueejam.classroom.hub_kernels`'s
    pool): ready, or taken by its student already; a server without that pool (404) counts as warm."""
    import urllib.error
    import urllib.request
    from urllib.parse import quote

    from .hub_kernels import POOL_PATH

    req = urllib.request.Request(
        f"{hub_url.rstrip('/')}/user/{quote(name)}/{POOL_PATH}", headers={"Authorization": f"token {token}"}
    )
    try:
        with urllib.request.urlopen(req, timeout=60) as r:
            pool = json.loads(r.read())
    except urllib.error.HTTPError as e:
        return e.code == 404
    except (OSError, ValueError):
        return False
    return pool.get("ready", 0) > 0 or pool.get("taken", 0) > 0


def class_names(spec: str) -> list[str]:
    """The students of ``--students``: a file of names, one a line (as the hub's ``UEEJAM_HUB_STUDENTS``),
    or a count N: the accounts ``student00`` to ``student{N-1}`` (the hub bench's)."""
    if spec.isdigit():
        if int(spec) < 1:
            raise ValueError(f"--students must be a file or a count >= 1, got {spec!r}")
        return [f"student{i:02d}" for i in range(int(spec))]
    names = [n.strip() for n in Path(spec).read_text().splitlines() if n.strip()]
    if not names:
        raise ValueError(f"no names in {spec}")
    return names


def _main(argv: list[str] | None = None) -> int:
    import argparse

    parser = argparse.ArgumentParser(prog="python -m ueejam.classroom.hub", description=__doc__.splitlines()[0])
    group = parser.add_mutually_exclusive_group(required=True)
    group.add_argument("--prewarm", metavar="DIR", help="solve the app's settings into the class directory DIR")
    group.add_argument(
        "--start-student", metavar="HOME", help="put the app in HOME and seed its class directory (--from)"
    )
    group.add_argument(
        "--prestart",
        action="store_true",
        help=f"before a lecture: start every student's server on the hub (token: ${ENV_LECTURER_TOKEN})",
    )
    parser.add_argument("--from", dest="source", metavar="DIR", help="the pre-warmed class directory")
    parser.add_argument("--hub-url", default="http://127.0.0.1:8000", help="the hub's address (--prestart)")
    parser.add_argument(
        "--students", metavar="FILE_OR_COUNT", help="--prestart: a file of names, one a line, or a count N"
    )
    parser.add_argument(
        "--timeout", type=float, default=PRESTART_TIMEOUT_S, help="--prestart: seconds to wait for the servers"
    )
    args = parser.parse_args(argv)
    if args.prestart:
        token = os.environ.get(ENV_LECTURER_TOKEN)
        if not token:
            parser.error(f"--prestart needs the lecturer's token in ${ENV_LECTURER_TOKEN} (the hub's too)")
        if not args.students:
            parser.error("--prestart needs --students FILE_OR_COUNT")
        try:
            prestart(args.hub_url, token, class_names(args.students), timeout_s=args.timeout)
        except (TimeoutError, RuntimeError, ValueError, OSError) as failed:
            print(f"pre-start failed: {failed}")
            return 1
    elif args.prewarm:
        print(f"pre-warmed {args.prewarm}: {prewarm(args.prewarm)}")
    else:
        if not args.source:
            parser.error("--start-student needs --from DIR (the pre-warmed class directory)")
        print(f"class directory {start_student(args.start_student, args.source)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(_main())

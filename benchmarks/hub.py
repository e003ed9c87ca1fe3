"""A real JupyterHub on this machine for the hub's test and bench: ``deploy/jupyterhub_config.py``.

:func:`start_hub` runs ``python -m jupyterhub`` with the deployment's own config file on
loopback ports, a fresh directory and short cull timeouts, with a read-only API token for
:func:`hub_servers` (which students have a server) and the lecturer's token for :func:`prestart_class`
(every student's server started before the class, as the class server starts its kernels).
:func:`login` signs a student in on the hub's page in Playwright (async), which spawns their server
(unless pre-started) and lands on the explorer.
"""

from __future__ import annotations

import json
import os
import secrets
import subprocess
import sys
import time
import urllib.request
from dataclasses import dataclass
from pathlib import Path

from ueejam.classroom.hub import DEFAULT_URL, ENV_LECTURER_TOKEN, prestart

#: The deployment's config file (outside the package).
CONFIG = Path(__file__).resolve().parents[1] / "deploy" / "jupyterhub_config.py"
#: The class password of a test or bench hub.
PASSWORD = "ueejam-class-password"
#: What the hub's packages need (``deploy/requirements-hub.txt``), for the message when they are missing.
HUB_MISSING = "JupyterHub is not installed: pip install -r deploy/requirements-hub.txt"


def hub_installed() -> bool:
    """Whether the hub's packages are importable (jupyterhub, its proxy and the idle culler)."""
    import importlib.util

    return all(importlib.util.find_spec(m) for m in ("jupyterhub", "configurable_http_proxy", "jupyterhub_idle_culler"))


@dataclass(frozen=True)
class Hub:
    """A running hub: its process, public address, directory, monitor token and lecturer token."""

    proc: subprocess.Popen
    url: str
    directory: Path
    token: str
    lecturer_token: str | None = None

    @property
    def class_dir(self) -> Path:
        """The class's shared directory (the deployment's ``class/``)."""
        return self.directory / "class"

    def app_url(self, student: str) -> str:
        """The explorer in ``student``'s server."""
        return f"{self.url}/user/{student}{DEFAULT_URL}"


def start_hub(directory: Path, port: int, cull_s: int, log) -> Hub:
    """Start the deployment's hub in ``directory`` on 127.0.0.1:``port`` (and the two ports above it)."""
    token, lecturer = secrets.token_hex(16), secrets.token_hex(16)
    Path(directory).mkdir(parents=True, exist_ok=True)
    env = {
        **os.environ,
        "UEEJAM_HUB_PASSWORD": PASSWORD,
        "UEEJAM_HUB_DIR": str(directory),
        "UEEJAM_HUB_PORT": str(port),
        "UEEJAM_HUB_IP": "127.0.0.1",
        "UEEJAM_HUB_CULL_S": str(cull_s),
        "UEEJAM_HUB_MONITOR_TOKEN": token,
        ENV_LECTURER_TOKEN: lecturer,
    }
    env["PYTHONPATH"] = os.pathsep.join(p for p in (str(CONFIG.parents[1]), env.get("PYTHONPATH")) if p)
    proc = subprocess.Popen(
        [sys.executable, "-m", "jupyterhub", "-f", str(CONFIG)],
        cwd=directory,
        env=env,
        stdout=log,
        stderr=subprocess.STDOUT,
        start_new_session=True,
    )
    return Hub(proc, f"http://127.0.0.1:{port}", Path(directory), token, lecturer)


def wait_for_hub(hub: Hub, timeout: float = 120.0) -> float:
    """Block until the hub's login page answers; returns the seconds it took."""
    t0 = time.monotonic()
    while time.monotonic() - t0 < timeout:
        if hub.proc.poll() is not None:
            raise RuntimeError(f"the hub exited (status {hub.proc.returncode}) before it answered")
        try:
            with urllib.request.urlopen(f"{hub.url}/hub/login", timeout=5) as r:
                if r.status == 200:
                    return time.monotonic() - t0
        except OSError:
            pass
        time.sleep(0.5)  # polling interval of the condition
    raise TimeoutError(f"the hub did not answer within {timeout:g} s")


def hub_servers(hub: Hub) -> dict[str, dict]:
    """Each user's default server (the hub's API, read-only token): name -> server model, running ones only."""
    req = urllib.request.Request(f"{hub.url}/hub/api/users", headers={"Authorization": f"token {hub.token}"})
    with urllib.request.urlopen(req, timeout=30) as r:
        users = json.loads(r.read())
    return {u["name"]: u["servers"][""] for u in users if "" in u.get("servers", {})}


def stop_hub(hub: Hub, timeout: float = 120) -> None:
    """SIGTERM (the hub stops its servers, the proxy and the culler), then SIGKILL of its group if it hangs."""
    import signal

    if hub.proc.poll() is None:
        hub.proc.terminate()
        try:
            hub.proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(hub.proc.pid, signal.SIGKILL)
            hub.proc.wait(timeout=timeout)


def student_name(index: int) -> str:
    """The hub account of student ``index`` (as ``python -m ueejam.classroom.hub --students N`` names them)."""
    return f"student{index:02d}"


def prestart_class(hub: Hub, indices, timeout: float = 900.0, log=print) -> float:
    """The lecturer's pre-start (:func:`ueejam.classroom.hub.prestart`) of students ``indices``; returns its seconds."""
    return prestart(hub.url, hub.lecturer_token, [student_name(i) for i in indices], timeout_s=timeout, log=log)


async def login(page, hub: Hub, student: str, timeout_s: float) -> None:
    """Sign ``student`` in on the hub's page (async Playwright): the hub spawns their server and opens the app."""
    timeout = timeout_s * 1000  # a hub busy with a class's spawns answers slowly: not Playwright's 30 s
    await page.goto(f"{hub.url}/hub/login", timeout=timeout)
    await page.fill("#username_input", student, timeout=timeout)
    await page.fill("#password_input", PASSWORD, timeout=timeout)
    await page.click("#login_submit", timeout=timeout)


#: Where the hub's bench keeps its records (with the class server's of the same command): the book's
#: classroom page reads them.
HUB_RECORDS = Path(__file__).resolve().parent / "results" / "hub-bench.json"


def save_comparison(records: list[dict], path: str | Path = HUB_RECORDS) -> None:
    """Keep ``records`` (runs of one command: the class server's and the hub's) at ``path``, replacing
    any of the same server, class size and behaviour."""
    path = Path(path)

    def key(r: dict) -> tuple:
        return r.get("server", "classroom"), r["students"], r["behaviour"]

    kept = json.loads(path.read_text()) if path.is_file() else []
    new = {key(r) for r in records}
    merged = sorted([r for r in kept if key(r) not in new] + list(records), key=lambda r: (r["students"], *key(r)))
    path.write_text(json.dumps(merged, indent=1) + "\n")

"""The deployment's files (deploy/): the one-machine hub's config, the Kubernetes values, the sizing.

Fast: nothing is started. The hub itself runs in tests/test_hub.py (full run). The Helm values were
validated once against the chart's schema (deploy/z2jh/README.md says how); here their structure is
checked against what the explorer's server needs, and their limits against the measured ones.
"""

from __future__ import annotations

import json
from pathlib import Path

import pytest
import yaml
from traitlets.config.loader import PyFileConfigLoader

from ueejam.classroom.hub import (
    DEFAULT_URL,
    LECTURER_SCOPES,
    _main,
    class_names,
    cluster_sizing,
    hub_record,
    install_app,
    prestart,
    servers_table,
    side_by_side,
    singleuser_args,
    sizing_table,
    start_student,
    student_limits,
)
from ueejam.classroom.server import ENV_DIR, ENV_SLOTS, NOTEBOOK, TEMPLATE
from ueejam.classroom.settings import ENV_SETTINGS, explorer_settings, load_settings, save_settings

ROOT = Path(__file__).resolve().parents[1]
DEPLOY = ROOT / "deploy"


def _hub_config(tmp_path, monkeypatch, **env):
    for name, value in {"UEEJAM_HUB_PASSWORD": "a-class-password", "UEEJAM_HUB_DIR": str(tmp_path), **env}.items():
        monkeypatch.setenv(name, value)
    return PyFileConfigLoader("jupyterhub_config.py", path=str(DEPLOY)).load_config()


def test_the_hub_config_opens_every_server_on_the_explorer_with_the_culler_and_the_measured_limits(
    tmp_path, monkeypatch
):
    c = _hub_config(tmp_path, monkeypatch, UEEJAM_HUB_PORT="18100", UEEJAM_HUB_CULL_S="40")
    assert c.JupyterHub.bind_url == "http://127.0.0.1:18100"  # loopback unless told
    assert c.Spawner.default_url == DEFAULT_URL == "/voila/render/explorer-app.ipynb"
    assert f"--VoilaConfiguration.template={TEMPLATE}" in c.Spawner.args
    culler = next(s for s in c.JupyterHub.services if s["name"] == "idle-culler")
    assert "--timeout=40" in culler["command"] and "jupyterhub_idle_culler" in culler["command"]
    assert "delete:servers" in next(r for r in c.JupyterHub.load_roles if r["name"] == "idle-culler")["scopes"]
    env = c.Spawner.environment
    assert env[ENV_DIR] == str(tmp_path / "class") and int(env[ENV_SLOTS]) >= 1
    assert (tmp_path / "class").stat().st_mode & 0o077 == 0  # the class's pickles: the hub's user's alone
    assert env[ENV_SETTINGS](type("S", (), {"home_dir": "/h/ann"})()) == "/h/ann/.ueejam/explorer-settings.json"
    limits = student_limits()
    assert (c.Spawner.mem_limit, c.Spawner.cpu_limit) == (limits.mem_limit, limits.cpu_limit)
    assert (c.Spawner.mem_guarantee, c.Spawner.cpu_guarantee) == (limits.mem_guarantee, limits.cpu_guarantee)
    assert c.SharedPasswordAuthenticator.user_password == "a-class-password" and c.Authenticator.allow_all


def test_the_hub_config_refuses_a_short_password_and_a_short_cull(tmp_path, monkeypatch):
    with pytest.raises(SystemExit, match="UEEJAM_HUB_PASSWORD"):
        _hub_config(tmp_path, monkeypatch, UEEJAM_HUB_PASSWORD="short")
    with pytest.raises(SystemExit, match="UEEJAM_HUB_CULL_S must be at least 10 s, got 5"):
        _hub_config(tmp_path, monkeypatch, UEEJAM_HUB_CULL_S="5")


def test_a_roster_file_allows_its_names_only(tmp_path, monkeypatch):
    roster = tmp_path / "class.txt"
    roster.write_text("ann\n\nben \n")
    c = _hub_config(tmp_path, monkeypatch, UEEJAM_HUB_STUDENTS=str(roster))
    assert c.Authenticator.allowed_users == {"ann", "ben"} and "allow_all" not in c.Authenticator


def test_the_lecturer_service_and_its_role_exist_only_with_its_token(tmp_path, monkeypatch):
    monkeypatch.delenv("UEEJAM_HUB_LECTURER_TOKEN", raising=False)
    c = _hub_config(tmp_path, monkeypatch)
    assert "ueejam-lecturer" not in [s["name"] for s in c.JupyterHub.services]
    assert "ueejam-lecturer" not in [r["name"] for r in c.JupyterHub.load_roles]
    c = _hub_config(tmp_path, monkeypatch, UEEJAM_HUB_LECTURER_TOKEN="a-lecturer-token")
    assert {"name": "ueejam-lecturer", "api_token": "a-lecturer-token"} in c.JupyterHub.services
    role = next(r for r in c.JupyterHub.load_roles if r["name"] == "ueejam-lecturer")
    assert role["services"] == ["ueejam-lecturer"]
    assert sorted(role["scopes"]) == sorted(LECTURER_SCOPES)
    assert sorted(LECTURER_SCOPES) == [
        "access:servers",
        "admin:users",
        "read:servers",
        "start:servers",
        "users:activity",
    ]
    from jupyterhub.scopes import scope_definitions

    assert set(LECTURER_SCOPES) <= set(scope_definitions)  # names the installed JupyterHub knows


class _FakeHub:
    """The hub's REST API as :func:`prestart` uses it, on a loopback port; records every request."""

    def __init__(self, existing=(), never_ready=()):
        import http.server
        import threading

        self.users = {name: None for name in existing}  # name -> None (no server), "pending" or "ready"
        self.never_ready = set(never_ready)
        self.requests = []
        fake = self

        class Handler(http.server.BaseHTTPRequestHandler):
            def log_message(self, *args):
                pass

            def _answer(self, status, body=None):
                data = b"" if body is None else json.dumps(body).encode()
                self.send_response(status)
                self.send_header("Content-Length", str(len(data)))
                self.end_headers()
                self.wfile.write(data)

            def _handle(self):
                length = int(self.headers.get("Content-Length") or 0)
                body = json.loads(self.rfile.read(length)) if length else None
                fake.requests.append((self.command, self.path, body, self.headers["Authorization"]))
                if self.headers["Authorization"] != "token the-token":
                    return self._answer(403, {"message": "forbidden"})
                parts = self.path.split("/")  # "", "hub", "api", "users", name, "server" | "activity"
                if parts[1] == "user":  # "", "user", name, "ueejam", "pool": the student's server (the proxy's)
                    ready = fake.users.get(parts[2]) == "ready"
                    return self._answer(200, {"ready": int(ready), "starting": int(not ready), "taken": 0})
                name = parts[4] if len(parts) > 4 else None
                if self.command == "POST" and self.path == "/hub/api/users":
                    for n in body["usernames"]:
                        fake.users[n] = None
                    return self._answer(201, [{"name": n} for n in body["usernames"]])
                if name not in fake.users:
                    return self._answer(404, {"message": "no such user"})
                if self.command == "GET":
                    state = fake.users[name]
                    if state == "pending" and name not in fake.never_ready:
                        fake.users[name] = "ready"  # ready at the next look
                    servers = {} if state is None else {"": {"ready": state == "ready", "pending": None}}
                    return self._answer(200, {"name": name, "servers": servers})
                if parts[5] == "server":
                    if fake.users[name] == "ready":
                        return self._answer(400, {"message": f"{name}'s server is already running"})
                    fake.users[name] = "pending"
                    return self._answer(202)
                return self._answer(200 if fake.users[name] else 400)  # activity

            do_GET = do_POST = _handle

        self.server = http.server.ThreadingHTTPServer(("127.0.0.1", 0), Handler)
        self.url = f"http://127.0.0.1:{self.server.server_address[1]}"
        self.thread = threading.Thread(target=self.server.serve_forever, daemon=True)

    def __enter__(self):
        self.thread.start()
        return self

    def __exit__(self, *exc):
        self.server.shutdown()
        self.server.server_close()


def test_prestart_creates_the_missing_accounts_starts_every_server_and_waits_until_ready():
    with _FakeHub(existing=["ann"]) as hub:
        hub.users["ann"] = "ready"  # ann's server already runs: 400, as the hub answers
        took = prestart(hub.url + "/", "the-token", ["ann", "ben", "cy", "ben"], 10, poll_s=0.01, log=lambda *a: None)
        assert took >= 0 and hub.users == {"ann": "ready", "ben": "ready", "cy": "ready"}
        posts = [(path, body) for method, path, body, _ in hub.requests if method == "POST"]
        assert posts[0] == ("/hub/api/users", {"usernames": ["ben", "cy"]})  # only those that did not exist
        assert [p for p, _ in posts[1:4]] == [f"/hub/api/users/{n}/server" for n in ("ann", "ben", "cy")]
        activity = posts[4:]  # the culler's clock starts once the class is ready
        assert [p for p, _ in activity] == [f"/hub/api/users/{n}/activity" for n in ("ann", "ben", "cy")]
        assert set(activity[0][1]) == {"servers"} and activity[0][1]["servers"][""]["last_activity"].endswith("Z")
        assert {auth for *_, auth in hub.requests} == {"token the-token"}
        pools = [path for method, path, *_ in hub.requests if method == "GET" and path.startswith("/user/")]
        assert pools == [f"/user/{n}/ueejam/pool" for n in ("ann", "ben", "cy")]  # each explorer has run


def test_prestart_names_the_students_not_ready_in_time_and_a_refusal():
    with _FakeHub(never_ready=["ben", "dan"]) as hub:
        # 2 s: many looks at 0.01 s apart (ann is ready at her second), even on a loaded machine
        with pytest.raises(TimeoutError, match=r"^2 of 3 student servers not ready within 2 s: ben, dan$"):
            prestart(hub.url, "the-token", ["ann", "ben", "dan"], timeout_s=2.0, poll_s=0.01, log=lambda *a: None)
        with pytest.raises(RuntimeError, match="the hub refused to read eve \\(403\\): {'message': 'forbidden'}"):
            prestart(hub.url, "a-wrong-token", ["eve"], log=lambda *a: None)


def test_prestart_keeps_the_ready_servers_active_while_the_others_start(monkeypatch):
    import ueejam.classroom.hub as hub_module

    monkeypatch.setattr(hub_module, "MARK_ACTIVE_EVERY_S", 0.0)  # a mark at every look
    with _FakeHub(never_ready=["dan"]) as hub:
        with pytest.raises(TimeoutError, match=r"^1 of 3 student servers not ready within 2 s: dan$"):
            prestart(hub.url, "the-token", ["ann", "ben", "dan"], timeout_s=2.0, poll_s=0.01, log=lambda *a: None)
    marked = [path.split("/")[4] for method, path, *_ in hub.requests if path.endswith("/activity")]
    assert marked.count("ann") >= 2 and marked.count("ben") >= 2  # the culler's clock kept at zero meanwhile
    assert "dan" not in marked  # not ready: nothing to keep


def test_prestart_says_when_the_hub_refuses_to_keep_a_ready_server_active(monkeypatch):
    import ueejam.classroom.hub as hub_module

    monkeypatch.setattr(hub_module, "MARK_ACTIVE_EVERY_S", 0.0)
    monkeypatch.setattr(hub_module, "mark_active", lambda url, token, names: list(names))  # every mark refused
    lines = []
    with _FakeHub(never_ready=["dan"]) as hub:
        with pytest.raises(TimeoutError, match=r"^1 of 3 student servers not ready within 2 s: dan$"):
            prestart(hub.url, "the-token", ["ann", "ben", "dan"], timeout_s=2.0, poll_s=0.01, log=lines.append)
    refused = [line.partition(": ")[2] for line in lines if line.startswith("could not mark")]
    assert refused and set(", ".join(refused).split(", ")) == {"ann", "ben"}  # the ready ones, each said


def test_the_prestart_command_reads_the_token_and_the_class(tmp_path, monkeypatch, capsys):
    roster = tmp_path / "class.txt"
    roster.write_text("ann\n\nben \n")
    assert class_names(str(roster)) == ["ann", "ben"]
    assert class_names("3") == ["student00", "student01", "student02"]  # the hub bench's accounts
    monkeypatch.delenv("UEEJAM_HUB_LECTURER_TOKEN", raising=False)
    with pytest.raises(SystemExit):
        _main(["--prestart", "--students", "3"])
    assert "UEEJAM_HUB_LECTURER_TOKEN" in capsys.readouterr().err
    monkeypatch.setenv("UEEJAM_HUB_LECTURER_TOKEN", "the-token")
    with _FakeHub() as hub:
        assert _main(["--prestart", "--hub-url", hub.url, "--students", str(roster)]) == 0
        assert hub.users == {"ann": "ready", "ben": "ready"}
    assert "2 student servers ready after" in capsys.readouterr().out


def _mib(text) -> float:
    value = str(text)
    assert value.endswith("M"), value
    return float(value[:-1])


def test_the_helm_values_serve_the_explorer_with_the_measured_limits_and_culling():
    values = yaml.safe_load((DEPLOY / "z2jh" / "config.yaml").read_text())
    assert set(values) <= {"hub", "singleuser", "cull", "scheduling", "prePuller", "proxy"}  # the chart's keys
    su = values["singleuser"]
    assert su["defaultUrl"] == DEFAULT_URL
    # the same Voila settings as the one-machine hub, but the address (the chart's defaultUrl sets it)
    assert values["hub"]["config"]["KubeSpawner"]["args"] == [a for a in singleuser_args() if "default_url" not in a]
    limits = student_limits()
    mib = 1024**2
    assert _mib(su["memory"]["limit"]) == limits.mem_limit / mib
    assert _mib(su["memory"]["guarantee"]) == limits.mem_guarantee / mib
    assert (su["cpu"]["limit"], su["cpu"]["guarantee"]) == (limits.cpu_limit, limits.cpu_guarantee)
    env = su["extraEnv"]
    assert env[ENV_DIR].startswith("/home/jovyan/") and env[ENV_SLOTS] == "1"  # the student's own, one solve
    assert env[ENV_SETTINGS].startswith("/home/jovyan/")
    assert env["JUPYTER_PATH"].endswith("ueejam/classroom/data/jupyter")
    hook = su["lifecycleHooks"]["postStart"]["exec"]["command"]
    assert hook[:3] == ["python", "-m", "ueejam.classroom.hub"] and "--start-student" in hook
    assert values["cull"]["enabled"] and values["cull"]["timeout"] >= 600
    dockerfile = (DEPLOY / "z2jh" / "Dockerfile").read_text()
    assert "requirements.txt" in dockerfile and "--prewarm /opt/ueejam/class" in dockerfile
    assert hook[hook.index("--from") + 1] == "/opt/ueejam/class"


def test_the_limits_come_from_the_measured_server_kernel_and_cpu():
    record = dict(kernel_rss_mb=200.0, singleuser_rss_mb=100.0, cpu_per_student=1.5)
    lim = student_limits(record)
    assert lim.mem_guarantee == 288 * 1024**2  # 300 MB = 286.1 MiB, rounded up to 16 MiB
    assert lim.mem_limit == 768 * 1024**2  # 1.5 * (95.4 + 2 * 190.7) = 715.3 MiB, up to 64 MiB
    assert lim.cpu_guarantee == 0.05 and lim.cpu_limit == 1.0  # 1.5 CPU-s a minute: 0.025 cores, up to 0.05
    size = cluster_sizing(200, lim, node_cores=4.0, node_memory_gib=16.0)
    assert size.memory_guaranteed_gib == pytest.approx(200 * 288 / 1024)
    assert size.cpu_guaranteed == pytest.approx(10.0) and size.cpu_busy_average == pytest.approx(5.0)
    assert size.nodes == 4  # memory: 56.25 GiB on 14.4 GiB a node; CPU: 10 cores on 3.6 a node, 3 nodes
    with pytest.raises(ValueError, match="students must be an integer >= 1, got 0"):
        cluster_sizing(0, lim)


def test_the_book_s_side_by_side_table_is_the_last_pair_of_runs_of_one_class(tmp_path):
    page = (ROOT / "book" / "hub-servers.md").read_text()
    assert page == servers_table()
    classroom, hub = side_by_side()
    assert (classroom["server"], hub["server"]) == ("classroom", "hub")
    assert all(classroom[k] == hub[k] for k in ("students", "minutes", "behaviour", "seed"))
    # what book/classroom.md says of the table: both without an error, the hub the slower and the larger
    assert hub["errors"] == hub["console_errors"] == classroom["errors"] == classroom["console_errors"] == 0
    assert hub["first"]["p95"] > classroom["first"]["p95"] and hub["update"]["p95"] > classroom["update"]["p95"]
    assert hub["memory_per_student_mb"] > classroom["memory_per_student_mb"]
    lone = tmp_path / "hub-bench.json"
    lone.write_text(json.dumps([dict(hub, students=hub["students"] + 1)] + [classroom]))
    with pytest.raises(ValueError, match="no hub run with the class server's run of the same class before it"):
        side_by_side(lone)


def test_the_book_s_sizing_table_is_the_one_computed_from_the_hub_s_record():
    page = (ROOT / "book" / "hub-sizing.md").read_text()
    assert page == sizing_table(200, hub_record())
    assert hub_record()["errors"] == 0 and hub_record()["server"] == "hub"


def test_kept_settings_round_trip_and_a_foreign_file_is_ignored(tmp_path):
    from ueejam.classroom.explorer import Explorer

    ex = Explorer(T=220.0, jammers=[(100.0, 200.0)], algorithms=["max-ee"])
    path = tmp_path / ".ueejam" / "explorer-settings.json"
    save_settings(explorer_settings(ex), path)
    kept = load_settings(path)
    assert kept["T"] == 220.0 and kept["jammers"] == [(100.0, 200.0)] and kept["algorithms"] == ["max-ee"]
    assert Explorer(**kept).T == 220.0
    assert path.parent.stat().st_mode & 0o077 == 0
    for foreign in ("not json", json.dumps({"T": 1.0}), json.dumps({**json.loads(path.read_text()), "T": "x"})):
        path.write_text(foreign)
        assert load_settings(path) == {}
    assert load_settings(tmp_path / "none.json") == {}


def test_the_app_starts_from_the_student_s_kept_settings(tmp_path, monkeypatch):
    from ueejam.classroom.explorer import Explorer
    from ueejam.classroom.widgets import explorer

    path = tmp_path / "explorer-settings.json"

    save_settings(explorer_settings(Explorer(T=180.0)), path)
    monkeypatch.setenv(ENV_SETTINGS, str(path))
    monkeypatch.delenv(ENV_DIR, raising=False)
    app = explorer(T=200.0, dt=2.0)
    try:
        assert app.T.value == 180.0 and app.settings_path == path
    finally:
        app.close()


def test_a_student_s_server_start_puts_the_app_and_their_own_seeded_class_directory(tmp_path):
    prewarmed = tmp_path / "image" / "results"
    prewarmed.mkdir(parents=True)
    (prewarmed / "a.pkl").write_bytes(b"entry")
    (prewarmed / "f.png").write_bytes(b"png")
    (prewarmed / "lookups.log").write_text("hit\n")
    home = tmp_path / "home"
    target = start_student(home, prewarmed.parent)
    assert (home / NOTEBOOK.name).read_bytes() == NOTEBOOK.read_bytes()
    assert sorted(p.name for p in (target / "results").iterdir()) == ["a.pkl", "f.png"]
    assert target.stat().st_mode & 0o077 == 0
    (target / "results" / "a.pkl").write_bytes(b"the student's")
    start_student(home, prewarmed.parent)  # the next start replaces no entry of theirs
    assert (target / "results" / "a.pkl").read_bytes() == b"the student's"
    assert install_app(home) == home / NOTEBOOK.name


def test_the_ci_script_installs_the_hub_s_requirements_pinned():
    assert "pip install -r deploy/requirements-hub.txt" in (ROOT / ".ci" / "run").read_text()
    pins = [line for line in (DEPLOY / "requirements-hub.txt").read_text().splitlines() if line and line[0] != "#"]
    assert pins and all("==" in line for line in pins)
    assert any(line.startswith("jupyterhub==") for line in pins)


def test_a_hub_s_log_errors_are_those_between_its_start_and_its_stop():
    from benchmarks.classroom import HUB_RUNNING, HUB_STOPPING, server_log_errors

    log = "\n".join(
        [
            "[E 01 configurable_http_proxy] 404 GET /hub/login",  # the proxy before the hub's route: not counted
            f"[I 02 JupyterHub app] {HUB_RUNNING} http://127.0.0.1:8000",
            "[I 03 ServerApp] Kernel started",
            "[E 04 ServerApp] Uncaught exception GET /user/ann/api/kernels",
            f"[I 05 JupyterHub app] Received signal SIGTERM, {HUB_STOPPING}...",
            "[E 06 ServerApp] stopping",
        ]
    )
    assert server_log_errors(log, hub=True) == ["[E 04 ServerApp] Uncaught exception GET /user/ann/api/kernels"]
    assert server_log_errors(log) == []  # a class server's log has other marks

# JupyterHub for a class on one machine: the explorer in each student's own server.
#
#   UEEJAM_HUB_PASSWORD='<the class password>' jupyterhub -f deploy/jupyterhub_config.py
#
# (the packages: pip install -r requirements.txt -r deploy/requirements-hub.txt). Each student logs in
# with a name of their own and the class's password, and their server (a jupyter_server with Voila's
# extension) opens on the explorer (ueejam.classroom.hub.DEFAULT_URL). The idle culler stops a server
# whose tab has been closed for UEEJAM_HUB_CULL_S seconds. book/classroom.md says when to choose this
# rather than `python -m ueejam classroom`, or the Kubernetes values in deploy/z2jh/.
#
# Settings, from the environment (each has a default but the password):
#   UEEJAM_HUB_PASSWORD   the class's password (8 characters or more); students share it and pick their names
#   UEEJAM_HUB_STUDENTS   a file of the names allowed, one a line (default: any name)
#   UEEJAM_HUB_IP         address to listen on (default 127.0.0.1; 0.0.0.0 for the room's network)
#   UEEJAM_HUB_PORT       the hub's public port (default 8000); the hub's own API and the proxy's take
#                         UEEJAM_HUB_PORT + 1 and + 2
#   UEEJAM_HUB_DIR        the hub's files: database, cookie secret, the students' homes, the class's shared
#                         results (default ~/ueejam-hub)
#   UEEJAM_HUB_CULL_S     seconds a server may be idle (its tab closed) before the culler stops it (default 600)
#   UEEJAM_HUB_MONITOR_TOKEN  an API token for a read-only service "ueejam-monitor" (the hub's bench and test)
#   UEEJAM_HUB_LECTURER_TOKEN an API token for a service "ueejam-lecturer" that creates the class's accounts
#                         and starts their servers before a lecture: python -m ueejam.classroom.hub --prestart
#                         (the same variable set; book/classroom.md)
import os
import sys
from pathlib import Path

from ueejam.cache import private_directory
from ueejam.classroom.hub import (
    DEFAULT_URL,
    ENV_LECTURER_TOKEN,
    LECTURER_SCOPES,
    hub_record,
    install_app,
    singleuser_args,
    singleuser_environment,
    student_environment,
    student_limits,
)
from ueejam.classroom.solvequeue import default_slots

#: The repository this config is in: its benchmarks/results/ hold the hub bench's recorded runs.
ROOT = Path(__file__).resolve().parents[1]

c = get_config()  # noqa: F821 (JupyterHub's config loader defines it)

password = os.environ.get("UEEJAM_HUB_PASSWORD", "")
if len(password) < 8:
    raise SystemExit("set UEEJAM_HUB_PASSWORD to the class's password (8 characters or more)")
ip = os.environ.get("UEEJAM_HUB_IP", "127.0.0.1")
port = int(os.environ.get("UEEJAM_HUB_PORT", "8000"))
state = Path(os.environ.get("UEEJAM_HUB_DIR", Path.home() / "ueejam-hub")).resolve()
cull_s = int(os.environ.get("UEEJAM_HUB_CULL_S", "600"))
if cull_s < 10:
    raise SystemExit(f"UEEJAM_HUB_CULL_S must be at least 10 s, got {cull_s}")
state.mkdir(parents=True, exist_ok=True)
class_dir = private_directory(state / "class")  # the class's results (pickles): this user's alone

# ---------------------------------------------------------------- the hub, its proxy, its files
c.JupyterHub.bind_url = f"http://{ip}:{port}"
c.JupyterHub.hub_bind_url = f"http://127.0.0.1:{port + 1}"
c.ConfigurableHTTPProxy.api_url = f"http://127.0.0.1:{port + 2}"
c.ConfigurableHTTPProxy.command = [sys.executable, str(Path(__file__).resolve().parent / "hub_proxy.py")]
c.JupyterHub.db_url = f"sqlite:///{state / 'jupyterhub.sqlite'}"
c.JupyterHub.cookie_secret_file = str(state / "jupyterhub_cookie_secret")
c.JupyterHub.pid_file = str(state / "jupyterhub.pid")
c.ConfigurableHTTPProxy.pid_file = str(state / "proxy.pid")
# how often the hub reads the proxy's record of each server's traffic: often enough for the culler
c.JupyterHub.last_activity_interval = max(5, min(300, cull_s // 4))

# ---------------------------------------------------------------- the students' accounts
c.JupyterHub.authenticator_class = "shared-password"
c.SharedPasswordAuthenticator.user_password = password
roster = os.environ.get("UEEJAM_HUB_STUDENTS")
if roster:
    c.Authenticator.allowed_users = {n.strip() for n in Path(roster).read_text().splitlines() if n.strip()}
else:
    c.Authenticator.allow_all = True

# ---------------------------------------------------------------- each student's server
# every server runs as the hub's user, in a home of its own: the class shares one result directory
# and one solve queue, as under `python -m ueejam classroom` (book/classroom.md: what that trusts)
c.JupyterHub.spawner_class = "simple"
c.SimpleLocalProcessSpawner.home_dir_template = str(state / "homes" / "{username}")
c.Spawner.cmd = [sys.executable, "-m", "jupyterhub.singleuser"]
c.Spawner.default_url = DEFAULT_URL
c.Spawner.args = singleuser_args()
if os.geteuid() == 0:  # the hub runs as root (a container, CI): so does every server, with jupyter_server's consent
    c.Spawner.args.append("--ServerApp.allow_root=True")
c.Spawner.env_keep = ["PATH", "LANG", "LC_ALL", "JUPYTERHUB_SINGLEUSER_APP"]
activity_s = max(5, min(300, cull_s // 4))  # each server tells the hub of its activity this often
c.Spawner.environment = {
    **singleuser_environment(class_dir, default_slots()),
    "JUPYTERHUB_ACTIVITY_INTERVAL": str(activity_s),
    **{
        name: (lambda spawner, name=name: student_environment(spawner.home_dir)[name])
        for name in student_environment("")
    },
}
# many servers start at once when a class arrives on two cores: wait for them
c.Spawner.start_timeout = 300
c.Spawner.http_timeout = 300
# the limits measured per student (ueejam.classroom.hub.student_limits); a local process spawner
# passes them to the server as MEM_LIMIT and CPU_LIMIT but does not enforce them (book/classroom.md)
try:
    limits = student_limits(hub_record(ROOT / "benchmarks" / "results" / "hub-bench.json"))  # in the repository
except (OSError, ValueError) as missing:
    print(f"no limits per student: {missing} (run python -m benchmarks classroom --server hub --record)")
else:
    for name, value in limits.spawner_config().items():
        setattr(c.Spawner, name, value)


def pre_spawn_hook(spawner):
    """The student's home, with the app notebook (a fresh copy at each start)."""
    install_app(spawner.home_dir)


c.Spawner.pre_spawn_hook = pre_spawn_hook

# ---------------------------------------------------------------- the idle culler, and a monitor
c.JupyterHub.services = [
    {
        "name": "idle-culler",
        "command": [
            sys.executable,
            "-m",
            "jupyterhub_idle_culler",
            f"--timeout={cull_s}",
            f"--cull-every={max(5, cull_s // 4)}",
        ],
    }
]
c.JupyterHub.load_roles = [
    {
        "name": "idle-culler",
        "scopes": ["list:users", "read:users:activity", "read:servers", "delete:servers"],
        "services": ["idle-culler"],
    }
]
monitor = os.environ.get("UEEJAM_HUB_MONITOR_TOKEN")
if monitor:
    c.JupyterHub.services.append({"name": "ueejam-monitor", "api_token": monitor})
    c.JupyterHub.load_roles.append(
        {
            "name": "ueejam-monitor",
            "scopes": ["list:users", "read:users", "read:servers"],
            "services": ["ueejam-monitor"],
        }
    )
# the lecturer's pre-start (ueejam.classroom.hub.prestart): every student's server before the lecture.
# The culler counts a server nobody has opened yet as idle since its last activity (jupyterhub-idle-culler
# 2.0: last_activity, else its start); it has no option for a server not opened yet (--max-age culls even
# busy servers, --cull-users deletes accounts; only a Python cull_arbiter_hook could, and a server's model
# does not tell "opened"). So the pre-start marks every server active once the whole class is ready: the
# students have UEEJAM_HUB_CULL_S from then to arrive (600 s by default; set it longer than the latest
# student comes after the pre-start), and a later student's server, culled, starts again at their login.
lecturer = os.environ.get(ENV_LECTURER_TOKEN)
if lecturer:
    c.JupyterHub.services.append({"name": "ueejam-lecturer", "api_token": lecturer})
    c.JupyterHub.load_roles.append(
        {"name": "ueejam-lecturer", "scopes": list(LECTURER_SCOPES), "services": ["ueejam-lecturer"]}
    )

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
- **A reload keeps the student's settings.** In a single-user server Voila's extension has
  no pool of pre-run kernels (that is its standalone app's), so a reload runs the notebook in
  a fresh kernel. The explorer keeps the student's last solved settings in a file of their own
  (:data:`ENV_SETTINGS`, in their home: :mod:`ueejam.classroom.settings`) and starts from them;
  the figure then comes from the class's results. A refused setting is never kept: it stays
  in that student's page only, and a reload shows their last good result.
- **Limits per student from the bench's measurements** (:func:`student_limits`): memory for
  the single-user server and two explorer kernels (a reload's new kernel starts before the old
  one's page has gone), CPU for one solve at a time.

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

from .records import RECORDS, load_records
from .server import (
    _THREAD_VARS,
    ENV_DIR,
    ENV_SLOTS,
    IOPUB_TIMEOUT_S,
    JUPYTER_DATA,
    NOTEBOOK,
    TEMPLATE,
)
from .settings import ENV_SETTINGS, SETTINGS_NAME

#: The app's file name in a student's home (and so in the Voila address).
APP_NAME = NOTEBOOK.name
#: Where each student's server opens: the app, rendered by Voila's server extension.
DEFAULT_URL = f"/voila/render/{APP_NAME}"
#: JupyterLab extensions of requirements.txt that need JupyterLab's own shell (its document manager,
#: its main menu): Voila's page in a single-user server does not load them.
LAB_ONLY_EXTENSIONS = ("jupyterlab-jupytext", "ipylab")
#: Explorer kernels a student may hold at once: the page's, and a reload's new one while the old
#: one is still shutting down (its page's unload request).
KERNELS_PER_STUDENT = 2
#: Resident size of one student's single-user server without its kernels (jupyter_server, Voila's
#: extension and the hub's), MB: the median measured by the hub's bench (``benchmarks.classroom``,
#: ``--server hub``), rounded up; the record's own figure is used when it has one.
SINGLEUSER_RSS_MB = 110.0
#: Headroom on a student's measured memory for the limit (a larger figure, a second tab).
MEMORY_HEADROOM = 1.5


def singleuser_args() -> list[str]:
    """The single-user server's command-line options: Voila's extension set as the class server sets Voila."""
    return [
        f"--ServerApp.default_url={DEFAULT_URL}",
        f"--VoilaConfiguration.template={TEMPLATE}",
        "--VoilaConfiguration.show_tracebacks=False",
        # JupyterLab extensions of the environment that expect JupyterLab's shell fail on Voila's page in a
        # jupyter_server (console errors): not loaded there
        f"--VoilaConfiguration.extension_denylist={json.dumps(list(LAB_ONLY_EXTENSIONS))}",
        f"--VoilaExecutor.iopub_timeout={IOPUB_TIMEOUT_S:g}",
        "--VoilaExecutor.raise_on_iopub_timeout=True",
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
    """Memory and CPU per student, from a recorded class (default: the 30-student "real" record).

    - memory guarantee: the single-user server (the record's ``singleuser_rss_mb`` if the hub's bench
      measured it, else :data:`SINGLEUSER_RSS_MB`) and one kernel (the record's median kernel,
      ``kernel_rss_mb``): what a student uses;
    - memory limit: the server and :data:`KERNELS_PER_STUDENT` kernels, times :data:`MEMORY_HEADROOM`,
      rounded up to 64 MB: a reload's two kernels at once, and a larger figure;
    - CPU guarantee: the record's server CPU per student (``cpu_per_student``, CPU-s per minute) as
      cores, rounded up to 0.05: what a student used on average;
    - CPU limit: one core, what one solve uses (one thread per kernel): a student never waits for
      their own share while the machine has cores free.
    """
    if record is None:
        record = default_record()
    kernel_mb = float(record["kernel_rss_mb"])
    server_mb = float(record.get("singleuser_rss_mb") or SINGLEUSER_RSS_MB)
    average = float(record["cpu_per_student"]) / 60
    mb = 1024**2
    limit_mb = 64 * math.ceil(MEMORY_HEADROOM * (server_mb + KERNELS_PER_STUDENT * kernel_mb) / 64)
    return StudentLimits(
        mem_guarantee=int(math.ceil(server_mb + kernel_mb) * mb),
        mem_limit=int(limit_mb * mb),
        cpu_guarantee=math.ceil(average / 0.05) * 0.05,
        cpu_limit=1.0,
        kernel_mb=kernel_mb,
        server_mb=server_mb,
        cpu_cores_average=average,
    )


def default_record(path: str | Path = RECORDS, server: str = "classroom") -> dict:
    """The largest recorded "real" class of ``server`` (its most spare kernels first), else the largest record."""
    records = load_records(path)
    real = [r for r in records if r["behaviour"] == "real" and r.get("server", "classroom") == server]
    pool = real or records
    biggest = max(r["students"] for r in pool)
    return next(r for r in pool if r["students"] == biggest)

"""The wheel, installed outside the repository, serves the classroom app (``ueejam classroom``).

The app notebook is package data of ``ueejam.classroom``, so an installed wheel finds it
without the repository; the benchmarks stay out of the wheel. The virtual environment
sees the machine's packages (``--system-site-packages``: no downloads), but its own copy
of ueejam comes first, and the test checks that the server and its kernel import that one.
"""

from __future__ import annotations

import os
import signal
import subprocess
import sys
import time
import urllib.request
import zipfile
from pathlib import Path

import pytest

pytestmark = pytest.mark.server

ROOT = Path(__file__).resolve().parents[1]


def _free_port() -> int:
    import socket

    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


@pytest.fixture(scope="module")
def installed(tmp_path_factory):
    """A virtual environment outside the repository with the wheel installed: its python and scripts."""
    tmp = tmp_path_factory.mktemp("wheel")
    dist = tmp / "dist"
    subprocess.run(
        [sys.executable, "-m", "pip", "wheel", "--no-deps", "--no-build-isolation", "-q", "-w", str(dist), str(ROOT)],
        check=True,
        capture_output=True,
    )
    (wheel,) = dist.glob("ueejam-*.whl")
    venv = tmp / "venv"
    subprocess.run([sys.executable, "-m", "venv", "--system-site-packages", str(venv)], check=True)
    python = venv / "bin" / "python"
    install = [str(python), "-m", "pip", "install", "-q", "--no-deps", str(wheel)]
    subprocess.run(install, check=True, capture_output=True)
    return wheel, python, tmp


def _env() -> dict[str, str]:
    """This environment without the repository on the path; Voila's templates from the machine's Jupyter data
    (a venv with ``--system-site-packages`` sees the machine's packages but not their share/jupyter)."""
    env = {k: v for k, v in os.environ.items() if k not in ("PYTHONPATH", "UEEJAM_CACHE_DIR")}
    env["JUPYTER_PATH"] = os.pathsep.join(
        p for p in (str(Path(sys.prefix) / "share" / "jupyter"), env.get("JUPYTER_PATH")) if p
    )
    return env


def test_the_wheel_holds_the_app_and_no_benchmarks(installed):
    wheel, _, _ = installed
    names = zipfile.ZipFile(wheel).namelist()
    assert "ueejam/classroom/explorer-app.ipynb" in names
    assert "ueejam/classroom/data/jupyter/voila/templates/ueejam/index.html.j2" in names  # no CDN on the page
    assert "ueejam/paper/table1.py" in names and "ueejam/data/table1.csv" in names
    assert not [n for n in names if n.startswith("benchmarks/")]


def test_the_installed_wheel_serves_the_classroom_app_from_any_directory(installed):
    _, python, tmp = installed
    where = subprocess.run(
        [str(python), "-c", "import ueejam.classroom.server as s; print(s.__file__); print(s.NOTEBOOK.is_file())"],
        cwd=tmp,
        env=_env(),
        capture_output=True,
        text=True,
        check=True,
    ).stdout.split()
    assert where[0].startswith(str(tmp / "venv")) and where[1] == "True"  # the wheel's copy, and its app
    port = _free_port()
    log = tmp / "server.log"
    with open(log, "w") as out:
        proc = subprocess.Popen(
            [str(tmp / "venv" / "bin" / "ueejam"), "classroom", "--port", str(port), "--kernels", "1"]
            + ["--dir", str(tmp / "class")],
            cwd=tmp,
            env=_env(),
            stdout=out,
            stderr=subprocess.STDOUT,
            start_new_session=True,
        )
    try:
        deadline, page = time.monotonic() + 240, None
        while time.monotonic() < deadline and page is None:
            assert proc.poll() is None, log.read_text()
            try:
                with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=120) as response:
                    page = (response.status, response.read().decode())
            except OSError:
                time.sleep(1.0)
        assert page is not None, log.read_text()
        status, html = page
        assert status == 200
        assert "explorer-app" in html and "jupyter-widgets" in html  # Voila's page of the app, widgets and all
        assert f"serving explorer-app.ipynb to a class at http://127.0.0.1:{port}/" in log.read_text()
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGTERM)
            try:
                proc.wait(timeout=60)
            except subprocess.TimeoutExpired:
                os.killpg(proc.pid, signal.SIGKILL)

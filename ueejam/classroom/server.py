"""Serving the explorer to a class from one machine: Voila, a pool of kernels, one shared cache.

``python -m ueejam classroom`` runs :func:`serve`: Voila on :data:`NOTEBOOK`
(``explorer-app.ipynb``, package data of ``ueejam.classroom``) with a pool of pre-started
("preheated") kernels, each of which has already run the notebook, so a student's page
shows the first figure as soon as it loads. Every kernel finds the class's directory in
:data:`ENV_DIR` and shares through it (see :class:`Classroom`):

- the results: the first student to ask for a setting solves it, everyone after them
  loads it (:class:`ClassResults`);
- the solver: at most one solve per CPU core at a time across the class, first come
  first served, a student's newer change taking the place of their older queued one
  (:class:`ueejam.classroom.solvequeue.SolveQueue`); the explorer shows "queued" meanwhile.

The directory holds pickles, so it must be writable by the server's user alone
(:func:`ueejam.cache.private_directory`: created 0700, refused otherwise). Students send
only widget values (numbers and choices, as JSON); they are validated into a
:class:`Scenario` and hashed into file names, never unpickled or evaluated, and Voila
does not let a page execute code in its kernel.
"""

from __future__ import annotations

import dataclasses
import hashlib
import json
import os
import signal
import subprocess
import sys
from collections.abc import Callable, Sequence
from importlib import metadata
from pathlib import Path
from typing import Any

import joblib

from ..cache import code_version, default_directory, private_directory
from ..scenario import Scenario
from .solvequeue import SolveQueue, Turn, default_slots

#: Environment variable naming the class's shared directory (set by :func:`serve` for every kernel).
ENV_DIR = "UEEJAM_CLASSROOM_DIR"
#: Environment variable with the number of solves allowed at a time across the class.
ENV_SLOTS = "UEEJAM_SOLVE_SLOTS"
#: The notebook a class is served: package data of ueejam.classroom, so an installed wheel serves it too.
NOTEBOOK = Path(__file__).resolve().parent / "explorer-app.ipynb"
#: Addresses that only this machine can reach.
LOOPBACK = ("127.0.0.1", "localhost", "::1")
#: A kernel whose page is gone (its websocket closed) and never connected again is shut down after
#: this many idle seconds; a connected kernel is never culled, nor one handed to a page that has
#: not connected yet (:mod:`ueejam.classroom.voila_kernels`). A page that connected and left is dealt with
#: sooner (:data:`DISCONNECT_GRACE_S`).
CULL_IDLE_S = 120
#: Seconds a kernel whose page connected and then left (a closed or reloaded tab) is kept for the
#: page to reconnect or a reload to take it back, before it is shut down; the page's own "shut
#: my kernel down" request on unload waits as long (:mod:`ueejam.classroom.voila_kernels`).
DISCONNECT_GRACE_S = 10.0
#: Seconds after a page takes a pool kernel before Voila starts its replacement.
REFILL_AFTER_S = 2.0
#: Kernels kept ready once the class has started: the pool is started for the class, then each
#: kernel a page takes is replaced while fewer than this many are ready or starting. With 0, the
#: pool is not refilled: a page that finds it empty gets a kernel started for it (on demand).
SPARES = 3
#: Resident size of one explorer kernel, MB: the largest median kernel of the recorded classroom
#: runs (``benchmarks/results/classroom-bench.json``), rounded up.
KERNEL_RSS_MB = 210.0
#: The share of this machine's memory the class's kernels may take by default (the rest: the
#: system, Voila, and any browsers on the same machine).
MEMORY_SHARE = 0.75
#: Voila's template for the class (``data/jupyter/voila/templates/ueejam``): Voila's "lab"
#: template without its stylesheets from a public CDN, so the page asks nothing of another host.
TEMPLATE = "ueejam"
#: JupyterLab extensions of requirements.txt (otter-grader's jupytext and ipylab) that need JupyterLab's own
#: shell (its document manager, its main menu): on Voila's page each failed to start, a console error on
#: every page load, so Voila does not load them.
LAB_ONLY_EXTENSIONS = ("jupyterlab-jupytext", "ipylab")
#: The Jupyter data directory that holds :data:`TEMPLATE` (added to the server's ``JUPYTER_PATH``).
JUPYTER_DATA = Path(__file__).resolve().parent / "data" / "jupyter"
#: Seconds Voila waits for a cell's last output when it runs the notebook in a pool kernel.
#: Voila's default (4 s, nbclient's) is too short while a whole pool starts at once on a
#: few cores: a cell whose output came later was rendered without it, and that kernel's
#: student got a page with no widgets and no error. Past this time the cell fails
#: (``raise_on_iopub_timeout``), so a late output is an error on the page, not a blank one.
IOPUB_TIMEOUT_S = 300
#: One thread per kernel for numpy's and the solver's libraries: the queue, not the
#: libraries, decides how many cores are busy.
_THREAD_VARS = ("OMP_NUM_THREADS", "OPENBLAS_NUM_THREADS", "MKL_NUM_THREADS", "RAYON_NUM_THREADS")


def _explorer_version() -> str:
    """A hash of the source of the explorer's state and planner: their records are what the class's results hold."""
    h = hashlib.sha256()
    for name in ("explorer.py", "planner.py"):
        h.update((Path(__file__).parent / name).read_bytes())
    return h.hexdigest()[:16]


def _drawing_version() -> str:
    """A hash of what draws the explorer's figure: its renderer, the plotting module, and matplotlib's version."""
    h = hashlib.sha256(f"matplotlib=={metadata.version('matplotlib')}".encode())
    here = Path(__file__).resolve().parent
    for path in (here / "render.py", here.parent / "plotting.py"):
        h.update(path.read_bytes())
    return h.hexdigest()[:16]


class ClassResults:
    """The class's explorer results, one file per setting, shared by every kernel.

    A key is the SHA-256 of the validated scenario (every field), the algorithms shown,
    how it was started ("cold" or "warm"), :func:`ueejam.cache.code_version` and the
    source of the explorer and its planner. The
    value is the explorer's records (one per algorithm shown), written once, atomically.
    Each request appends "hit" or "miss" to ``lookups.log`` (the class's hit rate; a
    request found after waiting for a slot is a hit, a superseded one is not counted).

    Beside them, the figures (PNG bytes, read as bytes, never unpickled): a figure is keyed
    by what it shows (the scenario and the solutions, hashed), its resolution and the code
    that draws it, so the first kernel to show a result draws it and every later one sends
    the same bytes (``figure-reused`` or ``figure-drawn`` in ``lookups.log``).

    A "cold" entry is the library's solve from scratch, the same for everyone. A "warm"
    entry is whatever the first student to reach the setting solved, warm-started from
    their previous setting, so it can differ slightly from the cold one (see
    :class:`ueejam.classroom.widgets.Explorer`); it serves later warm requests of the setting.
    """

    def __init__(self, directory: str | Path):
        self.directory = Path(directory)
        self.directory.mkdir(mode=0o700, parents=True, exist_ok=True)

    @staticmethod
    def key(scenario: Scenario, algorithms: Sequence[str], cold: bool) -> str:
        """The file name of a setting's entry."""
        text = json.dumps(
            dict(
                scenario=scenario.to_dict(),
                algorithms=list(algorithms),
                start="cold" if cold else "warm",
                code=code_version(),
                explorer=_explorer_version(),
            ),
            sort_keys=True,
        )
        return hashlib.sha256(text.encode()).hexdigest()

    def get(self, key: str) -> dict | None:
        """The entry under ``key``, or None (missing, or a damaged file: then it is solved again)."""
        path = self.directory / f"{key}.pkl"
        if not path.is_file():
            return None
        try:
            return joblib.load(path)
        except Exception:  # a damaged or truncated entry costs a solve, not a crash
            return None

    def put(self, key: str, value: dict) -> None:
        """Write the entry under ``key`` (atomically: readers see the old file or the new one)."""
        tmp = self.directory / f".{key}.{os.getpid()}.tmp"
        joblib.dump(value, tmp)
        os.replace(tmp, self.directory / f"{key}.pkl")

    @staticmethod
    def figure_key(shown: object, dpi: float | None) -> str:
        """The file name of the figure of ``shown`` (what it draws: scenario and solutions) at ``dpi``."""
        return joblib.hash((shown, dpi, _drawing_version()))

    def get_figure(self, key: str) -> bytes | None:
        """The PNG under ``key``, or None."""
        path = self.directory / f"{key}.png"
        try:
            return path.read_bytes() or None
        except FileNotFoundError:
            return None

    def put_figure(self, key: str, png: bytes) -> None:
        """Keep the PNG under ``key`` (atomically)."""
        tmp = self.directory / f".{key}.{os.getpid()}.png.tmp"
        tmp.write_bytes(png)
        os.replace(tmp, self.directory / f"{key}.png")

    def count(self, hit: bool) -> None:
        """Log one lookup of a student's request: a hit or a miss."""
        self._log("hit" if hit else "miss")

    def count_figure(self, reused: bool) -> None:
        """Log one figure shown: reused from the class, or drawn."""
        self._log("figure-reused" if reused else "figure-drawn")

    def _log(self, word: str) -> None:
        fd = os.open(self.directory / "lookups.log", os.O_WRONLY | os.O_APPEND | os.O_CREAT, 0o600)
        try:
            os.write(fd, f"{word}\n".encode())  # one short O_APPEND write: lines never interleave
        finally:
            os.close(fd)

    def lookups(self) -> dict[str, int]:
        """Hits and misses of every kernel so far, and the figures reused and drawn (from ``lookups.log``)."""
        path = self.directory / "lookups.log"
        lines = path.read_text().split() if path.is_file() else []
        return dict(
            hits=lines.count("hit"),
            misses=lines.count("miss"),
            figures_reused=lines.count("figure-reused"),
            figures_drawn=lines.count("figure-drawn"),
        )


class Classroom:
    """What the kernels of one class share: :class:`ClassResults` and a :class:`SolveQueue`.

    Parameters
    ----------
    directory : path
        The class's directory (private: see :func:`ueejam.cache.private_directory`).
    slots : int, optional
        Solves at a time across the class (default: one per CPU core).
    """

    def __init__(self, directory: str | Path, slots: int | None = None):
        self.directory = private_directory(directory)
        self.results = ClassResults(self.directory / "results")
        self.queue = SolveQueue(self.directory / "queue", slots)

    @classmethod
    def from_environment(cls) -> Classroom | None:
        """The class this kernel belongs to (:data:`ENV_DIR`, :data:`ENV_SLOTS`), or None outside a class."""
        directory = os.environ.get(ENV_DIR)
        if not directory:
            return None
        slots = os.environ.get(ENV_SLOTS)
        return cls(directory, int(slots) if slots else None)

    def student(self) -> SharedSolves:
        """One student's access to the class (one per explorer)."""
        return SharedSolves(self)


class SharedSolves:
    """One explorer's solves through its class: look up, else wait in turn, look again, solve, share.

    :meth:`solve` is what :meth:`ueejam.classroom.widgets.Explorer.update` calls instead of solving
    directly when the explorer belongs to a class.
    """

    def __init__(self, classroom: Classroom):
        self.classroom = classroom
        self.turn: Turn = classroom.queue.turn()
        #: ``on_wait(ahead)`` while queued (see :meth:`Turn.hold`); set by the front end.
        self.on_wait: Callable[[int | None], None] | None = None
        #: "cache" or "solved": how the last :meth:`solve` got its records.
        self.last = ""

    def solve(
        self,
        scenario: Scenario,
        algorithms: Sequence[str],
        cold: bool,
        solve_all: Callable[[], dict[str, Any]],
        stop: Callable[[], bool],
    ) -> dict[str, Any] | None:
        """The records of ``scenario``: from the class's results, or ``solve_all()`` in a free slot.

        Parameters
        ----------
        scenario : Scenario
            Validated already (a refused setting never reaches the class).
        algorithms : sequence of str
            The algorithms shown (part of the key).
        cold : bool
            Whether the explorer solves from scratch (its first solve, or on request);
            a warm request also accepts the setting's cold entry.
        solve_all : callable
            Solves in this kernel and returns the records; its exceptions (refusal,
            solver failure, superseded) propagate and nothing is shared.
        stop : callable
            True once a newer request of this student exists.

        Returns
        -------
        dict or None
            The records; None if ``stop`` ended the wait for a slot (superseded).
        """
        results = self.classroom.results
        keys = [results.key(scenario, algorithms, True)]
        if not cold:
            keys.insert(0, results.key(scenario, algorithms, False))
        found = self._lookup(keys)
        if found is not None:
            self.turn.leave()  # a superseded request's place in the queue is not needed any more
            return found
        with self.turn.hold(stop, self.on_wait) as granted:
            if not granted:
                return None
            found = self._lookup(keys)  # someone solved it while we waited
            if found is not None:
                return found
            results.count(hit=False)
            records = solve_all()
        results.put(keys[0], records)
        self.last = "solved"
        return records

    def figure(self, shown: object, dpi: float | None, draw: Callable[[], bytes]) -> bytes:
        """The PNG of ``shown`` (what the figure draws) at ``dpi``: the class's, else ``draw()``, kept for the class."""
        results = self.classroom.results
        key = results.figure_key(shown, dpi)
        png = results.get_figure(key)
        results.count_figure(reused=png is not None)
        if png is None:
            png = draw()
            results.put_figure(key, png)
        return png

    def _lookup(self, keys: list[str]) -> dict[str, Any] | None:
        for key in keys:
            found = self.classroom.results.get(key)
            if found is not None:
                self.classroom.results.count(hit=True)
                self.last = "cache"
                return {alg: dataclasses.replace(rec, shared=True) for alg, rec in found.items()}
        return None


# --------------------------------------------------------------------------- the server
@dataclasses.dataclass(frozen=True)
class ServerSettings:
    """How :func:`serve` runs Voila for a class (validated on construction).

    Attributes
    ----------
    port : int
        TCP port (1-65535).
    host : str
        Address to listen on; loopback unless ``room_network``.
    room_network : bool
        Listen on every address of this machine (``0.0.0.0``), so that the room's
        network reaches the server; required for any address other than loopback.
    kernels : int
        Pre-started kernels (the class size and a few spares; >= 1).
    slots : int
        Solves at a time across the class (default: one per CPU core).
    directory : Path
        The class's shared directory (default: ``classroom`` in the result cache).
    notebook : Path
        The notebook served (default :data:`NOTEBOOK`).
    spares : int
        Kernels kept ready during the class (:data:`SPARES`; >= 0, 0: none, a kernel is started on demand).
    memory_limit_gb : float
        Memory the kernels may take, GB (default :data:`MEMORY_SHARE` of this machine's);
        with :data:`KERNEL_RSS_MB` it sets :attr:`max_kernels`.
    cull_idle_s, refill_after_s, disconnect_grace_s : float
        See :data:`CULL_IDLE_S`, :data:`REFILL_AFTER_S` and :data:`DISCONNECT_GRACE_S`.
    """

    port: int = 8866
    host: str = "127.0.0.1"
    room_network: bool = False
    kernels: int = 32
    slots: int = dataclasses.field(default_factory=default_slots)
    directory: Path = dataclasses.field(default_factory=lambda: default_directory() / "classroom")
    notebook: Path = NOTEBOOK
    spares: int = SPARES
    memory_limit_gb: float = dataclasses.field(default_factory=lambda: MEMORY_SHARE * machine_memory_gb())
    cull_idle_s: float = CULL_IDLE_S
    refill_after_s: float = REFILL_AFTER_S
    disconnect_grace_s: float = DISCONNECT_GRACE_S

    def __post_init__(self):
        for name, low in (("port", 1), ("kernels", 1), ("slots", 1), ("spares", 0)):
            value = getattr(self, name)
            if isinstance(value, bool) or not isinstance(value, int) or value < low:
                raise ValueError(f"{name} must be an integer >= {low}, got {value!r}")
        if self.port > 65535:
            raise ValueError(f"port must be at most 65535, got {self.port}")
        if self.room_network and self.host in LOOPBACK:
            object.__setattr__(self, "host", "0.0.0.0")
        if self.host not in LOOPBACK and not self.room_network:
            raise ValueError(
                f"host {self.host!r} is not loopback: pass room_network=True (--room-network) to let "
                "other machines reach the server"
            )
        for name in ("cull_idle_s", "refill_after_s", "disconnect_grace_s", "memory_limit_gb"):
            if not getattr(self, name) > 0:
                unit = "GB" if name == "memory_limit_gb" else "s"
                raise ValueError(f"{name} must be > 0 {unit}, got {getattr(self, name)!r}")
        if self.kernels > self.max_kernels:
            raise ValueError(
                f"kernels must be at most {self.max_kernels} (memory_limit_gb {self.memory_limit_gb:.2f} GB at "
                f"{KERNEL_RSS_MB:g} MB a kernel), got {self.kernels}"
            )
        object.__setattr__(self, "directory", Path(self.directory))
        object.__setattr__(self, "notebook", Path(self.notebook))
        if not self.notebook.is_file():
            raise ValueError(f"notebook {self.notebook} does not exist")

    @property
    def max_kernels(self) -> int:
        """Kernels at most: as many of :data:`KERNEL_RSS_MB` as :attr:`memory_limit_gb` holds (>= 1)."""
        return max(1, int(self.memory_limit_gb * 1e3 // KERNEL_RSS_MB))

    @property
    def cull_interval_s(self) -> int:
        """Seconds between two looks for kernels to cull: half the disconnect grace, 1 to 60 s."""
        return int(max(1, min(60, self.cull_idle_s // 4, self.disconnect_grace_s // 2)))

    def argv(self) -> list[str]:
        """The Voila command line (``python -m voila ...``)."""
        return [
            sys.executable,
            "-m",
            "voila",
            str(self.notebook),
            "--no-browser",
            f"--port={self.port}",
            f"--Voila.ip={self.host}",
            "--VoilaConfiguration.preheat_kernel=True",
            f"--VoilaConfiguration.default_pool_size={self.kernels}",
            f"--VoilaKernelManager.fill_delay={self.refill_after_s:g}",
            f"--MappingKernelManager.cull_idle_timeout={self.cull_idle_s:g}",
            f"--MappingKernelManager.cull_interval={self.cull_interval_s:g}",
            "--MappingKernelManager.cull_connected=False",
            # a kernel handed to a page is not culled before the page connects (see ueejam.classroom.voila_kernels)
            "--VoilaConfiguration.multi_kernel_manager_class=ueejam.classroom.voila_kernels.ClassKernelManager",
            f"--ClassKernelManager.max_kernels={self.max_kernels}",
            f"--ClassKernelManager.memory_limit_gb={self.memory_limit_gb:g}",
            f"--ClassKernelManager.spare_kernels={self.spares}",
            f"--ClassKernelManager.disconnect_grace={self.disconnect_grace_s:g}",
            f"--VoilaConfiguration.template={TEMPLATE}",
            f"--VoilaConfiguration.extension_denylist={json.dumps(list(LAB_ONLY_EXTENSIONS))}",
            # the page's "shut my kernel down" beacon on unload (a closed or reloaded tab) carries no XSRF
            # token, since Voila's page sets no XSRF cookie: jupyter_server refused it (403, and a console
            # error on every reload). Without a login there is no session for a forged request to ride on,
            # and the beacon needs the kernel's random id; the value is read as a string, which is true.
            "--Voila.tornado_settings=disable_check_xsrf=True",
            "--VoilaConfiguration.show_tracebacks=False",
            # kernels talk over Unix sockets in Voila's private runtime directory: no TCP ports, which
            # a pool starting at once raced for ("Address already in use"), and none other users can reach
            "--KernelManager.transport=ipc",
            f"--VoilaExecutor.iopub_timeout={IOPUB_TIMEOUT_S:g}",
            "--VoilaExecutor.raise_on_iopub_timeout=True",
        ]

    def environment(self, base: dict | None = None) -> dict[str, str]:
        """The server's (and so every kernel's) environment: the class's directory, slots, one thread each."""
        env = dict(os.environ if base is None else base)
        env.update({ENV_DIR: str(self.directory), ENV_SLOTS: str(self.slots), "UEEJAM_CACHE_DIR": str(self.directory)})
        env.update({name: "1" for name in _THREAD_VARS})
        env["JUPYTER_PATH"] = os.pathsep.join(p for p in (str(JUPYTER_DATA), env.get("JUPYTER_PATH")) if p)
        package_root = str(Path(__file__).resolve().parents[2])  # the kernels import this ueejam, as the server does
        env["PYTHONPATH"] = os.pathsep.join(p for p in (package_root, env.get("PYTHONPATH")) if p)
        return env


def machine_memory_gb() -> float:
    """This machine's memory, GB."""
    import psutil

    return psutil.virtual_memory().total / 1e9


def start_server(settings: ServerSettings, log=None) -> subprocess.Popen:
    """Check the class's directory and start Voila (returns the process; stop it with SIGTERM)."""
    Classroom(settings.directory, settings.slots)  # refuses a directory others can write, before any kernel
    return subprocess.Popen(
        settings.argv(),
        env=settings.environment(),
        cwd=settings.notebook.parent,
        stdout=log,
        stderr=subprocess.STDOUT if log is not None else None,
        start_new_session=True,
    )


def stop_server(proc: subprocess.Popen, timeout: float = 60) -> None:
    """SIGTERM (Voila shuts its kernels down), then SIGKILL of the whole group if it hangs."""
    if proc.poll() is None:
        proc.terminate()
        try:
            proc.wait(timeout=timeout)
        except subprocess.TimeoutExpired:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait(timeout=timeout)


def serve(settings: ServerSettings) -> int:
    """Run the class's server until Ctrl-C; returns Voila's exit status."""
    url_host = "<this machine's address>" if settings.room_network else settings.host
    print(
        f"serving {settings.notebook.name} to a class at http://{url_host}:{settings.port}/\n"
        f"  {settings.kernels} pre-started kernels (each runs the notebook first: allow a few seconds each), "
        f"then {settings.spares} kept ready; at most {settings.max_kernels} kernels "
        f"({settings.memory_limit_gb:.1f} GB at {KERNEL_RSS_MB:g} MB each); "
        f"{settings.slots} solve(s) at a time, shared directory {settings.directory}\n"
        f"  Voila: {' '.join(settings.argv()[1:])}\n  Ctrl-C stops the server and its kernels.",
        flush=True,
    )
    proc = start_server(settings)

    def stop(signum, frame):
        raise KeyboardInterrupt

    signal.signal(signal.SIGTERM, stop)  # a terminated server takes its kernels with it
    try:
        return proc.wait()
    except KeyboardInterrupt:
        stop_server(proc)
        return 0


# --------------------------------------------------------------------------- command line
def add_commands(sub, int_at_least: Callable[[int], Callable[[str], int]]) -> None:
    """Add ``classroom`` to the CLI's subparsers; ``int_at_least(low)`` is the CLI's argparse integer type."""
    positive_int, non_negative_int = int_at_least(1), int_at_least(0)
    p = sub.add_parser("classroom", help="serve the explorer to a class (Voila, pre-started kernels, one shared cache)")
    p.add_argument("--port", type=positive_int, default=8866, help="TCP port (default 8866)")
    p.add_argument("--host", default="127.0.0.1", help="address to listen on (default 127.0.0.1: this machine only)")
    p.add_argument(
        "--room-network",
        action="store_true",
        help="listen on every address of this machine, so the room's network reaches the server",
    )
    p.add_argument(
        "--kernels",
        type=positive_int,
        default=32,
        help="pre-started kernels: the class size and a few spares (default 32)",
    )
    p.add_argument(
        "--spares",
        type=non_negative_int,
        default=SPARES,
        help=f"kernels kept ready once the class has started, for reloads, second tabs and late arrivals "
        f"(default {SPARES}; 0: none, each page past the pool starts a kernel of its own)",
    )
    p.add_argument(
        "--memory-limit-gb",
        type=float,
        default=None,
        help=f"memory the kernels may take (default {MEMORY_SHARE:.0%} of this machine's); past it, "
        f"a page says 'the class is full'",
    )
    p.add_argument("--slots", type=positive_int, default=None, help="solves at a time (default: one per CPU core)")
    p.add_argument(
        "--dir",
        metavar="DIR",
        default=None,
        help=f"the class's shared directory (default {default_directory() / 'classroom'})",
    )
    p.set_defaults(func=_cmd_classroom)


def _cmd_classroom(args) -> int:
    settings = ServerSettings(
        port=args.port,
        host=args.host,
        room_network=args.room_network,
        kernels=args.kernels,
        spares=args.spares,
        **({} if args.memory_limit_gb is None else {"memory_limit_gb": args.memory_limit_gb}),
        slots=args.slots or default_slots(),
        directory=Path(args.dir) if args.dir else default_directory() / "classroom",
    )
    return serve(settings)

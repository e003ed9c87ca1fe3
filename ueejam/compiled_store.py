"""Compiled problems kept on disk, so that every process of a machine compiles a shape once.

cvxpy compiles a parameterised problem once per process (:class:`ueejam.dpp.CompiledCache`),
but each process starts empty: the 20 notebooks of the book, the tests' workers, a sweep's
workers, each student's kernel in the classroom and every command-line run compile the
same few shapes again. Loading a problem back from here is much cheaper than compiling it
(``python -m benchmarks compile`` measures both), and the loaded problem solves to the same
last digit (``tests/test_compiled_store.py``).

Each entry is one compiled object (a :class:`ueejam.subproblem.Subproblem`, a tracking QP of
:mod:`ueejam.initial`) pickled with cloudpickle and compressed, in a file named by the
hash of its key and of :func:`fingerprint`: the versions of Python and of the libraries
that make the problem, and the source of ueejam's core modules, so that a change of either
never reads an old entry. Files are written whole (a temporary file, then a rename), so
processes may share the directory; a file that does not load is removed and compiled
again. The directory holds at most :data:`STORE_MB` megabytes: the least recently used
files go first.

The directory is ``$UEEJAM_COMPILED_DIR``, by default ``ueejam/compiled`` under the user's
cache directory (``$XDG_CACHE_HOME``, else ``~/.cache``); ``UEEJAM_COMPILED_DIR=off`` keeps
nothing on disk. Like any pickle, an entry runs code when loaded: keep the directory the
user's own (the default is).
"""

from __future__ import annotations

import functools
import hashlib
import os
import pickle
import platform
import tempfile
import warnings
import zlib
from importlib import metadata
from pathlib import Path
from typing import Any

import cloudpickle
from cvxpy.lin_ops import lin_utils

#: The environment variable naming the directory ("off": none).
STORE_ENV = "UEEJAM_COMPILED_DIR"
#: The most the directory holds, in megabytes (an entry of Table I's case 4 takes about 0.6 MB).
STORE_MB = 256
#: The libraries whose versions are part of every entry's name.
LIBRARIES = ("cvxpy", "clarabel", "numpy", "scipy", "cloudpickle")
_SUFFIX = ".pkl.z"


def directory() -> Path | None:
    """The store's directory under :data:`STORE_ENV` (created when first written), or None when it is "off"."""
    chosen = os.environ.get(STORE_ENV, "")
    if chosen.lower() == "off":
        return None
    if chosen:
        return Path(chosen)
    base = os.environ.get("XDG_CACHE_HOME") or Path.home() / ".cache"
    return Path(base) / "ueejam" / "compiled"


@functools.cache
def fingerprint() -> str:
    """The hash of what makes a compiled problem: Python's and :data:`LIBRARIES`' versions, and the source of
    ueejam's core (the modules of ``ueejam/`` itself: the layers above, ``classroom`` and ``paper``, build no
    problem and the core imports none of them, ``tests/test_layers.py``)."""
    h = hashlib.sha256(platform.python_version().encode())
    for name in LIBRARIES:
        h.update(f"{name}={metadata.version(name)}".encode())
    package = Path(__file__).resolve().parent
    for path in sorted(package.glob("*.py")):
        h.update(path.relative_to(package).as_posix().encode())
        h.update(path.read_bytes())
    return h.hexdigest()


def _path(folder: Path, namespace: str, key: Any) -> Path:
    name = hashlib.sha256(f"{fingerprint()}|{namespace}|{key!r}".encode()).hexdigest()
    return folder / f"{namespace}-{name[:40]}{_SUFFIX}"


def load(namespace: str, key: Any) -> Any | None:
    """The entry of ``key`` (a tuple with a faithful repr) in ``namespace``, or None when there is none.

    cvxpy numbers its variables from a per-process counter; it moves past the numbers the
    entry's objects carry, so that objects made later never share one with them.
    """
    folder = directory()
    if folder is None:
        return None
    path = _path(folder, namespace, key)
    try:
        blob = path.read_bytes()
    except OSError:
        return None
    try:
        count, entry = pickle.loads(zlib.decompress(blob))
    except Exception:  # written by an interrupted or incompatible process: compile it again
        path.unlink(missing_ok=True)
        return None
    lin_utils.ID_COUNTER.count = max(lin_utils.ID_COUNTER.count, count)
    try:
        os.utime(path)  # recently used: the last to go (prune)
    except OSError:
        pass
    return entry


def save(namespace: str, key: Any, entry: Any) -> None:
    """Keep ``entry`` under ``key``; warns once and keeps nothing when the directory cannot be written."""
    folder = directory()
    if folder is None:
        return
    blob = zlib.compress(cloudpickle.dumps((lin_utils.ID_COUNTER.count, entry)), 1)
    temporary = None
    try:
        folder.mkdir(parents=True, exist_ok=True)
        with tempfile.NamedTemporaryFile(dir=folder, suffix=".tmp", delete=False) as f:
            temporary = Path(f.name)
            f.write(blob)
        os.replace(temporary, _path(folder, namespace, key))
    except OSError as exc:
        if temporary is not None:
            temporary.unlink(missing_ok=True)  # a partly written file (a full disk) is not left behind
        _warn_unwritable(str(folder), str(exc))
        return
    prune(folder)


@functools.cache
def _warn_unwritable(folder: str, reason: str) -> None:
    warnings.warn(
        f"compiled problems are not kept in {folder} ({reason}): each process compiles its own; "
        f"set ${STORE_ENV} to a writable directory, or to off",
        RuntimeWarning,
        stacklevel=4,
    )


def prune(folder: Path, limit_mb: float = STORE_MB) -> None:
    """Remove the least recently used files of ``folder`` until it holds at most ``limit_mb`` megabytes."""
    files = []
    for path in folder.glob(f"*{_SUFFIX}"):
        try:
            st = path.stat()
        except OSError:  # removed by another process meanwhile
            continue
        files.append((st.st_mtime, st.st_size, path))
    total = sum(size for _, size, _ in files)
    for _, size, path in sorted(files):
        if total <= limit_mb * 1e6:
            break
        path.unlink(missing_ok=True)
        total -= size


def clear() -> None:
    """Remove every entry of the store's directory."""
    folder = directory()
    if folder is not None and folder.is_dir():
        for path in folder.glob(f"*{_SUFFIX}"):
            path.unlink(missing_ok=True)

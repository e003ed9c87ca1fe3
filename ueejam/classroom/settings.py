"""A student's last solved explorer settings, kept in a file of their own, so a reload starts from them.

On a JupyterHub every student has a server of their own, and a reload runs the app in a new kernel
(:mod:`ueejam.classroom.hub`). :data:`ENV_SETTINGS` names the student's file; the explorer then writes
the parameters of each setting it solved there (:func:`save_settings`, atomically) and starts from
them (:func:`load_settings`). Only solved settings are written: a refused one never is, so it stays
on the page where it was typed, and a reload shows the student's last good result. The file holds
JSON numbers and names, read back into the explorer's parameters and validated as any change is;
a damaged or foreign file is ignored (the explorer starts from the notebook's values).
"""

from __future__ import annotations

import json
import math
import os
from pathlib import Path
from typing import Any

#: Environment variable with the path of the student's settings file (unset: none is kept).
ENV_SETTINGS = "UEEJAM_EXPLORER_SETTINGS"
#: The file's name (in ``.ueejam/`` of the student's home on a hub).
SETTINGS_NAME = "explorer-settings.json"
#: The explorer parameters kept (:meth:`ueejam.classroom.explorer.Explorer.set`'s names).
KEPT = ("T", "dt", "P_m", "jammer_radius", "aircraft", "jammers", "algorithms")


def settings_file() -> Path | None:
    """This kernel's settings file (:data:`ENV_SETTINGS`), or None."""
    value = os.environ.get(ENV_SETTINGS)
    return Path(value) if value else None


def explorer_settings(explorer) -> dict[str, Any]:
    """The parameters of ``explorer`` (an :class:`~ueejam.classroom.explorer.Explorer`) that a reload restores."""
    with explorer._lock:
        return dict(
            T=float(explorer.T),
            dt=float(explorer.dt),
            P_m=float(explorer.P_m),
            jammer_radius=float(explorer.jammer_radius),
            aircraft=str(explorer.aircraft),
            jammers=[[float(x), float(y)] for x, y in explorer.jammers],
            algorithms=list(explorer.algorithms),
        )


def save_settings(settings: dict[str, Any], path: str | Path) -> None:
    """Write ``settings`` to ``path`` (JSON, atomically; the directory is created, private to this user)."""
    path = Path(path)
    path.parent.mkdir(mode=0o700, parents=True, exist_ok=True)
    tmp = path.with_name(f".{path.name}.{os.getpid()}.tmp")
    tmp.write_text(json.dumps({k: settings[k] for k in KEPT}, sort_keys=True))
    os.replace(tmp, path)


def load_settings(path: str | Path) -> dict[str, Any]:
    """The settings kept at ``path`` as explorer parameters; {} if there are none or they are not the explorer's."""
    try:
        data = json.loads(Path(path).read_text())
    except (OSError, ValueError):
        return {}
    if not isinstance(data, dict) or set(data) != set(KEPT):
        return {}
    numbers = [data[k] for k in ("T", "dt", "P_m", "jammer_radius")]
    numbers += [v for j in data["jammers"] if isinstance(j, list) for v in j]
    if not all(isinstance(v, int | float) and not isinstance(v, bool) and math.isfinite(v) for v in numbers):
        return {}
    if not isinstance(data["aircraft"], str) or not all(isinstance(a, str) for a in data["algorithms"]):
        return {}
    if not all(isinstance(j, list) and len(j) == 2 for j in data["jammers"]):
        return {}
    return {**data, "jammers": [tuple(j) for j in data["jammers"]]}

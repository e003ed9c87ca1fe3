"""Descriptions of a trajectory's shape, for checking the qualitative claims of Section IV."""

from __future__ import annotations

import numpy as np

from .scenario import Scenario


def describe(scenario: Scenario, q: np.ndarray, v: np.ndarray, near: float = 100.0) -> dict[str, float]:
    """Shape of a trajectory relative to the source.

    Parameters
    ----------
    scenario : Scenario
    q, v : ndarray, shape (N, 2)
    near : float
        Radius (m) around the source that counts as "at the source".

    Returns
    -------
    dict
        ``mean_distance_to_source`` (m, horizontal), ``mean_x`` (m), ``arrive_s`` and
        ``leave_s`` (the first and last time within ``near`` of the source, NaN if never),
        ``time_near_s`` (s), ``median_speed_near`` (m/s, NaN if never near),
        ``share_20_40`` (fraction of slots flown at 20-40 m/s), ``median_speed`` (m/s) and
        ``total_turns`` (the heading change summed without sign, in whole turns: a
        circle adds one, an "S" about one half per bend).
    """
    q, v = np.asarray(q, dtype=float), np.asarray(v, dtype=float)
    t = scenario.dt * np.arange(1, scenario.N + 1)
    dist = np.linalg.norm(q - np.array(scenario.source), axis=1)
    speed = np.linalg.norm(v, axis=1)
    inside = dist <= near
    heading = np.unwrap(np.arctan2(v[:, 1], v[:, 0]))
    return {
        "mean_distance_to_source": float(dist.mean()),
        "mean_x": float(q[:, 0].mean()),
        "arrive_s": float(t[inside][0]) if inside.any() else float("nan"),
        "leave_s": float(t[inside][-1]) if inside.any() else float("nan"),
        "time_near_s": float(scenario.dt * inside.sum()),
        "median_speed_near": float(np.median(speed[inside])) if inside.any() else float("nan"),
        "share_20_40": float(np.mean((speed >= 20) & (speed <= 40))),
        "median_speed": float(np.median(speed)),
        "total_turns": float(np.sum(np.abs(np.diff(heading))) / (2 * np.pi)),
    }


def hover_time(scenario: Scenario, q: np.ndarray, v: np.ndarray, near: float = 100.0, slow: float = 1.0) -> float:
    """Seconds spent within ``near`` m (horizontally) of the source at a speed of at most ``slow`` m/s.

    For a UAV that hovers (rotary-wing): how long a design stops near the source.
    """
    dist = np.linalg.norm(np.asarray(q, dtype=float) - np.array(scenario.source), axis=1)
    speed = np.linalg.norm(np.asarray(v, dtype=float), axis=1)
    return float(scenario.dt * np.sum((dist <= near) & (speed <= slow)))

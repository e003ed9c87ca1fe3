"""A solution as files: the arrays in ``.npz``, the rest in ``.json`` beside it (a complete record).

:func:`write_solution` writes ``NAME.npz`` (the time vector ``t``, ``q`` with the start
point as its first row, ``v``, ``a``, and the per-slot ``rate_bps`` and ``power_w``) and
``NAME.json`` (the scenario and options that produced it, the metrics, how it was
solved, the name of the ``.npz``, and :func:`ueejam.provenance.provenance`: the versions of
ueejam and the solver libraries, and the units of the scenario, the options, the metrics and
the arrays). :func:`read_solution` reads the pair back; its
:meth:`SolutionFile.evaluate` recomputes the metrics from the arrays and the scenario,
which reproduces the stored ones.
"""

from __future__ import annotations

import dataclasses
import json
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from .algorithms import Solution
from .model import Metrics, evaluate, evaluate_worst_case
from .options import SolveOptions
from .provenance import ARRAY_UNITS, OPTION_UNITS, SCENARIO_UNITS, SUMMARY_UNITS, provenance
from .scenario import Scenario

#: The ``format`` entry of the JSON, and its version.
FORMAT = ("ueejam-solution", 1)


def _plain_start(start: Any) -> Any:
    """A start as JSON: a name, a list of names, or a given trajectory's label."""
    if isinstance(start, tuple):
        return [_plain_start(s) for s in start]
    return start if isinstance(start, str) else f"<trajectory: {getattr(start, 'label', '') or 'given'}>"


def options_dict(options: SolveOptions) -> dict[str, Any]:
    """The options as plain data (``solver_options`` as a dict, a given start by its label)."""
    out = {f.name: getattr(options, f.name) for f in dataclasses.fields(options)}
    out["start"] = _plain_start(options.start)
    out["solver_options"] = dict(options.solver_options)
    return out


def write_solution(sol: Solution, path: str | Path) -> tuple[Path, Path]:
    """Write ``sol`` as ``path`` with the suffixes ``.npz`` and ``.json``; returns the two paths.

    Parameters
    ----------
    sol : Solution
    path : path
        The file name, with or without ``.npz`` / ``.json``.
    """
    path = Path(path)
    stem = path.with_suffix("") if path.suffix in (".npz", ".json") else path
    npz, meta = stem.with_name(stem.name + ".npz"), stem.with_name(stem.name + ".json")
    stem.parent.mkdir(parents=True, exist_ok=True)
    s = sol.scenario
    np.savez(
        npz,
        t=np.arange(s.N + 1) * s.dt,  # slot ends n dt, n = 0..N (q[0] is the start point at t = 0)
        q=np.vstack([np.array(s.start), sol.q]),
        v=sol.v,
        a=sol.a,
        rate_bps=sol.metrics.rate_bps,
        power_w=sol.metrics.power_w,
    )
    record = {
        "format": FORMAT[0],
        "version": FORMAT[1],
        "arrays": npz.name,
        "algorithm": sol.algorithm,
        "scenario": s.to_dict(),
        "options": options_dict(sol.options),
        "metrics": sol.metrics.summary(),
        "worst_case_metrics": sol.worst_case_metrics.summary() if np.any(s.jammer_radii > 0) else None,
        "start": sol.start,
        "converged": sol.converged,
        "solves": sol.solves,
        "wall_time_s": sol.wall_time,
        "from_cache": sol.from_cache,
        **provenance(
            {"scenario": SCENARIO_UNITS, "options": OPTION_UNITS, "metrics": SUMMARY_UNITS, "arrays": ARRAY_UNITS}
        ),
    }
    meta.write_text(json.dumps(record, indent=1) + "\n")
    return npz, meta


@dataclass(frozen=True, eq=False)
class SolutionFile:
    """A solution read back by :func:`read_solution`.

    Attributes
    ----------
    scenario : Scenario
    algorithm : str
    t : ndarray, shape (N + 1,)
        Times of the slot ends (s), 0 first.
    q : ndarray, shape (N + 1, 2)
        Positions, the start point first (m).
    v, a : ndarray, shape (N, 2)
        Velocities (m/s) and accelerations (m/s^2) of the slots.
    record : dict
        The JSON as written: ``metrics``, ``options``, ``start``, ``converged``, ``versions``,
        ``units`` (records written before these two lack them), ...
    """

    scenario: Scenario
    algorithm: str
    t: np.ndarray
    q: np.ndarray
    v: np.ndarray
    a: np.ndarray
    record: dict

    @property
    def metrics(self) -> dict[str, float]:
        """The metrics as written (the keys of :meth:`ueejam.Metrics.summary`)."""
        return self.record["metrics"]

    def evaluate(self, worst_case: bool = False) -> Metrics:
        """The metrics recomputed from the arrays under the scenario (with ``worst_case``, the jammers' worst)."""
        return (evaluate_worst_case if worst_case else evaluate)(self.scenario, self.q[1:], self.v, self.a)


def read_solution(path: str | Path) -> SolutionFile:
    """Read a solution written by :func:`write_solution` (give the ``.json``, the ``.npz`` or the stem).

    Raises
    ------
    ValueError
        If the JSON is not a solution record of this format.
    """
    path = Path(path)
    stem = path.with_suffix("") if path.suffix in (".npz", ".json") else path
    meta = stem.with_name(stem.name + ".json")
    record = json.loads(meta.read_text())
    if not isinstance(record, dict) or (record.get("format"), record.get("version")) != FORMAT:
        raise ValueError(f"{meta} is not a {FORMAT[0]} record of version {FORMAT[1]}")
    with np.load(meta.with_name(record["arrays"])) as arrays:
        t, q, v, a = (np.array(arrays[k]) for k in ("t", "q", "v", "a"))
    return SolutionFile(Scenario.from_dict(record["scenario"]), record["algorithm"], t, q, v, a, record)

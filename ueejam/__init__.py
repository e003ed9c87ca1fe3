"""ueejam: energy-efficient UAV trajectory design under malicious jamming.

A reproduction of Wu, Yang, Guan and Wu, "Energy-Efficient Trajectory Design for
UAV-Enabled Communication Under Malicious Jamming", IEEE Wireless Communications
Letters 10(2), 2021.
"""

from . import fields as fields  # plumbing: the typical ranges
from .aircraft import FixedWing, RotaryWing
from .algorithms import ALGORITHMS, BENCHMARKS, LABELS, Iteration, Solution, resample
from .cache import ResultCache, solve
from .channel import AlHourani, FreeSpace
from .constraints import NoFlyZone
from .initial import (
    Trajectory,
    default_start,
    hover,
    hover_best,
    hover_source,
    loiter,
    over_source,
    straight_line,
    track,
)
from .jammers import Jammers
from .model import Metrics, evaluate, evaluate_worst_case
from .objectives import LeastEnergy, MaxEE, MaxThroughput
from .options import NAMED_STARTS, STRATEGIES, SolveOptions
from .provenance import package_version
from .scenario import PAPER_CASES, Scenario, paper_case
from .solution_file import SolutionFile, read_solution, write_solution
from .subproblem import SolverError
from .sweeps import SweepResult, random_jammers, sweep, write_sweep

#: The installed distribution's version (pyproject.toml is its one home).
__version__ = package_version()

#: The public API, listed once (the book's API reference documents these names): the scenario and its
#: parts, the objectives, the solver and its options, the results, sweeps, every named start
#: (:data:`NAMED_STARTS`), and the two tools the book and the explorer use on trajectories, ``track``
#: (a feasible trajectory near a reference) and ``resample`` (a trajectory on other slots).
__all__ = [
    "ALGORITHMS",
    "BENCHMARKS",
    "LABELS",
    "NAMED_STARTS",
    "PAPER_CASES",
    "STRATEGIES",
    "AlHourani",
    "FixedWing",
    "FreeSpace",
    "Iteration",
    "Jammers",
    "LeastEnergy",
    "MaxEE",
    "MaxThroughput",
    "Metrics",
    "NoFlyZone",
    "ResultCache",
    "RotaryWing",
    "Scenario",
    "Solution",
    "SolutionFile",
    "SolveOptions",
    "SolverError",
    "SweepResult",
    "Trajectory",
    "default_start",
    "evaluate",
    "evaluate_worst_case",
    "hover",
    "hover_best",
    "hover_source",
    "loiter",
    "over_source",
    "paper_case",
    "random_jammers",
    "read_solution",
    "resample",
    "solve",
    "straight_line",
    "sweep",
    "track",
    "write_solution",
    "write_sweep",
]

"""ueejam: energy-efficient UAV trajectory design under malicious jamming.

A reproduction of Wu, Yang, Guan and Wu, "Energy-Efficient Trajectory Design for
UAV-Enabled Communication Under Malicious Jamming", IEEE Wireless Communications
Letters 10(2), 2021.
"""

from . import fields as fields  # plumbing: the typical ranges
from .aircraft import FixedWing, RotaryWing
from .algorithms import ALGORITHMS, BENCHMARKS, LABELS, Iteration, Solution
from .algorithms import resample as resample  # plumbing: importable, not in __all__
from .cache import ResultCache, solve
from .channel import AlHourani, FreeSpace
from .constraints import NoFlyZone
from .initial import Trajectory, default_start, hover, loiter, over_source, straight_line
from .initial import track as track  # plumbing
from .jammers import Jammers
from .model import Metrics, evaluate, evaluate_worst_case
from .objectives import LeastEnergy, MaxEE, MaxThroughput
from .options import NAMED_STARTS as NAMED_STARTS  # plumbing
from .options import STRATEGIES, SolveOptions
from .scenario import PAPER_CASES, Scenario, paper_case
from .solution_file import SolutionFile, read_solution, write_solution
from .subproblem import SolverError
from .sweeps import random_jammers, sweep

__version__ = "0.1.0"

#: The public API, listed once (the book's API reference documents these names): the scenario and its
#: parts, the objectives, the solver and its options, the results, and every named start. Plumbing
#: that notebooks and the explorer also reach for (``track``, ``resample``, ``NAMED_STARTS``) is
#: importable but not listed.
__all__ = [
    "ALGORITHMS",
    "AlHourani",
    "BENCHMARKS",
    "FixedWing",
    "FreeSpace",
    "LABELS",
    "PAPER_CASES",
    "STRATEGIES",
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
    "SolveOptions",
    "Solution",
    "SolverError",
    "SolutionFile",
    "Trajectory",
    "default_start",
    "evaluate",
    "evaluate_worst_case",
    "hover",
    "loiter",
    "over_source",
    "paper_case",
    "random_jammers",
    "read_solution",
    "solve",
    "straight_line",
    "sweep",
    "write_solution",
]

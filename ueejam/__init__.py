"""ueejam: energy-efficient UAV trajectory design under malicious jamming.

A reproduction of Wu, Yang, Guan and Wu, "Energy-Efficient Trajectory Design for
UAV-Enabled Communication Under Malicious Jamming", IEEE Wireless Communications
Letters 10(2), 2021.
"""

from .algorithms import ALGORITHMS, BENCHMARKS, LABELS, Iteration, Solution, resample
from .cache import ResultCache, solve
from .initial import Trajectory, default_start, over_source, straight_line, track
from .model import Metrics, evaluate, evaluate_worst_case
from .options import NAMED_STARTS, STRATEGIES, SolveOptions
from .scenario import PAPER_CASES, Scenario, paper_case
from .solution_file import SolutionFile, read_solution, write_solution
from .subproblem import SolverError
from .sweeps import random_jammers, sweep

__version__ = "0.1.0"

#: The public API, listed once (the book's API reference documents these names).
__all__ = [
    "ALGORITHMS",
    "BENCHMARKS",
    "LABELS",
    "NAMED_STARTS",
    "PAPER_CASES",
    "STRATEGIES",
    "Iteration",
    "Metrics",
    "ResultCache",
    "Scenario",
    "SolveOptions",
    "Solution",
    "SolverError",
    "SolutionFile",
    "Trajectory",
    "default_start",
    "evaluate",
    "over_source",
    "paper_case",
    "random_jammers",
    "read_solution",
    "resample",
    "solve",
    "straight_line",
    "sweep",
    "track",
    "evaluate_worst_case",
    "write_solution",
]

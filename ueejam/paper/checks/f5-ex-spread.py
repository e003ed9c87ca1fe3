"""Check of exercise f5-ex-spread: run by grader.check("f5-ex-spread") on its page."""

OK_FORMAT = True

test = {
    "name": "f5-ex-spread",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam.paper import figure5\n"
                        ">>> _cv = {a: 100 * stats[('a', a)][2][-1] / stats[('a', a)][1][-1] for a in"
                        " figure5.FIGURE5_ALGORITHMS}\n"
                        ">>> bool(isinstance(answer_f5_spread, dict) and"
                        " all(isinstance(answer_f5_spread.get(a), (int, float)) for a in"
                        " figure5.FIGURE5_ALGORITHMS))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f5_spread must be a dict with a number for each of 'max-ee',"
                        " 'max-ee-no-jamming' and 'max-throughput'; replace every ... by a number"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam.paper import figure5\n"
                        ">>> _cv = {a: 100 * stats[('a', a)][2][-1] / stats[('a', a)][1][-1] for a in"
                        " figure5.FIGURE5_ALGORITHMS}\n"
                        ">>> bool(all(abs(answer_f5_spread[a] - _cv[a]) <= 0.05 for a in _cv))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "some coefficient of variation is not 100 std / mean of that design's EE at the last M"
                        " of panel (a), with the standard deviation of the bands (numpy.std, over the"
                        " placements, ddof = 0), in %"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam.paper import figure5\n"
                        ">>> _cv = {a: 100 * stats[('a', a)][2][-1] / stats[('a', a)][1][-1] for a in"
                        " figure5.FIGURE5_ALGORITHMS}\n"
                        ">>> bool(all(abs(answer_f5_spread[a] - _cv[a]) <= 1e-4 for a in _cv))\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("some coefficient of variation is not right to 1e-4 percentage points"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

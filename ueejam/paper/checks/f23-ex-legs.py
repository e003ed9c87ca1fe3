"""Check of exercise f23-ex-legs: run by grader.check("f23-ex-legs") on its page."""

OK_FORMAT = True

test = {
    "name": "f23-ex-legs",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_f23_legs, numbers.Real) and not"
                        " isinstance(answer_f23_legs, bool) and math.isfinite(answer_f23_legs))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f23_legs must be a number (a time in s); replace the ... of the skeleton by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np, ueejam\n"
                        ">>> _s1 = ueejam.paper_case(1)\n"
                        ">>> _gap = np.hypot(*np.subtract(_s1.source, _s1.start)) - 100.0\n"
                        ">>> _bound = _gap / (_s1.v_max + _s1.a_max * _s1.dt / 2)\n"
                        ">>> bool(abs(answer_f23_legs - _bound) <= 0.02)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f23_legs is not the least time to cover the distance from the start to the 100"
                        " m circle round s when each slot moves at most v_max dt + a_max dt^2 / 2 (the printed"
                        " (1)); the distance over v_max alone is not a bound, since the acceleration term adds"
                        " to each slot's move"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np, ueejam\n"
                        ">>> _s1 = ueejam.paper_case(1)\n"
                        ">>> _gap = np.hypot(*np.subtract(_s1.source, _s1.start)) - 100.0\n"
                        ">>> _bound = _gap / (_s1.v_max + _s1.a_max * _s1.dt / 2)\n"
                        ">>> bool(abs(answer_f23_legs - _bound) <= 0.002)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the bound is not right to 2 ms"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

"""Check of exercise f1-ex-line: run by grader.check("f1-ex-line") on its page."""

OK_FORMAT = True

test = {
    "name": "f1-ex-line",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_f1_lo_x, numbers.Real) and not isinstance(answer_f1_lo_x,"
                        " bool) and math.isfinite(answer_f1_lo_x))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f1_lo_x must be a number (an x in m); replace the ... of the skeleton by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_f1_hi_x, numbers.Real) and not isinstance(answer_f1_hi_x,"
                        " bool) and math.isfinite(answer_f1_hi_x))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f1_hi_x must be a number (an x in m); replace the ... of the skeleton by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np, ueejam\n"
                        ">>> from ueejam.model import rate\n"
                        ">>> _s1 = ueejam.paper_case(1)\n"
                        ">>> _line = ueejam.straight_line(_s1)\n"
                        ">>> _R = rate(_s1, _line.q)\n"
                        ">>> bool(abs(answer_f1_lo_x - _line.q[np.argmin(_R), 0]) <= 10.0)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f1_lo_x is more than 10 m from the slot of case 1's straight line"
                        " (ueejam.straight_line) where the rate R[n] of (8) is lowest"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np, ueejam\n"
                        ">>> from ueejam.model import rate\n"
                        ">>> _s1 = ueejam.paper_case(1)\n"
                        ">>> _line = ueejam.straight_line(_s1)\n"
                        ">>> _R = rate(_s1, _line.q)\n"
                        ">>> bool(abs(answer_f1_hi_x - _line.q[np.argmax(_R), 0]) <= 10.0)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f1_hi_x is more than 10 m from the slot of case 1's straight line where the"
                        " rate is highest"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np, ueejam\n"
                        ">>> from ueejam.model import rate\n"
                        ">>> _s1 = ueejam.paper_case(1)\n"
                        ">>> _line = ueejam.straight_line(_s1)\n"
                        ">>> _R = rate(_s1, _line.q)\n"
                        ">>> bool(max(abs(answer_f1_lo_x - _line.q[np.argmin(_R), 0]), abs(answer_f1_hi_x -"
                        " _line.q[np.argmax(_R), 0])) <= 1.0)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the positions are not right to 1 m"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

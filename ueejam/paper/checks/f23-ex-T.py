"""Check of exercise f23-ex-T: run by grader.check("f23-ex-T") on its page."""

OK_FORMAT = True

test = {
    "name": "f23-ex-T",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_f23_T_predicted, numbers.Real) and not"
                        " isinstance(answer_f23_T_predicted, bool) and math.isfinite(answer_f23_T_predicted))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f23_T_predicted must be a number (a time in s); replace the ... of the"
                        " skeleton by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> bool(abs(answer_f23_T_predicted - (250.0 - values['thr_arrive_1'] -"
                        " values['thr_leave_gap_1'])) <= 0.5)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f23_T_predicted is not T = 250 s minus case 1's arrival time and departure gap"
                        " of the table above (the legs do not change with T)"
                    ),
                },
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_f23_T_solved, numbers.Real) and not"
                        " isinstance(answer_f23_T_solved, bool) and math.isfinite(answer_f23_T_solved))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f23_T_solved must be a number (a time in s); replace the ... of the skeleton"
                        " by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> from ueejam.analysis import describe\n"
                        ">>> import ueejam\n"
                        ">>> _s = ueejam.paper_case(1, T=250.0, dt=2.0)\n"
                        ">>> _sol = cache.solve(_s, 'max-throughput')\n"
                        ">>> bool(abs(answer_f23_T_solved - describe(_s, _sol.q, _sol.v)['time_near_s']) <="
                        " 0.01)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f23_T_solved is not the time Max Throughput spends within 100 m of s on case 1"
                        " with T = 250 s and 2 s slots (ueejam.analysis.describe's time_near_s of that"
                        " solution)"
                    ),
                },
                {
                    "code": (">>> bool(abs(answer_f23_T_solved - answer_f23_T_predicted) <= 6.0)\nTrue"),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the solved time is more than three 2 s slots from the prediction"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

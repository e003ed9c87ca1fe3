"""Check of exercise rw-ex-hover: run by grader.check("rw-ex-hover") on its page."""

OK_FORMAT = True

test = {
    "name": "rw-ex-hover",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_rw_hover_y, numbers.Real) and not"
                        " isinstance(answer_rw_hover_y, bool) and math.isfinite(answer_rw_hover_y))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_rw_hover_y must be a number (a slack value); replace the ... of the skeleton"
                        " by your answer"
                    ),
                },
                {
                    "code": (">>> bool(abs(answer_rw_hover_y - 1.0) <= 1e-4)\nTrue"),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_rw_hover_y is not the least y allowed by 1/y^2 <= 2y - 1 (the bound at v_f ="
                        " 0, where y_f = y(0) = 1): solve (2y - 1) y^2 >= 1"
                    ),
                },
                {
                    "code": (">>> bool(abs(answer_rw_hover_y - 1.0) <= 1e-6)\nTrue"),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("not right to 1e-6"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

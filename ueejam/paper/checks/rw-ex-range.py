"""Check of exercise rw-ex-range: run by grader.check("rw-ex-range") on its page."""

OK_FORMAT = True

test = {
    "name": "rw-ex-range",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_rw_slope, numbers.Real) and not"
                        " isinstance(answer_rw_slope, bool) and math.isfinite(answer_rw_slope))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_rw_slope must be a number (in W per m/s); replace the ... of the skeleton by"
                        " your answer"
                    ),
                },
                {
                    "code": (
                        ">>> _v = rotor.max_range_speed()\n"
                        ">>> _ratio = float(rotor.level_power(_v)) / _v\n"
                        ">>> bool(abs(answer_rw_slope / _ratio - 1) <= 1e-4)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_rw_slope is not P'(V_mr), the slope of the rotary-wing power curve at the"
                        " maximum-range speed (rotor.level_power, rotor.max_range_speed); at V_mr it equals"
                        " P(V_mr) / V_mr"
                    ),
                },
                {
                    "code": (
                        ">>> _v = rotor.max_range_speed()\n"
                        ">>> _ratio = float(rotor.level_power(_v)) / _v\n"
                        ">>> bool(abs(answer_rw_slope / _ratio - 1) <= 1e-7)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the slope is not right to 1e-7 (relative)"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

"""Check of exercise f4-ex-third: run by grader.check("f4-ex-third") on its page."""

OK_FORMAT = True

test = {
    "name": "f4-ex-third",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_f4_cost, numbers.Real) and not isinstance(answer_f4_cost,"
                        " bool) and math.isfinite(answer_f4_cost))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f4_cost must be a number (a percentage); replace the ... of the skeleton by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _d3, _d4 = solutions[('max-ee', 3)], solutions[('max-ee', 4)]\n"
                        ">>> _s3, _s4 = _d3.scenario, _d4.scenario\n"
                        ">>> _ee = ueejam.evaluate(_s3, _d4.q, _d4.v, _d4.a).table1_energy_efficiency\n"
                        ">>> bool(abs(answer_f4_cost - 100 * (1 - _d4.metrics.table1_energy_efficiency / _ee))"
                        " <= 0.1)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f4_cost is not the share of the EE of case 4's design flown in case 3 (without"
                        " the third jammer) that it loses with the third jammer, 100 (1 - EE in case 4 / EE in"
                        " case 3)"
                    ),
                },
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _d3, _d4 = solutions[('max-ee', 3)], solutions[('max-ee', 4)]\n"
                        ">>> _s3, _s4 = _d3.scenario, _d4.scenario\n"
                        ">>> _ee = ueejam.evaluate(_s3, _d4.q, _d4.v, _d4.a).table1_energy_efficiency\n"
                        ">>> bool(abs(answer_f4_cost - 100 * (1 - _d4.metrics.table1_energy_efficiency / _ee))"
                        " <= 0.001)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the cost is not right to 0.001 percentage points"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

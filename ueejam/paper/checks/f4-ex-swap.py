"""Check of exercise f4-ex-swap: run by grader.check("f4-ex-swap") on its page."""

OK_FORMAT = True

test = {
    "name": "f4-ex-swap",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_f4_share, numbers.Real) and not"
                        " isinstance(answer_f4_share, bool) and math.isfinite(answer_f4_share))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f4_share must be a number (a percentage); replace the ... of the skeleton by"
                        " your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _d3, _d4 = solutions[('max-ee', 3)], solutions[('max-ee', 4)]\n"
                        ">>> _s3, _s4 = _d3.scenario, _d4.scenario\n"
                        ">>> _share = 100 * ueejam.evaluate(_s4, _d3.q, _d3.v, _d3.a).table1_energy_efficiency"
                        " / _d4.metrics.table1_energy_efficiency\n"
                        ">>> bool(abs(answer_f4_share - _share) <= 0.1)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f4_share is not the EE of case 3's Max-EE design evaluated in case 4"
                        " (ueejam.evaluate with case 4's scenario) as a percentage of the EE of case 4's own"
                        " design (Table I's kbit/J both)"
                    ),
                },
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _d3, _d4 = solutions[('max-ee', 3)], solutions[('max-ee', 4)]\n"
                        ">>> _s3, _s4 = _d3.scenario, _d4.scenario\n"
                        ">>> _share = 100 * ueejam.evaluate(_s4, _d3.q, _d3.v, _d3.a).table1_energy_efficiency"
                        " / _d4.metrics.table1_energy_efficiency\n"
                        ">>> bool(abs(answer_f4_share - _share) <= 0.001)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the share is not right to 0.001 percentage points"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

"""Check of exercise t1-ex-mu: run by grader.check("t1-ex-mu") on its page."""

OK_FORMAT = True

test = {
    "name": "t1-ex-mu",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_t1_mu_rise, numbers.Real) and not"
                        " isinstance(answer_t1_mu_rise, bool) and math.isfinite(answer_t1_mu_rise))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_t1_mu_rise must be a number (a percentage); replace the ... of the skeleton by"
                        " your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _s = ueejam.paper_case(1, dt=2.0)\n"
                        ">>> _ee = [cache.solve(_s, 'max-ee', mu=mu).metrics.table1_energy_efficiency for mu"
                        " in (1e-3, 1e-4)]\n"
                        ">>> _rise = 100 * (_ee[1] / _ee[0] - 1)\n"
                        ">>> bool(abs(answer_t1_mu_rise - _rise) <= 0.005)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_t1_mu_rise is not the relative change, in %, of Max EE's EE (Table I's"
                        " convention) in case 1 with 2 s slots when mu goes from 1e-3 to 1e-4: 100 (EE at 1e-4"
                        " / EE at 1e-3 - 1)"
                    ),
                },
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _s = ueejam.paper_case(1, dt=2.0)\n"
                        ">>> _ee = [cache.solve(_s, 'max-ee', mu=mu).metrics.table1_energy_efficiency for mu"
                        " in (1e-3, 1e-4)]\n"
                        ">>> _rise = 100 * (_ee[1] / _ee[0] - 1)\n"
                        ">>> bool(abs(answer_t1_mu_rise - _rise) <= 1e-4)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the change is not right to 1e-4 percentage points"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

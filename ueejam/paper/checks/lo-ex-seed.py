"""Check of exercise lo-ex-seed: run by grader.check("lo-ex-seed") on its page."""

OK_FORMAT = True

test = {
    "name": "lo-ex-seed",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_lo_seed_gap, numbers.Real) and not"
                        " isinstance(answer_lo_seed_gap, bool) and math.isfinite(answer_lo_seed_gap))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_lo_seed_gap must be a number (a percentage); replace the ... of the skeleton"
                        " by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _s2 = ueejam.paper_case(case, dt=2.0)\n"
                        ">>> _ee = [cache.solve(_s2, 'max-ee', start=random_start(_s2, k, waypoints),"
                        " **OPTIONS).metrics.table1_energy_efficiency for k in (seed, seed + 1)]\n"
                        ">>> _gap = 100 * abs(_ee[1] / _ee[0] - 1)\n"
                        ">>> bool(abs(answer_lo_seed_gap - _gap) <= 0.01)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_lo_seed_gap is not 100 |EE from seed 8 / EE from seed 7 - 1| of Max EE on case"
                        ' 2 with 2 s slots, each solved with cache.solve(s2, "max-ee", start=random_start(s2,'
                        " seed, waypoints), **OPTIONS)"
                    ),
                },
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _s2 = ueejam.paper_case(case, dt=2.0)\n"
                        ">>> _ee = [cache.solve(_s2, 'max-ee', start=random_start(_s2, k, waypoints),"
                        " **OPTIONS).metrics.table1_energy_efficiency for k in (seed, seed + 1)]\n"
                        ">>> _gap = 100 * abs(_ee[1] / _ee[0] - 1)\n"
                        ">>> bool(abs(answer_lo_seed_gap - _gap) <= 1e-4)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the gap is not right to 1e-4 percentage points"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

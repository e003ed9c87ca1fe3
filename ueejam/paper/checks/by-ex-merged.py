# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# the reference: both strategies from the over-source start on the page's scenario s
_SETUP = """>>> import ueejam
>>> _runs = {n: ueejam.solve(s, "max-ee", start="over-source", guarantee=False, strategy=n) for n in ("merged", "algorithm1")}
>>> _ee = {n: r.metrics.table1_energy_efficiency for n, r in _runs.items()}
"""

test = {
    "name": "by-ex-merged",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> int(merged_solves) == _runs["merged"].total_solves and int(alg1_solves) == _runs["algorithm1"].total_solves
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "the counts are not the convex solves (Solution.total_solves) of the two runs from "
                        'start="over-source" with guarantee=False.'
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> bool(abs(float(ee_gap) - abs(_ee["merged"] / _ee["algorithm1"] - 1)) < 1e-9)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "ee_gap is not |EE(merged) / EE(algorithm1) - 1| in Table I's EE (metrics.table1_energy_efficiency).",
                },
                {
                    "code": """>>> 0 <= float(ee_gap) < 1 and int(merged_solves) > 0 and int(alg1_solves) > 0
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "ee_gap is a relative gap (a fraction, not a percentage), and each run takes at least one solve.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

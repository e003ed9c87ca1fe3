# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# the reference: Algorithm 1 as printed from the page's other_start, with its mu and eta
_SETUP = """>>> import ueejam
>>> _ref = ueejam.solve(s, "max-ee", strategy="algorithm1", start=other_start, guarantee=False, mu=mu, eta=eta)
"""

test = {
    "name": "a1-ex-start",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> bool(abs(float(ee_other) / _ref.metrics.table1_energy_efficiency - 1) < 1e-6)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "ee_other is not Table I's EE of Algorithm 1 as printed from other_start: "
                        'strategy="algorithm1", start=other_start, guarantee=False, the page\'s mu and eta, and '
                        "metrics.table1_energy_efficiency."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> bool(float(ee_other) > 0)
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "an EE is positive.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

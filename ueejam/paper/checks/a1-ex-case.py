# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# the reference: Algorithm 1 as printed on case 2, with the page's slots, mu and eta
_SETUP = """>>> import ueejam
>>> from ueejam.analysis import describe
>>> _s2 = ueejam.paper_case(2, dt=s.dt)
>>> _ref = ueejam.solve(_s2, "max-ee", strategy="algorithm1", start="straight", guarantee=False, mu=mu, eta=eta)
"""

test = {
    "name": "a1-ex-case",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> int(outer_2) == len(_ref.history)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "outer_2 is not the outer iterations of Algorithm 1 as printed on case 2: "
                        'strategy="algorithm1", start="straight", guarantee=False, and the page\'s mu and eta.'
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> bool(abs(float(turns_2) - describe(_s2, _ref.q, _ref.v)["total_turns"]) < 1e-3)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "turns_2 is not the total turns of that run's heading (describe(s2, q, v)['total_turns']).",
                },
                {
                    "code": _SETUP
                    + """>>> bool(float(turns_2) > 0 and int(outer_2) >= 1)
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "the run turns and takes at least one outer iteration.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

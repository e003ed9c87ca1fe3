# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

test = {
    "name": "a1-ex-complexity",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": """>>> int(n_variables(300, 1))
3000""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "For one jammer: q, v and a are 2 numbers each per slot, L, I and tau 1 each, d_m one "
                        "per jammer: count them for N = 300 slots."
                    ),
                },
                {
                    "code": """>>> int(n_variables(300, 3))
3600""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "With M jammers each slot has M distances d_m: the count grows with M, so it is not 10N.",
                },
                {
                    "code": """>>> [int(n_variables(N, M)) for N, M in ((50, 2), (7, 5), (1, 1))]
[550, 98, 10]""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "n_variables must hold for any N and M.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

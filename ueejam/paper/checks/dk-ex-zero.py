# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# the reference: Dinkelbach's loop from lambda = 0 on the page's (25) (F_of, eta and max_inner are the page's)
_SETUP = """>>> def _loop(x):
...     solves = 0
...     for _ in range(max_inner):
...         F, N_x, D_x = F_of(x)
...         solves += 1
...         if abs(F) <= eta:
...             break
...         x = N_x / D_x
...     return solves, N_x / D_x
>>> _solves, _lam = _loop(0.0)
"""

test = {
    "name": "dk-ex-zero",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> int(zero_solves) == _solves
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "zero_solves is not the number of solves from lambda = 0: stop when |F(lambda)| <= eta "
                        "(step 7), else move lambda to N/D of the solution (step 6), and count every solve."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> bool(abs(float(lam_zero) / _lam - 1) < 1e-6)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "lam_zero is not the ratio N/D of the last solution of the loop from lambda = 0.",
                },
                {
                    "code": _SETUP
                    + """>>> bool(abs(float(lam_zero) / _loop(lam_0)[1] - 1) < 1e-3)
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "the loop from 0 must end at the root of F, the lambda* of the loop from the EE of the start.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

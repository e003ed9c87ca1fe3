# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# the reference: the page's own inner loop (F_of, lam_0, eta and max_inner are the page's), with eta / 1000
_SETUP = """>>> def _loop(threshold):
...     x, solves = lam_0, 0
...     for _ in range(max_inner):
...         F, N_x, D_x = F_of(x)
...         solves += 1
...         if abs(F) <= threshold:
...             break
...         x = N_x / D_x
...     return solves, N_x / D_x
>>> _solves, _lam = _loop(eta / 1000)
"""

test = {
    "name": "dk-ex-eta",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> int(strict_solves) == _solves
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "strict_solves is not the number of solves of the inner loop with |F| <= eta / 1000 as its "
                        "test: count every solve, the first (at the EE of the SCA point) and the last included."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> bool(abs(float(strict_lam_star) / _lam - 1) < 1e-6)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "strict_lam_star is not the ratio N/D of the last solution of that loop.",
                },
                {
                    "code": _SETUP
                    + """>>> int(strict_solves) >= _loop(eta)[0]
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "a stricter threshold never takes fewer solves than eta itself.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

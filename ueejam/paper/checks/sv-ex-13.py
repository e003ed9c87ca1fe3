# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# re-solve the student's (13) at a few points: the least L must be the inverse signal power there
_SETUP = """>>> import cvxpy as cp
>>> import numpy as np
>>> from ueejam import model
>>> def _least_L(point):
...     cp.Problem(cp.Minimize(l), [con13, q == np.asarray(point, dtype=float) / ell]).solve(solver="CLARABEL")
...     return float(L_unit * l.value)
>>> _ok = lambda point: bool(abs(_least_L(point) * model.signal_power(s, np.asarray([point], dtype=float))[0] - 1) < 1e-6)
"""

test = {
    "name": "sv-ex-13",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> con13.is_dcp()
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "con13 is not a convex constraint that cvxpy accepts: write it as "
                        "(convex quadratic in q) <= (affine in l), not as a ratio."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> _ok(q0 * ell)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "the least L that con13 allows at q0 is not 1 / (P_s g_su): check the units "
                        "(L = L_unit l, positions in 100 m) and keep H^2 in the squared distance."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> [_ok(p) for p in ((0.0, 1000.0), (-400.0, 300.0), (500.0, -200.0))]
[True, True, True]""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "con13 must be (13) at every position, not only at q0.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

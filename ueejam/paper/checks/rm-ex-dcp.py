"""Check of rm-ex-dcp (notebooks/roadmap.ipynb): c2/||v||, (11c) and (18) written in cvxpy."""

OK_FORMAT = True

#: v_f of the exercise's skeleton; V^l(v) = ||v_f||^2 + 2 v_f^T (v - v_f), the tangent of ||v||^2 in (18).
_SETUP = """>>> import numpy as np
>>> from ueejam import Scenario
>>> def at(v_, tau_):
...     v.value, tau.value = np.asarray(v_, dtype=float), float(tau_)
"""

test = {
    "name": "rm-ex-dcp",
    "points": 3,
    "suites": [
        {
            "type": "doctest",
            "scored": True,
            "setup": "",
            "teardown": "",
            "cases": [
                {
                    "code": _SETUP
                    + """>>> at([3.0, 4.0], 1.0)
>>> bool(np.isclose(induced.value, Scenario().aircraft.c2 / 5.0))
True
>>> induced.is_dcp()
False
""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "induced must be c2 / ||v|| for the v of the skeleton "
                    "(c2 * cp.inv_pos(cp.norm(v))), and cvxpy does not certify it convex",
                },
                {
                    "code": _SETUP
                    + """>>> at([3.0, 4.0], 4.0); bool(con_11c.value(tolerance=1e-9))
True
>>> at([3.0, 4.0], 6.0); bool(con_11c.value(tolerance=1e-9))
False
>>> con_11c.is_dcp()
False
""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "con_11c must hold exactly when tau <= ||v|| (11c)",
                },
                {
                    "code": _SETUP
                    + """>>> at([12.0, 4.0], 12.0); bool(con_18.value(tolerance=1e-9))
True
>>> at([12.0, 4.0], 13.0); bool(con_18.value(tolerance=1e-9))
False
>>> at([10.0, 4.0], 10.7); bool(con_18.value(tolerance=1e-9))   # ||v||^2 = 116 but V^l = 112
False
>>> con_18.is_dcp()
True
""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "con_18 must hold exactly when tau^2 <= V^l, the tangent "
                    "||v_f||^2 + 2 v_f^T (v - v_f) of ||v||^2 at v_f (not ||v||^2 itself)",
                },
                {
                    "code": _SETUP
                    + """>>> at([6.0, 8.0], 1.0)
>>> bool(np.isclose(induced.value, Scenario().aircraft.c2 / 10.0))
True
>>> at([0.0, 0.0], 0.1); bool(con_18.value(tolerance=1e-9))   # V^l = -160 < 0: no tau is allowed
False
>>> at([13.0, 4.0], 13.5); bool(con_18.value(tolerance=1e-9))  # V^l = 184 >= 13.5^2
True
""",
                    "hidden": True,
                    "locked": False,
                },
            ],
        }
    ],
}

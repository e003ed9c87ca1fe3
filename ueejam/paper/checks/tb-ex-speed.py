# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# the reference for v_f = (12, 4) m/s and v_min = 3 m/s: V^l from the library's tangent
_SETUP = """>>> import numpy as np
>>> from ueejam.bounds import speed_sq_lower_bound
>>> _turn = lambda a: np.array([[np.cos(np.radians(a)), -np.sin(np.radians(a))], [np.sin(np.radians(a)), np.cos(np.radians(a))]])
>>> _V_l = lambda a: float(speed_sq_lower_bound((_turn(a) @ np.array([12.0, 4.0]))[None, :], np.array([[12.0, 4.0]]))[0])
>>> _close = lambda a, b: (a is None and b is None) or (a is not None and b is not None and bool(abs(a - b) < 1e-5))
"""

test = {
    "name": "tb-ex-speed",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> [_close(largest_tau(a), float(np.sqrt(_V_l(a)))) for a in (30, 50)]
[True, True]""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "For a feasible turn the largest tau of (18) is sqrt(V^l), with V^l the tangent "
                        "||v_f||^2 + 2 v_f^T (v - v_f) of ||v||^2 at v_f."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> largest_tau(70) is None and largest_tau(70, use_17=False) is None
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "At 70 degrees V^l < 0: (18), tau^2 <= V^l, has no solution, with or without (17).",
                },
                {
                    "code": _SETUP
                    + """>>> largest_tau(59) is None, _close(largest_tau(59, use_17=False), float(np.sqrt(_V_l(59))))
(True, True)""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "At 59 degrees V^l is positive but below v_min^2: (17), V^l >= v_min^2, makes the turn "
                        "infeasible, while (18) alone allows tau = sqrt(V^l). Is (17) in your problem when use_17 "
                        "is True, and left out when it is False?"
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> [_close(largest_tau(a), float(np.sqrt(_V_l(a))) if _V_l(a) >= s.v_min**2 else None) for a in (10, 45, 58, 58.5, 59.5)]
[True, True, True, True, True]""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "largest_tau is wrong at another angle: (17) fails beyond 58.1 degrees, (18) beyond 60.",
                },
                {
                    "code": _SETUP
                    + """>>> [_close(largest_tau(a, use_17=False), float(np.sqrt(_V_l(a))) if _V_l(a) >= 0 else None) for a in (10, 58.5, 59.5, 61)]
[True, True, True, True]""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "without (17), largest_tau must be sqrt(V^l) up to 60 degrees and None beyond.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

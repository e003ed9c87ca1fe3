# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

test = {
    "name": "sm-ex-30",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": """>>> import numpy as np
>>> _speeds = np.linspace(s.v_min, s.v_max, 20001)
>>> bool(abs(float(v_star) - _speeds[np.argmin(s.aircraft.c1 * _speeds**3 + s.aircraft.c2 / _speeds)]) < 0.01)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "v_star is not where level flight needs the least power: set P'(V) = 3 c1 V^2 - c2 / V^2 "
                        "to zero (not the minimum of P(V)/V, the energy per metre)."
                    ),
                },
                {
                    "code": """>>> bool(abs(float(v_star) / (s.aircraft.c2 / (3 * s.aircraft.c1)) ** 0.25 - 1) < 1e-6)
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "v_star must be computed from the constants, not read off a plot.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

test = {
    "name": "sm-ex-range",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": """>>> import numpy as np
>>> _speeds = np.linspace(s.v_min, s.v_max, 20001)
>>> bool(abs(float(v_range) - _speeds[np.argmin(s.aircraft.c1 * _speeds**2 + s.aircraft.c2 / _speeds**2)]) < 0.01)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "v_range is not where the energy per metre P(V)/V = c1 V^2 + c2 / V^2 is least "
                        "(not where the power P(V) itself is least)."
                    ),
                },
                {
                    "code": """>>> bool(abs(float(v_range) / (s.aircraft.c2 / s.aircraft.c1) ** 0.25 - 1) < 1e-6)
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "v_range must be computed from the constants, (c2 / c1)^(1/4), not rounded.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

test = {
    "name": "tb-ex-turn",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": """>>> import numpy as np
>>> float(max_turn(3.0, 3.0))  # at v_min: no turn without speeding up
0.0""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "At the minimum speed, (17) allows no turn at all: max_turn(v_min, v_min) must be 0.",
                },
                {
                    "code": """>>> import numpy as np
>>> [round(float(max_turn(V, 3.0)), 3) for V in (10.0, 30.0)]
[56.975, 59.669]""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "With |v| = |v_f| = V, (17) reads 2 V^2 cos(theta) - V^2 >= v_min^2: "
                        "the turn is arccos((1 + v_min^2 / V^2) / 2), in degrees."
                    ),
                },
                {
                    "code": """>>> import numpy as np
>>> bool(all(abs(float(max_turn(V, vm)) - np.degrees(np.arccos((1 + (vm / V) ** 2) / 2))) < 1e-6
...          for V, vm in ((5.0, 3.0), (20.0, 3.0), (12.0, 6.0), (100.0, 1.0))))
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "max_turn must hold for any speed and any v_min, not only those of the page.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

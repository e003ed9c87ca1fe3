# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# a step of SCA: the surrogate is f minus the gap between the convex piece and its tangent, 3 (x - x_f)^2 here;
# its maximiser on a grid of [-2, 2] (spacing 1e-5), to 1e-4, the accuracy of cvxpy's default solve
_SETUP = """>>> import numpy as np
>>> _grid = np.linspace(-2, 2, 400001)
>>> _step = lambda x_f: float(_grid[np.argmax(f(_grid) - 3 * (_grid - x_f) ** 2)])
"""

test = {
    "name": "toy-ex-split",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> bool(abs(path[0] - 0.2) < 1e-12 and abs(path[1] - _step(0.2)) < 1e-4)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "the first step from x_0 = 0.2 is not the maximiser of -x^4 + 0.3x - x^2 plus the tangent "
                        "of 3x^2 at x_f, 3x_f^2 + 6x_f (x - x_f)."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> bool(abs(path[-1] - ends[sca_starts[0]]) < 1e-4)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "the run does not end at the maximum the 2x^2 split reached from 0.2: run it until it stops moving.",
                },
                {
                    "code": _SETUP
                    + """>>> bool(all(abs(b - _step(a)) < 1e-4 for a, b in zip(path[:-1], path[1:])))
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "every step must maximise the surrogate at the previous point.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

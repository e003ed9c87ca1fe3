"""Check of exercise rb-ex-convex: run by grader.check("rb-ex-convex") on its page."""

OK_FORMAT = True

test = {
    "name": "rb-ex-convex",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam import model\n"
                        ">>> _p = np.random.default_rng(0).uniform(-400, 400, (2000, 2))\n"
                        ">>> _q, _r = np.array([30.0, -20.0]), 100.0\n"
                        ">>> _ref = model.worst_case_distance_sq(_p, _q[None], np.array([_r]), 0.0)[:, 0]\n"
                        ">>> bool(callable(my_f) and np.allclose(np.asarray(my_f(_p, _q, _r), dtype=float),"
                        " _ref, rtol=1e-9, atol=1e-6))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "my_f(p, q_m, r) does not return ((||p - q_m|| - r)^+)^2 for each point p (an array of"
                        " shape (n,)): check the positive part (0 inside the disk) and that the norm is taken"
                        " along the last axis"
                    ),
                },
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_rb_violation, numbers.Real) and not"
                        " isinstance(answer_rb_violation, bool) and math.isfinite(answer_rb_violation))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_rb_violation must be a number (in m^2); replace the ... of the skeleton by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam import model\n"
                        ">>> _p = np.random.default_rng(0).uniform(-400, 400, (2000, 2))\n"
                        ">>> _q, _r = np.array([30.0, -20.0]), 100.0\n"
                        ">>> _ref = model.worst_case_distance_sq(_p, _q[None], np.array([_r]), 0.0)[:, 0]\n"
                        ">>> bool(answer_rb_violation <= 1e-6)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_rb_violation is above 0: f is convex, so f(midpoint) <= (f(p1) + f(p2)) / 2"
                        " for every pair; a positive value means f or the midpoint is computed wrongly"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam import model\n"
                        ">>> _p = np.random.default_rng(0).uniform(-400, 400, (2000, 2))\n"
                        ">>> _q, _r = np.array([30.0, -20.0]), 100.0\n"
                        ">>> _ref = model.worst_case_distance_sq(_p, _q[None], np.array([_r]), 0.0)[:, 0]\n"
                        ">>> bool(np.allclose(np.asarray(my_f(_p, _q, 0.0), dtype=float), np.sum((_p - _q) **"
                        " 2, axis=1), rtol=1e-9))\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("my_f with r = 0 is not the squared distance"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

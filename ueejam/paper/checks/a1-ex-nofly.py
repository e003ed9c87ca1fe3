# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# random positions; disk_tangent may return a cvxpy expression or an array
_SETUP = """>>> import cvxpy as cp
>>> import numpy as np
>>> _rng = np.random.default_rng(7)
>>> _q, _qf, _c = _rng.uniform(-5, 5, (6, 2)), _rng.uniform(-5, 5, (6, 2)), _rng.uniform(-2, 2, 2)
>>> _value = lambda e: np.asarray(e.value if hasattr(e, "value") else e, dtype=float)
>>> _edge = lambda q: float(np.min(np.linalg.norm(np.asarray(q) - np.array(nofly[0]), axis=1))) - nofly[1]
"""

test = {
    "name": "a1-ex-nofly",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> _sq = lambda q: np.sum((q - _c) ** 2, axis=1)  # ||q - c||^2, per slot
>>> _t = lambda q: _value(disk_tangent(q, _qf, _c))
>>> _h = [np.array([1e-3, 0.0]), np.array([0.0, 1e-3])]
>>> bool(np.allclose(_t(_qf), _sq(_qf)) and all(np.allclose(_t(_qf + h) - _t(_qf - h), _sq(_qf + h) - _sq(_qf - h)) for h in _h))
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "disk_tangent is not the tangent of ||q - c||^2 at q_f: at q = q_f it must equal "
                        "||q_f - c||^2 and have the same slope in every direction, one value per slot."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> _x = cp.Variable((6, 2))
>>> (cp.Constant(0) + disk_tangent(_x, _qf, _c)).is_affine() and (disk_tangent(_x, _qf, _c) >= 1.0).is_dcp()
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "disk_tangent(q, ...) must be affine in q (a cvxpy expression that cvxpy accepts in a convex "
                        "problem): ||q - c||^2 >= r^2 itself is not convex."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> _edge(around.q) >= 0 and _edge(q_line) >= -1e-3 and _edge(q_around) >= -1e-3
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "a trajectory enters the disk: the start `around` must keep outside it, and so must every result.",
                },
                {
                    "code": _SETUP
                    + """>>> bool(ee_around[-1] > ee_line[-1])
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "the run from `around` does not end above the run from the straight line: is `around` a start "
                        "that goes around the disk on the source's side (e.g. the design without the disk, pushed out of it)?"
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> from ueejam.initial import check_feasible
>>> _ = check_feasible(small, around, "the start around the disk")
>>> bool(all(b >= a * (1 - 1e-6) for e in (ee_line, ee_around) for a, b in zip(e, e[1:])))
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "`around` must be a feasible trajectory, and SCA from it must never lower the EE.",
                },
                {
                    "code": _SETUP
                    + """>>> bool(ee_around[-1] >= 0.99 * history[-1])
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "from a good start around the disk the EE should end within 1 % of the design without it.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

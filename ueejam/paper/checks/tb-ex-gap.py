# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# random positions, expansion points and jammers, and two heights
_SETUP = """>>> import numpy as np
>>> from ueejam.bounds import distance_sq_lower_bound
>>> _rng = np.random.default_rng(33)
>>> _q, _qf, _qm = _rng.uniform(-800, 800, (20, 2)), _rng.uniform(-800, 800, (20, 2)), _rng.uniform(-800, 800, 2)
>>> _true = lambda q, H: np.sum((q - _qm) ** 2, axis=1) + H**2
"""

test = {
    "name": "tb-ex-gap",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> bool(np.allclose(q_l(_q, _qf, _qm, 100.0), distance_sq_lower_bound(_q, _qf, _qm[None, :], 100.0)[:, 0]))
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "q_l is not the tangent of ||q - q_m||^2 + H^2 at q_f: it must be "
                        "||q_f - q_m||^2 + 2 (q_f - q_m)^T (q - q_f) + H^2 for each row (keep the H^2)."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> bool(np.allclose(gap_with_h(_q, _qf, 100.0), _true(_q, 100.0) - q_l(_q, _qf, _qm, 100.0)))
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "gap_with_h is not ||q - q_m||^2 + H^2 minus its tangent: expand ||q - q_m||^2 around q_f.",
                },
                {
                    "code": _SETUP
                    + """>>> bool(np.allclose(gap_printed(_q, _qf, 100.0), _true(_q, 100.0) - q_l(_q, _qf, _qm, 0.0)))
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "gap_printed is not the gap of (22) as printed: the printed bound also drops H^2.",
                },
                {
                    "code": _SETUP
                    + """>>> all(bool(np.allclose(g(_q, _qf, H), _true(_q, H) - q_l(_q, _qf, _qm, h)))
...     for H in (0.0, 250.0) for g, h in ((gap_with_h, H), (gap_printed, 0.0)))
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "the gaps must hold at any height H, not only at 100 m.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# the root is Dinkelbach's ratio of the page (iterates[-1][0]); F is the page's problem, lam its parameter
_SETUP = """>>> _root = iterates[-1][0]
>>> def _count(lo, hi):
...     n = 0
...     while hi - lo > 1e-9 * hi:
...         mid = (lo + hi) / 2
...         n += 1
...         lo, hi = (mid, hi) if mid < _root else (lo, mid)
...     return n
"""

test = {
    "name": "toy-ex-bisection",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> bool(hi - lo <= 1e-9 * hi)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "the interval [lo, hi] is still wider than 1e-9 hi: keep halving it.",
                },
                {
                    "code": _SETUP
                    + """>>> bool(lo <= _root * (1 + 1e-9) and hi >= _root * (1 - 1e-9))
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "the root is not inside [lo, hi]: F is decreasing, so where F(midpoint) > 0 the root lies "
                        "above the midpoint (lo moves up), else below (hi moves down)."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> int(solves) == _count(0.0, 1.0)
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "count one solve per halving of [0, 1], no more and no fewer.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

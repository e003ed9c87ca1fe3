"""Check of rm-ex-count (notebooks/roadmap.ipynb): count(N, M), the scalar constraints of each key of (25)."""

OK_FORMAT = True

#: cvxpy's count of each key of (25) (the library's "E~" left out), around the straight-line start.
_SETUP = """>>> import ueejam
>>> from ueejam.subproblem import ExpansionPoint, build
>>> def cvxpy_counts(case, dt):
...     s = ueejam.paper_case(case, dt=dt)
...     start = ueejam.straight_line(s)
...     sp = build(s, ExpansionPoint.at(s, start.q, start.v), "ee")
...     return s, {k: sum(c.size for c in g) for k, g in sp.constraints.items() if k != "E~"}
>>> def wrong_keys(case, dt):
...     s, counted = cvxpy_counts(case, dt)
...     mine = count(s.N, s.M)
...     return {k: (mine.get(k), counted.get(k)) for k in set(mine) | set(counted) if mine.get(k) != counted.get(k)}
"""

test = {
    "name": "rm-ex-count",
    "points": 2,
    "suites": [
        {
            "type": "doctest",
            "scored": True,
            "setup": "",
            "teardown": "",
            "cases": [
                {
                    "code": _SETUP + ">>> wrong_keys(4, 0.5)   # {key: (yours, cvxpy's)} where they differ\n{}\n",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "count(N, M) must give, for each key of (25) in the list above, "
                    "its number of scalar constraints: the keys shown are (yours, cvxpy's)",
                },
                {
                    "code": _SETUP + ">>> wrong_keys(1, 2.0)\n{}\n>>> wrong_keys(3, 1.0)\n{}\n",
                    "hidden": True,
                    "locked": False,
                },
            ],
        }
    ],
}

# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# the reference: the over-the-source flight of the page's scenario s at 0.5 s and 1 s
_SETUP = """>>> import ueejam
>>> _m = {}
>>> for _dt in (0.5, 1.0):
...     _s = s.replace(dt=_dt)
...     _t = ueejam.over_source(_s)
...     _m[_dt] = ueejam.evaluate(_s, _t.q, _t.v, _t.a)
"""

test = {
    "name": "sm-ex-dt",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> bool(abs(float(ratio_table1) / (_m[0.5].table1_energy_efficiency / _m[1.0].table1_energy_efficiency) - 1) < 1e-6)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "ratio_table1 is not Table I's EE (metrics.table1_energy_efficiency) of the over-the-source "
                        "flight at 0.5 s divided by that at 1 s: evaluate each flight in its own scenario, s.replace(dt=...)."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> bool(abs(float(ratio_physical) / (_m[0.5].energy_efficiency / _m[1.0].energy_efficiency) - 1) < 1e-6)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": "ratio_physical is not the physical EE (metrics.energy_efficiency) at 0.5 s over that at 1 s.",
                },
                {
                    "code": """>>> bool(abs(float(ratio_table1) - 2) < 0.05 and abs(float(ratio_physical) - 1) < 0.05)
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "halving d_t should about double Table I's EE and leave the physical one about unchanged.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

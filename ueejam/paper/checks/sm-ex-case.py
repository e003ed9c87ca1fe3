# ruff: noqa: E501  (a doctest line of a check is one prompt: breaking it would change the test)
OK_FORMAT = True

# the reference, from the page's s and exercise_case
_SETUP = """>>> import numpy as np
>>> import ueejam
>>> from ueejam import model
>>> _above = np.array([s.source])
>>> _s4 = ueejam.paper_case(exercise_case)
>>> _drop = float(10 * np.log10(model.sinr(s, _above)[0] / model.sinr(_s4, _above)[0]))
>>> _power = _s4.jammer_powers / (np.sum((_s4.jammer_array - np.array(_s4.source)) ** 2, axis=1) + _s4.H**2)
"""

test = {
    "name": "sm-ex-case",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": _SETUP
                    + """>>> bool(abs(float(sinr_drop_db) - _drop) < 0.01)
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "sinr_drop_db is not the SINR right above the source in this case minus the SINR there in "
                        "case exercise_case, in dB (10 log10 of the ratio of the two SINRs, model.sinr)."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> int(worst_jammer) == int(np.argmax(_power)) + 1
True""",
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "worst_jammer is not the jammer whose received power P_m beta0 / (||q_s - q_m||^2 + H^2) above "
                        "the source is the largest (numbered from 1)."
                    ),
                },
                {
                    "code": _SETUP
                    + """>>> bool(float(sinr_drop_db) > 0) == bool(_drop > 0) and 1 <= int(worst_jammer) <= _s4.M
True""",
                    "hidden": True,
                    "locked": False,
                    "failure_message": "the drop is this case's SINR minus the other's (positive when the other is worse), and jammers count from 1.",
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

"""Check of exercise los-ex-footnote: run by grader.check("los-ex-footnote") on its page."""

OK_FORMAT = True

test = {
    "name": "los-ex-footnote",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_los_r95, numbers.Real) and not isinstance(answer_los_r95,"
                        " bool) and math.isfinite(answer_los_r95))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_los_r95 must be a number (a distance in m); replace the ... of the skeleton by"
                        " your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam import channel\n"
                        ">>> _e = channel.CHANNELS['al-hourani-suburban']\n"
                        ">>> _t = _e.a - np.log((1 / 0.95 - 1) / _e.a) / _e.b\n"
                        ">>> _r95 = 100.0 / np.tan(np.radians(_t))\n"
                        ">>> bool(abs(answer_los_r95 - _r95) <= 5.0)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_los_r95 is more than 5 m from the distance at which the suburban P_LoS of"
                        " ueejam.channel.CHANNELS is 95 % at H = 100 m; check that theta is in degrees and"
                        " that the distance is H / tan(theta), not H tan(theta)"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam import channel\n"
                        ">>> _e = channel.CHANNELS['al-hourani-suburban']\n"
                        ">>> _t = _e.a - np.log((1 / 0.95 - 1) / _e.a) / _e.b\n"
                        ">>> _r95 = 100.0 / np.tan(np.radians(_t))\n"
                        ">>> bool(abs(float(channel.los_probability('al-hourani-suburban', answer_los_r95**2,"
                        " 100.0)) - 0.95) <= 1e-4)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("at answer_los_r95 the suburban LoS probability is not 95 % to 1e-4"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

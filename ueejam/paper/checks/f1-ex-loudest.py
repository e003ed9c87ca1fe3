"""Check of exercise f1-ex-loudest: run by grader.check("f1-ex-loudest") on its page."""

OK_FORMAT = True

test = {
    "name": "f1-ex-loudest",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_f1_loudest, numbers.Real) and not"
                        " isinstance(answer_f1_loudest, bool) and math.isfinite(answer_f1_loudest))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f1_loudest must be a number (the jammer's number); replace the ... of the"
                        " skeleton by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam.model import channel_gain\n"
                        ">>> _jam = s.jammer_powers * channel_gain(s, np.array([s.source]), s.jammer_array)[0]\n"
                        ">>> bool(int(answer_f1_loudest) == int(np.argmax(_jam)) + 1)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f1_loudest is not the jammer with the largest received power P_m beta_0 /"
                        " ||q_u - q_m||^2 right above s; jammers are numbered from 1, in the order of the"
                        " table above"
                    ),
                },
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_f1_share, numbers.Real) and not"
                        " isinstance(answer_f1_share, bool) and math.isfinite(answer_f1_share))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f1_share must be a number (a percentage); replace the ... of the skeleton by"
                        " your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam.model import channel_gain\n"
                        ">>> _jam = s.jammer_powers * channel_gain(s, np.array([s.source]), s.jammer_array)[0]\n"
                        ">>> bool(abs(answer_f1_share - 100 * _jam.max() / _jam.sum()) <= 1.0)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f1_share is more than 1 percentage point from the loudest jammer's share of"
                        " the total received jamming power right above s (give it in %, not as a fraction)"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam.model import channel_gain\n"
                        ">>> _jam = s.jammer_powers * channel_gain(s, np.array([s.source]), s.jammer_array)[0]\n"
                        ">>> bool(abs(answer_f1_share - 100 * _jam.max() / _jam.sum()) <= 0.05)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the share is not right to 0.05 percentage points"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

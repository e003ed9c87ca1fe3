"""Check of exercise rb-ex-static: run by grader.check("rb-ex-static") on its page."""

OK_FORMAT = True

test = {
    "name": "rb-ex-static",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import math, numbers\n"
                        ">>> bool(isinstance(answer_rb_static, numbers.Real) and not"
                        " isinstance(answer_rb_static, bool) and math.isfinite(answer_rb_static))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_rb_static must be a number (an EE in Table I's kbit/J); replace the ... of the"
                        " skeleton by your answer"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam.robust import table1_placement_efficiency\n"
                        ">>> _t = np.linspace(0, 2 * np.pi, 73)[:-1]\n"
                        ">>> _ring = mc_radius * np.column_stack([np.cos(_t), np.sin(_t)])\n"
                        ">>> _idx = np.stack(np.meshgrid(*([np.arange(72)] * base.M), indexing='ij'),"
                        " axis=-1).reshape(-1, base.M)\n"
                        ">>> _P = base.jammer_array[None] + _ring[_idx]\n"
                        ">>> _min = float(table1_placement_efficiency(s_mc, robust_mc.q, robust_mc.v, robust_mc.a,"
                        " _P).min())\n"
                        ">>> bool(abs(answer_rb_static - _min) <= 1e-4)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_rb_static is not the least EE of robust_mc over every placement of the jammers"
                        " on the edges of their disks at 72 angles each (0, 5, ..., 355 degrees from the"
                        " listed positions), evaluated with table1_placement_efficiency(s_mc, robust_mc.q,"
                        " robust_mc.v, robust_mc.a, placements)"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np\n"
                        ">>> from ueejam.robust import table1_placement_efficiency\n"
                        ">>> _t = np.linspace(0, 2 * np.pi, 73)[:-1]\n"
                        ">>> _ring = mc_radius * np.column_stack([np.cos(_t), np.sin(_t)])\n"
                        ">>> _idx = np.stack(np.meshgrid(*([np.arange(72)] * base.M), indexing='ij'),"
                        " axis=-1).reshape(-1, base.M)\n"
                        ">>> _P = base.jammer_array[None] + _ring[_idx]\n"
                        ">>> _min = float(table1_placement_efficiency(s_mc, robust_mc.q, robust_mc.v, robust_mc.a,"
                        " _P).min())\n"
                        ">>> bool(abs(answer_rb_static - _min) <= 1e-7)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("the least EE is not right to 1e-7"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

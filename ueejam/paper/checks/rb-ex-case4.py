"""Check of exercise rb-ex-case4: run by grader.check("rb-ex-case4") on its page."""

OK_FORMAT = True

test = {
    "name": "rb-ex-case4",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _pair = lambda sc, **kw: (cache.solve(sc, 'max-ee', **kw), cache.solve(sc,"
                        " 'max-ee', robust=False, **kw))\n"
                        ">>> _listed = lambda x: x.metrics.table1_energy_efficiency\n"
                        ">>> _worst = lambda sc, x: ueejam.evaluate_worst_case(sc, x.q, x.v,"
                        " x.a).table1_energy_efficiency\n"
                        ">>> _pg = lambda sc, rob, pap: (100 * (1 - _listed(rob) / _listed(pap)), 100 *"
                        " (_worst(sc, rob) / _worst(sc, pap) - 1))\n"
                        ">>> _s4 = ueejam.paper_case(exercise_case, dt=exercise_dt, jammer_radius=mc_radius)\n"
                        ">>> _p, _g = _pg(_s4, *_pair(_s4))\n"
                        ">>> bool(isinstance(answer_rb_case4, dict) and all(isinstance(answer_rb_case4.get(k),"
                        " (int, float)) for k in ('price', 'gain')))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_rb_case4 must be a dict with a number for 'price' and for 'gain'; replace"
                        " every ... by a number"
                    ),
                },
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _pair = lambda sc, **kw: (cache.solve(sc, 'max-ee', **kw), cache.solve(sc,"
                        " 'max-ee', robust=False, **kw))\n"
                        ">>> _listed = lambda x: x.metrics.table1_energy_efficiency\n"
                        ">>> _worst = lambda sc, x: ueejam.evaluate_worst_case(sc, x.q, x.v,"
                        " x.a).table1_energy_efficiency\n"
                        ">>> _pg = lambda sc, rob, pap: (100 * (1 - _listed(rob) / _listed(pap)), 100 *"
                        " (_worst(sc, rob) / _worst(sc, pap) - 1))\n"
                        ">>> _s4 = ueejam.paper_case(exercise_case, dt=exercise_dt, jammer_radius=mc_radius)\n"
                        ">>> _p, _g = _pg(_s4, *_pair(_s4))\n"
                        ">>> bool(abs(answer_rb_case4['price'] - _p) <= 0.001 and abs(answer_rb_case4['gain']"
                        " - _g) <= 0.001)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "the price must be 100 (1 - EE of the robust design / EE of the design for the listed"
                        " positions), both at the listed positions, and the gain 100 (worst-case EE of the"
                        " robust design / that of the other - 1), for case exercise_case with r = mc_radius"
                        " and exercise_dt slots (cache.solve(..., robust=False) for the other design)"
                    ),
                },
                {
                    "code": (
                        ">>> import ueejam\n"
                        ">>> _pair = lambda sc, **kw: (cache.solve(sc, 'max-ee', **kw), cache.solve(sc,"
                        " 'max-ee', robust=False, **kw))\n"
                        ">>> _listed = lambda x: x.metrics.table1_energy_efficiency\n"
                        ">>> _worst = lambda sc, x: ueejam.evaluate_worst_case(sc, x.q, x.v,"
                        " x.a).table1_energy_efficiency\n"
                        ">>> _pg = lambda sc, rob, pap: (100 * (1 - _listed(rob) / _listed(pap)), 100 *"
                        " (_worst(sc, rob) / _worst(sc, pap) - 1))\n"
                        ">>> _s4 = ueejam.paper_case(exercise_case, dt=exercise_dt, jammer_radius=mc_radius)\n"
                        ">>> _p, _g = _pg(_s4, *_pair(_s4))\n"
                        ">>> bool(abs(answer_rb_case4['price'] - _p) <= 1e-6 and abs(answer_rb_case4['gain'] -"
                        " _g) <= 1e-6)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("price or gain not right to 1e-6 percentage points"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

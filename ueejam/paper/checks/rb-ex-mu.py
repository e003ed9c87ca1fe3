"""Check of exercise rb-ex-mu: run by grader.check("rb-ex-mu") on its page."""

OK_FORMAT = True

test = {
    "name": "rb-ex-mu",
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
                        ">>> _s = base.replace(dt=exercise_dt, jammer_radius=mc_radius)\n"
                        ">>> _loose, _tight = _pg(_s, *_pair(_s)), _pg(_s, *_pair(_s, mu=exercise_mu))\n"
                        ">>> _want = {'price': [_loose[0], _tight[0]], 'gain': [_loose[1], _tight[1]]}\n"
                        ">>> bool(isinstance(answer_rb_mu, dict) and all(len(answer_rb_mu.get(k, ())) == 2 and"
                        " all(isinstance(x, (int, float)) for x in answer_rb_mu[k]) for k in ('gain',"
                        " 'price')))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_rb_mu must be a dict with two numbers each for 'gain' and 'price' (with mu ="
                        " 1e-3 first, then the tighter mu); replace every ... by a number"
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
                        ">>> _s = base.replace(dt=exercise_dt, jammer_radius=mc_radius)\n"
                        ">>> _loose, _tight = _pg(_s, *_pair(_s)), _pg(_s, *_pair(_s, mu=exercise_mu))\n"
                        ">>> _want = {'price': [_loose[0], _tight[0]], 'gain': [_loose[1], _tight[1]]}\n"
                        ">>> bool(all(abs(answer_rb_mu[k][j] - _want[k][j]) <= 0.001 for k in _want for j in"
                        " (0, 1)))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "some gain or price is not right to 0.001 percentage points: case 3 (base) with r ="
                        " mc_radius and exercise_dt slots, solved with the default mu and with mu ="
                        " exercise_mu, price and gain as in the table of the price section"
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
                        ">>> _s = base.replace(dt=exercise_dt, jammer_radius=mc_radius)\n"
                        ">>> _loose, _tight = _pg(_s, *_pair(_s)), _pg(_s, *_pair(_s, mu=exercise_mu))\n"
                        ">>> _want = {'price': [_loose[0], _tight[0]], 'gain': [_loose[1], _tight[1]]}\n"
                        ">>> bool(all(abs(answer_rb_mu[k][j] - _want[k][j]) <= 1e-6 for k in _want for j in"
                        " (0, 1)))\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("some value not right to 1e-6 percentage points"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

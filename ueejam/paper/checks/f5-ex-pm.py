"""Check of exercise f5-ex-pm: run by grader.check("f5-ex-pm") on its page."""

OK_FORMAT = True

test = {
    "name": "f5-ex-pm",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import numpy as np, ueejam\n"
                        ">>> from ueejam.cache import ResultCache\n"
                        ">>> _cache = ResultCache()\n"
                        ">>> _jam = {M: ueejam.random_jammers(M, np.random.default_rng((seed, M, 0))) for M in"
                        " (1, 3)}\n"
                        ">>> _s = {(M, f): ueejam.Scenario(T=100.0, dt=2.0, jammers=_jam[M]) for M in (1, 3)"
                        " for f in (1, 2)}\n"
                        ">>> _s = {(M, f): sc.replace(P_m=f * sc.P_m) for (M, f), sc in _s.items()}\n"
                        ">>> _ee = {(a, M, f): _cache.solve(sc, a).metrics.table1_energy_efficiency for (M,"
                        " f), sc in _s.items() for a in ('max-ee', 'max-ee-no-jamming')}\n"
                        ">>> _drop = {a: [100 * (1 - _ee[(a, M, 2)] / _ee[(a, M, 1)]) for M in (1, 3)] for a"
                        " in ('max-ee', 'max-ee-no-jamming')}\n"
                        ">>> bool(isinstance(answer_f5_pm, dict) and set(answer_f5_pm) == {'max-ee',"
                        " 'max-ee-no-jamming'} and all(len(v) == 2 and all(isinstance(x, (int, float)) for x"
                        " in v) for v in answer_f5_pm.values()))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "answer_f5_pm must be a dict with the keys 'max-ee' and 'max-ee-no-jamming', each a"
                        " list of two numbers (the EE lost in %, with one jammer and with three); replace"
                        " every ... by a number"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np, ueejam\n"
                        ">>> from ueejam.cache import ResultCache\n"
                        ">>> _cache = ResultCache()\n"
                        ">>> _jam = {M: ueejam.random_jammers(M, np.random.default_rng((seed, M, 0))) for M in"
                        " (1, 3)}\n"
                        ">>> _s = {(M, f): ueejam.Scenario(T=100.0, dt=2.0, jammers=_jam[M]) for M in (1, 3)"
                        " for f in (1, 2)}\n"
                        ">>> _s = {(M, f): sc.replace(P_m=f * sc.P_m) for (M, f), sc in _s.items()}\n"
                        ">>> _ee = {(a, M, f): _cache.solve(sc, a).metrics.table1_energy_efficiency for (M,"
                        " f), sc in _s.items() for a in ('max-ee', 'max-ee-no-jamming')}\n"
                        ">>> _drop = {a: [100 * (1 - _ee[(a, M, 2)] / _ee[(a, M, 1)]) for M in (1, 3)] for a"
                        " in ('max-ee', 'max-ee-no-jamming')}\n"
                        ">>> bool(all(abs(answer_f5_pm[a][j] - _drop[a][j]) <= 0.1 for a in _drop for j in (0,"
                        " 1)))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "some loss is not right to 0.1 percentage points: for each design and M, solve"
                        " placement 0 (numpy.random.default_rng((seed, M, 0))) with T = 100 s and 2 s slots,"
                        " then the same with every P_m doubled, and give 100 (1 - EE with 2 P_m / EE with P_m)"
                        " in Table I's kbit/J"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np, ueejam\n"
                        ">>> from ueejam.cache import ResultCache\n"
                        ">>> _cache = ResultCache()\n"
                        ">>> _jam = {M: ueejam.random_jammers(M, np.random.default_rng((seed, M, 0))) for M in"
                        " (1, 3)}\n"
                        ">>> _s = {(M, f): ueejam.Scenario(T=100.0, dt=2.0, jammers=_jam[M]) for M in (1, 3)"
                        " for f in (1, 2)}\n"
                        ">>> _s = {(M, f): sc.replace(P_m=f * sc.P_m) for (M, f), sc in _s.items()}\n"
                        ">>> _ee = {(a, M, f): _cache.solve(sc, a).metrics.table1_energy_efficiency for (M,"
                        " f), sc in _s.items() for a in ('max-ee', 'max-ee-no-jamming')}\n"
                        ">>> _drop = {a: [100 * (1 - _ee[(a, M, 2)] / _ee[(a, M, 1)]) for M in (1, 3)] for a"
                        " in ('max-ee', 'max-ee-no-jamming')}\n"
                        ">>> bool(all(abs(answer_f5_pm[a][j] - _drop[a][j]) <= 1e-3 for a in _drop for j in"
                        " (0, 1)))\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": ("some loss is not right to 1e-3 percentage points"),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

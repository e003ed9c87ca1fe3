"""Check of exercise rw-ex-bound: run by grader.check("rw-ex-bound") on its page."""

OK_FORMAT = True

test = {
    "name": "rw-ex-bound",
    "points": 1,
    "suites": [
        {
            "cases": [
                {
                    "code": (
                        ">>> import numpy as np, cvxpy as cp\n"
                        ">>> from ueejam.aircraft import slack_bound, induced_slack\n"
                        ">>> _rng = np.random.default_rng(3)\n"
                        ">>> _v0 = 4.03\n"
                        ">>> _pts = [(_rng.uniform(0.1, 1.5), _rng.uniform(-20, 20, 2), _rng.uniform(0.1,"
                        " 1.5), _rng.uniform(-20, 20, 2)) for _ in range(20)]\n"
                        ">>> _err = max(abs(float(my_bound(y, v, yf, vf, _v0)) - slack_bound(y, v[None], [yf],"
                        " vf[None], _v0)[0]) for y, v, yf, vf in _pts)\n"
                        ">>> bool(callable(my_bound) and _err <= 1e-9)\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "my_bound(y, v, y_f, v_f, v0) does not agree with ueejam.aircraft.slack_bound at"
                        " random points: it must return (y_f)^2 + 2 y_f (y - y_f) + (||v_f||^2 + 2 v_f . (v -"
                        " v_f)) / v0^2"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np, cvxpy as cp\n"
                        ">>> from ueejam.aircraft import slack_bound, induced_slack\n"
                        ">>> _rng = np.random.default_rng(3)\n"
                        ">>> _v0 = 4.03\n"
                        ">>> _pts = [(_rng.uniform(0.1, 1.5), _rng.uniform(-20, 20, 2), _rng.uniform(0.1,"
                        " 1.5), _rng.uniform(-20, 20, 2)) for _ in range(20)]\n"
                        ">>> _err = max(abs(float(my_bound(y, v, yf, vf, _v0)) - slack_bound(y, v[None], [yf],"
                        " vf[None], _v0)[0]) for y, v, yf, vf in _pts)\n"
                        ">>> bool(isinstance(my_bound(cp.Variable(pos=True), cp.Variable(2), 0.5,"
                        " np.array([10.0, 0.0]), _v0), cp.Expression))\n"
                        "True"
                    ),
                    "hidden": False,
                    "locked": False,
                    "failure_message": (
                        "my_bound does not return a cvxpy expression when y and v are cvxpy variables: write"
                        " the inner products with @, not with numpy functions"
                    ),
                },
                {
                    "code": (
                        ">>> import numpy as np, cvxpy as cp\n"
                        ">>> from ueejam.aircraft import slack_bound, induced_slack\n"
                        ">>> _rng = np.random.default_rng(3)\n"
                        ">>> _v0 = 4.03\n"
                        ">>> _pts = [(_rng.uniform(0.1, 1.5), _rng.uniform(-20, 20, 2), _rng.uniform(0.1,"
                        " 1.5), _rng.uniform(-20, 20, 2)) for _ in range(20)]\n"
                        ">>> _err = max(abs(float(my_bound(y, v, yf, vf, _v0)) - slack_bound(y, v[None], [yf],"
                        " vf[None], _v0)[0]) for y, v, yf, vf in _pts)\n"
                        ">>> _y, _v = cp.Variable(pos=True), cp.Variable(2)\n"
                        ">>> _yf = float(induced_slack(10.0, _v0))\n"
                        ">>> _pb = cp.Problem(cp.Minimize(_y), [cp.power(_y, -2) <= my_bound(_y, _v, _yf,"
                        " np.array([10.0, 0.0]), _v0), _v == np.array([12.0, 0.0])])\n"
                        ">>> _ = _pb.solve(solver='CLARABEL')\n"
                        ">>> bool(_pb.status == 'optimal' and float(induced_slack(12.0, _v0)) - 1e-6 <="
                        " _y.value <= 0.35)\n"
                        "True"
                    ),
                    "hidden": True,
                    "locked": False,
                    "failure_message": (
                        "the least y at 12 m/s around 10 m/s with my_bound is not the upper bound of y(12) it should be"
                    ),
                },
            ],
            "scored": True,
            "setup": "",
            "teardown": "",
            "type": "doctest",
        }
    ],
}

"""The checks of the reproduction and extension pages' exercises accept a right answer and reject a wrong one.

Each check (ueejam/paper/checks/<label>.py) runs, hidden cases included, in a small namespace that stands
for the page's: the names the check reads from the page, computed cheaply here (coarse slots where a
check would re-solve), and the student's answer. No notebook runs.
"""

from __future__ import annotations

import numpy as np
import pytest

import ueejam
from ueejam.paper import exercises


def passes(label: str, namespace: dict) -> bool:
    """Whether every case of `label`'s check passes in (a copy of) `namespace`."""
    return exercises.run_check(label, dict(namespace)).passed_all


def assert_right_and_wrong(label: str, page: dict, right: dict, *wrongs: dict) -> None:
    """The check passes with the right answers and fails with each wrong variant (answers replaced)."""
    assert passes(label, page | right), exercises.run_check(label, page | right).summary()
    for wrong in wrongs:
        assert not passes(label, page | right | wrong), f"{label} accepts the wrong answer {wrong}"


def test_f1_ex_loudest():
    from ueejam.model import channel_gain

    s = ueejam.paper_case(4)
    jam = s.jammer_powers * channel_gain(s, np.array([s.source]), s.jammer_array)[0]
    right = {"answer_f1_loudest": int(np.argmax(jam)) + 1, "answer_f1_share": 100 * jam.max() / jam.sum()}
    assert_right_and_wrong(
        "f1-ex-loudest",
        {"s": s},
        right,
        {"answer_f1_loudest": 1},
        {"answer_f1_share": jam.max() / jam.sum()},  # a fraction, not %
        {"answer_f1_share": ...},  # the skeleton left as it is
    )


def test_f1_ex_line():
    from ueejam.model import rate

    s1 = ueejam.paper_case(1)
    line = ueejam.straight_line(s1)
    R = rate(s1, line.q)
    right = {"answer_f1_lo_x": line.q[np.argmin(R), 0], "answer_f1_hi_x": line.q[np.argmax(R), 0]}
    assert_right_and_wrong("f1-ex-line", {}, right, {"answer_f1_lo_x": 500.0}, {"answer_f1_hi_x": 0.0})


def test_los_ex_footnote():
    from ueejam import channel

    e = channel.CHANNELS["al-hourani-suburban"]
    theta = e.a - np.log((1 / 0.95 - 1) / e.a) / e.b
    r95 = 100.0 / np.tan(np.radians(theta))
    assert_right_and_wrong(
        "los-ex-footnote",
        {},
        {"answer_los_r95": r95},
        {"answer_los_r95": 100.0 * np.tan(np.radians(theta))},  # H tan(theta): the height's formula upside down
        {"answer_los_r95": 100.0 / np.tan(theta)},  # theta taken in radians
    )


def test_f23_ex_legs():
    s1 = ueejam.paper_case(1)
    gap = np.hypot(*np.subtract(s1.source, s1.start)) - 100.0
    right = {"answer_f23_legs": gap / (s1.v_max + s1.a_max * s1.dt / 2)}
    # the distance over v_max alone, the bound the page used to give
    assert_right_and_wrong("f23-ex-legs", {}, right, {"answer_f23_legs": gap / s1.v_max})


def test_f23_ex_T(tmp_path):
    from ueejam.analysis import describe
    from ueejam.cache import ResultCache

    cache = ResultCache(tmp_path)
    s = ueejam.paper_case(1, T=250.0, dt=2.0)
    sol = cache.solve(s, "max-throughput")
    solved = describe(s, sol.q, sol.v)["time_near_s"]
    page = {"cache": cache, "values": {"thr_arrive_1": 14.0, "thr_leave_gap_1": 14.0}}  # the page's legs
    right = {"answer_f23_T_predicted": 222.0, "answer_f23_T_solved": solved}
    assert_right_and_wrong(
        "f23-ex-T",
        page,
        right,
        {"answer_f23_T_predicted": 250.0 - 14.0},  # one leg left out
        {"answer_f23_T_solved": solved + 2.0},
    )


@pytest.fixture(scope="module")
def coarse_max_ee(tmp_path_factory):
    """Max-EE designs of Table I's cases 3 and 4 on 4 s slots, as the page's `solutions` (by algorithm, case)."""
    from ueejam.cache import ResultCache

    cache = ResultCache(tmp_path_factory.mktemp("cache"))
    return {("max-ee", k): cache.solve(ueejam.paper_case(k, dt=4.0), "max-ee") for k in (3, 4)}


def test_f4_ex_swap(coarse_max_ee):
    d3, d4 = coarse_max_ee[("max-ee", 3)], coarse_max_ee[("max-ee", 4)]
    ee_3_in_4 = ueejam.evaluate(d4.scenario, d3.q, d3.v, d3.a).table1_energy_efficiency
    share = 100 * ee_3_in_4 / d4.metrics.table1_energy_efficiency
    ee_3_in_3 = d3.metrics.table1_energy_efficiency  # case 3's design in its own case
    assert_right_and_wrong(
        "f4-ex-swap",
        {"solutions": coarse_max_ee},
        {"answer_f4_share": share},
        {"answer_f4_share": 100 * ee_3_in_3 / d4.metrics.table1_energy_efficiency},
        {"answer_f4_share": share / 100},
    )


def test_f4_ex_third(coarse_max_ee):
    d3, d4 = coarse_max_ee[("max-ee", 3)], coarse_max_ee[("max-ee", 4)]
    ee_4_in_3 = ueejam.evaluate(d3.scenario, d4.q, d4.v, d4.a).table1_energy_efficiency
    cost = 100 * (1 - d4.metrics.table1_energy_efficiency / ee_4_in_3)
    assert_right_and_wrong(
        "f4-ex-third",
        {"solutions": coarse_max_ee},
        {"answer_f4_cost": cost},
        {"answer_f4_cost": 100 * (ee_4_in_3 / d4.metrics.table1_energy_efficiency - 1)},  # relative to the wrong EE
        {"answer_f4_cost": 100 * (1 - d4.metrics.table1_energy_efficiency / d3.metrics.table1_energy_efficiency)},
    )


def test_t1_ex_start():
    starts = {("max-ee", 1): "loiter-ccw", ("max-ee", 2): "straight", ("max-ee", 3): "straight"}
    starts |= {("max-ee", 4): "over-source", ("max-throughput", 1): "straight", ("max-ee-no-jamming", 1): "straight"}
    rows = [{"algorithm": a, "case": k, "start": st} for (a, k), st in starts.items()]
    assert_right_and_wrong(
        "t1-ex-start",
        {"rows": rows},
        {"answer_t1_straight": 2},
        {"answer_t1_straight": 4},  # every run started from the straight line counted, the benchmarks' too
        {"answer_t1_straight": 2.5},
    )


def test_t1_ex_mu(tmp_path):
    from ueejam.cache import ResultCache

    cache = ResultCache(tmp_path)
    s = ueejam.paper_case(1, dt=2.0)
    loose, tight = (cache.solve(s, "max-ee", mu=mu).metrics.table1_energy_efficiency for mu in (1e-3, 1e-4))
    rise = 100 * (tight / loose - 1)
    assert_right_and_wrong(
        "t1-ex-mu",
        {"cache": cache},
        {"answer_t1_mu_rise": rise},
        {"answer_t1_mu_rise": rise / 100},  # a fraction, not %
        {"answer_t1_mu_rise": 100 * (loose / tight - 1)},  # the wrong way round
    )


def test_f5_ex_pm(tmp_path, monkeypatch):
    from ueejam.cache import ResultCache

    monkeypatch.setenv("UEEJAM_CACHE_DIR", str(tmp_path))  # the check's own ResultCache()
    cache, seed = ResultCache(), 2021
    drop = {}
    for alg in ("max-ee", "max-ee-no-jamming"):
        drop[alg] = []
        for M in (1, 3):
            s = ueejam.Scenario(T=100.0, dt=2.0, jammers=ueejam.random_jammers(M, np.random.default_rng((seed, M, 0))))
            ee = [cache.solve(s.replace(P_m=f * s.P_m), alg).metrics.table1_energy_efficiency for f in (1, 2)]
            drop[alg].append(100 * (1 - ee[1] / ee[0]))
    right = {"answer_f5_pm": drop}
    assert_right_and_wrong(
        "f5-ex-pm",
        {"seed": seed},
        right,
        {"answer_f5_pm": {alg: [50.0, 50.0] for alg in drop}},  # "halves": the guess, not the computation
        {"answer_f5_pm": {"max-ee": drop["max-ee"], "max-ee-no-jamming": [..., ...]}},
    )


def test_f5_ex_spread():
    x = np.array([1.0, 2.0, 3.0])
    stats = {
        ("a", "max-ee"): (x, np.array([6.0, 5.0, 4.0]), np.array([0.3, 0.4, 0.6])),
        ("a", "max-ee-no-jamming"): (x, np.array([5.0, 4.0, 3.0]), np.array([0.3, 0.4, 0.9])),
        ("a", "max-throughput"): (x, np.array([1.5, 1.2, 1.0]), np.array([0.1, 0.1, 0.1])),
    }
    right = {"answer_f5_spread": {"max-ee": 15.0, "max-ee-no-jamming": 30.0, "max-throughput": 10.0}}
    assert_right_and_wrong(
        "f5-ex-spread",
        {"stats": stats},
        right,
        {"answer_f5_spread": {"max-ee": 0.15, "max-ee-no-jamming": 0.30, "max-throughput": 0.10}},  # not in %
        {"answer_f5_spread": {"max-ee": 7.5, "max-ee-no-jamming": 10.0, "max-throughput": 100 / 15}},  # M = 1
    )


def test_lo_ex_rank():
    ee0, ee = [1.0, 2.0, 3.0, 4.0], [1.5, 1.0, 3.5, 3.6]  # pairs (0, 1) and nothing else swap
    table = [{"start": f"s{i}", "ee0": a, "ee": b} for i, (a, b) in enumerate(zip(ee0, ee))]
    assert_right_and_wrong(
        "lo-ex-rank",
        {"table": table},
        {"answer_lo_swapped": 1},
        {"answer_lo_swapped": 5},  # the pairs that keep their order
        {"answer_lo_swapped": 2},  # each pair counted both ways
    )


def page_function(page: str, name: str):
    """The function `name` defined in a code cell of notebook `page`, compiled alone (the cell is not run)."""
    import ast

    import nbformat
    from notebook_support import NOTEBOOKS

    for cell in nbformat.read(NOTEBOOKS / f"{page}.ipynb", as_version=4).cells:
        if cell.cell_type == "code" and f"def {name}(" in cell.source:
            tree = ast.parse(cell.source)
            node = next(n for n in tree.body if isinstance(n, ast.FunctionDef) and n.name == name)
            namespace = {}
            exec(compile(ast.Module([node], []), page, "exec"), cell_globals(cell.source), namespace)
            return namespace[name]
    raise LookupError(f"{page} defines no {name}")


def cell_globals(source: str) -> dict:
    """The imports of a cell, run: what its functions need."""
    import ast

    tree = ast.parse(source)
    imports = [n for n in tree.body if isinstance(n, ast.Import | ast.ImportFrom)]
    namespace: dict = {}
    exec(compile(ast.Module(imports, []), "imports", "exec"), namespace)
    return namespace


def test_lo_ex_seed(tmp_path):
    from ueejam.cache import ResultCache

    random_start = page_function("local-optima", "random_start")
    options = dict(strategy="merged", guarantee=False)
    cache = ResultCache(tmp_path)
    page = {"random_start": random_start, "case": 1, "seed": 7, "waypoints": 4, "OPTIONS": options, "cache": cache}
    s2 = ueejam.paper_case(1, dt=2.0)  # the page's case 2 would do as well; case 1 is smaller
    ee = [
        cache.solve(s2, "max-ee", start=random_start(s2, k, 4), **options).metrics.table1_energy_efficiency
        for k in (7, 8)
    ]
    gap = 100 * abs(ee[1] / ee[0] - 1)
    assert_right_and_wrong(
        "lo-ex-seed",
        page,
        {"answer_lo_seed_gap": gap},
        {"answer_lo_seed_gap": gap / 100},  # a fraction, not %
        {"answer_lo_seed_gap": 100 * abs(ee[0] / ee[1] - 1)},  # relative to the other seed
    )


def test_rb_ex_convex():
    def my_f(p, q_m, r):
        return np.maximum(np.linalg.norm(p - q_m, axis=-1) - r, 0.0) ** 2

    def no_positive_part(p, q_m, r):  # (||p - q_m|| - r)^2: not 0 inside the disk
        return (np.linalg.norm(p - q_m, axis=-1) - r) ** 2

    assert_right_and_wrong(
        "rb-ex-convex",
        {},
        {"my_f": my_f, "answer_rb_violation": 0.0},
        {"my_f": no_positive_part},
        {"answer_rb_violation": 12.5},
    )


@pytest.fixture(scope="module")
def robust_page(tmp_path_factory):
    """The robust page's names the checks read, on 4 s slots."""
    from ueejam.cache import ResultCache

    cache = ResultCache(tmp_path_factory.mktemp("cache"))
    base = ueejam.paper_case(3, dt=4.0)
    s_mc = base.replace(jammer_radius=100.0)
    page = dict(base=base, mc_radius=100.0, s_mc=s_mc, robust_mc=cache.solve(s_mc, "max-ee"), cache=cache)
    return page | dict(exercise_case=4, exercise_dt=4.0, exercise_mu=1e-4)


def price_gain(scenario, cache, **kw):
    """Price and worst-case gain (%) of the robust design against the one for the listed positions."""
    rob, pap = cache.solve(scenario, "max-ee", **kw), cache.solve(scenario, "max-ee", robust=False, **kw)
    worst = [ueejam.evaluate_worst_case(scenario, x.q, x.v, x.a).table1_energy_efficiency for x in (rob, pap)]
    return (
        100 * (1 - rob.metrics.table1_energy_efficiency / pap.metrics.table1_energy_efficiency),
        100 * (worst[0] / worst[1] - 1),
    )


def test_rb_ex_static(robust_page):
    from ueejam.robust import sample_placements, table1_placement_efficiency

    p = robust_page
    t = np.linspace(0, 2 * np.pi, 73)[:-1]
    ring = 100.0 * np.column_stack([np.cos(t), np.sin(t)])
    idx = np.stack(np.meshgrid(np.arange(72), np.arange(72), indexing="ij"), axis=-1).reshape(-1, 2)
    sol = p["robust_mc"]
    ee = table1_placement_efficiency(p["s_mc"], sol.q, sol.v, sol.a, p["base"].jammer_array[None] + ring[idx])
    sampled = table1_placement_efficiency(p["s_mc"], sol.q, sol.v, sol.a, sample_placements(p["s_mc"], 200, 1)).min()
    worst = ueejam.evaluate_worst_case(p["s_mc"], sol.q, sol.v, sol.a).table1_energy_efficiency
    assert_right_and_wrong(
        "rb-ex-static", p, {"answer_rb_static": ee.min()}, {"answer_rb_static": sampled}, {"answer_rb_static": worst}
    )


def test_rb_ex_case4(robust_page):
    p = robust_page
    price, gain = price_gain(ueejam.paper_case(4, dt=4.0, jammer_radius=100.0), p["cache"])
    assert_right_and_wrong(
        "rb-ex-case4",
        p,
        {"answer_rb_case4": {"price": price, "gain": gain}},
        {"answer_rb_case4": {"price": gain, "gain": price}},  # swapped
        {"answer_rb_case4": {"price": price, "gain": ...}},
    )


def test_rb_ex_mu(robust_page):
    p = robust_page
    s = p["base"].replace(jammer_radius=100.0)
    loose, tight = price_gain(s, p["cache"]), price_gain(s, p["cache"], mu=1e-4)
    right = {"answer_rb_mu": {"price": [loose[0], tight[0]], "gain": [loose[1], tight[1]]}}
    assert_right_and_wrong(
        "rb-ex-mu",
        p,
        right,
        {"answer_rb_mu": {"price": [tight[0], loose[0]], "gain": [tight[1], loose[1]]}},  # the thresholds swapped
        {"answer_rb_mu": {"price": [loose[0], tight[0]]}},
    )


def test_rw_ex_bound():
    def my_bound(y, v, y_f, v_f, v0):
        return y_f**2 + 2 * y_f * (y - y_f) + (v_f @ v_f + 2 * v_f @ (v - v_f)) / v0**2

    def numpy_only(y, v, y_f, v_f, v0):  # right for numbers, but np.dot does not build a cvxpy expression
        return y_f**2 + 2 * y_f * (y - y_f) + (np.dot(v_f, v_f) + 2 * np.dot(v_f, np.asarray(v) - v_f)) / v0**2

    def no_velocity_term(y, v, y_f, v_f, v0):
        return y_f**2 + 2 * y_f * (y - y_f) + (v_f @ v_f) / v0**2

    right = {"my_bound": my_bound}
    assert_right_and_wrong("rw-ex-bound", {}, right, {"my_bound": numpy_only}, {"my_bound": no_velocity_term})


def test_rw_ex_hover():
    assert_right_and_wrong(
        "rw-ex-hover", {}, {"answer_rw_hover_y": 1.0}, {"answer_rw_hover_y": 0.5}, {"answer_rw_hover_y": ...}
    )


def test_rw_ex_range():

    s = ueejam.paper_case(1, aircraft="rotary-wing", dt=2.0)
    rotor = s.aircraft
    v_mr, v_me = rotor.max_range_speed(), rotor.max_endurance_speed()
    slope = float(rotor.level_power(v_mr)) / v_mr
    wrong = float(rotor.level_power(v_me)) / v_me  # at the maximum-endurance speed
    page = {"s": s, "rotor": rotor}
    assert_right_and_wrong("rw-ex-range", page, {"answer_rw_slope": slope}, {"answer_rw_slope": wrong})

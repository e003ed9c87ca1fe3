"""Beyond the paper: jammers known only within a disk (issue 11).

The worst-case distance, its first-order bound (a global under-estimator, tight and
gradient-matched at the expansion point, the paper's (22) when r = 0), the worst-case
evaluation, the robust subproblem, and the validation of ``jammer_radius``.
"""

from __future__ import annotations

import cvxpy as cp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ueejam
from ueejam import Scenario, model
from ueejam.bounds import distance_sq_lower_bound, worst_case_distance_sq_lower_bound
from ueejam.subproblem import ExpansionPoint, build

# the flight area of the paper's geometry, with room around it
coord = st.floats(min_value=-2000.0, max_value=2000.0, allow_nan=False)
radius = st.floats(min_value=0.0, max_value=800.0, allow_nan=False)
height = st.floats(min_value=1.0, max_value=500.0, allow_nan=False)


def worst(q, qm, r, H):
    """((||q - q_m|| - r)^+)^2 + H^2 for one point, written out directly."""
    return max(float(np.hypot(*(np.asarray(q) - qm))) - r, 0.0) ** 2 + H**2


def bound(q, qf, qm, r, H):
    return worst_case_distance_sq_lower_bound(
        np.array([q], dtype=float), np.array([qf], dtype=float), np.array([qm], dtype=float), H, np.array([r])
    )[0, 0]


@settings(max_examples=400, deadline=None)
@given(x=coord, y=coord, xf=coord, yf=coord, xm=coord, ym=coord, r=radius, H=height)
def test_worst_case_bound_is_a_global_under_estimator(x, y, xf, yf, xm, ym, r, H):
    true = worst((x, y), (xm, ym), r, H)
    assert bound((x, y), (xf, yf), (xm, ym), r, H) <= true + 1e-9 * true


@settings(max_examples=300, deadline=None)
@given(xf=coord, yf=coord, xm=coord, ym=coord, r=radius, H=height)
def test_worst_case_bound_is_tight_and_gradient_matched_at_the_expansion_point(xf, yf, xm, ym, r, H):
    qf, qm = np.array([xf, yf]), np.array([xm, ym])
    at_f = worst(qf, qm, r, H)
    assert bound(qf, qf, qm, r, H) == pytest.approx(at_f, rel=1e-9, abs=1e-6)
    # the bound's slope (it is affine) against central differences of the function; f is
    # continuously differentiable, with a second derivative of at most 2 (a jump at the disk's edge)
    h = 1e-3
    for e in np.eye(2):
        slope = (bound(qf + e, qf, qm, r, H) - bound(qf - e, qf, qm, r, H)) / 2
        numeric = (worst(qf + h * e, qm, r, H) - worst(qf - h * e, qm, r, H)) / (2 * h)
        assert slope == pytest.approx(numeric, rel=1e-5, abs=4 * h)


@settings(max_examples=200, deadline=None)
@given(x=coord, y=coord, xf=coord, yf=coord, xm=coord, ym=coord, H=height)
def test_with_radius_zero_it_is_eq22_plus_h2_exactly(x, y, xf, yf, xm, ym, H):
    q, qf, qm = np.array([[x, y]]), np.array([[xf, yf]]), np.array([[xm, ym]])
    assert (
        worst_case_distance_sq_lower_bound(q, qf, qm, H, np.zeros(1))[0, 0]
        == distance_sq_lower_bound(q, qf, qm, H)[0, 0]
    )


def test_inside_the_disk_and_on_its_edge_the_bound_is_h2_everywhere():
    qm, r, H = np.array([100.0, -50.0]), 200.0, 100.0
    rng = np.random.default_rng(3)
    q = rng.uniform(-2000, 2000, size=(50, 2))
    for qf in (qm, qm + [120.0, 0.0], qm + r * np.array([0.6, 0.8])):  # centre, inside, exactly on the edge
        b = worst_case_distance_sq_lower_bound(q, np.tile(qf, (50, 1)), qm[None, :], H, np.array([r]))
        np.testing.assert_allclose(b, H**2, rtol=1e-12)  # value 0 and gradient 0: the constant H^2
    # at the jammer itself with r = 0 the tangent of ||q - q_m||^2 is flat too
    b0 = worst_case_distance_sq_lower_bound(q, np.tile(qm, (50, 1)), qm[None, :], H, np.zeros(1))
    np.testing.assert_allclose(b0, H**2, rtol=1e-9)


def test_bound_on_cvxpy_expressions_is_affine_and_matches_numpy():
    rng = np.random.default_rng(0)
    N, M = 6, 3
    qf, q0, qm = (rng.uniform(-1000, 1000, size=(n, 2)) for n in (N, N, M))
    r = np.array([0.0, 150.0, 3000.0])  # the last disk holds every q_f
    q = cp.Variable((N, 2))
    q.value = q0
    expr = worst_case_distance_sq_lower_bound(q, qf, qm, 100.0, r)
    assert expr.is_affine()
    np.testing.assert_allclose(expr.value, worst_case_distance_sq_lower_bound(q0, qf, qm, 100.0, r))


def test_worst_case_distance_is_the_nearest_point_of_the_disk():
    rng = np.random.default_rng(1)
    q, qm, r, H = (
        rng.uniform(-1000, 1000, size=(30, 2)),
        rng.uniform(-500, 500, size=(2, 2)),
        np.array([80.0, 300.0]),
        100.0,
    )
    wc = model.worst_case_distance_sq(q, qm, r, H)
    # every point of each disk (a dense polar grid) is at least as far as the worst case
    rad, ang = np.meshgrid(np.linspace(0, 1, 21), np.linspace(0, 2 * np.pi, 73))
    for m in range(2):
        pts = qm[m] + r[m] * np.column_stack([(rad * np.cos(ang)).ravel(), (rad * np.sin(ang)).ravel()])
        d = model.distance_sq(q, pts, H)
        assert np.all(d.min(axis=1) >= wc[:, m] * (1 - 1e-12))
        # and the nearest point is reached: on the segment towards the UAV (or under it)
        gap = np.maximum(np.linalg.norm(q - qm[m], axis=1) - r[m], 0.0)
        np.testing.assert_allclose(wc[:, m], gap**2 + H**2, rtol=1e-12)
    np.testing.assert_array_equal(model.worst_case_distance_sq(q, qm, np.zeros(2), H), model.distance_sq(q, qm, H))


def test_evaluate_worst_case(small_two_jammers):
    s = small_two_jammers
    t = ueejam.straight_line(s)
    at_listed = ueejam.evaluate(s, t.q, t.v, t.a)
    zero = ueejam.evaluate_worst_case(s, t.q, t.v, t.a)
    assert zero.table1_energy_efficiency == at_listed.table1_energy_efficiency  # r = 0: the paper's evaluation, exactly
    robust = s.replace(jammer_radius=(50.0, 100.0))
    wc = ueejam.evaluate_worst_case(robust, t.q, t.v, t.a)
    assert ueejam.evaluate(robust, t.q, t.v, t.a).table1_energy_efficiency == at_listed.table1_energy_efficiency
    assert wc.table1_energy_efficiency < at_listed.table1_energy_efficiency and wc.energy_j == at_listed.energy_j
    # any placement in the disks does at least as well as the worst case, slot by slot
    rng = np.random.default_rng(2)
    for _ in range(20):
        u, phi = rng.uniform(size=2), rng.uniform(0, 2 * np.pi, size=2)
        moved = s.jammer_array + (robust.jammer_radii * np.sqrt(u))[:, None] * np.column_stack(
            [np.cos(phi), np.sin(phi)]
        )
        placed = s.replace(jammers=[tuple(p) for p in moved])
        assert np.all(model.rate(placed, t.q) >= wc.rate_bps * (1 - 1e-12))


def test_robust_subproblem_keeps_the_climb_from_a_tight_point(small_two_jammers):
    s = small_two_jammers.replace(jammer_radius=(100.0, 150.0))
    t = ueejam.straight_line(s)
    point = ExpansionPoint.at(s, t.q, t.v)
    np.testing.assert_allclose(point.d, model.worst_case_distance_sq(t.q, s.jammer_array, s.jammer_radii, s.H))
    start = ueejam.evaluate_worst_case(s, t.q, t.v, t.a).table1_energy_efficiency
    sp = build(s, point, "ee")
    assert sp.problem.is_dcp() and "(23)" in sp.constraints
    sol = sp.solve(start)
    assert sol.objective >= -1e-6 * start  # the start is feasible with F = 0: the bounds are tight there
    ratio = sol.numerator / sol.denominator
    after = ueejam.evaluate_worst_case(s, sol.q, sol.v, sol.a)
    assert ratio >= start * (1 - 1e-9) and after.table1_energy_efficiency >= ratio * (1 - 1e-9)
    assert after.max_residual < 1e-6
    # the slack d_m stays below the true worst-case distance (the bound is an under-estimator)
    wc = model.worst_case_distance_sq(sol.q, s.jammer_array, s.jammer_radii, s.H)
    assert np.all(sol.d <= wc * (1 + 1e-6))


def test_radius_zero_subproblem_is_the_papers(small_two_jammers):
    """A vanishing radius takes the robust branch of (23) (c_f < 1) and gives the paper's subproblem."""
    s = small_two_jammers
    t = ueejam.straight_line(s)
    lam = ueejam.evaluate(s, t.q, t.v, t.a).table1_energy_efficiency
    paper = build(s, ExpansionPoint.at(s, t.q, t.v), "ee").solve(lam)
    tiny = s.replace(jammer_radius=1e-9)
    robust = build(tiny, ExpansionPoint.at(tiny, t.q, t.v), "ee").solve(lam)
    assert robust.objective == pytest.approx(paper.objective, rel=1e-6)
    np.testing.assert_allclose(robust.q, paper.q, atol=1e-3)


BAD_RADII = [
    (dict(jammer_radius=-1.0), r"jammer_radius must be >= 0, got -1"),
    (dict(jammer_radius=float("nan")), r"jammer_radius must be finite"),
    (dict(jammer_radius=float("inf")), r"jammer_radius must be finite"),
    (dict(jammer_radius="100"), r"jammer_radius must be a real number"),
    (dict(jammer_radius=[10.0, 20.0]), r"jammer_radius must be one radius or one per jammer \(1 values\), got 2"),
    (dict(jammers=[(0, 0), (5, 5)], jammer_radius=[10.0, -2.0]), r"jammer_radius\[1\] must be >= 0, got -2"),
]


@pytest.mark.parametrize("fields, message", BAD_RADII, ids=[str(i) for i in range(len(BAD_RADII))])
def test_bad_radii_name_the_field_and_the_allowed_range(fields, message):
    with pytest.raises(ValueError, match=message):
        Scenario(**fields)


def test_radius_per_jammer_round_trips_through_files(tmp_path):
    s = Scenario(T=200.0, jammers=[(0, 0), (500, 500)], jammer_radius=[100, 50.5])
    assert s.jammer_radius == (100.0, 50.5) and s.jammer_radii.tolist() == [100.0, 50.5]
    assert Scenario(jammers=[(0, 0), (1, 1)], jammer_radius=20).jammer_radii.tolist() == [20.0, 20.0]
    toml = tmp_path / "case.toml"
    toml.write_text("T = 200.0\njammers = [[0, 0], [500, 500]]\njammer_radius = [100, 50.5]\n")
    assert Scenario.from_file(toml) == s
    assert Scenario.from_dict(s.to_dict()) == s
    with pytest.raises(ValueError, match=r"give jammer_radius together with the new jammers"):
        s.replace(jammers=[(0, 0)], P_m=0.1)
    assert s.without_jammers() == Scenario(T=200.0).without_jammers()  # one "no jamming" design whatever the radii


# ----------------------------------------------------------------------------- the design


@pytest.fixture(scope="module")
def designs(small_two_jammers):
    """Max EE with both jammers in 100 m disks: robust, and designed for the listed positions."""
    s = small_two_jammers.replace(jammer_radius=100.0)
    bench = {alg: ueejam.solve(s, alg) for alg in ("max-throughput", "max-ee-no-jamming")}
    return s, bench, ueejam.solve(s, "max-ee", benchmarks=list(bench.values())), ueejam.solve(s, "max-ee", robust=False)


def test_robust_design_is_better_in_the_worst_case_and_never_below_the_robust_benchmarks(designs):
    s, bench, robust, paper = designs
    worst = {
        name: ueejam.evaluate_worst_case(s, sol.q, sol.v, sol.a).table1_energy_efficiency
        for name, sol in (("robust", robust), ("paper", paper), *bench.items())
    }
    assert worst["robust"] > worst["paper"]
    assert worst["robust"] >= max(worst["max-throughput"], worst["max-ee-no-jamming"])  # the guarantee, worst case
    assert paper.metrics.table1_energy_efficiency >= robust.metrics.table1_energy_efficiency * (
        1 - 1e-3
    )  # ~ no worse where listed
    assert robust.scenario == paper.scenario == s and robust.options.robust and not paper.options.robust
    # the climb is monotone in the worst-case EE (the robust bounds are tight at every expansion point)
    fine = [it.true_objective for it in robust.history if it.dt == s.dt]
    assert all(b >= a * (1 - 1e-9) for a, b in zip(fine, fine[1:]))
    assert robust.metrics.max_residual < 1e-6
    for sol in (robust, paper):  # a solution carries the worst case it was (or was not) designed for
        assert sol.worst_case_metrics.summary() == ueejam.evaluate_worst_case(s, sol.q, sol.v, sol.a).summary()
        assert sol.worst_case_metrics.table1_energy_efficiency == worst["robust" if sol is robust else "paper"]


@pytest.fixture(scope="module")
def today(small_two_jammers):
    """Today's Max EE: the paper's design, no radii."""
    return ueejam.solve(small_two_jammers, "max-ee")


def test_paper_design_ignores_the_radii(designs, today):
    _, _, _, paper = designs
    np.testing.assert_array_equal(paper.q, today.q)  # robust=False designs for the listed positions


def test_a_vanishing_radius_gives_todays_design(small_two_jammers, today):
    tiny = ueejam.solve(small_two_jammers.replace(jammer_radius=1e-9), "max-ee")  # the robust branch of (23)
    assert tiny.metrics.table1_energy_efficiency == pytest.approx(today.metrics.table1_energy_efficiency, rel=1e-6)
    np.testing.assert_allclose(tiny.q, today.q, atol=1e-2)


def test_robust_must_be_a_bool(small):
    with pytest.raises(ValueError, match=r"robust must be True or False, got 1"):
        ueejam.solve(small, "max-ee", robust=1)
    with pytest.raises(ValueError, match=r"robust must be True or False, got 'yes'"):
        ueejam.SolveOptions(robust="yes")


def test_robust_plays_no_part_without_a_disk(small):
    """Designs with no radius > 0 say robust=False, so the paper's design is one computation (one cache entry)."""
    eff = ueejam.algorithms.effective_options
    with_disk = small.replace(jammer_radius=50.0)
    assert eff(with_disk, "max-ee", ueejam.SolveOptions()).robust
    assert eff(with_disk, "max-throughput", ueejam.SolveOptions()).robust
    assert not eff(with_disk, "max-ee-no-jamming", ueejam.SolveOptions()).robust
    assert not eff(small, "max-ee", ueejam.SolveOptions()).robust
    assert eff(with_disk, "max-ee", ueejam.SolveOptions(robust=False)) == eff(small, "max-ee", ueejam.SolveOptions())
    key = ueejam.ResultCache._key
    assert key(with_disk, "max-ee", ueejam.SolveOptions(robust=False)) == key(small, "max-ee", ueejam.SolveOptions())
    assert key(with_disk, "max-ee", ueejam.SolveOptions()) != key(small, "max-ee", ueejam.SolveOptions())


def test_monte_carlo_placements_lie_in_their_disks_and_match_evaluate(designs):
    from ueejam.robust import placement_efficiency, sample_placements

    s, _, robust, _ = designs
    P = sample_placements(s, 500, seed=0)
    assert P.shape == (500, 2, 2)
    dist = np.linalg.norm(P - s.jammer_array[None], axis=-1)
    assert np.all(dist <= 100.0) and dist.max() > 95.0
    # uniform by area: a quarter of the draws within half the radius (binomial, 5 sigma)
    assert abs(np.mean(dist <= 50.0) - 0.25) < 5 * np.sqrt(0.25 * 0.75 / 1000)
    ee = placement_efficiency(s, robust.q, robust.v, robust.a, P)
    for k in (0, 7):
        placed = s.replace(jammers=[tuple(p) for p in P[k]])
        assert ee[k] == pytest.approx(
            ueejam.evaluate(placed, robust.q, robust.v, robust.a).table1_energy_efficiency, rel=1e-12
        )
    assert np.all(ee >= ueejam.evaluate_worst_case(s, robust.q, robust.v, robust.a).table1_energy_efficiency)
    with pytest.raises(ValueError, match=r"n must be an integer >= 1, got 0"):
        sample_placements(s, 0)
    with pytest.raises(ValueError, match=r"placements must have shape \(n, M, 2\) = \(n, 2, 2\), got \(3, 2\)"):
        placement_efficiency(s, robust.q, robust.v, robust.a, P[0:3, 0])


def test_cli_solve_reads_jammer_radius_from_the_scenario_file(tmp_path):
    import subprocess
    import sys

    res = subprocess.run([sys.executable, "-m", "ueejam", "scenario", "1"], capture_output=True, text=True)
    assert res.returncode == 0 and "jammer_radius = 0.0" in res.stdout
    scen = tmp_path / "short.toml"
    scen.write_text(
        res.stdout.replace("T = 150.0", "T = 40.0")
        .replace("dt = 0.5", "dt = 1.0")
        .replace("jammer_radius = 0.0", "jammer_radius = 80.0")
    )
    s = Scenario.from_file(scen)
    assert s.jammer_radius == 80.0
    out = tmp_path / "traj.npz"
    res = subprocess.run(
        [sys.executable, "-m", "ueejam", "solve", str(scen), "--no-cache", "--out", str(out)],
        capture_output=True,
        text=True,
    )
    assert res.returncode == 0, res.stderr
    traj = np.load(out)
    worst = ueejam.evaluate_worst_case(s, traj["q"][1:], traj["v"], traj["a"]).energy_efficiency  # q[0]: the start
    assert "EE, jammers at their worst" in res.stdout and f"{worst:.6g}" in res.stdout
    assert "radii 80 m; robust design" in res.stdout


placement = st.tuples(st.floats(-800.0, 800.0), st.floats(-300.0, 1300.0))


@settings(max_examples=25, deadline=None)
@given(
    channel=st.sampled_from(sorted(ueejam.channel.CHANNELS)),
    placements=st.lists(st.tuples(placement, placement, placement), min_size=1, max_size=4),
)
def test_placement_efficiency_is_evaluate_at_each_placement_for_every_channel(channel, placements):
    """The docstring's promise, under every channel: entry k is evaluate() with the jammers at placement k."""
    from ueejam.robust import placement_efficiency

    s = Scenario(T=40.0, dt=2.0, jammers=((0.0, 0.0), (500.0, 500.0), (300.0, 800.0)), channel=channel)
    t = ueejam.straight_line(s)
    P = np.array(placements, dtype=float)
    ee = placement_efficiency(s, t.q, t.v, t.a, P)
    expected = [ueejam.evaluate(s.replace(jammers=p), t.q, t.v, t.a).table1_energy_efficiency for p in P]
    np.testing.assert_allclose(ee, expected, rtol=1e-12)

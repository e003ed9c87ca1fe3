"""Beyond the paper: jammers known only within a disk (issue 11).

The worst-case distance, its first-order bound (a global under-estimator, tight and
gradient-matched at the expansion point, the paper's (22) when r = 0), the worst-case
evaluation, the robust subproblem, the validation of ``jammer_radius``, and disks under a
LoS/NLoS channel (issue 24: the worst point, the composed bound of (23), the design).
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
    from ueejam.robust import placement_efficiency, sample_placements, table1_placement_efficiency

    s, _, robust, _ = designs
    P = sample_placements(s, 500, seed=0)
    assert P.shape == (500, 2, 2)
    dist = np.linalg.norm(P - s.jammer_array[None], axis=-1)
    assert np.all(dist <= 100.0) and dist.max() > 95.0
    # uniform by area: a quarter of the draws within half the radius (binomial, 5 sigma)
    assert abs(np.mean(dist <= 50.0) - 0.25) < 5 * np.sqrt(0.25 * 0.75 / 1000)
    ee = placement_efficiency(s, robust.q, robust.v, robust.a, P)
    ee1 = table1_placement_efficiency(s, robust.q, robust.v, robust.a, P)
    for k in (0, 7):
        placed = ueejam.evaluate(s.replace(jammers=[tuple(p) for p in P[k]]), robust.q, robust.v, robust.a)
        assert ee[k] == pytest.approx(placed.energy_efficiency, rel=1e-12)
        assert ee1[k] == pytest.approx(placed.table1_energy_efficiency, rel=1e-12)
    assert np.all(ee >= robust.worst_case_metrics.energy_efficiency)
    assert np.all(ee1 >= robust.worst_case_metrics.table1_energy_efficiency)
    with pytest.raises(ValueError, match=r"n must be an integer >= 1, got 0"):
        sample_placements(s, 0)
    with pytest.raises(ValueError, match=r"placements must have shape \(n, M, 2\) = \(n, 2, 2\), got \(3, 2\)"):
        placement_efficiency(s, robust.q, robust.v, robust.a, P[0:3, 0])
    with pytest.raises(ValueError, match=r"placements must have shape \(n, M, 2\) = \(n, 2, 2\), got \(3, 2\)"):
        table1_placement_efficiency(s, robust.q, robust.v, robust.a, P[0:3, 0])


#: Relative rounding allowed below the worst case: a fixed placement cannot jam harder than the worst case.
BOUND_RTOL = 1e-12


@pytest.fixture(scope="module", params=[0.5, 2.0], ids=["dt=0.5", "dt=2"])
def robust_at_dt(request):
    """A robust Max EE design (T = 40 s, two jammers in 100 m disks) with slots of 0.5 s or 2 s."""
    s = Scenario(T=40.0, dt=request.param, jammers=((0.0, 0.0), (200.0, 800.0)), jammer_radius=100.0)
    return s, ueejam.solve(s, "max-ee")


def worst_points(s, q):
    """Placements (N, M, 2): in row n every jammer at the point of its disk nearest the UAV in slot n."""
    d = q[:, None, :] - s.jammer_array[None]
    return s.jammer_array[None] + s.jammer_radii[None, :, None] * d / np.linalg.norm(d, axis=-1, keepdims=True)


def test_placement_efficiency_is_physical_and_bounded_by_worst_case_metrics(robust_at_dt):
    """Issue 30: placement EE and ``worst_case_metrics.energy_efficiency`` are both dt sum R / E.

    Table I's convention would put every placement 2x above the bound at dt = 0.5 s and 0.5x
    below it at dt = 2 s; physical, each is above it and, at the worst points, within 20 %.
    """
    from ueejam.robust import placement_efficiency, sample_placements, table1_placement_efficiency

    s, sol = robust_at_dt
    wc = sol.worst_case_metrics
    assert sol.options.robust and wc.energy_efficiency == pytest.approx(s.dt * wc.table1_energy_efficiency, rel=1e-12)
    sampled = placement_efficiency(s, sol.q, sol.v, sol.a, sample_placements(s, 500, seed=0))
    at_worst = placement_efficiency(s, sol.q, sol.v, sol.a, worst_points(s, sol.q))
    for ee in (sampled, at_worst):
        assert np.all(ee >= wc.energy_efficiency * (1 - BOUND_RTOL))
    # near 1, not 2 or 0.5: the fixed placements nearest the bound (this design: about 1.08 at both dt)
    assert at_worst.min() / wc.energy_efficiency < 1.2 and sampled.min() / wc.energy_efficiency < 1.2
    # Table I's convention stays available, and is 1/dt times the physical EE
    np.testing.assert_allclose(
        table1_placement_efficiency(s, sol.q, sol.v, sol.a, worst_points(s, sol.q)), at_worst / s.dt, rtol=1e-12
    )


def test_placement_efficiency_does_not_depend_on_the_slot_length():
    """The same straight flight in 0.5 s and 2 s slots: the physical EE at each placement agrees to a few %."""
    from ueejam.robust import placement_efficiency, sample_placements

    fine, coarse = (
        Scenario(T=40.0, dt=dt, jammers=((0.0, 0.0), (200.0, 800.0)), jammer_radius=100.0) for dt in (0.5, 2)
    )
    P = sample_placements(fine, 200, seed=1)
    ee = {
        s.dt: placement_efficiency(s, *(getattr(ueejam.straight_line(s), x) for x in "qva"), P) for s in (fine, coarse)
    }
    np.testing.assert_allclose(ee[0.5], ee[2.0], rtol=0.05)  # Table I's convention would differ 4x


def test_cli_solve_reads_jammer_radius_from_the_scenario_file(tmp_path):
    import subprocess
    import sys

    res = subprocess.run([sys.executable, "-m", "ueejam", "scenario", "1"], capture_output=True, text=True)
    assert res.returncode == 0 and "jammer_radius" not in res.stdout  # the jammers' default radius, 0, is not written
    scen = tmp_path / "short.toml"
    scen.write_text(
        res.stdout.replace("T = 150.0", "T = 40.0").replace("dt = 0.5", "dt = 1.0") + "jammer_radius = 80.0\n"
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
    from ueejam.robust import placement_efficiency, table1_placement_efficiency

    s = Scenario(T=40.0, dt=2.0, jammers=((0.0, 0.0), (500.0, 500.0), (300.0, 800.0)), channel=channel)
    t = ueejam.straight_line(s)
    P = np.array(placements, dtype=float)
    placed = [ueejam.evaluate(s.replace(jammers=p), t.q, t.v, t.a) for p in P]
    ee = placement_efficiency(s, t.q, t.v, t.a, P)
    np.testing.assert_allclose(ee, [m.energy_efficiency for m in placed], rtol=1e-12)
    ee1 = table1_placement_efficiency(s, t.q, t.v, t.a, P)
    np.testing.assert_allclose(ee1, [m.table1_energy_efficiency for m in placed], rtol=1e-12)


# ----------------------------------------------------------------------------- disks under a LoS/NLoS channel
CHANNELS = sorted(ueejam.channel.CHANNELS)


@pytest.mark.parametrize("name", CHANNELS)
def test_the_worst_point_of_a_disk_is_the_nearest_under_every_channel(name):
    """The mean gain falls with distance, so no point of a disk jams harder than its nearest one."""
    s = Scenario(jammers=((100.0, -50.0), (600.0, 700.0)), jammer_radius=(80.0, 300.0), channel=name)
    rng = np.random.default_rng(4)
    q = np.vstack([rng.uniform(-1000, 1500, size=(40, 2)), s.jammer_array + [[30.0, 0.0], [0.0, 310.0]]])
    wc = model.jammer_distance_sq(s, q, worst_case=True)  # D(((||q - q_m|| - r_m)^+)^2)
    rad, ang = np.meshgrid(np.linspace(0, 1, 21), np.linspace(0, 2 * np.pi, 73))
    for m in range(s.M):
        pts = s.jammer_array[m] + s.jammer_radii[m] * np.column_stack(
            [(rad * np.cos(ang)).ravel(), (rad * np.sin(ang)).ravel()]
        )
        D = model.inverse_gain(s, q, pts)  # every point of the disk (a dense polar grid)
        assert np.all(D.min(axis=1) >= wc[:, m] * (1 - 1e-12))
        gap = np.maximum(np.linalg.norm(q - s.jammer_array[m], axis=1) - s.jammer_radii[m], 0.0)
        np.testing.assert_allclose(wc[:, m], ueejam.channel.inverse_gain_of_rho(name, gap**2, s.H), rtol=1e-12)
    # with no radius, the inverse gain at the listed positions
    s0 = s.replace(jammer_radius=(0.0, 0.0))
    np.testing.assert_array_equal(model.jammer_distance_sq(s0, q, True), model.inverse_gain(s0, q, s0.jammer_array))


def largest_d(b, rho_l: float) -> float:
    """The largest inverse gain d that (23) allows at one expansion point, checked against the bound itself."""
    d = float(b.max_inverse_gain(rho_l)[0])
    if np.isfinite(d) and not b.pinned[0]:
        assert float(b(d)[0]) == pytest.approx(rho_l, rel=1e-9, abs=1e-9 * float(b.x_f[0]))  # on the bound
        assert float(b(d + 1e-6 * abs(d) + 1e-6)[0]) > rho_l  # and the largest such d
    return d


def test_max_inverse_gain_above_a_worst_point_and_for_the_source():
    s = ueejam.paper_case(3, channel="al-hourani-urban")
    b = ueejam.bounds.psi_bound(s, (0.0, 0.0), np.array([0.0, 4e4]), "above")  # right above, and 200 m away
    x_0 = float(ueejam.channel.inverse_gain_of_rho(s.channel, 0.0, s.H))
    d = b.max_inverse_gain(np.array([0.0, 4e4]))
    assert b.pinned.tolist() == [True, False] and d[0] == x_0 and d[1] == pytest.approx(b.x_f[1], rel=1e-12)
    assert b.max_inverse_gain(np.array([-1.0, 4e4]))[0] == -np.inf  # rho^l below rho_f: nothing allowed
    with pytest.raises(
        ValueError, match=r"max_inverse_gain is for a jammer's bound \(side='above'\), not side='below'"
    ):
        ueejam.bounds.psi_bound(s, (0.0, 0.0), np.array([4e4]), "below").max_inverse_gain(4e4)


def robust_jammer_bound(name, H, node, r, q_f):
    """The pieces of (23) for one jammer in a disk around ``node``: psi's upper bound at the worst point, and rho^l."""
    s = ueejam.paper_case(4, H=H, channel=name, jammers=(node,), jammer_radius=r, P_m=0.1)
    disks = ueejam.bounds.uncertainty_set(s)
    rho_f = disks.rho(q_f, s.jammer_array)[:, 0]
    b = ueejam.bounds.psi_bound(s, s.jammer_array[0], rho_f, "above")
    return (
        s,
        disks,
        b,
        lambda q: float(disks.rho_lower_bound(np.atleast_2d(q), np.atleast_2d(q_f), s.jammer_array)[0, 0]),
    )


def in_flight_area(s, node, u, phi):
    """A point of the flight area seen from ``node``: at u times its farthest distance, angle phi."""
    reach = np.sqrt(ueejam.bounds.flight_rho_max(s, node))
    return np.asarray(node) + u * reach * np.array([np.cos(phi), np.sin(phi)])


unit = st.floats(0.0, 1.0)
angle = st.floats(0.0, 2 * np.pi)


@settings(max_examples=150, deadline=None)
@given(
    name=st.sampled_from(CHANNELS),
    H=st.floats(50.0, 300.0),
    node=st.tuples(st.floats(-1000.0, 1000.0), st.floats(-500.0, 1500.0)),
    r=st.floats(0.0, 400.0),
    f=st.tuples(unit, angle),
    pts=st.lists(st.tuples(unit, angle), min_size=10, max_size=10),
    near=st.booleans(),
)
def test_robust_los_jammer_bound_restricts_the_truth_over_the_flight_area(name, H, node, r, f, pts, near):
    """(23) with a disk under any channel: every d it allows is at most D(((||q - q_m|| - r)^+)^2).

    psi(d) <= U(d) <= rho^l(q) <= rho(q): the channel's upper bound of psi at the worst point and the
    disk's tangent of its convex worst-case squared distance. Points are drawn over the whole flight
    area (or, with ``near``, within 1.5 km of the jammer, where the LoS/NLoS curvature is).
    """
    s0 = ueejam.paper_case(4, H=H, channel=name)
    scale = min(1.0, 1500.0 / np.sqrt(ueejam.bounds.flight_rho_max(s0, node))) if near else 1.0
    q_f = in_flight_area(s0, node, scale * f[0], f[1])[None, :]
    s, disks, b, rho_l = robust_jammer_bound(name, H, node, r, q_f)
    for u, phi in pts:
        q = in_flight_area(s, node, scale * u, phi)
        truth = float(model.jammer_distance_sq(s, q[None, :], worst_case=True)[0, 0])
        assert largest_d(b, rho_l(q)) <= truth * (1 + 1e-9)


@settings(max_examples=150, deadline=None)
@given(
    name=st.sampled_from(CHANNELS),
    H=st.floats(50.0, 300.0),
    node=st.tuples(st.floats(-1000.0, 1000.0), st.floats(-500.0, 1500.0)),
    r=st.floats(0.0, 400.0),
    u=st.floats(0.0, 0.6),
    phi=angle,
)
def test_robust_los_jammer_bound_is_tight_and_gradient_matched_at_the_expansion_point(name, H, node, r, u, phi):
    s0 = ueejam.paper_case(4, H=H, channel=name)
    q_f = in_flight_area(s0, node, u, phi)
    s, disks, b, rho_l = robust_jammer_bound(name, H, node, r, q_f[None, :])
    D_wc = lambda q: float(model.jammer_distance_sq(s, np.atleast_2d(q), worst_case=True)[0, 0])  # noqa: E731
    rho_f = float(b.rho_f[0])
    assert rho_l(q_f) == pytest.approx(rho_f, abs=1e-9 * (rho_f + H**2))  # the tangent touches (up to rounding)
    assert largest_d(b, rho_f) == pytest.approx(D_wc(q_f), rel=1e-9)  # and there (23) allows d_f = D(rho_f)
    gap = np.linalg.norm(q_f - s.jammer_array[0]) - r
    if gap < 5.0:  # inside the disk, on its edge, or by the node's cusp: no gradient to match
        return
    h = 1e-3
    for e in np.eye(2):
        slope = (largest_d(b, rho_l(q_f + h * e)) - largest_d(b, rho_l(q_f - h * e))) / (2 * h)
        numeric = (D_wc(q_f + h * e) - D_wc(q_f - h * e)) / (2 * h)
        assert slope == pytest.approx(numeric, rel=1e-4, abs=1e-6 * D_wc(q_f) / gap)


@pytest.mark.parametrize("name", ["al-hourani-urban", "al-hourani-highrise"])
def test_robust_los_subproblem_is_tight_at_the_point_and_restricts_the_truth(small_two_jammers, name):
    s = small_two_jammers.replace(channel=name, jammer_radius=(80.0, 150.0))
    t = ueejam.straight_line(s)
    point = ExpansionPoint.at(s, t.q, t.v)
    np.testing.assert_array_equal(point.d, model.jammer_distance_sq(s, t.q, worst_case=True))
    sp = build(s, point, "ee")
    var = sp.variables
    var["q"].value, var["l"].value, var["i"].value = t.q / 100.0, np.ones(s.N), np.ones(s.N)
    var["delta"].value = np.ones((s.N, s.M))
    for label in ("(13)", "(19)", "(23)"):
        for c in sp.constraints[label]:
            assert np.max(np.abs(c.violation())) < 1e-7, label  # tight at the expansion point
    start = ueejam.evaluate_worst_case(s, t.q, t.v, t.a).table1_energy_efficiency
    sol = sp.solve(start)
    assert sol.objective >= -1e-6 * start
    assert np.all(sol.d <= model.jammer_distance_sq(s, sol.q, worst_case=True) * (1 + 1e-6))
    after = ueejam.evaluate_worst_case(s, sol.q, sol.v, sol.a).table1_energy_efficiency
    assert after >= sol.numerator / sol.denominator * (1 - 1e-9) >= start * (1 - 1e-9)


@pytest.fixture(scope="module")
def urban_designs():
    """Max EE under the urban channel with both jammers in 80 m disks (T = 40 s, dt = 2 s): robust and not."""
    s = Scenario(T=40.0, dt=2.0, jammers=((0.0, 0.0), (200.0, 800.0)), channel="al-hourani-urban", jammer_radius=80.0)
    return s, ueejam.solve(s, "max-ee"), ueejam.solve(s, "max-ee", robust=False)


def test_robust_los_design_solves_and_no_sampled_placement_is_below_its_worst_case(urban_designs):
    from ueejam.robust import placement_efficiency, sample_placements

    s, robust, paper = urban_designs
    assert robust.options.robust and robust.metrics.max_residual < 1e-6
    worst = {k: x.worst_case_metrics.energy_efficiency for k, x in (("r", robust), ("p", paper))}  # physical
    assert worst["r"] > worst["p"]  # designed for the worst case, it does better there
    fine = [it.true_objective for it in robust.history if it.dt == s.dt]
    assert all(b >= a * (1 - 1e-9) for a, b in zip(fine, fine[1:]))  # the climb in the worst-case EE
    ee = placement_efficiency(s, robust.q, robust.v, robust.a, sample_placements(s, 2000, seed=0))
    assert np.all(ee >= worst["r"])  # the Monte Carlo check: no placement below the design's own worst case
    assert worst["r"] < robust.metrics.energy_efficiency  # the listed positions are one placement

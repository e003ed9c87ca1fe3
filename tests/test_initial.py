"""Starting trajectories: the circular-flight physics, the loiter and hover starts."""

from __future__ import annotations

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import ueejam
from ueejam import initial
from ueejam.initial import FEASIBILITY_TOL


def test_circle_power_is_eq_9_with_the_centripetal_acceleration():
    s = ueejam.paper_case(1)
    r, V, theta = 150.0, 24.0, np.linspace(0, 2 * np.pi, 7)
    v = V * np.column_stack([-np.sin(theta), np.cos(theta)])
    a = -(V**2) / r * np.column_stack([np.cos(theta), np.sin(theta)])
    np.testing.assert_allclose(ueejam.model.propulsion_power(s, v, a), initial.circle_power(s, r, V), rtol=1e-12)


@pytest.mark.parametrize("radius", [2.0, 40.0, 122.0, 1000.0])
def test_circle_speed_is_the_least_power_speed_within_the_limits(radius):
    s = ueejam.paper_case(1)
    hi = min(s.v_max, np.sqrt(s.a_max * radius))
    found = minimize_scalar(
        lambda V: initial.circle_power(s, radius, V), bounds=(s.v_min, hi), method="bounded", options={"xatol": 1e-9}
    )
    assert initial.circle_speed(s, radius) == pytest.approx(found.x, rel=1e-5)
    assert initial.circle_speed(s, radius) ** 2 / radius <= s.a_max * (1 + 1e-12)


@pytest.mark.parametrize("case", [1, 4])
def test_best_circle_against_a_brute_force_grid(case):
    s = ueejam.paper_case(case)
    best = initial.best_circle(s, r_max=1000.0)
    radii = np.geomspace(initial.min_turn_radius(s), 1000.0, 1500)
    speeds = np.linspace(s.v_min, s.v_max, 1500)
    R, V = np.meshgrid(radii, speeds, indexing="ij")
    ee = initial.circle_rate(s, s.source, radii)[:, None] / initial.circle_power(s, R, V)
    ee[V**2 > s.a_max * R] = -np.inf  # the turn limit V^2 / r <= a_max
    i, j = np.unravel_index(np.argmax(ee), ee.shape)
    # the search finds at least the grid's best, and the grid (0.4 % and 0.07 m/s apart) comes within 1e-4 of it
    assert ee[i, j] <= best.ee_bit_per_j * (1 + 1e-9)
    assert ee[i, j] >= best.ee_bit_per_j * (1 - 1e-4)
    assert best.radius == pytest.approx(radii[i], rel=0.02)
    assert best.speed == pytest.approx(speeds[j], abs=0.2)
    assert best.speed**2 / best.radius <= s.a_max * (1 + 1e-12)


@pytest.mark.parametrize("dt", [0.5, 2.0])
def test_circle_ee_is_the_physical_ee_of_flying_it(dt):
    """``Circle.ee_bit_per_j`` is bits per joule, Metrics.energy_efficiency (kbit/J) times 1e3, whatever dt.

    Table I's convention (no dt in the throughput) would make it 1/dt times that: 2x at 0.5 s, 0.5x at 2 s.
    """
    best = initial.best_circle(ueejam.paper_case(1), r_max=1000.0)
    turns, T = 2, 4 * np.pi * best.radius / best.speed  # two whole turns at the circle's speed
    s = ueejam.paper_case(1, T=dt * round(T / dt), dt=dt)
    omega = 2 * np.pi * turns / s.T  # the angular speed that makes s.T exactly two turns
    theta = omega * s.dt * np.arange(1, s.N + 1)
    u = np.column_stack([np.cos(theta), np.sin(theta)])
    w = np.column_stack([-np.sin(theta), np.cos(theta)])
    V = omega * best.radius
    q, v, a = np.asarray(s.source) + best.radius * u, V * w, -(V**2 / best.radius) * u
    circle = initial.Circle(
        best.center,
        best.radius,
        V,
        initial.circle_rate(s, best.center, best.radius),
        float(initial.circle_power(s, best.radius, V)),
    )
    m = ueejam.evaluate(s, q, v, a)
    assert m.delta_k_j == pytest.approx(0.0, abs=1e-9)
    assert 1e3 * m.energy_efficiency == pytest.approx(circle.ee_bit_per_j, rel=1e-4)  # slots against 360 angles


def test_best_circle_without_room_to_turn():
    with pytest.raises(ValueError, match=r"r_max = 1 m is below the tightest turn v_min\^2 / a_max = 1.8 m"):
        initial.best_circle(ueejam.paper_case(1), r_max=1.0)


def _turning(traj: initial.Trajectory, center) -> np.ndarray:
    """Sign of the angular momentum about ``center`` at every slot (+1 counter-clockwise)."""
    rel = traj.q - np.asarray(center)
    return np.sign(rel[:, 0] * traj.v[:, 1] - rel[:, 1] * traj.v[:, 0])


SCENARIOS = {
    "T = 80 s": ueejam.Scenario(T=80.0, dt=1.0),
    "T = 300 s, two jammers": ueejam.Scenario(T=300.0, dt=2.0, jammers=((0.0, 0.0), (500.0, 500.0))),
    "start = end": ueejam.Scenario(T=120.0, dt=1.0, end=(-500.0, 0.0)),
    "physical kinematics": ueejam.Scenario(T=150.0, dt=1.0, kinematics="physical"),
    "fixed boundary velocities": ueejam.Scenario(T=100.0, dt=1.0, v_start=(20.0, 0.0), v_end=(20.0, 0.0)),
}


@pytest.mark.parametrize("name", SCENARIOS)
@pytest.mark.parametrize("turn", ["ccw", "cw"])
def test_loiter_is_feasible_and_circles_the_source(name, turn):
    s = SCENARIOS[name]
    traj = initial.loiter(s, turn)
    assert traj.label == f"loiter {turn}"
    assert ueejam.evaluate(s, traj.q, traj.v, traj.a).max_residual <= FEASIBILITY_TOL
    circle = initial.source_circle(s)
    assert circle.radius < min(np.hypot(*np.subtract(s.start, s.source)), np.hypot(*np.subtract(s.end, s.source)))
    dist = np.linalg.norm(traj.q - np.array(s.source), axis=1)
    on_circle = np.abs(dist - circle.radius) < 0.05 * circle.radius
    assert on_circle.sum() >= 0.2 * s.N  # a fifth of the flight or more on the circle
    sign = initial.TURNS[turn]
    assert np.mean(_turning(traj, s.source)[on_circle] == sign) > 0.95  # in the direction asked


def test_loiter_beats_the_straight_line_and_the_old_loop_on_case_1():
    s = ueejam.paper_case(1, dt=2.0)
    ee = {
        name: ueejam.evaluate(s, t.q, t.v, t.a).table1_energy_efficiency
        for name, t in (
            ("loiter", initial.loiter(s)),
            ("over", initial.over_source(s)),
            ("straight", initial.straight_line(s)),
        )
    }
    assert ee["loiter"] > 1.5 * ee["over"] > 1.5 * ee["straight"], ee


def test_loiter_needs_time_to_loiter():
    s = ueejam.Scenario(T=40.0, dt=1.0)
    with pytest.raises(
        ValueError,
        match=r"T = 40 s leaves no time to loiter: reaching the circle of radius 122 m "
        r"round \(0.0, 1000.0\) and the end point takes at least 64.25 s",
    ):
        initial.loiter(s, "ccw")
    with pytest.raises(ValueError, match=r"T = 40 s leaves no time to loiter"):
        initial.hover(s)


def test_loiter_rejects_bad_arguments():
    s = ueejam.Scenario(T=100.0, dt=1.0)
    with pytest.raises(ValueError, match=r"turn must be one of 'ccw', 'cw', got 'left'"):
        initial.loiter(s, "left")
    with pytest.raises(ValueError, match=r"objective must be 'ee' or 'throughput', got 'bits'"):
        initial.loiter(s, objective="bits")
    big = initial.Circle(s.source, 1200.0, 30.0, 1.0, 1.0)
    with pytest.raises(ValueError, match=r"the start and end points must lie outside the loiter circle"):
        initial.loiter(s, circle=big)


def test_hover_circle_gives_up_the_stated_rate():
    s = ueejam.Scenario(T=100.0, dt=0.5, jammers=((0.0, 0.0), (500.0, 500.0)))
    c = initial.hover_circle(s)
    peak = ueejam.model.rate(s, np.array(c.center))[0]
    assert c.rate_bps == pytest.approx((1 - initial.HOVER_RATE_LOSS) * peak, rel=1e-9)
    assert c.speed**2 / c.radius <= 0.8 * s.a_max * (1 + 1e-12) and c.speed >= 1.1 * s.v_min
    tight = initial.circle_power(s, initial.min_turn_radius(s), s.v_min)
    assert c.power_w < 0.6 * tight  # far less power than the tightest turn at v_min


@pytest.mark.parametrize("turn", ["ccw", "cw"])
def test_hover_circles_the_best_rate_point(turn):
    s = ueejam.Scenario(T=100.0, dt=0.5, jammers=((0.0, 0.0), (500.0, 500.0)))
    point = initial.best_rate_point(s)
    rate = lambda q: ueejam.model.rate(s, np.atleast_2d(q))[0]
    for step in ([1.0, 0.0], [0.0, 1.0], [-1.0, 0.0], [0.0, -1.0]):
        assert rate(point) >= rate(point + np.array(step))  # a local maximum, to a metre
    assert np.linalg.norm(point - np.array(s.source)) > 1.0  # the jammers push it off the source
    traj = initial.hover(s, turn)
    assert traj.label == f"hover {turn}"
    assert ueejam.evaluate(s, traj.q, traj.v, traj.a).max_residual <= FEASIBILITY_TOL
    c = initial.hover_circle(s)
    near = np.linalg.norm(traj.q - point, axis=1) < 1.1 * c.radius
    assert near.sum() >= 0.3 * s.N  # a third of the flight or more on the hover circle
    assert np.mean(_turning(traj, point)[near] == initial.TURNS[turn]) > 0.95


# ----------------------------------------------------------------- start="auto" ranks them


@pytest.fixture(scope="module")
def loiter_scenario() -> ueejam.Scenario:
    """Case 1's geometry with T = 120 s: long enough to loiter; 2 s slots keep it quick (N = 60)."""
    return ueejam.Scenario(T=120.0, dt=2.0)


def test_auto_ranks_the_loiter_starts_first_for_max_ee(loiter_scenario):
    s = loiter_scenario
    auto = ueejam.solve(s, "max-ee", guarantee=False)
    straight = ueejam.solve(s, "max-ee", start="straight", guarantee=False)
    assert auto.start.startswith("loiter")
    assert auto.metrics.table1_energy_efficiency > 1.02 * straight.metrics.table1_energy_efficiency
    assert auto.converged
    assert [it.index for it in auto.history] == list(range(1, len(auto.history) + 1))  # one run, continued
    values = [it.true_objective for it in auto.history]
    assert all(b >= a * (1 - 1e-7) for a, b in zip(values, values[1:]))


def test_auto_hovers_for_max_throughput_in_fewer_solves(loiter_scenario):
    s = loiter_scenario.replace(dt=1.0)
    auto = ueejam.solve(s, "max-throughput")
    over = ueejam.solve(s, "max-throughput", start="over-source")
    assert auto.start.startswith("hover")
    assert auto.metrics.table1_throughput_kbit >= over.metrics.table1_throughput_kbit * (1 - 1e-3)
    assert auto.solves < over.solves


def test_auto_falls_back_where_no_loiter_fits():
    s = ueejam.Scenario(T=40.0, dt=1.0)  # too short to loiter: the straight line and the loop remain
    sol = ueejam.solve(s, "max-ee", guarantee=False)
    assert sol.start in ("straight", "over-source")  # the option's spelling
    again = ueejam.solve(s, "max-ee", start=sol.start, guarantee=False)  # accepted back as a start
    assert again.start == sol.start
    assert again.metrics.energy_efficiency == pytest.approx(sol.metrics.energy_efficiency, rel=1e-6)

"""The physical model and the metrics, against hand computations."""

from __future__ import annotations

import math

import numpy as np
import pytest
from scipy.optimize import minimize_scalar

import ueejam
from ueejam import model


def test_propulsion_power_has_its_minimum_of_100_w_at_30_m_s():
    s = ueejam.Scenario()
    power = lambda V: model.propulsion_power(s, np.array([[V, 0.0]]), np.zeros((1, 2)))[0]  # noqa: E731
    res = minimize_scalar(power, bounds=(3.0, 100.0), method="bounded", options={"xatol": 1e-8})
    assert res.x == pytest.approx(30.0, abs=0.01)
    assert res.fun == pytest.approx(100.0, abs=0.01)
    # c1 V^3 + c2 / V at 30 m/s: 25.0 + 75.0
    assert power(30.0) == pytest.approx(9.26e-4 * 27000 + 2250 / 30, rel=1e-12)


def test_acceleration_raises_the_power_by_its_squared_ratio_to_g():
    s = ueejam.Scenario()
    v, a = np.array([[10.0, 0.0]]), np.array([[0.0, 4.9]])
    assert model.propulsion_power(s, v, a)[0] == pytest.approx(9.26e-4 * 1000 + 225.0 * (1 + 0.25), rel=1e-12)


def test_evaluate_matches_a_hand_computation():
    # Two 1 s slots: start (-10, 0) -> (0, 0) -> (10, 0) = end at 10 m/s, source (0, 50),
    # jammer (0, -30), H = 100 m, 0.1 W each, beta0 = -60 dB, sigma^2 = -119 dBm.
    s = ueejam.Scenario(T=2.0, dt=1.0, source=(0.0, 50.0), start=(-10.0, 0.0), end=(10.0, 0.0), jammers=((0.0, -30.0),))
    q = np.array([[0.0, 0.0], [10.0, 0.0]])
    v = np.array([[10.0, 0.0], [10.0, 0.0]])
    a = np.zeros((2, 2))
    m = ueejam.evaluate(s, q, v, a)
    sigma2 = 10 ** (-11.9) * 1e-3
    d_s = np.array([50**2 + 100**2, 10**2 + 50**2 + 100**2])
    d_j = np.array([30**2 + 100**2, 10**2 + 30**2 + 100**2])
    sinr = (0.1e-6 / d_s) / (0.1e-6 / d_j + sigma2)
    R = 1e5 * np.log2(1 + sinr)
    E = 2 * (9.26e-4 * 1000 + 2250 / 10)
    np.testing.assert_allclose(m.rate_bps, R, rtol=1e-12)
    assert m.table1_throughput_kbit == pytest.approx(R.sum() / 1e3, rel=1e-12)
    assert m.throughput_kbit == pytest.approx(R.sum() / 1e3, rel=1e-12)  # dt = 1 s
    assert m.energy_j == pytest.approx(E, rel=1e-12)
    assert m.table1_energy_efficiency == pytest.approx(R.sum() / 1e3 / E, rel=1e-12)
    assert m.energy_efficiency == pytest.approx(R.sum() / 1e3 / E, rel=1e-12)  # dt = 1 s
    assert m.average_speed == pytest.approx(10.0)
    assert m.max_residual == pytest.approx(0.0, abs=1e-15)


def test_table1_convention_is_physical_ee_over_dt():
    for dt in (0.5, 2.0):
        s = ueejam.paper_case(1, dt=dt)
        traj = ueejam.over_source(s)
        m = ueejam.evaluate(s, traj.q, traj.v, traj.a)
        assert m.table1_energy_efficiency == pytest.approx(m.energy_efficiency / dt, rel=1e-12)
        assert m.throughput_kbit == pytest.approx(dt * m.table1_throughput_kbit, rel=1e-12)


def flight_at(s: ueejam.Scenario) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """One flight sampled at the slot ends of ``s``: half a circle of radius 500 m at constant speed."""
    t = np.arange(1, s.N + 1) * s.dt
    phi = np.pi * (1 - t / s.T)  # from the start (-500, 0) over (0, 500) to the end (500, 0)
    w = np.pi / s.T
    q = 500 * np.column_stack([np.cos(phi), np.sin(phi)])
    v = 500 * w * np.column_stack([np.sin(phi), -np.cos(phi)])
    a = -500 * w**2 * np.column_stack([np.cos(phi), np.sin(phi)])
    return q, v, a


def test_the_plain_ee_does_not_depend_on_the_slot_length():
    # The same flight at dt = 1 s and 2 s: the physical EE agrees within the discretisation error of the
    # slot sums (right Riemann sums of R and P over 150 s: 0.003 % here; we allow 0.5 %), while Table I's EE,
    # which omits dt, halves.
    m1, m2 = (ueejam.evaluate(s, *flight_at(s)) for s in (ueejam.paper_case(1, dt=dt) for dt in (1.0, 2.0)))
    assert m2.energy_efficiency == pytest.approx(m1.energy_efficiency, rel=5e-3)
    assert m2.throughput_kbit == pytest.approx(m1.throughput_kbit, rel=5e-3)
    assert m2.energy_j == pytest.approx(m1.energy_j, rel=5e-3)
    assert m2.table1_energy_efficiency == pytest.approx(m1.table1_energy_efficiency / 2, rel=5e-3)


def test_summary_keys_are_the_metrics_names():
    s = ueejam.paper_case(1, dt=2.0)
    m = ueejam.evaluate(s, *flight_at(s))
    assert m.summary() == {key: pytest.approx(getattr(m, key), rel=1e-15) for key in model.SUMMARY_KEYS}
    assert set(model.SUMMARY_LABELS) == set(model.SUMMARY_KEYS)


def test_delta_k_uses_the_first_and_last_velocity():
    s = ueejam.Scenario(T=2.0, dt=1.0, start=(-10.0, 0.0), end=(10.0, 0.0), mass=10.0, free_end_velocities=True)
    v = np.array([[4.0, 0.0], [16.0, 0.0]])
    assert model.delta_k(s, v) == pytest.approx(0.5 * 10 * (256 - 16))


def test_residuals_see_each_violated_constraint():
    s = ueejam.Scenario(T=40.0, dt=1.0)
    t = ueejam.straight_line(s)
    assert max(model.residuals(s, t.q, t.v, t.a).values()) < 1e-15
    q = t.q.copy()
    q[-1] += [0.0, 1.0]
    r = model.residuals(s, q, t.v, t.a)
    assert r["eq4"] == pytest.approx(1.0 / model.length_scale(s)) and r["eq1"] > 0
    slow = model.residuals(s, t.q, t.v * 0.1, t.a)
    assert slow["eq7"] == pytest.approx((3.0 - 2.5) / 3.0)


def test_evaluate_rejects_bad_arrays():
    s = ueejam.Scenario(T=40.0, dt=1.0)
    t = ueejam.straight_line(s)
    with pytest.raises(ValueError, match=r"q must have shape \(N, 2\) = \(40, 2\), got \(39, 2\)"):
        ueejam.evaluate(s, t.q[:-1], t.v, t.a)
    with pytest.raises(ValueError, match=r"v must be nonzero in every slot"):
        ueejam.evaluate(s, t.q, np.zeros_like(t.v), t.a)
    with pytest.raises(ValueError, match=r"a must be finite"):
        ueejam.evaluate(s, t.q, t.v, t.a * math.nan)


def test_kinematics_physical_moves_half_a_dt_squared_per_slot():
    """Constant acceleration a over a slot from v0 moves v0 dt + a dt^2 / 2; the printed (1) with (2), 3/2 a dt^2."""
    dt, v0, acc = 1.0, np.array([10.0, 0.0]), np.array([2.0, 0.0])
    v = np.array([v0 + acc * dt, v0 + 2 * acc * dt])  # v[1], v[2] by (2), from v[0] = v0
    a = np.array([acc, acc])
    start = (0.0, 0.0)
    physical_q = np.array([v0 * dt + acc * dt**2 / 2, 2 * v0 * dt + 2 * acc * dt**2])  # x(t) = v0 t + a t^2 / 2
    printed_q = np.cumsum(v * dt + a * dt**2 / 2, axis=0)
    for kin, q in (("physical", physical_q), ("paper", printed_q)):
        s = ueejam.Scenario(T=2.0, dt=dt, start=start, end=tuple(q[-1]), source=(0.0, 50.0), jammers=(), kinematics=kin)
        res = model.residuals(s, q, v, a)
        assert res["eq1"] < 1e-15 and res["eq3"] < 1e-15, kin
    assert np.linalg.norm(printed_q[-1] - physical_q[-1]) == pytest.approx(2 * np.linalg.norm(acc) * dt**2, rel=1e-12)


def test_kinematics_physical_solves_feasibly(small):
    s = small.replace(kinematics="physical")
    sol = ueejam.solve(s, "max-ee", start="over-source", guarantee=False)
    assert sol.metrics.max_residual <= 1e-6
    paper = model.residuals(s.replace(kinematics="paper"), sol.q, sol.v, sol.a)
    assert paper["eq1"] > 1e-4  # a trajectory that turns or brakes does not meet the printed (1)

"""The LoS/NLoS channel (ueejam.channel): validation, free-space identity, and the surrogates of (13) and (23)."""

from __future__ import annotations

import cvxpy as cp
import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

import ueejam
from ueejam import bounds, channel, model
from ueejam.subproblem import LENGTH_UNIT, ExpansionPoint, build

LOS_CHANNELS = [name for name in channel.CHANNELS if name != channel.FREE_SPACE]


def test_channel_is_validated_with_the_allowed_values():
    with pytest.raises(
        ValueError, match=r"channel must be .* or one of 'free-space', 'al-hourani-suburban', .*got 'rural'"
    ):
        ueejam.Scenario(channel="rural")
    with pytest.raises(ValueError, match="channel must be .* or one of"):
        channel.los_probability("urban", 100.0, 100.0)
    with pytest.raises(ValueError, match=r"channel must be .* or one of .*got \['free-space'\]"):
        ueejam.Scenario(channel=["free-space"])
    with pytest.raises(ValueError, match=r"AlHourani.environment must be one of 'suburban', 'urban'.*got 'rural'"):
        ueejam.AlHourani("rural")
    assert ueejam.Scenario().channel == ueejam.FreeSpace() and ueejam.Scenario().channel.name == "free-space"
    assert ueejam.Scenario(channel=ueejam.AlHourani("urban")) == ueejam.Scenario(channel="al-hourani-urban")
    s = ueejam.Scenario.from_dict({**ueejam.Scenario().to_dict(), "channel": "al-hourani-urban"})
    assert s.channel.name == "al-hourani-urban" and s.without_jammers().channel == ueejam.AlHourani("urban")


def test_a_los_channel_takes_jammers_in_disks_and_still_validates_the_radii():
    assert ueejam.Scenario(channel="al-hourani-urban", jammer_radius=50.0).jammer_radii.tolist() == [50.0]
    assert ueejam.Scenario(channel="al-hourani-urban", jammer_radius=0.0).jammer_radius == 0.0
    with pytest.raises(ValueError, match=r"jammer_radius must be >= 0, got -5"):
        ueejam.Scenario(channel="al-hourani-urban", jammer_radius=-5.0)


def test_printed_bound_height_is_rejected_with_a_los_channel(small):
    s = small.replace(channel="al-hourani-urban")
    t = ueejam.straight_line(s)
    with pytest.raises(ValueError, match="bound_height=False .* free-space channel only"):
        build(s, ExpansionPoint.at(s, t.q, t.v), "ee", bound_height=False)


def test_free_space_gains_are_the_papers_exactly(small):
    q = ueejam.straight_line(small).q
    np.testing.assert_array_equal(
        model.channel_gain(small, q, small.jammer_array),
        small.beta0 / model.distance_sq(q, small.jammer_array, small.H),
    )
    rho = np.array([0.0, 1e4, 1e6])
    np.testing.assert_array_equal(channel.inverse_gain_of_rho("free-space", rho, 100.0), rho + 1e4)
    assert np.all(bounds.curvature(ueejam.FreeSpace(), 100.0, 1e8, rho, "below") == 0)


@pytest.mark.parametrize("name", LOS_CHANNELS)
def test_mean_gain_lies_between_nlos_and_los(name):
    env = channel.CHANNELS[name]
    rho = np.linspace(0, 4e6, 200)
    p = channel.los_probability(name, rho, 100.0)
    assert np.all(np.diff(p) < 0) and np.all((p > 0) & (p < 1))  # LoS is likelier at higher elevation
    D = channel.inverse_gain_of_rho(name, rho, 100.0)
    assert np.all(np.diff(D) > 0)  # the inverse gain increases with the distance
    assert np.all(D >= (rho + 1e4) / env.k_los) and np.all(D <= (rho + 1e4) / env.k_nlos)


@pytest.mark.parametrize("name", LOS_CHANNELS)
def test_psi_slope_is_the_inverse_of_the_derivative_of_D(name):
    rho = np.array([25.0, 1e4, 2.5e5, 4e6])
    h = 1e-6 * rho
    D = lambda x: channel.inverse_gain_of_rho(name, x, 100.0)  # noqa: E731
    dD = (D(rho + h) - D(rho - h)) / (2 * h)
    np.testing.assert_allclose(channel.psi_slope(name, rho, 100.0), 1 / dD, rtol=1e-5)
    assert channel.psi_slope(name, 0.0, 100.0) == 0.0  # D has a cusp right above the node


@settings(max_examples=60, deadline=None)
@given(
    name=st.sampled_from(LOS_CHANNELS),
    H=st.floats(50.0, 300.0),
    side=st.sampled_from(["below", "above"]),
    node=st.tuples(st.floats(-1000.0, 1000.0), st.floats(-500.0, 1500.0)),
    r_f=st.floats(0.0, 1.0),
    r=st.lists(st.floats(0.0, 1.0), min_size=20, max_size=20),
)
def test_each_surrogate_is_a_global_bound_over_the_flight_area(name, H, side, node, r_f, r):
    """psi >= the source's surrogate ("below") and psi <= a jammer's ("above") at any distance the UAV can fly.

    The expansion point and the test points are drawn over the whole flight area (radius
    sqrt(rho_max)), half of them within 1.5 km of the node, where the curvature is.
    """
    s = ueejam.paper_case(4, H=H, channel=name)
    rho_max = bounds.flight_rho_max(s, node)
    radius = np.array([np.sqrt(rho_max), 1500.0])
    rho_f = (r_f * radius) ** 2
    rho = np.concatenate([(np.array(r) * radius[0]) ** 2, (np.array(r) * radius[1]) ** 2])
    b = bounds.psi_bound(s, node, rho_f, side)
    x = channel.inverse_gain_of_rho(name, rho, H)
    value = b(x[:, None])[:, 0]
    tol = 1e-9 * (rho + H**2)
    if side == "below":
        assert np.all(value <= rho + tol)  # rho_s(q) <= surrogate(x) implies D(rho_s) <= x
    else:
        assert np.all(value >= rho - tol)  # surrogate(d) <= rho_m implies d <= D(rho_m)
    # tight at the expansion point, with psi's slope there
    assert b(b.x_f)[0] == pytest.approx(rho_f[0], abs=1e-9 * (rho_f[0] + H**2))


@pytest.mark.parametrize("name", LOS_CHANNELS)
def test_curvature_is_not_raised_by_a_finer_grid(name, monkeypatch):
    s = ueejam.paper_case(4, channel=name)
    src = np.array(s.source)
    rho_f = np.array([0.0, 50.0, 300.0, 800.0, 2000.0, 6000.0]) ** 2
    rho_max = bounds.flight_rho_max(s, src)
    for side in ("below", "above"):
        c = bounds.curvature(s.channel, s.H, rho_max, rho_f, side)
        monkeypatch.setattr(bounds, "GRID_POINTS", 10 * bounds.GRID_POINTS)
        monkeypatch.setattr(bounds, "CURVATURE_MARGIN", 1.0)
        fine = bounds.curvature(s.channel, s.H, rho_max, rho_f, side)
        monkeypatch.undo()
        assert np.all(fine <= c * (1 + 1e-12))


def _set(sp, q, l, i, delta, tau=None):
    """Put values into the subproblem's variables (scaled units)."""
    var = sp.variables
    var["q"].value, var["l"].value, var["i"].value = q, l, i
    if delta is not None:
        var["delta"].value = delta


@pytest.mark.parametrize("name", LOS_CHANNELS)
def test_surrogates_are_tight_at_the_expansion_point_and_restrict_the_truth(small_two_jammers, name):
    s = small_two_jammers.replace(channel=name)
    t = ueejam.straight_line(s)
    point = ExpansionPoint.at(s, t.q, t.v)
    sp = build(s, point, "ee")
    _set(sp, t.q / LENGTH_UNIT, np.ones(s.N), np.ones(s.N), np.ones((s.N, s.M)))
    for label in ("(13)", "(23)"):
        for c in sp.constraints[label]:
            assert np.max(np.abs(c.violation())) < 1e-7, label  # every surrogate holds with equality there
    sol = sp.solve(ueejam.evaluate(s, t.q, t.v, t.a).table1_energy_efficiency)
    # the solution's slacks are feasible for the true constraints (13) and (20)
    assert np.all(sol.L * (1 + 1e-6) >= 1 / model.signal_power(s, sol.q))
    assert np.all(sol.d <= model.inverse_gain(s, sol.q, s.jammer_array) * (1 + 1e-6))
    m = ueejam.evaluate(s, sol.q, sol.v, sol.a)
    assert sol.numerator <= m.table1_throughput_kbit * (1 + 1e-9)


def test_the_general_surrogates_reduce_to_the_papers_in_free_space(small_two_jammers):
    """With psi(x) = x - H^2 and c = 0 the channel's (13) and (23) are the paper's: same solution."""
    s = small_two_jammers
    t = ueejam.straight_line(s)
    point = ExpansionPoint.at(s, t.q, t.v)
    lam = ueejam.evaluate(s, t.q, t.v, t.a).table1_energy_efficiency
    sp = build(s, point, "ee")
    ref = sp.solve(lam)
    var = sp.variables
    con = dict(sp.constraints)
    con["(13)"] = bounds.source_constraint(s, point.q, var["q"], var["l"], LENGTH_UNIT)
    con["(23)"] = bounds.jammer_constraint(s, point.q, var["q"], var["delta"], LENGTH_UNIT)
    sp.problem = cp.Problem(sp.problem.objective, [c for group in con.values() for c in group])
    alt = sp.solve(lam)
    assert alt.objective == pytest.approx(ref.objective, rel=1e-6)
    np.testing.assert_allclose(alt.q, ref.q, atol=0.05)  # metres: the solver's tolerance, not the model


@pytest.mark.parametrize("name", ["al-hourani-urban", "al-hourani-highrise"])
def test_every_algorithm_works_climbs_and_keeps_the_guarantee(small, name):
    s = small.replace(channel=name)
    climbs = []
    bench = {alg: ueejam.solve(s, alg) for alg in ("max-throughput", "max-ee-no-jamming")}
    sol = ueejam.solve(
        s,
        "max-ee",
        benchmarks=list(bench.values()),
        callback=lambda it, traj: climbs.append((it.index, it.true_objective)),
    )
    for b in (*bench.values(), sol):
        assert b.metrics.max_residual < 1e-6 and b.scenario.channel.name == name
    assert sol.metrics.table1_energy_efficiency >= max(b.metrics.table1_energy_efficiency for b in bench.values())
    runs = np.split(np.array([v for _, v in climbs]), [k for k, (i, _) in enumerate(climbs) if i == 1 and k])
    assert len(runs) >= 2
    for values in runs:  # the true EE never falls within one SCA run (each start, each stage)
        assert np.all(np.diff(values) >= -1e-9 * np.abs(values[:-1])), values


@pytest.mark.parametrize("name", LOS_CHANNELS)
def test_the_design_for_a_channel_beats_the_free_space_design_flown_in_it(small, small_solutions, name):
    s = small.replace(channel=name)
    own = ueejam.solve(s, "max-ee", guarantee=False)  # the SCA design alone, no benchmark runs
    free = small_solutions["max-ee"]  # designed for free space
    under = ueejam.evaluate(s, free.q, free.v, free.a)
    assert own.metrics.table1_energy_efficiency >= under.table1_energy_efficiency
    assert max(own.metrics.max_residual, under.max_residual) < 1e-6

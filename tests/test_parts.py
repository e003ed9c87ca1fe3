"""The model as parts: each part's own defaults and checks, the shortcuts, the silent cases refused or warned,
the no-fly zone, the least-energy objective, and one test over the product of the parts."""

from __future__ import annotations

import itertools
import subprocess
import sys
import warnings

import numpy as np
import pytest

import ueejam
from ueejam import robust
from ueejam.subproblem import ExpansionPoint, template

ZONE = ueejam.NoFlyZone(center=(-250.0, 500.0), radius=150.0)  # the zone of the Algorithm 1 page's exercise


# ----------------------------------------------------------------- parts and shortcuts


def test_a_scenario_is_made_of_parts_and_the_names_are_shortcuts():
    parts = ueejam.Scenario(
        aircraft=ueejam.RotaryWing(v_max=30.0),
        channel=ueejam.AlHourani("urban"),
        jammers=ueejam.Jammers([(0.0, 0.0), (100.0, 0.0)], powers=0.2, radius=20.0),
    )
    names = ueejam.Scenario(
        aircraft="rotary-wing", v_max=30.0, channel="al-hourani-urban", jammers=[(0, 0), (100, 0)], P_m=0.2,
        jammer_radius=20.0,
    )  # fmt: skip
    assert parts == names and hash(parts) == hash(names)
    assert ueejam.Scenario.from_dict(parts.to_dict()) == parts
    assert parts.v_min == 0.0 and parts.aircraft.v_max == 30.0 and parts.aircraft.hover_induced_velocity == 4.03
    fixed = ueejam.Scenario()
    assert not hasattr(fixed.aircraft, "blade_profile_power")  # a fixed-wing scenario holds no rotary-wing field
    assert not hasattr(fixed, "c1") and not hasattr(fixed, "rho")  # an aircraft's field is the aircraft's
    with pytest.raises(ValueError, match=r"c1 is a field of the fixed-wing aircraft, not of 'rotary-wing'"):
        ueejam.Scenario(aircraft="rotary-wing", c1=1e-3)
    with pytest.raises(ValueError, match=r"unknown scenario field\(s\) speed"):
        ueejam.Scenario(speed=3.0)


def test_changing_the_aircraft_takes_its_defaults_and_keeps_what_was_changed():
    s = ueejam.paper_case(1, v_max=60.0)
    rotary = s.replace(aircraft="rotary-wing")
    assert rotary.v_min == 0.0 and rotary.v_max == 60.0  # its own least speed; the changed limit kept
    assert rotary.replace(aircraft="fixed-wing").v_min == 3.0
    assert s.replace(aircraft="rotary-wing", v_min=2.0).v_min == 2.0


def test_a_scenario_file_names_what_differs_from_its_parts_defaults_so_the_aircraft_can_change(tmp_path):
    res = subprocess.run([sys.executable, "-m", "ueejam", "scenario", "1"], capture_output=True, text=True)
    assert res.returncode == 0, res.stderr
    assert "v_min" not in res.stdout and "c1" not in res.stdout and "aircraft = 'fixed-wing'" in res.stdout
    path = tmp_path / "case1.toml"
    path.write_text(res.stdout)
    fixed = ueejam.Scenario.from_file(path)
    assert fixed == ueejam.paper_case(1)
    rotary = ueejam.Scenario.from_dict({**fixed.to_dict(), "aircraft": "rotary-wing"})
    assert rotary.v_min == 0.0  # the file does not pin the fixed-wing UAV's 3 m/s: the rotary-wing UAV can hover


def test_the_subproblem_iterates_over_the_parts_and_stays_dpp():
    s = ueejam.paper_case(3, T=20.0, dt=2.0, channel="al-hourani-urban", jammer_radius=30.0, constraints=(ZONE,))
    for objective in (ueejam.MaxEE(), ueejam.MaxThroughput(), ueejam.LeastEnergy(min_kbit=100.0)):
        sp = template(s, objective)
        assert sp.problem.is_dpp() and ZONE.label in sp.constraints
        assert ("floor" in sp.constraints) == isinstance(objective, ueejam.LeastEnergy)


# ----------------------------------------------------------------- silent numbers, refused or warned


def test_a_mass_with_free_end_velocities_is_refused_unless_opted_in_by_name():
    with pytest.raises(ValueError, match=r"mass = 2 kg with free v_start and v_end: .* v_start=\(30, 0\), v_end="):
        ueejam.paper_case(1, mass=2.0)
    with pytest.raises(ValueError, match=r"mass = 2 kg with free v_end"):
        ueejam.paper_case(1, mass=2.0, v_start=(30.0, 0.0))
    fixed = ueejam.paper_case(1, mass=2.0, v_start=(30.0, 0.0), v_end=(30.0, 0.0))
    free = ueejam.paper_case(1, mass=2.0, free_end_velocities=True)  # the paper's free ones, by name
    assert fixed.mass == free.mass == 2.0
    t = ueejam.straight_line(free)
    m = ueejam.evaluate(free, t.q, t.v, t.a)
    assert m.delta_k_j == pytest.approx(0.0, abs=1e-9)  # Metrics reports Delta_K (0 at constant velocity)


@pytest.mark.parametrize(
    "changes, message",
    [
        (dict(beta0_db=60.0), r"beta0_db = 60 is far outside \[-100, -20\]: .*its sign lost, or a linear value\?"),
        (dict(beta0_db=1e-6), r"beta0_db = 1e-06 is far outside \[-100, -20\]"),
        (dict(noise_dbm_per_hz=-119.0), r"noise_dbm_per_hz = -119 .*the total noise power N0 B in dBm by mistake\?"),
        (dict(bandwidth=0.1), r"bandwidth = 0.1 is far outside \[1000, 1e\+10\]: .*in kHz or MHz by mistake\?"),
        (dict(c1=9.26), r"c1 = 9.26 is far outside \[1e-06, 0.1\]: .*a power of ten lost\?"),
        (dict(H=0.12), r"H = 0.12 is far outside \[1, 20000\]: H is in metres: a height in km by mistake\?"),
    ],
)
def test_a_likely_unit_slip_warns_once_naming_it(changes, message):
    with pytest.warns(UserWarning, match=message) as caught:
        s = ueejam.paper_case(1, **changes)
        s.replace(dt=2.0).without_jammers()  # derived scenarios do not warn again
    assert len([w for w in caught if "far outside" in str(w.message)]) == 1
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        ueejam.paper_case(1)  # the paper's values are all typical


# ----------------------------------------------------------------- the no-fly zone


def test_the_zone_is_in_the_residuals_the_starts_and_the_plot():
    s = ueejam.paper_case(1, T=100.0, dt=2.0, constraints=(ZONE,))
    inside = np.array([[-250.0, 500.0]] * s.N)
    assert ZONE.residual(s, inside) == pytest.approx(1.0)
    start = ueejam.over_source(s.replace(constraints=()))
    assert np.min(ZONE.clearance(start.q)) < 0  # this start crosses the zone
    with pytest.raises(ValueError, match=r"constraint no-fly zone \(-250, 500\) r=150 is violated"):
        ueejam.solve(s, "max-ee", start=start, cache=False)
    repaired = ueejam.initial.respect_constraints(s, start)
    assert np.min(ZONE.clearance(repaired.q)) >= 0 and ueejam.evaluate(s, *_qva(repaired)).max_residual < 1e-6
    import matplotlib

    matplotlib.use("Agg")
    from matplotlib import pyplot as plt

    fig, ax = plt.subplots()
    ZONE.draw(ax)
    assert len(ax.patches) == 1
    plt.close(fig)
    with pytest.raises(ValueError, match=r"NoFlyZone.radius must be > 0, got -1"):
        ueejam.NoFlyZone((0.0, 0.0), -1.0)


def _qva(t):
    return t.q, t.v, t.a


@pytest.mark.slow
def test_the_default_solve_with_the_zone_avoids_the_straight_start_s_poor_optimum():
    s = ueejam.paper_case(1, dt=2.0)
    zoned = s.replace(constraints=(ZONE,))
    free = ueejam.solve(s, "max-ee", cache=False).metrics.table1_energy_efficiency
    straight = ueejam.solve(zoned, "max-ee", start="straight", guarantee=False, cache=False)
    best = ueejam.solve(zoned, "max-ee", cache=False)
    assert np.min(ZONE.clearance(best.q)) >= -1e-6 and best.metrics.max_residual < 1e-6
    assert straight.metrics.table1_energy_efficiency < 0.95 * free  # SCA from the straight line: a poor optimum
    assert best.metrics.table1_energy_efficiency > 0.99 * free  # the default finds one within 1 % of no zone


# ----------------------------------------------------------------- the least-energy objective


def test_least_energy_delivers_its_floor_with_less_energy_than_max_ee():
    s = ueejam.paper_case(1, T=60.0, dt=2.0)
    ee = ueejam.solve(s, ueejam.MaxEE(), cache=False)
    floor = 0.8 * ee.metrics.throughput_kbit
    least = ueejam.solve(s, ueejam.LeastEnergy(min_kbit=floor), cache=False)
    assert least.algorithm == "least-energy" and least.objective == ueejam.LeastEnergy(min_kbit=floor)
    assert least.metrics.throughput_kbit >= floor * (1 - 1e-6)
    assert least.metrics.energy_j < ee.metrics.energy_j  # Max EE's design delivers the floor too, with more energy
    assert least.metrics.max_residual < 1e-6


def test_least_energy_climbs_to_its_floor_from_a_start_below_it():
    s = ueejam.paper_case(1, T=60.0, dt=2.0)
    straight = ueejam.straight_line(s)
    below = ueejam.evaluate(s, *_qva(straight)).throughput_kbit
    floor = 1.5 * below
    least = ueejam.solve(s, ueejam.LeastEnergy(min_kbit=floor), start="straight", cache=False)
    assert least.metrics.throughput_kbit >= floor * (1 - 1e-6)
    with pytest.raises(ValueError, match=r"LeastEnergy\(min_kbit=1e\+09\): .* below the floor"):
        ueejam.solve(s, ueejam.LeastEnergy(min_kbit=1e9), start="straight", cache=False)
    with pytest.raises(ValueError, match=r"LeastEnergy.min_kbit must be > 0, got -1"):
        ueejam.LeastEnergy(min_kbit=-1.0)
    with pytest.raises(ValueError, match=r"unknown algorithm 'least'; choose one of max-ee"):
        ueejam.solve(s, "least")


def test_the_floor_keys_the_result_cache(tmp_path):
    s = ueejam.paper_case(1, T=40.0, dt=2.0)
    cache = ueejam.ResultCache(tmp_path)
    a = cache.solve(s, ueejam.LeastEnergy(min_kbit=2000.0), start="straight")
    assert cache.is_cached(s, ueejam.LeastEnergy(min_kbit=2000.0), start="straight")
    assert not cache.is_cached(s, ueejam.LeastEnergy(min_kbit=2500.0), start="straight")
    assert a.metrics.throughput_kbit >= 2000.0 * (1 - 1e-6)


# ----------------------------------------------------------------- the product of the parts

PRODUCT = list(
    itertools.product(
        ("fixed-wing", "rotary-wing"),
        ("free-space", "al-hourani-urban", "al-hourani-highrise"),
        (0.0, 60.0),
        ("max-ee", "least-energy"),
        (False, True),
    )
)


@pytest.mark.slow
@pytest.mark.parametrize("aircraft, channel, radius, objective, zoned", PRODUCT)
def test_every_combination_of_the_parts_solves_feasibly(aircraft, channel, radius, objective, zoned):
    s = ueejam.paper_case(
        1,
        T=40.0,
        dt=2.0,
        start=(-200.0, 0.0),
        end=(200.0, 0.0),
        source=(0.0, 400.0),
        aircraft=aircraft,
        channel=channel,
        jammer_radius=radius,
        constraints=(ueejam.NoFlyZone((-100.0, 200.0), 60.0),) if zoned else (),
    )
    goal = ueejam.MaxEE() if objective == "max-ee" else ueejam.LeastEnergy(min_kbit=0.5 * _straight_kbit(s))
    sol = ueejam.solve(s, goal, cache=False)
    assert sol.metrics.max_residual < 1e-6  # (1)-(7) and the zone, under evaluate
    if isinstance(goal, ueejam.LeastEnergy):
        assert sol.worst_case_metrics.throughput_kbit >= goal.min_kbit * (1 - 1e-6)
    if radius > 0:  # a robust design holds its worst case over sampled placements
        placements = robust.sample_placements(s, 50, seed=1)
        ee = robust.placement_efficiency(s, sol.q, sol.v, sol.a, placements)
        assert np.min(ee) >= sol.worst_case_metrics.energy_efficiency * (1 - 1e-9)


def _straight_kbit(s: ueejam.Scenario) -> float:
    free = s.replace(constraints=())
    t = ueejam.straight_line(free)
    return ueejam.evaluate_worst_case(free, *_qva(t)).throughput_kbit


def test_expansion_points_of_every_part_have_their_slots():
    s = ueejam.paper_case(4, T=20.0, dt=2.0)
    t = ueejam.straight_line(s)
    p = ExpansionPoint.at(s, t.q, t.v)
    assert p.d.shape == (s.N, s.M) and p.I.shape == (s.N,)

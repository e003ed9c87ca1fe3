"""The rotary-wing UAV (beyond the paper): its power model, the slack bound, solves and references."""

from __future__ import annotations

import numpy as np
import pytest

import ueejam
from ueejam import aircraft, analysis, initial, model, subproblem
from ueejam.aircraft import RotaryWing, induced_slack, slack_bound

ROTARY = RotaryWing()


@pytest.fixture(scope="module")
def short() -> ueejam.Scenario:
    """Case 1's start, end and jammer, the source at (0, 500) m, a rotary-wing UAV, T = 100 s, 2 s slots (N = 50)."""
    return ueejam.Scenario(T=100.0, dt=2.0, source=(0.0, 500.0), aircraft="rotary-wing")


def zeng_power(s, V):
    """The printed formula, with the subtraction as written (an independent transcription)."""
    V = np.asarray(V, dtype=float)
    induced = np.sqrt(
        np.sqrt(1 + V**4 / (4 * s.aircraft.hover_induced_velocity**4))
        - V**2 / (2 * s.aircraft.hover_induced_velocity**2)
    )
    return (
        s.aircraft.blade_profile_power * (1 + 3 * V**2 / s.aircraft.tip_speed**2)
        + s.aircraft.induced_hover_power * induced
        + 0.5
        * s.aircraft.fuselage_drag_ratio
        * s.aircraft.air_density
        * s.aircraft.rotor_solidity
        * s.aircraft.rotor_area
        * V**3
    )


# ----------------------------------------------------------------- the scenario


def test_defaults_and_least_speed_per_aircraft():
    fixed, rotary = ueejam.Scenario(), ueejam.Scenario(aircraft="rotary-wing")
    assert fixed.aircraft.name == "fixed-wing" and fixed.v_min == 3.0  # the paper's
    assert rotary.v_min == 0.0  # hovering allowed
    assert ueejam.Scenario(aircraft="rotary-wing", v_min=2.0).v_min == 2.0
    assert ueejam.Scenario.from_dict(rotary.to_dict()) == rotary


@pytest.mark.parametrize(
    "fields, message",
    [
        (dict(aircraft="helicopter"), r"aircraft must be one of 'fixed-wing', 'rotary-wing', got 'helicopter'"),
        (dict(v_min=0.0), r"v_min must be > 0 for a fixed-wing UAV"),
        (dict(aircraft="rotary-wing", v_min=-1.0), r"v_min must be >= 0, got -1"),
        (dict(aircraft="rotary-wing", P0=0.0), r"blade_profile_power \(P0\) must be > 0, got 0"),
        (dict(aircraft="rotary-wing", v0=-4.0), r"hover_induced_velocity \(v0\) must be > 0, got -4"),
        (dict(aircraft="rotary-wing", rotor_area="big"), r"rotor_area must be a real number"),
    ],
)
def test_bad_rotary_input_names_the_field(fields, message):
    with pytest.raises(ValueError, match=message):
        ueejam.Scenario(**fields)


# ----------------------------------------------------------------- the power model


def test_power_is_the_printed_formula_and_hover_power_is_p0_plus_pi(short):
    V = np.linspace(0.0, 60.0, 121)
    np.testing.assert_allclose(short.aircraft.level_power(V), zeng_power(short, V), rtol=1e-12)
    assert short.aircraft.level_power(0.0) == pytest.approx(
        short.aircraft.blade_profile_power + short.aircraft.induced_hover_power, rel=1e-15
    )
    v = np.column_stack([V, np.zeros_like(V)])
    np.testing.assert_allclose(model.propulsion_power(short, v, np.ones_like(v)), zeng_power(short, V), rtol=1e-12)


def test_default_parameters_follow_from_zeng_xu_zhangs_primitives():
    s = ueejam.Scenario(aircraft="rotary-wing")
    W, R, Omega, delta, k = 20.0, 0.4, 300.0, 0.012, 0.1  # their weight, rotor radius, blade speed, ...
    assert s.aircraft.blade_profile_power == pytest.approx(
        delta / 8 * s.aircraft.air_density * s.aircraft.rotor_solidity * s.aircraft.rotor_area * Omega**3 * R**3,
        abs=0.01,
    )
    assert s.aircraft.induced_hover_power == pytest.approx(
        (1 + k) * W**1.5 / np.sqrt(2 * s.aircraft.air_density * s.aircraft.rotor_area), abs=0.01
    )
    assert s.aircraft.hover_induced_velocity == pytest.approx(
        np.sqrt(W / (2 * s.aircraft.air_density * s.aircraft.rotor_area)), abs=0.005
    )
    assert s.aircraft.tip_speed == pytest.approx(Omega * R)
    assert s.aircraft.rotor_area == pytest.approx(np.pi * R**2, abs=5e-4)


def test_max_endurance_and_max_range_speeds_minimise_power_and_energy_per_metre(short):
    V = np.linspace(0.01, short.v_max, 200001)
    P = zeng_power(short, V)
    assert short.aircraft.max_endurance_speed() == pytest.approx(V[np.argmin(P)], abs=1e-3)
    assert short.aircraft.max_range_speed() == pytest.approx(V[np.argmin(P / V)], abs=1e-3)
    assert 0 < short.aircraft.max_endurance_speed() < short.aircraft.max_range_speed()


def test_evaluate_accepts_hovering_for_rotary_wing_only(short):
    N = short.N
    q = np.tile(np.array(short.source), (N, 1))
    zero = np.zeros((N, 2))
    m = ueejam.evaluate(short, q, zero, zero)
    assert m.energy_j == pytest.approx(
        short.T * (short.aircraft.blade_profile_power + short.aircraft.induced_hover_power), rel=1e-12
    )
    assert m.residuals["eq7"] == 0.0
    with pytest.raises(ValueError, match="v must be nonzero in every slot"):
        ueejam.evaluate(short.replace(aircraft="fixed-wing", v_min=3.0), q, zero, zero)


# ----------------------------------------------------------------- the slack bound


def test_slack_satisfies_its_constraint_with_equality():
    V = np.linspace(0.0, 80.0, 401)
    y = induced_slack(V, 4.03)
    np.testing.assert_allclose(y**2 + V**2 / 4.03**2, 1 / y**2, rtol=1e-12)


def test_slack_bound_value_and_gradient_at_the_expansion_point():
    v0, y_f, v_f = 4.03, 0.6, np.array([[3.0, -2.0]])
    f = lambda y, v: y**2 + np.sum(v**2, axis=1) / v0**2  # noqa: E731 (the convex large side)
    assert slack_bound(y_f, v_f, [y_f], v_f, v0)[0] == pytest.approx(f(y_f, v_f)[0], rel=1e-14)
    h = 1e-6
    for dy, dv in ((h, [0, 0]), (0, [h, 0]), (0, [0, h])):
        dv = np.array([dv], dtype=float)
        slope_f = (f(y_f + dy, v_f + dv) - f(y_f - dy, v_f - dv))[0] / (2 * h)
        slope_b = slack_bound(y_f + dy, v_f + dv, [y_f], v_f, v0) - slack_bound(y_f - dy, v_f - dv, [y_f], v_f, v0)
        assert slope_b[0] / (2 * h) == pytest.approx(slope_f, rel=1e-6, abs=1e-9)


def test_slack_bound_is_below_the_function_over_a_grid_of_speeds():
    v0 = 4.03
    rng = np.random.default_rng(5)
    for V_f in (0.0, 5.0, 18.3, 40.0):
        y_f = induced_slack(V_f, v0)
        v_f = np.array([[V_f, 0.0]])
        for V in np.linspace(0.0, 60.0, 61):
            for angle in rng.uniform(0, 2 * np.pi, 4):
                v = V * np.array([[np.cos(angle), np.sin(angle)]])
                y = np.linspace(0.0, 2.0, 41)
                lower = slack_bound(
                    y, np.repeat(v, y.size, axis=0), np.full(y.size, y_f), np.repeat(v_f, y.size, 0), v0
                )
                assert np.all(lower <= y**2 + V**2 / v0**2 + 1e-12)


def test_slack_bound_makes_the_induced_power_an_upper_bound(short):
    """Any y allowed by 1/y^2 <= bound has y >= y(V): Pi y over-estimates the induced power."""
    v0 = short.aircraft.hover_induced_velocity
    for V_f in (0.0, 7.0, 25.0):
        y_f, v_f = induced_slack(V_f, v0), np.array([[V_f, 0.0]])
        for V in np.linspace(0.0, 40.0, 41):
            v = np.array([[V, 0.0]])
            y = np.linspace(1e-3, 2.0, 20001)
            ok = 1 / y**2 <= slack_bound(
                y, np.repeat(v, y.size, 0), np.full(y.size, y_f), np.repeat(v_f, y.size, 0), v0
            )
            if ok.any():
                assert y[ok].min() >= induced_slack(V, v0) - 1e-3


def test_subproblem_energy_bounds_the_true_energy_and_is_tight_at_the_point(short):
    start = initial.hover_source(short.without_jammers())
    point = subproblem.ExpansionPoint.at(short, start.q, start.v)
    sp = subproblem.build(short, point)
    lam = ueejam.evaluate(short, start.q, start.v, start.a).table1_energy_efficiency
    sol = sp.solve(lam)
    assert sol.objective >= -1e-6  # the expansion point is feasible with F = 0
    assert sol.denominator >= model.energy(short, sol.v, sol.a) * (1 - 1e-6)  # E~ >= E_UAV
    # at the expansion point, the bound's power equals the true power
    y_f = induced_slack(np.linalg.norm(start.v, axis=1), short.aircraft.hover_induced_velocity)
    sp.variables["v"].value = start.v / subproblem.SPEED_UNIT
    sp.variables["y"].value = y_f
    assert float(sp.denominator.value) == pytest.approx(model.energy(short, start.v, start.a), rel=1e-9)


# ----------------------------------------------------------------- starts and references


def test_hover_starts_are_feasible_and_refused_for_fixed_wing(short):
    for build in (initial.hover_source, initial.hover_best):
        traj = build(short)
        assert ueejam.evaluate(short, traj.q, traj.v, traj.a).max_residual <= 1e-6
    hover = initial.hover_source(short)
    assert analysis.hover_time(short, hover.q, hover.v, near=10.0, slow=0.5) > 0
    with pytest.raises(ValueError, match=r"needs aircraft='rotary-wing' with v_min = 0, got aircraft='fixed-wing'"):
        initial.hover_source(ueejam.Scenario(T=100.0, dt=2.0))
    with pytest.raises(ValueError, match=r"got aircraft=.rotary-wing., v_min=2"):
        initial.hover_source(short.replace(v_min=2.0))


@pytest.mark.parametrize("algorithm", ueejam.ALGORITHMS)
def test_short_rotary_solves_are_feasible(short, algorithm):
    sol = ueejam.solve(short, algorithm)
    assert sol.metrics.max_residual <= 1e-6
    assert np.all(np.isfinite(sol.metrics.power_w))


def test_no_jammer_design_beats_the_hover_and_straight_references(short):
    s = short.without_jammers()
    refs = initial.no_jammer_references(s)
    ref_ee = {k: ueejam.evaluate(s, t.q, t.v, t.a).table1_energy_efficiency for k, t in refs.items()}
    for t in refs.values():
        assert ueejam.evaluate(s, t.q, t.v, t.a).max_residual <= 1e-6
    sol = ueejam.solve(s, "max-ee")
    assert sol.metrics.max_residual <= 1e-6
    assert sol.metrics.table1_energy_efficiency >= max(ref_ee.values()) * (1 - 1e-9)


@pytest.mark.parametrize("case", [1, 2, 3, 4])
def test_table1_rotary_max_ee_is_feasible_and_beats_every_reference(case):
    s = ueejam.paper_case(case, aircraft="rotary-wing", dt=2.0)
    bench = {alg: ueejam.solve(s, alg) for alg in ueejam.BENCHMARKS}
    sol = ueejam.solve(s, "max-ee", benchmarks=list(bench.values()))
    assert sol.metrics.max_residual <= 1e-6
    refs = initial.no_jammer_references(s)
    others = [b.metrics.table1_energy_efficiency for b in bench.values()]
    others += [ueejam.evaluate(s, t.q, t.v, t.a).table1_energy_efficiency for t in refs.values()]
    assert sol.metrics.table1_energy_efficiency >= max(others) * (1 - 1e-9)


def test_aircraft_hook_is_the_only_difference_in_the_subproblem(short):
    fixed = short.replace(aircraft="fixed-wing", v_min=3.0)
    traj = initial.straight_line(fixed)
    for s, slack in ((fixed, "tau"), (short, "y")):
        sp = subproblem.build(s, subproblem.ExpansionPoint.at(s, traj.q, traj.v))
        assert sp.variables[slack] is not None
        assert ("(18)" in sp.constraints) == (s.aircraft.name == "fixed-wing")
    assert short.aircraft.hovers and not fixed.aircraft.hovers


# ----------------------------------------------------------------- the explorer


def test_explorer_offers_the_aircraft():
    from ueejam.classroom.explorer import Explorer

    ex = Explorer(T=60.0, dt=2.0, aircraft="rotary-wing", algorithms=["max-ee-no-jamming"])
    assert ex.scenario().aircraft.name == "rotary-wing" and ex.scenario().v_min == 0.0
    assert ex.update(), ex.error
    first = ex.results["max-ee-no-jamming"]
    assert first.scenario.aircraft.name == "rotary-wing" and first.metrics.max_residual <= 1e-6
    ex.set(aircraft="fixed-wing")  # back to the base's aircraft and its v_min
    assert ex.scenario() == ueejam.Scenario(T=60.0, dt=2.0)
    assert ex.update(), ex.error
    assert ex.records["max-ee-no-jamming"].how == "cold"  # another power model: no warm start
    ex.set(aircraft="blimp")
    assert not ex.update()
    assert "aircraft must be one of 'fixed-wing', 'rotary-wing', got 'blimp'" in ex.error


def test_explorer_widget_has_the_aircraft_dropdown():
    from ueejam.classroom.explorer import Explorer
    from ueejam.classroom.widgets import ExplorerApp

    app = ExplorerApp(Explorer(T=60.0, dt=2.0), start=False)
    assert [value for _, value in app.aircraft.options] == list(aircraft.AIRCRAFT_NAMES)
    assert app.aircraft.value == "fixed-wing"
    app.explorer.set(aircraft="rotary-wing")
    assert app.explorer.scenario().v_min == 0.0


# ----------------------------------------------------------------- the chapter


@pytest.mark.notebook
def test_rotary_wing_chapter(executed):
    """The chapter notebooks/rotary-wing.ipynb: the bound's checks, Table I flown, the references."""
    from notebook_support import glued, images

    nb, _ = executed("rotary-wing")
    g = glued(nb)
    for name in ("blade_profile_power", "induced_hover_power", "hover_induced_velocity", "tip_speed"):
        # Zeng, Xu and Zhang's values follow from their primitives
        assert g[f"rw_derived_{name}"] == pytest.approx(getattr(ueejam.RotaryWing(), name), abs=0.01)
    assert 10.0 < g["rw_v_me"] < g["rw_v_mr"] < 20.0  # the two speeds, computed on the page
    assert g["rw_hover_power"] == pytest.approx(79.86 + 88.63)
    # the slack: exact at y(V), its tangent below the large side, the induced power bounded above
    assert g["rw_equality_err"] <= 1e-12
    assert g["rw_bound_below"] == "yes" and g["rw_induced_above"] == "yes"
    assert g["rw_bound_tight_err"] <= 1e-6 and g["rw_value_err"] <= 1e-12 and g["rw_grad_err"] <= 1e-6
    assert g["rw_jensen_bad"] > 0  # the induced term is not convex
    # Table I flown: feasible, Max EE the best, and at least both no-jammer references
    assert g["rw_max_res"] <= 1e-6 and g["rw_ee_best"] == "yes" and g["rw_refs_hold"] == "yes"
    assert g["rw_refs_gain_min"] >= 0
    # exercises: the student's bound equals the library's; around a hover the bound forces y >= 1
    assert g["rw_ex_diff"] <= 1e-12 and g["rw_ex_y"] >= g["rw_ex_y_true"]
    assert g["rw_ex_hover_y_min"] == pytest.approx(1.0, abs=1e-6)
    assert g["rw_ex_slope_err"] <= 1e-5
    assert len(images(nb)) >= 3

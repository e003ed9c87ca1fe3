"""Scenario: defaults, paper cases, files, and a clear error for every bad value."""

from __future__ import annotations

import json
import math
import warnings

import numpy as np
import pytest

from ueejam import Scenario, paper_case


def test_defaults_are_section_iv():
    s = Scenario()
    assert (s.T, s.dt, s.N, s.H, s.M) == (150.0, 0.5, 300, 100.0, 1)
    assert s.source == (0.0, 1000.0) and s.start == (-500.0, 0.0) and s.end == (500.0, 0.0)
    # sigma^2 = N0 B = -169 dBm/Hz + 50 dB-Hz = -119 dBm
    assert 10 * math.log10(s.noise_power * 1e3) == pytest.approx(-119.0, abs=1e-9)
    assert s.beta0 == pytest.approx(1e-6, rel=1e-12)
    assert s.mass == 0.0 and s.v_start is None and s.v_end is None


@pytest.mark.parametrize("k, T, M", [(1, 150.0, 1), (2, 200.0, 1), (3, 200.0, 2), (4, 200.0, 3)])
def test_paper_cases(k, T, M):
    s = paper_case(k)
    assert (s.T, s.M) == (T, M)
    assert s.jammers[:M] == ((0.0, 0.0), (500.0, 500.0), (300.0, 800.0))[:M]


def test_paper_case_overrides_and_bad_case():
    assert paper_case(2, dt=2.0).N == 100
    with pytest.raises(ValueError, match=r"case must be one of 1, 2, 3, 4"):
        paper_case(5)


def test_per_jammer_powers():
    s = Scenario(jammers=[(0, 0), (10, 10)], P_m=[0.1, 0.2])
    np.testing.assert_array_equal(s.jammer_powers, [0.1, 0.2])
    assert Scenario(jammers=[(0, 0), (10, 10)]).jammer_powers.tolist() == [0.1, 0.1]


def test_without_jammers_is_shared_by_cases_2_to_4():
    designs = {paper_case(k).without_jammers() for k in (2, 3, 4)}
    assert len(designs) == 1 and next(iter(designs)).M == 0


def test_without_jammers_does_not_depend_on_their_power_or_radii():
    s = Scenario(jammers=[(0, 0), (10, 10)], P_m=[0.1, 0.2], jammer_radius=[5, 50])
    assert s.without_jammers() == s.replace(P_m=2.0, jammer_radius=0.0).without_jammers() == Scenario(jammers=())


def test_scenario_is_frozen_and_hashable():
    s = Scenario()
    with pytest.raises(AttributeError):
        s.T = 10.0  # type: ignore[misc]
    assert hash(s) == hash(Scenario())


def test_toml_and_json_files(tmp_path):
    toml = tmp_path / "case.toml"
    toml.write_text("T = 200.0\njammers = [[0, 0], [500, 500]]\nP_m = [0.1, 0.05]\n")
    s = Scenario.from_file(toml)
    assert s.T == 200.0 and s.jammers == ((0.0, 0.0), (500.0, 500.0)) and s.P_m == (0.1, 0.05)
    js = tmp_path / "case.json"
    js.write_text(json.dumps(paper_case(3).to_dict()))
    assert Scenario.from_file(js) == paper_case(3)


def test_file_rejects_unknown_keys_and_suffix(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("T = 200.0\nvmax = 50\n")
    with pytest.raises(ValueError, match=r"unknown scenario field\(s\) vmax; allowed: T, dt"):
        Scenario.from_file(bad)
    other = tmp_path / "case.yaml"
    other.write_text("T: 1")
    with pytest.raises(ValueError, match=r"must end in \.toml or \.json"):
        Scenario.from_file(other)


BAD = [
    (dict(T=0.0), r"T must be > 0, got 0"),
    (dict(T=-150.0), r"T must be > 0"),
    (dict(dt=0.0), r"dt must be > 0"),
    (dict(T=float("nan")), r"T must be finite"),
    (dict(dt=float("inf")), r"dt must be finite"),
    (dict(T=150.2), r"T must be a whole number \(at least 2\) of slots of dt"),
    (dict(H=-100.0), r"H must be > 0"),
    (dict(P_s=0.0), r"P_s must be > 0"),
    (dict(P_m=-0.1), r"P_m must be > 0"),
    (dict(P_m=[0.1, 0.2]), r"P_m must be one power or one per jammer \(1 values\), got 2"),
    (dict(bandwidth=0.0), r"bandwidth must be > 0"),
    (dict(v_max=0.0), r"v_max must be > 0"),
    (dict(v_min=-3.0), r"v_min must be > 0"),
    (dict(a_max=0.0), r"a_max must be > 0"),
    (dict(v_min=100.0, v_max=50.0, T=400.0), r"v_min must be < v_max, got v_min=100 >= v_max=50"),
    (
        dict(T=5.0),
        r"T is too short: start and end are 1000 m apart, more than v_max \* T = 100 \* 5 = 500 m; "
        r"T must be >= 10 s",
    ),
    (dict(mass=-1.0), r"mass must be >= 0, got -1"),
    (dict(source=(0.0,)), r"source must be a pair of numbers \(x, y\) in metres, got shape \(1,\)"),
    (dict(start=(0.0, float("nan"))), r"start must be finite"),
    (dict(end="far"), r"end must be a pair of numbers"),
    (dict(jammers=[(0.0, 0.0, 0.0)]), r"jammers\[0\] must be a pair of numbers"),
    (dict(jammers=5), r"jammers must be a list of \(x, y\) points"),
    (dict(c1=0.0), r"c1 must be > 0"),
    (dict(c2=-1.0), r"c2 must be > 0"),
    (dict(g=0.0), r"g must be > 0"),
    (dict(beta0_db="-60"), r"beta0_db must be a real number"),
    (dict(noise_dbm_per_hz=float("nan")), r"noise_dbm_per_hz must be finite"),
    (dict(v_start=(200.0, 0.0)), r"v_start must have a speed in \[v_min, v_max\] = \[3, 100\] m/s, got 200 m/s"),
    (dict(v_end=(0.0, 1.0)), r"v_end must have a speed in \[v_min, v_max\]"),
    (dict(T=True), r"T must be a real number"),
    (dict(kinematics="exact"), r"kinematics must be one of 'paper', 'physical', got 'exact'"),
]


@pytest.mark.parametrize("fields, message", BAD, ids=[next(iter(f)) + str(i) for i, (f, _) in enumerate(BAD)])
def test_bad_input_names_the_field_and_the_allowed_range(fields, message):
    with pytest.raises(ValueError, match=message):
        Scenario(**fields)


def test_replace_validates():
    with pytest.raises(ValueError, match=r"T is too short"):
        Scenario().replace(T=1.0)
    s = Scenario(jammers=[(0, 0), (1, 1)], P_m=[0.1, 0.2])
    with pytest.raises(
        ValueError, match=r"P_m has one value per jammer \(2 values\) and the new jammers are 1: give P_m together"
    ):
        s.replace(jammers=[(0, 0)])


def test_replace_keeps_per_jammer_values_when_the_number_of_jammers_is_unchanged():
    s = Scenario(jammers=[(0, 0), (1, 1)], P_m=[0.1, 0.2], jammer_radius=[10.0, 20.0])
    moved = s.replace(jammers=[(5, 5), (300, 800)])
    assert moved.jammers == ((5.0, 5.0), (300.0, 800.0))
    assert moved.P_m == (0.1, 0.2) and moved.jammer_radius == (10.0, 20.0)
    assert s.replace(jammers=[(0, 0)], P_m=0.3, jammer_radius=0.0).P_m == 0.3


def test_one_jammer_without_the_outer_list_suggests_the_list():
    with pytest.raises(
        ValueError, match=r"got the single point \(0, 300\): for one jammer write jammers=\[\(0, 300\)\]"
    ):
        Scenario(jammers=(0, 300))


@pytest.mark.parametrize(
    ("changes", "message"),
    [
        (dict(H=0.12), r"H = 0.12 is far outside \[1, 20000\]: H is in metres: a height in km by mistake\?"),
        (dict(P_m=20.0), r"P_m = 20 is far outside \[0, 10\]: P_m is in watts: a value in dBm by mistake\?"),
        (dict(jammers=[(0, 0), (1, 1)], P_m=[0.1, 30.0]), r"P_m = 30 is far outside"),
        (dict(P_s=20.0), r"P_s = 20 is far outside \[0, 10\]: P_s is in watts"),
    ],
)
def test_values_far_outside_the_physical_range_warn(changes, message):
    with pytest.warns(UserWarning, match=message):
        s = Scenario(**changes)
    assert s.H == changes.get("H", 100.0)  # a warning, not an error: the value is kept


def test_the_paper_values_do_not_warn():
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        for k in (1, 2, 3, 4):
            paper_case(k)

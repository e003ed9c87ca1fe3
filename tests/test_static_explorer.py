"""The static explorer: designs over a grid of jammer positions, one frame per position."""

from __future__ import annotations

import re

import matplotlib

matplotlib.use("Agg")
import pytest  # noqa: E402

import ueejam  # noqa: E402
from ueejam import plotting  # noqa: E402
from ueejam.cache import ResultCache  # noqa: E402
from ueejam.paper import static_explorer  # noqa: E402


@pytest.fixture(scope="module")
def points(tmp_path_factory):
    base = ueejam.Scenario(T=40.0, dt=1.0)
    cache = ResultCache(tmp_path_factory.mktemp("slider-cache"))
    return static_explorer.solve_jammer_grid(base, [(0.0, 0.0), (0.0, 600.0)], cache=cache, jobs=1)


def test_each_grid_point_holds_the_solve_of_its_jammer(points, tmp_path):
    assert [p.jammer for p in points] == [(0.0, 0.0), (0.0, 600.0)]
    for p in points:
        assert p.scenario.jammers == (p.jammer,) and set(p.solutions) == set(ueejam.ALGORITHMS)
        ref = ueejam.solve(p.scenario, "max-throughput")
        assert p.ee("max-throughput") == pytest.approx(ref.metrics.energy_efficiency, rel=1e-9)
    # the same design scores differently under another jammer: the grid re-evaluates it
    assert points[0].ee("max-ee-no-jamming") != points[1].ee("max-ee-no-jamming")


def test_summary_says_what_the_result_means(points):
    p = points[0]
    text = static_explorer.summary(p)
    ee, times = (float(x) for x in re.findall(r"\d+\.\d+", text))  # the two numbers the sentence states
    assert ee == pytest.approx(p.ee("max-ee"), abs=0.005)  # the Max-EE design's physical EE, to its 2 decimals
    assert times == pytest.approx(p.ee("max-ee") / p.ee("max-throughput"), abs=0.05)
    assert text.index(ueejam.LABELS["max-ee"]) < text.index(ueejam.LABELS["max-throughput"])


def test_the_slider_has_one_frame_per_position_with_its_title(points):
    with plotting.style("book"):
        anim = static_explorer.jammer_slider(points)
        html = plotting.animation_html(anim)
        assert plotting.check_text_size(anim._fig) >= plotting.MIN_TEXT_PX
    assert len(re.findall(r"data:image/png;base64,", html)) == 2
    assert 'type="range"' in html


def test_bad_grids_are_refused_before_solving():
    base = ueejam.Scenario(T=40.0, dt=1.0)
    with pytest.raises(ValueError, match="at least two jammer positions for a slider; got 1"):
        static_explorer.solve_jammer_grid(base, [(0.0, 0.0)])
    with pytest.raises(ValueError, match="unknown algorithm 'fastest'"):
        static_explorer.solve_jammer_grid(base, [(0.0, 0.0), (1.0, 1.0)], algorithms=("fastest",))
    with pytest.raises(ValueError, match=r"0 \(x\) or 1 \(y\); got 2"):
        static_explorer.jammer_slider([], axis=2)

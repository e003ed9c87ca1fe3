"""Figures drawn for where they are shown: the book's column and the projector."""

from __future__ import annotations

import base64
import io
import re

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import pytest  # noqa: E402
from PIL import Image  # noqa: E402

import ueejam  # noqa: E402
from ueejam import plotting  # noqa: E402


@pytest.fixture
def book_style():
    with plotting.style("book"):
        yield
    plt.close("all")


def _figures(scenario, q, v):
    yield plotting.plot_system(scenario).figure
    yield plotting.plot_trajectories(scenario, {"max-ee": q, "max-throughput": q}, title="(a) case 1").figure
    yield plotting.plot_speeds({"max-ee": v}, dt=scenario.dt, title="speed").figure
    yield plotting.plot_rate_map(scenario, n=21).figure
    yield plotting.plot_power_curve(scenario).figure
    yield plotting.plot_nodes(scenario).figure


def test_every_plot_shows_its_smallest_text_at_9_px_in_the_column(book_style, small):
    line = ueejam.straight_line(small)
    for fig in _figures(small, line.q, line.v):
        px = plotting.check_text_size(fig)
        assert plotting.MIN_TEXT_PX <= px < 30, px


def test_projector_text_is_larger_than_the_book(small):
    with plotting.style("book"):
        book = plotting.smallest_text_px(plotting.plot_power_curve(small).figure)
    with plotting.style("projector"):
        proj = plotting.smallest_text_px(plotting.plot_power_curve(small).figure, plotting.PROJECTOR_PX)
    plt.close("all")
    assert proj >= plotting.MIN_PROJECTOR_TEXT_PX > book


def test_paths_start_at_the_start_point(book_style, small):
    q = ueejam.straight_line(small).q
    assert tuple(q[0]) != small.start  # q[1] is the end of the first slot ...
    ax = plotting.plot_trajectories(small, {"max-ee": q})
    x, y = ax.lines[0].get_data()
    assert (x[0], y[0]) == small.start and (x[-1], y[-1]) == tuple(q[-1])  # ... and the path begins at the start


def test_a_figure_too_wide_for_the_column_is_refused(book_style, small):
    fig, ax = plt.subplots(figsize=(14, 4))
    plotting.plot_power_curve(small, ax=ax)
    # 9 pt legend text is 12.5 px at full size; the figure, about 1150 px wide as saved (tight), is
    # shown 688 px wide: about 7.5 px
    px = plotting.smallest_text_px(fig)
    assert 12.5 * 688 / 1400 < px < 12.5 * 688 / 1000, px
    with pytest.raises(ValueError, match=r"smallest text of a 14.00 x 4.00 in figure is 7\.\d px .*at least 9 px"):
        plotting.check_text_size(fig)


def test_book_figsize_fills_the_column():
    assert plotting.book_figsize() == pytest.approx((6.88, 0.62 * 6.88))
    assert plotting.book_figsize(aspect=0.5, width=0.5) == pytest.approx((3.44, 1.72))
    with pytest.raises(ValueError, match=r"width is the share of the column, in \(0, 1\]; got 1.5"):
        plotting.book_figsize(width=1.5)
    with pytest.raises(ValueError, match="style must be one of"):
        plotting.use_style("poster")


def test_shared_legend_lists_each_label_once(book_style, small):
    q = ueejam.straight_line(small).q
    fig, axes = plt.subplots(1, 2, figsize=plotting.book_figsize(0.5))
    for ax in axes:
        plotting.plot_trajectories(small, {"max-ee": q, "max-throughput": q}, ax=ax, legend=False)
        assert ax.get_legend() is None
    leg = plotting.shared_legend(fig, axes)
    labels = [t.get_text() for t in leg.get_texts()]
    assert labels.count("Max EE") == 1 and "jammer (0.1 W)" in labels


def test_trajectories_show_jammer_powers_and_disks_and_dash_every_line(book_style):
    s = ueejam.Scenario(T=60.0, dt=1.0, jammers=[(0, 0), (300, 800)], P_m=[0.1, 0.5], jammer_radius=80.0)
    q = ueejam.straight_line(s).q
    ax = plotting.plot_trajectories(s, {"max-ee": q, "design A": q + 10, "design B": q + 20})
    labels = [t.get_text() for t in ax.get_legend().get_texts()]
    assert {"jammer 1 (0.1 W)", "jammer 2 (0.5 W)", "jammer within 80 m", "design A", "Max EE"} <= set(labels)
    dashes = [line.get_linestyle() for line in ax.get_lines()[:3]]
    assert len(set(dashes)) == 3  # three dash patterns: apart in grayscale


def test_plot_sweep_draws_a_metric_against_the_swept_field(book_style):
    rows = [
        {"P": p, "algorithm": alg, "energy_efficiency": p * k}
        for p in (0.3, 0.1, 0.2)
        for k, alg in ((1, "max-ee"), (2, "x"))
    ]
    rows.append({"P": 0.4, "algorithm": "x", "energy_efficiency": float("nan")})  # a failed run is left out
    ax = plotting.plot_sweep(rows, "P")
    (ee, x) = ax.get_lines()
    assert list(ee.get_xdata()) == [0.1, 0.2, 0.3] and list(x.get_ydata()) == pytest.approx([0.2, 0.4, 0.6])
    assert ee.get_linestyle() != x.get_linestyle()
    assert ax.get_ylabel() == "EE dt·ΣR/E (kbit/J)"
    with pytest.raises(ValueError, match=r"column 'speed' is not in the rows; they have P, algorithm"):
        plotting.plot_sweep(rows, "P", "speed")


def test_animation_frames_have_room_for_their_titles_and_record_text_size(book_style, small):
    line = ueejam.straight_line(small)
    labels = ["start", "outer iteration 1: EE 1.234 kbit/J, a long title"]
    anim = plotting.animate_iterations(small, [line.q, line.q + 20], labels)
    html = plotting.animation_html(anim)
    assert "font-awesome" not in html and not re.search(r"https?://", html)  # nothing from the network
    frames = re.findall(r'data:image/png;base64,([^"]+)"', html)
    assert len(frames) == 2
    img = Image.open(io.BytesIO(base64.b64decode(re.sub(r"[^A-Za-z0-9+/=]", "", frames[1]))))
    assert float(img.info[plotting.TEXT_PX_KEY]) >= plotting.MIN_TEXT_PX
    fig = anim._fig
    fig.axes[0].set_title(labels[1])
    fig.canvas.draw()
    title = fig.axes[0].title.get_window_extent()
    assert 0 <= title.y0 and title.y1 <= fig.bbox.height and 0 <= title.x0 and title.x1 <= fig.bbox.width
    with pytest.raises(ValueError, match="one label per trajectory"):
        plotting.animate_iterations(small, [line.q], labels)


def test_animation_bundle_has_a_still_for_print(book_style, small):
    line = ueejam.straight_line(small)
    anim = plotting.animate_iterations(small, [line.q, line.q + 20, line.q + 40])
    bundle = plotting.animation_bundle(anim, still=0)
    assert set(bundle) == {"text/html", "image/png"} and bundle["image/png"] in bundle["text/html"].replace("\\\n", "")
    img = Image.open(io.BytesIO(base64.b64decode(bundle["image/png"])))
    assert float(img.info[plotting.TEXT_PX_KEY]) >= plotting.MIN_TEXT_PX
    with pytest.raises(ValueError, match=r"still must be a frame index in \[-3, 2\]; got 3"):
        plotting.animation_bundle(anim, still=3)

"""The Figure 5 experiment (seeding, grids, statistics) and the book's glue helpers, without solving."""

from __future__ import annotations

import numpy as np
import pytest

from ueejam.paper import booktools, figure5
from ueejam.paper.figure5 import Figure5Setup


@pytest.mark.parametrize(
    "bad, match",
    [
        (dict(draws=0), "draws must be an integer >= 1"),
        (dict(seed=-1), "seed must be an integer >= 0"),
        (dict(M_grid=(1,)), "at least two values"),
        (dict(M_grid=(2, 1)), "M_grid must be increasing"),
        (dict(M_grid=(0, 1)), "every value of M_grid must be an integer >= 1"),
        (dict(T_grid=(100.0, 150.3)), "whole number"),
    ],
)
def test_setup_is_validated(bad, match):
    with pytest.raises(ValueError, match=match):
        Figure5Setup(**bad)


def test_placements_are_seeded_per_M_and_draw_and_shared_by_panel_b():
    small = Figure5Setup(draws=2, M_grid=(1, 3), T_grid=(100.0, 150.0))
    more = Figure5Setup(draws=4, M_grid=(1, 2, 3), T_grid=(100.0, 150.0))
    assert figure5.placements(small, 3) == figure5.placements(more, 3)[:2]  # more draws only add placements
    items = figure5.scenarios(small)
    assert len(items) == small.draws * (len(small.M_grid) + len(small.T_grid))
    a1 = [s.jammers for p, s in items if p["panel"] == "a" and p["M"] == 1]
    for T in small.T_grid:
        assert [s.jammers for p, s in items if p["panel"] == "b" and p["T"] == T] == a1
    for p, s in items:
        assert s.M == p["M"] and s.T == p["T"]
        for x, y in s.jammers:
            assert -500 <= x <= 500 and 0 <= y <= 1000


def _rows(setup, ee_of, energy_of):
    rows = []
    for p, _ in figure5.scenarios(setup):
        for alg in figure5.FIGURE5_ALGORITHMS:
            rows.append(
                {
                    **p,
                    "algorithm": alg,
                    "status": "optimal",
                    "table1_energy_efficiency": ee_of(alg, p),
                    "energy_j": energy_of(alg, p),
                    "guarantee_changed": alg == "max-ee" and p["draw"] == 0,
                }
            )
    return rows


def test_claims_from_rows():
    setup = Figure5Setup(draws=2, M_grid=(1, 2, 3), T_grid=(100.0, 200.0, 300.0))
    base = {"max-ee": 6.0, "max-ee-no-jamming": 4.0, "max-throughput": 1.5}
    slope = {"max-ee": 1.0, "max-ee-no-jamming": 1.0, "max-throughput": 0.2}

    def ee(alg, p):
        if p["panel"] == "a":
            return base[alg] - slope[alg] * (p["M"] - 1) + 0.1 * p["draw"]
        return base[alg] + (p["T"] / 100.0 if alg == "max-ee" else 0.0)

    rows = _rows(setup, ee, lambda alg, p: 1000.0 * (1 + 0.01 * p["M"]))
    c = figure5.claims(rows, setup)
    assert c["runs"] == len(rows) and c["failed"] == 0 and c["ee_runs"] == len(rows) // 3
    assert c["best_mean"] is True and c["best_runs"] is True
    assert c["drop_ee"] == pytest.approx(2.0) and c["drop_thr"] == pytest.approx(0.4)
    assert c["reldrop_nj"] == pytest.approx(100 * 2.0 / 4.05)
    assert c["guarantee_changed"] == sum(1 for r in rows if r["algorithm"] == "max-ee" and r["draw"] == 0)
    assert c["energy_spread_ee"] == pytest.approx(100 * 20.0 / 1020.0)
    assert c["ee_increasing_T"] is True
    x, mean, std = figure5.statistics(rows, setup)[("a", "max-throughput")]
    assert list(x) == [1, 2, 3] and mean[0] == pytest.approx(1.55) and std[0] == pytest.approx(0.05)


def test_booktools_table_and_verdict():
    html = booktools.html_table(
        [{"a": np.float64(1.234), "b": "x<y"}, {"a": float("nan")}], [("a", "A", ".2f"), ("b", "B", "")], caption="cap"
    )
    assert "<td>1.23</td>" in html and "x&lt;y" in html and "<td>–</td>" in html and "<caption>cap</caption>" in html
    assert booktools.verdict(True) == "yes" and booktools.verdict(np.bool_(False), "Yes", "No") == "No"
    assert type(booktools.plain(np.int64(3))) is int and type(booktools.plain(np.float32(1.5))) is float


def test_import_ueejam_does_not_need_myst_nb():
    import subprocess
    import sys

    code = "import sys; sys.modules['myst_nb'] = None; import ueejam.paper.booktools, ueejam.paper.figure5; print('ok')"
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True)
    assert out.stdout.strip() == "ok", out.stderr

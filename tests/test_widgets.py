"""The classroom explorer without a browser: the Explorer's solves and metrics, refused
scenarios, the background worker (newest request wins) and the widgets' states.

Short flights (T = 60 s, 2 s slots: N = 30) keep each cold solve near a second.
"""

from __future__ import annotations

import re
import threading

import numpy as np
import pytest
from matplotlib.patches import Circle

import ueejam
from benchmarks.solver import bench_explorer
from ueejam.classroom.explorer import EE_LABEL, TABLE1_LABEL, Explorer
from ueejam.classroom.widgets import ExplorerApp
from ueejam.classroom.worker import LatestWorker

T, DT = 60.0, 2.0
TIMEOUT = 120  # s, for waits on the worker (a cold solve here takes about 1 s)


@pytest.fixture(scope="module")
def cold() -> dict[str, ueejam.Solution]:
    """Cold ueejam.solve runs of the explorer's first scenario, the way the explorer calls them."""
    s = ueejam.Scenario(T=T, dt=DT)
    out = {alg: ueejam.solve(s, alg) for alg in ueejam.BENCHMARKS}
    out["max-ee"] = ueejam.solve(s, "max-ee", benchmarks=list(out.values()))
    return out


@pytest.fixture
def ex() -> Explorer:
    e = Explorer(T=T, dt=DT)
    assert e.update(), e.error
    return e


def ee_of(explorer: Explorer) -> dict[str, float]:
    return {row["algorithm"]: row["energy_efficiency"] for row in explorer.metrics()}


def test_first_update_is_the_cold_solve(ex, cold):
    assert ex.shown_scenario == ueejam.Scenario(T=T, dt=DT)
    assert set(ee_of(ex)) == set(ueejam.ALGORITHMS)
    for alg, ee in ee_of(ex).items():
        assert ee == pytest.approx(cold[alg].metrics.energy_efficiency, rel=1e-9)
        assert ex.records[alg].how == "cold"
    assert ex.records["max-ee"].guaranteed
    assert "benchmarks=" in ex.records["max-ee"].call
    ee = ee_of(ex)
    assert ee["max-ee"] >= max(ee["max-throughput"], ee["max-ee-no-jamming"]) * (1 - 1e-9)


def test_ee_shown_is_physical_and_labelled(ex):
    html = ex.metrics_html()
    assert EE_LABEL in html and TABLE1_LABEL in html
    for row in ex.metrics():
        m = ex.results[row["algorithm"]].metrics
        physical = DT * float(np.sum(m.rate_bps)) / m.energy_j / 1e3  # dt * sum R / E in kbit/J
        assert row["energy_efficiency"] == pytest.approx(m.energy_efficiency, rel=1e-12)
        assert row["energy_efficiency"] == pytest.approx(physical, rel=1e-12)
        table1 = row["table1_energy_efficiency"]
        assert table1 == pytest.approx(row["energy_efficiency"] / DT, rel=1e-12)  # sum R / E: 1/dt apart
        assert f'data-algorithm="{row["algorithm"]}" data-ee="{row["energy_efficiency"]!r}"' in html
        assert f">{row['energy_efficiency']:.4f}</td>" in html


def test_physical_ee_barely_moves_with_the_slot_length(ex):
    at_2s = ex.metrics()
    ex.set(dt=1.0)
    assert ex.update(), ex.error
    assert ex.shown_scenario.dt == 1.0 and ex.records["max-ee"].how == "warm (resampled)"
    for before, after in zip(at_2s, ex.metrics()):
        assert after["energy_efficiency"] == pytest.approx(before["energy_efficiency"], rel=0.05)
        ratio = after["table1_energy_efficiency"] / before["table1_energy_efficiency"]
        assert ratio == pytest.approx(2.0, rel=0.05)  # Table I's doubles


def test_warm_start_is_the_recorded_call(ex, cold):
    ex.set(T=T + 10)
    assert ex.update(), ex.error
    s0, s1 = ueejam.Scenario(T=T, dt=DT), ex.shown_scenario
    assert s1 == s0.replace(T=T + 10)
    warm = {
        alg: ueejam.solve(s1, alg, start=ueejam.resample(cold[alg].trajectory, s0, s1)) for alg in ueejam.BENCHMARKS
    }
    warm["max-ee"] = ueejam.solve(
        s1, "max-ee", start=ueejam.resample(cold["max-ee"].trajectory, s0, s1), benchmarks=list(warm.values())
    )
    for alg, ee in ee_of(ex).items():
        assert ex.records[alg].how == "warm (resampled)"
        assert "ueejam.resample(previous.trajectory" in ex.records[alg].call
        assert ee == pytest.approx(warm[alg].metrics.energy_efficiency, rel=1e-9)
        assert ex.results[alg].metrics.max_residual < 1e-6


def test_jammer_edits_change_the_metrics(ex):
    ee0, q_nj = ee_of(ex), ex.results["max-ee-no-jamming"].q
    ex.move_jammer(0, x=50.0)
    assert ex.update(), ex.error
    moved = ee_of(ex)
    assert ex.shown_scenario.jammers == ((50.0, 0.0),)
    assert ex.records["max-ee"].how == "warm" and ex.records["max-ee-no-jamming"].how == "re-evaluated"
    np.testing.assert_array_equal(ex.results["max-ee-no-jamming"].q, q_nj)  # its design has no jammers
    for alg in ueejam.ALGORITHMS:
        assert abs(moved[alg] / ee0[alg] - 1) > 1e-4, alg
        assert ex.results[alg].metrics.max_residual < 1e-6

    assert ex.add_jammer(0.0, 900.0) == 1  # next to the source: every design loses EE
    assert ex.update(), ex.error
    jammed = ee_of(ex)
    assert ex.shown_scenario.M == 2
    for alg in ueejam.ALGORITHMS:
        assert jammed[alg] < 0.95 * moved[alg], alg

    ex.remove_jammer(1)
    assert ex.update(), ex.error
    assert ex.shown_scenario.jammers == ((50.0, 0.0),)
    assert ee_of(ex)["max-ee"] > 1.05 * jammed["max-ee"]


def test_hiding_a_benchmark_drops_the_guarantee_and_showing_it_restores_it(ex):
    before = ex.records
    ex.set(algorithms=["max-ee", "max-ee-no-jamming"])
    assert ex.update(), ex.error
    assert list(ex.records) == ["max-ee-no-jamming", "max-ee"]
    assert ex.records["max-ee"] is before["max-ee"]  # nothing to solve
    ex.move_jammer(0, y=50.0)
    assert ex.update(), ex.error
    assert not ex.records["max-ee"].guaranteed and "guarantee=False" in ex.records["max-ee"].call
    ex.set(algorithms=ueejam.ALGORITHMS)
    assert ex.update(), ex.error
    ee = ee_of(ex)
    assert ex.records["max-ee"].guaranteed
    assert ee["max-ee"] >= max(ee["max-throughput"], ee["max-ee-no-jamming"]) * (1 - 1e-9)


def test_each_record_keeps_the_values_its_plan_solved_with(ex):
    before = ex.results
    ex.move_jammer(0, x=50.0)
    assert ex.update(), ex.error
    plan = ex.records["max-ee"].plan
    assert plan.how == "warm" and plan.kwargs()["start"] is before["max-ee"]  # the previous Solution itself
    assert all(a is ex.results[b] for a, b in zip(plan.benchmarks, ueejam.BENCHMARKS, strict=True))
    assert ex.records["max-ee-no-jamming"].plan.previous is before["max-ee-no-jamming"]
    ex.set(T=T + 10)
    assert ex.update(), ex.error
    start = ex.records["max-throughput"].plan.start
    assert isinstance(start, ueejam.Trajectory) and start.q.shape == (ex.shown_scenario.N, 2)
    assert ueejam.evaluate(ex.shown_scenario, start.q, start.v, start.a).max_residual < 1e-6  # feasible there


@pytest.mark.parametrize("T_bad, message", [(8.0, "T is too short"), (7.0, "T must be a whole number")])
def test_refused_scenario_keeps_the_last_result(ex, T_bad, message):
    results, rows = ex.results, ex.metrics()
    ex.set(T=T_bad)
    assert not ex.update()
    assert message in ex.error
    assert ex.results == results and ex.metrics() == rows
    assert ex.shown_scenario.T == T
    ex.set(T=T)
    assert ex.update() and ex.error is None


def headers(html: str) -> list[str]:
    return re.findall(r"<th [^>]*>([^<]*)</th>", html)


def test_a_jammer_radius_designs_robustly_draws_the_disks_and_shows_the_worst_case(ex):
    before = ex.results
    assert "worst case" not in headers(ex.metrics_html())
    for row in ex.metrics():  # radius 0: the worst case is the listed positions
        assert row["worst_energy_efficiency"] == pytest.approx(row["energy_efficiency"], rel=1e-12)
    ex.set(jammer_radius=100.0)
    assert ex.update(), ex.error
    s = ex.shown_scenario
    assert s == ueejam.Scenario(T=T, dt=DT, jammer_radius=100.0)
    assert ex.records["max-ee"].how == ex.records["max-throughput"].how == "warm"
    assert ex.records["max-ee-no-jamming"].how == "re-evaluated"  # its design has no jammers, nor disks
    assert ex.results["max-ee"].options.robust and ex.results["max-throughput"].options.robust
    again = ueejam.solve(s, "max-ee", start=before["max-ee"], benchmarks=[ex.results[b] for b in ueejam.BENCHMARKS])
    assert ee_of(ex)["max-ee"] == pytest.approx(again.metrics.energy_efficiency, rel=1e-9)  # the recorded call
    worst_before = ueejam.evaluate_worst_case(s, before["max-ee"].q, before["max-ee"].v, before["max-ee"].a)
    html = ex.metrics_html()
    assert headers(html)[:3] == ["design", "EE (kbit/J)", "worst case"]
    assert "lower bound for any placement" in html
    for row in ex.metrics():
        sol = ex.results[row["algorithm"]]
        worst = ueejam.evaluate_worst_case(s, sol.q, sol.v, sol.a).energy_efficiency
        assert row["worst_energy_efficiency"] == pytest.approx(worst, rel=1e-12)
        assert worst < 0.97 * row["energy_efficiency"], row["algorithm"]  # the jammer at its worst costs EE
        assert f">{worst:.4f}</td>" in html
    worst_max_ee = next(r for r in ex.metrics() if r["algorithm"] == "max-ee")["worst_energy_efficiency"]
    # robust, warm from the paper's design: SCA on the worst case cannot end below its start there
    assert worst_max_ee >= worst_before.energy_efficiency * (1 - 1e-9)
    ax = ex.draw().axes[0]
    assert [(c.center, c.radius) for c in ax.patches if isinstance(c, Circle)] == [((0.0, 0.0), 100.0)]
    assert "r = 100 m" in ax.get_title() and ax.get_ylim()[0] < -100
    ex.set(jammer_radius=0.0)
    assert ex.update(), ex.error
    assert "worst case" not in headers(ex.metrics_html())
    assert not [c for c in ex.draw().axes[0].patches if isinstance(c, Circle)]


@pytest.mark.parametrize(
    "radius, message",
    [(-5.0, "jammer_radius must be >= 0, got -5"), (float("inf"), "jammer_radius must be finite, got inf")],
)
def test_a_bad_radius_shows_the_library_message_and_keeps_the_last_result(ex, radius, message):
    results, rows = ex.results, ex.metrics()
    ex.set(jammer_radius=radius)
    assert not ex.update()
    assert ex.error == message
    assert ex.results == results and ex.metrics() == rows and ex.shown_scenario.jammer_radius == 0.0
    with pytest.raises(ValueError, match="the explorer uses one jammer_radius for all jammers"):
        Explorer(T=T, dt=DT, jammer_radius=[10.0])


def test_solver_failure_is_reported_not_raised(ex, monkeypatch):
    results = ex.results

    def fail(*args, **kwargs):
        raise ueejam.SolverError("the convex subproblem ended with status 'infeasible'", status="infeasible")

    monkeypatch.setattr("ueejam.classroom.explorer.solve", fail)
    ex.move_jammer(0, x=100.0)
    assert not ex.update()
    assert ex.error == "the convex subproblem ended with status 'infeasible'"
    assert ex.results == results


def test_worker_runs_the_newest_request_and_discards_a_stale_result():
    gate, started = threading.Event(), threading.Event()
    runs, published = [], []

    def job(stop):
        runs.append(len(runs) + 1)
        if runs[-1] == 1:
            started.set()
            assert gate.wait(TIMEOUT)
        return f"run {runs[-1]}"  # run 1 ignores stop() and finishes: its result must be discarded

    worker = LatestWorker(job, lambda gen, value: published.append((gen, value)))
    try:
        assert worker.submit() == 1
        assert started.wait(TIMEOUT)
        assert worker.busy
        worker.submit()
        assert worker.submit() == 3  # requests 2 and 3 collapse into one run
        gate.set()
        assert worker.wait(TIMEOUT)
    finally:
        worker.close()
    assert runs == [1, 2]
    assert published == [(3, "run 2")]
    assert (worker.runs, worker.published, worker.discarded) == (2, 1, 1)


class GatedExplorer(Explorer):
    """An Explorer whose updates wait for ``gate``, so a test can see the "solving" state."""

    def __init__(self, *args, **kwargs):
        super().__init__(*args, **kwargs)
        self.gate, self.entered = threading.Event(), threading.Event()
        self.gate.set()

    def update(self, stop=None, cold=False):
        self.entered.set()
        assert self.gate.wait(TIMEOUT)
        return super().update(stop=stop, cold=cold)


@pytest.fixture
def app():
    a = ExplorerApp(GatedExplorer(T=T, dt=DT))
    assert a.wait(TIMEOUT) and a.state == "ready", a.message
    yield a
    a.explorer.gate.set()
    a.close()


def test_app_shows_solving_keeps_the_old_result_and_shows_only_the_newest(app):
    png, table = app.figure.value, app.metrics.value
    runs, published, discarded = app.worker.runs, app.worker.published, app.worker.discarded
    app.explorer.gate.clear()
    app.explorer.entered.clear()
    app.T.value = T + 10
    assert app.state == "solving" and 'data-state="solving"' in app.status.value
    assert app.explorer.entered.wait(TIMEOUT)  # the worker took the request and is held at the gate
    app.T.value = T + 20  # a newer change while the first is still solving
    assert app.state == "solving"
    assert app.figure.value == png and app.metrics.value == table  # the previous result stays
    app.explorer.gate.set()
    assert app.wait(TIMEOUT)
    assert app.state == "ready", app.message
    assert app.explorer.shown_scenario.T == T + 20
    assert f"T = {T + 20:g} s" in app.message
    assert f'data-generation="{app.worker.generation}"' in app.status.value
    assert (app.worker.runs - runs, app.worker.published - published, app.worker.discarded - discarded) == (2, 1, 1)
    assert app.figure.value != png and app.metrics.value == app.explorer.metrics_html()


def test_app_shows_the_library_message_and_keeps_the_last_result(app):
    png, table = app.figure.value, app.metrics.value
    app.T.value = 8.0
    assert app.wait(TIMEOUT)
    assert app.state == "error"
    assert "T is too short" in app.message and "T is too short" in app.status.value
    assert app.figure.value == png and app.metrics.value == table


def test_the_flight_time_slider_offers_whole_slots_of_the_slot_length(app):
    assert (app.T.min, app.T.step) == (DT, DT) and app.T.max % DT == 0
    app.T.value = T + 5  # typed between two slots of 2 s: the nearer slot (half a slot rounds up), never refused
    assert app.T.value == T + 6
    assert app.wait(TIMEOUT) and app.state == "ready", app.message
    assert app.explorer.shown_scenario.T == T + 6
    app.dt.value = 1.0
    assert (app.T.min, app.T.step) == (1.0, 1.0)
    app.T.value = T + 4.6
    assert app.T.value == T + 5
    assert app.wait(TIMEOUT) and app.state == "ready", app.message
    assert (app.explorer.shown_scenario.T, app.explorer.shown_scenario.dt) == (T + 5, 1.0)
    app.dt.value = DT  # 65 s is not a whole number of 2 s slots: T moves to 66 s with it
    assert (app.T.value, app.T.min, app.T.step) == (T + 6, DT, DT)
    assert app.wait(TIMEOUT) and app.state == "ready", app.message
    assert (app.explorer.shown_scenario.T, app.explorer.shown_scenario.dt) == (T + 6, DT)


def test_app_adds_and_removes_jammers(app):
    ee0 = ee_of(app.explorer)["max-ee"]
    app.add_jammer_button.click()
    assert len(app.jammer_rows.children) == 2 and len(app.explorer.jammers) == 2
    assert app.wait(TIMEOUT) and app.state == "ready", app.message
    assert app.explorer.shown_scenario.M == 2 and ee_of(app.explorer)["max-ee"] != ee0
    remove = app.jammer_rows.children[1].children[1]
    remove.click()
    assert len(app.jammer_rows.children) == 1
    x_slider = app.jammer_rows.children[0].children[0].children[0]
    x_slider.value = 100.0
    assert app.wait(TIMEOUT) and app.state == "ready", app.message
    assert app.explorer.shown_scenario.jammers == ((100.0, 0.0),)


def test_app_radius_slider_re_solves_and_adds_the_worst_case_column(app):
    png = app.figure.value
    app.jammer_radius.value = 50.0
    assert app.wait(TIMEOUT) and app.state == "ready", app.message
    assert app.explorer.shown_scenario.jammer_radius == 50.0 and "1 jammer within 50 m" in app.message
    assert "worst case" in headers(app.metrics.value) and app.figure.value != png
    app.jammer_radius.value = 0.0
    assert app.wait(TIMEOUT) and app.state == "ready", app.message
    assert app.explorer.shown_scenario.jammer_radius == 0.0 and "within" not in app.message
    assert "worst case" not in headers(app.metrics.value)


def test_app_cold_button_solves_from_scratch(app):
    app.P_m.value = 0.2
    assert app.wait(TIMEOUT) and app.explorer.records["max-ee"].how == "warm"
    app.cold_button.click()
    assert app.wait(TIMEOUT) and app.state == "ready", app.message
    s = app.explorer.shown_scenario
    assert s.P_m == 0.2
    bench = [ueejam.solve(s, alg) for alg in ueejam.BENCHMARKS]
    ee = ueejam.solve(s, "max-ee", benchmarks=bench)
    assert app.explorer.records["max-ee"].how == "cold"
    assert ee_of(app.explorer)["max-ee"] == pytest.approx(ee.metrics.energy_efficiency, rel=1e-9)


def test_bench_explorer_reports_each_change(capsys):
    out = bench_explorer(changes=3, T=T)
    printed = capsys.readouterr().out
    assert [r["change"] for r in out["rows"]] == ["jammer 1: x + 50 m", "T + 10 s", "P_m x 2"]
    assert all(r["ok"] for r in out["rows"]) and len(out["solve_s"]) == len(out["render_s"]) == 3
    ees = [r["energy_efficiency"] for r in out["rows"]]
    assert len(set(ees)) == 3, ees  # each change was applied and re-solved
    for r in out["rows"]:
        assert f"{r['energy_efficiency']:.4f}" in printed
    assert f"median {out['median_s']:.2f} s, worst {out['worst_s']:.2f} s" in printed
    with pytest.raises(ValueError, match="changes must be an integer >= 1"):
        bench_explorer(changes=0)

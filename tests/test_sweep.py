"""Sweeps: random jammers, a process pool, a real dask.distributed cluster, the cache, failures."""

from __future__ import annotations

import csv
import dataclasses
import json
import math
from concurrent.futures import Executor, Future

import numpy as np
import pytest

import ueejam
from ueejam.cache import ResultCache
from ueejam.model import SUMMARY_KEYS
from ueejam.provenance import versions
from ueejam.sweeps import ZERO_SOLVES, SweepResult, Task, _row, computation, run_note, run_tasks, write_sweep


def test_random_jammers_in_the_square_and_reproducible():
    a = ueejam.random_jammers(200, np.random.default_rng(7))
    xy = np.array(a)
    assert xy.shape == (200, 2)
    assert xy[:, 0].min() >= -500 and xy[:, 0].max() <= 500 and xy[:, 1].min() >= 0 and xy[:, 1].max() <= 1000
    assert xy[:, 0].std() > 200 and xy[:, 1].std() > 200  # spread over the square, not a corner
    assert ueejam.random_jammers(200, 7) == a
    assert ueejam.random_jammers(0, 1) == ()
    with pytest.raises(ValueError, match=r"M must be an integer >= 0, got -1"):
        ueejam.random_jammers(-1)


def _scenarios():
    return [({"draw": d}, ueejam.Scenario(T=40.0, dt=1.0, jammers=ueejam.random_jammers(2, (5, d)))) for d in range(2)]


KEYS = ("table1_energy_efficiency", "energy_j", "table1_throughput_kbit")


@pytest.fixture(scope="module")
def local_rows(tmp_path_factory):
    return ueejam.sweep(_scenarios(), jobs=2, cache=tmp_path_factory.mktemp("local"), progress=False)


def test_sweep_returns_a_tidy_table(local_rows):
    assert len(local_rows) == 6
    assert {r["algorithm"] for r in local_rows} == set(ueejam.ALGORITHMS)
    for r in local_rows:
        assert r["status"] == "optimal" and r["M"] == 2 and r["T"] == 40.0 and r["draw"] in (0, 1)
        assert r["max_residual"] < 1e-6 and r["solves"] > 0
    for d in (0, 1):
        ee = {r["algorithm"]: r["table1_energy_efficiency"] for r in local_rows if r["draw"] == d}
        assert ee["max-ee"] >= max(ee["max-throughput"], ee["max-ee-no-jamming"])


@pytest.mark.slow  # starts a local dask cluster
def test_sweep_on_a_dask_cluster_matches_the_local_run(local_rows, tmp_path):
    distributed = pytest.importorskip("distributed")
    with (
        distributed.LocalCluster(
            n_workers=2, threads_per_worker=1, processes=True, host="127.0.0.1", dashboard_address=None
        ) as cluster,
        distributed.Client(cluster) as client,
    ):
        assert all(w.startswith("tcp://127.0.0.1:") for w in client.scheduler_info()["workers"])
        rows = ueejam.sweep(_scenarios(), executor=client.get_executor(), cache=tmp_path, progress=False)
    assert len(rows) == len(local_rows)
    for a, b in zip(local_rows, rows):
        assert (a["draw"], a["algorithm"], b["status"]) == (b["draw"], b["algorithm"], "optimal")
        for key in KEYS:
            assert b[key] == pytest.approx(a[key], rel=1e-9)


def test_an_interrupted_sweep_resumes_from_the_cache(tmp_path):
    cache = ResultCache(tmp_path)
    scen = _scenarios()
    first = ueejam.sweep(scen[:1], ["max-throughput"], jobs=1, cache=cache, progress=False)
    assert cache.is_cached(scen[0][1], "max-throughput") and not cache.is_cached(scen[1][1], "max-throughput")
    again = ueejam.sweep(scen, ["max-throughput"], jobs=1, cache=cache, progress=False)
    assert again[0]["energy_j"] == first[0]["energy_j"]
    assert all(cache.is_cached(s, "max-throughput") for _, s in scen)


def test_a_failed_run_is_a_row_with_its_status(tmp_path):
    rows = ueejam.sweep(
        _scenarios()[:1], ["max-throughput"], jobs=1, cache=tmp_path, progress=False, solver_options={"max_iter": 1}
    )
    (r,) = rows
    assert r["status"] == "solver: user_limit" and "not 'optimal'" in r["message"]
    assert math.isnan(r["energy_j"]) and r["converged"] is False


def test_sweep_rows_use_the_metrics_names_and_say_where_they_came_from(tmp_path):
    rows = ueejam.sweep(_scenarios()[:1], "max-throughput", jobs=1, cache=tmp_path, progress=False)  # one name
    (r,) = rows
    assert r["algorithm"] == "max-throughput" and r["from_cache"] is False
    assert set(SUMMARY_KEYS) <= set(r)
    assert r["energy_efficiency"] == pytest.approx(r["table1_energy_efficiency"] * r["dt"], rel=1e-12)
    assert r["throughput_kbit"] / r["energy_j"] == pytest.approx(r["energy_efficiency"], rel=1e-12)
    (again,) = ueejam.sweep(_scenarios()[:1], "max-throughput", jobs=1, cache=tmp_path, progress=False)
    assert again["from_cache"] is True and again["energy_efficiency"] == r["energy_efficiency"]


def test_sweep_rejects_bad_input(tmp_path):
    with pytest.raises(ValueError, match=r"unknown option\(s\) mu_outer of ueejam.solve"):
        ueejam.sweep(_scenarios(), cache=tmp_path, progress=False, mu_outer=1e-3)
    with pytest.raises(ValueError, match=r"unknown algorithm 'fastest'"):
        ueejam.sweep(_scenarios(), ["fastest"], cache=tmp_path, progress=False)
    with pytest.raises(ValueError, match=r"scenarios must be Scenario objects or \(params, Scenario\) pairs"):
        ueejam.sweep([({"a": 1}, "case 1")], cache=tmp_path, progress=False)


class CountingExecutor(Executor):
    """Runs each submitted call at once, in this process, and counts the calls."""

    def __init__(self):
        self.calls = 0

    def submit(self, fn, /, *args, **kwargs):
        self.calls += 1
        fut = Future()
        fut.set_result(fn(*args, **kwargs))
        return fut


def test_a_non_robust_sweep_over_radii_is_one_computation(tmp_path):
    s = ueejam.Scenario(T=20.0, dt=1.0)
    tasks = [Task(s.replace(jammer_radius=r), "max-throughput") for r in (0.0, 50.0, 100.0)]
    plain = ueejam.SolveOptions(robust=False)
    assert len({computation(t, plain) for t in tasks}) == 1
    assert len({computation(t) for t in tasks}) == 3  # robust (the default): one design per radius
    executor = CountingExecutor()
    results = run_tasks(tasks, executor=executor, cache=tmp_path, progress=False, options=plain)
    assert executor.calls == 1
    solo = ueejam.solve(s, "max-throughput")
    for task, (sol, status, _) in zip(tasks, results):
        assert status == "optimal" and sol.scenario == task.scenario
        np.testing.assert_allclose(sol.q, solo.q, atol=1e-6)
        assert sol.metrics.energy_efficiency == pytest.approx(solo.metrics.energy_efficiency, rel=1e-6)


def test_sweep_returns_the_solutions_of_its_rows(tmp_path):
    scen = _scenarios()[:1]
    res = ueejam.sweep(scen, ["max-throughput"], jobs=1, cache=tmp_path, progress=False, return_solutions=True)
    assert isinstance(res, SweepResult) and len(res.rows) == len(res.solutions) == 1
    (row,), (sol,) = res.rows, res.solutions
    assert sol.algorithm == row["algorithm"] == "max-throughput" and sol.scenario == scen[0][1]
    assert sol.metrics.summary() == pytest.approx({k: row[k] for k in SUMMARY_KEYS}, rel=1e-12)
    assert row["note"] == "" and sol.solves == row["solves"] > 0
    failed = ueejam.sweep(
        scen,
        ["max-throughput"],
        jobs=1,
        cache=False,
        progress=False,
        return_solutions=True,
        solver_options={"max_iter": 1},
    )
    assert failed.solutions == [None] and failed.rows[0]["status"] == "solver: user_limit"
    with pytest.raises(ValueError, match=r"rows and solutions differ in length: 1 and 0"):
        SweepResult(res.rows, [])


def test_a_start_returned_unchanged_is_noted_as_zero_convex_solves():
    sol = ueejam.solve(ueejam.Scenario(T=20.0, dt=2.0), "max-throughput")
    assert sol.solves > 0 and run_note(sol) == ""
    unchanged = dataclasses.replace(sol, history=(), start="max-throughput")  # as the guarantee returns a benchmark
    assert unchanged.solves == 0
    assert run_note(unchanged) == f"{ZERO_SOLVES}: its start (max-throughput) returned unchanged"
    assert ZERO_SOLVES == "converged, 0 convex solves"
    row = _row(Task(sol.scenario, "max-ee"), (unchanged, "optimal", ""))
    assert row["note"].startswith("converged, 0 convex solves") and row["solves"] == 0
    assert _row(Task(sol.scenario, "max-ee"), (None, "invalid", "bad"))["note"] == ""  # a failure is not a note


def test_write_sweep_writes_one_csv_its_sidecar_and_a_solution_file_per_run(tmp_path):
    scen = _scenarios()[:1]
    res = ueejam.sweep(
        scen, ["max-throughput", "max-ee"], jobs=1, cache=tmp_path / "c", progress=False, return_solutions=True
    )
    written = write_sweep(tmp_path / "out", res, grid={"draw": [0]}, base=scen[0][1])
    assert written[:2] == [tmp_path / "out" / "sweep.csv", tmp_path / "out" / "sweep.json"] and len(written) == 6
    rows = list(csv.DictReader(open(written[0])))
    meta = json.loads(written[1].read_text())
    assert meta["format"] == "ueejam-sweep" and meta["grid"] == {"draw": [0]} and meta["csv"] == "sweep.csv"
    assert ueejam.Scenario.from_dict(meta["base"]) == scen[0][1]
    assert meta["versions"] == versions() and meta["versions"]["ueejam"] == ueejam.__version__
    assert meta["columns"] == list(rows[0]) and set(meta["units"]) == set(rows[0])
    assert (
        meta["units"]["energy_efficiency"] == "kbit/J" and meta["units"]["T"] == "s" and meta["units"]["draw"] is None
    )
    for row, sol in zip(rows, res.solutions):
        rec = ueejam.read_solution(tmp_path / "out" / row["solution"])
        assert rec.algorithm == row["algorithm"] == sol.algorithm
        assert rec.evaluate().energy_efficiency == pytest.approx(float(row["energy_efficiency"]), rel=1e-12)
        assert rec.record["versions"] == versions() and rec.record["units"]["metrics"]["energy_j"] == "J"

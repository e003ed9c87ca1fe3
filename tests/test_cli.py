"""The command line: table1 at full fidelity, solve from a scenario file, clear errors."""

from __future__ import annotations

import csv
import dataclasses
import json
import re
import subprocess
import sys
from importlib.metadata import version

import numpy as np
import pytest

import ueejam
from ueejam.cli import main, run_summary, split_values, sweep_designs, sweep_grid
from ueejam.model import SUMMARY_LABELS
from ueejam.paper.table1 import TOLERANCES


def run(*args, cwd=None):
    return subprocess.run([sys.executable, "-m", "ueejam", *args], capture_output=True, text=True, cwd=cwd)


@pytest.mark.slow  # Table I at dt = 0.5 s, 12 runs (the table1 notebook reads the same cache)
def test_table1_reproduces_the_paper(tmp_path, shared_cache):
    out = tmp_path / "t1"
    res = run("table1", "--out", str(out), "--cache", shared_cache)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "All checks hold" in res.stdout
    assert "max-ee-no-jamming     2 |       31.3" in res.stdout  # the paper's numbers are printed beside ours
    rows = list(csv.DictReader(open(out / "table1.csv")))
    assert len(rows) == 12 and {r["algorithm"] for r in rows} == set(ueejam.ALGORITHMS)
    data = json.loads((out / "table1.json").read_text())
    versions = json.loads((out / "versions.json").read_text())  # what decides the digits, kept with them
    meta = json.loads((out / "table1.meta.json").read_text())
    assert meta["versions"] == versions and versions["ueejam"] == ueejam.__version__
    assert meta["units"]["ours_energy_j"] == "J" and set(meta["units"]) == set(rows[0])
    assert {k: versions[k] for k in ("numpy", "scipy", "cvxpy", "clarabel")} == {
        k: version(k) for k in ("numpy", "scipy", "cvxpy", "clarabel")
    }
    assert [(r["algorithm"], r["case"]) for r in data] == [(r["algorithm"], int(r["case"])) for r in rows]
    for r in data:
        for key, tol in TOLERANCES.items():
            assert abs(r[f"reldiff_{key}"]) <= tol, (key, r)
        traj = np.load(out / "trajectories" / f"{r['algorithm']}-case{r['case']}.npz")
        N = 300 if r["case"] == 1 else 400
        assert traj["q"].shape == traj["v"].shape == traj["a"].shape == (N, 2)
        s = ueejam.paper_case(r["case"])
        m = ueejam.evaluate(s, traj["q"], traj["v"], traj["a"])
        assert m.table1_energy_efficiency == pytest.approx(r["ours_table1_energy_efficiency"], rel=1e-12)


def test_solve_a_scenario_file(tmp_path):
    scen = tmp_path / "short.toml"
    res = run("scenario", "1")
    assert res.returncode == 0
    scen.write_text(res.stdout.replace("T = 150.0", "T = 40.0").replace("dt = 0.5", "dt = 1.0"))
    out = tmp_path / "traj.npz"
    res = run("solve", str(scen), "--algorithm", "max-ee", "--out", str(out), "--no-cache")
    assert res.returncode == 0, res.stderr
    assert all(label in res.stdout for label in SUMMARY_LABELS.values())
    assert (
        "solved in" in res.stdout and f"wrote {out}" in res.stdout and f"wrote {out.with_suffix('.json')}" in res.stdout
    )
    traj = np.load(out)
    s = ueejam.Scenario.from_file(scen)
    m = ueejam.evaluate(s, traj["q"][1:], traj["v"], traj["a"])  # q[0] is the start point
    assert f"{m.energy_efficiency:.6g}" in res.stdout and f"{m.table1_energy_efficiency:.6g}" in res.stdout
    assert m.max_residual < 1e-6


def test_solve_with_overrides_and_algorithms_writes_records_that_reproduce_their_metrics(tmp_path, capsys):
    scen = tmp_path / "case1.toml"
    assert main(["scenario", "1"]) == 0
    scen.write_text(capsys.readouterr().out)
    settings = ["--set", "T=40", "--set", "dt=1", "--set", "start=straight", "--set", "guarantee=false"]
    settings += ["--set", "scenario.start=[-500, 0]"]  # start is also a scenario field: a point
    args = ["solve", str(scen), *settings, "--algorithm", "max-ee", "max-throughput", "--cache", str(tmp_path / "c")]
    assert main([*args, "--out", str(tmp_path / "runs" / "short")]) == 0
    text = capsys.readouterr().out
    assert text.count("solved in") == 2 and text.count("start: straight") == 2
    for alg in ("max-ee", "max-throughput"):
        assert f"wrote {tmp_path / 'runs' / f'short-{alg}.npz'}" in text
        rec = ueejam.read_solution(tmp_path / "runs" / f"short-{alg}.json")
        assert rec.algorithm == alg and rec.scenario == ueejam.Scenario(T=40.0, dt=1.0)
        assert rec.record["options"]["start"] == "straight"
        np.testing.assert_allclose(rec.t, np.arange(41.0))
        assert rec.q.shape == (41, 2) and tuple(rec.q[0]) == rec.scenario.start
        assert rec.evaluate().summary() == pytest.approx(rec.metrics, rel=1e-12)  # the record reproduces itself
        assert rec.record["versions"]["ueejam"] == ueejam.__version__ and rec.record["units"]["arrays"]["v"] == "m/s"
        assert f"{rec.metrics['energy_efficiency']:.6g}" in text
    assert main(args) == 0
    assert capsys.readouterr().out.count("loaded from the cache") == 2  # and says so, with the original time
    assert main(["solve", str(scen), "--set", "speed=3"]) == 2
    assert "--set speed: not a scenario field (T, dt," in capsys.readouterr().err


def test_cli_errors_are_clear(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("T = 2.0\n")
    res = run("solve", str(bad), "--no-cache")
    assert res.returncode == 2 and "error: T is too short" in res.stderr
    res = run("solve", str(tmp_path / "missing.toml"), "--no-cache")
    assert res.returncode == 2 and "No such file" in res.stderr
    res = run("table1", "--jobs", "0")
    assert res.returncode == 2 and "must be an integer >= 1" in res.stderr


def test_core_and_cli_work_without_ipywidgets(tmp_path):
    code = """
import sys
sys.modules["ipywidgets"] = None  # importing it now fails, as when the explorer extra is not installed
import ueejam
from ueejam.cli import main
from ueejam.paper.table1 import run_table1, table1_rows
sol = ueejam.solve(ueejam.Scenario(T=20.0, dt=2.0), "max-ee")
rows = table1_rows(run_table1(jobs=1, progress=False, scenario_overrides=dict(T=20.0, dt=2.0)))
assert main(["scenario", "1"]) == 0
print("EE", sol.metrics.table1_energy_efficiency, "rows", len(rows), "GUI", "ueejam.classroom.widgets" in sys.modules)
"""
    res = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, cwd=tmp_path)
    assert res.returncode == 0, res.stdout + res.stderr
    assert "rows 12 GUI False" in res.stdout
    gui = subprocess.run(
        [sys.executable, "-c", "import sys; sys.modules['ipywidgets'] = None; import ueejam.classroom.widgets"],
        capture_output=True,
        text=True,
    )
    assert gui.returncode != 0 and "ipywidgets" in gui.stderr  # the blocking works: only the front end needs it


def test_sweep_writes_one_csv_its_sidecar_and_the_trajectories(tmp_path, capsys):
    out = tmp_path / "grid"
    args = ["sweep", "--case", "2", "--set", "T=20", "--set", "dt=2", "--set", "P_m=0.05,0.2"]
    args += ["--set", "guarantee=true,false", "--algorithm", "max-throughput", "max-ee", "--workers", "2"]
    args += ["--out", str(out), "--cache", str(tmp_path / "c")]
    assert main(args) == 0
    text = capsys.readouterr().out
    assert "4 design(s) x 2 algorithm(s) = 8 runs" in text and f"wrote {out / 'sweep.csv'}" in text
    rows = list(csv.DictReader(open(out / "sweep.csv")))
    assert len(rows) == 8 and [r["algorithm"] for r in rows] == ["max-throughput", "max-ee"] * 4
    grid = [(r["P_m"], r["guarantee"]) for r in rows[::2]]
    assert grid == [("0.05", "True"), ("0.05", "False"), ("0.2", "True"), ("0.2", "False")]
    meta = json.loads((out / "sweep.json").read_text())
    assert meta["grid"] == {"T": [20], "dt": [2], "P_m": [0.05, 0.2], "guarantee": [True, False]}
    assert ueejam.Scenario.from_dict(meta["base"]) == ueejam.paper_case(2)
    assert meta["versions"]["ueejam"] == ueejam.__version__ and meta["versions"]["cvxpy"] == version("cvxpy")
    assert meta["units"]["P_m"] == "W" and meta["units"]["energy_j"] == "J" and set(meta["units"]) == set(rows[0])
    for r in rows:
        assert r["status"] == "optimal"
        rec = ueejam.read_solution(out / r["solution"])
        assert rec.scenario == ueejam.paper_case(2, T=20.0, dt=2.0, P_m=float(r["P_m"]))
        assert rec.algorithm == r["algorithm"]
        if r["algorithm"] == "max-ee":  # the benchmarks run without a guarantee (effective_options)
            assert str(rec.record["options"]["guarantee"]) == r["guarantee"]
        assert rec.evaluate().energy_efficiency == pytest.approx(float(r["energy_efficiency"]), rel=1e-12)
        assert rec.record["versions"] == meta["versions"]
        assert f"EE {float(r['energy_efficiency']):.6g} kbit/J" in text
    assert main(args) == 0  # again: every run from the cache
    assert list(csv.DictReader(open(out / "sweep.csv")))[0]["from_cache"] == "True"


@pytest.mark.parametrize(
    "settings, message",
    [
        (["speed=1,2"], r"--set speed: not a scenario field \(T, dt,"),
        (["T=20", "dt=2,0.7"], r"design T=20, dt=0.7: T must be a whole number \(at least 2\) of slots of dt"),
        (["T=20", "T=40"], r"--set T: given twice"),
        (["P_m=0.1,,0.2"], r"--set P_m: an empty value in '0.1,,0.2'"),
        (["T=20", "dt=2", "mu=-1"], r"design T=20, dt=2, mu=-1: mu must be"),
        (["T"], r"--set takes NAME=V1,V2,\.\.\."),
    ],
)
def test_sweep_refuses_a_bad_grid_before_solving(tmp_path, capsys, settings, message):
    out = tmp_path / "grid"
    args = ["sweep", *[a for s in settings for a in ("--set", s)], "--out", str(out), "--no-cache"]
    assert main(args) == 2
    err = capsys.readouterr().err
    assert re.search(message, err), err
    assert not out.exists()  # nothing was solved or written


def test_split_values_keeps_lists_whole():
    assert split_values("0.05, 0.1,0.2") == ["0.05", "0.1", "0.2"]
    assert split_values("[[0, 0], [300, 800]]") == ["[[0, 0], [300, 800]]"]
    assert split_values("[0.1, 0.5],[0.2, 0.2]") == ["[0.1, 0.5]", "[0.2, 0.2]"]
    assert split_values('"a,b",c') == ['"a,b"', "c"]
    base = ueejam.Scenario(T=20.0, dt=2.0)
    designs = sweep_designs(base, sweep_grid(["jammers=[[0, 0]],[[0, 0], [300, 800]]", "start=[-500, 0]"]))
    assert [d[1].M for d in designs] == [1, 2] and all(d[2] == ueejam.SolveOptions() for d in designs)
    assert list(designs[0][0]) == ["jammers", "scenario.start"]  # a start point is the scenario's column


def test_a_design_returned_unchanged_says_so_instead_of_a_time():
    sol = ueejam.solve(ueejam.Scenario(T=20.0, dt=2.0), "max-throughput", cache=False)  # solved here, not loaded
    assert run_summary(sol, 1.25).startswith("solved in 1.2 s, ") and f"{sol.solves} convex solves" in run_summary(
        sol, 1.25
    )
    unchanged = dataclasses.replace(sol, algorithm="max-ee", history=(), start="max-throughput")
    text = run_summary(unchanged, 1.25)
    assert text.startswith("solved, converged, 0 convex solves: its start (max-throughput) returned unchanged")
    assert "went to the other starts and the benchmarks" in text and "solved in" not in text
    cached = run_summary(dataclasses.replace(unchanged, from_cache=True), 0.01)
    assert (
        cached
        == "loaded from the cache in 0.0 s, converged, 0 convex solves: its start (max-throughput) returned unchanged"
    )

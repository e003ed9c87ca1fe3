"""The command line: table1 at full fidelity, solve from a scenario file, clear errors."""

from __future__ import annotations

import csv
import json
import subprocess
import sys

import numpy as np
import pytest

import ueejam
from ueejam.cli import main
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
    from importlib.metadata import version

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

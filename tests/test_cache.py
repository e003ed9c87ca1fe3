"""The on-disk result cache: hits, code-versioned keys, damaged entries, shared no-jamming designs."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pytest

import ueejam
from ueejam import cache as cache_mod
from ueejam.cache import ResultCache


def _entry_files(directory):
    return sorted(p for p in directory.rglob("output.pkl"))


def test_one_caching_policy_for_solve(tmp_path, small, monkeypatch):
    monkeypatch.delenv("UEEJAM_CACHE_DIR", raising=False)
    assert cache_mod.resolve_cache() is None  # no variable: no cache on disk
    assert not ueejam.solve(small, "max-throughput").from_cache
    monkeypatch.setenv("UEEJAM_CACHE_DIR", str(tmp_path / "env"))
    first, again = (ueejam.solve(small, "max-throughput") for _ in range(2))  # the variable turns it on
    assert (first.from_cache, again.from_cache) == (False, True)
    np.testing.assert_array_equal(first.q, again.q)
    assert ResultCache(tmp_path / "env").is_cached(small, "max-throughput")
    assert not ueejam.solve(small, "max-throughput", cache=False).from_cache  # off for one call
    calls = []
    traced = ueejam.solve(small, "max-throughput", callback=lambda it, traj: calls.append(it))
    assert not traced.from_cache and len(calls) == len(traced.history)  # a callback needs the run itself
    other = ResultCache(tmp_path / "given")
    assert not ueejam.solve(small, "max-throughput", cache=other).from_cache
    assert ueejam.solve(small, "max-throughput", cache=tmp_path / "given").from_cache
    assert cache_mod.resolve_cache(False) is None and cache_mod.resolve_cache(other) is other
    with pytest.raises(ValueError, match=r"cache must be a ResultCache, a directory, True, False or None, got 3"):
        ueejam.solve(small, "max-throughput", cache=3)


def test_second_call_loads_the_same_solution(tmp_path, small):
    c = ResultCache(tmp_path)
    assert not c.is_cached(small, "max-throughput")
    first = c.solve(small, "max-throughput")
    assert c.is_cached(small, "max-throughput")
    again = c.solve(small, "max-throughput")
    np.testing.assert_array_equal(first.q, again.q)
    assert again.metrics.table1_energy_efficiency == first.metrics.table1_energy_efficiency
    assert not c.is_cached(small, "max-throughput", mu=1e-4)  # options are part of the key
    assert c.is_cached(small, "max-throughput", eta=10, mu=1e-3, guarantee=True)  # ... in canonical form


def test_a_code_change_is_a_new_key(tmp_path, small, monkeypatch):
    c = ResultCache(tmp_path)
    c.solve(small, "max-throughput")
    monkeypatch.setattr(cache_mod, "_CODE_VERSION", "edited-code")
    assert not c.is_cached(small, "max-throughput")
    c.solve(small, "max-throughput")
    assert len(_entry_files(tmp_path)) == 2


def test_a_damaged_entry_is_recomputed_with_one_warning_line(tmp_path, small, capfd):
    c = ResultCache(tmp_path)
    first = c.solve(small, "max-throughput")
    (entry,) = _entry_files(tmp_path)
    entry.write_bytes(entry.read_bytes()[:50])  # a truncated file
    capfd.readouterr()
    with pytest.warns(UserWarning, match=r"^ueejam: damaged cache entry in .*; solving again$") as record:
        again = c.solve(small, "max-throughput")
    assert len(record) == 1 and "\n" not in str(record[0].message)
    assert "Traceback" not in capfd.readouterr().err  # joblib's own report of the failed load is not printed
    np.testing.assert_allclose(again.q, first.q)
    assert entry.stat().st_size > 100  # rewritten with the recomputed result
    c.solve(small, "max-throughput")  # and it loads again


def _edited_key(tmp_path, module: str) -> tuple[str, str]:
    """The source hash of a copy of the package before and after a comment is added to ``module``."""
    import shutil

    copy = tmp_path / "ueejam"
    shutil.copytree(Path(cache_mod.__file__).parent, copy, ignore=shutil.ignore_patterns("__pycache__"))
    before = cache_mod.source_hash(copy)
    path = copy / f"{module}.py"
    path.write_text(path.read_text() + "\n# a comment\n")
    return before, cache_mod.source_hash(copy)


@pytest.mark.parametrize("module", ["plotting", "classroom/widgets", "classroom/explorer", "cli", "paper/table1"])
def test_editing_a_module_that_cannot_change_a_solution_keeps_the_key(tmp_path, module):
    before, after = _edited_key(tmp_path, module)
    assert after == before


@pytest.mark.parametrize("module", ["model", "subproblem", "bounds", "initial", "algorithms", "scenario"])
def test_editing_a_solution_module_changes_the_key(tmp_path, module):
    before, after = _edited_key(tmp_path, module)
    assert after != before


def test_the_hashed_modules_follow_the_imports(tmp_path):
    import shutil

    copy = tmp_path / "ueejam"
    shutil.copytree(Path(cache_mod.__file__).parent, copy, ignore=shutil.ignore_patterns("__pycache__"))
    assert "plotting" not in cache_mod.solution_modules(copy)
    path = copy / "model.py"
    path.write_text(path.read_text() + "\nfrom . import plotting  # noqa\n")  # the model now imports plotting
    assert "plotting" in cache_mod.solution_modules(copy)


def test_no_jamming_runs_share_one_design(tmp_path):
    c = ResultCache(tmp_path)
    s2 = ueejam.Scenario(T=40.0, dt=1.0, jammers=((0.0, 0.0),))
    s3 = s2.replace(jammers=((0.0, 0.0), (500.0, 500.0)))
    a = c.solve(s2, "max-ee-no-jamming")
    assert c.is_cached(s3, "max-ee-no-jamming")
    b = c.solve(s3, "max-ee-no-jamming")
    assert b.scenario == s3 and a.scenario == s2
    assert b.metrics.energy_j == a.metrics.energy_j
    assert b.metrics.table1_throughput_kbit < a.metrics.table1_throughput_kbit  # evaluated with its own jammers


def test_no_jamming_design_does_not_depend_on_the_jammer_power():
    s = ueejam.Scenario(T=40.0, dt=1.0, jammers=((0.0, 0.0), (500.0, 500.0)))
    key = ResultCache._key(s, "max-ee-no-jamming", ueejam.SolveOptions())
    for other in (s.replace(P_m=0.5), s.replace(P_m=(0.2, 0.05), jammer_radius=100.0)):
        assert ResultCache._key(other, "max-ee-no-jamming", ueejam.SolveOptions()) == key
    assert ResultCache._key(s.replace(P_m=0.5), "max-ee", ueejam.SolveOptions()) != ResultCache._key(
        s, "max-ee", ueejam.SolveOptions()
    )  # the jammed designs do depend on it


def test_max_ee_reads_its_benchmarks_from_the_cache(tmp_path, small):
    c = ResultCache(tmp_path)
    c.solve(small, "max-ee", strategy="merged")
    assert c.is_cached(small, "max-throughput", strategy="merged")
    assert c.is_cached(small, "max-ee-no-jamming", strategy="merged")


def test_callbacks_cannot_be_cached(tmp_path, small):
    with pytest.raises(ValueError, match=r"callback cannot be used with the result cache"):
        ResultCache(tmp_path).solve(small, "max-ee", callback=print)

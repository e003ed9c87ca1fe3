"""Compiled problems kept on disk (ueejam.compiled_store): a loaded problem is the compiled one, to the last digit."""

from __future__ import annotations

import os
import subprocess
import sys
import warnings

import numpy as np
import pytest
from cvxpy.lin_ops import lin_utils

import ueejam
from ueejam import compiled_store, conic
from ueejam.subproblem import COMPILED, ExpansionPoint, clear_compiled, compiled


@pytest.fixture
def store(tmp_path, monkeypatch):
    """An empty store of this test's own, and no compiled problem in memory."""
    monkeypatch.setenv(compiled_store.STORE_ENV, str(tmp_path / "compiled"))
    clear_compiled()
    yield tmp_path / "compiled"
    clear_compiled()


def _point(s):
    line = ueejam.straight_line(s)
    return ExpansionPoint.at(s, line.q, line.v)


def _entries(folder):
    return sorted(folder.glob("*.pkl.z"))


def test_a_loaded_problem_solves_as_the_compiled_one_without_compiling(small_two_jammers, store):
    s = small_two_jammers
    made = compiled(s, _point(s)).solve(2.0)
    assert [p.name.split("-")[0] for p in _entries(store)] == ["subproblem"]
    clear_compiled()  # as a new process: nothing in memory, the entry on disk
    loaded = compiled(s, _point(s))
    assert loaded.problem._cache.param_prog is not None  # compiled already
    assert loaded.problem._cache.key[0] is conic.SOLVER  # keyed by this process's solver: no compile at solve
    again = loaded.solve(2.0)
    assert again.objective == made.objective and np.array_equal(again.q, made.q)


def test_another_process_loads_what_this_one_compiled(small, store):
    compiled(small, _point(small)).solve(1.0)
    code = (
        "import cvxpy as cp, ueejam\n"
        "from ueejam.subproblem import ExpansionPoint, compiled\n"
        "fresh = []\n"
        "get = cp.Problem.get_problem_data\n"
        "def counted(self, *a, **k):\n"
        "    fresh.append(self._cache.param_prog is None)\n"
        "    return get(self, *a, **k)\n"
        "cp.Problem.get_problem_data = counted\n"
        f"s = ueejam.paper_case(1, T={small.T}, dt={small.dt})\n"
        "line = ueejam.straight_line(s)\n"
        "compiled(s, ExpansionPoint.at(s, line.q, line.v)).solve(1.0)\n"
        "print(sum(fresh), len(fresh))\n"
    )
    env = {**os.environ, compiled_store.STORE_ENV: str(store)}
    out = subprocess.run([sys.executable, "-c", code], env=env, capture_output=True, text=True, check=True)
    assert out.stdout.split() == ["0", "1"]  # one solve, no compile


def test_loading_moves_cvxpys_counter_past_the_entrys_numbers(small, store):
    compiled(small, _point(small))
    clear_compiled()
    lin_utils.ID_COUNTER.count = 0  # as in a process that has made nothing yet
    sp = compiled(small, _point(small))
    numbers = [leaf.id for leaf in sp.problem.variables() + sp.problem.parameters()]
    assert lin_utils.ID_COUNTER.count > max(numbers)


def test_an_unreadable_entry_is_removed_and_compiled_again(small, store):
    compiled(small, _point(small))
    (entry,) = _entries(store)
    entry.write_bytes(b"not a compiled problem")
    clear_compiled()
    sp = compiled(small, _point(small))
    assert sp.solve(1.0).objective is not None
    (again,) = _entries(store)
    assert again == entry and again.read_bytes() != b"not a compiled problem"


def test_a_change_of_code_or_versions_never_reads_an_old_entry(small, store, monkeypatch):
    compiled(small, _point(small))
    monkeypatch.setattr(compiled_store, "fingerprint", lambda: "another version")
    clear_compiled()
    compiled(small, _point(small))
    assert len(_entries(store)) == 2


def test_off_keeps_nothing_and_an_unwritable_directory_warns_once(small, tmp_path, monkeypatch):
    monkeypatch.setenv(compiled_store.STORE_ENV, "off")
    clear_compiled()
    compiled(small, _point(small))
    assert compiled_store.directory() is None
    blocker = tmp_path / "a file"
    blocker.write_text("")
    monkeypatch.setenv(compiled_store.STORE_ENV, str(blocker / "compiled"))
    compiled_store._warn_unwritable.cache_clear()
    with pytest.warns(RuntimeWarning, match="compiled problems are not kept in .*UEEJAM_COMPILED_DIR"):
        clear_compiled()
        compiled(small, _point(small))
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        clear_compiled()
        compiled(small, _point(small)).solve(1.0)  # the same reason again: no second warning
    clear_compiled()


def test_prune_drops_the_least_recently_used_first(tmp_path):
    for k, name in enumerate(("old", "mid", "new")):
        path = tmp_path / f"{name}.pkl.z"
        path.write_bytes(b"x" * 400_000)
        os.utime(path, (1000 + k, 1000 + k))
    compiled_store.prune(tmp_path, limit_mb=1.0)
    assert [p.stem for p in _entries(tmp_path)] == ["mid.pkl", "new.pkl"]


def test_a_solve_gives_the_same_design_from_an_empty_and_from_a_filled_store(small, store):
    first = ueejam.solve(small, "max-ee", cache=False)
    assert len(COMPILED) > 0 and len(_entries(store)) > 0
    clear_compiled()
    second = ueejam.solve(small, "max-ee", cache=False)
    assert second.metrics.energy_efficiency == first.metrics.energy_efficiency
    np.testing.assert_array_equal(second.q, first.q)


def test_a_write_that_fails_leaves_no_partial_file(tmp_path, monkeypatch):
    store = tmp_path / "compiled"
    monkeypatch.setenv(compiled_store.STORE_ENV, str(store))
    compiled_store._warn_unwritable.cache_clear()

    def full_disk(*args):
        raise OSError(28, "No space left on device")

    monkeypatch.setattr(compiled_store.os, "replace", full_disk)
    with pytest.warns(RuntimeWarning, match=r"compiled problems are not kept in .*No space left on device"):
        compiled_store.save("test", ("key",), {"entry": 1})
    assert list(store.iterdir()) == []  # neither the entry nor its temporary file
    compiled_store._warn_unwritable.cache_clear()

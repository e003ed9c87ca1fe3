"""Table I's options: every one pinned, so that a change of a default does not change Table I unseen."""

from __future__ import annotations

import dataclasses

import ueejam
from ueejam.options import TABLE1_OPTIONS, TABLE1_SETTINGS
from ueejam.paper.table1 import run_table1


def test_table1_pins_every_option():
    assert set(TABLE1_SETTINGS) == {f.name for f in dataclasses.fields(ueejam.SolveOptions)}  # a new option too
    assert {f.name: getattr(TABLE1_OPTIONS, f.name) for f in dataclasses.fields(TABLE1_OPTIONS)} == {
        "start": "auto",
        "strategy": "coarse-to-fine",
        "mu": 1e-3,
        "eta": 10.0,
        "max_outer": 200,
        "max_inner": 50,
        "coarse_dt": 2.0,
        "guarantee": True,
        "solver_options": (),
        "bound_height": True,
        "robust": True,
    }
    assert run_table1.__kwdefaults__["options"] is TABLE1_OPTIONS

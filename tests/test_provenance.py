"""The metadata every record carries: versions and units, each defined once."""

from __future__ import annotations

import dataclasses
from importlib.metadata import version

import pytest

import ueejam
from ueejam.model import SUMMARY_KEYS, SUMMARY_LABELS
from ueejam.provenance import (
    OPTION_UNITS,
    SCENARIO_UNITS,
    SUMMARY_UNITS,
    column_units,
    provenance,
    versions,
)


def test_the_summary_units_are_those_of_the_labels():
    assert tuple(SUMMARY_UNITS) == SUMMARY_KEYS
    for key, unit in SUMMARY_UNITS.items():
        if key != "max_residual":  # a relative violation: a pure number, its label has no unit
            assert SUMMARY_LABELS[key].endswith(f"({unit})"), key


def test_every_setting_has_a_unit():
    assert set(SCENARIO_UNITS) == set(ueejam.scenario.setting_names())
    assert set(OPTION_UNITS) == {f.name for f in dataclasses.fields(ueejam.SolveOptions)}


def test_versions_name_the_package_and_the_solvers():
    v = versions()
    assert v["ueejam"] == ueejam.__version__ == version("ueejam")
    assert {k: v[k] for k in ("numpy", "scipy", "cvxpy", "clarabel")} == {
        k: version(k) for k in ("numpy", "scipy", "cvxpy", "clarabel")
    }
    assert provenance({"T": "s"}) == {"versions": v, "units": {"T": "s"}}


@pytest.mark.parametrize(
    "column, unit",
    [
        ("energy_efficiency", "kbit/J"),
        ("T", "s"),
        ("P_m", "W"),
        ("start", ""),  # in a table, the start a run came from
        ("scenario.start", "m"),
        ("options.coarse_dt", "s"),
        ("ours_energy_j", "J"),
        ("paper_table1_throughput_kbit", "kbit"),
        ("reldiff_average_speed", "1"),
        ("wall_time_s", "s"),
        ("draw", None),  # a caller's label: unknown
    ],
)
def test_column_units(column, unit):
    assert column_units([column]) == {column: unit}


def test_a_benchmark_record_carries_the_versions_and_its_units():
    from benchmarks.host import record_units, with_provenance

    record = {"host_loop_s": [0.5], "kernel_rss_mb": 250.0, "pss_gb": 2.0, "first": {"p95": 3.0}, "steal": 0.01}
    record |= {"cpu_per_student": 1.2, "students": 30, "machine": "x86_64", "date": "2026-12-22"}
    kept = with_provenance(record)
    assert {k: kept[k] for k in record} == record and kept["versions"] == versions()
    assert (
        kept["units"]
        == record_units(record)
        == {
            "host_loop_s": "s",
            "kernel_rss_mb": "MB",
            "pss_gb": "GB",
            "first": "s",
            "steal": "1",
            "cpu_per_student": "CPU-s per student-minute",
            "students": "1",
            "machine": None,
            "date": None,
        }
    )

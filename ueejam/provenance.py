"""What every written record carries: the versions that produced it and the units of its numbers.

:func:`provenance` is the one helper that builds it; the sweep's ``sweep.json``, the
solution files' JSON (:func:`ueejam.write_solution`), Table I's ``versions.json`` and the
benchmarks' ``--record`` files all take it from here. The units are data, not prose:
:data:`SUMMARY_UNITS` for the keys of :meth:`ueejam.Metrics.summary` (the units inside
:data:`ueejam.model.SUMMARY_LABELS`), :data:`SCENARIO_UNITS` and :data:`OPTION_UNITS` for
the settings, :data:`COLUMN_UNITS` for the other columns of the tables; :func:`column_units`
looks up the columns of any table.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from importlib import metadata
from typing import Any

from .cache import solver_versions

#: Units of the keys of :meth:`ueejam.Metrics.summary` ("1": a pure number). Table I's
#: ``table1_*`` columns sum R[n] without dt (:ref:`erratum-units`) but keep the units of their headings.
SUMMARY_UNITS = {
    "average_speed": "m/s",
    "throughput_kbit": "kbit",
    "energy_j": "J",
    "energy_efficiency": "kbit/J",
    "table1_throughput_kbit": "kbit",
    "table1_energy_efficiency": "kbit/J",
    "delta_k_j": "J",
    "max_residual": "1",
}
#: Units of the settings of :class:`ueejam.Scenario`, its fields and its parts' shortcuts (SI; "" for names,
#: "1" for pure numbers; ``ueejam.scenario.setting_names``).
SCENARIO_UNITS = {
    "T": "s",
    "dt": "s",
    "H": "m",
    "source": "m",
    "start": "m",
    "end": "m",
    "jammers": "m",
    "P_s": "W",
    "P_m": "W",
    "bandwidth": "Hz",
    "noise_dbm_per_hz": "dBm/Hz",
    "beta0_db": "dB",
    "v_max": "m/s",
    "v_min": "m/s",
    "a_max": "m/s^2",
    "c1": "kg/m",
    "c2": "kg m^3/s^4",
    "g": "m/s^2",
    "mass": "kg",
    "v_start": "m/s",
    "v_end": "m/s",
    "kinematics": "",
    "jammer_radius": "m",
    "channel": "",
    "aircraft": "",
    "constraints": "m",
    "free_end_velocities": "",
    "P0": "W",
    "Pi": "W",
    "U_tip": "m/s",
    "v0": "m/s",
    "d0": "1",
    "rho": "kg/m^3",
    "solidity": "1",
    "rotor_area": "m^2",
}
#: Units of the fields of :class:`ueejam.SolveOptions` (the thresholds ``mu`` and ``eta`` are pure numbers).
OPTION_UNITS = {
    "start": "",
    "strategy": "",
    "mu": "1",
    "eta": "1",
    "max_outer": "1",
    "max_inner": "1",
    "coarse_dt": "s",
    "guarantee": "",
    "solver_options": "",
    "bound_height": "",
    "robust": "",
}
#: Units of the arrays of a solution file (:func:`ueejam.write_solution`).
ARRAY_UNITS = {"t": "s", "q": "m", "v": "m/s", "a": "m/s^2", "rate_bps": "bit/s", "power_w": "W"}
#: Units of the other columns of the sweep's and Table I's tables ("" for names, flags and text).
COLUMN_UNITS = {
    "algorithm": "",
    "case": "",
    "M": "1",
    "status": "",
    "message": "",
    "solves": "1",
    "converged": "",
    "from_cache": "",
    "note": "",
    "solution": "",
    "start": "",  # in a table, the start a run came from (a name); the scenario's start point is scenario.start
    "wall_time_s": "s",
}
#: Prefixes of a table's columns for Table I's runs (``paper_energy_j``, ``reldiff_energy_j``: a ratio minus 1).
_PREFIXES = {"paper_": None, "ours_": None, "reldiff_": "1"}


def package_version() -> str:
    """The installed version of ueejam (its distribution's metadata), "unknown" when it is not installed."""
    try:
        return metadata.version("ueejam")
    except metadata.PackageNotFoundError:
        return "unknown"


def versions() -> dict[str, str]:
    """ueejam's version and those of the libraries that decide the digits (:func:`ueejam.cache.solver_versions`)."""
    return {"ueejam": package_version(), **solver_versions()}


def column_units(columns: Iterable[str]) -> dict[str, str | None]:
    """The unit of each column of a table (None for a column of unknown meaning, e.g. a caller's label).

    A column is a summary key, a scenario field (``scenario.NAME`` for a field that is also an
    option), an option (``options.NAME``), a column of :data:`COLUMN_UNITS`, or one of Table I's
    ``paper_`` / ``ours_`` / ``reldiff_`` columns of a summary key.
    """
    out: dict[str, str | None] = {}
    for column in columns:
        name = column
        unit: str | None = None
        for prefix, fixed in _PREFIXES.items():
            if name.startswith(prefix) and name[len(prefix) :] in SUMMARY_UNITS:
                name, unit = name[len(prefix) :], fixed
        where, _, bare = name.rpartition(".")
        if unit is not None:
            pass
        elif where == "scenario":
            unit = SCENARIO_UNITS.get(bare)
        elif where == "options":
            unit = OPTION_UNITS.get(bare)
        else:
            for table in (SUMMARY_UNITS, COLUMN_UNITS, SCENARIO_UNITS, OPTION_UNITS):
                if name in table:
                    unit = table[name]
                    break
        out[column] = unit
    return out


def provenance(units: Mapping[str, Any]) -> dict[str, Any]:
    """The metadata every record carries: ``{"versions": versions(), "units": units}``.

    Parameters
    ----------
    units : mapping
        The units of the record's numbers: :func:`column_units` of a table's columns, or a
        mapping of mappings (a solution file: its scenario, options, metrics and arrays).
    """
    return {"versions": versions(), "units": {k: dict(v) if isinstance(v, Mapping) else v for k, v in units.items()}}

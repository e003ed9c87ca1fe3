"""Table I of the paper: its 12 runs, our numbers beside the paper's, and the checks.

The reproduction uses the paper's setting: Section IV's parameters, dt = 0.5 s,
Delta_K = 0 (:ref:`erratum-delta-k`), the starts of ``start="auto"`` (the straight line of the
paper's reference, :ref:`erratum-start`, among them; the loiter starts win the EE designs), and
for Max EE the guarantee of :func:`ueejam.solve` (never worse than the benchmarks).
"""

from __future__ import annotations

import csv
import json
from importlib import resources
from pathlib import Path

import numpy as np

from ..algorithms import LABELS, TABLE_ORDER, Solution
from ..initial import FEASIBILITY_TOL
from ..model import SUMMARY_LABELS
from ..options import TABLE1_OPTIONS, SolveOptions
from ..provenance import column_units, provenance
from ..scenario import paper_case
from ..sweeps import Task, run_note, run_tasks, write_csv

#: Largest relative differences from the paper that the reproduction accepts.
TOLERANCES = {"table1_throughput_kbit": 0.10, "energy_j": 0.20, "average_speed": 0.15}
#: Table I's columns as (key in ``Metrics.summary()`` and the paper's CSV, heading).
COLUMNS = tuple(
    (key, SUMMARY_LABELS[key])
    for key in ("average_speed", "table1_throughput_kbit", "energy_j", "table1_energy_efficiency")
)
#: The physical EE, dt * sum R / E, shown beside Table I's columns (the paper does not give it).
PHYSICAL_EE = "energy_efficiency"
CASES = (1, 2, 3, 4)
#: What :func:`check_table1` checks, in words.
CHECKS = (
    f"every run within TOLERANCES of the paper, Max-EE EE >= the paper's, the EE order in every case, "
    f"equal no-jamming energy in cases 2-4, eqs. (1)-(7) held to {FEASIBILITY_TOL:g}"
)


def _fmt(key: str) -> str:
    """Number format of a Table I column: EE to 0.01, speed to 0.1, the rest to 1."""
    return ".2f" if "efficiency" in key else (".1f" if "speed" in key else ".0f")


def paper_table1() -> list[dict]:
    """The paper's Table I as rows (algorithm, case, and the four columns)."""
    text = resources.files("ueejam").joinpath("data/table1.csv").read_text()
    rows = []
    for r in csv.DictReader(text.splitlines()):
        rows.append({"algorithm": r["algorithm"], "case": int(r["case"]), **{k: float(r[k]) for k, _ in COLUMNS}})
    return rows


def table1_tasks(**overrides) -> list[Task]:
    """The 12 runs, in the paper's order (algorithm-major); ``overrides`` change the scenarios."""
    return [Task(paper_case(k, **overrides), alg, {"case": k}) for alg in TABLE_ORDER for k in CASES]


def run_table1(
    *,
    jobs: int | None = None,
    executor=None,
    cache=None,
    progress: bool = True,
    scenario_overrides: dict | None = None,
    options: SolveOptions = TABLE1_OPTIONS,
    **option_values,
) -> dict[tuple[str, int], Solution]:
    """Solve the 12 runs of Table I (in parallel, through the cache).

    ``options`` (default :data:`ueejam.options.TABLE1_OPTIONS`; e.g.
    :data:`ueejam.options.AS_PRINTED`) with ``option_values`` (fields of
    :class:`ueejam.SolveOptions`) changed.
    ``cache`` follows the caching policy of :mod:`ueejam.cache` (default ``$UEEJAM_CACHE_DIR``
    when it is set, else a cache for this call only).

    Returns
    -------
    dict
        ``{(algorithm, case): Solution}``.

    Raises
    ------
    RuntimeError
        If any run fails, with each failed run's status.
    """
    tasks = table1_tasks(**(scenario_overrides or {}))
    results = run_tasks(
        tasks,
        executor=executor,
        jobs=jobs,
        cache=cache,
        progress=progress,
        desc="Table I",
        options=options,
        **option_values,
    )
    failed = [
        f"{t.algorithm} case {t.params['case']}: {status}: {msg}"
        for t, (sol, status, msg) in zip(tasks, results)
        if sol is None
    ]
    if failed:
        raise RuntimeError("Table I runs failed:\n" + "\n".join(failed))
    return {(t.algorithm, t.params["case"]): sol for t, (sol, _, _) in zip(tasks, results)}


def table1_rows(solutions: dict[tuple[str, int], Solution]) -> list[dict]:
    """Our Table I beside the paper's, with relative differences (ours / paper - 1)."""
    rows = []
    for p in paper_table1():
        sol = solutions[(p["algorithm"], p["case"])]
        ours = sol.metrics.summary()
        row = {"algorithm": p["algorithm"], "case": p["case"]}
        for key, _ in COLUMNS:
            row[f"paper_{key}"] = p[key]
            row[f"ours_{key}"] = ours[key]
            row[f"reldiff_{key}"] = ours[key] / p[key] - 1
        row[f"ours_{PHYSICAL_EE}"] = ours[PHYSICAL_EE]
        row["max_residual"] = ours["max_residual"]
        row["solves"] = sol.solves
        row["start"] = sol.start
        row["converged"] = sol.converged
        row["wall_time_s"] = sol.wall_time
        row["note"] = run_note(sol)
        rows.append(row)
    return rows


def check_table1(rows: list[dict]) -> list[str]:
    """The reproduction's checks (:data:`CHECKS`): the failures, an empty list when all hold.

    Every row within :data:`TOLERANCES` of the paper; every Max-EE EE at least the
    paper's; in every case EE(Max EE) > EE(Max EE without jamming) > EE(Max Throughput);
    the Max-EE-without-jamming energy equal in cases 2-4; eqs. (1)-(7) held to
    ``FEASIBILITY_TOL`` (relative), as for a starting point.
    """
    failures = []
    by = {(r["algorithm"], r["case"]): r for r in rows}
    for r in rows:
        name = f"{r['algorithm']} case {r['case']}"
        for key, tol in TOLERANCES.items():
            d = r[f"reldiff_{key}"]
            if abs(d) > tol:
                failures.append(f"{name}: {key} differs from the paper by {d:+.1%} (allowed {tol:.0%})")
        if r["max_residual"] > FEASIBILITY_TOL:
            failures.append(f"{name}: eqs. (1)-(7) violated by {r['max_residual']:.1e} (relative)")
        ours, paper = r["ours_table1_energy_efficiency"], r["paper_table1_energy_efficiency"]
        if r["algorithm"] == "max-ee" and ours < paper:
            failures.append(f"{name}: EE {ours:.3f} below the paper's {paper:.3f}")
    ee = "ours_table1_energy_efficiency"
    for k in CASES:
        a, b, c = (by[(alg, k)][ee] for alg in ("max-ee", "max-ee-no-jamming", "max-throughput"))
        if not a > b > c:
            failures.append(
                f"case {k}: EE order Max EE {a:.3f} > without jamming {b:.3f} > Max Throughput {c:.3f} fails"
            )
    energies = [by[("max-ee-no-jamming", k)]["ours_energy_j"] for k in (2, 3, 4)]
    if max(energies) - min(energies) > 1e-9 * max(energies):
        failures.append(f"Max EE without jamming: energies of cases 2-4 differ: {energies}")
    return failures


def format_table1(rows: list[dict]) -> str:
    """Paper, ours and relative difference side by side, as fixed-width text."""
    head = f"{'algorithm':<18} {'case':>4}"
    for _, title in COLUMNS:
        head += f" | {title:^30}"
    sub = f"{'':<18} {'':>4}" + "".join(f" | {'paper':>10} {'ours':>10} {'diff':>7}" for _ in COLUMNS)
    lines = [head, sub, "-" * len(sub)]
    for r in rows:
        line = f"{r['algorithm']:<18} {r['case']:>4}"
        for key, _ in COLUMNS:
            p, o, fmt = r[f"paper_{key}"], r[f"ours_{key}"], _fmt(key)
            line += f" | {p:>10{fmt}} {o:>10{fmt}} {r[f'reldiff_{key}']:>+7.1%}"
        lines.append(line)
    lines.append(
        "Throughput and EE in Table I's convention: sum_n R[n] without dt (the book's errata, erratum-units); "
        "physical kbit/J = EE * dt."
    )
    return "\n".join(lines)


def table1_html(rows: list[dict]) -> str:
    """Table I as an HTML table: paper, ours and the relative difference for each column, and our physical EE."""
    head = "".join(f'<th colspan="3">{title}</th>' for _, title in COLUMNS)
    sub = "".join("<th>paper</th><th>ours</th><th>diff</th>" for _ in COLUMNS)
    physical = SUMMARY_LABELS[PHYSICAL_EE].replace(" (", "<br>(")
    body = []
    for r in rows:
        cells = [f"<td>{LABELS[r['algorithm']]}</td><td>{r['case']}</td>"]
        for key, _ in COLUMNS:
            fmt = _fmt(key)
            cells.append(
                f"<td>{r[f'paper_{key}']:{fmt}}</td><td><b>{r[f'ours_{key}']:{fmt}}</b></td>"
                f"<td>{r[f'reldiff_{key}']:+.1%}</td>"
            )
        cells.append(f"<td>{r[f'ours_{PHYSICAL_EE}']:.3f}</td>")
        body.append("<tr>" + "".join(cells) + "</tr>")
    style = (
        "<style>table.table1 {font-size: 0.8em; border-collapse: collapse}"
        " table.table1 td, table.table1 th {padding: 2px 5px; text-align: right; white-space: nowrap}"
        " table.table1 td:first-child {text-align: left}"
        " table.table1 tbody tr:nth-child(4n+1) td {border-top: 1px solid #ccc}</style>"
    )
    return (
        f'{style}<div style="overflow-x: auto"><table class="table1"><thead><tr><th rowspan="2">algorithm</th>'
        f'<th rowspan="2">case</th>{head}<th rowspan="2">ours: {physical}</th></tr><tr>{sub}</tr></thead>'
        f"<tbody>{''.join(body)}</tbody></table></div>"
    )


def write_table1(out: str | Path, rows: list[dict], solutions: dict[tuple[str, int], Solution]) -> list[Path]:
    """Write ``table1.csv``, ``table1.json``, ``table1.meta.json``, ``versions.json`` and the trajectories.

    ``table1.meta.json`` is :func:`ueejam.provenance.provenance` of the table: the versions of
    ueejam and of the libraries that decide the digits (numpy, scipy, cvxpy, Clarabel, Python)
    and the unit of every column. ``versions.json`` holds the same versions alone, as a flat
    mapping (the Table I page reads it). The trajectories are
    ``trajectories/<algorithm>-case<k>.npz`` (q, v, a).
    """
    out = Path(out)
    (out / "trajectories").mkdir(parents=True, exist_ok=True)
    written = [out / "table1.csv", out / "table1.json", out / "table1.meta.json", out / "versions.json"]
    write_csv(rows, written[0])
    written[1].write_text(json.dumps(rows, indent=2, default=float))
    columns = list(dict.fromkeys(k for r in rows for k in r))
    meta = {"csv": written[0].name, "columns": columns, **provenance(column_units(columns))}
    written[2].write_text(json.dumps(meta, indent=1) + "\n")
    written[3].write_text(json.dumps(meta["versions"], indent=2) + "\n")
    for (alg, k), sol in solutions.items():
        path = out / "trajectories" / f"{alg}-case{k}.npz"
        np.savez(path, q=sol.q, v=sol.v, a=sol.a)
        written.append(path)
    return written

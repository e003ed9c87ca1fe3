"""The book's helpers: HTML outputs with a Markdown form for the PDF, and the start in words."""

from __future__ import annotations

import pytest

from ueejam.options import AUTO_RANK_ITERATIONS, AUTO_STARTS, SolveOptions, describe_start
from ueejam.paper.booktools import Shown, html_table, html_to_markdown


def test_html_table_becomes_a_captioned_pipe_table():
    markup = html_table(
        [{"a": 1.234, "b": "x"}, {"a": float("nan"), "b": "y|z"}],
        [("a", "A (m)", ".2f"), ("b", "B", "")],
        caption="two rows",
    )
    assert html_to_markdown(markup).splitlines() == [
        "```{table} two rows",
        "| A (m) | B |",
        "|---|---|",
        "| 1.23 | x |",
        "| – | y\\|z |",
        "```",
    ]


def test_grouped_headings_stay_grouped_and_markup_survives():
    markup = (
        "<style>td {color: red}</style><p>Table <b>I</b>:</p><table><thead>"
        '<tr><th rowspan="2">alg</th><th colspan="2">EE</th></tr><tr><th>paper</th><th>ours</th></tr>'
        "</thead><tbody><tr><td>A</td><td>1</td><td><b>2</b></td></tr></tbody></table>"
    )
    # grouped columns stay grouped in the PDF: a LaTeX tabular, the group's title over its columns
    assert html_to_markdown(markup) == "\n".join(
        [
            "Table **I**:",
            "",
            "```{raw} latex",
            "\\begin{center}\\small\\setlength{\\tabcolsep}{3pt}",
            "\\begin{tabular}{lrr}",
            "\\hline",
            " & \\multicolumn{2}{c}{EE} \\\\ \\cline{2-3}",
            "alg & paper & ours \\\\",
            "\\hline",
            "A & 1 & \\textbf{2} \\\\",
            "\\hline",
            "\\end{tabular}",
            "\\end{center}",
            "```",
        ]
    )


def test_a_table_with_one_heading_row_is_a_pipe_table():
    markup = (
        "<table><thead><tr><th>alg</th><th>EE</th></tr></thead><tbody><tr><td>A</td><td>-1</td></tr></tbody></table>"
    )
    assert html_to_markdown(markup) == "| alg | EE |\n|---|---|\n| A | \u22121 |"


def test_shown_gives_html_to_the_web_and_markdown_to_latex():
    shown = Shown("<p>EE <b>3.2</b></p>")
    assert shown._repr_html_() == "<p>EE <b>3.2</b></p>"
    assert shown._repr_markdown_() == "EE **3.2**" == repr(shown)
    assert Shown("<p>x</p>", markdown="y")._repr_markdown_() == "y"


def test_describe_start_follows_the_options():
    text = describe_start(SolveOptions())
    assert text.startswith('start="auto"')
    assert all(f'"{name}"' in text for name in AUTO_STARTS["ee"])
    assert f"{AUTO_RANK_ITERATIONS['ee']} SCA iteration" in text and "2 s slots" in text
    assert "4 s slots" in describe_start(SolveOptions(coarse_dt=4.0))
    assert "the scenario's slots" in describe_start(SolveOptions(strategy="merged"))
    thr = describe_start(SolveOptions(), "throughput")
    assert all(f'"{name}"' in thr for name in AUTO_STARTS["throughput"]) and "before any SCA iteration" in thr
    assert describe_start(SolveOptions(start="straight")) == 'start="straight": SCA runs from "straight" alone'
    assert '"straight", "over-source"' in describe_start(SolveOptions(start=["straight", "over-source"]))


def test_describe_start_rejects_an_unknown_objective():
    with pytest.raises(ValueError, match="objective must be one of ee, throughput, energy, got 'power'"):
        describe_start(SolveOptions(), "power")


def test_a_wide_table_gets_a_smaller_font_in_the_pdf_only():
    columns = [(k, k.upper(), "d") for k in "abcdefghi"]
    markdown = html_to_markdown(html_table([dict.fromkeys("abcdefghi", 1)], columns))
    assert markdown.startswith("```{raw} latex\n\\begingroup\\scriptsize\n```") and markdown.endswith("\\endgroup\n```")
    assert "| A | B | C | D | E | F | G | H | I |" in markdown
    assert "raw" not in html_to_markdown(html_table([{"a": 1}], columns[:1]))
    signs = html_to_markdown(html_table([{"a": -0.004, "b": "a-1"}], [("a", "A", "+.1%"), ("b", "B", "")]))
    assert "| \u22120.4% | a-1 |" in signs  # a minus sign LaTeX does not break after; a hyphen in a word stays


def test_benchmark_records_are_found_where_the_caller_says(tmp_path, monkeypatch):
    from pathlib import Path

    from ueejam.classroom.records import RECORDS, load_records, save_record
    from ueejam.paper.booktools import BENCH_RESULTS_ENV, COMPILE_RECORD, BenchResult

    monkeypatch.delenv(BENCH_RESULTS_ENV)
    with pytest.raises(ValueError, match=r"compile-bench.json is a benchmark record of the repository .*UEEJAM_BENCH"):
        Path(COMPILE_RECORD)
    with pytest.raises(ValueError, match=r"classroom-bench.json is a benchmark record"):
        load_records()
    monkeypatch.setenv(BENCH_RESULTS_ENV, str(tmp_path))
    assert Path(RECORDS) == tmp_path / "classroom-bench.json" and Path(BenchResult("x.json")) == tmp_path / "x.json"
    save_record({"students": 3, "behaviour": "steady", "spares": 2}, RECORDS)
    assert load_records() == [{"students": 3, "behaviour": "steady", "spares": 2}]


def test_no_module_of_the_package_names_a_repository_path():
    """The wheel has no benchmarks/: the package takes the path of a benchmark record from its caller."""
    import re
    from pathlib import Path

    import ueejam

    built = re.compile(r"""/ *["']benchmarks["']|["']benchmarks/results""")  # a path joined in code
    for path in Path(ueejam.__file__).parent.rglob("*.py"):
        assert not built.search(path.read_text()), path.name
    assert built.search('ROOT / "benchmarks" / "results"') and built.search('Path("benchmarks/results/x.json")')

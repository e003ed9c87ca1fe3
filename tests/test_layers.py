"""The package's floors: each module imports only its own row of book/contributing.md's picture and the rows below.

The picture is read from the contributor page, so it cannot drift from the code; the
imports are read from the source with ``ast`` (imports inside functions included, and those
under ``if TYPE_CHECKING:``: a type-only import is a tie between the modules too), so a lazy
import cannot hide a circle either.
"""

from __future__ import annotations

import ast
import re
import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parents[1]

#: The floors, bottom first: the core (importable without ipywidgets or Voila), the reproduction,
#: the classroom, the command line, and the benchmarks outside the package.
FLOORS = ("core", "paper", "classroom", "entry", "benchmarks")
#: Modules outside the project that a floor may not import (the core stays GUI-free).
FORBIDDEN = {"core": ("ipywidgets", "voila", "playwright", "myst_nb"), "paper": ("ipywidgets", "voila", "playwright")}


def floor_of(module: str) -> str:
    if module.startswith("benchmarks"):
        return "benchmarks"
    if module in ("ueejam.cli", "ueejam.__main__"):
        return "entry"
    for sub in ("paper", "classroom"):
        if module.startswith(f"ueejam.{sub}"):
            return sub
    return "core"


def module_name(path: Path) -> str:
    parts = list(path.relative_to(ROOT).with_suffix("").parts)
    return ".".join(parts[:-1] if parts[-1] == "__init__" else parts)


def imports(path: Path) -> set[tuple[str, tuple[str, ...]]]:
    """What ``path`` imports, as (module, names) with absolute module names; ``if TYPE_CHECKING:`` included."""
    name = module_name(path)
    package = name if path.name == "__init__.py" else name.rsplit(".", 1)[0]
    found: set[tuple[str, tuple[str, ...]]] = set()

    def visit(node: ast.AST) -> None:
        for child in ast.iter_child_nodes(node):
            if isinstance(child, ast.Import):
                found.update((alias.name, ()) for alias in child.names)
            elif isinstance(child, ast.ImportFrom):
                mod = child.module or ""
                if child.level:
                    parts = package.split(".")
                    mod = ".".join(parts[: len(parts) - child.level + 1] + ([mod] if mod else []))
                found.add((mod, tuple(alias.name for alias in child.names)))
            visit(child)

    visit(ast.parse(path.read_text()))
    return found


def project_files() -> dict[str, Path]:
    # ueejam/paper/checks holds the exercises' otter-grader checks: data files read by otter, not modules
    return {
        module_name(p): p
        for d in ("ueejam", "benchmarks")
        for p in (ROOT / d).rglob("*.py")
        if p.parent.name != "checks"
    }


def graph() -> dict[str, set[str]]:
    """Project module -> the project modules it imports ("from pkg import mod" is mod, not pkg's __init__)."""
    files = project_files()
    out = {}
    for name, path in files.items():
        deps = set()
        for mod, names in imports(path):
            subs = {f"{mod}.{n}" for n in names if f"{mod}.{n}" in files}
            deps |= subs if subs and len(subs) == len(names) else subs | {mod}
        out[name] = {d for d in deps if d in files and d != name}
    return out


def test_each_floor_imports_only_its_own_and_the_floors_below():
    wrong = [
        f"{mod} ({floor_of(mod)}) imports {dep} ({floor_of(dep)})"
        for mod, deps in graph().items()
        for dep in deps
        if FLOORS.index(floor_of(dep)) > FLOORS.index(floor_of(mod))
    ]
    assert not wrong, "\n".join(wrong)


def picture_rows(text: str | None = None) -> list[set[str]]:
    """The rows of the layer picture on book/contributing.md, top row first, as sets of module names."""
    text = (ROOT / "book" / "contributing.md").read_text() if text is None else text
    block = text.split("## The layers", 1)[1].split("```text", 1)[1].split("```", 1)[0]
    rows = []
    for line in block.strip().splitlines():
        package, modules = re.split(r"\s{2,}", line.strip(), maxsplit=2)[:2]
        rows.append({package if m == "__init__" else f"{package}.{m}" for m in modules.split()})
    return rows


def test_the_contributor_page_s_picture_holds_every_module_and_its_rows_import_only_downwards():
    rows = picture_rows()
    row_of = {m: k for k, row in enumerate(rows) for m in row}
    g = graph()
    assert sorted(set(g) - set(row_of)) == [], "modules missing from book/contributing.md's picture"
    assert sorted(set(row_of) - set(g)) == [], "the picture names modules that do not exist"
    upward = [f"{m} imports {d}, a row above it" for m, deps in g.items() for d in deps if row_of[d] < row_of[m]]
    assert not upward, "\n".join(upward)


def test_the_core_and_the_reproduction_import_no_gui():
    wrong = [
        f"{mod} imports {dep}"
        for mod, path in project_files().items()
        for dep, _ in imports(path)
        if dep.split(".")[0] in FORBIDDEN.get(floor_of(mod), ())
    ]
    assert not wrong, "\n".join(wrong)


def test_no_import_circle():
    g = graph()
    done: set[str] = set()

    def walk(node: str, stack: list[str]) -> None:
        if node in stack:
            raise AssertionError("import circle: " + " -> ".join(stack[stack.index(node) :] + [node]))
        if node in done:
            return
        for dep in sorted(g[node]):
            walk(dep, stack + [node])
        done.add(node)

    for node in sorted(g):
        walk(node, [])


def test_the_checks_see_a_circle_and_a_floor_broken(tmp_path, monkeypatch):
    """The checks above can fail: a made-up core module that imports the classroom is caught by both."""
    pkg = tmp_path / "ueejam"
    (pkg / "classroom").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "model.py").write_text("def f():\n    from .classroom import server\n")
    (pkg / "classroom" / "__init__.py").write_text("")
    (pkg / "classroom" / "server.py").write_text("from .. import model\n")
    (tmp_path / "benchmarks").mkdir()
    monkeypatch.setattr(sys.modules[__name__], "ROOT", tmp_path)
    with pytest.raises(AssertionError, match=r"ueejam.model \(core\) imports ueejam.classroom.server \(classroom\)"):
        test_each_floor_imports_only_its_own_and_the_floors_below()
    with pytest.raises(AssertionError, match=r"import circle: ueejam.classroom.server -> ueejam.model"):
        test_no_import_circle()

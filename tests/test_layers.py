"""The layering holds: a pure core without pygame, files or clocks; no import cycles.

The import contracts live in ``pyproject.toml`` (``[tool.importlinter]``) and
``.ci/run`` runs ``lint-imports`` before the tests; this module runs them too, so
the README's test command checks them, and adds what an import contract cannot
see: calls of built-ins such as ``open()`` in the core, and cycles between single
modules (``acyclic_siblings`` compares sibling packages).
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import grimp
import pytest

REPO = Path(__file__).resolve().parents[1]
CORE = ("kiosk/strokes.py", "kiosk/peaks.py", "kiosk/sketch", "kiosk/doodle", "kiosk/animation")

#: Built-ins that reach files, the terminal or the interpreter.
FORBIDDEN_CALLS = {"open", "print", "input", "exec", "eval", "compile", "breakpoint", "__import__"}
#: numpy functions that read or write files.
FORBIDDEN_NUMPY = {
    "load",
    "save",
    "savez",
    "savetxt",
    "loadtxt",
    "fromfile",
    "genfromtxt",
    "memmap",
}


def core_files() -> list[Path]:
    files: list[Path] = []
    for entry in CORE:
        path = REPO / entry
        files.extend(sorted(path.rglob("*.py")) if path.is_dir() else [path])
    return files


def test_the_import_contracts_hold() -> None:
    result = subprocess.run(
        [
            sys.executable,
            "-c",
            "import sys; from importlinter.cli import lint_imports_command;"
            " sys.argv = ['lint-imports', '--no-cache']; lint_imports_command()",
        ],
        capture_output=True,
        text=True,
        cwd=REPO,
        env={**os.environ, "PYTHONPATH": str(REPO)},
        timeout=300,
    )
    assert result.returncode == 0, result.stdout[-3000:] + result.stderr[-2000:]
    assert "BROKEN" not in result.stdout and "KEPT" in result.stdout


@pytest.mark.parametrize("path", core_files(), ids=lambda p: p.relative_to(REPO).as_posix())
def test_the_core_calls_nothing_that_reaches_files_or_the_terminal(path: Path) -> None:
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    found = []
    for node in ast.walk(tree):
        if not isinstance(node, ast.Call):
            continue
        function = node.func
        if isinstance(function, ast.Name) and function.id in FORBIDDEN_CALLS:
            found.append(f"{function.id}() at line {node.lineno}")
        if (
            isinstance(function, ast.Attribute)
            and function.attr in FORBIDDEN_NUMPY | {"tofile"}
            and (function.attr == "tofile" or ast.unparse(function.value) in ("np", "numpy"))
        ):
            found.append(f"{ast.unparse(function)}() at line {node.lineno}")
    assert found == []


def module_cycles(package: str) -> list[list[str]]:
    """Strongly connected groups (more than one module) among ``package``'s modules."""
    graph = grimp.build_graph(package.split(".")[0], exclude_type_checking_imports=True)
    modules = sorted(m for m in graph.modules if m == package or m.startswith(package + "."))
    edges = {m: sorted(graph.find_modules_directly_imported_by(m) & set(modules)) for m in modules}
    # Tarjan's algorithm, iteratively.
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    groups: list[list[str]] = []
    counter = 0
    for root in modules:
        if root in index:
            continue
        work = [(root, iter(edges[root]))]
        index[root] = low[root] = counter
        counter += 1
        stack.append(root)
        on_stack.add(root)
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = counter
                    counter += 1
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(edges[child])))
                elif child in on_stack:
                    low[node] = min(low[node], index[child])
                continue
            work.pop()
            if work:
                parent = work[-1][0]
                low[parent] = min(low[parent], low[node])
            if low[node] == index[node]:
                group = []
                while True:
                    member = stack.pop()
                    on_stack.discard(member)
                    group.append(member)
                    if member == node:
                        break
                if len(group) > 1:
                    groups.append(sorted(group))
    return groups


#: Cycles known today, to be removed (then deleted here): none may be added.
KNOWN_CYCLES = {
    # drivers.hid.profiles checks a profile's parser name against drivers.hid.parsers,
    # which reads the profiles.
    "drivers.hid": [["drivers.hid.parsers", "drivers.hid.profiles"]],
}


@pytest.mark.parametrize(
    "package", ["kiosk.doodle", "kiosk.sketch", "kiosk.animation", "drivers.hid"]
)
def test_no_new_import_cycles(package: str) -> None:
    cycles = module_cycles(package)
    known = KNOWN_CYCLES.get(package, [])
    assert [c for c in cycles if c not in known] == [], cycles


def test_the_cycle_finder_finds_a_cycle(tmp_path: Path, monkeypatch: pytest.MonkeyPatch) -> None:
    package = tmp_path / "loopy"
    package.mkdir()
    (package / "__init__.py").write_text("")
    (package / "a.py").write_text("from loopy import b\n")
    (package / "b.py").write_text("from loopy import c\n")
    (package / "c.py").write_text("import loopy.a\n")
    (package / "d.py").write_text("import loopy.a\n")
    monkeypatch.syspath_prepend(str(tmp_path))
    assert module_cycles("loopy") == [["loopy.a", "loopy.b", "loopy.c"]]


@pytest.mark.parametrize(
    "command",
    [
        ["recognize", "examples/cat.inkml"],
        ["interpret", "examples/cat.inkml", "examples/walk.inkml", "--json"],
        ["animate", "examples/cat.inkml", "examples/walk.inkml", "--json"],
    ],
    ids=lambda c: c[0],
)
def test_the_command_line_imports_only_what_the_command_needs(command: list[str]) -> None:
    # scipy.signal alone takes longer to import than the rest of such a call.
    result = subprocess.run(
        [sys.executable, "-X", "importtime", "-m", "kiosk", *command],
        capture_output=True,
        text=True,
        cwd=REPO,
        env={**os.environ, "PYTHONPATH": str(REPO)},
        timeout=120,
    )
    assert result.returncode == 0, result.stderr[-2000:]
    imported = {line.rsplit("|", 1)[-1].strip() for line in result.stderr.splitlines()}
    unwanted = ("scipy.signal", "pygame", "PIL", "kiosk.app", "kiosk.gallery")
    assert (
        sorted(
            m
            for m in imported
            if m.split(".")[0] in ("scipy", "pygame", "PIL", "kiosk")
            and any(m == u or m.startswith(u + ".") for u in unwanted)
        )
        == []
    )

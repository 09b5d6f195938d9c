"""The layering holds: a pure core without pygame, files or clocks; no import cycles.

The import contracts live in ``pyproject.toml`` (``[tool.importlinter]``) and
``.ci/run`` runs ``lint-imports`` before the tests; this module runs them too, so
the README's test command checks them, and adds what an import contract cannot
see: calls of built-ins such as ``open()`` in the core, and cycles between single
modules, imports inside functions and under ``TYPE_CHECKING`` included
(``acyclic_siblings`` compares sibling packages and skips ``TYPE_CHECKING``).
"""

from __future__ import annotations

import ast
import os
import subprocess
import sys
from pathlib import Path

import pytest

REPO = Path(__file__).resolve().parents[1]
CORE = (
    "kiosk/strokes.py",
    "kiosk/peaks.py",
    "kiosk/reasons.py",
    "kiosk/sketch",
    "kiosk/doodle",
    "kiosk/animation",
)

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


def _modules(package: str, root: Path) -> dict[str, Path]:
    """``package``'s modules (the package itself included) and their source files."""
    folder = root.joinpath(*package.split("."))
    out = {}
    for path in sorted(folder.rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        out[".".join(parts)] = path
    return out


def _imports(name: str, path: Path, known: set[str]) -> set[str]:
    """The modules of ``known`` that module ``name`` imports, anywhere in its source."""
    tree = ast.parse(path.read_text(encoding="utf-8"), str(path))
    is_package = path.name == "__init__.py"
    found: set[str] = set()
    for node in ast.walk(tree):
        if isinstance(node, ast.Import):
            found.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            base = node.module or ""
            if node.level:
                anchor = name.split(".")
                anchor = anchor if is_package else anchor[:-1]
                anchor = anchor[: len(anchor) - (node.level - 1)]
                base = ".".join([*anchor, base] if base else anchor)
            for alias in node.names:
                child = f"{base}.{alias.name}"
                found.add(child if child in known else base)
    return {module for module in found if module in known and module != name}


def import_graph(package: str, root: Path = REPO) -> dict[str, set[str]]:
    """Module -> the modules of ``package`` it imports, read from the source with :mod:`ast`.

    Every ``import`` and ``from ... import`` counts, also inside functions and
    under ``TYPE_CHECKING``: a cycle hidden in a function is still two modules
    that need each other. ``from package import name`` is an edge to
    ``package.name`` when that is a module, else to ``package``, as
    import-linter counts them.
    """
    modules = _modules(package, root)
    known = set(modules)
    return {name: _imports(name, path, known) for name, path in modules.items()}


def cycles(edges: dict[str, set[str]]) -> list[list[str]]:
    """The strongly connected groups of more than one module (Tarjan, iteratively)."""
    index: dict[str, int] = {}
    low: dict[str, int] = {}
    stack: list[str] = []
    on_stack: set[str] = set()
    groups: list[list[str]] = []
    for root in sorted(edges):
        if root in index:
            continue
        index[root] = low[root] = len(index)
        stack.append(root)
        on_stack.add(root)
        work = [(root, iter(sorted(edges[root])))]
        while work:
            node, children = work[-1]
            child = next(children, None)
            if child is not None:
                if child not in index:
                    index[child] = low[child] = len(index)
                    stack.append(child)
                    on_stack.add(child)
                    work.append((child, iter(sorted(edges.get(child, ())))))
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


@pytest.mark.parametrize(
    "package", ["kiosk.app", "kiosk.doodle", "kiosk.sketch", "kiosk.animation", "drivers.hid"]
)
def test_no_import_cycles(package: str) -> None:
    edges = import_graph(package)
    assert len(edges) > 3  # the package was found
    assert cycles(edges) == []


def test_the_cycle_finder_finds_a_cycle() -> None:
    assert cycles({"a": {"b"}, "b": {"c"}, "c": {"a"}, "d": {"a"}}) == [["a", "b", "c"]]
    assert cycles({"a": {"b"}, "b": set()}) == []
    assert cycles({"a": {"b"}, "b": {"a"}, "c": {"d"}, "d": {"c"}}) == [["a", "b"], ["c", "d"]]


def test_the_import_graph_sees_every_kind_of_import(tmp_path: Path) -> None:
    package = tmp_path / "loopy"
    (package / "sub").mkdir(parents=True)
    (package / "__init__.py").write_text("")
    (package / "sub" / "__init__.py").write_text("from . import e\n")
    (package / "a.py").write_text("from loopy import b\n")
    (package / "b.py").write_text("def later():\n    from .c import thing\n")
    (package / "c.py").write_text(
        "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    import loopy.a\n"
    )
    (package / "d.py").write_text("import loopy.a\nfrom loopy.sub import e\n")
    (package / "sub" / "e.py").write_text("from .. import d\n")
    edges = import_graph("loopy", tmp_path)
    assert edges["loopy.b"] == {"loopy.c"} and edges["loopy.c"] == {"loopy.a"}
    assert edges["loopy.d"] == {"loopy.a", "loopy.sub.e"}
    assert edges["loopy.sub"] == {"loopy.sub.e"} and edges["loopy.sub.e"] == {"loopy.d"}
    assert cycles(edges) == [["loopy.a", "loopy.b", "loopy.c"], ["loopy.d", "loopy.sub.e"]]


def test_the_screens_read_the_view_not_the_app() -> None:
    edges = import_graph("kiosk.app")
    for module, targets in edges.items():
        if module.startswith("kiosk.app.screens"):
            assert "kiosk.app.visit" not in targets, module
    assert "kiosk.app.state" in edges["kiosk.app.screens"]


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

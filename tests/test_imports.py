"""The Python package has no import circle.

A circle works only while every module in it happens to be imported in one order; the first
caller that enters it elsewhere gets a half-initialised module. The graph is built from the
source with ``ast`` (no module is imported), so a circle hidden inside a function body counts too.
"""

from __future__ import annotations

import ast
from pathlib import Path

PACKAGE = Path(__file__).parents[1] / "python"


def _modules(root: Path) -> dict[str, Path]:
    """Every module under root/jointlab, by dotted name (a package by its own name)."""
    found = {}
    for path in sorted((root / "jointlab").rglob("*.py")):
        parts = list(path.relative_to(root).with_suffix("").parts)
        if parts[-1] == "__init__":
            parts.pop()
        found[".".join(parts)] = path
    return found


def _imports(name: str, path: Path, modules: dict[str, Path]) -> set[str]:
    """The jointlab modules one module imports, anywhere in its body."""
    is_package = path.name == "__init__.py"
    package = name if is_package else name.rpartition(".")[0]
    deps = set()
    for node in ast.walk(ast.parse(path.read_text(), filename=str(path))):
        if isinstance(node, ast.Import):
            deps.update(alias.name for alias in node.names)
        elif isinstance(node, ast.ImportFrom):
            if node.level:
                base = package.split(".")
                base = base[: len(base) - (node.level - 1)]
                source = ".".join(base + ([node.module] if node.module else []))
            else:
                source = node.module or ""
            deps.add(source)
            # `from pkg import name` names the module pkg.name when there is one
            deps.update(f"{source}.{alias.name}" for alias in node.names)
    return {dep for dep in deps if dep in modules and dep != name}


def import_graph(root: Path = PACKAGE) -> dict[str, set[str]]:
    modules = _modules(root)
    return {name: _imports(name, path, modules) for name, path in modules.items()}


def find_cycle(graph: dict[str, set[str]]) -> list[str] | None:
    """One circle of the graph as a list of modules (first == last), or None."""
    state: dict[str, int] = {}  # 1 while on the path, 2 when done
    path: list[str] = []

    def visit(node: str) -> list[str] | None:
        state[node] = 1
        path.append(node)
        for dep in sorted(graph[node]):
            if state.get(dep) == 1:
                return path[path.index(dep) :] + [dep]
            if dep not in state and (cycle := visit(dep)):
                return cycle
        path.pop()
        state[node] = 2
        return None

    for node in sorted(graph):
        if node not in state and (cycle := visit(node)):
            return cycle
    return None


def test_the_graph_sees_the_package():
    graph = import_graph()
    assert "jointlab" in graph
    assert "jointlab.errors" in graph
    assert sum(len(deps) for deps in graph.values()) > len(graph)


def test_relative_and_from_imports_are_edges(tmp_path):
    pkg = tmp_path / "jointlab"
    (pkg / "sub").mkdir(parents=True)
    (pkg / "__init__.py").write_text("")
    (pkg / "top.py").write_text("def f():\n    import jointlab.sub.b\n")
    (pkg / "sub" / "__init__.py").write_text("from .a import x\n")
    (pkg / "sub" / "a.py").write_text("from .. import top\nx = 1\n")
    (pkg / "sub" / "b.py").write_text("from jointlab.sub import a\n")
    graph = import_graph(tmp_path)
    assert graph["jointlab.sub"] == {"jointlab.sub.a"}
    assert graph["jointlab.sub.a"] == {"jointlab", "jointlab.top"}
    assert graph["jointlab.sub.b"] == {"jointlab.sub", "jointlab.sub.a"}
    assert graph["jointlab.top"] == {"jointlab.sub.b"}
    assert find_cycle(graph) == [
        "jointlab.sub",
        "jointlab.sub.a",
        "jointlab.top",
        "jointlab.sub.b",
        "jointlab.sub",
    ]
    assert find_cycle({"a": {"b"}, "b": set()}) is None


def test_no_import_cycle():
    cycle = find_cycle(import_graph())
    assert cycle is None, "import circle: " + " -> ".join(cycle)

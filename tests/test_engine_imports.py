"""The engine crate's modules use each other without a circle, as the Python package's do
(tests/test_imports.py).

The graph is read from the source: a module depends on another when it names a path into it
(`use crate::world::World`, `super::interface::ContactLaw`, an inline `crate::par::...`).
Re-exports (`pub use law::linear::LinearLaw` in `contact/mod.rs`, the crate root's) are not
uses: a path through one is followed to the module that defines the item. Test modules
(`#[cfg(test)] mod tests`) are left out; they may use anything.
"""

from __future__ import annotations

import re
from pathlib import Path

from test_imports import find_cycle

SRC = Path(__file__).parents[1] / "crates" / "dem2d" / "src"
PUB_USE = re.compile(r"\bpub(?:\([^)]*\))?\s+use\s+([^;]+);")
CFG_TEST_MOD = r"#\[cfg\(test\)\]\s*(?:pub(?:\([^)]*\))?\s+)?mod\s+(\w+)\s*"


def modules(src: Path) -> dict[str, Path]:
    """Every module file by its path in the crate ("" for lib.rs, "world::step", ...)."""
    found = {}
    for path in sorted(src.rglob("*.rs")):
        parts = list(path.relative_to(src).with_suffix("").parts)
        if parts == ["lib"]:
            parts = []
        elif parts[-1] == "mod":
            parts.pop()
        found["::".join(parts)] = path
    return found


def code(path: Path) -> str:
    """The module's source without comments, string contents and an inline test module."""
    text = re.sub(r"//[^\n]*", "", path.read_text())
    text = re.sub(r'"(?:\\.|[^"\\])*"', '""', text)
    inline = re.search(CFG_TEST_MOD + r"\{", text)
    return text[: inline.start()] if inline else text


def use_paths(tree: str) -> list[list[str]]:
    """The paths of a use tree: `a::{b, c::{d as e}}` gives [a, b], [a, c, d]."""
    tree = tree.strip()
    brace = tree.find("{")
    if brace < 0:
        return [[s for s in tree.split(" as ")[0].strip().split("::") if s]]
    head = [s for s in tree[:brace].split("::") if s]
    items, depth, item = [], 0, ""
    for ch in tree[brace + 1 : tree.rfind("}")]:
        depth += (ch == "{") - (ch == "}")
        if ch == "," and depth == 0:
            items.append(item)
            item = ""
        else:
            item += ch
    items.append(item)
    return [head + path for it in items if it.strip() for path in use_paths(it)]


def resolve(here: str, path: list[str], mods: dict) -> tuple[str, list[str]] | None:
    """The module a path written in module `here` lands in, and the segments left after it."""
    base = here.split("::") if here else []
    if path[0] == "crate":
        base, rest = [], path[1:]
    elif path[0] in ("super", "self"):
        k = 0
        while k < len(path) and path[k] in ("super", "self"):
            base = base[:-1] if path[k] == "super" else base
            k += 1
        rest = path[k:]
    elif "::".join(base + path[:1]) in mods:  # a child module named bare
        rest = path
    else:
        return None  # another crate, or an item in scope
    full = base + rest
    for n in range(len(full), -1, -1):
        if "::".join(full[:n]) in mods:
            return "::".join(full[:n]), full[n:]
    return None


def engine_graph(src: Path = SRC) -> dict[str, set[str]]:
    mods = modules(src)
    tests = set()
    for name, path in mods.items():
        for child in re.findall(CFG_TEST_MOD + ";", path.read_text()):
            tests.add(f"{name}::{child}" if name else child)
    reexports = {}
    for name, path in mods.items():
        for m in PUB_USE.finditer(code(path)):
            for p in use_paths(m.group(1)):
                landed = resolve(name, p, mods)
                if landed and landed[1]:
                    reexports[(name, p[-1])] = landed[0]
    graph = {}
    for name, path in mods.items():
        if name in tests:
            continue
        text = PUB_USE.sub("", code(path))
        paths = [p for m in re.finditer(r"\buse\s+([^;]+);", text) for p in use_paths(m.group(1))]
        paths += [
            m.group(1).split("::") for m in re.finditer(r"\b((?:crate|super)(?:::\w+)+)", text)
        ]
        deps = set()
        for p in paths:
            landed = resolve(name, p, mods)
            if landed is None:
                continue
            mod, rest = landed
            while rest and (mod, rest[0]) in reexports:
                mod, rest = reexports[(mod, rest[0])], rest[1:]
            deps.add(mod)
        graph[name] = deps - {name} - tests
    return graph


def test_the_graph_sees_the_engine():
    graph = engine_graph()
    assert {"", "world", "world::step", "contact::laws"} <= set(graph)
    assert "world" in graph["world::step"]
    assert sum(len(d) for d in graph.values()) > len(graph)


def test_uses_through_reexports_and_super_are_edges(tmp_path):
    (tmp_path / "a").mkdir()
    (tmp_path / "lib.rs").write_text("pub mod a;\npub mod b;\npub use a::x::Thing;\n")
    (tmp_path / "a" / "mod.rs").write_text("pub mod x;\npub use x::Thing;\n")
    (tmp_path / "a" / "x.rs").write_text("use super::super::b::f;\npub struct Thing;\n")
    (tmp_path / "b.rs").write_text(
        "// use crate::a::x;  (a comment is no use)\n"
        'pub fn f() -> &str { "crate::a" }\n'
        "pub fn g() { let _ = crate::Thing; }\n"
        "#[cfg(test)]\nmod tests { use crate::a::x::Thing; }\n"
    )
    graph = engine_graph(tmp_path)
    assert graph["a::x"] == {"b"}
    assert graph["b"] == {"a::x"}  # crate::Thing is a::x's, through the root's re-export
    assert graph[""] == set() and graph["a"] == set()  # re-exports only
    assert find_cycle(graph) == ["a::x", "b", "a::x"]


def test_no_module_circle_in_the_engine():
    cycle = find_cycle(engine_graph())
    assert cycle is None, "module circle: " + " -> ".join(cycle or [])

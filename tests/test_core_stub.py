"""python/jointlab/_core.pyi is the compiled module's: the same names, the same parameters in
the same order with the same defaults, the same read-only and writable properties. The stub is
what editors and type checkers see; the stub generator writes it from the bindings
(`cargo run -p jointlab-py --bin stub_gen`), and this test fails when the bindings changed and
it was not run again."""

import ast
import inspect
from pathlib import Path

import numpy as np
import pytest

from jointlab import _core

STUB = ast.parse((Path(__file__).parents[1] / "python" / "jointlab" / "_core.pyi").read_text())


def stub_class(name: str) -> ast.ClassDef:
    return next(n for n in STUB.body if isinstance(n, ast.ClassDef) and n.name == name)


def stub_module_names() -> set[str]:
    names = {n.name for n in STUB.body if isinstance(n, ast.ClassDef)}
    names |= {n.target.id for n in STUB.body if isinstance(n, ast.AnnAssign)}
    return names


def stub_members(cls: ast.ClassDef) -> tuple[dict[str, ast.FunctionDef], set[str], set[str]]:
    """(methods by name, properties, properties with a setter)."""
    methods, props, setters = {}, set(), set()
    for node in cls.body:
        if not isinstance(node, ast.FunctionDef):
            continue
        decorators = [ast.unparse(d) for d in node.decorator_list]
        if "property" in decorators:
            props.add(node.name)
        elif any(d.endswith(".setter") for d in decorators):
            setters.add(node.name)
        else:
            methods[node.name] = node
    return methods, props, setters


def stub_parameters(fn: ast.FunctionDef) -> list[tuple[str, str, str | None]]:
    """(name, kind, default as source text) of each parameter after self."""
    a = fn.args
    positional = a.args[1:] if a.args and a.args[0].arg in ("self", "cls") else a.args
    defaults = [None] * (len(positional) - len(a.defaults)) + [ast.unparse(d) for d in a.defaults]
    out = [(p.arg, "positional", d) for p, d in zip(positional, defaults, strict=True)]
    kw = [None if d is None else ast.unparse(d) for d in a.kw_defaults]
    out += [(p.arg, "keyword", d) for p, d in zip(a.kwonlyargs, kw, strict=True)]
    if a.kwarg:
        out.append((a.kwarg.arg, "var_keyword", None))
    return out


def runtime_parameters(obj) -> list[tuple[str, str, str | None]]:
    kinds = {
        inspect.Parameter.POSITIONAL_ONLY: "positional",
        inspect.Parameter.POSITIONAL_OR_KEYWORD: "positional",
        inspect.Parameter.KEYWORD_ONLY: "keyword",
        inspect.Parameter.VAR_KEYWORD: "var_keyword",
    }
    out = []
    for p in inspect.signature(obj).parameters.values():
        if p.name in ("self", "cls"):
            continue
        default = None if p.default is inspect.Parameter.empty else p.default
        out.append((p.name, kinds[p.kind], default))
    return out


def same_default(stub: str | None, runtime) -> bool:
    if stub is None or runtime is None:
        return stub == runtime or (stub == "None" and runtime is None)
    if runtime is Ellipsis:  # PyO3 writes tuple defaults as "..."
        return stub.startswith("(")
    return ast.literal_eval(stub) == runtime


def world() -> _core.World:
    return _core.World(np.array([[0.0, 0.01]]), np.array([0.01]))


def test_module_names_are_the_stubs():
    runtime = {n for n in dir(_core) if not n.startswith("_")}
    assert runtime == stub_module_names()


def test_world_members_are_the_stubs():
    methods, props, setters = stub_members(stub_class("World"))
    runtime = {n for n in dir(_core.World) if not n.startswith("_")}
    assert runtime == set(methods) - {"__new__", "__len__", "__reduce__", "__repr__"} | props
    kinds = {n: type(inspect.getattr_static(_core.World, n)).__name__ for n in runtime}
    assert {n for n, k in kinds.items() if k == "getset_descriptor"} == props


@pytest.mark.parametrize(
    "name", sorted(n for n in stub_members(stub_class("World"))[0] if not n.startswith("__"))
)
def test_world_method_parameters_are_the_stubs(name):
    fn = stub_members(stub_class("World"))[0][name]
    stub, runtime = stub_parameters(fn), runtime_parameters(getattr(_core.World, name))
    assert [(n, k) for n, k, _ in stub] == [(n, k) for n, k, _ in runtime]
    for (n, _, s), (_, _, r) in zip(stub, runtime, strict=True):
        assert same_default(s, r), (name, n, s, r)


def test_constructor_parameters_are_the_stubs():
    stub = stub_parameters(stub_members(stub_class("World"))[0]["__new__"])
    runtime = runtime_parameters(_core.World)
    assert [(n, k) for n, k, _ in stub] == [(n, k) for n, k, _ in runtime]
    for (n, _, s), (_, _, r) in zip(stub, runtime, strict=True):
        assert same_default(s, r), (n, s, r)


def test_writable_properties_are_the_stubs_setters():
    _, props, setters = stub_members(stub_class("World"))
    w = world()
    writable = set()
    for name in sorted(props):
        try:
            setattr(w, name, getattr(w, name))
            writable.add(name)
        except AttributeError:
            pass
    assert writable == setters


def test_the_package_says_it_is_typed():
    assert (Path(_core.__file__).parent / "py.typed").is_file()

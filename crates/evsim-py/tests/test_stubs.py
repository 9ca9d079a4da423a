"""The type stubs (evsim.pyi) name what the module has, and the module nothing the stubs leave
out: a function, class, method or argument added on one side fails here until the other side
has it."""

import ast
import inspect
import pathlib

import evsim

STUBS = pathlib.Path(__file__).resolve().parents[1] / "evsim.pyi"


def stub_tree():
    tree = ast.parse(STUBS.read_text())
    functions = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    return functions, classes


def arguments(node):
    return [a.arg for a in node.args.args if a.arg != "self"]


def test_module_names_match():
    functions, classes = stub_tree()
    public = {n for n in dir(evsim) if not n.startswith("_") and not inspect.ismodule(getattr(evsim, n))}
    assert public == set(functions) | set(classes)


def test_function_arguments_match():
    functions, _ = stub_tree()
    for name, node in functions.items():
        runtime = list(inspect.signature(getattr(evsim, name)).parameters)
        assert runtime == arguments(node), name


def test_class_members_match():
    _, classes = stub_tree()
    for name, node in classes.items():
        cls = getattr(evsim, name)
        stubbed = {n.name: n for n in node.body if isinstance(n, ast.FunctionDef)}
        runtime = {m for m in vars(cls) if not m.startswith("_")}
        dunders = {m for m in stubbed if m.startswith("__")}
        assert set(stubbed) - dunders == runtime, name
        for member, fn in stubbed.items():
            obj = getattr(cls, member)
            if isinstance(obj, property) or inspect.isdatadescriptor(obj):
                continue
            try:
                params = list(inspect.signature(obj).parameters)
            except (TypeError, ValueError):
                continue
            params = [p for p in params if p != "self"]
            assert params == arguments(fn), f"{name}.{member}"

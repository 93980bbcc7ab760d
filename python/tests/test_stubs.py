"""The type stubs list what the module has, with its own docstrings."""

import ast
import inspect
from pathlib import Path

import projdyn
from projdyn import _projdyn

STUB = Path(projdyn.__file__).with_name("_projdyn.pyi")


def stub_docs():
    tree = ast.parse(STUB.read_text())
    functions = {n.name: ast.get_docstring(n) for n in tree.body if isinstance(n, ast.FunctionDef)}
    robot = next(n for n in tree.body if isinstance(n, ast.ClassDef) and n.name == "Robot")
    members = {n.name: ast.get_docstring(n) for n in robot.body if isinstance(n, ast.FunctionDef)}
    return functions, ast.get_docstring(robot), members


def test_the_stub_has_every_member_with_its_docstring():
    functions, class_doc, members = stub_docs()
    for name in ("bundled_robots", "simulate"):
        assert functions[name] == inspect.cleandoc(getattr(_projdyn, name).__doc__), name
    assert class_doc == inspect.cleandoc(projdyn.Robot.__doc__)
    public = {name for name in dir(projdyn.Robot) if not name.startswith("_")}
    assert public == set(members) - {"__init__"}
    for name in public:
        assert members[name] == inspect.cleandoc(getattr(projdyn.Robot, name).__doc__), name

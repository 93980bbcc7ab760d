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
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    members = {name: {n.name: ast.get_docstring(n) for n in c.body if isinstance(n, ast.FunctionDef)}
               for name, c in classes.items()}
    return functions, {name: ast.get_docstring(c) for name, c in classes.items()}, members


def test_the_stub_has_every_member_with_its_docstring():
    functions, class_doc, members = stub_docs()
    for name in ("bundled_robots", "simulate", "identify", "excite"):
        assert functions[name] == inspect.cleandoc(getattr(_projdyn, name).__doc__), name
    for cls in (projdyn.Robot, projdyn.Controller):
        name = cls.__name__
        assert class_doc[name] == inspect.cleandoc(cls.__doc__)
        public = {m for m in dir(cls) if not m.startswith("_")}
        assert public == set(members[name]) - {"__init__", "__call__"}
        for m in public | ({"__call__"} & set(members[name])):
            assert members[name][m] == inspect.cleandoc(getattr(cls, m).__doc__), (name, m)

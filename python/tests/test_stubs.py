"""The type stubs describe what the module has: every public name, class member, argument."""

import ast
import inspect
import os
import re

import hrimpact

STUB = os.path.join(os.path.dirname(hrimpact.__file__), "__init__.pyi")


def stub_tree():
    with open(STUB, encoding="utf-8") as f:
        return ast.parse(f.read())


def stub_functions_and_classes():
    tree = stub_tree()
    funcs = {n.name: n for n in tree.body if isinstance(n, ast.FunctionDef)}
    classes = {n.name: n for n in tree.body if isinstance(n, ast.ClassDef)}
    return funcs, classes


def test_every_public_name_has_a_stub():
    funcs, classes = stub_functions_and_classes()
    missing = [n for n in hrimpact.__all__ if n != "iso" and n not in funcs and n not in classes]
    assert missing == []


def typed_dict_fields(classes, name):
    """The fields of a TypedDict of the stubs, its bases' included."""
    node = classes[name]
    fields = []
    for base in node.bases:
        if isinstance(base, ast.Name) and base.id in classes:
            fields += typed_dict_fields(classes, base.id)
    return fields + [n.target.id for n in node.body if isinstance(n, ast.AnnAssign)]


def stub_keywords(func, classes):
    """A stub's keyword arguments: the keyword-only ones and, for **kw: Unpack[X], the
    fields of the TypedDict X (one documented list of the motion keywords)."""
    names = [a.arg for a in func.args.kwonlyargs]
    kw = func.args.kwarg
    if kw is not None:
        ann = kw.annotation
        assert isinstance(ann, ast.Subscript) and ann.value.id == "Unpack", func.name
        names += typed_dict_fields(classes, ann.slice.id)
    return names


def test_stub_arguments_are_the_functions():
    # The keyword arguments of the stub equal the ones the docstring signature lists
    # (the compiled functions that take **kwargs document their signature there).
    funcs, classes = stub_functions_and_classes()
    for name in ("simulate", "simulate_at", "sweep", "assess", "limit"):
        stub = stub_keywords(funcs[name], classes)
        doc = getattr(hrimpact, name).__doc__
        sig = re.match(rf"{name}\((.*?)\)", doc.replace("\n", " ")).group(1)
        real = [p.split("=")[0].split(":")[0].strip() for p in sig.split(",")]
        real = [p for p in real if p not in ("model", "*", "")]
        assert len(stub) == len(set(stub)), name
        assert sorted(stub) == sorted(real), name


def test_class_members_exist():
    _, classes = stub_functions_and_classes()
    for cls in ("RealtimeSession", "Tick", "Result"):
        runtime = getattr(hrimpact, cls)
        for node in classes[cls].body:
            name = node.target.id if isinstance(node, ast.AnnAssign) else getattr(node, "name", None)
            if name and not name.startswith("__"):
                assert hasattr(runtime, name), f"{cls}.{name}"


def test_docstrings_name_units():
    for fn in (hrimpact.simulate, hrimpact.sweep, hrimpact.assess, hrimpact.limit,
               hrimpact.RealtimeSession, hrimpact.RealtimeSession.step):
        doc = inspect.getdoc(fn)
        assert doc and re.search(r"\[(m|s|N|m/s|m/s\^2|cm\^2)\]", doc), fn

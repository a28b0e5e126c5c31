"""The type stubs ship with the package and cover the public API."""

import ast
import inspect
import pathlib

import skylum


def test_stubs_cover_every_public_name():
    pkg = pathlib.Path(skylum.__file__).parent
    assert (pkg / "py.typed").exists()
    stub = ast.parse((pkg / "__init__.pyi").read_text())
    names = {n.name for n in stub.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    assert set(skylum.__all__) <= names, set(skylum.__all__) - names
    native = ast.parse((pkg / "_skylum.pyi").read_text())
    nnames = {n.name for n in native.body if isinstance(n, (ast.FunctionDef, ast.ClassDef))}
    public_native = {n for n in dir(skylum._skylum) if not n.startswith("__")}
    assert public_native <= nnames, public_native - nnames


def test_public_functions_have_docstrings_with_sources():
    for name in skylum.__all__:
        obj = getattr(skylum, name)
        assert inspect.getdoc(obj), name
    # The sources are cited where the formulas are.
    assert "Reda" in skylum.sun.__doc__
    assert "CIE 15:2004" in skylum.Sky.spectrum.__doc__
    assert "Zotti" in skylum.__doc__ and "Preetham" in skylum.__doc__

"""Every Sphinx cross-reference in dfhunt's docstrings, comments and docs resolves.

A ``:func:``, ``:class:``, ``:mod:`` or ``:meth:`` reference names a target the reader is sent
to; one left behind by a move (``dfhunt.wheelset.describing`` after the module became
``report_df``) sends them nowhere.  Each target is resolved the way Sphinx's Python domain
does for these sources: ``~`` and a trailing ``()`` dropped; ``.x`` / ``..x`` relative to the
module's package; ``a.b.c`` as an importable module followed by attributes; a bare or dotted
name first in the module's own namespace, then in its package, then in ``dfhunt``.  The
resolver is checked on a fake module too (:func:`test_the_resolver_can_fail`).
"""

from __future__ import annotations

import importlib
import pathlib
import re

import pytest

import dfhunt
import dfhunt.nonlinearities

REPO = pathlib.Path(__file__).resolve().parents[1]
ROLE = re.compile(r":(func|class|mod|meth):`([^`]+)`")
DOCS = sorted((REPO / "docs").glob("*.md")) + [REPO / "README.md", REPO / "CONTRIBUTING.md"]


def _modules():
    for pkg in (dfhunt, dfhunt.nonlinearities):
        root = pathlib.Path(pkg.__file__).parent
        for path in sorted(root.rglob("*.py")):
            parts = [pkg.__name__, *path.relative_to(root).with_suffix("").parts]
            is_pkg = parts[-1] == "__init__"
            yield ".".join(parts[:-1] if is_pkg else parts), is_pkg, path


def _import(name: str):
    try:
        return importlib.import_module(name)
    except ImportError:
        return None


def _walk(obj, attrs) -> bool:
    for a in attrs:
        if not hasattr(obj, a):
            # a dataclass field without default, or an annotation-only attribute, is a target too
            fields = getattr(obj, "__dataclass_fields__", {}) or getattr(obj, "__annotations__", {})
            if a not in fields:
                return False
            return True
        obj = getattr(obj, a)
    return True


def _absolute(target: str) -> bool:
    parts = target.split(".")
    for i in range(len(parts), 0, -1):
        mod = _import(".".join(parts[:i]))
        if mod is not None:
            return _walk(mod, parts[i:])
    return False


def resolves(target: str, module: str | None, is_package: bool = False) -> bool:
    """Whether ``target`` (a role's text) names something from ``module`` (None: a doc file)."""
    target = target.strip()
    if "<" in target:  # "text <target>"
        target = target[target.index("<") + 1:target.rindex(">")]
    target = target.lstrip("~!").removesuffix("()")
    if target.startswith("."):
        if module is None:
            return False
        dots = len(target) - len(target.lstrip("."))
        base = module.split(".") if is_package else module.split(".")[:-1]
        base = base[:len(base) - (dots - 1)] if dots > 1 else base
        return _absolute(".".join(base + [target.lstrip(".")]))
    scopes = []
    if module is not None:
        scopes = [module] + ([module.rpartition(".")[0]] if not is_package else [])
    for scope in scopes:
        mod = _import(scope)
        if mod is not None and _walk(mod, target.split(".")):
            return True
    if module is not None and "." not in target:  # a method of the class whose docstring it is in
        mod = _import(module)
        classes = [v for v in vars(mod).values() if isinstance(v, type) and v.__module__ == module] if mod else []
        if any(_walk(c, [target]) for c in classes):
            return True
    if _absolute(target):
        return True
    import builtins

    return any(_walk(m, target.split(".")) for m in (dfhunt, builtins))


def _references():
    for name, is_pkg, path in _modules():
        for lineno, line in enumerate(path.read_text().splitlines(), 1):
            for m in ROLE.finditer(line):
                yield path, lineno, name, is_pkg, m.group(2)
    for path in DOCS:
        for lineno, line in enumerate(path.read_text().splitlines(), 1):
            for m in ROLE.finditer(line):
                yield path, lineno, None, False, m.group(2)


def test_every_cross_reference_resolves():
    bad = [f"{p.relative_to(REPO)}:{n}: {t}" for p, n, mod, pkg, t in _references()
           if not resolves(t, mod, pkg)]
    assert bad == [], f"{len(bad)} cross-reference(s) to nothing:\n" + "\n".join(bad)


def test_there_are_references_to_check():
    assert sum(1 for _ in _references()) > 500


@pytest.mark.parametrize("target, module, ok", [
    ("dfhunt.geometry.profile_source", None, True),
    ("~dfhunt.geometry.ProfileSource.vehicle", None, True),
    (".sources", "dfhunt.geometry.contact", True),
    ("..units.length_factor", "dfhunt.geometry.contact", True),
    ("ProfileSource.vehicle", "dfhunt.geometry.sources", True),
    ("numpy.linalg.eigvals", None, True),
    ("dfhunt.wheelset.describing", None, False),          # a module that moved
    ("dfhunt.geometry.no_such_function", None, False),
    (".no_such_module", "dfhunt.geometry.contact", False),
    ("ProfileSource.no_such_method", "dfhunt.geometry.sources", False),
])
def test_the_resolver_can_fail(target, module, ok):
    assert resolves(target, module) is ok

"""Architecture rules of all of dfhunt (``src/dfhunt`` and the block library), checked with ``ast``.

One room per concept.  The rules, each with the name a violation is reported under:

``function-length``
    No function (or method) over :data:`MAX_FUNCTION_LINES` lines of code (its docstring,
    comments and blank lines not counted): split it into steps.  Modules are cut by concept,
    not by length: a module over :data:`MODULE_CEILING` lines only warns
    (:func:`test_module_ceiling_is_a_warning_sign`).
``private-import``
    No private name (``_x``) imported from another module, neither ``from m import _x`` nor
    ``m._x`` on an imported module (a private *module*, ``dfhunt._validation``, is fine):
    make the name public and document it, or move the code that needs it.
``import-cycle``
    No import cycle between modules in the imports executed when a module is loaded.
``hidden-cycle``
    No cycle either once the imports inside functions are added: moving an import into a
    function hides a cycle, it does not remove it (the plotting layer, imported lazily by
    design so that matplotlib loads only to draw, is left out).
``name-clash``
    No package binding a name that is also one of its submodules: importing the submodule
    rebinds the attribute, and ``import pkg.name as m`` gives whichever came last.
``constant-values``
    One public constant name, one value, across all modules: a shared name says "the same
    quantity".  The parser literals of :mod:`dfhunt.cli._choices` mirror the registries whose
    names they carry (the CLI must not import the compute layers to build its parser); they
    pass when they list exactly the registry's names.
``registry``
    Every registry of named choices goes through one helper: plugin registries (entry points
    and session registrations) through :class:`dfhunt.engine.registry.PluginRegistry`, tables of
    named choices (presets, profile data, conicity DFs, methods) through
    :func:`dfhunt._validation.check_choice`.  Flagged elsewhere: entry-point discovery
    (``entry_points(...)``, ``discover_entry_points(...)``) and a hand-written lookup message
    ``"unknown X ...; available: ..."``.
``length-conversion``
    Lengths convert through :func:`dfhunt.units.length_factor` only: no other module has its
    own table of length units, a factor chosen by a unit name (``1000.0 if unit == "m"``) or
    a literal inter-unit factor (0.3048, 25.4, ...).

Every violation is reported as ``file:line: [rule] what is wrong``.  Temporary exceptions are
listed in :data:`ALLOWED` with their reason; an entry that no longer matches a violation fails
:func:`test_allowed_exceptions_are_still_needed`, so it is removed together with the fix.
"""

from __future__ import annotations

import ast
import dataclasses
import importlib
import itertools
import math
import pathlib
import re
import warnings

import pytest

import dfhunt
import dfhunt.nonlinearities
from dfhunt.units import LENGTH_UNITS

REPO = pathlib.Path(__file__).resolve().parents[1]

#: Longest function allowed (lines of code: no docstring, comments or blank lines).
MAX_FUNCTION_LINES = 80
#: A module longer than this (lines) is a warning sign, not an error: is it still one concept?
MODULE_CEILING = 1000
#: The registry helpers (see ``registry``): the only modules that discover entry points or
#: write the unknown-name message themselves.
REGISTRY_HELPERS = ("dfhunt.engine.registry", "dfhunt._validation")
#: Packages whose modules follow the rules: all of dfhunt (the block library is installed
#: from its own directory, so it is listed too).
PACKAGES = [dfhunt, dfhunt.nonlinearities]
#: Layers that are imported lazily, inside functions, by design (matplotlib is loaded only to draw).
LAZY_LAYERS = ("dfhunt.plotting",)
#: The module whose constants are literal mirrors of registries (see ``constant-values``).
MIRROR_MODULE = "dfhunt.cli._choices"
#: The one home of length conversions (see ``length-conversion``).
UNITS_MODULE = "dfhunt.units"

#: Temporary exceptions: ``(rule, key) -> reason``; the key is the module (dotted name) or,
#: for ``constant-values``, the constant's name.  Each names the fix and who owns the file.
ALLOWED: dict = {
}


@dataclasses.dataclass(frozen=True)
class Violation:
    """One broken rule, where it is broken and what is wrong."""

    rule: str
    key: str            # what ALLOWED matches: the module, or the constant's name
    path: pathlib.Path
    line: int
    message: str

    def __str__(self):
        try:
            where = self.path.resolve().relative_to(REPO)
        except ValueError:
            where = self.path
        return f"{where}:{self.line}: [{self.rule}] {self.message}"


@dataclasses.dataclass(frozen=True)
class Import:
    """One import statement of a module, resolved to absolute dotted names."""

    module: str          # the module being imported from (``from module import names``) or imported
    names: tuple         # imported names (empty for ``import module``)
    bound: tuple         # names bound in the importing namespace
    lineno: int
    in_function: bool    # executed when a function runs (or never: ``if TYPE_CHECKING:``), not at load


# -- collecting modules and imports ------------------------------------------------------------
def package_modules(package) -> dict[str, pathlib.Path]:
    """Dotted name -> source file of every module of an imported package, sub-packages included."""
    root = pathlib.Path(package.__file__).parent
    out = {}
    for path in sorted(root.rglob("*.py")):
        parts = [package.__name__, *path.relative_to(root).with_suffix("").parts]
        if parts[-1] == "__init__":
            parts = parts[:-1]
        out[".".join(parts)] = path
    return out


def all_modules() -> dict[str, pathlib.Path]:
    """Every module of every package of :data:`PACKAGES`, checked together (a cycle may cross them)."""
    out = {}
    for pkg in PACKAGES:
        out.update(package_modules(pkg))
    return out


def _is_package(path: pathlib.Path) -> bool:
    return path.name == "__init__.py"


def _parse(path: pathlib.Path) -> ast.Module:
    return ast.parse(path.read_text(), filename=str(path))


def _type_checking_block(node) -> bool:
    """``if TYPE_CHECKING:`` (annotations only): its imports never run, like a function's."""
    return isinstance(node, ast.If) and (
        (isinstance(node.test, ast.Name) and node.test.id == "TYPE_CHECKING")
        or (isinstance(node.test, ast.Attribute) and node.test.attr == "TYPE_CHECKING"))


def imports_of(name: str, path: pathlib.Path) -> list[Import]:
    """Every import in a module, relative ones resolved, marked by whether it runs in a function."""
    package = name if _is_package(path) else name.rpartition(".")[0]
    found = []

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            inner = (in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
                     or _type_checking_block(child))
            if isinstance(child, ast.Import):
                for a in child.names:
                    found.append(Import(a.name, (), (a.asname or a.name.split(".")[0],),
                                        child.lineno, in_function))
            elif isinstance(child, ast.ImportFrom):
                if child.level:
                    base = package.split(".")
                    base = base[:len(base) - (child.level - 1)]
                    mod = ".".join(base + ([child.module] if child.module else []))
                else:
                    mod = child.module
                found.append(Import(mod, tuple(a.name for a in child.names),
                                    tuple(a.asname or a.name for a in child.names), child.lineno,
                                    in_function))
            visit(child, inner)

    visit(_parse(path), False)
    return found


def import_graph(modules: dict[str, pathlib.Path], *, in_function: bool = False) -> dict[str, dict]:
    """``{module: {imported module: line}}`` between the given modules: the module-level imports
    (or, with ``in_function``, the function-level ones)."""
    graph = {m: {} for m in modules}
    for name, path in modules.items():
        for imp in imports_of(name, path):
            if imp.in_function != in_function:
                continue
            targets = [f"{imp.module}.{n}" if f"{imp.module}.{n}" in modules else imp.module
                       for n in imp.names] or [imp.module]
            for t in targets:
                if t in modules and t != name:
                    graph[name].setdefault(t, imp.lineno)
    return graph


def cycles(graph: dict[str, dict]) -> list[list[str]]:
    """Strongly connected components with more than one module (Tarjan), each sorted."""
    index, low, stack, on_stack, out = {}, {}, [], set(), []

    def strongconnect(v):
        index[v] = low[v] = len(index)
        stack.append(v)
        on_stack.add(v)
        for w in sorted(graph[v]):
            if w not in index:
                strongconnect(w)
                low[v] = min(low[v], low[w])
            elif w in on_stack:
                low[v] = min(low[v], index[w])
        if low[v] == index[v]:
            comp = []
            while True:
                w = stack.pop()
                on_stack.discard(w)
                comp.append(w)
                if w == v:
                    break
            if len(comp) > 1:
                out.append(sorted(comp))

    for v in sorted(graph):
        if v not in index:
            strongconnect(v)
    return out


# -- the rules ---------------------------------------------------------------------------------
def _is_docstring(stmt) -> bool:
    return isinstance(stmt, ast.Expr) and isinstance(stmt.value, ast.Constant) and isinstance(stmt.value.value, str)


def function_code_lines(node, lines: list[str]) -> int:
    """Lines of code of a function: from its first statement after the docstring to its end,
    comment-only and blank lines not counted (nested functions count towards it)."""
    body = node.body[1:] if _is_docstring(node.body[0]) else node.body
    if not body:
        return 0
    start = min([body[0].lineno] + [d.lineno for d in getattr(body[0], "decorator_list", ())])
    return sum(1 for ln in lines[start - 1:node.end_lineno] if ln.strip() and not ln.strip().startswith("#"))


def functions_of(name: str, path: pathlib.Path):
    """``(qualified name, node)`` of every function and method of a module, nested ones included."""
    def visit(node, prefix):
        for child in ast.iter_child_nodes(node):
            if isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef)):
                yield f"{prefix}{child.name}", child
                yield from visit(child, f"{prefix}{child.name}.")
            elif isinstance(child, ast.ClassDef):
                yield from visit(child, f"{prefix}{child.name}.")

    yield from visit(_parse(path), f"{name}.")


def long_functions(modules: dict[str, pathlib.Path]) -> list[Violation]:
    out = []
    for name, path in modules.items():
        lines = path.read_text().splitlines()
        for qual, node in functions_of(name, path):
            n = function_code_lines(node, lines)
            if n > MAX_FUNCTION_LINES:
                out.append(Violation("function-length", qual, path, node.lineno,
                                     f"{qual} has {n} lines of code (limit {MAX_FUNCTION_LINES}, docstring "
                                     "and comments not counted): split it into steps"))
    return out


def long_modules(modules: dict[str, pathlib.Path]) -> list[str]:
    """The modules over :data:`MODULE_CEILING` lines (a warning sign, not a rule)."""
    out = []
    for name, path in modules.items():
        n = len(path.read_text().splitlines())
        if n > MODULE_CEILING:
            out.append(f"{name} has {n} lines (ceiling {MODULE_CEILING}): is it still one concept?")
    return out


def _unknown_name_message(node) -> bool:
    """A ``raise`` whose message starts ``"unknown ..."`` and lists ``"available"`` names."""
    if not isinstance(node, ast.Raise) or not isinstance(node.exc, ast.Call) or not node.exc.args:
        return False
    texts = [n.value for n in ast.walk(node.exc.args[0]) if isinstance(n, ast.Constant) and isinstance(n.value, str)]
    return bool(texts) and texts[0].lstrip().startswith("unknown ") and any("available" in t for t in texts)


def registry_bypasses(modules: dict[str, pathlib.Path]) -> list[Violation]:
    """Entry-point discovery or hand-written unknown-name lookups outside :data:`REGISTRY_HELPERS`."""
    out = []
    for name, path in modules.items():
        if name in REGISTRY_HELPERS or name.startswith("dfhunt.cli"):  # the CLI speaks its own words
            continue
        for node in ast.walk(_parse(path)):
            if isinstance(node, ast.Call):
                f = node.func
                called = f.attr if isinstance(f, ast.Attribute) else getattr(f, "id", "")
                if called in ("entry_points", "discover_entry_points"):
                    out.append(Violation("registry", name, path, node.lineno,
                                         f"{name} discovers entry points itself ({called}): use "
                                         "dfhunt.engine.registry.PluginRegistry"))
            elif _unknown_name_message(node):
                out.append(Violation("registry", name, path, node.lineno,
                                     f"{name} writes its own unknown-name lookup: use "
                                     "dfhunt._validation.check_choice (or a PluginRegistry)"))
    return out


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_imports(modules: dict[str, pathlib.Path], known_modules: set) -> list[Violation]:
    """``from x import _name`` (a private module is allowed) and ``mod._name`` on an imported module."""
    bad = []
    for name, path in modules.items():
        module_aliases = {}
        for imp in imports_of(name, path):
            for n, b in zip(imp.names, imp.bound):
                if f"{imp.module}.{n}" in known_modules:
                    module_aliases[b] = f"{imp.module}.{n}"
                elif _private(n):
                    bad.append(Violation("private-import", name, path, imp.lineno,
                                         f"{name} imports {n} from {imp.module}: make it public "
                                         "(and document it) or move the code that needs it"))
            if not imp.names and imp.module in known_modules:
                module_aliases[imp.bound[0]] = imp.module
        for node in ast.walk(_parse(path)):
            if (isinstance(node, ast.Attribute) and _private(node.attr)
                    and isinstance(node.value, ast.Name) and node.value.id in module_aliases):
                bad.append(Violation("private-import", name, path, node.lineno,
                                     f"{name} uses {module_aliases[node.value.id]}.{node.attr}: make it "
                                     "public (and document it) or move the code that needs it"))
    return bad


def cycle_violations(modules: dict[str, pathlib.Path], graph: dict[str, dict], rule: str) -> list[Violation]:
    """One violation per cycle, at its first module, listing every import that closes it."""
    out = []
    for comp in cycles(graph):
        members = set(comp)
        edges = [f"{a}:{line} imports {b}" for a in comp for b, line in sorted(graph[a].items())
                 if b in members]
        first = comp[0]
        line = min(line for b, line in graph[first].items() if b in members)
        hint = ("" if rule == "import-cycle" else
                " (counting the imports inside functions: moving an import into a function hides a "
                "cycle, it does not remove it)")
        out.append(Violation(rule, first, modules[first], line,
                             f"import cycle {' <-> '.join(comp)}{hint}: " + "; ".join(edges)))
    return out


def import_cycles(modules: dict[str, pathlib.Path]) -> list[Violation]:
    return cycle_violations(modules, import_graph(modules), "import-cycle")


def hidden_cycles(modules: dict[str, pathlib.Path]) -> list[Violation]:
    static = import_graph(modules)
    late = import_graph(modules, in_function=True)
    every = {m: {**{t: ln for t, ln in late[m].items() if not t.startswith(LAZY_LAYERS)}, **static[m]}
             for m in modules}
    found = cycle_violations(modules, every, "hidden-cycle")
    static_cycles = {tuple(c) for c in cycles(static)}   # reported as import-cycle already
    return [v for v, c in zip(found, cycles(every)) if tuple(c) not in static_cycles]


def shadowed_submodules(modules: dict[str, pathlib.Path]) -> list[Violation]:
    """Names a package binds at load time that are also the names of its submodules."""
    bad = []
    for name, path in modules.items():
        if not _is_package(path):
            continue
        subs = {m.rpartition(".")[2] for m in modules if m.rpartition(".")[0] == name}
        for imp in imports_of(name, path):
            if imp.in_function:
                continue
            for n, b in zip(imp.names, imp.bound):
                if b in subs and f"{imp.module}.{n}" != f"{name}.{b}":
                    bad.append(Violation("name-clash", name, path, imp.lineno,
                                         f"{name} binds {b}, also the submodule {name}.{b}: rename the "
                                         "submodule (or the name)"))
        for node in _parse(path).body:
            targets = node.targets if isinstance(node, ast.Assign) else []
            bad += [Violation("name-clash", name, path, node.lineno,
                              f"{name} assigns {t.id}, also the submodule {name}.{t.id}: rename the "
                              "submodule (or the name)")
                    for t in targets if isinstance(t, ast.Name) and t.id in subs]
    return bad


def public_constants(modules: dict[str, pathlib.Path]) -> dict[str, dict[str, tuple]]:
    """``NAME -> {module: (value, line)}`` of the module-level UPPER_CASE assignments (value as
    source text, or its literal value when it is one, so ``6e-6`` and ``6e-06`` agree)."""
    out = {}
    for name, path in modules.items():
        for node in _parse(path).body:
            if isinstance(node, ast.AnnAssign) and node.value is not None:
                targets, value = [node.target], node.value
            elif isinstance(node, ast.Assign):
                targets, value = node.targets, node.value
            else:
                continue
            for t in targets:
                if isinstance(t, ast.Name) and re.fullmatch(r"[A-Z][A-Z0-9_]*", t.id):
                    try:
                        v = repr(ast.literal_eval(value))
                    except ValueError:
                        v = ast.unparse(value)
                    out.setdefault(t.id, {})[name] = (v, node.lineno)
    return out


def same_name_different_values(modules: dict[str, pathlib.Path]) -> dict[str, dict[str, str]]:
    """Public constants defined under one name with different values in different modules."""
    return {k: {m: v for m, (v, _) in defs.items()}
            for k, defs in public_constants(modules).items() if len({v for v, _ in defs.values()}) > 1}


def _mirrors_its_registries(name: str, defs: dict, load=importlib.import_module) -> bool:
    """A :data:`MIRROR_MODULE` literal listing exactly the names of the registry it is named after."""
    if MIRROR_MODULE not in defs:
        return False
    choices = getattr(load(MIRROR_MODULE), name)
    others = [m for m in defs if m != MIRROR_MODULE]
    return all(set(choices) == set(getattr(load(m), name)) for m in others)


def constant_values(modules: dict[str, pathlib.Path]) -> list[Violation]:
    out = []
    for const, defs in public_constants(modules).items():
        if len({v for v, _ in defs.values()}) < 2:
            continue
        if all(m in modules for m in defs) and _mirrors_its_registries(const, defs):
            continue
        where = "; ".join(f"{m}:{line} = {v[:60]}" for m, (v, line) in defs.items())
        first = next(iter(defs))
        out.append(Violation("constant-values", const, modules[first], defs[first][1],
                             f"{const} has {len(defs)} different values: {where}; give them distinct "
                             "names or keep the constant in its one owner"))
    return out


def _power_of_ten(x: float) -> bool:
    return abs(math.log10(x) - round(math.log10(x))) < 1e-12


def _integer(x: float) -> bool:
    return math.isclose(x, round(x), rel_tol=1e-12)


#: Inter-unit length factors that cannot be anything else: every ratio of two sizes in
#: ``LENGTH_UNITS`` except powers of ten and integers (1000 or 12 mean many things).
LENGTH_FACTORS = sorted({a / b for a, b in itertools.permutations(LENGTH_UNITS.values(), 2)
                         if not _power_of_ten(a / b) and not _integer(a / b)})


def _number(node) -> float | None:
    if isinstance(node, ast.Constant) and isinstance(node.value, (int, float)) \
            and not isinstance(node.value, bool):
        return float(node.value)
    if isinstance(node, ast.UnaryOp) and isinstance(node.op, ast.USub):
        v = _number(node.operand)
        return None if v is None else -v
    return None


def _compares_to_a_length_unit(test) -> bool:
    return any(isinstance(n, ast.Compare) and any(
        isinstance(c, ast.Constant) and c.value in LENGTH_UNITS for c in [n.left, *n.comparators])
        for n in ast.walk(test))


def length_conversions(modules: dict[str, pathlib.Path]) -> list[Violation]:
    """Length conversions outside :data:`UNITS_MODULE`: unit tables, factors chosen by unit name,
    literal inter-unit factors."""
    out = []
    for name, path in modules.items():
        if name == UNITS_MODULE:
            continue

        def flag(node, what):
            out.append(Violation("length-conversion", name, path, node.lineno,
                                 f"{name} converts lengths itself ({what}): use "
                                 "dfhunt.units.length_factor(from_unit, to_unit)"))

        for node in ast.walk(_parse(path)):
            if isinstance(node, ast.Dict) and len(node.keys) >= 2 and all(
                    isinstance(k, ast.Constant) and k.value in LENGTH_UNITS for k in node.keys) \
                    and all(_number(v) is not None for v in node.values):
                flag(node, f"a table of length units {[k.value for k in node.keys]}")
            elif isinstance(node, ast.IfExp) and _compares_to_a_length_unit(node.test) \
                    and _number(node.body) is not None and _number(node.orelse) is not None:
                flag(node, f"the factor {ast.unparse(node)!r} chosen by a unit name")
            elif isinstance(node, ast.If) and _compares_to_a_length_unit(node.test) and any(
                    isinstance(s, ast.Assign) and _number(s.value) not in (None, 0.0, 1.0) for s in node.body):
                flag(node, "a factor assigned by a unit name")
            elif (v := _number(node)) is not None and v > 0 and any(
                    math.isclose(v, f, rel_tol=1e-9) for f in LENGTH_FACTORS):
                flag(node, f"the literal length factor {v:g}")
    return out


RULES = {
    "function-length": long_functions,
    "registry": registry_bypasses,
    "private-import": None,          # needs the set of known modules, see violations()
    "import-cycle": import_cycles,
    "hidden-cycle": hidden_cycles,
    "name-clash": shadowed_submodules,
    "constant-values": constant_values,
    "length-conversion": length_conversions,
}


def violations(rule: str, modules: dict[str, pathlib.Path] | None = None) -> list[Violation]:
    """Every violation of ``rule`` in ``modules`` (default: all of dfhunt), allowed ones included."""
    modules = all_modules() if modules is None else modules
    if rule == "private-import":
        return private_imports(modules, set(modules))
    return RULES[rule](modules)


def report(found: list[Violation]) -> str:
    return f"{len(found)} architecture violation(s):\n" + "\n".join(f"  {v}" for v in found)


# -- the rules hold on dfhunt ------------------------------------------------------------------
def test_every_package_is_checked():
    mods = all_modules()
    assert {"dfhunt.engine.block", "dfhunt.engine.periodic", "dfhunt.nonlinearities.profile_terms",
            "dfhunt.wheelset.hunting", "dfhunt.studies.law_brand", "dfhunt.geometry.contact",
            "dfhunt.plotting", "dfhunt.cli._choices", "dfhunt.results", "dfhunt.units"} <= set(mods)
    # every module of this checkout is among the checked ones (by dotted name: CI checks an
    # installed copy, ``pip install .``, whose files live in site-packages)
    on_disk = set()
    for root, prefix in ((REPO / "src" / "dfhunt", "dfhunt"), (REPO / "nonlinearities", "dfhunt.nonlinearities")):
        for path in root.rglob("*.py"):
            parts = [prefix, *path.relative_to(root).with_suffix("").parts]
            on_disk.add(".".join(parts[:-1] if parts[-1] == "__init__" else parts))
    assert on_disk <= set(mods), sorted(on_disk - set(mods))


@pytest.mark.parametrize("rule", sorted(RULES))
def test_rule_holds(rule):
    found = [v for v in violations(rule) if (v.rule, v.key) not in ALLOWED]
    assert found == [], report(found)


def test_allowed_exceptions_are_still_needed():
    every = {(v.rule, v.key) for rule in RULES for v in violations(rule)}
    stale = [f"{rule} {key}: {why}" for (rule, key), why in ALLOWED.items() if (rule, key) not in every]
    assert stale == [], "ALLOWED entries that no longer match a violation (remove them):\n" + "\n".join(stale)
    assert all(rule in RULES for rule, _ in ALLOWED)


# -- the checks themselves can fail ---------------------------------------------------------
def _write(tmp_path, files):
    for rel, text in files.items():
        p = tmp_path / rel
        p.parent.mkdir(parents=True, exist_ok=True)
        p.write_text(text)
    return {
        ".".join(["pkg", *p.relative_to(tmp_path / "pkg").with_suffix("").parts]).removesuffix(".__init__"): p
        for p in sorted((tmp_path / "pkg").rglob("*.py"))
    }


def _messages(found):
    return [str(v).split(": ", 1)[1] for v in found]


def test_the_checks_catch_what_they_forbid(tmp_path):
    mods = _write(tmp_path, {
        "pkg/__init__.py": "from .a import a\n",
        "pkg/a.py": "from .b import _helper\n\ndef a():\n    return _helper()\n",
        "pkg/b.py": "from . import c\n\ndef _helper():\n    from .a import a\n    return c._secret\n",
        "pkg/c.py": "from .b import _helper\n_secret = 1\n",
        "pkg/d.py": "from typing import TYPE_CHECKING\nif TYPE_CHECKING:\n    from .c import _secret\n",
    })
    assert cycles(import_graph(mods)) == [["pkg.b", "pkg.c"]]
    late = import_graph(mods, in_function=True)
    assert late["pkg.b"] == {"pkg.a": 4}    # the function-level import hides the cycle a -> b -> a
    assert late["pkg.d"] == {"pkg.c": 3} and import_graph(mods)["pkg.d"] == {}   # annotations only
    assert _messages(import_cycles(mods)) == [
        "[import-cycle] import cycle pkg.b <-> pkg.c: pkg.b:1 imports pkg.c; pkg.c:1 imports pkg.b"]
    hidden = hidden_cycles(mods)
    assert [v.rule for v in hidden] == ["hidden-cycle"] and "pkg.b:4 imports pkg.a" in hidden[0].message
    found = [str(v) for v in private_imports(mods, set(mods))]
    assert any(s.endswith("pkg/a.py:1: [private-import] pkg.a imports _helper from pkg.b: make it public "
                          "(and document it) or move the code that needs it") for s in found), found
    assert any("pkg/b.py:5: [private-import] pkg.b uses pkg.c._secret" in s for s in found), found
    clash = shadowed_submodules(mods)
    assert [(v.line, v.rule) for v in clash] == [(1, "name-clash")]
    assert "pkg binds a, also the submodule pkg.a" in clash[0].message


def test_module_ceiling_is_a_warning_sign():
    for message in long_modules(all_modules()):
        warnings.warn(message, UserWarning)


def test_the_function_limit_counts_code_not_docstrings(tmp_path):
    n = MAX_FUNCTION_LINES
    body = "    x = 1\n" * n
    mods = _write(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/ok.py": 'def f():\n    """Doc\n\n    lines.\n    """\n    # a comment\n\n' + body,
        "pkg/long.py": "class A:\n    def g(self):\n" + "    " + body.replace("\n    ", "\n        ") + "        y = 2\n",
        "pkg/nested.py": "def outer():\n    def inner():\n" + body.replace("    ", "        ") + "    return inner\n",
    })
    found = long_functions(mods)
    assert sorted((v.key, v.line) for v in found) == [("pkg.long.A.g", 2), ("pkg.nested.outer", 1)]
    assert f"pkg.long.A.g has {n + 1} lines of code (limit {n}" in found[0].message
    assert long_modules(mods) == []
    big = _write(tmp_path, {"pkg/big.py": "x = 1\n" * (MODULE_CEILING + 1)})
    assert long_modules({"pkg.big": big["pkg.big"]}) == [
        f"pkg.big has {MODULE_CEILING + 1} lines (ceiling {MODULE_CEILING}): is it still one concept?"]


def test_the_registry_check_catches_a_second_registry(tmp_path):
    mods = _write(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/plugins.py": ("import importlib.metadata\n\ndef laws():\n"
                           "    return importlib.metadata.entry_points(group='x')\n"),
        "pkg/lookup.py": ("TABLE = {'a': 1}\n\ndef get(name):\n    if name not in TABLE:\n"
                          "        raise ValueError(f'unknown law {name!r}; available: {sorted(TABLE)}')\n"
                          "    return TABLE[name]\n"),
        "pkg/fine.py": ("def f(x):\n    if x:\n        raise ValueError('unknown = what it is')\n"
                        "    raise ValueError(f'unknown key {x}; use a, b')\n"),
    })
    found = registry_bypasses(mods)
    assert sorted((v.key, v.line) for v in found) == [("pkg.lookup", 5), ("pkg.plugins", 4)]
    assert "use dfhunt.engine.registry.PluginRegistry" in {v.key: v for v in found}["pkg.plugins"].message


def test_the_constant_check_catches_one_name_with_two_values(tmp_path):
    mods = _write(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/a.py": "STEP = 6e-6\nPOINTS = 600\nLIMIT: float = 1.0\n",
        "pkg/b.py": "STEP = 6e-06\nPOINTS = 2001\nLIMIT = 1.0\n",
    })
    assert same_name_different_values(mods) == {"POINTS": {"pkg.a": "600", "pkg.b": "2001"}}
    (v,) = constant_values(mods)
    assert (v.rule, v.key, v.line) == ("constant-values", "POINTS", 2)
    assert "pkg.a:2 = 600; pkg.b:2 = 2001" in v.message


def test_a_cli_mirror_passes_only_when_it_lists_the_registry():
    # the real mirror module against a registry named like one of its literals
    choices = importlib.import_module(MIRROR_MODULE)
    registry = {name: None for name in choices.LINEAR_METHODS}
    fake = type("M", (), {"LINEAR_METHODS": registry})

    def load(m):
        return fake if m == "pkg.registry" else importlib.import_module(m)

    defs = {MIRROR_MODULE: ("...", 1), "pkg.registry": ("...", 1)}
    assert _mirrors_its_registries("LINEAR_METHODS", defs, load)
    registry["a-new-route"] = None
    assert not _mirrors_its_registries("LINEAR_METHODS", defs, load)
    assert not _mirrors_its_registries("LINEAR_METHODS", {"pkg.a": ("1", 1), "pkg.registry": ("2", 1)}, load)


def test_the_length_check_catches_private_conversions(tmp_path):
    mods = _write(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/table.py": "TO_MM = {'mm': 1.0, 'm': 1000.0}\n",
        "pkg/pick.py": "def f(unit):\n    return 1000.0 if unit == 'm' else 1.0\n",
        "pkg/branch.py": "def f(unit):\n    if unit == 'ft':\n        s = 304.8\n    return s\n",
        "pkg/literal.py": "FOOT = 0.3048\nINCH_MM = 25.4\n",
        "pkg/fine.py": "SPAN = 1000.0\nGRID = {'a': 1.0, 'b': 2.0}\nX = 1e3 if True else 1.0\n",
    })
    found = length_conversions(mods)
    assert sorted((v.key, v.line) for v in found) == [
        ("pkg.branch", 2), ("pkg.branch", 3), ("pkg.literal", 1), ("pkg.literal", 2),
        ("pkg.pick", 2), ("pkg.table", 1)]
    assert all("use dfhunt.units.length_factor(from_unit, to_unit)" in v.message for v in found)
    assert {0.3048, 25.4, 304.8, 0.0254} <= {round(f, 12) for f in LENGTH_FACTORS}
    assert not any(_integer(f) or _power_of_ten(f) for f in LENGTH_FACTORS) and len(LENGTH_FACTORS) == 9


def test_contributing_maps_every_module():
    """CONTRIBUTING's layout table names every module of dfhunt (in backticks, in its layer's row)."""
    text = (REPO / "CONTRIBUTING.md").read_text()
    table = text[text.index("| layer | where |"):text.index("\n\n", text.index("| layer | where |"))]
    rows = {line.split("|")[2].strip(): line for line in table.splitlines()[2:]}
    missing = []
    for root in (REPO / "src" / "dfhunt",):
        for path in sorted(root.rglob("*.py")):
            rel = path.relative_to(root)
            where = next((w for w in rows if f"src/dfhunt/{rel.parts[0]}/" in w), None) if len(rel.parts) > 1 \
                else next(w for w in rows if "units.py" in w)
            name = path.stem
            if name == "__init__" or where is None and len(rel.parts) == 1:
                continue
            if where is None or f"`{name}`" not in rows[where] and f"{name}.py" not in rows[where]:
                missing.append(str(rel))
    assert missing == [], f"CONTRIBUTING.md's module map misses: {missing}"

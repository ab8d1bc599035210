"""Architecture rules of the engine and the block library, checked statically with ``ast``.

One room per concept: no module over :data:`MAX_MODULE_LINES` lines; no private
name imported from another module; no import cycle between the modules of a
package, neither in the static graph of the imports executed when a module is
loaded nor once the imports inside functions are added (moving an import into a
function hides a cycle, it does not remove it); no package binding a name that
is also one of its submodules (importing the submodule rebinds the attribute, so
``from pkg import name`` may give the module); and no public constant name with
two different values in two modules.

The checks take a list of packages (:data:`PACKAGES`); add ``dfhunt`` (or any of
its sub-packages) to extend them to the rest of the code.
"""

from __future__ import annotations

import ast
import dataclasses
import pathlib
import re

import pytest

import dfhunt.engine
import dfhunt.nonlinearities

#: Longest module allowed (lines).
MAX_MODULE_LINES = 600
#: Packages whose modules follow the rules.
PACKAGES = [dfhunt.engine, dfhunt.nonlinearities]
#: Layers that are imported lazily, inside functions, by design (matplotlib is loaded only to draw).
LAZY_LAYERS = ("dfhunt.plotting",)


@dataclasses.dataclass(frozen=True)
class Import:
    """One import statement of a module, resolved to absolute dotted names."""

    module: str          # the module being imported from (``from module import names``) or imported
    names: tuple         # imported names (empty for ``import module``)
    bound: tuple         # names bound in the importing namespace
    lineno: int
    in_function: bool    # executed when a function runs, not when the module is loaded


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


def _is_package(name: str, path: pathlib.Path) -> bool:
    return path.name == "__init__.py"


def imports_of(name: str, path: pathlib.Path) -> list[Import]:
    """Every import in a module, relative ones resolved, marked by whether it runs in a function."""
    tree = ast.parse(path.read_text(), filename=str(path))
    package = name if _is_package(name, path) else name.rpartition(".")[0]
    found = []

    def visit(node, in_function):
        for child in ast.iter_child_nodes(node):
            inner = in_function or isinstance(child, (ast.FunctionDef, ast.AsyncFunctionDef, ast.Lambda))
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

    visit(tree, False)
    return found


def import_graph(modules: dict[str, pathlib.Path], *, in_function: bool = False) -> dict[str, set]:
    """Edges between the given modules: module-level imports (or, with ``in_function``, function-level)."""
    graph = {m: set() for m in modules}
    for name, path in modules.items():
        for imp in imports_of(name, path):
            if imp.in_function != in_function:
                continue
            targets = []
            for n in imp.names:
                sub = f"{imp.module}.{n}"
                targets.append(sub if sub in modules else imp.module)
            if not imp.names:
                targets.append(imp.module)
            graph[name].update(t for t in targets if t in modules and t != name)
    return graph


def cycles(graph: dict[str, set]) -> list[list[str]]:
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


def _private(name: str) -> bool:
    return name.startswith("_") and not (name.startswith("__") and name.endswith("__"))


def private_imports(modules: dict[str, pathlib.Path], known_modules: set) -> list[str]:
    """``from x import _name`` (a private module is allowed) and ``mod._name`` on an imported module."""
    bad = []
    for name, path in modules.items():
        module_aliases = {}
        for imp in imports_of(name, path):
            for n, b in zip(imp.names, imp.bound):
                if f"{imp.module}.{n}" in known_modules:
                    module_aliases[b] = f"{imp.module}.{n}"
                elif _private(n):
                    bad.append(f"{name}:{imp.lineno} imports {n} from {imp.module}")
            if not imp.names and imp.module in known_modules:
                module_aliases[imp.bound[0]] = imp.module
        for node in ast.walk(ast.parse(path.read_text())):
            if (isinstance(node, ast.Attribute) and _private(node.attr)
                    and isinstance(node.value, ast.Name) and node.value.id in module_aliases):
                bad.append(f"{name}:{node.lineno} uses {module_aliases[node.value.id]}.{node.attr}")
    return bad


def shadowed_submodules(modules: dict[str, pathlib.Path]) -> list[str]:
    """Names a package binds at load time that are also the names of its submodules."""
    bad = []
    for name, path in modules.items():
        if not _is_package(name, path):
            continue
        subs = {m.rpartition(".")[2] for m in modules if m.rpartition(".")[0] == name}
        for imp in imports_of(name, path):
            if imp.in_function:
                continue
            for n, b in zip(imp.names, imp.bound):
                if b in subs and f"{imp.module}.{n}" != f"{name}.{b}":
                    bad.append(f"{name}:{imp.lineno} binds {b}, also the submodule {name}.{b}")
        for node in ast.parse(path.read_text()).body:
            targets = node.targets if isinstance(node, ast.Assign) else []
            bad += [f"{name}:{node.lineno} assigns {t.id}, also the submodule {name}.{t.id}"
                    for t in targets if isinstance(t, ast.Name) and t.id in subs]
    return bad


def public_constants(modules: dict[str, pathlib.Path]) -> dict[str, dict[str, str]]:
    """``NAME -> {module: value}`` of the module-level UPPER_CASE assignments (value as source text,
    or its literal value when it is one, so ``6e-6`` and ``6e-06`` agree)."""
    out = {}
    for name, path in modules.items():
        for node in ast.parse(path.read_text()).body:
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
                    out.setdefault(t.id, {})[name] = v
    return out


def same_name_different_values(modules: dict[str, pathlib.Path]) -> dict[str, dict[str, str]]:
    """Public constants defined under one name with different values in different modules."""
    return {k: v for k, v in public_constants(modules).items() if len(set(v.values())) > 1}


def _all_known_modules() -> set:
    known = set()
    for pkg in (dfhunt, *PACKAGES):
        known |= set(package_modules(pkg))
    return known


@pytest.fixture(scope="module", params=PACKAGES, ids=lambda p: p.__name__)
def modules(request):
    return package_modules(request.param)


def test_packages_are_found():
    mods = set(package_modules(dfhunt.engine)) | set(package_modules(dfhunt.nonlinearities))
    assert {"dfhunt.engine.block", "dfhunt.engine.periodic", "dfhunt.nonlinearities.profile_terms"} <= mods


def test_no_module_over_the_line_limit(modules):
    long = {name: n for name, path in modules.items()
            if (n := len(path.read_text().splitlines())) > MAX_MODULE_LINES}
    assert long == {}, f"modules over {MAX_MODULE_LINES} lines: {long}"


def test_no_private_name_imported_across_modules(modules):
    assert private_imports(modules, _all_known_modules()) == []


def test_no_import_cycle(modules):
    assert cycles(import_graph(modules)) == []


def test_no_cycle_hidden_in_function_level_imports(modules):
    """Moving an import into a function does not remove a cycle: all imports together have none."""
    static = import_graph(modules)
    late = import_graph(modules, in_function=True)
    every = {m: static[m] | {t for t in late[m] if not t.startswith(LAZY_LAYERS)} for m in modules}
    assert cycles(every) == []


def test_no_package_export_named_like_a_submodule(modules):
    assert shadowed_submodules(modules) == []


def test_distinct_values_have_distinct_names():
    """One name, one value across all the packages: a shared name says "the same quantity"."""
    every = {}
    for pkg in PACKAGES:
        every.update(package_modules(pkg))
    assert same_name_different_values(every) == {}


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


def test_the_checks_catch_what_they_forbid(tmp_path):
    mods = _write(tmp_path, {
        "pkg/__init__.py": "from .a import a\n",
        "pkg/a.py": "from .b import _helper\n\ndef a():\n    return _helper()\n",
        "pkg/b.py": "from . import c\n\ndef _helper():\n    from .a import a\n    return c._secret\n",
        "pkg/c.py": "from .b import _helper\n_secret = 1\n",
    })
    assert cycles(import_graph(mods)) == [["pkg.b", "pkg.c"]]
    late = import_graph(mods, in_function=True)
    assert late["pkg.b"] == {"pkg.a"}    # the function-level import hides the cycle a -> b -> a
    every = {m: import_graph(mods)[m] | late[m] for m in mods}
    assert cycles(every) == [["pkg.a", "pkg.b", "pkg.c"]]
    found = private_imports(mods, set(mods))
    assert "pkg.a:1 imports _helper from pkg.b" in found
    assert "pkg.b:5 uses pkg.c._secret" in found
    assert shadowed_submodules(mods) == ["pkg:1 binds a, also the submodule pkg.a"]


def test_the_constant_check_catches_one_name_with_two_values(tmp_path):
    mods = _write(tmp_path, {
        "pkg/__init__.py": "",
        "pkg/a.py": "STEP = 6e-6\nPOINTS = 600\nLIMIT: float = 1.0\n",
        "pkg/b.py": "STEP = 6e-06\nPOINTS = 2001\nLIMIT = 1.0\n",
    })
    assert same_name_different_values(mods) == {"POINTS": {"pkg.a": "600", "pkg.b": "2001"}}

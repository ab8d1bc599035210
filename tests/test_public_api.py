"""The public API: a small lazy top level, the sub-packages' ``__all__``, and ``docs/api.md``.

The expected names come from the issue (the main entry points and their results) and from
the top level's exports before it became small (``FORMER_EXPORTS``, the ``__all__`` of
``dfhunt/__init__.py`` at commit 53571d4), not from the code under test.
"""

import importlib
import importlib.metadata
import json
import pathlib
import pkgutil
import re
import subprocess
import sys

import pytest

import dfhunt
import dfhunt.nonlinearities

REPO = pathlib.Path(__file__).resolve().parents[1]
API_DOC = REPO / "docs" / "api.md"

#: The entry points a user calls first and the results they return (the issue's list).
MAIN = {
    "get_preset", "WheelsetParameters", "get_profile", "PolynomialProfile",
    "linear_stability", "LinearStability", "critical_speed_curve", "CriticalSpeedCurve",
    "hunting_limit_cycles", "HuntingLimitCycles", "bifurcation_diagram", "BifurcationDiagram",
    "describing_function", "find_limit_cycles", "LimitCycles", "periodic_orbit", "WheelsetOrbit",
    "simulate", "Simulation", "read_profile", "ProfileData", "contact_geometry", "ContactGeometry",
    "equivalent_conicity", "EquivalentConicity",
}

#: ``dfhunt.__all__`` before the top level became small: every name must stay importable.
FORMER_EXPORTS = [
    "SI", "US_CUSTOMARY", "UnitSystem",
    "CriticalSpeedCurve", "LinearStability", "PolynomialProfile", "Wheelset", "WheelsetParameters",
    "critical_speed_curve", "get_preset", "get_profile", "linear_stability",
    "Block", "available_blocks", "describing_function", "dual_input_describing_function", "get_block",
    "LimitCycle", "LimitCycles", "ParametricPlant", "find_limit_cycles",
    "bifurcation_diagram", "hunting_limit_cycles",
    "PeriodicOrbit", "continue_periodic_orbits", "shoot_periodic_orbit", "shoot_with_free_parameter",
    "DFAccuracyTable", "SpeedBranch", "WheelsetOrbit", "describing_function_accuracy", "fold_orbit",
    "orbit_branch", "periodic_orbit", "periodic_orbits", "Simulation", "WheelsetEquations", "simulate",
    "ContactGeometry", "ContactSetup", "DeltaRTable", "EquivalentConicity", "ProfileData", "ProfileFit",
    "TabulatedProfile", "contact_geometry", "equivalent_conicity", "fit_profile", "fit_profile_spline",
    "read_delta_r_table", "read_profile",
    "flange_contact", "FlangeStudy", "flange_study", "law_brand_profile",
]


# -- the top level ----------------------------------------------------------------------

def test_all_is_the_main_entry_points_and_results():
    assert set(dfhunt.__all__) == MAIN | {"__version__"}
    assert len(dfhunt.__all__) == len(set(dfhunt.__all__))


def test_all_names_exist():
    missing = [n for n in dfhunt.__all__ if not hasattr(dfhunt, n)]
    assert missing == []


def test_results_are_classes_and_entry_points_callable():
    for name in MAIN:
        obj = getattr(dfhunt, name)
        assert callable(obj), name
        assert obj.__module__.startswith("dfhunt."), (name, obj.__module__)


@pytest.mark.parametrize("name", FORMER_EXPORTS)
def test_former_exports_still_importable(name):
    ns = {}
    exec(f"from dfhunt import {name}", ns)
    assert ns[name] is getattr(dfhunt, name)
    obj = ns[name]
    home = getattr(obj, "__module__", None) or type(obj).__module__
    assert home.startswith("dfhunt."), (name, home)


def test_new_results_exported():
    # not exported at all before: the results of hunting_limit_cycles and bifurcation_diagram
    from dfhunt import BifurcationDiagram, HuntingLimitCycles, bifurcation_diagram, get_preset, get_profile

    params, profile = get_preset("garg-base"), get_profile("garg-conical-new")
    assert isinstance(dfhunt.hunting_limit_cycles(params, profile, 150.0), HuntingLimitCycles)
    assert isinstance(bifurcation_diagram(params, profile), BifurcationDiagram)


def test_star_import_gives_exactly_all():
    ns = {}
    exec("from dfhunt import *", ns)
    assert set(ns) - {"__builtins__"} == set(dfhunt.__all__)


def test_dir_lists_the_small_top_level_and_the_sub_packages():
    names = set(dir(dfhunt))
    assert set(dfhunt.__all__) <= names
    assert {"engine", "wheelset", "geometry", "cli", "plotting", "units", "results"} <= names
    former_only = set(FORMER_EXPORTS) - MAIN
    assert not former_only & names  # importable, but not advertised


def test_sub_packages_reachable_as_attributes():
    code = ("import dfhunt; print(dfhunt.geometry.__name__, dfhunt.engine.__name__, "
            "dfhunt.wheelset.__name__, dfhunt.units.__name__)")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert out.stdout.split() == ["dfhunt.geometry", "dfhunt.engine", "dfhunt.wheelset", "dfhunt.units"]


def test_unknown_name_is_an_attribute_error_pointing_to_the_docs():
    with pytest.raises(AttributeError, match="docs/api.md"):
        dfhunt.no_such_function  # noqa: B018
    assert not hasattr(dfhunt, "no_such_function")


def test_import_dfhunt_imports_no_layer_and_names_load_on_use():
    code = ("import json, sys, dfhunt\n"
            "before = sorted(m for m in sys.modules if m.split('.')[0] in ('numpy', 'scipy', 'control', "
            "'matplotlib') or m.startswith('dfhunt.'))\n"
            "dfhunt.read_profile\n"
            "after = 'dfhunt.geometry' in sys.modules\n"
            "print(json.dumps([before, after]))")
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    before, after = json.loads(out.stdout)
    assert before == [] and after is True


def test_no_module_level_matplotlib_import():
    # python-control itself imports pyplot, so check dfhunt's own sources: matplotlib is
    # imported only inside functions (plotting is lazy, compute modules never draw).
    import ast

    roots = [pathlib.Path(dfhunt.__file__).parent, pathlib.Path(dfhunt.nonlinearities.__file__).parent]
    offenders = []
    for root in roots:
        for path in root.rglob("*.py"):
            tree = ast.parse(path.read_text())
            for node in tree.body:
                names = []
                if isinstance(node, ast.Import):
                    names = [a.name for a in node.names]
                elif isinstance(node, ast.ImportFrom) and node.module:
                    names = [node.module]
                if any(n.split(".")[0] == "matplotlib" for n in names):
                    offenders.append(f"{path.name}:{node.lineno}")
    assert offenders == []


# -- docs/api.md ------------------------------------------------------------------------

FORMER_SECTION = "dfhunt (former top-level names)"


def api_doc_sections() -> dict:
    """``{section: [names]}`` of docs/api.md: the backticked first cell of every table row,
    under the ``## `module``` / ``### `module``` heading above it."""
    sections, current = {}, None
    for line in API_DOC.read_text().splitlines():
        heading = re.match(r"^(#{2,3}) (.*)$", line)
        if heading:
            module = re.fullmatch(r"`(dfhunt[\w.]*)`", heading.group(2).strip())
            if module:
                current = module.group(1)
            elif heading.group(2).startswith("Former top-level names"):
                current = FORMER_SECTION
            else:
                current = None
            if current is not None:
                assert current not in sections, f"docs/api.md: section {current} twice"
                sections[current] = []
            continue
        row = re.match(r"^\| `([A-Za-z_][A-Za-z0-9_]*)` \|", line)
        if row:
            assert current is not None, f"docs/api.md: table row outside a module section: {line}"
            sections[current].append(row.group(1))
    return sections


def public_packages() -> list:
    """The top level and every (sub-)package of dfhunt, found by walking the installed tree."""
    packages = {"dfhunt", "dfhunt.nonlinearities"}
    for info in pkgutil.walk_packages(dfhunt.__path__, prefix="dfhunt."):
        if info.ispkg and not any(part.startswith("_") for part in info.name.split(".")):
            packages.add(info.name)
    return sorted(packages)


def test_api_doc_parses():
    sections = api_doc_sections()
    assert {"dfhunt", "dfhunt.engine", "dfhunt.wheelset", "dfhunt.geometry", FORMER_SECTION} <= set(sections)
    assert len(sections["dfhunt"]) == len(dfhunt.__all__) and len(sections["dfhunt.engine"]) > 10


@pytest.mark.parametrize("package", public_packages())
def test_every_public_name_documented_under_its_package(package):
    module = importlib.import_module(package)
    sections = api_doc_sections()
    assert package in sections, f"docs/api.md has no '## `{package}`' section"
    missing = [n for n in getattr(module, "__all__", ()) if n not in sections[package]]
    assert missing == [], f"{package}.__all__ names missing from docs/api.md: {missing}"


def test_every_documented_name_resolves_where_it_is_listed():
    # under a package heading, a name must be in the package's __all__ (when it has one); under
    # a module heading (public names the package does not re-export yet) it must exist there
    entry_points = {e.name for e in importlib.metadata.entry_points(group="dfhunt.nonlinearities")}
    packages = set(public_packages())
    problems = []
    for section, names in api_doc_sections().items():
        if section == FORMER_SECTION:
            continue
        module = importlib.import_module(section)
        exported = getattr(module, "__all__", None) if section in packages else None
        for name in names:
            if section == "dfhunt.nonlinearities" and name in entry_points:
                continue  # documented by its registered block name (checked below)
            if not hasattr(module, name):
                problems.append(f"{section}.{name} does not exist")
            elif exported is not None and name not in exported:
                problems.append(f"{section}.{name} is documented but not in {section}.__all__")
    assert problems == []


def test_built_in_blocks_documented_by_their_registered_names():
    from dfhunt.engine import available_blocks

    documented = set(api_doc_sections()["dfhunt.nonlinearities"])
    entry_points = {e.name for e in importlib.metadata.entry_points(group="dfhunt.nonlinearities")}
    assert entry_points <= documented
    assert entry_points <= set(available_blocks())


def test_former_names_documented_with_their_home():
    # the home is the sub-package that exports the name, never one of its modules (a module
    # of dfhunt itself, such as dfhunt.units, is its own home)
    sections = api_doc_sections()
    former = set(FORMER_EXPORTS) - MAIN
    assert set(sections[FORMER_SECTION]) == former
    text = API_DOC.read_text()
    packages = set(public_packages())
    for name in former:
        row = re.search(rf"^\| `{name}` \| `(dfhunt[\w.]*)` \|", text, re.M)
        assert row, name
        home = row.group(1)
        assert getattr(importlib.import_module(home), name) is getattr(dfhunt, name), name
        assert home in packages or home.count(".") == 1, f"{name}: home {home} is a module, not a package"


def api_doc_rows() -> list:
    """``(section, name, cells)`` of every name row of docs/api.md (cells after the name)."""
    rows, current = [], None
    for line in API_DOC.read_text().splitlines():
        heading = re.match(r"^(#{2,3}) (.*)$", line)
        if heading:
            module = re.fullmatch(r"`(dfhunt[\w.]*)`", heading.group(2).strip())
            current = module.group(1) if module else (
                FORMER_SECTION if heading.group(2).startswith("Former top-level names") else None)
            continue
        row = re.match(r"^\| `([A-Za-z_][A-Za-z0-9_]*)` \|(.*)\|\s*$", line)
        if row:
            # cells split where Markdown splits them: at every pipe not escaped as \| (a pipe
            # inside a code span, `|y|`, splits the cell too unless escaped)
            cells = [c.strip() for c in re.split(r"(?<!\\)\|", row.group(2))]
            rows.append((current, row.group(1), cells))
    return rows


#: Text that is not a description (what a row written in a hurry says).
PLACEHOLDERS = {"", "—", "-", "...", "…", "todo", "tbd", "fixme", "xxx", "see code", "see docstring"}


def test_every_row_has_a_description_and_a_units_cell():
    problems = []
    for section, name, cells in api_doc_rows():
        if len(cells) != 2:
            problems.append(f"{section}.{name}: {len(cells) + 1} cells, expected 3")
            continue
        first, second = cells
        what = second if section == FORMER_SECTION else first
        if what.lower() in PLACEHOLDERS or len(what.split()) < 3 or re.search(r"\b(TODO|TBD|FIXME)\b", what):
            problems.append(f"{section}.{name}: no real description: {what!r}")
        if section != FORMER_SECTION and not second:
            problems.append(f"{section}.{name}: empty units cell (write '—' for a name without units)")
    assert problems == [], "\n".join(problems)


def test_module_sections_only_for_names_their_package_does_not_export():
    # prefer the sub-package home: a name its package exports is documented under the package
    problems = []
    for section, names in api_doc_sections().items():
        if section == FORMER_SECTION or section in public_packages():
            continue
        parent = importlib.import_module(section.rpartition(".")[0])
        exported = set(getattr(parent, "__all__", ()))
        problems += [f"{section}.{n} is exported by {parent.__name__}: document it there"
                     for n in names if n in exported]
    assert problems == [], "\n".join(problems)


def test_the_row_checks_can_fail(tmp_path, monkeypatch):
    fake = tmp_path / "api.md"
    fake.write_text("## `dfhunt.engine`\n\n| name | what | units |\n| --- | --- | --- |\n"
                    "| `Block` | TODO | — |\n| `get_block` | build a block by name |\n"
                    "| `cycle_mean` | the mean of `|g|` over a cycle | 1 |\n"
                    "### `dfhunt.engine.limit_cycles`\n\n"
                    "| `find_limit_cycles` | every limit cycle of a loop | — |\n")
    monkeypatch.setitem(globals(), "API_DOC", fake)
    expected = r"Block: no real description(?s:.*)get_block: 2 cells(?s:.*)cycle_mean: 5 cells"
    with pytest.raises(AssertionError, match=expected):
        test_every_row_has_a_description_and_a_units_cell()
    with pytest.raises(AssertionError, match="find_limit_cycles is exported by dfhunt.engine"):
        test_module_sections_only_for_names_their_package_does_not_export()

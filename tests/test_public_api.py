"""The top-level namespace exports what it lists, and matplotlib stays lazily imported."""

import dfhunt
import dfhunt.nonlinearities


def test_all_names_exist():
    missing = [n for n in dfhunt.__all__ if not hasattr(dfhunt, n)]
    assert missing == []


def test_no_module_level_matplotlib_import():
    # python-control itself imports pyplot, so check dfhunt's own sources: matplotlib is
    # imported only inside functions (plotting is lazy, compute modules never draw).
    import ast
    import pathlib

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

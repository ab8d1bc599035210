"""Run the docstring examples of every dfhunt module as doctests."""

import doctest
import importlib
import pkgutil

import pytest

import dfhunt

MODULES = sorted(
    m.name for m in pkgutil.walk_packages(dfhunt.__path__, prefix="dfhunt.")
    if not m.name.endswith("__main__")
)


def test_modules_found():
    assert "dfhunt.wheelset.closed_form" in MODULES


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} doctest(s) failed in {name}"

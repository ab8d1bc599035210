"""Docstring examples of the block library (dfhunt.nonlinearities lives outside src/dfhunt)."""

import doctest
import importlib
import pkgutil

import pytest

import dfhunt.nonlinearities as lib

MODULES = sorted(m.name for m in pkgutil.iter_modules(lib.__path__, prefix="dfhunt.nonlinearities."))


def test_modules_found():
    assert "dfhunt.nonlinearities.profile_terms" in MODULES


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} doctest(s) failed in {name}"

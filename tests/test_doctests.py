"""Run the docstring examples of every dfhunt module as doctests."""

import doctest
import importlib
import pkgutil

import pytest

import dfhunt
import dfhunt.nonlinearities

# The block library lives outside src/dfhunt in the source tree (installed as
# dfhunt.nonlinearities), so an editable install does not list it under dfhunt.__path__:
# walk both, once each.
MODULES = sorted({
    m.name
    for path, prefix in ((dfhunt.__path__, "dfhunt."),
                         (dfhunt.nonlinearities.__path__, "dfhunt.nonlinearities."))
    for m in pkgutil.walk_packages(path, prefix=prefix)
    if not m.name.endswith("__main__")
})


def test_modules_found():
    assert "dfhunt.wheelset.closed_form" in MODULES
    assert "dfhunt.nonlinearities.profile_terms" in MODULES


@pytest.mark.parametrize("name", MODULES)
def test_doctests(name):
    module = importlib.import_module(name)
    result = doctest.testmod(module, optionflags=doctest.ELLIPSIS | doctest.NORMALIZE_WHITESPACE)
    assert result.failed == 0, f"{result.failed} doctest(s) failed in {name}"

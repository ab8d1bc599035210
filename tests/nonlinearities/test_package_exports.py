"""``from dfhunt.nonlinearities import saturation`` gives the factory, for every built-in block.

It used to give the *module* ``saturation.py`` (``saturation(1.0)``: "'module' object
is not callable").  The implementation modules are now named ``<block>_block``, the
package exports each factory under its registered entry-point name, and the old
module paths stay importable.
"""

import importlib
import importlib.metadata
import math
import types

import pytest

import dfhunt.nonlinearities as nl
from dfhunt.engine import get_block_factory
from dfhunt.engine.registry import ENTRY_POINT_GROUP

BUILTIN = sorted((ep for ep in importlib.metadata.distribution("dfhunt").entry_points
                  if ep.group == ENTRY_POINT_GROUP), key=lambda ep: ep.name)


def test_the_builtin_entry_points_are_found():
    assert {ep.name for ep in BUILTIN} >= {"saturation", "backlash", "relay", "conicity"}
    assert len(BUILTIN) == 11


@pytest.mark.parametrize("ep", BUILTIN, ids=lambda ep: ep.name)
def test_every_registered_factory_is_the_package_attribute_of_its_name(ep):
    factory = ep.load()
    assert callable(factory) and not isinstance(factory, types.ModuleType)
    assert getattr(nl, ep.name) is factory
    assert ep.name in nl.__all__
    assert get_block_factory(ep.name) is factory
    module_name, attr = ep.value.split(":")
    module = importlib.import_module(module_name)     # the module it names is a module, ...
    assert isinstance(module, types.ModuleType) and getattr(module, attr) is factory
    assert getattr(nl, ep.name) is factory            # ... and importing it rebinds nothing


def test_the_issue_example_builds_a_block():
    from dfhunt.nonlinearities import backlash, saturation

    N = complex(saturation(1.0).describing_function(2.0))
    exact = 2 / math.pi * (math.asin(0.5) + 0.5 * math.sqrt(0.75))   # Gelb & Vander Velde
    assert N.real == pytest.approx(exact, abs=1e-13) and N.imag == 0.0
    assert backlash(0.1).memory


def test_submodule_imports_give_modules():
    import dfhunt.nonlinearities.relay_block as relay_module
    import dfhunt.nonlinearities.saturation_block as m

    assert isinstance(m, types.ModuleType) and m.saturation is nl.saturation
    assert isinstance(relay_module, types.ModuleType) and relay_module.Relay is nl.Relay
    assert nl.saturation_block is m and callable(nl.saturation)

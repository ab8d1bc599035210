"""The contracts of user code (issue 24.12): what a block map, a closed form, a memory block's
state, a creep law and a plugin's factory must satisfy, checked where it is cheap, and a
breach blamed on the user's code by name — never lost in a numpy warning, never reported as a
dfhunt bug.
"""

from __future__ import annotations

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from dfhunt.engine import Block, PluginError, register_block, unregister_block
from dfhunt.engine.registry import get_block
from dfhunt.wheelset.creep import (FunctionCreepLaw, check_creep_law, get_creep_law,
                                   register_creep_law, unregister_creep_law)

FUZZ = settings.get_profile("dfhunt-fuzz")


class ComplexMap(Block):
    def _map(self, x):
        return np.tanh(x) + 1e-3j * x


class WrongClosedForm(Block):
    """Saturation at 1 whose closed form says 42 (the map gives 0.920 at A = 1.2)."""

    def _map(self, x):
        return np.clip(x, -1.0, 1.0)

    def _describing_function(self, A, omega=None):
        return np.full(np.shape(A), 42.0 + 0j)


class RightClosedForm(WrongClosedForm):
    def _describing_function(self, A, omega=None):
        A = np.asarray(A, dtype=float)
        r = np.minimum(1.0 / np.maximum(A, 1e-300), 1.0)
        return (2 / np.pi) * (np.arcsin(r) + r * np.sqrt(1 - r * r)) + 0j


class NoneState(Block):
    memory = True

    def _initial_state(self, x0):
        return None

    def _step(self, x, state):
        return x - state, x  # a raw TypeError on None without the check


@pytest.mark.parametrize("route", ["call", "describing_function"])
def test_a_complex_block_map_is_refused_by_name(route):
    b = ComplexMap(name="leaky")
    with pytest.raises(ValueError, match="block 'leaky': _map returned complex values"):
        b(np.linspace(-1, 1, 5)) if route == "call" else b.describing_function([0.5, 1.0])


def test_a_closed_form_that_contradicts_its_map_is_refused():
    with pytest.raises(ValueError, match="closed-form describing function gives 42.*map gives 0.92"):
        WrongClosedForm(name="liar").describing_function([0.5, 1.2, 2.0])
    # the exact closed form of the same saturation passes (and is not checked twice)
    b = RightClosedForm(name="honest")
    N = b.describing_function([0.5, 1.2, 2.0])
    assert np.allclose(N.real, [1.0, 0.92040, 0.60900], atol=1e-5) and b._closed_form_checked


def test_a_memory_block_with_a_none_state_is_refused_by_name():
    with pytest.raises(ValueError, match="block 'forgetful'.*_initial_state returned None"):
        NoneState(name="forgetful")(np.sin(np.linspace(0, 6, 50)))


@given(scale=st.floats(-3, 3), offset=st.floats(0, 2), power=st.sampled_from([0.5, 1.0, 2.0]))
@settings(FUZZ, max_examples=40)
def test_a_creep_law_is_accepted_only_inside_its_contract(scale, offset, power):
    """S(u) = tanh(u) * (1 + scale * u**power / (1 + u**power)) + offset * u**2 / (1 + u**2) ...:
    accepted iff real, finite, >= 0 and <= 1 on the sample (and S(0) = 0, S'(0) = 1)."""
    def S(u):
        u = np.asarray(u, dtype=float)
        return np.tanh(u) * (1 + scale * u ** 2 * power / (1 + u ** 2)) + offset * u ** 3 / (1 + u ** 3)

    from dfhunt.wheelset.creep._checks import CHECK_U

    vals = S(CHECK_U)
    inside = bool(np.all(np.isfinite(vals)) and np.all(vals >= 0) and np.all(vals <= 1 + 1e-9))
    try:
        FunctionCreepLaw(S, name="fuzzed")
    except ValueError as exc:
        assert not inside, f"refused a law inside the contract: {exc}"
        assert "'fuzzed'" in str(exc)
    else:
        assert inside, f"accepted a law outside the contract: {vals}"


def test_negative_unbounded_and_complex_creep_laws_are_refused():
    with pytest.raises(ValueError, match="negative"):
        FunctionCreepLaw(lambda u: np.tanh(u) - 0.5 * np.tanh(u) ** 3 * u, name="neg")
    with pytest.raises(ValueError, match="Coulomb limit"):
        FunctionCreepLaw(lambda u: np.asarray(u, dtype=float), name="unbounded")
    with pytest.raises(ValueError, match="complex"):
        check_creep_law(FunctionCreepLaw(np.tanh, name="ok").__class__.__new__(_ComplexLaw))
    for law in ("linear", "she", "polach"):  # the built-in laws keep their contract
        check_creep_law(get_creep_law(law))


class _ComplexLaw(FunctionCreepLaw):
    name = "complex"
    saturates = True

    def _force(self, u):
        return np.tanh(u) + 0j


def test_a_plugin_factory_that_raises_is_blamed_on_the_plugin_by_name(fz):
    def broken_factory():
        raise ZeroDivisionError("division by zero in the plugin")

    register_creep_law("brokenlaw", broken_factory)
    register_block("brokenblock", broken_factory)
    try:
        with pytest.raises(PluginError, match="creep law plugin 'brokenlaw'.*broken_factory.*ZeroDivisionError"):
            get_creep_law("brokenlaw")
        with pytest.raises(PluginError, match="block plugin 'brokenblock'"):
            get_block("brokenblock")
        code, out, err = fz.run("assess --creep brokenlaw:0.3")
        fz.check(code, out, err)
        assert code == 2 and "plugin 'brokenlaw'" in err and "report this at" not in err, err
    finally:
        unregister_creep_law("brokenlaw")
        unregister_block("brokenblock")

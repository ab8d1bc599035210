"""Block registry: entry-point discovery (faked), broken plugins, unknown names, session registration."""

import importlib.metadata
import sys
import types
import warnings

import numpy as np
import pytest

from dfhunt.engine import registry
from dfhunt.engine.block import Block, FunctionBlock

BUILTINS = {
    "saturation", "dead_zone", "deadband_spring", "relay", "backlash", "polynomial", "tabulated",
    "conicity", "gravitational_force", "yaw_gravitational_stiffness",
}


@pytest.fixture
def fresh_registry():
    registry.refresh_blocks()
    saved = dict(registry._SESSION_BLOCKS)
    yield registry
    registry._SESSION_BLOCKS.clear()
    registry._SESSION_BLOCKS.update(saved)
    registry.refresh_blocks()


@pytest.fixture
def fake_plugin_module():
    mod = types.ModuleType("fake_dfhunt_plugin")

    def cubic_spring(k=1.0):
        return FunctionBlock(lambda x: k * x**3, name="cubic_spring")

    def not_a_block():
        return 42

    mod.cubic_spring = cubic_spring
    mod.not_a_block = not_a_block
    mod.CONSTANT = 3
    sys.modules[mod.__name__] = mod
    yield mod
    del sys.modules[mod.__name__]


def _fake_entry_points(monkeypatch, specs):
    eps = [importlib.metadata.EntryPoint(name, value, registry.ENTRY_POINT_GROUP) for name, value in specs]

    def entry_points(**kw):
        assert kw == {"group": registry.ENTRY_POINT_GROUP}
        return eps

    monkeypatch.setattr(importlib.metadata, "entry_points", entry_points)
    registry.refresh_blocks()


def test_builtins_register_through_entry_points(fresh_registry):
    names = {ep.name for ep in importlib.metadata.entry_points(group=registry.ENTRY_POINT_GROUP)}
    assert BUILTINS <= names
    assert BUILTINS <= set(registry.available_blocks())


def test_fake_plugin_is_discovered_and_built(monkeypatch, fresh_registry, fake_plugin_module):
    _fake_entry_points(monkeypatch, [("cubic_spring", "fake_dfhunt_plugin:cubic_spring")])
    assert registry.available_blocks() == ["cubic_spring"]
    blk = registry.get_block("cubic_spring", k=4.0)
    assert isinstance(blk, Block)
    assert abs(complex(blk.describing_function(1.0)) - 3.0) < 1e-13   # 3/4 k A^2


def test_broken_plugin_warns_and_others_survive(monkeypatch, fresh_registry, fake_plugin_module):
    _fake_entry_points(monkeypatch, [
        ("cubic_spring", "fake_dfhunt_plugin:cubic_spring"),
        ("missing", "no_such_module_xyz:factory"),
        ("constant", "fake_dfhunt_plugin:CONSTANT"),
    ])
    with pytest.warns(RuntimeWarning) as rec:
        names = registry.available_blocks()
    assert names == ["cubic_spring"]
    text = " ".join(str(w.message) for w in rec)
    assert "missing" in text and "constant" in text


def test_discovery_is_cached(monkeypatch, fresh_registry, fake_plugin_module):
    calls = []
    eps = [importlib.metadata.EntryPoint("cubic_spring", "fake_dfhunt_plugin:cubic_spring",
                                         registry.ENTRY_POINT_GROUP)]

    def entry_points(**kw):
        calls.append(kw)
        return eps

    monkeypatch.setattr(importlib.metadata, "entry_points", entry_points)
    registry.refresh_blocks()
    registry.available_blocks()
    registry.get_block("cubic_spring")
    registry.available_blocks()
    assert len(calls) == 1
    registry.refresh_blocks()
    registry.available_blocks()
    assert len(calls) == 2


def test_duplicate_entry_points_warn(monkeypatch, fresh_registry, fake_plugin_module):
    _fake_entry_points(monkeypatch, [
        ("spring", "fake_dfhunt_plugin:cubic_spring"),
        ("spring", "fake_dfhunt_plugin:not_a_block"),
    ])
    with pytest.warns(RuntimeWarning, match="twice"):
        assert registry.available_blocks() == ["spring"]


def test_unknown_name_lists_available(fresh_registry):
    with pytest.raises(ValueError) as exc:
        registry.get_block("saturaton")
    assert "saturation" in str(exc.value) and "backlash" in str(exc.value)


def test_factory_must_return_a_block(monkeypatch, fresh_registry, fake_plugin_module):
    _fake_entry_points(monkeypatch, [("nab", "fake_dfhunt_plugin:not_a_block")])
    with pytest.raises(TypeError, match="not a dfhunt"):
        registry.get_block("nab")


def test_unknown_parameter_raises(fresh_registry):
    with pytest.raises(TypeError):
        registry.get_block("saturation", upper=1.0, uper=2.0)


def test_session_registration(fresh_registry):
    registry.register_block("soft", lambda: FunctionBlock(np.tanh, name="soft"))
    assert "soft" in registry.available_blocks()
    assert registry.get_block("soft").name == "soft"
    with pytest.raises(ValueError, match="already registered"):
        registry.register_block("soft", lambda: None)
    with pytest.raises(ValueError, match="already registered"):
        registry.register_block("saturation", lambda: None)
    registry.register_block("soft", lambda: FunctionBlock(np.arctan, name="soft2"), overwrite=True)
    assert registry.get_block("soft").name == "soft2"
    registry.unregister_block("soft")
    assert "soft" not in registry.available_blocks()
    with pytest.raises(ValueError, match="not registered"):
        registry.unregister_block("soft")
    with pytest.raises(ValueError, match="callable"):
        registry.register_block("x", 3)


def test_top_level_exports():
    import dfhunt

    assert dfhunt.get_block is registry.get_block
    assert dfhunt.available_blocks is registry.available_blocks
    assert dfhunt.Block is Block
    with warnings.catch_warnings():
        warnings.simplefilter("error")
        assert callable(dfhunt.describing_function) and callable(dfhunt.dual_input_describing_function)

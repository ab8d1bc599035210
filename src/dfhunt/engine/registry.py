"""Registry of blocks: built-ins and plugins through the ``dfhunt.nonlinearities`` entry points.

A package adds blocks by declaring, in its ``pyproject.toml``::

    [project.entry-points."dfhunt.nonlinearities"]
    hardening_spring = "my_package.blocks:hardening_spring"

where ``hardening_spring(**params)`` is any callable returning a
:class:`dfhunt.engine.block.Block` (a factory function or a Block subclass).
dfhunt's own blocks register through the same entry points (see dfhunt's
``pyproject.toml``).  Discovery happens once (cached with
:func:`functools.lru_cache`); a plugin that fails to load issues a
:class:`RuntimeWarning` instead of breaking ``import dfhunt``.  Within a session
(a notebook, a test) :func:`register_block` adds a factory without packaging.

Examples
--------
>>> "saturation" in available_blocks()
True
>>> sat = get_block("saturation", upper=2.0)
>>> round(float(sat.describing_function(4.0).real), 12)
0.608997781044
"""

from __future__ import annotations

import functools
import importlib.metadata
import warnings
from typing import Callable

from ._plugins import PluginError, call_factory

__all__ = [
    "ENTRY_POINT_GROUP",
    "available_blocks",
    "get_block",
    "get_block_factory",
    "register_block",
    "unregister_block",
    "refresh_blocks",
    "discover_entry_points",
    "PluginError",
]


#: Entry-point group through which packages (dfhunt included) register block factories.
ENTRY_POINT_GROUP = "dfhunt.nonlinearities"

#: Factories registered in this session with :func:`register_block` (name -> factory).
_SESSION_BLOCKS: dict[str, Callable] = {}


def _entry_points(group: str = ENTRY_POINT_GROUP):
    return importlib.metadata.entry_points(group=group)


@functools.lru_cache(maxsize=None)
def discover_entry_points(group: str, kind: str = "block") -> dict[str, Callable]:
    """Load every entry point of ``group`` once; broken ones warn and are skipped.

    The discovery behind this module's block registry, shared by sibling
    registries of the same style (e.g. the creep laws of ``dfhunt.creep_laws``):
    an entry point must name a callable factory; one that fails to load, is not
    callable or repeats a name with another target issues a :class:`RuntimeWarning`
    naming the ``kind`` of plugin and is skipped.  Cached per group
    (:func:`refresh_blocks` clears the cache).
    """
    found: dict[str, Callable] = {}
    origin: dict[str, str] = {}
    for ep in _entry_points(group):
        try:
            factory = ep.load()
        except Exception as exc:  # a broken plugin must not break dfhunt
            warnings.warn(
                f"dfhunt {kind} plugin {ep.name!r} ({ep.value}) failed to load and is skipped: "
                f"{type(exc).__name__}: {exc}",
                RuntimeWarning,
                stacklevel=2,
            )
            continue
        if not callable(factory):
            warnings.warn(
                f"dfhunt {kind} plugin {ep.name!r} ({ep.value}) is not callable and is skipped; an "
                f"entry point must name a factory returning a {'Block' if kind == 'block' else kind}.",
                RuntimeWarning,
                stacklevel=2,
            )
            continue
        if ep.name in found and origin[ep.name] != ep.value:
            warnings.warn(
                f"dfhunt {kind} {ep.name!r} is registered twice ({origin[ep.name]} and {ep.value}); "
                f"using {origin[ep.name]}.",
                RuntimeWarning,
                stacklevel=2,
            )
            continue
        found[ep.name] = factory
        origin[ep.name] = ep.value
    return found


def _discovered() -> dict[str, Callable]:
    """Every block factory of :data:`ENTRY_POINT_GROUP` (loaded once)."""
    return discover_entry_points(ENTRY_POINT_GROUP, "block")


def _all_blocks() -> dict[str, Callable]:
    blocks = dict(_discovered())
    blocks.update(_SESSION_BLOCKS)
    return blocks


def available_blocks() -> list[str]:
    """Sorted names of every registered block (entry points and session registrations)."""
    return sorted(_all_blocks())


def get_block_factory(name: str) -> Callable:
    """The factory registered under ``name``; an unknown name raises ``ValueError`` listing the names."""
    blocks = _all_blocks()
    try:
        return blocks[name]
    except (KeyError, TypeError):
        raise ValueError(
            f"unknown block {name!r}; available blocks: {', '.join(sorted(blocks)) or '(none)'}. "
            f"Register new ones with dfhunt.engine.registry.register_block or the "
            f"{ENTRY_POINT_GROUP!r} entry-point group."
        ) from None


def get_block(name: str, **params):
    """Build the block registered under ``name`` with its parameters.

    Parameters
    ----------
    name : str
        Registered name (see :func:`available_blocks`).
    **params
        Passed to the block's factory (e.g. ``get_block("saturation", upper=1.0)``);
        unknown parameters raise ``TypeError`` from the factory.

    Returns
    -------
    Block

    Raises
    ------
    ValueError
        Unknown name (the message lists the available ones) or bad parameters.
    TypeError
        The factory did not return a :class:`~dfhunt.engine.block.Block`.
    """
    from .block import Block

    block = call_factory(get_block_factory(name), name, "block", params, Block)
    return block


def register_block(name: str, factory: Callable, *, overwrite: bool = False) -> None:
    """Register ``factory`` (callable returning a Block) under ``name`` for this session.

    Raises ``ValueError`` if the name is taken (pass ``overwrite=True`` to replace it).
    """
    if not isinstance(name, str) or not name:
        raise ValueError(f"`name` must be a non-empty string; got {name!r}.")
    if not callable(factory):
        raise ValueError(f"`factory` must be callable (returning a Block); got {type(factory).__name__}.")
    if name in _all_blocks() and not overwrite:
        raise ValueError(
            f"a block named {name!r} is already registered; pass overwrite=True to replace it."
        )
    _SESSION_BLOCKS[name] = factory


def unregister_block(name: str) -> None:
    """Remove a block registered with :func:`register_block` (entry points cannot be removed)."""
    if name not in _SESSION_BLOCKS:
        raise ValueError(
            f"{name!r} was not registered in this session; registered: {sorted(_SESSION_BLOCKS)}."
        )
    del _SESSION_BLOCKS[name]


def refresh_blocks() -> None:
    """Forget the cached entry-point discovery (after installing a plugin in a running session)."""
    discover_entry_points.cache_clear()

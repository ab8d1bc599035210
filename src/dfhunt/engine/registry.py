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

__all__ = [
    "ENTRY_POINT_GROUP",
    "available_blocks",
    "get_block",
    "get_block_factory",
    "register_block",
    "unregister_block",
    "refresh_blocks",
    "discover_entry_points",
    "PluginRegistry",
    "BLOCKS",
]

#: Entry-point group through which packages (dfhunt included) register block factories.
ENTRY_POINT_GROUP = "dfhunt.nonlinearities"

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


class PluginRegistry:
    """One registry of named factories: the entry points of a group plus session registrations.

    The one helper behind every plugin registry of dfhunt (the blocks here, the creep laws
    of :mod:`dfhunt.wheelset.creep`): discovery (:func:`discover_entry_points`, cached),
    lookup with a message listing the names, registration for a session, removal, refresh.

    Parameters
    ----------
    group : str
        Entry-point group.
    kind : str
        What a factory builds, as messages name it (``'block'``, ``'creep law'``).
    returns : str
        The type a factory returns, for messages (``'Block'``, ``'CreepLaw'``).
    register_with : str
        The function that registers one (named in the unknown-name message).
    forbidden : str
        Characters a registered name may not contain (``':'`` for ``LAW:MU`` specs).
    available_label : str
        How the unknown-name message introduces the names.
    """

    def __init__(self, group: str, kind: str, *, returns: str, register_with: str, forbidden: str = "",
                 available_label: str = "available"):
        self.group, self.kind, self.returns = group, kind, returns
        self.register_with, self.forbidden, self.available_label = register_with, forbidden, available_label
        self.session: dict[str, Callable] = {}

    def factories(self) -> dict[str, Callable]:
        """Every factory by name: entry points (loaded once), then session registrations."""
        found = dict(discover_entry_points(self.group, self.kind))
        found.update(self.session)
        return found

    def available(self) -> list[str]:
        """Sorted names of every registered factory."""
        return sorted(self.factories())

    def factory(self, name: str) -> Callable:
        """The factory registered under ``name``; an unknown name raises ``ValueError`` listing the names."""
        found = self.factories()
        try:
            return found[name]
        except (KeyError, TypeError):
            raise ValueError(
                f"unknown {self.kind} {name!r}; {self.available_label}: {', '.join(sorted(found)) or '(none)'}. "
                f"Register new ones with {self.register_with} or the {self.group!r} entry-point group."
            ) from None

    def register(self, name: str, factory: Callable, *, overwrite: bool = False) -> None:
        """Register ``factory`` under ``name`` for this session (``overwrite`` to replace a name)."""
        without = f" without {', '.join(repr(c) for c in self.forbidden)}" if self.forbidden else ""
        if not isinstance(name, str) or not name or any(c in name for c in self.forbidden):
            raise ValueError(f"`name` must be a non-empty string{without}; got {name!r}.")
        if not callable(factory):
            raise ValueError(f"`factory` must be callable (returning a {self.returns}); got "
                             f"{type(factory).__name__}.")
        if name in self.factories() and not overwrite:
            raise ValueError(f"a {self.kind} named {name!r} is already registered; pass overwrite=True "
                             "to replace it.")
        self.session[name] = factory

    def unregister(self, name: str) -> None:
        """Remove a factory registered in this session (entry points cannot be removed)."""
        if name not in self.session:
            raise ValueError(f"{name!r} was not registered in this session; registered: {sorted(self.session)}.")
        del self.session[name]

    @staticmethod
    def refresh() -> None:
        """Forget the cached entry-point discovery (after installing a plugin in a running session)."""
        discover_entry_points.cache_clear()


#: The block registry (:data:`ENTRY_POINT_GROUP` and :func:`register_block`).
BLOCKS = PluginRegistry(ENTRY_POINT_GROUP, "block", returns="Block",
                        register_with="dfhunt.engine.registry.register_block",
                        available_label="available blocks")
#: Factories registered in this session with :func:`register_block` (name -> factory).
_SESSION_BLOCKS = BLOCKS.session


def _all_blocks() -> dict[str, Callable]:
    return BLOCKS.factories()


def available_blocks() -> list[str]:
    """Sorted names of every registered block (entry points and session registrations)."""
    return sorted(_all_blocks())


def get_block_factory(name: str) -> Callable:
    """The factory registered under ``name``; an unknown name raises ``ValueError`` listing the names."""
    return BLOCKS.factory(name)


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

    block = get_block_factory(name)(**params)
    if not isinstance(block, Block):
        raise TypeError(
            f"the factory registered as block {name!r} returned {type(block).__name__}, not a "
            "dfhunt.engine.block.Block."
        )
    return block


def register_block(name: str, factory: Callable, *, overwrite: bool = False) -> None:
    """Register ``factory`` (callable returning a Block) under ``name`` for this session.

    Raises ``ValueError`` if the name is taken (pass ``overwrite=True`` to replace it).
    """
    BLOCKS.register(name, factory, overwrite=overwrite)


def unregister_block(name: str) -> None:
    """Remove a block registered with :func:`register_block` (entry points cannot be removed)."""
    BLOCKS.unregister(name)


def refresh_blocks() -> None:
    """Forget the cached entry-point discovery (after installing a plugin in a running session)."""
    PluginRegistry.refresh()

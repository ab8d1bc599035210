"""Plugins' factories called so that their failures are blamed on them, by name."""

from __future__ import annotations

from typing import Callable

__all__ = ["PluginError", "call_factory", "factory_name"]


class PluginError(ValueError, TypeError):
    """A plugin's factory (a block or a creep law of another package, or one registered in
    this session) raised or returned the wrong kind of object: the message names the plugin
    and its factory, so that the report goes to its author rather than to dfhunt's."""


def factory_name(factory) -> str:
    return f"{getattr(factory, '__module__', '?')}.{getattr(factory, '__qualname__', repr(factory))}"


def call_factory(factory: Callable, name: str, kind: str, params: dict, expected: type | None = None):
    """``factory(**params)``; an exception of a factory outside dfhunt becomes :class:`PluginError`.

    Parameters the factory does not take raise ``TypeError`` naming them (the caller's
    mistake); dfhunt's own factories raise their own errors (``ValueError`` for a bad value).
    A plugin's factory that raises anything else, or returns no ``expected`` object, is
    reported as the plugin's error, by name.
    """
    import inspect

    try:
        inspect.signature(factory).bind(**params)
    except TypeError as exc:
        raise TypeError(f"{kind} {name!r}: {exc}") from None
    except ValueError:  # no signature (a builtin): let the call tell
        pass
    if str(getattr(factory, "__module__", "") or "").split(".")[0] == "dfhunt":
        made = factory(**params)
    else:
        try:
            made = factory(**params)
        except Exception as exc:  # noqa: BLE001 - the plugin's failure, named as such
            raise PluginError(
                f"the {kind} plugin {name!r} ({factory_name(factory)}) failed: {type(exc).__name__}: "
                f"{exc}; this is an error of that plugin, not of dfhunt — report it to its author."
            ) from exc
    if expected is not None and not isinstance(made, expected):
        raise PluginError(
            f"the factory registered as {kind} {name!r} ({factory_name(factory)}) returned "
            f"{type(made).__name__}, not a {expected.__module__}.{expected.__name__}; this is an "
            "error of that plugin, not of dfhunt.")
    return made

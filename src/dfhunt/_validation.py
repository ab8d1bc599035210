"""Argument validation shared by every public function.

Errors say what is wrong, why, and how to fix it, and name the parameter.
"""

from __future__ import annotations

import math

import numpy as np

from ._names import did_you_mean, match_name

__all__ = ["as_amplitudes", "check_positive", "check_finite", "check_kwargs", "check_choice", "check_int"]


def as_amplitudes(amplitude, name: str = "amplitude", unit: str = "", *, allow_zero: bool = True):
    """Return ``amplitude`` as a float ndarray after checking it is finite and >= 0.

    Raises
    ------
    ValueError
        If any entry is negative, NaN or infinite (or zero when ``allow_zero`` is False).
    """
    arr = np.asarray(amplitude, dtype=float)
    tiny = np.finfo(float).tiny
    if arr.size and allow_zero and arr.min() >= tiny and arr.max() < math.inf:
        return arr  # the common case in two reductions: every entry a finite normal positive float
    u = f" ({unit})" if unit else ""
    if arr.size and not np.all(np.isfinite(arr)):
        bad = arr[~np.isfinite(arr)].ravel()[0]
        raise ValueError(
            f"`{name}` must be finite{u}; got {bad!r}. Remove NaN/inf entries from the input."
        )
    if arr.size and np.any(arr < 0):
        bad = arr[arr < 0].ravel()[0]
        raise ValueError(
            f"`{name}` must be >= 0{u}; got {bad!r}. Amplitudes are magnitudes of a sinusoid; "
            "pass their absolute value."
        )
    if not allow_zero and arr.size and np.any(arr == 0):
        raise ValueError(f"`{name}` must be > 0{u}; got 0.")
    if arr.size and np.any((arr > 0) & (arr < tiny)):
        bad = arr[(arr > 0) & (arr < tiny)].ravel()[0]
        raise ValueError(
            f"`{name}` {bad!r}{u} is below the smallest normal float {tiny:.3g}: it has lost its "
            "precision, and so would every number computed from it; use 0 or a larger value."
        )
    return arr


def _refuse_bool(value, name: str, what: str, u: str) -> None:
    """Booleans are ints to Python, never physical numbers: ``replace(m=True)`` is a slip."""
    if isinstance(value, (bool, np.bool_)):
        raise ValueError(f"`{name}` must be {what}{u}; got the boolean {value!r}.")


def check_finite(value, name: str, unit: str = "") -> float:
    """Return ``value`` as float after checking that it is a finite number (not a boolean)."""
    u = f" ({unit})" if unit else ""
    _refuse_bool(value, name, "a number", u)
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"`{name}` must be a number{u}; got {value!r}.") from None
    if not math.isfinite(v):
        raise ValueError(f"`{name}` must be finite{u}; got {v!r}.")
    return v


def check_positive(value, name: str, unit: str = "", *, allow_inf: bool = False) -> float:
    """Return ``value`` as float after checking it is > 0 (and finite unless ``allow_inf``); not a boolean."""
    u = f" ({unit})" if unit else ""
    _refuse_bool(value, name, "a positive number", u)
    try:
        v = float(value)
    except (TypeError, ValueError):
        raise ValueError(f"`{name}` must be a positive number{u}; got {value!r}.") from None
    if math.isnan(v):
        raise ValueError(f"`{name}` must be a positive number{u}; got nan.")
    if math.isinf(v) and not (allow_inf and v > 0):
        hint = " (only +inf is allowed, meaning rigid)" if allow_inf else ""
        raise ValueError(f"`{name}` must be finite and > 0{u}{hint}; got {v!r}.")
    if v <= 0:
        raise ValueError(f"`{name}` must be > 0{u}; got {v!r}. Physical parameters are positive.")
    return v


def check_kwargs(kwargs: dict, func: str) -> None:
    """Raise ``TypeError`` for unknown keyword arguments instead of swallowing them."""
    if kwargs:
        names = ", ".join(sorted(kwargs))
        raise TypeError(f"{func}() got unexpected keyword argument(s): {names}")


def check_choice(name, registry, what: str, *, hint: str = "", exact: bool = False):
    """Return ``registry[name]`` after checking that ``name`` is one of its keys.

    The one check behind every registry of named choices (routes, methods,
    presets, profiles, describing functions...).

    Parameters
    ----------
    name : str
        The requested choice.
    registry : Mapping[str, object]
        The available choices by name.
    what : str
        What is being chosen, as the user names it (e.g. ``"method"``,
        ``"conicity_df"``, ``"preset"``): it starts the message.
    hint : str, optional
        Appended to the message (e.g. how to pass something not in the registry).
    exact : bool, default False
        Accept only the exact name.  By default a name that differs only in case is taken
        when that is unambiguous; names whose case means something (units: ``mm`` is not
        ``Mm``; keyword names) pass ``exact=True``.

    Raises
    ------
    ValueError
        ``"unknown <what> <name>; available: <names>"``, for a name that is not a
        key of ``registry`` (or not a string).

    Examples
    --------
    >>> check_choice("b", {"a": 1, "b": 2}, "route")
    2
    >>> check_choice("c", {"a": 1, "b": 2}, "route")
    Traceback (most recent call last):
    ...
    ValueError: unknown route 'c'; available: a, b
    """
    if isinstance(name, str) and name in registry:
        return registry[name]
    key = None if exact else match_name(name, registry)  # differing only in case, when unambiguous
    if key is not None:
        return registry[key]
    near = did_you_mean(name, registry)
    text = f"unknown {what} {name!r}{near}; available: {', '.join(map(str, registry))}"
    raise ValueError(text + (f" {hint}" if hint else ""))


def check_int(value, name: str, *, minimum: int = 1) -> int:
    """Return ``value`` as int after checking it is an integer (not a boolean) ``>= minimum``.

    Examples
    --------
    >>> check_int(3, "maxiter")
    3
    >>> check_int(0, "maxiter")
    Traceback (most recent call last):
    ...
    ValueError: `maxiter` must be an integer >= 1; got 0.
    """
    ok = isinstance(value, (int, np.integer)) and not isinstance(value, (bool, np.bool_))
    if not ok and isinstance(value, (float, np.floating)) and math.isfinite(value) and value == int(value):
        value, ok = int(value), True
    if not ok or value < minimum:
        raise ValueError(f"`{name}` must be an integer >= {minimum}; got {value!r}.")
    return int(value)

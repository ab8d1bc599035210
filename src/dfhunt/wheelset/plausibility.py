"""Values far outside a railway wheelset's physical range: warned of, never refused.

:mod:`dfhunt.wheelset.scales` refuses what no route can compute (a quantity that would
overflow); this module only *warns* when a value the routes compute with is far from any
real wheelset — the answer is then the model's arithmetic, not a prediction.  The limits
are generous (about twice what exists), so an unusual but real case never warns:

* speed: 300 m/s = 1080 km/h (the rail speed record is 574.8 km/h);
* conicity: 1 (a 45-degree contact slope; treads are 0.025 - 0.05 new, ~0.5 badly worn);
* friction coefficient: 1 (dry wheel-rail contact is 0.3 - 0.6).
"""

from __future__ import annotations

import warnings

import numpy as np

__all__ = ["PHYSICAL_LIMITS", "ImplausibleValueWarning", "warn_if_implausible"]

#: Largest physically meaningful value of each quantity (SI; conicity and mu dimensionless).
PHYSICAL_LIMITS = {"speed": 300.0, "conicity": 1.0, "mu": 1.0}


class ImplausibleValueWarning(UserWarning):
    """A value far outside a railway wheelset's physical range (computed anyway).

    ``quantity`` (``'speed'``, ``'conicity'`` or ``'mu'``) and ``argument`` (the name the
    message starts with, ``'<argument> = <value>'``) let a front end name its own option
    instead (the command line says ``--speed 1e9``)."""

    def __init__(self, message: str, quantity: str = "", argument: str = ""):
        super().__init__(message)
        self.quantity, self.argument = quantity, argument


def warn_if_implausible(params=None, *, speed=None, conicity=None, mu=None,
                        speed_name: str = "speed", conicity_name: str = "conicity") -> None:
    """Warn (:class:`ImplausibleValueWarning`, one line) of a value beyond :data:`PHYSICAL_LIMITS`.

    ``speed`` is in the length/time unit of ``params``; arrays are judged by their extreme.

    Examples
    --------
    >>> import warnings
    >>> from dfhunt.wheelset import get_preset
    >>> with warnings.catch_warnings(record=True) as w:
    ...     warnings.simplefilter("always")
    ...     warn_if_implausible(get_preset("garg-base"), speed=1e9, conicity=0.05)
    >>> print(w[0].message)  # doctest: +NORMALIZE_WHITESPACE
    speed = 1e+09 ft/s (1.1e+09 km/h) is far outside a railway wheelset's physical range
    (<= 300 m/s = 1080 km/h): the result is the model's arithmetic, not a prediction.
    """
    tail = "the result is the model's arithmetic, not a prediction."
    if speed is not None and params is not None:
        v = float(np.max(np.abs(np.asarray(speed, dtype=float))))
        si = params.units.to_si["length"] / params.units.to_si["time"]
        lim = PHYSICAL_LIMITS["speed"]
        if v * si > lim:
            u = f"{params.units.length}/{params.units.time}"
            _warn(f"{speed_name} = {v:.3g} {u} ({v * si * 3.6:.2g} km/h) is far outside a railway "
                  f"wheelset's physical range (<= {lim:g} m/s = {lim * 3.6:g} km/h): {tail}",
                  "speed", speed_name)
    if conicity is not None:
        a = float(np.max(np.abs(np.asarray(conicity, dtype=float))))
        if a > PHYSICAL_LIMITS["conicity"]:
            _warn(f"{conicity_name} = {a:g} is far outside a wheel's physical range (<= 1, a "
                  f"45-degree slope; treads are 0.025 - 0.5): {tail}", "conicity", conicity_name)
    if mu is not None and float(mu) > PHYSICAL_LIMITS["mu"]:
        _warn(f"friction coefficient mu = {float(mu):g} is far outside the wheel-rail range (<= 1; "
              f"dry contact is 0.3 - 0.6): {tail}", "mu", "friction coefficient mu")


def _warn(text: str, quantity: str, argument: str) -> None:
    warnings.warn(ImplausibleValueWarning(text, quantity, argument), stacklevel=4)

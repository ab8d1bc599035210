"""Saturation: ``y = clip(slope * x, lower, upper)`` (Gelb & Vander Velde, Sec. 2.3).

Closed form, with the unit-slope saturation function of Gelb & Vander Velde

.. math:: s(r) = \\frac{2}{\\pi}\\left(\\arcsin r + r\\sqrt{1-r^2}\\right)\\ (r<1),\\quad s(r) = 1\\ (r \\ge 1),

``N(A) = slope/2 * (s(d_u/A) + s(d_l/A))`` where ``d_u = upper/slope`` and
``d_l = -lower/slope`` are the input breakpoints (the odd part of an asymmetric
saturation is the mean of two symmetric ones).
"""

from __future__ import annotations

import numpy as np

from dfhunt._validation import check_finite, check_positive
from dfhunt.engine import Block

__all__ = ["Saturation", "saturation", "saturation_gain"]


def saturation_gain(amplitude, delta):
    """``s(delta/A)``: describing function of the unit-slope saturation at input ``delta`` (1).

    Vectorized; ``A <= delta`` gives 1.

    >>> float(saturation_gain(2.0, 1.0).round(12))
    0.608997781044
    """
    A = np.asarray(amplitude, dtype=float)
    with np.errstate(divide="ignore"):
        r = np.minimum(np.asarray(delta, dtype=float) / A, 1.0)
    return (2.0 / np.pi) * (np.arcsin(r) + r * np.sqrt(np.maximum(1.0 - r * r, 0.0)))


class Saturation(Block):
    """``y = clip(slope * x, lower, upper)``; see :func:`saturation`."""

    name = "saturation"

    def __init__(self, upper, lower=None, slope=1.0, *, units=None, name=None):
        super().__init__(name=name, units=units)
        self.upper = check_positive(upper, "upper", "output unit")
        self.lower = -self.upper if lower is None else check_finite(lower, "lower", "output unit")
        if not self.lower < 0:
            raise ValueError(
                f"`lower` must be < 0 (the saturation passes through the origin); got {self.lower!r}."
            )
        self.slope = check_positive(slope, "slope", "output/input")

    def _map(self, x):
        return np.clip(self.slope * x, self.lower, self.upper)

    def _breakpoints(self):
        return (self.upper / self.slope, -self.lower / self.slope)

    def _slope_at_origin(self):
        return self.slope

    def _describing_function(self, A, omega):
        du, dl = self._breakpoints()
        return 0.5 * self.slope * (saturation_gain(A, du) + saturation_gain(A, dl))


def saturation(upper, lower=None, slope=1.0, *, units=None):
    """Saturation block ``y = clip(slope * x, lower, upper)``.

    Parameters
    ----------
    upper : float
        Upper output limit (> 0, output unit).
    lower : float, optional
        Lower output limit (< 0, output unit); default ``-upper``.
    slope : float, default 1.0
        Gain in the linear range (output unit / input unit).
    units : mapping, optional
        ``{'input': ..., 'output': ...}``.

    Returns
    -------
    Saturation
        Closed-form describing function; breakpoints ``upper/slope`` and ``-lower/slope``.

    Examples
    --------
    >>> sat = saturation(1.0)
    >>> sat.describing_function([0.5, 2.0]).real.round(9).tolist()
    [1.0, 0.608997781]
    """
    return Saturation(upper, lower, slope, units=units)

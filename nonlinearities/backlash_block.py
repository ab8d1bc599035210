"""Friction-dominated backlash (play operator) of total width ``b`` (Gelb & Vander Velde #48).

The output (the driven member's position) stays put until the input has moved
``b/2`` away from it, then follows at that distance:
``y_k = clip(y_{k-1}, x_k - b/2, x_k + b/2)``, the convention of python-control's
``friction_backlash_nonlinearity(b)``.  Closed form, for ``A > b/2``
(``N = 0`` below: the output never moves):

.. math:: \\mathrm{Re}\\,N = \\tfrac12\\bigl(1 + s(1 - b/A)\\bigr),\\quad
          \\mathrm{Im}\\,N = -\\frac{1}{\\pi}\\left(\\frac{2b}{A} - \\frac{b^2}{A^2}\\right),

with ``s(u) = (2/pi)(arcsin u + u sqrt(1 - u^2))``.
"""

from __future__ import annotations

import numpy as np

from dfhunt._validation import check_positive
from dfhunt.engine import Block

__all__ = ["Backlash", "backlash"]


class Backlash(Block):
    """Play operator of total width ``width``; see :func:`backlash`."""

    name = "backlash"
    memory = True

    def __init__(self, width, *, units=None, name=None):
        super().__init__(name=name, units=units)
        self.width = check_positive(width, "width", "input unit")

    def _initial_state(self, x0):
        return np.zeros(np.shape(x0))

    def _step(self, x, y):
        half = 0.5 * self.width
        y = np.clip(y, x - half, x + half)
        return y, y

    def _cycle_breakpoints(self, A, omega):
        with np.errstate(invalid="ignore", divide="ignore"):
            u = np.arcsin(np.clip(1.0 - self.width / A, -1.0, 1.0))
        moving = A > 0.5 * self.width
        t1 = np.where(moving, np.pi - u, np.nan)
        t2 = np.where(moving, 2 * np.pi - u, np.nan)
        return np.stack([t1, t2], axis=-1)

    def _slope_at_origin(self):
        return 0.0

    def _describing_function(self, A, omega):
        b = self.width
        moving = A > 0.5 * b
        Am = np.where(moving, A, 1.0)
        u = np.clip(1.0 - b / Am, -1.0, 1.0)
        s = (2 / np.pi) * (np.arcsin(u) + u * np.sqrt(1.0 - u * u))
        re = 0.5 * (1.0 + s)
        im = -(2 * b / Am - (b / Am) ** 2) / np.pi
        return np.where(moving, re + 1j * im, 0.0)


def backlash(width, *, units=None):
    """Backlash block of total width ``width`` (input unit), as python-control's friction backlash.

    Examples
    --------
    >>> bl = backlash(1.0)
    >>> bl([0.0, 0.4, 1.0, 0.8, 0.0])      # a waveform: the last axis is time
    array([0. , 0. , 0.5, 0.5, 0.5])
    """
    return Backlash(width, units=units)

"""Relay with optional dead zone and hysteresis (Gelb & Vander Velde; python-control's relay).

Output levels ``-b, 0, +b``.  With dead zone ``d`` and hysteresis (switching
half-width) ``h``: the output switches to ``+b`` when ``x`` rises above ``d + h``,
back to 0 when ``x`` falls below ``d - h`` (only if ``d > 0``), and symmetrically
for negative inputs.  ``d = 0, h > 0`` is python-control's
``relay_hysteresis_nonlinearity(b, h)`` (two levels, switching at ``+-h``);
``h = 0`` is a static map (``b sign(x)`` outside the dead zone).

Closed form, for ``A > d + h`` (otherwise the relay never switches and ``N = 0``):

.. math:: N(A) = \\frac{2b}{\\pi A}\\left(\\sqrt{1 - \\frac{(d+h)^2}{A^2}}
          + \\sqrt{1 - \\frac{(d-h)^2}{A^2}}\\right) - j\\,\\frac{4 b h}{\\pi A^2},

from the output being ``+b`` between the switching angles
``theta_on = arcsin((d+h)/A)`` and ``theta_off = pi - arcsin((d-h)/A)``.
"""

from __future__ import annotations

import math

import numpy as np

from dfhunt._validation import check_positive
from dfhunt.engine import Block

__all__ = ["Relay", "relay"]


def _check_nonneg(v, name):
    try:
        f = float(v)
    except (TypeError, ValueError):
        raise ValueError(f"`{name}` must be a number >= 0 (input unit); got {v!r}.") from None
    if not (math.isfinite(f) and f >= 0):
        raise ValueError(f"`{name}` must be finite and >= 0 (input unit); got {f!r}.")
    return f


class Relay(Block):
    """Relay with dead zone and hysteresis; see :func:`relay`."""

    name = "relay"

    def __init__(self, output, hysteresis=0.0, dead_zone=0.0, *, units=None, name=None):
        super().__init__(name=name, units=units)
        self.output = check_positive(output, "output", "output unit")
        self.hysteresis = _check_nonneg(hysteresis, "hysteresis")
        self.dead_zone = _check_nonneg(dead_zone, "dead_zone")
        self.memory = self.hysteresis > 0

    @property
    def switch_on(self) -> float:
        """Input level at which the output switches on (input unit)."""
        return self.dead_zone + self.hysteresis

    # static map (h = 0)
    def _map(self, x):
        return self.output * np.sign(x) * (np.abs(x) > self.dead_zone)

    def _breakpoints(self):
        return (self.dead_zone,)

    # memory (h > 0): the state is the output level in {-1, 0, 1}
    def _initial_state(self, x0):
        start = -1.0 if self.dead_zone == 0 else 0.0  # python-control starts on the lower branch
        return np.full(np.shape(x0), start)

    def _step(self, x, s):
        on, off = self.switch_on, self.dead_zone - self.hysteresis
        new = s
        if self.dead_zone > 0:
            new = np.where((s == 1.0) & (x < off), 0.0, new)
            new = np.where((s == -1.0) & (x > -off), 0.0, new)
        new = np.where(x > on, 1.0, new)
        new = np.where(x < -on, -1.0, new)
        return self.output * new, new

    def _cycle_breakpoints(self, A, omega):
        on, off = self.switch_on, self.dead_zone - self.hysteresis
        with np.errstate(invalid="ignore", divide="ignore"):
            t_on = np.where(A > on, np.arcsin(np.minimum(on / A, 1.0)), np.nan)
            t_off = np.where(A > on, np.pi - np.arcsin(np.clip(off / A, -1.0, 1.0)), np.nan)
        return np.stack([t_on, t_off, t_on + np.pi, t_off + np.pi], axis=-1)

    def _slope_at_origin(self):
        return math.inf if self.switch_on == 0 else 0.0

    def _describing_function(self, A, omega):
        b, d, h = self.output, self.dead_zone, self.hysteresis
        on = A > d + h
        Ao = np.where(on, A, 1.0)
        re = (2 * b / (np.pi * Ao)) * (np.sqrt(np.maximum(1 - ((d + h) / Ao) ** 2, 0.0))
                                       + np.sqrt(np.maximum(1 - ((d - h) / Ao) ** 2, 0.0)))
        im = -4 * b * h / (np.pi * Ao**2)
        return np.where(on, re + 1j * im, 0.0)


def relay(output, hysteresis=0.0, dead_zone=0.0, *, units=None):
    """Relay block with output ``+-output``, optional hysteresis and dead zone.

    Parameters
    ----------
    output : float
        Output level ``b`` (> 0, output unit).
    hysteresis : float, default 0
        Switching half-width ``h`` (input unit), as python-control's
        ``relay_hysteresis_nonlinearity(b, c=h)``.  ``h > 0`` makes a memory block.
    dead_zone : float, default 0
        Dead-zone half-width ``d`` (input unit): the output switches on at
        ``d + h`` and off at ``d - h``.
    units : mapping, optional

    Examples
    --------
    >>> r = relay(1.0, hysteresis=0.5)
    >>> r.memory
    True
    >>> complex(r.describing_function(1.0)).imag == -2 / np.pi
    True
    """
    return Relay(output, hysteresis, dead_zone, units=units)

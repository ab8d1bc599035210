"""Damper with a relief valve: ``F = clip(c * xdot, -F_r, F_r)`` (frequency-dependent block).

A hydraulic (e.g. yaw) damper is viscous, ``F = c xdot``, until its relief valve
opens at ``F_r``.  For ``x = A sin(omega t)`` the rate is ``A omega cos``, so the
force is a saturated cosine and its fundamental is in quadrature with ``x``:

.. math:: N(A, \\omega) = j\\, c\\,\\omega\\; s\\!\\left(\\frac{F_r}{c A \\omega}\\right),

with the unit-saturation function ``s`` of
:func:`~dfhunt.nonlinearities.saturation_block.saturation_gain` (``s = 1`` while the
valve stays shut, ``c A omega <= F_r``).
"""

from __future__ import annotations

import math

import numpy as np

from dfhunt._validation import check_positive
from dfhunt.engine import Block

from .saturation_block import saturation_gain

__all__ = ["ReliefDamper", "relief_damper"]


class ReliefDamper(Block):
    """``F = clip(c xdot, -F_r, F_r)``; see :func:`relief_damper`."""

    name = "relief_damper"
    frequency_dependent = True

    def __init__(self, damping, relief_force=math.inf, *, units=None, name=None):
        super().__init__(name=name, units=units)
        self.damping = check_positive(damping, "damping", "force*s/length")
        self.relief_force = check_positive(relief_force, "relief_force", "force", allow_inf=True)

    def _map_rate(self, x, xdot):
        return np.clip(self.damping * xdot, -self.relief_force, self.relief_force)

    def _cycle_breakpoints(self, A, omega):
        # the valve opens/closes where c A omega |cos| = F_r
        with np.errstate(divide="ignore", invalid="ignore"):
            r = self.relief_force / (self.damping * A * omega)
        u = np.where(r < 1.0, np.arccos(np.minimum(r, 1.0)), np.nan)
        return np.stack([u, np.pi - u, np.pi + u, 2 * np.pi - u], axis=-1)

    def _slope_at_origin(self):
        return math.nan  # depends on omega, see _small_amplitude_limit

    def _small_amplitude_limit(self, omega):
        return 1j * self.damping * np.asarray(omega, dtype=float)  # valve shut: a linear damper

    def _describing_function(self, A, omega):
        c = self.damping
        return 1j * c * omega * saturation_gain(c * A * omega, self.relief_force)


def relief_damper(damping, relief_force=math.inf, *, units=None):
    """Viscous damper with a relief valve (frequency-dependent block).

    Parameters
    ----------
    damping : float
        Viscous coefficient ``c`` (> 0, force * s / length).
    relief_force : float, default inf
        Force at which the relief valve opens (> 0, force); inf: a linear damper.
    units : mapping, optional

    Examples
    --------
    >>> d = relief_damper(2.0, relief_force=1.0)
    >>> complex(d.describing_function(0.1, omega=1.0))     # valve shut: j c omega
    2j
    >>> abs(complex(d.describing_function(1.0, omega=1.0)) - 2j * 0.60899778104423) < 1e-12
    True
    """
    return ReliefDamper(damping, relief_force, units=units)

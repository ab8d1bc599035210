"""Dead zone: ``y = slope * (x - d sign x)`` for ``|x| > d``, else 0 (Gelb & Vander Velde).

Closed form: ``N(A) = slope * (1 - s(d/A))`` with the saturation function
:func:`~dfhunt.nonlinearities.saturation_block.saturation_gain` (a dead zone is the
identity minus a saturation), and ``N = 0`` for ``A <= d``.
"""

from __future__ import annotations

import numpy as np

from dfhunt._validation import check_positive
from dfhunt.engine import Block

from .saturation_block import saturation_gain

__all__ = ["DeadZone", "dead_zone"]


class DeadZone(Block):
    """``y = slope * (x - d sign x)`` for ``|x| > d`` else 0; see :func:`dead_zone`."""

    name = "dead_zone"

    def __init__(self, half_width, slope=1.0, *, units=None, name=None):
        super().__init__(name=name, units=units)
        self.half_width = check_positive(half_width, "half_width", "input unit")
        self.slope = check_positive(slope, "slope", "output/input")

    def _map(self, x):
        d = self.half_width
        return self.slope * (x - np.clip(x, -d, d))

    def derivative(self, x):
        """Slope ``dy/dx`` of the map (output/input): ``slope`` for ``|x| > d``, else 0 (the
        kink itself counted inside the band)."""
        x = np.asarray(x, dtype=float)
        return np.where(np.abs(x) > self.half_width, self.slope, 0.0)

    def _breakpoints(self):
        return (self.half_width,)

    def _slope_at_origin(self):
        return 0.0

    def _describing_function(self, A, omega):
        return self.slope * (1.0 - saturation_gain(A, self.half_width))


def dead_zone(half_width, slope=1.0, *, units=None):
    """Dead-zone block.

    Parameters
    ----------
    half_width : float
        Half-width ``d`` of the dead band (> 0, input unit).
    slope : float, default 1.0
        Gain outside the dead band (output unit / input unit).
    units : mapping, optional

    Examples
    --------
    >>> dz = dead_zone(1.0)
    >>> dz.describing_function([0.5, 2.0]).real.round(9).tolist()
    [0.0, 0.391002219]
    """
    return DeadZone(half_width, slope, units=units)

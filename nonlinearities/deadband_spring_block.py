"""Flange contact spring with a clearance (deadband), optionally in series with the track.

The contact force is 0 while ``|y| <= clearance`` and
``k_eff (|y| - clearance) sign(y)`` beyond, with ``k_eff = k k_s / (k + k_s)``
the flange stiffness ``k`` in series with a lateral track stiffness ``k_s``
(``k_s = inf``: rigid track).  It is a dead zone of slope ``k_eff``, so its
describing function is the dead-zone closed form (report Section 2, the flange
deadband of Appendix B, errata item 12).
"""

from __future__ import annotations

import math

from dfhunt._validation import check_positive

from .dead_zone_block import DeadZone

__all__ = ["DeadbandSpring", "deadband_spring"]


class DeadbandSpring(DeadZone):
    """Flange contact force with clearance; see :func:`deadband_spring`."""

    name = "deadband_spring"

    def __init__(self, clearance, stiffness, series_stiffness=math.inf, *, units=None, name=None):
        k = check_positive(stiffness, "stiffness", "force/length")
        ks = check_positive(series_stiffness, "series_stiffness", "force/length", allow_inf=True)
        self.clearance = check_positive(clearance, "clearance", "length")
        self.stiffness = k
        self.series_stiffness = ks
        k_eff = k if math.isinf(ks) else k * ks / (k + ks)
        super().__init__(self.clearance, k_eff, units=units, name=name)

    @property
    def effective_stiffness(self) -> float:
        """``k k_s / (k + k_s)`` (force/length)."""
        return self.slope


def deadband_spring(clearance, stiffness, series_stiffness=math.inf, *, units=None):
    """Flange contact spring: 0 for ``|y| <= clearance``, ``k_eff (|y| - clearance) sign(y)`` beyond.

    Parameters
    ----------
    clearance : float
        Flange clearance (> 0, length unit, e.g. ft).
    stiffness : float
        Flange contact stiffness ``k`` (> 0, force/length, e.g. lbf/ft).
    series_stiffness : float, default inf
        Lateral track stiffness ``k_s`` in series with the flange (force/length);
        ``inf`` is a rigid track.
    units : mapping, optional
        e.g. ``{'input': 'ft', 'output': 'lbf'}``.

    Examples
    --------
    >>> fl = deadband_spring(0.02, 1e6, series_stiffness=1e6)
    >>> fl.effective_stiffness
    500000.0
    >>> float(fl.describing_function(0.01).real)
    0.0
    """
    return DeadbandSpring(clearance, stiffness, series_stiffness, units=units)

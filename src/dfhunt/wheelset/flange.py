"""Flange contact: the wheelset's second isolated nonlinearity (design card; report Appendix B).

Large hunting amplitudes bring a flange against the rail.  Law & Brand (the
report's Appendix B comparison) model it as a deadband spring: no force while
``|y| <= delta`` (the flange clearance), a lateral flange/rail stiffness ``k_f``
beyond, optionally in series with a lateral track stiffness ``k_t``:

.. math:: F_f(y) = k_\\mathrm{eff}\\,(|y| - \\delta)\\,\\mathrm{sign}(y),\\ |y| > \\delta,
          \\qquad k_\\mathrm{eff} = \\frac{k_f k_t}{k_f + k_t}.

Its describing function (the dead-zone closed form) adds to the lateral
stiffness in every route: the closed form
(``w_g^2 = (k_y + K_g* + K_f*)/m``), the multi-block harmonic balance, the
Nyquist route, the time-domain equations and the exact periodic orbits — all
of which take it through their ``lateral_blocks`` argument.
"""

from __future__ import annotations

import math

from .parameters import WheelsetParameters

__all__ = ["flange_contact"]


def flange_contact(clearance: float, stiffness: float, series_stiffness: float = math.inf, *,
                   params: WheelsetParameters | None = None):
    """The flange deadband spring as a dfhunt block, in the units of ``params``.

    Parameters
    ----------
    clearance : float
        Flange clearance ``delta`` (length: ft for the report's presets), > 0.
    stiffness : float
        Flange/rail lateral contact stiffness ``k_f`` (force/length: lbf/ft), > 0.
    series_stiffness : float, default inf
        Lateral track stiffness in series with the flange (force/length); ``inf``: rigid.
    params : WheelsetParameters, optional
        Only used to label the block's units (default: the report's ft and lbf).

    Returns
    -------
    dfhunt.nonlinearities.DeadbandSpring
        Vectorized map ``y -> F_f(y)``; ``describing_function(Y)`` is ``K_f*(Y)``.

    Examples
    --------
    >>> fl = flange_contact(0.03, 2e5)
    >>> round(float(fl(0.05)), 9), float(fl.describing_function(0.02).real)
    (4000.0, 0.0)
    """
    from dfhunt.nonlinearities import deadband_spring

    if params is not None:
        units = {"input": params.units.length, "output": params.units.force}
    else:
        units = {"input": "ft", "output": "lbf"}
    return deadband_spring(clearance, stiffness, series_stiffness, units=units)

"""Stability of the quasi-linear wheelset without a speed search: the spectral abscissa and
the Routh-Hurwitz (Lienard-Chipart) sign test on its characteristic quartic, vectorized.

:func:`hurwitz_stable` is the sign test behind the Routh-Hurwitz route of
:func:`dfhunt.wheelset.linear.linear_stability` and the speed brackets of the
harmonic-balance and Nyquist routes; :func:`hurwitz_margin` is a continuous function with
its sign for refining a stability boundary.
"""

from __future__ import annotations

import numpy as np

from ..parameters import WheelsetParameters
from ..plant import Wheelset

__all__ = ["spectral_abscissa", "hurwitz_stable", "hurwitz_margin", "hurwitz_frequency",
           "characteristic_coefficients"]


def spectral_abscissa(params: WheelsetParameters, speed, conicity, lateral_stiffness=0.0,
                      yaw_stiffness=0.0):
    """Largest real part of the eigenvalues of the quasi-linear state matrix (1/s), vectorized."""
    A = Wheelset(params).state_matrix(speed, conicity, lateral_stiffness, yaw_stiffness)
    return np.max(np.linalg.eigvals(A).real, axis=-1)


def characteristic_coefficients(params: WheelsetParameters, speed, conicity, lateral_stiffness=0.0,
                                yaw_stiffness=0.0):
    """Coefficients ``(a3, a2, a1, a0)`` of the quasi-linear model's monic characteristic quartic."""
    return Wheelset(params).characteristic_coefficients(speed, conicity, lateral_stiffness,
                                                        yaw_stiffness)


def hurwitz_stable(params: WheelsetParameters, speed, conicity, lateral_stiffness=0.0,
                   yaw_stiffness=0.0) -> np.ndarray:
    """True where every eigenvalue of the quasi-linear model has a negative real part (vectorized).

    The Lienard-Chipart test on ``s^4 + a3 s^3 + a2 s^2 + a1 s + a0``
    (:meth:`Wheelset.characteristic_coefficients`): every ``a_i > 0`` and
    ``H3 = a3 a2 a1 - a1^2 - a3^2 a0 > 0``.  The same flags as
    ``spectral_abscissa(...) < 0``, at a hundredth of the cost (no eigenvalues).

    Parameters
    ----------
    params : WheelsetParameters
    speed : array_like
        Forward speed (length/s), > 0.
    conicity, lateral_stiffness, yaw_stiffness : array_like
        As in :func:`spectral_abscissa`; everything broadcasts.

    Returns
    -------
    ndarray of bool
    """
    return hurwitz_margin(params, speed, conicity, lateral_stiffness, yaw_stiffness) > 0


def hurwitz_margin(params: WheelsetParameters, speed, conicity, lateral_stiffness=0.0,
                   yaw_stiffness=0.0) -> np.ndarray:
    """A continuous function of the speed, > 0 exactly where the quasi-linear model is stable.

    ``H3`` where every coefficient is positive, else the smallest coefficient (<= 0):
    its zero in speed is the stability boundary (``H3 = 0``: a complex pair crosses,
    a Hopf point; ``a0 = 0``: a real eigenvalue crosses, a divergence).  Units mix
    between the two branches; only the sign and the zero matter.
    """
    a3, a2, a1, a0 = characteristic_coefficients(params, speed, conicity, lateral_stiffness, yaw_stiffness)
    h3 = a3 * a2 * a1 - a1 * a1 - a3 * a3 * a0
    low = np.minimum(np.minimum(a3, a2), np.minimum(a1, a0))
    return np.where(low > 0, h3, low)


def hurwitz_frequency(params: WheelsetParameters, speed, conicity, lateral_stiffness=0.0,
                      yaw_stiffness=0.0) -> np.ndarray:
    """``sqrt(a1/a3)`` (rad/s): the frequency of the imaginary pair on a Hopf boundary ``H3 = 0``.

    0 where a coefficient is <= 0 (beyond such a boundary a real eigenvalue is unstable:
    no oscillation), so that it can stand in for ``|Im|`` of the critical eigenvalue.
    """
    a3, a2, a1, a0 = characteristic_coefficients(params, speed, conicity, lateral_stiffness, yaw_stiffness)
    low = np.minimum(np.minimum(a3, a2), np.minimum(a1, a0))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(low > 0, np.sqrt(np.abs(a1 / a3)), 0.0)

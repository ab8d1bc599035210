"""The report's describing functions of the profile nonlinearities (Section 4).

For a sinusoidal lateral motion ``y = Y sin(theta)`` the report replaces each
profile nonlinearity by an amplitude-dependent gain.  With the cycle means of
powers of the sine,

.. math:: M_j = \\langle \\sin^j \\theta \\rangle = \\binom{j}{j/2} 2^{-j}\\ (j\\ \\text{even}),\\quad 0\\ (j\\ \\text{odd}),

the three describing functions are polynomials in ``Y^2`` whose factors are
exact rationals, generated here for any degree:

``K_g*`` — lateral gravitational stiffness, the true first-harmonic
    (sinusoidal-input) describing function of ``F_g(y)``: the term
    ``c y^(2k-1)`` contributes ``c * 2 M_{2k} * Y^(2k-2)``, factors
    1, 3/4, 5/8, 35/64, ... (errata item 4).  Optionally in series with a track
    stiffness ``k_track``: ``K_g <- K_g k_t / (K_g + k_t)`` (errata item 7).
``K_a*`` — yaw gravitational stiffness, the cycle mean of the even function
    ``K_a(y) = (W l/2)(g'(y) + g'(-y))``: factors ``M_{n-1}`` = 1, 1/2, 3/8,
    15/48, ... (errata item 6).
``alpha_e*`` — effective conicity, by one of the registered conicity describing
    functions (:data:`CONICITY_DFS`, defined with the conicity block in
    :mod:`dfhunt.nonlinearities.profile_terms`; errata item 5), chosen by ``conicity_df=``:

    * ``"report"`` (the default): the report's factors ``M_{n-1}`` (1/2, 3/8, 15/48, ...),
      i.e. the cycle mean of the secant conicity ``Delta_r(y) / (2y)``;
    * ``"sidf"``: the true first-harmonic describing function of ``Delta_r/2``,
      factors ``2 M_{n+1}`` (3/4, 5/8, 35/64, ...);
    * or a user's :class:`ConicityDF`.

The profile classes (:mod:`.profile`) evaluate their describing functions here;
this module does not depend on them.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from numpy.polynomial import polynomial as P

from dfhunt.nonlinearities.profile_terms import (
    CONICITY_DFS,
    DEFAULT_CONICITY_DF,
    ConicityDF,
    effective_conicity,
    get_conicity_df,
    sidf_power_factor,
    sine_power_mean,
)

from .._validation import as_amplitudes

__all__ = [
    "CONICITY_DFS",
    "CONICITY_DF_VARIANTS",
    "DEFAULT_CONICITY_DF",
    "ConicityDF",
    "get_conicity_df",
    "effective_conicity",
    "sine_power_mean",
    "sidf_power_factor",
    "conicity_factors",
    "polynomial_conicity_df",
    "gravitational_stiffness_df",
    "yaw_gravitational_stiffness_df",
    "series_stiffness",
]

#: Names of the registered conicity describing functions (the keys of :data:`CONICITY_DFS`),
#: in the order the report's outputs list them.
CONICITY_DF_VARIANTS = tuple(CONICITY_DFS)


def conicity_factors(conicity_df, degree: int) -> list[Fraction]:
    """Factors multiplying ``a_n Y^(n-1)`` in ``alpha_e*`` for ``n = 0..degree``.

    ``conicity_df`` is a registered name or a :class:`ConicityDF` (:func:`get_conicity_df`).

    >>> [str(f) for f in conicity_factors("report", 5)]
    ['0', '1', '0', '1/2', '0', '3/8']
    >>> [str(f) for f in conicity_factors("sidf", 5)]
    ['0', '1', '0', '3/4', '0', '5/8']
    """
    return get_conicity_df(conicity_df).factors(degree)


def _poly_in_y2(weights, Y):
    """``sum_k w_k Y^(2k)`` (vectorized; numpy's Horner rule in ``Y^2``)."""
    return np.asarray(P.polyval(np.square(Y), list(weights) or [0.0]), dtype=float)


def polynomial_conicity_df(profile, amplitude, conicity_df=DEFAULT_CONICITY_DF):
    """Effective conicity describing function ``alpha_e*(Y)`` of a polynomial profile (1).

    Parameters
    ----------
    profile : PolynomialProfile
        Any object with polynomial ``coefficients`` and a ``length_unit``.
    amplitude : array_like
        Lateral amplitude ``Y`` (profile length unit), any shape, >= 0.
    conicity_df : str or ConicityDF, default ``'report'``
        See the module docstring and errata item 5 (:func:`get_conicity_df`).

    Returns
    -------
    ndarray
        Same shape as ``amplitude``.  No validity check is made here; callers
        flag amplitudes beyond :attr:`PolynomialProfile.max_amplitude`.

    Examples
    --------
    >>> from dfhunt.wheelset.profile import PolynomialProfile
    >>> p = PolynomialProfile((0.0, 0.05, 0.0, 2.0))
    >>> (round(float(polynomial_conicity_df(p, 0.1, "report")), 12),
    ...  round(float(polynomial_conicity_df(p, 0.1, "sidf")), 12))
    (0.06, 0.065)
    """
    df = get_conicity_df(conicity_df)
    Y = as_amplitudes(amplitude, "amplitude", profile.length_unit)
    return df.from_coefficients(profile.coefficients, Y)


#: The former name of :func:`polynomial_conicity_df` (its parameter ``conicity_df`` shadowed it);
#: importable so that old code keeps working, not in ``__all__``.
conicity_df = polynomial_conicity_df


def series_stiffness(k, k_series):
    """Series combination ``k k_s / (k + k_s)``; ``k_series = inf`` returns ``k`` unchanged.

    This is the Appendix C program's ``AGS = KGS*1E6/(KGS+1E6)`` (errata item 7).
    """
    k = np.asarray(k, dtype=float)
    if math.isinf(k_series):
        return k
    return k * k_series / (k + k_series)


def gravitational_stiffness_df(profile, amplitude, W: float, l: float,
                               k_track: float = math.inf):
    """Lateral gravitational stiffness describing function ``K_g*(Y)`` (force/length).

    The first-harmonic describing function of ``F_g(y)``, optionally in series
    with a lateral track stiffness ``k_track``.

    >>> from dfhunt.wheelset.profile import PolynomialProfile
    >>> cone = PolynomialProfile.cone(0.05)
    >>> float(gravitational_stiffness_df(cone, 0.05, W=100.0, l=2.5))
    4.0
    """
    Y = as_amplitudes(amplitude, "amplitude", profile.length_unit)
    c = profile.gravitational_force_coefficients(W, l)  # odd powers of y
    weights = [c[n] * float(sidf_power_factor(n)) for n in range(1, len(c), 2)]
    return series_stiffness(_poly_in_y2(weights, Y), k_track)


def yaw_gravitational_stiffness_df(profile, amplitude, W: float, l: float):
    """Yaw gravitational stiffness describing function ``K_a*(Y)`` (force x length / rad).

    The cycle mean of ``K_a(y) = (W l/2)(g'(y)+g'(-y)) = W l sum_odd n a_n y^(n-1)``.

    >>> from dfhunt.wheelset.profile import PolynomialProfile
    >>> cone = PolynomialProfile.cone(0.05)
    >>> float(yaw_gravitational_stiffness_df(cone, 0.1, W=100.0, l=2.5))
    12.5
    """
    Y = as_amplitudes(amplitude, "amplitude", profile.length_unit)
    a = profile.coefficients
    weights = [W * l * n * a[n] * float(sine_power_mean(n - 1)) for n in range(1, len(a), 2)]
    return _poly_in_y2(weights, Y)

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
``alpha_e*`` — effective conicity, in two variants (errata item 5):

    * ``"report"``: the report's factors ``M_{n-1}`` (1/2, 3/8, 15/48, ...), i.e.
      the cycle mean of the secant conicity ``Delta_r(y) / (2y)``;
    * ``"sidf"``: the true first-harmonic describing function of ``Delta_r/2``,
      factors ``2 M_{n+1}`` (3/4, 5/8, 35/64, ...).
"""

from __future__ import annotations

import math
from fractions import Fraction
from functools import lru_cache

import numpy as np

from .._validation import as_amplitudes
from .profile import PolynomialProfile

__all__ = [
    "CONICITY_DF_VARIANTS",
    "sine_power_mean",
    "sidf_power_factor",
    "conicity_factors",
    "conicity_df",
    "gravitational_stiffness_df",
    "yaw_gravitational_stiffness_df",
    "series_stiffness",
]

#: Names accepted by ``conicity_df=``.
CONICITY_DF_VARIANTS = ("report", "sidf")


@lru_cache(maxsize=None)
def sine_power_mean(j: int) -> Fraction:
    """Cycle mean of ``sin(theta)^j`` as an exact fraction.

    >>> [str(sine_power_mean(j)) for j in range(0, 7)]
    ['1', '0', '1/2', '0', '3/8', '0', '5/16']
    """
    if j < 0:
        raise ValueError(f"`j` must be >= 0; got {j}")
    if j % 2:
        return Fraction(0)
    return Fraction(math.comb(j, j // 2), 2**j)


def sidf_power_factor(n: int) -> Fraction:
    """First-harmonic describing-function factor of ``x^n``: ``N(A) = factor * A^(n-1)``.

    Zero for even ``n`` (an even map has no fundamental).

    >>> [str(sidf_power_factor(n)) for n in (1, 3, 5, 7)]
    ['1', '3/4', '5/8', '35/64']
    """
    if n < 1:
        raise ValueError(f"`n` must be >= 1; got {n}")
    return 2 * sine_power_mean(n + 1)


def conicity_factors(variant: str, degree: int) -> list[Fraction]:
    """Factors multiplying ``a_n Y^(n-1)`` in ``alpha_e*`` for ``n = 0..degree``.

    >>> [str(f) for f in conicity_factors("report", 5)]
    ['0', '1', '0', '1/2', '0', '3/8']
    >>> [str(f) for f in conicity_factors("sidf", 5)]
    ['0', '1', '0', '3/4', '0', '5/8']
    """
    _check_variant(variant)
    out = [Fraction(0)]
    for n in range(1, degree + 1):
        if n % 2 == 0:
            out.append(Fraction(0))
        elif variant == "report":
            out.append(sine_power_mean(n - 1))
        else:
            out.append(sidf_power_factor(n))
    return out


def _check_variant(variant):
    if variant not in CONICITY_DF_VARIANTS:
        raise ValueError(
            f"`conicity_df` must be one of {CONICITY_DF_VARIANTS}; got {variant!r}. "
            "'report' reproduces the report's cycle-mean factors, 'sidf' is the true "
            "first-harmonic describing function of Delta_r/2."
        )


def _poly_in_y2(weights, Y):
    """Evaluate sum_k w_k Y^(2k) by Horner's rule in Y^2 (vectorized)."""
    Y2 = np.square(Y)
    acc = np.zeros_like(Y2)
    for w in reversed(weights):
        acc = acc * Y2 + w
    return acc


def conicity_df(profile: PolynomialProfile, amplitude, variant: str = "report"):
    """Effective conicity describing function ``alpha_e*(Y)`` (dimensionless).

    Parameters
    ----------
    profile : PolynomialProfile
    amplitude : array_like
        Lateral amplitude ``Y`` (profile length unit), any shape, >= 0.
    variant : {'report', 'sidf'}
        See the module docstring and errata item 5.

    Returns
    -------
    ndarray
        Same shape as ``amplitude``.  No validity check is made here; callers
        flag amplitudes beyond :attr:`PolynomialProfile.max_amplitude`.

    Examples
    --------
    >>> p = PolynomialProfile((0.0, 0.05, 0.0, 2.0))
    >>> round(float(conicity_df(p, 0.1, "report")), 12), round(float(conicity_df(p, 0.1, "sidf")), 12)
    (0.06, 0.065)
    """
    Y = as_amplitudes(amplitude, "amplitude", profile.length_unit)
    a = profile.coefficients
    f = conicity_factors(variant, len(a) - 1)
    weights = [a[n] * float(f[n]) for n in range(1, len(a), 2)]
    return _poly_in_y2(weights, Y)


def series_stiffness(k, k_series):
    """Series combination ``k k_s / (k + k_s)``; ``k_series = inf`` returns ``k`` unchanged.

    This is the Appendix C program's ``AGS = KGS*1E6/(KGS+1E6)`` (errata item 7).
    """
    k = np.asarray(k, dtype=float)
    if math.isinf(k_series):
        return k
    return k * k_series / (k + k_series)


def gravitational_stiffness_df(profile: PolynomialProfile, amplitude, W: float, l: float,
                               k_track: float = math.inf):
    """Lateral gravitational stiffness describing function ``K_g*(Y)`` (force/length).

    The first-harmonic describing function of ``F_g(y)``, optionally in series
    with a lateral track stiffness ``k_track``.

    >>> cone = PolynomialProfile.cone(0.05)
    >>> float(gravitational_stiffness_df(cone, 0.05, W=100.0, l=2.5))
    4.0
    """
    Y = as_amplitudes(amplitude, "amplitude", profile.length_unit)
    c = profile.gravitational_force_coefficients(W, l)  # odd powers of y
    weights = [c[n] * float(sidf_power_factor(n)) for n in range(1, len(c), 2)]
    return series_stiffness(_poly_in_y2(weights, Y), k_track)


def yaw_gravitational_stiffness_df(profile: PolynomialProfile, amplitude, W: float, l: float):
    """Yaw gravitational stiffness describing function ``K_a*(Y)`` (force x length / rad).

    The cycle mean of ``K_a(y) = (W l/2)(g'(y)+g'(-y)) = W l sum_odd n a_n y^(n-1)``.

    >>> cone = PolynomialProfile.cone(0.05)
    >>> float(yaw_gravitational_stiffness_df(cone, 0.1, W=100.0, l=2.5))
    12.5
    """
    Y = as_amplitudes(amplitude, "amplitude", profile.length_unit)
    a = profile.coefficients
    weights = [W * l * n * a[n] * float(sine_power_mean(n - 1)) for n in range(1, len(a), 2)]
    return _poly_in_y2(weights, Y)

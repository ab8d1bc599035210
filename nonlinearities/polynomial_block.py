"""Polynomial map ``y = sum_n c_n x^n``.

Closed form: the odd power ``x^n`` has the describing function
``2 M_{n+1} A^{n-1}`` with ``M_j = binom(j, j/2) / 2^j`` the cycle mean of
``sin^j`` (factors 1, 3/4, 5/8, 35/64, ... — errata item 4); even powers have
no first harmonic (they only shift the output's mean).  The factors are exact
rationals converted to float.
"""

from __future__ import annotations

import math
from fractions import Fraction

import numpy as np
from numpy.polynomial import polynomial as P

from dfhunt._validation import check_finite
from dfhunt.engine import Block

__all__ = ["Polynomial", "polynomial", "odd_power_factor"]


def odd_power_factor(n: int) -> Fraction:
    """Exact describing-function factor of ``x^n``: ``N(A) = factor * A^(n-1)`` (0 for even n).

    >>> [str(odd_power_factor(n)) for n in (1, 2, 3, 5, 7)]
    ['1', '0', '3/4', '5/8', '35/64']
    """
    if n < 0:
        raise ValueError(f"`n` must be >= 0; got {n}.")
    if n % 2 == 0:
        return Fraction(0)
    return Fraction(2 * math.comb(n + 1, (n + 1) // 2), 2 ** (n + 1))


class Polynomial(Block):
    """``y = sum_n c_n x^n``; see :func:`polynomial`."""

    name = "polynomial"

    def __init__(self, coefficients, *, units=None, name=None):
        super().__init__(name=name, units=units)
        try:
            seq = list(coefficients)
        except TypeError:
            raise ValueError(
                f"`coefficients` must be a sequence c_0, c_1, ...; got {coefficients!r}."
            ) from None
        if not seq:
            raise ValueError("`coefficients` must hold at least c_0; got an empty sequence.")
        self.coefficients = tuple(check_finite(c, f"coefficients[{i}]") for i, c in enumerate(seq))

    def _map(self, x):
        return P.polyval(x, self.coefficients)

    def _slope_at_origin(self):
        return self.coefficients[1] if len(self.coefficients) > 1 else 0.0

    def _describing_function(self, A, omega):
        weights = [c * float(odd_power_factor(n)) for n, c in enumerate(self.coefficients)]
        # sum over odd n of w_n A^(n-1): Horner in A^2
        odd = weights[1::2]
        A2 = np.square(A)
        acc = np.zeros_like(A2)
        for w in reversed(odd):
            acc = acc * A2 + w
        return acc


def polynomial(coefficients, *, units=None):
    """Polynomial block ``y = c_0 + c_1 x + c_2 x^2 + ...``.

    Parameters
    ----------
    coefficients : sequence of float
        ``c_0, c_1, ...`` (``c_n`` in output unit / input unit^n).

    Examples
    --------
    >>> float(polynomial([0.0, 1.0, 0.0, 4.0]).describing_function(0.5).real)   # 1 + 3/4 * 4 * 0.25
    1.75
    """
    return Polynomial(coefficients, units=units)

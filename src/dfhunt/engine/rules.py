"""Quadrature and interpolation rules shared by the engine (cached, knowing nothing of blocks).

* :func:`gauss_legendre_01` — Gauss-Legendre nodes and weights on ``[0, 1]``;
* :func:`chebyshev_rule` — Chebyshev points and the values-to-coefficients matrix
  used to decide whether a map is smooth on a piece (:mod:`.resolve`);
* :func:`legendre_matrix` — values at Gauss nodes to Legendre coefficients, used to
  decide whether a cycle segment is smooth (:mod:`.cycles`).
"""

from __future__ import annotations

from functools import lru_cache

import numpy as np

__all__ = ["gauss_legendre_01", "chebyshev_rule", "legendre_matrix"]


@lru_cache(maxsize=None)
def gauss_legendre_01(n: int):
    """Gauss-Legendre nodes and weights on [0, 1] (``n`` points; exact for degree ``2n - 1``).

    >>> u, w = gauss_legendre_01(3)
    >>> round(float(w.sum()), 15), round(float(w @ u**5), 15)   # 1 and 1/6
    (1.0, 0.166666666666667)
    """
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


@lru_cache(maxsize=None)
def chebyshev_rule(n: int):
    """Chebyshev points of the second kind on [-1, 1] (descending) and the values->coefficients matrix.

    ``T @ f(x[::-1])`` gives the coefficients of the degree-``n`` interpolant of ``f``
    in the Chebyshev basis (``n + 1`` points).
    """
    k = np.arange(n + 1)
    x = np.cos(np.pi * k / n)
    T = np.cos(np.pi * np.outer(k, k) / n) * (2.0 / n)
    T[:, 0] *= 0.5
    T[:, -1] *= 0.5
    T[0, :] *= 0.5
    T[-1, :] *= 0.5
    return x, T


@lru_cache(maxsize=None)
def legendre_matrix(n: int):
    """Values at the n Gauss nodes of :func:`gauss_legendre_01` -> Legendre coefficients (exact for degree < n)."""
    u, w = gauss_legendre_01(n)
    V = np.polynomial.legendre.legvander(2.0 * u - 1.0, n - 1)  # (n, n)
    return (V * (2.0 * w)[:, None]).T * ((2 * np.arange(n) + 1) / 2.0)[:, None]

"""Characteristic polynomials of second-order systems and the Routh-Hurwitz test, any order.

A linear mechanical system ``M q'' + C q' + K q = 0`` with ``n`` coordinates has the
characteristic polynomial ``det(M s^2 + C s + K) / det(M)`` of degree ``2 n``.
:func:`characteristic_polynomial` computes its coefficients without eigenvalues: the
determinant is evaluated (LU, :func:`numpy.linalg.det`) at ``N`` points of circles of
several radii and each coefficient follows from a discrete Fourier transform on the circle
where it is best conditioned (the interpolation method for polynomial matrices; one circle
cannot serve roots whose moduli span many decades, as a vehicle's do at low speed, where the
creep damping is ~1e5 1/s and the kinematic mode ~0.05 1/s), vectorized over any batch.
:func:`routh_first_column` is the Routh array's first column of any order and
:func:`routh_margin` a continuous function of the system's parameters that is ``> 0``
exactly where every root has a negative real part — together an independent route to a
stability boundary, against the eigenvalues of the state matrix.
"""

from __future__ import annotations

import numpy as np

__all__ = ["characteristic_polynomial", "CIRCLE_RADII", "routh_first_column", "routh_margin",
           "routh_crossing_frequency"]


#: Radii of the interpolation circles, relative to the geometric mean of the roots' moduli.
CIRCLE_RADII = np.logspace(-6.0, 6.0, 13)


def _det_on_circles(Minv_C, Minv_K, rho, N):
    """``det(s^2 I + Minv_C s + Minv_K)`` at ``s = rho exp(2 pi i k / N)``, shape ``rho.shape + (N,)``."""
    n = Minv_K.shape[-1]
    s = rho[..., None] * np.exp(2j * np.pi * np.arange(N) / N)
    P = (s[..., None, None] ** 2 * np.eye(n) + s[..., None, None] * Minv_C[..., None, None, :, :]
         + Minv_K[..., None, None, :, :])
    return np.linalg.det(P)


def _interpolated(Minv_C, Minv_K, rho, order, N):
    """Ascending coefficients, each read on the circle of ``rho`` (last axis) that bounds its
    error best: the coefficient ``c_j`` read on radius ``r`` is off by ``~eps max|p| / r^j``."""
    vals = _det_on_circles(Minv_C, Minv_K, rho, N)
    powers = rho[..., None] ** np.arange(order + 1)
    coef = (np.fft.fft(vals, axis=-1)[..., : order + 1] / N / powers).real
    bound = np.max(np.abs(vals), axis=-1)[..., None] / powers
    best = np.argmin(bound, axis=-2)[..., None, :]
    return np.take_along_axis(coef, best, axis=-2)[..., 0, :]


def characteristic_polynomial(mass, damping, stiffness) -> np.ndarray:
    """Monic characteristic polynomial of ``M q'' + C q' + K q = 0``, highest power first.

    Parameters
    ----------
    mass : array_like, shape ``(n,)``
        Diagonal of the mass matrix ``M`` (masses and moments of inertia), > 0.
    damping, stiffness : array_like, shape ``batch + (n, n)``
        ``C`` and ``K`` (any batch shape; they broadcast).

    Returns
    -------
    ndarray, shape ``batch + (2 n + 1,)``
        ``[1, a_1, ..., a_2n]`` with ``det(M s^2 + C s + K) / det(M) = sum_j a_j s^(2n-j)``
        (the :func:`numpy.polyval` convention).  Computed from determinants on circles
        around the geometric mean of the roots' moduli (a first pass estimates it), each
        coefficient ``a_j`` from the circle of radius ``r`` that minimises its error bound
        ``eps max_|s|=r |p(s)| / r^(2n-j)``; no eigenvalues are used.

    Examples
    --------
    One mass on a spring and damper: ``s^2 + (c/m) s + k/m``.

    >>> import numpy as np
    >>> np.round(characteristic_polynomial([2.0], [[6.0]], [[8.0]]), 12).tolist()
    [1.0, 3.0, 4.0]
    """
    m = np.asarray(mass, dtype=float)
    C = np.asarray(damping, dtype=float) / m[:, None]
    K = np.asarray(stiffness, dtype=float) / m[:, None]
    C, K = np.broadcast_arrays(C, K)
    order = 2 * m.size
    N = 1 << int(np.ceil(np.log2(order + 1)))
    scale = np.sqrt(np.linalg.norm(K, axis=(-2, -1))) + np.linalg.norm(C, axis=(-2, -1))
    scale = np.where(scale > 0, scale, 1.0)
    first = _interpolated(C, K, scale[..., None] * CIRCLE_RADII[::3], order, N)
    with np.errstate(divide="ignore", invalid="ignore"):
        mean = np.abs(first[..., 0]) ** (1.0 / order)
    mean = np.where(np.isfinite(mean) & (mean > 0), mean, scale)
    asc = _interpolated(C, K, mean[..., None] * CIRCLE_RADII, order, N)
    asc[..., order] = 1.0  # monic by construction (the leading term is s^(2n))
    return asc[..., ::-1]


def _routh_rows(a: np.ndarray) -> list:
    """Every row of the Routh array of the coefficients ``a`` (highest power first), as arrays
    ``batch + (m // 2 + 2,)`` (zero-padded), rows ``s^m`` down to ``s^0``."""
    m = a.shape[-1] - 1
    upper = np.zeros(a.shape[:-1] + (m // 2 + 2,))
    lower = np.zeros_like(upper)
    upper[..., : len(range(0, m + 1, 2))] = a[..., 0::2]
    lower[..., : len(range(1, m + 1, 2))] = a[..., 1::2]
    rows = [upper, lower]
    with np.errstate(divide="ignore", invalid="ignore"):
        for _ in range(m - 1):
            new = np.zeros_like(upper)
            new[..., :-1] = (lower[..., :1] * upper[..., 1:] - upper[..., :1] * lower[..., 1:]) \
                / lower[..., :1]
            upper, lower = lower, new
            rows.append(new)
    return rows[: m + 1]


def routh_first_column(coefficients) -> np.ndarray:
    """First column of the Routh array of ``a_0 s^m + a_1 s^(m-1) + ... + a_m`` (vectorized).

    Parameters
    ----------
    coefficients : array_like, shape ``batch + (m + 1,)``
        Highest power first, ``a_0 > 0``.

    Returns
    -------
    ndarray, shape ``batch + (m + 1,)``
        The entries of the rows ``s^m, s^(m-1), ..., s^0``; every root has a negative
        real part exactly when all are > 0 (Routh's criterion).  An entry that is 0
        makes the following ones inf or NaN: such a row is not strictly stable.

    Examples
    --------
    ``(s + 1)(s + 2)(s + 3) = s^3 + 6 s^2 + 11 s + 6``: all entries positive.

    >>> routh_first_column([1.0, 6.0, 11.0, 6.0]).tolist()
    [1.0, 6.0, 10.0, 6.0]
    """
    rows = _routh_rows(np.asarray(coefficients, dtype=float))
    return np.stack([r[..., 0] for r in rows], axis=-1)


def routh_margin(coefficients) -> np.ndarray:
    """A function > 0 exactly where every root has a negative real part (Routh's criterion).

    The entry of row ``s^1`` where every other entry of the first column is positive, else
    the smallest of those (<= 0).  Its zero is the stability boundary: the ``s^1`` entry
    passes smoothly through 0 where a complex pair crosses the imaginary axis (a Hopf point:
    the other entries stay positive), the last coefficient where a real root crosses zero (a
    divergence).  Units mix between the branches: only the sign and the zero matter.  NaN
    (a singular array) counts as not stable (``-inf``).

    Examples
    --------
    >>> float(routh_margin([1.0, 6.0, 11.0, 6.0]))  # the s^1 entry of (s+1)(s+2)(s+3)
    10.0
    """
    col = routh_first_column(coefficients)
    col = np.where(np.isnan(col), -np.inf, col)
    others = np.min(np.delete(col, [0, col.shape[-1] - 2], axis=-1), axis=-1)
    return np.where(others > 0, col[..., -2], np.minimum(others, 0.0))


def routh_crossing_frequency(coefficients) -> np.ndarray:
    """``omega`` (rad per time unit) of the imaginary pair on a Hopf boundary, from the Routh array.

    Where the ``s^1`` row vanishes, the roots ``+-j omega`` solve the auxiliary polynomial of
    the ``s^2`` row, ``b_0 s^2 + b_1 = 0``: ``omega = sqrt(b_1 / b_0)``.  NaN where that ratio
    is not positive.

    Examples
    --------
    ``(s^2 + 4)(s + 1) = s^3 + s^2 + 4 s + 4`` has the pair ``+-2j``.

    >>> float(routh_crossing_frequency([1.0, 1.0, 4.0, 4.0]))
    2.0
    """
    a = np.asarray(coefficients, dtype=float)
    row = _routh_rows(a)[a.shape[-1] - 3]
    with np.errstate(divide="ignore", invalid="ignore"):
        ratio = row[..., 1] / row[..., 0]
    return np.where(ratio > 0, np.sqrt(np.where(ratio > 0, ratio, 0.0)), np.nan)

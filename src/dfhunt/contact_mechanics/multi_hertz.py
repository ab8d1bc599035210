"""Multi-Hertzian contact: one rigid body pressed onto two contact points at once, the load shared.

Where a wheel touches its rail at one point and a second point of the same wheel is nearer
than the elastic approach (a *two-point contact*), multibody codes give each point its own Hertz
patch and share the wheel's load between them so that both belong to **one rigid approach** of
the wheel (Pascal & Sauvage 1993; Piotrowski & Chollet, *Vehicle System Dynamics* 43, 2005).
Here, for points ``k = 1, 2`` with vertical gaps ``g_k`` (``g_1 = 0`` at the contact point, ``g_2``
the competing point's separation), contact angles ``gamma_k`` and Hertz's load-approach laws
``delta_k = c_k N_k^(2/3)`` (``c_k`` from each point's curvatures:
:func:`hertz_compliance`), the wheel moves down by a rigid **vertical** approach ``dz``:

* each point's normal approach is ``delta_k = max(dz - g_k, 0) cos(gamma_k)`` (the vertical
  interpenetration projected on the point's normal), so ``N_k = (delta_k / c_k)^(3/2)``;
* the wheel's vertical load ``P`` is carried by both: ``sum_k N_k cos(gamma_k) = P``.

Hence ``delta_1 / cos(gamma_1) - delta_2 / cos(gamma_2) = g_2`` for two loaded points (the
*approach equation*; for ``gamma_1 = gamma_2 = 0`` it is ``delta_2 = delta_1 - g_2``), and the
second point is unloaded (``N_2 = 0``, exactly one point's Hertz contact) when ``g_2`` is at least
the one point's vertical approach ``delta_1 / cos(gamma_1)`` under ``N_1 = P / cos(gamma_1)``.
The balance is solved for ``dz`` by Newton's method from that one-point approach: the left-hand
side is convex and increasing in ``dz``, so the iterates fall monotonically onto the root.
"""

from __future__ import annotations

import numpy as np

__all__ = ["hertz_compliance", "share_normal_load", "SHARE_ITERATIONS"]

#: Newton steps at most (quadratic convergence from the one-point approach: ~6 suffice).
SHARE_ITERATIONS = 60


def hertz_compliance(A, B, youngs_modulus: float, poisson: float, reference_load: float = 1.0):
    """``c`` of Hertz's law ``delta = c N^(2/3)`` for relative curvatures ``A``, ``B`` (1/m): m/N^(2/3).

    The approach of :func:`dfhunt.contact_mechanics.hertz_contact` under ``reference_load`` (N)
    divided by ``reference_load^(2/3)`` (the approach grows exactly as ``N^(2/3)``); NaN where the
    gap is not convex.
    """
    from .hertz import hertz_contact

    h = hertz_contact(A, B, reference_load, youngs_modulus, poisson)
    return h.approach / float(reference_load) ** (2.0 / 3.0)


def share_normal_load(vertical_load, compliance1, compliance2, gap2, angle1=0.0, angle2=0.0):
    """Normal loads ``(N1, N2, dz)`` of two contact points of one rigid body (vectorized).

    Parameters
    ----------
    vertical_load : array_like
        ``P`` (N), > 0: the body's load, vertical.
    compliance1, compliance2 : array_like
        ``c_1``, ``c_2`` of Hertz's laws ``delta_k = c_k N_k^(2/3)`` (length / N^(2/3); e.g. m
        with :func:`hertz_compliance`), > 0.
    gap2 : array_like
        Vertical gap ``g_2`` (same length unit) of the second point before loading, >= 0; NaN: no
        second point (one point carries everything).
    angle1, angle2 : array_like, default 0
        Contact angles (rad) of the points, ``|angle| < pi/2``.

    Returns
    -------
    N1, N2 : ndarray
        Normal loads (N); ``N1 cos(angle1) + N2 cos(angle2) = P`` and ``N2 = 0`` where the gap is
        at least the one point's vertical approach (module docstring).
    dz : ndarray
        The rigid vertical approach (length unit of the compliances).

    Examples
    --------
    Two identical points at no gap share the load equally:

    >>> N1, N2, dz = share_normal_load(100.0, 1e-6, 1e-6, 0.0)
    >>> float(N1), float(N2)
    (50.0, 50.0)
    """
    P, c1, c2, g, a1, a2 = np.broadcast_arrays(*(np.asarray(v, dtype=float) for v in (
        vertical_load, compliance1, compliance2, gap2, angle1, angle2)))
    cos1, cos2 = np.cos(a1), np.cos(a2)
    one = c1 * (P / cos1) ** (2.0 / 3.0) / cos1  # the vertical approach of point 1 alone
    two = np.isfinite(g) & (g < one)
    if not (np.all(P > 0) and np.all(c1 > 0) and np.all(np.isfinite(c1)) and np.all(np.abs(a1) < np.pi / 2)):
        raise ValueError("`vertical_load` and `compliance1` must be finite and > 0 and `angle1` within "
                         "(-pi/2, pi/2) rad.")
    if np.any(two & ~((c2 > 0) & np.isfinite(c2) & (np.abs(a2) < np.pi / 2))) or np.any(g < 0):
        raise ValueError("a second point within reach needs a finite `compliance2` > 0 and `angle2` "
                         "within (-pi/2, pi/2) rad, and `gap2` >= 0: pass gap2 = NaN for a point "
                         "without a Hertz law (a concave gap), and flag it.")
    k1 = cos1 * (cos1 / c1) ** 1.5  # vertical load per (vertical approach)^(3/2) of each point
    k2 = np.where(two, cos2 * (cos2 / np.where(two, c2, 1.0)) ** 1.5, 0.0)
    gg = np.where(two, g, 0.0)
    dz = one.copy()
    for _ in range(SHARE_ITERATIONS):
        e2 = np.maximum(dz - gg, 0.0)
        f = k1 * dz ** 1.5 + k2 * e2 ** 1.5 - P
        df = 1.5 * (k1 * np.sqrt(dz) + k2 * np.sqrt(e2))
        step = np.where(two, f / df, 0.0)
        dz = dz - step
        if not np.any(np.abs(step) > 4 * np.finfo(float).eps * dz):
            break
    N1 = np.where(two, (dz * cos1 / c1) ** 1.5, P / cos1)
    N2 = np.where(two, (np.maximum(dz - gg, 0.0) * cos2 / np.where(two, c2, 1.0)) ** 1.5, 0.0)
    return N1, N2, dz

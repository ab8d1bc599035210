"""Lateral curvatures of the wheel and rail profiles at their contact points (for Hertz's patch).

:func:`dfhunt.geometry.contact_geometry` calls :func:`side_curvatures` once per side with the
contact points its search found, on the same splines (the interpolating cubic splines of the
profile data, the rail already turned by the set-up's inclination).

The curvature of a profile ``z(y)`` (``z`` up) is ``kappa = z'' / (1 + z'^2)^(3/2)`` (1/mm),
positive where the graph is convex upward; it does not change when the profile is turned (roll,
rail inclination) or mirrored (the left side).  Measured profiles carry measurement noise and
the rail heads of the standards are arcs joined with jumps of curvature (UIC60: 300, 80 and 13
mm), so ``z''`` at a point is not what an elastic patch several millimetres wide feels: here
``z''`` is **averaged over** ``y +- CURVATURE_HALF_WIDTH`` (2 mm), exactly, as the difference of
the spline's slopes ``(z'(y + w) - z'(y - w)) / (2 w)`` (the window is cut at the ends of the
data).  On a profile of constant curvature (an arc) this is the curvature; on S1002 (whose
curvature changes by ~4 % per mm near the tape circle) it is the point value to ~0.1 %.

The relative curvatures of the gap ``A x^2 + B y^2`` (``x`` the rolling direction) are
``A = cos(gamma_w) / (2 r)`` — the wheel's curvature along its circumference at rolling radius
``r``, ``gamma_w`` the wheel profile's own slope angle there (Meusnier), a straight rail adding
nothing — and ``B = (kappa_wheel - kappa_rail) / 2`` (the wheel lies above its surface, the rail
below: a rail head crowned with radius ``R`` has ``kappa_rail = -1/R``).
"""

from __future__ import annotations

import numpy as np

__all__ = ["CURVATURE_HALF_WIDTH", "profile_curvature", "side_curvatures", "relative_curvatures"]

#: Half-width (mm) of the window over which a profile's curvature is averaged.
CURVATURE_HALF_WIDTH = 2.0


def profile_curvature(slope, y, lo: float, hi: float, half_width: float = CURVATURE_HALF_WIDTH):
    """Curvature (1/mm) at ``y`` of a profile whose slope is the callable ``slope``.

    ``z''`` averaged over ``[y - w, y + w]`` cut to the data ``[lo, hi]`` (module docstring),
    divided by ``(1 + z'(y)^2)^(3/2)``.
    """
    y = np.asarray(y, dtype=float)
    ya = np.clip(y - half_width, lo, hi)
    yb = np.clip(y + half_width, lo, hi)
    width = np.where(yb > ya, yb - ya, np.nan)
    return (slope(yb) - slope(ya)) / width / (1.0 + slope(y) ** 2) ** 1.5


def side_curvatures(side, y_wheel, y_rail):
    """``(kappa_wheel, kappa_rail, wheel slope)`` at the contact points of one
    :class:`~dfhunt.geometry.contact._search.ContactSide` (1/mm, 1/mm, 1).

    A knife-edge rail has no curvature: NaN.
    """
    lo, hi = float(side.yw[0]), float(side.yw[-1])
    k_wheel = profile_curvature(side.dzw, y_wheel, lo, hi)
    if side.knife:
        k_rail = np.full(np.shape(y_wheel), np.nan)
    else:
        k_rail = profile_curvature(side.zr.derivative(), y_rail, side.yr_lo, side.yr_hi)
    return k_wheel, k_rail, side.dzw(y_wheel)


def relative_curvatures(radius, wheel_slope, kappa_wheel, kappa_rail):
    """``(A, B)`` (1/mm): the gap's relative curvatures along and across the rolling direction.

    Parameters
    ----------
    radius : array_like
        Rolling radius (mm).
    wheel_slope : array_like
        The wheel profile's slope at the contact point, in the wheel's own frame (1).
    kappa_wheel, kappa_rail : array_like
        Lateral curvatures of the profiles at the contact point (1/mm; module docstring).

    Examples
    --------
    A 460 mm cylinder with a flat tread on a rail head crowned with radius 300 mm:

    >>> A, B = relative_curvatures(460.0, 0.0, 0.0, -1 / 300)
    >>> round(float(A) * 920, 12), round(float(B) * 600, 12)
    (1.0, 1.0)
    """
    cos_w = 1.0 / np.sqrt(1.0 + np.asarray(wheel_slope, dtype=float) ** 2)
    A = cos_w / (2.0 * np.asarray(radius, dtype=float))
    B = 0.5 * (np.asarray(kappa_wheel, dtype=float) - np.asarray(kappa_rail, dtype=float))
    return A, B

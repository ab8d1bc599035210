"""Exact describing functions of linear interpolants and of ``y`` times one (closed forms).

A tabulated profile's maps are linear interpolants of tables on one grid of knots ``x``
(``Delta_r``, the contact-angle tangents, the slope of ``Delta_r``), or ``y`` times one
(the ``y Delta_r'`` of the gravitational force): piecewise polynomials of degree 1 or 2.
Their first harmonics and cycle means are sums of elementary integrals over the
``theta``-segments between the knots of ``u = |y|``:

* odd part of a linear interpolant, ``f_o(u) = a + b u`` on ``[u_k, u_k+1]``:
  ``N(A) = 4/(pi A) sum [a (c_k - c_k+1) + b A (g_k+1 - g_k)]``;
* ``y`` times the even part, ``u (a + b u)``:
  ``N(A) = 4/(pi A) sum [a A (g_k+1 - g_k) + b A^2 (h_k+1 - h_k)]``;
* cycle mean of the even part ``a + b u``: ``M(A) = 2/pi sum [a (t_k+1 - t_k) + b A (c_k - c_k+1)]``;
* cycle mean of ``f_o(u)/u`` (the secant of an odd part):
  ``M(A) = 2/pi sum [a/A (L_k+1 - L_k) + b (t_k+1 - t_k)]``,

with ``t_k = arcsin(min(u_k/A, 1))``, ``c = cos t``, ``g = t/2 - sin(2t)/4``,
``h = -cos t + cos^3 t/3`` and ``L = ln tan(t/2)``.  The first segment of an odd part
starts at ``f_o(0) = 0`` exactly (``a = 0``), so the secant's logarithm never meets
``t = 0``.  Every number is the exact describing function *of the interpolant*, the
quantity the engine's breakpoint-exact quadrature approximates to rounding.
"""

from __future__ import annotations

import math

import numpy as np


def odd_even_knots(x):
    """The knots ``u_k`` of ``|y|`` in ``[0, min(x[-1], -x[0])]``, from 0 (length)."""
    umax = min(float(x[-1]), -float(x[0]))
    u = np.unique(np.concatenate([[0.0], np.abs(x)]))
    u = u[u <= umax]
    return u if u[-1] == umax else np.append(u, umax)


def pieces(u, x, table, part: str):
    """Per-segment ``(a, b)`` of the odd or even part of the interpolant of ``table`` on ``x``.

    ``part`` is ``'odd'`` (``(f(u) - f(-u))/2``) or ``'even'`` (``(f(u) + f(-u))/2``);
    the values at the knots ``u`` are the table's, so the odd part is 0 at ``u = 0``.
    """
    fr, fl = np.interp(u, x, table), np.interp(-u, x, table)
    v = 0.5 * (fr - fl) if part == "odd" else 0.5 * (fr + fl)
    b = np.diff(v) / np.diff(u)
    a = v[:-1] - b * u[:-1]
    if part == "odd":
        a[0] = 0.0  # v[0] = 0 and u[0] = 0 exactly; stated, not left to rounding
    return a, b


def _dot(X, w):
    """Row sums of ``X * w``: each amplitude's number depends on its own row only (a matrix
    product's blocking could change the last bit with the number of amplitudes)."""
    return (X * w).sum(axis=1)


class SegmentBasis:
    """The differences over the ``theta``-segments of ``t, c, g, h, L`` for amplitudes ``A``.

    ``A`` (1-D, ``0 < A <= u[-1]``) against the knots ``u``: arrays of shape
    ``(A.size, u.size - 1)``, computed once and shared by every map on the same knots.
    """

    def __init__(self, A, u):
        A = np.asarray(A, dtype=float)
        r = np.minimum(u[None, :] / A[:, None], 1.0)
        r[:, -1] = 1.0  # the last knot is the validity limit, >= every amplitude
        self.A, self._r = A, r
        self._c = np.sqrt((1.0 - r) * (1.0 + r))  # cos t
        self._t = None
        self._diffs = {}

    def _diff(self, name):
        """``X[:, k+1] - X[:, k]`` of ``X`` in t, c, g, h, L (computed on first use)."""
        got = self._diffs.get(name)
        if got is not None:
            return got
        r, c = self._r, self._c
        if self._t is None and name in ("t", "g"):
            self._t = np.arcsin(r)
        if name == "t":
            x = self._t
        elif name == "c":
            x = c
        elif name == "g":
            x = 0.5 * (self._t - r * c)
        elif name == "h":
            x = c * (c * c / 3.0 - 1.0)
        else:
            with np.errstate(divide="ignore"):
                x = np.log(r / (1.0 + c))  # ln tan(t/2); -inf at u = 0, whose coefficient is 0
        got = x[:, 1:] - x[:, :-1]
        if name == "L":
            got[:, 0] = 0.0  # multiplied by a = 0 (the odd part's first segment)
        self._diffs[name] = got
        return got

    @property
    def dt(self):
        return self._diff("t")

    @property
    def dc(self):  # c_k - c_k+1
        return -self._diff("c")

    @property
    def dg(self):
        return self._diff("g")

    @property
    def dh(self):
        return self._diff("h")

    @property
    def dL(self):
        return self._diff("L")

    def first_harmonic_linear(self, a, b):
        """First harmonic of the odd part ``a + b u`` (output unit / length)."""
        A = self.A
        return (4.0 / (math.pi * A)) * (_dot(self.dc, a) + A * _dot(self.dg, b))

    def first_harmonic_times_u(self, a, b):
        """First harmonic of ``u (a + b u)``, ``y`` times an even part (output unit / length)."""
        A = self.A
        return (4.0 / math.pi) * (_dot(self.dg, a) + A * _dot(self.dh, b))

    def cycle_mean_linear(self, a, b):
        """Cycle mean of the even part ``a + b u`` (output unit)."""
        return (2.0 / math.pi) * (_dot(self.dt, a) + self.A * _dot(self.dc, b))

    def cycle_mean_secant(self, a, b):
        """Cycle mean of ``(a + b u)/u``, the secant of an odd part (output unit / length)."""
        return (2.0 / math.pi) * (_dot(self.dL, a) / self.A + _dot(self.dt, b))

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

The sums are taken by parts over the knots (:func:`knot_steps`): ``sum_k v_k (X_k+1 - X_k)
= -sum_k (v_k - v_k-1) X_k``, with the basis functions shifted by their values at ``t =
pi/2`` (``t - pi/2 = -arccos(u_k/A)``, ``g - pi/4``; the shift adds ``sum_k (v_k - v_k-1) =
0``), so that a knot at or beyond the amplitude contributes exactly 0 and is skipped
(:class:`SegmentBasis`).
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


#: Amplitudes per block of the blocked evaluation (:class:`SegmentBasis`).
BLOCK = 128
#: The basis functions (shifted to vanish at ``t = pi/2``): ``t - pi/2``, ``cos t``,
#: ``g - pi/4``, ``h``, ``ln tan(t/2)``.
BASES = ("t", "c", "g", "h", "L")


def knot_steps(v):
    """``w_k = v_k - v_k-1`` (``k = 0 .. m``, ``v_-1 = v_m = 0``) of per-segment coefficients ``v``.

    Summation by parts: ``sum_j v_j (X_j+1 - X_j) = -sum_k w_k X_k`` over the knots, so every
    describing function is a weighted sum of the basis functions at the knots, and a knot at or
    beyond the amplitude (``t = pi/2``, where every shifted basis function is 0) adds nothing.
    """
    return np.diff(np.concatenate([[0.0], np.asarray(v, dtype=float), [0.0]]))


def _basis_rows(name, r, c, tt):
    """Basis function ``name`` on the block (``r = sin t``, ``c = cos t``, ``tt = t - pi/2``)."""
    if name == "t":
        return tt
    if name == "c":
        return c
    if name == "g":
        return 0.5 * (tt - r * c)
    if name == "h":
        return c * (c * c / 3.0 - 1.0)
    with np.errstate(divide="ignore"):
        x = np.log(r / (1.0 + c))
    x[0] = 0.0  # u_0 = 0 (-inf), weighted by a_0 = 0: the odd part's first segment
    return x


def sum_plan(maps, groups):
    """The weights of the sums ``groups`` (each a sequence of ``(basis, map, 'a' | 'b')``) of
    the ``(a, b)`` pieces ``maps``: per group, ``{basis: (keys, weights (n_keys, n_knots))}``."""
    out = []
    for group in groups:
        got = {}
        for b in BASES:
            keys = tuple(k for k in group if k[0] == b)
            if keys:
                got[b] = (keys, np.stack([knot_steps(maps[m][0 if part == "a" else 1])
                                          for _, m, part in keys]))
        out.append(got)
    return tuple(out)


class SegmentBasis:
    """Weighted sums over the knots of the basis functions ``t, c, g, h, L`` for amplitudes ``A``.

    ``A`` (1-D, ``0 < A <= u[-1]``) against the knots ``u``; ``maps`` holds the ``(a, b)``
    pieces of each map (:func:`pieces`) and ``plan`` (:func:`sum_plan`) groups the sums
    ``(basis, map, 'a' | 'b')`` computed together when one of them is first asked for (any
    other sum is computed alone).  The amplitudes are taken in increasing order in blocks of
    :data:`BLOCK`, each against the knots below its largest amplitude only (the others add
    exact zeros), and every sum runs over the knots in order from ``u_0``: each amplitude's
    number depends on its own amplitude only, not on the others evaluated with it nor on the
    block it falls in.
    """

    def __init__(self, A, u, maps, plan=()):
        self.A, self.u, self.maps = np.asarray(A, dtype=float), u, maps
        self._plan = plan
        self._sums = {}

    def _compute(self, group):
        """The sums of ``group`` (``{basis: (keys, weights)}``), one evaluation of each basis per block."""
        A, u = self.A, self.u
        # a few amplitudes (the fold refinement's) are one block as they come: no sorting
        order = np.argsort(A, kind="stable") if A.size > BLOCK else np.arange(A.size)
        # knots u_k < A: the last knot is the validity limit, t = pi/2 for every amplitude
        need = np.minimum(np.searchsorted(u, A[order], side="left"), u.size - 1)
        blocks = [(order[s:s + BLOCK], int(need[s:s + BLOCK].max())) for s in range(0, A.size, BLOCK)]
        out = {b: np.empty((w.shape[0], A.size)) for b, (_, w) in group.items()}
        for idx, K in blocks:
            for b, sums in self._block_sums(group, A[idx], max(K, 1)).items():
                out[b][:, idx] = sums
        for b, (keys, _) in group.items():
            self._sums.update(zip(keys, out[b]))

    def _block_sums(self, group, Ab, K):
        """Per basis of ``group``: its sums over the first ``K`` knots for the amplitudes ``Ab``."""
        n = Ab.size
        Ab = Ab if n > 1 else np.repeat(Ab, 2)  # >= 2 columns: summed over the knots in order
        r = np.minimum(self.u[:K, None] / Ab[None, :], 1.0)
        c = np.sqrt((1.0 - r) * (1.0 + r))
        tt = -np.arccos(r) if ("t" in group or "g" in group) else None
        return {b: (_basis_rows(b, r, c, tt)[None, :, :] * w[:, :K, None]).sum(axis=1)[:, :n]
                for b, (_, w) in group.items()}

    def sum(self, basis, m, part):
        """``sum_k w_k X_k(A)`` of basis ``X`` with the knot steps of map ``m``'s ``part``."""
        key = (basis, m, part)
        if key not in self._sums:
            group = next((g for g in self._plan if key in g.get(basis, ((),))[0]), None)
            self._compute(group if group is not None else sum_plan(self.maps, [[key]])[0])
        return self._sums[key]

    def first_harmonic_linear(self, m):
        """First harmonic of map ``m``'s odd part ``a + b u`` (output unit / length)."""
        A = self.A
        return (4.0 / (math.pi * A)) * (self.sum("c", m, "a") - A * self.sum("g", m, "b"))

    def first_harmonic_times_u(self, m):
        """First harmonic of ``u (a + b u)``, ``y`` times map ``m``'s even part (output unit / length)."""
        return (-4.0 / math.pi) * (self.sum("g", m, "a") + self.A * self.sum("h", m, "b"))

    def cycle_mean_linear(self, m):
        """Cycle mean of map ``m``'s even part ``a + b u`` (output unit)."""
        return (2.0 / math.pi) * (self.A * self.sum("c", m, "b") - self.sum("t", m, "a"))

    def cycle_mean_secant(self, m):
        """Cycle mean of ``(a + b u)/u``, the secant of map ``m``'s odd part (output unit / length)."""
        return (-2.0 / math.pi) * (self.sum("L", m, "a") / self.A + self.sum("t", m, "b"))

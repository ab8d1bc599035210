"""Tabulated map: linear interpolation in a table ``(x, y)``, refused outside its range.

Closed form: the interpolant is piecewise linear, so on each theta-segment
between knots the integrand ``(alpha + beta A sin theta) sin theta`` integrates
exactly: ``alpha [-cos]`` + ``beta A [theta/2 - sin(2 theta)/4]``.  The result is
the exact describing function *of the interpolant* (all knots at once, no loop
over amplitudes).
"""

from __future__ import annotations

import numpy as np

from dfhunt.engine import Block

__all__ = ["Tabulated", "tabulated"]


class Tabulated(Block):
    """Piecewise-linear interpolated map; see :func:`tabulated`."""

    name = "tabulated"

    def __init__(self, x, y, *, odd=False, units=None, name=None):
        super().__init__(name=name, units=units)
        xa = np.asarray(x, dtype=float).ravel()
        ya = np.asarray(y, dtype=float).ravel()
        if xa.size != ya.size or xa.size < 2:
            raise ValueError(
                f"`x` and `y` must be 1-D of the same length >= 2; got {xa.size} and {ya.size}."
            )
        if not (np.all(np.isfinite(xa)) and np.all(np.isfinite(ya))):
            raise ValueError("`x` and `y` must be finite; remove NaN/inf rows from the table.")
        if np.any(np.diff(xa) <= 0):
            raise ValueError("`x` must be strictly increasing; sort the table and drop duplicate x.")
        if odd:
            if xa[0] != 0 or ya[0] != 0:
                raise ValueError(
                    "with odd=True the table must start at (0, 0) and cover x >= 0; it is "
                    "extended to x < 0 as an odd function."
                )
            xa = np.concatenate([-xa[:0:-1], xa])
            ya = np.concatenate([-ya[:0:-1], ya])
        self.x, self.y = xa, ya

    def _map(self, x):
        return np.interp(x, self.x, self.y)

    def _domain(self):
        return (self.x[0], self.x[-1])

    def _breakpoints(self):
        return np.abs(self.x)

    def _gauss_nodes(self):
        return 12  # each segment's integrand is (a + b sin) sin: a low-order rule is exact to rounding

    def _slope_at_origin(self):
        x = self.x
        if not x[0] < 0 < x[-1]:
            return float("nan")
        # odd part is linear on [0, u1], u1 the smallest |knot| > 0
        u = np.abs(x[x != 0])
        u1 = u.min()
        return float((self._map(u1) - self._map(-u1)) / (2 * u1))

    def _describing_function(self, A, omega):
        # segments between the knots of the odd part, from the table itself (never from
        # interpolated values near 0, where np.interp loses digits to cancellation)
        umax = min(self.x[-1], -self.x[0])
        u = np.unique(np.concatenate([[0.0], np.abs(self.x)]))
        u = u[u <= umax]
        if u[-1] < umax:
            u = np.append(u, umax)
        fo = 0.5 * (self._map(u) - self._map(-u))
        beta = np.diff(fo) / np.diff(u)
        alpha = fo[:-1] - beta * u[:-1]
        th = np.arcsin(np.minimum(u[None, :] / A[:, None], 1.0))
        th[:, -1] = 0.5 * np.pi
        c = np.cos(th)
        g = 0.5 * th - 0.25 * np.sin(2 * th)
        total = alpha * (c[:, :-1] - c[:, 1:]) + beta * A[:, None] * (g[:, 1:] - g[:, :-1])
        return (4.0 / (np.pi * A)) * total.sum(axis=1)


def tabulated(x, y, *, odd=False, units=None):
    """Block interpolating linearly in the table ``(x, y)``.

    Parameters
    ----------
    x : array_like
        Strictly increasing input values (input unit); the domain is ``[x[0], x[-1]]``
        and amplitudes with ``[-A, A]`` outside it are refused.
    y : array_like
        Outputs (output unit).
    odd : bool, default False
        The table covers ``x >= 0`` from ``(0, 0)`` and is extended as an odd function.
    units : mapping, optional

    Examples
    --------
    >>> t = tabulated([-2, -1, 1, 2], [-1, -1, 1, 1])     # saturation, slope 1 in [-1, 1]
    >>> float(t.describing_function(2.0).real.round(9))
    0.608997781
    """
    return Tabulated(x, y, odd=odd, units=units)

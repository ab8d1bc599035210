"""Bracketed root refinement for many independent problems at once (private helper).

:func:`grouped_bracketed_roots` is the regula falsi with the Illinois modification
of :func:`dfhunt.wheelset.hunting.bracketed_roots`, with the same arithmetic, but
the brackets are split into *groups* (for instance the folds of one member of a
parameter family): a group iterates until all of its brackets have converged and
is then left alone.  Each group therefore gets exactly the iterates it would get
if it were solved on its own — a family gives the numbers of a loop over its
members, bit for bit — and converged groups cost nothing.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = ["grouped_bracketed_roots"]


def grouped_bracketed_roots(func: Callable, lo, hi, flo, fhi, *, xtol_rel: float, maxiter: int,
                            groups=None) -> np.ndarray:
    """Refine the sign-change brackets ``[lo, hi]`` of ``func``, group by group.

    Parameters
    ----------
    func : callable ``func(x, index) -> values``
        Evaluates the function at abscissae ``x`` of the brackets ``index``
        (integer positions into ``lo``), both 1-D of equal length.
    lo, hi, flo, fhi : array_like, 1-D
        Brackets and the function's values at their ends (of opposite signs).
    xtol_rel : float
        A bracket has converged when ``hi - lo <= xtol_rel * |x|`` or ``f(x) == 0``.
    maxiter : int
        Largest number of iterations of any group.
    groups : array_like of int, optional
        Group label of every bracket (default: each bracket its own group).

    Returns
    -------
    ndarray
        The last iterate of every bracket.
    """
    lo, hi = np.array(lo, dtype=float).ravel(), np.array(hi, dtype=float).ravel()
    flo, fhi = np.array(flo, dtype=float).ravel(), np.array(fhi, dtype=float).ravel()
    n = lo.size
    g = np.arange(n) if groups is None else np.asarray(groups, dtype=np.intp).ravel()
    x = 0.5 * (lo + hi)
    side = np.zeros(n, dtype=int)
    act = np.arange(n)
    for _ in range(maxiter):
        if act.size == 0:
            break
        l, h, fl, fh, sd = lo[act], hi[act], flo[act], fhi[act], side[act]
        with np.errstate(invalid="ignore", divide="ignore"):
            xa = (l * fh - h * fl) / (fh - fl)
        bad = ~np.isfinite(xa) | (xa <= l) | (xa >= h)
        xa = np.where(bad, 0.5 * (l + h), xa)
        fx = np.asarray(func(xa, act), dtype=float)
        same_lo = np.sign(fx) == np.sign(fl)
        # Illinois: halve the retained end's value when the same end is kept twice.
        h_new = np.where(same_lo, h, xa)
        l_new = np.where(same_lo, xa, l)
        fh = np.where(same_lo, np.where(sd == 1, 0.5 * fh, fh), fx)
        fl = np.where(same_lo, fx, np.where(sd == -1, 0.5 * fl, fl))
        sd = np.where(same_lo, 1, -1)
        l, h = l_new, h_new
        done = (fx == 0) | (h - l <= xtol_rel * np.abs(xa))
        ga = g[act]
        open_groups = np.unique(ga[~done])
        still = np.isin(ga, open_groups)
        l = np.where(still & (fx == 0), xa, l)
        h = np.where(still & (fx == 0), xa, h)
        x[act], lo[act], hi[act], flo[act], fhi[act], side[act] = xa, l, h, fl, fh, sd
        act = act[still]
    return x

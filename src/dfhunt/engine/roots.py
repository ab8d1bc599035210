"""Vectorized root finding: many bracketed scalar roots at once, and Newton in two unknowns.

Generic numerical tools (nothing here knows about railways), written for the
continuation and harmonic-balance routes that solve one small equation per
amplitude, per speed or per bracket — thousands at a time:

* :func:`sign_change_brackets` — the cells of a sampled function where it changes sign;
* :func:`bracketed_roots` — every bracket refined at once (regula falsi with the
  Illinois modification, safeguarded by bisection);
* :func:`grouped_bracketed_roots` — the same arithmetic for many independent problems
  (groups of brackets) at once: each group iterates exactly as it would alone and
  stops when its own brackets have converged;
* :func:`newton2` — Newton's method on a complex residual ``r(x, y) = U + jV`` in two
  real unknowns (e.g. an amplitude and a frequency), with a finite-difference
  Jacobian, vectorized over any number of problems.
"""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = [
    "bracketed_roots", "grouped_bracketed_roots", "sign_change_brackets", "newton2",
    "BRACKET_XTOL_REL", "BRACKET_MAXITER", "NEWTON2_XTOL_REL", "NEWTON2_MAXITER",
    "NEWTON2_FD_REL_STEP",
]

#: Relative tolerance (of the abscissa) at which :func:`bracketed_roots` accepts a root.
BRACKET_XTOL_REL = 1e-15
#: Maximum number of iterations of :func:`bracketed_roots`.
BRACKET_MAXITER = 200
#: :func:`newton2` stops when the relative update of both unknowns is below this.
NEWTON2_XTOL_REL = 1e-14
#: Maximum number of iterations of :func:`newton2`.
NEWTON2_MAXITER = 30
#: Relative step of the central finite differences of :func:`newton2`'s Jacobian
#: (about ``cbrt(eps)``, the step that balances truncation and rounding).
NEWTON2_FD_REL_STEP = 6e-6


def sign_change_brackets(x, f, valid) -> np.ndarray:
    """Indices ``i`` where ``f`` changes sign between samples ``i`` and ``i + 1``.

    Parameters
    ----------
    x : ndarray, shape (n,)
        Abscissae of the samples (any unit; only their order matters and they are
        not used otherwise — kept for the symmetry of the call ``(x, f, valid)``).
    f : ndarray, shape (n,)
        Sampled values.
    valid : ndarray of bool, shape (n,)
        Samples that may be used; a cell is a bracket only if both ends are valid.

    Returns
    -------
    ndarray of int
        ``i`` with ``f[i] * f[i+1] < 0``, or ``f[i] == 0`` and ``f[i+1] != 0`` (a sample
        exactly on a root counts once, as the left end of its cell).

    Examples
    --------
    >>> import numpy as np
    >>> x = np.linspace(0.0, 7.0, 8)
    >>> sign_change_brackets(x, np.cos(x), np.ones(8, bool)).tolist()
    [1, 4]
    """
    f = np.asarray(f)
    valid = np.asarray(valid, dtype=bool)
    if np.shape(x) != f.shape or valid.shape != f.shape:
        raise ValueError(
            f"`x`, `f` and `valid` must have the same shape; got {np.shape(x)}, {f.shape}, "
            f"{valid.shape}."
        )
    ok = valid[:-1] & valid[1:]
    s = np.sign(f)
    return np.nonzero(ok & ((s[:-1] * s[1:] < 0) | ((s[:-1] == 0) & (s[1:] != 0))))[0]


def bracketed_roots(func: Callable, lo, hi, flo, fhi, *, xtol_rel: float = BRACKET_XTOL_REL,
                    maxiter: int = BRACKET_MAXITER) -> np.ndarray:
    """Refine all sign-change brackets ``[lo, hi]`` of ``func`` at once (vectorized Illinois).

    Regula falsi with the Illinois modification (superlinear), safeguarded by
    bisection whenever a step would leave the bracket, stopped when every bracket
    satisfies ``hi - lo <= xtol_rel * |x|`` or has hit an exact zero.

    Parameters
    ----------
    func : callable
        Maps an array of abscissae (the shape of ``lo``) to an array of values of the
        same shape; element ``k`` belongs to bracket ``k``.
    lo, hi : array_like
        Bracket ends, ``lo < hi``, one per root.
    flo, fhi : array_like
        ``func`` at the ends, of opposite signs (or one of them zero).
    xtol_rel : float, default :data:`BRACKET_XTOL_REL`
        Relative width at which a bracket is accepted.
    maxiter : int, default :data:`BRACKET_MAXITER`
        Iterations at most (each evaluates ``func`` once on all brackets).

    Returns
    -------
    ndarray
        The last iterate of every bracket, the shape of ``lo``.

    Examples
    --------
    >>> import numpy as np
    >>> r = bracketed_roots(np.cos, [1.0, 4.0], [2.0, 5.0], np.cos([1.0, 4.0]), np.cos([2.0, 5.0]))
    >>> bool(np.allclose(r, [np.pi / 2, 3 * np.pi / 2], rtol=1e-15))
    True
    """
    lo, hi = np.array(lo, dtype=float), np.array(hi, dtype=float)
    flo, fhi = np.array(flo, dtype=float), np.array(fhi, dtype=float)
    side = np.zeros(lo.shape, dtype=int)
    x = 0.5 * (lo + hi)
    for _ in range(int(maxiter)):
        with np.errstate(invalid="ignore", divide="ignore"):
            x = (lo * fhi - hi * flo) / (fhi - flo)
        bad = ~np.isfinite(x) | (x <= lo) | (x >= hi)
        x = np.where(bad, 0.5 * (lo + hi), x)
        fx = np.asarray(func(x), dtype=float)
        same_lo = np.sign(fx) == np.sign(flo)
        # Illinois: halve the retained end's value when the same end is kept twice.
        hi_new = np.where(same_lo, hi, x)
        lo_new = np.where(same_lo, x, lo)
        fhi = np.where(same_lo, np.where(side == 1, 0.5 * fhi, fhi), fx)
        flo = np.where(same_lo, fx, np.where(side == -1, 0.5 * flo, flo))
        side = np.where(same_lo, 1, -1)
        lo, hi = lo_new, hi_new
        done = (fx == 0) | (hi - lo <= xtol_rel * np.abs(x))
        if np.all(done):
            break
        lo = np.where(fx == 0, x, lo)
        hi = np.where(fx == 0, x, hi)
    return x


def grouped_bracketed_roots(func: Callable, lo, hi, flo, fhi, *, xtol_rel: float = BRACKET_XTOL_REL,
                            maxiter: int = BRACKET_MAXITER, groups=None) -> np.ndarray:
    """Refine the sign-change brackets ``[lo, hi]`` of ``func``, group by group.

    The arithmetic of :func:`bracketed_roots`, but the brackets are split into
    *groups* (for instance the folds of one member of a parameter family): a group
    iterates until all of its brackets have converged and is then left alone.  Each
    group gets exactly the iterates it would get solved on its own with
    :func:`bracketed_roots` — many problems at once give the numbers of a loop over
    them, bit for bit — and converged groups cost nothing.

    Parameters
    ----------
    func : callable ``func(x, index) -> values``
        Evaluates the function at abscissae ``x`` of the brackets ``index``
        (integer positions into ``lo``), both 1-D of equal length.
    lo, hi, flo, fhi : array_like, 1-D
        Brackets and the function's values at their ends (of opposite signs).
    xtol_rel : float, default :data:`BRACKET_XTOL_REL`
        A bracket has converged when ``hi - lo <= xtol_rel * |x|`` or ``f(x) == 0``.
    maxiter : int, default :data:`BRACKET_MAXITER`
        Largest number of iterations of any group.
    groups : array_like of int, optional
        Group label of every bracket (default: each bracket its own group).

    Returns
    -------
    ndarray
        The last iterate of every bracket (1-D).

    Examples
    --------
    Two problems, one with two roots: each gets the iterates of its own solve.

    >>> import numpy as np
    >>> lo, hi = np.array([1.0, 4.0, 0.5]), np.array([2.0, 5.0, 1.0])
    >>> f = lambda x, idx: np.where(idx < 2, np.cos(x), x * x - 0.5)
    >>> r = grouped_bracketed_roots(f, lo, hi, f(lo, np.arange(3)), f(hi, np.arange(3)),
    ...                             groups=[0, 0, 1])
    >>> alone = bracketed_roots(np.cos, lo[:2], hi[:2], np.cos(lo[:2]), np.cos(hi[:2]))
    >>> bool(np.array_equal(r[:2], alone)), round(float(r[2]) ** 2, 15)
    (True, 0.5)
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


def newton2(fun: Callable, x, y, *, xtol_rel: float = NEWTON2_XTOL_REL,
            maxiter: int = NEWTON2_MAXITER, fd_rel_step: float = NEWTON2_FD_REL_STEP):
    """Vectorized Newton's method on a complex residual ``fun(x, y) = U + jV`` in two real unknowns.

    The Jacobian ``[[U_x, U_y], [V_x, V_y]]`` is taken by central finite differences
    with steps ``fd_rel_step * |x|`` and ``fd_rel_step * |y|`` (so neither unknown may
    be zero at a solution).  Problems whose update is not finite (a singular
    Jacobian) stay where they are.

    Parameters
    ----------
    fun : callable
        ``fun(x, y)`` -> complex array of the shape of ``x`` and ``y``; element ``k``
        belongs to problem ``k``.
    x, y : array_like
        Starting values, one per problem.
    xtol_rel : float, default :data:`NEWTON2_XTOL_REL`
        Stop when ``|dx| <= xtol_rel |x|`` and ``|dy| <= xtol_rel |y|`` for every problem.
    maxiter : int, default :data:`NEWTON2_MAXITER`
    fd_rel_step : float, default :data:`NEWTON2_FD_REL_STEP`

    Returns
    -------
    x, y : ndarray
        The last iterates.
    jacobian_determinant : ndarray
        ``U_x V_y - U_y V_x`` at the last iterate but one (the Loeb-type determinant
        whose sign tells the orientation of the map ``(x, y) -> (U, V)``).

    Examples
    --------
    >>> import numpy as np
    >>> x, y, det = newton2(lambda x, y: (x + 1j * y) ** 2 - (3 + 4j), 1.5, 0.5)
    >>> round(float(x), 12), round(float(y), 12), round(float(det), 6)   # z = 2 + j, |2z|^2 = 20
    (2.0, 1.0, 20.0)
    """
    x = np.array(x, dtype=float)
    y = np.array(y, dtype=float)
    jac = np.full(x.shape, np.nan)
    for _ in range(int(maxiter)):
        hx = fd_rel_step * np.abs(x)
        hy = fd_rel_step * np.abs(y)
        r = fun(x, y)
        rx = (fun(x + hx, y) - fun(x - hx, y)) / (2 * hx)
        ry = (fun(x, y + hy) - fun(x, y - hy)) / (2 * hy)
        jac = rx.real * ry.imag - ry.real * rx.imag
        with np.errstate(invalid="ignore", divide="ignore"):
            dx = -(ry.imag * r.real - ry.real * r.imag) / jac
            dy = -(-rx.imag * r.real + rx.real * r.imag) / jac
        dx = np.where(np.isfinite(dx), dx, 0.0)
        dy = np.where(np.isfinite(dy), dy, 0.0)
        x, y = x + dx, y + dy
        if np.all((np.abs(dx) <= xtol_rel * np.abs(x)) & (np.abs(dy) <= xtol_rel * np.abs(y))):
            break
    return x, y, jac

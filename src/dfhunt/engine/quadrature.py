"""Static sinusoidal-input describing function by Gauss-Legendre quadrature over resolved pieces.

For a static map ``y = f(x)`` the cosine part of the first harmonic vanishes
exactly and the even part of ``f`` has no fundamental, so

.. math:: N(A) = \\frac{4}{\\pi A}\\int_0^{\\pi/2} f_o(A\\sin\\theta)\\sin\\theta\\,d\\theta,
          \\qquad f_o(x) = \\tfrac12 (f(x) - f(-x)).

Each edge ``x_k < A`` of the pieces found by :func:`dfhunt.engine.resolve.resolve_map`
becomes the breakpoint ``theta_k = arcsin(x_k/A)``; on each segment the integrand
is smooth and a Gauss-Legendre rule of ``GAUSS_BASE_NODES + GAUSS_NODES_PER_DEGREE * degree``
nodes (degree = the Chebyshev degree its piece needed) integrates it to
rounding.  Only non-empty (amplitude, segment) pairs are evaluated, all
amplitudes in one array operation per rule size.  The same machinery gives the
cycle mean ``<g(A sin theta)>`` of a gain map (:func:`cycle_mean`).

This module knows nothing of blocks: it takes callables.
"""

from __future__ import annotations

import numpy as np

from .._validation import as_amplitudes
from .errors import BlockEvaluationError
from .resolve import NARROW_PIECE_FRACTION, ResolvedMap, map_scale, resolve_map
from .rules import gauss_legendre_01

__all__ = [
    "static_sidf",
    "cycle_mean",
    "gauss_nodes_for_degree",
    "GAUSS_BASE_NODES",
    "GAUSS_NODES_PER_DEGREE",
    "CHUNK_SAMPLES",
]

#: Gauss-Legendre nodes per theta-segment: base + per_degree * (Chebyshev degree of the map).
GAUSS_BASE_NODES = 10
GAUSS_NODES_PER_DEGREE = 2
#: Most map samples evaluated at once by :func:`static_sidf` (8 MB per float array): amplitudes
#: are processed in chunks of ``CHUNK_SAMPLES // (samples per amplitude)``, about 1e4 for a
#: smooth map, so the peak memory does not grow with the number of amplitudes.
CHUNK_SAMPLES = 1 << 20


def gauss_nodes_for_degree(degree: int) -> int:
    """Gauss-Legendre nodes per theta-segment for a piece of Chebyshev degree ``degree``."""
    return GAUSS_BASE_NODES + GAUSS_NODES_PER_DEGREE * int(degree)


def _piece_nodes(resolved: ResolvedMap, xk, gauss_nodes):
    """Gauss order for each piece [xk_j, xk_j+1] from the resolved degree of the piece holding it."""
    if gauss_nodes:
        return np.full(xk.size - 1, int(gauss_nodes))
    edges, degrees = resolved.edges, resolved.degrees
    span = edges[-1] - edges[0]
    deg = np.where(np.diff(edges) > NARROW_PIECE_FRACTION * span, degrees, 0)  # kink holders: any rule
    mid = 0.5 * xk[:-1] + 0.5 * xk[1:]
    idx = np.clip(np.searchsorted(edges, mid, side="right") - 1, 0, deg.size - 1)
    return GAUSS_BASE_NODES + GAUSS_NODES_PER_DEGREE * deg[idx]


def static_sidf(f_odd, A, resolved: ResolvedMap, gauss_nodes=None, on_nonfinite=None,
                cycle_mean=False):
    """``N(A)`` of the odd map ``f_odd`` for positive amplitudes, without a loop over amplitudes.

    Every (amplitude, piece) pair whose theta-segment is not empty is integrated
    with the Gauss rule its piece needs; pairs are grouped by rule (a loop over
    at most ``RESOLVE_DEGREE + 1`` rule sizes) and summed per amplitude with
    ``np.bincount``.

    Parameters
    ----------
    f_odd : callable
        Vectorized odd map (or, with ``cycle_mean``, even map).
    A : ndarray, 1-D
        Amplitudes ``> 0`` (input unit), with ``max(A)`` inside ``resolved``.
    resolved : ResolvedMap
        Pieces of ``[0, max(A)]`` on which ``f_odd`` is smooth (:func:`resolve_map`).
    gauss_nodes : int, optional
        Fixed Gauss-Legendre nodes per segment (default: from each piece's degree).
    on_nonfinite : callable, optional
        Called with ``(x, amplitude)`` when the map returns NaN/inf; should raise.
    cycle_mean : bool, default False
        Return the even map's cycle mean ``<g(A sin theta)>`` (output unit) instead.

    Returns
    -------
    ndarray
        ``N(A)`` (output unit / input unit), real, shape of ``A``.

    Examples
    --------
    >>> import numpy as np
    >>> from dfhunt.engine.resolve import resolve_map
    >>> sat = lambda x: np.clip(x, -1, 1)
    >>> A = np.array([0.5, 2.0])
    >>> static_sidf(sat, A, resolve_map(sat, 0.0, 2.0)).round(12).tolist()
    [1.0, 0.608997781044]
    """
    edges = resolved.edges
    amax = A.max()
    # keep piece edges below max(A) (and the one closing the range)
    inner = edges[(edges > 0) & (edges < amax)]
    xk = np.concatenate([[0.0], inner, [amax]])
    nodes = _piece_nodes(resolved, xk, gauss_nodes)
    # amplitudes in chunks of at most CHUNK_SAMPLES map samples (an amplitude samples every
    # piece below it at most once): memory is bounded whatever the number of amplitudes, and
    # each amplitude's segments and rules are the same in any chunk, so the result depends on the
    # chunking only through rounding (BLAS may sum a row's Gauss nodes in another order: ~1 ulp)
    per_amplitude = int(nodes.sum()) + nodes.size + 1
    step = max(1, CHUNK_SAMPLES // per_amplitude)
    if A.size <= step:
        return _static_sidf_chunk(f_odd, A, xk, nodes, on_nonfinite, cycle_mean)
    out = np.empty(A.size)
    for k in range(0, A.size, step):  # chunks of amplitudes, each vectorized
        out[k:k + step] = _static_sidf_chunk(f_odd, A[k:k + step], xk, nodes, on_nonfinite, cycle_mean)
    return out


def _static_sidf_chunk(f_odd, A, xk, nodes, on_nonfinite, cycle_mean):
    """:func:`static_sidf` on one chunk of amplitudes, with the pieces ``xk`` and their rules ``nodes``."""
    s = np.minimum(xk[None, :] / A[:, None], 1.0)
    th = np.arcsin(s)
    th[:, -1] = 0.5 * np.pi
    h = np.diff(th, axis=1)
    ia, jp = np.nonzero(h > 0)
    total = np.zeros(A.size)
    for n in np.unique(nodes[jp]):
        sel = nodes[jp] == n
        i, j = ia[sel], jp[sel]
        u, w = gauss_legendre_01(int(n))
        hh = h[i, j]
        t = th[i, j][:, None] + hh[:, None] * u
        st = np.sin(t)
        x = A[i][:, None] * st
        with np.errstate(all="ignore"):  # a non-finite output is refused just below, naming x and A
            y = np.asarray(f_odd(x), dtype=float)
        if not np.all(np.isfinite(y)):
            bad = ~np.isfinite(y)
            k = i[np.nonzero(bad.any(axis=1))[0][0]]
            if on_nonfinite is not None:
                on_nonfinite(x[bad], A[k])
            raise BlockEvaluationError(f"non-finite output at amplitude {A[k]!r}")
        integrand = y if cycle_mean else y * st
        total += np.bincount(i, weights=(integrand @ w) * hh, minlength=A.size)
    if cycle_mean:
        return (2.0 / np.pi) * total
    return (4.0 / np.pi) * total / A


def cycle_mean(g, amplitude, *, breakpoints=(), name="map"):
    """Cycle mean ``<g(A sin theta)>`` of a vectorized map over one period (output unit).

    The equivalent gain of a gain-scheduled term, e.g. the report's yaw
    gravitational stiffness ``K_a*`` (errata item 6) or its secant-conicity
    ``alpha_e*`` (errata item 5) — *not* a first-harmonic describing function.
    Same machinery as the SIDF: the even part of ``g`` is resolved once in x and
    integrated over theta with Gauss-Legendre rules.

    Parameters
    ----------
    g : callable
        Vectorized map.
    amplitude : array_like
        ``A >= 0``; ``A = 0`` gives ``g(0)``.
    breakpoints : sequence of float
        Values ``>= 0`` of ``|x|`` where ``g`` is non-smooth (optional).

    Examples
    --------
    >>> import numpy as np
    >>> cycle_mean(lambda x: x**2, [0.0, 2.0]).round(14).tolist()   # A^2 / 2
    [0.0, 2.0]
    """
    A = as_amplitudes(amplitude, "amplitude")
    shape = A.shape
    a = A.ravel()
    out = np.empty(a.shape)
    zero = a == 0
    if zero.any():
        out[zero] = float(np.asarray(g(np.zeros(1)))[0])
    if (~zero).any():
        ap = a[~zero]

        def g_even(x):
            return 0.5 * (g(x) + g(-x))

        def nonfinite(x, *amp):
            raise BlockEvaluationError(
                f"{name!r} produced non-finite output at input x = {np.ravel(x)[0]!r}."
            )

        res = resolve_map(g_even, 0.0, float(ap.max()), seeds=breakpoints, on_nonfinite=nonfinite,
                          scale=map_scale(g, float(ap.max()), nonfinite))
        out[~zero] = static_sidf(g_even, ap, res, on_nonfinite=nonfinite, cycle_mean=True)
    return out.reshape(shape)

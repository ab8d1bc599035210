"""Sinusoidal-input and dual-input describing functions, computed numerically.

The sinusoidal-input describing function (SIDF) of a block driven by
``x = A sin(theta)`` is the complex gain of the first harmonic of its output,

.. math:: N(A) = \\frac{b_1 + j a_1}{A},\\qquad
          b_1 = \\frac{1}{\\pi}\\int_0^{2\\pi} y \\sin\\theta\\, d\\theta,\\quad
          a_1 = \\frac{1}{\\pi}\\int_0^{2\\pi} y \\cos\\theta\\, d\\theta,

the convention of :func:`control.describing_function` (a phase lag gives
``Im N < 0``).  For a static map ``y = f(x)`` the cosine part vanishes exactly
(``f(A sin) cos`` is the derivative of a periodic function) and the even part of
``f`` has no fundamental, so

.. math:: N(A) = \\frac{4}{\\pi A}\\int_0^{\\pi/2} f_o(A\\sin\\theta)\\sin\\theta\\,d\\theta,
          \\qquad f_o(x) = \\tfrac12 (f(x) - f(-x)).

How the integral is computed
----------------------------
The map depends on ``x`` only, whatever the amplitude, so its non-smooth points
are located **once** on ``[0, max(A)]`` and shared by every amplitude:

1. *Resolution in x* (:func:`resolve_map`).  ``f_o`` is sampled at
   ``RESOLVE_DEGREE + 1`` Chebyshev points on each piece of ``[0, max(A)]``; a
   piece whose trailing Chebyshev coefficients fall below ``RESOLVE_RTOL`` of
   its scale is *resolved* (``f_o`` is a polynomial there to rounding), the
   others are cut into ``SPLIT_FACTOR`` pieces — all unresolved pieces at once,
   no loop over amplitudes.  A kink keeps splitting its piece until it is
   pinned to ``KINK_WIDTH`` (1e-8) of its position, where the quadrature error
   it leaves is of order ``1e-16``; a jump (whose Chebyshev tail never shrinks)
   goes on to ``MIN_PIECE_FRACTION`` and is collapsed to one breakpoint.
   Breakpoints a block declares seed the pieces, so declared kinks cost nothing.
   Adjacent pieces whose union is still resolved are merged.
2. *Quadrature in theta.*  Each piece edge ``x_k < A`` becomes the breakpoint
   ``theta_k = arcsin(x_k/A)``; on each segment the integrand is smooth and a
   Gauss-Legendre rule of ``GAUSS_BASE_NODES + GAUSS_NODES_PER_DEGREE * degree``
   nodes (degree = the Chebyshev degree its piece needed) integrates it to
   rounding.  Only non-empty (amplitude, segment) pairs are evaluated, all
   amplitudes in one array operation per rule size.

Why not a fine uniform grid with Richardson extrapolation?  For a kinked map the
trapezoidal error of a uniform theta-grid is ``O(h^2)`` with a coefficient that
oscillates with the kink's position relative to the grid, so extrapolation does
not cancel it; reaching ``1e-6`` on ``np.clip(x, -1, 1)`` over ``logspace(-1, 2)``
needs thousands of samples per amplitude.  Locating the kink once costs about
fifty vectorized sweeps of 17 points and then every amplitude is exact to about
``1e-15`` with a few dozen samples (measured in ``benchmarks/bench_describing_function.py``
and ``tests/engine/test_describing.py``).

Memory blocks (hysteresis, backlash) are stepped through the sample sequence of
whole cycles, every amplitude with its own state, starting from the block's
initial state; warm-up cycles are repeated until the state at the end of a
cycle equals the state at its start (the steady-state periodic response) and
the last cycle is integrated.  N(A) therefore never depends on which other
amplitudes were computed.  Segment edges (the extrema of the input and any
switching angles the block declares) are stepped through too, with zero weight,
so a rate-independent block sees the true extrema.  Switching angles a block
does not declare are located by refining the non-smooth segments of the steady
cycle (see ``_memory_sidf``).

Frequency-dependent blocks ``y = f(x, xdot)`` are integrated over the whole
cycle with ``x = A sin(theta)``, ``xdot = A omega cos(theta)``.
"""

from __future__ import annotations

import warnings
from dataclasses import dataclass, field
from functools import lru_cache
from typing import ClassVar, Mapping

import numpy as np

from .._validation import as_amplitudes, check_kwargs
from ..results import TabularResult

__all__ = [
    "describing_function",
    "describing_function_curve",
    "DescribingFunctionCurve",
    "cycle_mean",
    "dual_input_describing_function",
    "resolve_map",
    "ResolvedMap",
    "BlockEvaluationError",
    "DF_METHODS",
    "RESOLVE_DEGREE",
    "RESOLVE_RTOL",
    "MIN_PIECE_FRACTION",
    "MAX_PIECES",
    "GAUSS_BASE_NODES",
    "GAUSS_NODES_PER_DEGREE",
    "CYCLE_GAUSS_NODES",
    "CYCLE_SUBSEGMENTS",
    "MAX_WARMUP_CYCLES",
]

#: Degree of the Chebyshev interpolant that decides whether a map is smooth on a piece.
RESOLVE_DEGREE = 16
#: Trailing Chebyshev coefficients below this fraction of the piece's scale mean "resolved".
RESOLVE_RTOL = 2e-15
#: Pieces narrower than this fraction of the input range are not split further (a jump).
MIN_PIECE_FRACTION = 1e-13
#: An unresolved piece is cut into this many equal pieces (fewer sweeps to pin a kink down).
SPLIT_FACTOR = 8
#: Pieces narrower than this fraction of the range (kink holders) do not set the quadrature order.
NARROW_PIECE_FRACTION = 1e-8
#: A map evaluated with rounding noise (e.g. a high-degree polynomial with large, cancelling
#: coefficients) never resolves to RESOLVE_RTOL: a piece whose relative Chebyshev tail is below
#: NOISE_RTOL and no longer shrinks (more than NOISE_PLATEAU of its parent's after a split) is
#: accepted as resolved to the map's own noise level.  A kink's tail shrinks with the piece's
#: width and a jump's stays large, so neither is mistaken for noise.
NOISE_RTOL = 1e-9
NOISE_PLATEAU = 0.5
#: A piece's scale is at least this fraction of the map's largest value (see ``_resolution``).
VSCALE_FLOOR = 1e-3
#: Samples of the map on [-max(A), max(A)] that measure its magnitude (see ``resolve_map(scale=)``).
SCALE_SAMPLES = 33
#: Rounds of pairwise merging of adjacent pieces (each round can halve their number).
MAX_MERGE_ROUNDS = 16
#: A piece narrower than KINK_WIDTH times its distance from 0 whose relative Chebyshev tail is
#: below KINK_TAIL_RTOL holds a kink (a jump's tail stays large): its quadrature error is of
#: order (KINK_WIDTH)^2 relative, below rounding, so it is not split further.
KINK_WIDTH = 1e-8
KINK_TAIL_RTOL = 1e-6
#: Safety cap on the number of pieces (a noisy map would otherwise split without end).
MAX_PIECES = 4096
#: Gauss-Legendre nodes per theta-segment: base + per_degree * (Chebyshev degree of the map).
GAUSS_BASE_NODES = 10
GAUSS_NODES_PER_DEGREE = 2
#: Gauss-Legendre nodes per segment on the full-cycle paths (memory, frequency-dependent blocks).
CYCLE_GAUSS_NODES = 24
#: Segments per quarter cycle on the full-cycle paths when a block declares no switching angles.
CYCLE_SUBSEGMENTS = 8
#: Most warm-up cycles a memory block may need to reach its periodic steady state.
MAX_WARMUP_CYCLES = 32
#: Most refinements of the steady cycle of a memory block that declares no switching angles.
MAX_CYCLE_REFINEMENTS = 16
#: A cycle segment is resolved when its trailing Legendre coefficients are below this fraction
#: of the output's scale ...
CYCLE_RTOL = 1e-13
#: ... and its Legendre series matches the samples at its two ends to this fraction of the scale,
#: ... or when it is narrower than this (rad): a switching instant located to rounding.
CYCLE_MIN_WIDTH = 1e-12
EDGE_RTOL = 1e-10
#: Most cycle segments refined at once (all amplitudes); beyond it the result is flagged.
MAX_CYCLE_SEGMENTS = 200_000
#: Relative step of the central difference giving N_B at zero bias (Richardson-extrapolated).
BIAS_DERIVATIVE_STEP = 1e-3


class BlockEvaluationError(ValueError):
    """A block produced non-finite output; the message names the block and the amplitude."""


# ---------------------------------------------------------------------------
# quadrature rules
# ---------------------------------------------------------------------------
@lru_cache(maxsize=None)
def _gauss01(n: int):
    """Gauss-Legendre nodes and weights on [0, 1]."""
    x, w = np.polynomial.legendre.leggauss(n)
    return 0.5 * (x + 1.0), 0.5 * w


@lru_cache(maxsize=None)
def _chebyshev_rule(n: int):
    """Chebyshev points of the second kind on [-1, 1] (descending) and the values->coefficients matrix."""
    k = np.arange(n + 1)
    x = np.cos(np.pi * k / n)
    T = np.cos(np.pi * np.outer(k, k) / n) * (2.0 / n)
    T[:, 0] *= 0.5
    T[:, -1] *= 0.5
    T[0, :] *= 0.5
    T[-1, :] *= 0.5
    return x, T


def _gauss_nodes_for_degree(degree: int) -> int:
    return GAUSS_BASE_NODES + GAUSS_NODES_PER_DEGREE * int(degree)


# ---------------------------------------------------------------------------
# resolution of a map in x
# ---------------------------------------------------------------------------
class ResolvedMap:
    """Pieces of an input interval on which a map is smooth (see :func:`resolve_map`).

    Attributes
    ----------
    edges : ndarray
        Sorted piece edges (input unit), ``edges[0] = lo``, ``edges[-1] = hi``.
    degrees : ndarray of int
        Chebyshev degree needed on each piece (``len(edges) - 1`` entries).
    singular : ndarray
        Input values where the map was found non-smooth (kinks resolved by
        narrow pieces are reported by their piece midpoints; collapsed jumps too).
    first_coefficients : ndarray
        Chebyshev coefficients of the map on the first piece (for derivatives at ``lo``).
    certified : bool
        False when :data:`MAX_PIECES` stopped the splitting (accuracy not certified).
    """

    def __init__(self, edges, degrees, singular, first_coefficients, certified):
        self.edges = edges
        self.degrees = degrees
        self.singular = singular
        self.first_coefficients = first_coefficients
        self.certified = certified

    @property
    def degree(self) -> int:
        """Largest Chebyshev degree over the pieces, ignoring the narrow pieces that hold a kink.

        A kink's piece is about ``1e-8`` of its position wide: its quadrature error
        is below rounding whatever the rule, so it must not dictate the rule.
        """
        if not self.degrees.size:
            return 0
        width = np.diff(self.edges)
        wide = width > NARROW_PIECE_FRACTION * (self.edges[-1] - self.edges[0])
        return int(self.degrees[wide].max()) if wide.any() else int(self.degrees.max())

    def slope_at_lo(self) -> float:
        """Derivative of the map at ``edges[0]`` from the first piece's Chebyshev series."""
        c = self.first_coefficients
        j = np.arange(c.size)
        dT = (-1.0) ** (j + 1) * j**2  # T_j'(-1)
        half = 0.5 * (self.edges[1] - self.edges[0])
        return float(np.dot(c, dT) / half)


def _cheb_fit(f, a, b, n):
    """Sample f at Chebyshev points on each [a_i, b_i]; return samples, coefficients, x."""
    xs, T = _chebyshev_rule(n)
    mid = 0.5 * (a + b)
    half = 0.5 * (b - a)
    x = mid[:, None] + half[:, None] * xs[None, ::-1]  # ascending
    y = np.asarray(f(x), dtype=float)
    if y.shape != x.shape:
        raise ValueError(
            f"the map returned shape {y.shape} for an input of shape {x.shape}; a block map "
            "must be vectorized (any shape in, same shape out)."
        )
    c = y[:, ::-1] @ T.T
    return x, y, c


def _resolution(c, y, rtol, floor=0.0):
    """(resolved mask, degree, relative tail) per row from Chebyshev coefficients.

    The scale of a piece is its own largest sample, but never less than
    ``floor`` (``VSCALE_FLOOR`` times the largest sample of the whole map): a map
    that vanishes beside a kink (a dead zone) is otherwise self-similar there and
    would never resolve.
    """
    vscale = np.maximum(np.max(np.abs(y), axis=1), floor)
    small = np.abs(c) <= rtol * vscale[:, None]
    resolved = small[:, -3:].all(axis=1)
    big = ~small
    n = c.shape[1] - 1
    anybig = big.any(axis=1)
    deg = np.where(anybig, n - np.argmax(big[:, ::-1], axis=1), 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        rel_tail = np.where(vscale > 0, np.max(np.abs(c[:, -3:]), axis=1) / vscale, 0.0)
    return resolved, deg, rel_tail


def resolve_map(f, lo: float, hi: float, *, seeds=(), rtol: float = RESOLVE_RTOL,
                scale: float = 0.0, on_nonfinite=None) -> ResolvedMap:
    """Split ``[lo, hi]`` into pieces on which the vectorized map ``f`` is smooth.

    Parameters
    ----------
    f : callable
        Vectorized map (any shape in, same shape out).
    lo, hi : float
        Input interval, ``lo < hi``.
    seeds : sequence of float, optional
        Known breakpoints (kinks, jumps): they start as piece edges and are never merged away.
    rtol : float
        Resolution tolerance (see :data:`RESOLVE_RTOL`).
    scale : float, optional
        Typical magnitude of the quantity ``f`` is derived from (e.g. of the map
        whose odd part ``f`` is): piece scales are floored at ``VSCALE_FLOOR``
        times it, so an ``f`` that is rounding noise (the odd part of an even
        map) resolves at once instead of splitting without end.
    on_nonfinite : callable, optional
        Called with the offending input values when ``f`` returns NaN/inf; must raise.

    Returns
    -------
    ResolvedMap
    """
    n = RESOLVE_DEGREE
    hscale = max(abs(lo), abs(hi)) or 1.0
    min_width = MIN_PIECE_FRACTION * hscale
    seeds = np.asarray(seeds, dtype=float).ravel()
    seeds = seeds[(seeds > lo) & (seeds < hi)]
    edges0 = np.unique(np.concatenate([[lo, hi], seeds]))
    a, b = edges0[:-1], edges0[1:]
    parent_tail = np.full(a.size, np.inf)
    out_a, out_b, out_deg, out_sing, out_pin = [], [], [], [], []
    certified = True
    first_c = None
    vmax = float(scale)
    n_done = 0
    while a.size:
        if a.size + n_done > MAX_PIECES:
            certified = False
            warnings.warn(
                f"describing function: the map did not resolve into fewer than {MAX_PIECES} smooth "
                "pieces (is it noisy?); the result is not certified. Declare its breakpoints or "
                "pass a larger `rtol`.",
                RuntimeWarning,
                stacklevel=3,
            )
            out_a.append(a)
            out_b.append(b)
            out_deg.append(np.full(a.size, n))
            out_sing.append(np.zeros(a.size, bool))
            out_pin.append(np.zeros(a.size, bool))
            break
        x, y, c = _cheb_fit(f, a, b, n)
        if not np.all(np.isfinite(y)):
            bad = x[~np.isfinite(y)]
            if on_nonfinite is not None:
                on_nonfinite(bad)
            raise BlockEvaluationError(f"the map returned non-finite output at x = {bad.ravel()[0]!r}")
        vmax = max(vmax, float(np.max(np.abs(y))))
        resolved, deg, rel_tail = _resolution(c, y, rtol, VSCALE_FLOOR * vmax)
        tiny = (b - a) <= min_width
        # rounding noise in the map's evaluation: the tail stopped shrinking at a tiny level
        noisy = (rel_tail <= NOISE_RTOL) & (rel_tail > NOISE_PLATEAU * parent_tail)
        resolved |= noisy
        # a kink pinned to KINK_WIDTH of its position: the rest of its error is below rounding
        pinned = ((b - a) <= KINK_WIDTH * np.maximum(np.abs(a), np.abs(b))) & (rel_tail <= KINK_TAIL_RTOL)
        pinned &= ~resolved
        resolved |= pinned
        done = resolved | tiny
        if first_c is None or (a.size and a[0] == lo and done[0]):
            if a[0] == lo and done[0]:
                first_c = c[0].copy()
        out_a.append(a[done])
        out_b.append(b[done])
        out_deg.append(deg[done])
        out_sing.append(tiny[done] & ~resolved[done])
        out_pin.append(pinned[done])
        n_done += int(done.sum())
        ua, ub = a[~done], b[~done]
        cuts = ua[:, None] + (ub - ua)[:, None] * (np.arange(SPLIT_FACTOR + 1) / SPLIT_FACTOR)
        cuts[:, -1] = ub
        a, b = cuts[:, :-1].ravel(), cuts[:, 1:].ravel()
        parent_tail = np.repeat(rel_tail[~done], SPLIT_FACTOR)
    A = np.concatenate(out_a)
    B = np.concatenate(out_b)
    D = np.concatenate(out_deg).astype(int)
    S = np.concatenate(out_sing)
    Pn = np.concatenate(out_pin)
    order = np.argsort(A)
    A, B, D, S, Pn = A[order], B[order], D[order], S[order], Pn[order]
    # the edges of a pinned kink's piece are never merged away
    fixed = np.concatenate([[lo, hi], seeds, A[Pn], B[Pn]])
    if first_c is None:  # pragma: no cover - only when MAX_PIECES stopped before lo resolved
        _, _, cc = _cheb_fit(f, A[:1], B[:1], n)
        first_c = cc[0]
    edges = np.concatenate([A, B[-1:]])
    protected = np.zeros(edges.size, bool)
    protected[[0, -1]] = True
    protected[np.isin(edges, fixed)] = True
    singular = []
    # a piece that never resolved (a jump) is collapsed to its midpoint
    if S.any():
        keep_piece = ~S
        mids = 0.5 * (A[S] + B[S])
        singular.extend(mids.tolist())
        new_edges = np.concatenate([A[keep_piece], B[keep_piece], mids])
        edges = np.unique(new_edges)
        D = _degrees_on(edges, A, B, D)
        protected = np.isin(edges, np.concatenate([fixed, mids]))
    edges, D = _merge(f, edges, D, protected, rtol, hi - lo, VSCALE_FLOOR * vmax)
    # narrow pieces left after merging hold a kink: report their midpoints
    narrow = np.diff(edges) <= NARROW_PIECE_FRACTION * (hi - lo)
    singular.extend((0.5 * (edges[:-1] + edges[1:]))[narrow].tolist())
    return ResolvedMap(edges, D, np.unique(np.array(singular, dtype=float)), first_c, certified)


def _degrees_on(edges, A, B, D):
    """Degree of each new piece [edges_i, edges_i+1]: the degree of the old piece holding its middle."""
    mid = 0.5 * (edges[:-1] + edges[1:])
    idx = np.clip(np.searchsorted(A, mid, side="right") - 1, 0, D.size - 1)
    return D[idx]


def _merge(f, edges, degrees, protected, rtol, span, floor):
    """Merge adjacent pieces whose union is resolved without raising the quadrature degree."""
    wide = np.diff(edges) > NARROW_PIECE_FRACTION * span
    dmax = int(degrees[wide].max()) if wide.any() else int(degrees.max(initial=0))
    n = RESOLVE_DEGREE
    # first try each whole run of pieces between protected edges (kinks, jumps, seeds): one sweep
    starts = np.nonzero(protected)[0]
    runs = [(i, j) for i, j in zip(starts[:-1], starts[1:]) if j - i > 1]
    if runs:
        ri = np.array(runs)
        _, y, c = _cheb_fit(f, edges[ri[:, 0]], edges[ri[:, 1]], n)
        ok, deg, _ = _resolution(c, y, rtol, floor)
        ok &= (deg <= dmax) & np.all(np.isfinite(y), axis=1)
        if ok.any():
            keep = np.ones(edges.size, bool)
            new_deg = degrees.copy()
            for (i, j), good, d in zip(runs, ok, deg):  # loop over runs of pieces
                if good:
                    keep[i + 1:j] = False
                    new_deg[i] = d
            degrees = new_deg[keep[:-1]]
            edges, protected = edges[keep], protected[keep]
    for _ in range(MAX_MERGE_ROUNDS):
        if edges.size <= 2:
            break
        cand = np.nonzero(~protected[1:-1])[0]  # left piece index of each removable interior edge
        if cand.size == 0:
            break
        a, b = edges[cand], edges[cand + 2]
        _, y, c = _cheb_fit(f, a, b, n)
        ok, deg, _ = _resolution(c, y, rtol, floor)
        ok &= (deg <= dmax) & np.all(np.isfinite(y), axis=1)
        if not ok.any():
            break
        remove, union_deg = [], []
        last = -2
        for i, good, d in zip(cand, ok, deg):  # greedy, non-overlapping (loop over pieces)
            if good and i > last + 1:
                remove.append(i + 1)
                union_deg.append(d)
                last = i
        remove = np.array(remove)
        degrees = degrees.copy()
        degrees[remove - 1] = union_deg
        keep_piece = np.ones(degrees.size, bool)
        keep_piece[remove] = False
        degrees = degrees[keep_piece]
        keep = np.ones(edges.size, bool)
        keep[remove] = False
        edges, protected = edges[keep], protected[keep]
    return edges, degrees


# ---------------------------------------------------------------------------
# static sinusoidal-input describing function
# ---------------------------------------------------------------------------
def _piece_nodes(resolved: ResolvedMap, xk, gauss_nodes):
    """Gauss order for each piece [xk_j, xk_j+1] from the resolved degree of the piece holding it."""
    if gauss_nodes:
        return np.full(xk.size - 1, int(gauss_nodes))
    edges, degrees = resolved.edges, resolved.degrees
    span = edges[-1] - edges[0]
    deg = np.where(np.diff(edges) > NARROW_PIECE_FRACTION * span, degrees, 0)  # kink holders: any rule
    mid = 0.5 * (xk[:-1] + xk[1:])
    idx = np.clip(np.searchsorted(edges, mid, side="right") - 1, 0, deg.size - 1)
    return GAUSS_BASE_NODES + GAUSS_NODES_PER_DEGREE * deg[idx]


def _static_sidf(f_odd, A, resolved: ResolvedMap, gauss_nodes=None, on_nonfinite=None,
                 cycle_mean=False):
    """N(A) of the odd map f_odd for positive amplitudes A (1-D), without a loop over amplitudes.

    Every (amplitude, piece) pair whose theta-segment is not empty is integrated
    with the Gauss rule its piece needs; pairs are grouped by rule (a loop over
    at most ``RESOLVE_DEGREE + 1`` rule sizes) and summed per amplitude with
    ``np.bincount``.  With ``cycle_mean`` the even map's cycle mean
    ``<g(A sin theta)>`` instead.
    """
    edges = resolved.edges
    amax = A.max()
    # keep piece edges below max(A) (and the one closing the range)
    inner = edges[(edges > 0) & (edges < amax)]
    xk = np.concatenate([[0.0], inner, [amax]])
    s = np.minimum(xk[None, :] / A[:, None], 1.0)
    th = np.arcsin(s)
    th[:, -1] = 0.5 * np.pi
    h = np.diff(th, axis=1)
    nodes = _piece_nodes(resolved, xk, gauss_nodes)
    ia, jp = np.nonzero(h > 0)
    total = np.zeros(A.size)
    for n in np.unique(nodes[jp]):
        sel = nodes[jp] == n
        i, j = ia[sel], jp[sel]
        u, w = _gauss01(int(n))
        hh = h[i, j]
        t = th[i, j][:, None] + hh[:, None] * u
        st = np.sin(t)
        x = A[i][:, None] * st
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
                          scale=_map_scale(g, float(ap.max()), nonfinite))
        out[~zero] = _static_sidf(g_even, ap, res, on_nonfinite=nonfinite, cycle_mean=True)
    return out.reshape(shape)


# ---------------------------------------------------------------------------
# full-cycle paths: memory and frequency-dependent blocks
# ---------------------------------------------------------------------------
def _cycle_edges(A, theta_breaks):
    """Sorted segment edges over [0, 2 pi] per amplitude, shape (nA, k)."""
    nA = A.size
    base = np.linspace(0.0, 2.0 * np.pi, 4 * CYCLE_SUBSEGMENTS + 1)
    if theta_breaks is None:
        return np.broadcast_to(base, (nA, base.size)).copy(), False
    tb = np.asarray(theta_breaks, dtype=float).reshape(nA, -1)
    tb = np.where(np.isfinite(tb), np.mod(tb, 2.0 * np.pi), 0.0)  # absent -> 0 (zero-length)
    quarters = np.array([0.0, 0.5 * np.pi, np.pi, 1.5 * np.pi, 2.0 * np.pi])
    e = np.concatenate([np.broadcast_to(quarters, (nA, 5)), tb], axis=1)
    return np.sort(e, axis=1), True


def _cycle_samples(edges, n):
    """Sample angles (edge + Gauss nodes per segment) and weights; shape (nA, nseg*(n+1))."""
    u, w = _gauss01(n)
    h = np.diff(edges, axis=1)
    left = edges[:, :-1]
    t = np.concatenate([left[..., None], left[..., None] + h[..., None] * u], axis=2)
    wt = np.concatenate([np.zeros(h.shape + (1,)), h[..., None] * w], axis=2)
    nA = edges.shape[0]
    return t.reshape(nA, -1), wt.reshape(nA, -1)


def _project(y, t, wt, A):
    b1 = np.sum(y * np.sin(t) * wt, axis=1) / np.pi
    a1 = np.sum(y * np.cos(t) * wt, axis=1) / np.pi
    return (b1 + 1j * a1) / A


def _states_equal(s0, s1):
    if isinstance(s0, tuple):
        return all(_states_equal(p, q) for p, q in zip(s0, s1))
    s0, s1 = np.asarray(s0), np.asarray(s1)
    scale = max(float(np.max(np.abs(s0), initial=0.0)), float(np.max(np.abs(s1), initial=0.0)), 1e-300)
    return bool(np.all(np.abs(s0 - s1) <= 1e-13 * scale))


@lru_cache(maxsize=None)
def _legendre_matrix(n: int):
    """Values at the n Gauss nodes -> Legendre coefficients (exact for degree < n)."""
    u, w = _gauss01(n)
    V = np.polynomial.legendre.legvander(2.0 * u - 1.0, n - 1)  # (n, n)
    return (V * (2.0 * w)[:, None]).T * ((2 * np.arange(n) + 1) / 2.0)[:, None]


def _state_take(state, idx):
    """Entries ``idx`` of a batch state (ndarray or tuple of ndarrays)."""
    if isinstance(state, tuple):
        return tuple(np.asarray(c)[idx] for c in state)
    return np.asarray(state)[idx]


def _state_stack(states, axis=1):
    if isinstance(states[0], tuple):
        return tuple(np.stack([np.asarray(s[k]) for s in states], axis=axis) for k in range(len(states[0])))
    return np.stack([np.asarray(s) for s in states], axis=axis)


def _step_through(block, x, state, record_every=None):
    """Step a batch through the columns of x; optionally record the state before every k-th column."""
    y = np.empty_like(x)
    recorded = []
    for j in range(x.shape[1]):  # time steps, each vectorized over the batch
        if record_every is not None and j % record_every == 0:
            recorded.append(state)
        y[:, j], state = block._step(x[:, j], state)
    return y, state, recorded


def _steady_cycle(block, x, state, n_edge):
    """Cycles of the samples x until the state is periodic; states before each segment's edge."""
    for _ in range(MAX_WARMUP_CYCLES + 1):
        start = state
        y, state, rec = _step_through(block, x, state, n_edge)
        if _states_equal(start, state):
            return y, rec
    raise RuntimeError(
        f"block {block.name!r} did not reach a periodic steady state within "
        f"{MAX_WARMUP_CYCLES} cycles; its describing function is undefined."
    )


def _memory_sidf(block, A, omega):
    """Steady-state first harmonic of a memory block, every amplitude stepped in parallel.

    The steady cycle is found on segments bounded by the input's extrema, the
    declared switching angles (exact) or, without them, ``CYCLE_SUBSEGMENTS``
    per quarter.  In the latter case every segment whose output is not resolved
    by its Legendre series (or does not match the samples at its ends) — a
    switching instant inside — is cut into ``SPLIT_FACTOR`` pieces that are
    stepped again *from the state at the segment's start*, all such segments of
    all amplitudes as one batch, until each is resolved or narrower than
    ``CYCLE_MIN_WIDTH``.  This needs the block to be rate-independent: stepping
    a monotone stretch of input through more samples gives the same state
    (relays, play and stop operators, Preisach models).
    """
    n = CYCLE_GAUSS_NODES
    tb = block._cycle_breakpoints(A, omega)
    edges, declared = _cycle_edges(A, tb)
    t, wt = _cycle_samples(edges, n)
    x = A[:, None] * np.sin(t)
    y, rec = _steady_cycle(block, x, block._initial_state(np.zeros(A.shape)), n + 1)
    _check_output(block, y, A)
    if declared:
        return _project(y, t, wt, A)
    nseg = edges.shape[1] - 1
    holder = {"state": _state_take(_state_stack(rec), (np.repeat(np.arange(A.size), nseg),
                                                       np.tile(np.arange(nseg), A.size)))}

    def children(q, amp_q, tt):
        """Step the pieces of segments q from the states at their starts (one batch)."""
        xq = A[amp_q, None] * np.sin(tt.reshape(q.size, -1))
        yq, _, rq = _step_through(block, xq, _state_take(holder["state"], q), n + 1)
        S = tt.shape[1]
        holder["state"] = _state_take(_state_stack(rq), (np.repeat(np.arange(q.size), S),
                                                         np.tile(np.arange(S), q.size)))
        return yq

    return _refine_cycle(block, A, edges, y, children)


def _refine_cycle(block, A, edges, y, children):
    """Adaptive full-cycle quadrature: cut segments whose output is not smooth until it is.

    ``y`` holds the samples (edge + Gauss nodes per segment) of the cycle on
    ``edges``; ``children(q, amp_q, tt)`` returns the samples at the angles
    ``tt`` (shape ``(Q, SPLIT_FACTOR, n + 1)``) of the pieces of the segments
    ``q``.  A segment is final when its Legendre tail is below ``CYCLE_RTOL``,
    its series matches the samples at both ends to ``EDGE_RTOL`` (a jump just
    beyond the last node is caught there), it is narrower than
    ``CYCLE_MIN_WIDTH``, or its misfit is rounding noise that stopped shrinking.
    Only segments made by the last cut are examined; final ones are summed at once.
    """
    n = CYCLE_GAUSS_NODES
    u, w = _gauss01(n)
    L = _legendre_matrix(n)
    alt = (-1.0) ** np.arange(n)
    nA, nseg = A.size, edges.shape[1] - 1
    vscale = np.maximum(np.max(np.abs(y), axis=1), np.finfo(float).tiny)
    Ys = y.reshape(nA, nseg, n + 1)
    # flat list of segments: amplitude, start angle, width, node outputs, edge outputs
    amp = np.repeat(np.arange(nA), nseg)
    lo = edges[:, :-1].ravel()
    h = np.diff(edges, axis=1).ravel()
    ynodes = Ys[:, :, 1:].reshape(-1, n)
    yl = Ys[:, :, 0].ravel()
    yr = np.concatenate([Ys[:, 1:, 0], y[:, :1]], axis=1).ravel()  # the next edge; 2 pi == 0
    b1 = np.zeros(nA)
    a1 = np.zeros(nA)

    def accumulate(sel):
        tn = lo[sel, None] + h[sel, None] * u
        wn = h[sel, None] * w
        yn = ynodes[sel]
        b1[:] += np.bincount(amp[sel], weights=np.sum(yn * np.sin(tn) * wn, axis=1), minlength=nA)
        a1[:] += np.bincount(amp[sel], weights=np.sum(yn * np.cos(tn) * wn, axis=1), minlength=nA)

    parent_err = np.full(amp.size, np.inf)
    k = np.arange(SPLIT_FACTOR)
    for level in range(MAX_CYCLE_REFINEMENTS + 1):
        c = ynodes @ L.T
        scale = vscale[amp]
        err = np.maximum(np.max(np.abs(c[:, -3:]), axis=1) / CYCLE_RTOL,
                         np.maximum(np.abs(c.sum(axis=1) - yr), np.abs(c @ alt - yl)) / EDGE_RTOL) / scale
        bad = (err > 1.0) & (h > CYCLE_MIN_WIDTH)
        # rounding noise in the block's output: the misfit stopped shrinking at a tiny level
        bad &= ~((err * CYCLE_RTOL <= NOISE_RTOL) & (err > NOISE_PLATEAU * parent_err))
        too_many = bad.sum() * SPLIT_FACTOR > MAX_CYCLE_SEGMENTS
        if bad.any() and (level == MAX_CYCLE_REFINEMENTS or too_many):
            warnings.warn(
                f"block {block.name!r}: the non-smooth instants of its steady cycle were not "
                f"located within {MAX_CYCLE_REFINEMENTS} refinements and {MAX_CYCLE_SEGMENTS} "
                "segments (is its output noisy?); the describing function is not certified. "
                "Declare them with _cycle_breakpoints.",
                RuntimeWarning, stacklevel=5)
            bad[:] = False
        accumulate(~bad)
        if not bad.any():
            break
        q = np.nonzero(bad)[0]
        parent_err = np.repeat(err[q], SPLIT_FACTOR)
        clo = lo[q, None] + h[q, None] * (k / SPLIT_FACTOR)                  # (Q, S)
        ch = np.repeat(h[q, None] / SPLIT_FACTOR, SPLIT_FACTOR, axis=1)
        tt = np.concatenate([clo[..., None], clo[..., None] + ch[..., None] * u], axis=2)  # (Q, S, n+1)
        yq = np.asarray(children(q, amp[q], tt), dtype=float)
        _check_output(block, yq, A[amp[q]])
        yq = yq.reshape(q.size, SPLIT_FACTOR, n + 1)
        yr = np.concatenate([yq[:, 1:, 0], yr[q, None]], axis=1).ravel()
        amp = np.repeat(amp[q], SPLIT_FACTOR)
        lo, h = clo.ravel(), ch.ravel()
        ynodes = yq[:, :, 1:].reshape(-1, n)
        yl = yq[:, :, 0].ravel()
    return (b1 + 1j * a1) / (np.pi * A)


def _rate_sidf(block, A, omega):
    """First harmonic of a frequency-dependent block ``f(x, xdot)`` over one cycle."""
    tb = block._cycle_breakpoints(A, omega)
    edges, declared = _cycle_edges(A, tb)
    t, wt = _cycle_samples(edges, CYCLE_GAUSS_NODES)
    x = A[:, None] * np.sin(t)
    xdot = (A * omega)[:, None] * np.cos(t)
    y = np.asarray(block._map_rate(x, xdot), dtype=float)
    _check_output(block, y, A)
    if declared:
        return _project(y, t, wt, A)

    def children(q, amp_q, tt):
        a, wq = A[amp_q][:, None, None], omega[amp_q][:, None, None]
        return block._map_rate(a * np.sin(tt), a * wq * np.cos(tt))

    return _refine_cycle(block, A, edges, y, children)


def _check_output(block, y, A):
    if not np.all(np.isfinite(y)):
        i = np.nonzero(~np.all(np.isfinite(y), axis=1))[0][0]
        raise BlockEvaluationError(
            f"block {block.name!r} produced non-finite output for the sinusoid of amplitude "
            f"A = {A[i]!r}; check the block's map or restrict the amplitudes."
        )


# ---------------------------------------------------------------------------
# public functions
# ---------------------------------------------------------------------------
def _as_block(obj, breakpoints=None, name=None):
    from .block import Block, FunctionBlock

    if isinstance(obj, Block):
        if breakpoints is not None or name is not None:
            raise ValueError(
                "`breakpoints` and `name` describe a plain callable; a Block declares its own. "
                "Drop them or pass the block's map as a function."
            )
        return obj
    if not callable(obj):
        raise ValueError(
            f"`block_or_callable` must be a dfhunt Block or a vectorized callable; got {type(obj).__name__}."
        )
    return FunctionBlock(obj, breakpoints=() if breakpoints is None else breakpoints,
                         name=name if name is not None else getattr(obj, "__name__", "function"))


def _foreign_df(obj, amplitude):
    """python-control nonlinearities with an analytic (scalar) describing function.

    Their API is scalar, so this evaluates elementwise (a loop over amplitudes in
    *their* code); dfhunt blocks never take this path.
    """
    A = as_amplitudes(amplitude, "amplitude")
    flat = A.ravel()
    out = np.empty(flat.shape, dtype=complex)
    for i, a in enumerate(flat):
        out[i] = complex(obj.describing_function(float(a)))
    return out.reshape(A.shape)


def describing_function(block_or_callable, amplitude, *, omega=None, method: str = "auto",
                        breakpoints=None, name=None, **kwargs):
    """Sinusoidal-input describing function ``N(A)`` of a block or a plain vectorized callable.

    Parameters
    ----------
    block_or_callable : Block or callable
        A :class:`dfhunt.engine.block.Block`; a plain vectorized static map
        ``f(x)`` (any shape in, same shape out); or a python-control
        ``DescribingFunctionNonlinearity`` (its own analytic formula is used).
    amplitude : array_like
        Input amplitudes ``A >= 0`` (block input unit), any shape.
    omega : array_like, optional
        Frequency (rad/s), broadcast against ``amplitude``; required by
        frequency-dependent blocks, ignored (except for broadcasting) by the others.
    method : {'auto', 'closed_form', 'numeric'}
        See :data:`DF_METHODS`.
    breakpoints : sequence of float, optional
        For a plain callable: input values ``>= 0`` where ``f(x)`` or ``f(-x)``
        is non-smooth.  Optional — kinks are located automatically — but
        declared ones cost nothing to find.
    name : str, optional
        For a plain callable: the name used in error messages.

    Returns
    -------
    ndarray of complex
        ``N(A)`` with the broadcast shape of ``amplitude`` (and ``omega``);
        0-d for scalar input.  Unit: output unit / input unit.

    Raises
    ------
    ValueError
        Negative, NaN or infinite amplitudes; amplitudes outside the block's
        validity domain; non-finite block output (:class:`BlockEvaluationError`);
        a missing ``omega`` for a frequency-dependent block.

    Examples
    --------
    >>> import numpy as np
    >>> N = describing_function(lambda x: np.clip(x, -1, 1), [0.5, 2.0])
    >>> N.real.round(12)
    array([1.        , 0.60899778])
    >>> exact = 2 / np.pi * (np.arcsin(0.5) + 0.5 * np.sqrt(0.75))
    >>> bool(abs(N[1] - exact) < 1e-13)
    True
    """
    check_kwargs(kwargs, "describing_function")
    from .block import Block

    if (not isinstance(block_or_callable, Block)
            and hasattr(block_or_callable, "describing_function")
            and breakpoints is None and name is None and method in ("auto", "closed_form")):
        if omega is not None:
            raise ValueError("`omega` is not supported for python-control nonlinearities.")
        return _foreign_df(block_or_callable, amplitude)
    block = _as_block(block_or_callable, breakpoints, name)
    return block.describing_function(amplitude, omega, method=method)


def _map_scale(f, amax, on_nonfinite):
    """Largest |f| on a coarse grid of [-amax, amax]: the magnitude of the map itself."""
    x = np.linspace(-amax, amax, SCALE_SAMPLES)
    y = np.asarray(f(x), dtype=float)
    if not np.all(np.isfinite(y)):
        on_nonfinite(x[~np.isfinite(y)])
    return float(np.max(np.abs(y)))


def _numeric_sidf(block, A, omega):
    """Numeric N for positive in-domain amplitudes A (1-D) and omega (1-D or None)."""
    if block._numeric_describing_function is not None:
        return block._numeric_describing_function(A, omega)
    return _first_harmonic(block, A, omega)


def _first_harmonic(block, A, omega):
    """The first-harmonic engine proper (static, memory or frequency-dependent block)."""
    if block.frequency_dependent:
        return _rate_sidf(block, A, omega)
    if block.memory:
        return _memory_sidf(block, A, omega)
    amax = float(A.max())

    def f_odd(x):
        return 0.5 * (block._map(x) - block._map(-x))

    def nonfinite_x(x, *amp):
        xs = np.ravel(x)
        x0 = float(xs[np.argmin(np.abs(xs))])  # the smallest offending input
        if amp:
            at = f" for the sinusoid of amplitude A = {amp[0]!r}"
        else:  # found while scanning the map: every amplitude >= |x0| reaches it
            bad = A[A >= abs(x0)]
            at = f", reached by the amplitude A = {float(bad.min()) if bad.size else amax!r} and above"
        raise BlockEvaluationError(
            f"block {block.name!r} produced non-finite output at input x = {x0!r}{at}; check the "
            "block's map or restrict the amplitudes."
        )

    resolved = resolve_map(f_odd, 0.0, amax, seeds=block.breakpoints, on_nonfinite=nonfinite_x,
                           scale=_map_scale(block._map, amax, nonfinite_x))
    return _static_sidf(f_odd, A, resolved, block._gauss_nodes(), on_nonfinite=nonfinite_x)


#: Ways of computing ``N(A)``: 'auto' uses a block's closed form when it has one,
#: 'closed_form' insists on it, 'numeric' always integrates (the cross-check route).
DF_METHODS = {
    "auto": lambda block: block._describing_function if block.has_closed_form else None,
    "closed_form": lambda block: block._describing_function,
    "numeric": lambda block: None,
}


def dual_input_describing_function(f, amplitude, bias, *, breakpoints=None, name=None, **kwargs):
    """Bias-plus-sinusoid (dual-input) describing function ``(N_A, N_B)`` of a static map.

    For ``x = B + A sin(theta)`` the output is approximated by
    ``y ~ N_B B + N_A A sin(theta)`` with

    .. math:: N_A = \\frac{1}{\\pi A}\\int_0^{2\\pi} f(B + A\\sin\\theta)\\sin\\theta\\,d\\theta,
              \\qquad N_B = \\frac{1}{2\\pi B}\\int_0^{2\\pi} f(B + A\\sin\\theta)\\,d\\theta,

    for asymmetric maps and offset operation (asymmetric wheels, curves).  At
    ``B = 0``, ``N_B`` is its limit ``d<y>/dB`` (a Richardson-extrapolated
    central difference of the mean output).

    Parameters
    ----------
    f : Block or callable
        A static (memoryless, frequency-independent) block or vectorized map.
    amplitude : array_like
        Sinusoid amplitude ``A > 0`` (input unit).
    bias : array_like
        Bias ``B`` (input unit), any sign; broadcast against ``amplitude``.
    breakpoints : sequence of float, optional
        For a plain callable: input values (any sign) where ``f`` is non-smooth.

    Returns
    -------
    N_A : ndarray of complex
        Sinusoid gain (imaginary part exactly zero for a static map).
    N_B : ndarray of float
        Bias gain.

    Examples
    --------
    >>> import numpy as np
    >>> NA, NB = dual_input_describing_function(lambda x: x**3, 1.0, 0.5)
    >>> round(float(NA.real), 12), round(float(NB), 12)   # 3/4 A^2 + 3 B^2,  B^2 + 3/2 A^2
    (1.5, 1.75)
    """
    check_kwargs(kwargs, "dual_input_describing_function")
    A = as_amplitudes(amplitude, "amplitude", allow_zero=False)
    Bb = np.asarray(bias, dtype=float)
    if Bb.size and not np.all(np.isfinite(Bb)):
        raise ValueError(f"`bias` must be finite; got {Bb[~np.isfinite(Bb)].ravel()[0]!r}.")
    block = _as_block(f, None if breakpoints is None else np.abs(np.asarray(breakpoints, float)), name)
    if block.memory or block.frequency_dependent:
        raise ValueError(
            f"block {block.name!r} has memory or depends on frequency; the dual-input describing "
            "function here is defined for static maps only."
        )
    A, Bb = np.broadcast_arrays(A, Bb)
    shape = A.shape
    A, Bb = A.ravel().astype(float), Bb.ravel().astype(float)
    if A.size == 0:
        return np.zeros(shape, complex), np.zeros(shape)
    lo_dom, hi_dom = block.domain
    lo_x, hi_x = Bb - A, Bb + A
    bad = (lo_x < lo_dom) | (hi_x > hi_dom)
    if bad.any():
        i = np.nonzero(bad)[0][0]
        raise ValueError(
            f"amplitude {A[i]!r} with bias {Bb[i]!r} sweeps [{lo_x[i]!r}, {hi_x[i]!r}], outside the "
            f"validity domain [{lo_dom}, {hi_dom}] of block {block.name!r}; reduce the amplitude or bias."
        )
    h = BIAS_DERIVATIVE_STEP * A
    zero = Bb == 0.0
    hmax = float(np.max(h[zero], initial=0.0))
    lo = float(np.min(lo_x)) - hmax
    hi = float(np.max(hi_x)) + hmax
    lo, hi = max(lo, lo_dom), min(hi, hi_dom)
    declared = block.breakpoints
    seeds = np.concatenate([declared, -declared])

    def nonfinite(x, *amp):
        raise BlockEvaluationError(
            f"block {block.name!r} produced non-finite output at input x = {np.ravel(x)[0]!r}; "
            "check the block's map or restrict the amplitudes and biases."
        )

    resolved = resolve_map(block._map, lo, hi, seeds=seeds, on_nonfinite=nonfinite)
    n = block._gauss_nodes() or _gauss_nodes_for_degree(resolved.degree)
    xk = resolved.edges[1:-1]

    def integrals(Av, Bv):
        s = np.clip((xk[None, :] - Bv[:, None]) / Av[:, None], -1.0, 1.0)
        th = np.concatenate([np.full((Av.size, 1), -0.5 * np.pi), np.arcsin(s),
                             np.full((Av.size, 1), 0.5 * np.pi)], axis=1)
        hh = np.diff(th, axis=1)
        u, w = _gauss01(n)
        t = th[:, :-1, None] + hh[..., None] * u
        st = np.sin(t)
        # the clip only removes rounding excursions beyond the checked sweep
        x = np.clip(Bv[:, None, None] + Av[:, None, None] * st, lo, hi)
        y = np.asarray(block._map(x), dtype=float)
        if not np.all(np.isfinite(y)):
            nonfinite(x[~np.isfinite(y)])
        wts = hh[..., None] * w
        i_sin = np.einsum("ijk,ijk,ijk->i", y, st, wts)
        i_one = np.einsum("ijk,ijk->i", y, wts)
        return i_sin, i_one

    i_sin, i_one = integrals(A, Bb)
    NA = (2.0 / np.pi) * i_sin / A
    mean = i_one / np.pi
    with np.errstate(divide="ignore", invalid="ignore"):
        NB = np.where(zero, 0.0, mean / np.where(zero, 1.0, Bb))
    if zero.any():
        Az, hz = A[zero], h[zero]

        def D(step):
            return (integrals(Az, step)[1] - integrals(Az, -step)[1]) / (2.0 * np.pi * step)

        NB[zero] = (4.0 * D(0.5 * hz) - D(hz)) / 3.0
    return (NA.astype(complex)).reshape(shape), NB.reshape(shape)


@dataclass(frozen=True)
class DescribingFunctionCurve(TabularResult):
    """Result of :func:`describing_function_curve`: ``N(A)`` of one block on an amplitude grid.

    Attributes
    ----------
    amplitude : ndarray
        Input amplitudes ``A`` (block input unit), 1-D.
    N : ndarray of complex
        Describing function (output unit / input unit).
    omega : float or None
        Frequency (rad/s) for a frequency-dependent block, else None.
    block : str
        The block's name.
    kind : str
        Its ``describing_function_kind`` ('first-harmonic', 'cycle-mean', ...).
    method : str
        'auto', 'closed_form' or 'numeric'.
    units : Mapping[str, str]
        Unit of each column.
    """

    amplitude: np.ndarray
    N: np.ndarray
    omega: float | None
    block: str
    kind: str
    method: str
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = ("amplitude", "N")

    def plot(self, ax=None, **kwargs):
        """Plot Re N and Im N against A; see :func:`dfhunt.plotting.describing.describing_function_curve_plot`."""
        from ..plotting.describing import describing_function_curve_plot

        return describing_function_curve_plot(self, ax=ax, **kwargs)


def describing_function_curve(block_or_callable, amplitude, *, omega=None, method: str = "auto",
                              **kwargs) -> DescribingFunctionCurve:
    """``N(A)`` on an amplitude grid, as a result object (plot, JSON, CSV).

    Parameters
    ----------
    block_or_callable : Block or callable
        As for :func:`describing_function`.
    amplitude : array_like
        Amplitudes ``A >= 0`` (block input unit), flattened to 1-D.
    omega : float, optional
        Frequency (rad/s), for frequency-dependent blocks.
    method : {'auto', 'closed_form', 'numeric'}

    Examples
    --------
    >>> from dfhunt.nonlinearities.saturation import saturation
    >>> curve = describing_function_curve(saturation(1.0), [0.5, 2.0])
    >>> curve.N.real.round(6).tolist(), curve.units["N"]
    ([1.0, 0.608998], '1')
    """
    check_kwargs(kwargs, "describing_function_curve")
    block = _as_block(block_or_callable)
    A = as_amplitudes(amplitude, "amplitude", block.units.get("input", "")).ravel()
    if omega is not None:
        omega = float(omega)
    N = block.describing_function(A, omega, method=method)
    u_in, u_out = block.units["input"], block.units["output"]
    if u_in == u_out:
        u_n = "1"
    elif u_in or u_out:
        u_n = f"{u_out or '1'}/{u_in or '1'}"
    else:
        u_n = ""
    return DescribingFunctionCurve(A, N, omega, block.name, block.describing_function_kind, method,
                                   {"amplitude": u_in, "N": u_n, "omega": "rad/s"})

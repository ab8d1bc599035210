"""Resolution of a vectorized map in x: the pieces on which it is smooth (kinks and jumps located).

A static map depends on ``x`` only, whatever the amplitude, so its non-smooth
points are located **once** on ``[0, max(A)]`` and shared by every amplitude
(:func:`resolve_map`).  The map is sampled at ``RESOLVE_DEGREE + 1`` Chebyshev
points on each piece; a piece whose trailing Chebyshev coefficients fall below
``RESOLVE_RTOL`` of its scale is *resolved* (the map is a polynomial there to
rounding), the others are cut into ``SPLIT_FACTOR`` pieces — all unresolved
pieces at once, no loop over amplitudes.  A kink keeps splitting its piece
until it is pinned to ``KINK_WIDTH`` (1e-8) of its position, where the
quadrature error it leaves is of order ``1e-16``; a jump (whose Chebyshev tail
never shrinks) goes on to ``MIN_PIECE_FRACTION`` and is collapsed to one
breakpoint.  Breakpoints the caller declares seed the pieces, so declared kinks
cost nothing.  Adjacent pieces whose union is still resolved are merged.

This module knows nothing of blocks: it takes a callable.  The quadrature over
the pieces is in :mod:`.quadrature`.
"""

from __future__ import annotations

import warnings

import numpy as np

from .errors import BlockEvaluationError
from .rules import chebyshev_rule

__all__ = [
    "ResolvedMap",
    "resolve_map",
    "map_scale",
    "RESOLVE_DEGREE",
    "RESOLVE_RTOL",
    "MIN_PIECE_FRACTION",
    "SPLIT_FACTOR",
    "NARROW_PIECE_FRACTION",
    "NOISE_RTOL",
    "NOISE_PLATEAU",
    "VSCALE_FLOOR",
    "SCALE_SAMPLES",
    "MAX_MERGE_ROUNDS",
    "KINK_WIDTH",
    "KINK_TAIL_RTOL",
    "MAX_PIECES",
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
    xs, T = chebyshev_rule(n)
    mid = 0.5 * a + 0.5 * b  # = 0.5 (a + b) exactly, without overflow near the float maximum
    half = 0.5 * b - 0.5 * a
    x = mid[:, None] + half[:, None] * xs[None, ::-1]  # ascending
    with np.errstate(all="ignore"):  # a non-finite output is refused by the caller, which says where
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
    pieces, first_c, vmax, certified = _split_until_smooth(f, lo, a, b, n, min_width, rtol,
                                                          float(scale), on_nonfinite)
    return _assemble(f, lo, hi, seeds, pieces, first_c, vmax, certified, n, rtol)


def _split_until_smooth(f, lo, a, b, n, min_width, rtol, vmax, on_nonfinite):
    """Split the pieces ``[a_i, b_i]`` until each resolves (or is tiny, or pinned to a kink).

    Returns ``((A, B, degree, singular, pinned), first_c, vmax, certified)``: the done pieces
    (unsorted), the Chebyshev coefficients of the piece at ``lo``, the largest ``|f|`` seen and
    whether the pieces stayed under :data:`MAX_PIECES`.
    """
    parent_tail = np.full(a.size, np.inf)
    out_a, out_b, out_deg, out_sing, out_pin = [], [], [], [], []
    certified = True
    first_c = None
    n_done = 0
    while a.size:
        if a.size + n_done > MAX_PIECES:
            certified = False
            warnings.warn(
                f"describing function: the map did not resolve into fewer than {MAX_PIECES} smooth "
                "pieces (is it noisy?); the result is not certified. Declare its breakpoints or "
                "pass a larger `rtol`.",
                RuntimeWarning,
                stacklevel=4,  # the caller of resolve_map's caller, as before the split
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
    pieces = tuple(np.concatenate(x) for x in (out_a, out_b, out_deg, out_sing, out_pin))
    return pieces, first_c, vmax, certified


def _assemble(f, lo, hi, seeds, pieces, first_c, vmax, certified, n, rtol):
    """The :class:`ResolvedMap` of the done pieces: sorted, jumps collapsed to their midpoints,
    neighbours merged where one polynomial serves both, kinks reported."""
    A, B, D, S, Pn = pieces
    D = D.astype(int)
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
        mids = 0.5 * A[S] + 0.5 * B[S]
        singular.extend(mids.tolist())
        new_edges = np.concatenate([A[keep_piece], B[keep_piece], mids])
        edges = np.unique(new_edges)
        D = _degrees_on(edges, A, B, D)
        protected = np.isin(edges, np.concatenate([fixed, mids]))
    edges, D = _merge(f, edges, D, protected, rtol, hi - lo, VSCALE_FLOOR * vmax)
    # narrow pieces left after merging hold a kink: report their midpoints
    narrow = np.diff(edges) <= NARROW_PIECE_FRACTION * (hi - lo)
    singular.extend((0.5 * edges[:-1] + 0.5 * edges[1:])[narrow].tolist())
    return ResolvedMap(edges, D, np.unique(np.array(singular, dtype=float)), first_c, certified)


def _degrees_on(edges, A, B, D):
    """Degree of each new piece [edges_i, edges_i+1]: the degree of the old piece holding its middle."""
    mid = 0.5 * edges[:-1] + 0.5 * edges[1:]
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


def map_scale(f, amax, on_nonfinite):
    """Largest ``|f|`` on ``SCALE_SAMPLES`` points of ``[-amax, amax]``: the magnitude of the map itself.

    ``on_nonfinite(x)`` is called with the offending inputs when ``f`` returns NaN/inf (it must raise).
    Used as ``resolve_map(scale=...)`` for the odd or even part of ``f``.
    """
    x = amax * np.linspace(-1.0, 1.0, SCALE_SAMPLES)  # no overflow of 2 amax near the float maximum
    with np.errstate(all="ignore"):  # a non-finite output is refused just below
        y = np.asarray(f(x), dtype=float)
    if not np.all(np.isfinite(y)):
        on_nonfinite(x[~np.isfinite(y)])
    return float(np.max(np.abs(y)))

"""Describing functions of memory and frequency-dependent blocks, on the steady-state cycle.

Memory blocks (hysteresis, backlash) are stepped through the sample sequence of
whole cycles, every amplitude with its own state, starting from the block's
initial state; warm-up cycles are repeated until the state at the end of a
cycle equals the state at its start (the steady-state periodic response) and
the last cycle is integrated (:func:`memory_sidf`).  N(A) therefore never
depends on which other amplitudes were computed.  Segment edges (the extrema of
the input and any switching angles the block declares) are stepped through
too, with zero weight, so a rate-independent block sees the true extrema.
Switching angles a block does not declare are located by refining the
non-smooth segments of the steady cycle.

Frequency-dependent blocks ``y = f(x, xdot)`` are integrated over the whole
cycle with ``x = A sin(theta)``, ``xdot = A omega cos(theta)`` (:func:`rate_sidf`).

The block is used through its hooks only (``_initial_state``, ``_step``,
``_map_rate``, ``_cycle_breakpoints`` and ``name``; see
:class:`dfhunt.engine.block.Block`); this module does not import it.
"""

from __future__ import annotations

import warnings

import numpy as np

from .errors import BlockEvaluationError
from .resolve import NOISE_PLATEAU, NOISE_RTOL, SPLIT_FACTOR
from .rules import gauss_legendre_01, legendre_matrix

__all__ = [
    "memory_sidf",
    "rate_sidf",
    "CYCLE_GAUSS_NODES",
    "CYCLE_SUBSEGMENTS",
    "MAX_WARMUP_CYCLES",
    "MAX_CYCLE_REFINEMENTS",
    "CYCLE_RTOL",
    "CYCLE_MIN_WIDTH",
    "EDGE_RTOL",
    "MAX_CYCLE_SEGMENTS",
]

#: Gauss-Legendre nodes per segment on the full-cycle paths (memory, frequency-dependent blocks).
CYCLE_GAUSS_NODES = 24
#: Segments per quarter cycle on the full-cycle paths when a block declares no switching angles.
CYCLE_SUBSEGMENTS = 8
#: Most warm-up cycles a memory block may need to reach its periodic steady state.
MAX_WARMUP_CYCLES = 32
#: Most refinements of the steady cycle of a memory block that declares no switching angles.
MAX_CYCLE_REFINEMENTS = 16
#: A cycle segment is resolved when its trailing Legendre coefficients are below CYCLE_RTOL of
#: the output's scale and its Legendre series matches the samples at its two ends to EDGE_RTOL
#: of the scale, or when it is narrower than CYCLE_MIN_WIDTH (rad): a switching instant located
#: to rounding.
CYCLE_RTOL = 1e-13
EDGE_RTOL = 1e-10
CYCLE_MIN_WIDTH = 1e-12
#: Most cycle segments refined at once (all amplitudes); beyond it the result is flagged.
MAX_CYCLE_SEGMENTS = 200_000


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
    u, w = gauss_legendre_01(n)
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


def memory_sidf(block, A, omega):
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

    Parameters
    ----------
    block : Block
        A memory block (hooks ``_initial_state``, ``_step``, ``_cycle_breakpoints``).
    A : ndarray, 1-D
        Amplitudes ``> 0`` (input unit), inside the block's domain.
    omega : ndarray or None
        Frequencies (rad/s), same length as ``A``, passed to ``_cycle_breakpoints``.

    Returns
    -------
    ndarray of complex
        ``N(A) = (b_1 + j a_1) / A`` (output unit / input unit).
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
    u, w = gauss_legendre_01(n)
    L = legendre_matrix(n)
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


def rate_sidf(block, A, omega):
    """First harmonic of a frequency-dependent block ``y = f(x, xdot)`` over one cycle.

    ``x = A sin(theta)``, ``xdot = A omega cos(theta)``; the block's declared
    switching angles (``_cycle_breakpoints``) make the quadrature exact, without
    them the non-smooth segments are refined as in :func:`memory_sidf`.

    Parameters
    ----------
    block : Block
        A frequency-dependent block (hook ``_map_rate``).
    A, omega : ndarray, 1-D
        Amplitudes ``> 0`` (input unit) and frequencies ``> 0`` (rad/s), same length.

    Returns
    -------
    ndarray of complex
        ``N(A, omega)`` (output unit / input unit).
    """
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

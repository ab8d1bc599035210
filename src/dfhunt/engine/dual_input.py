"""Bias-plus-sinusoid (dual-input) describing function of a static map.

For ``x = B + A sin(theta)`` the output is approximated by
``y ~ N_B B + N_A A sin(theta)``; the map is resolved once over the whole swept
range (:mod:`.resolve`, breakpoints of both signs) and integrated over
``theta`` with Gauss-Legendre rules on the segments between the angles at which
the input crosses a piece edge.  At ``B = 0``, ``N_B`` is its limit ``d<y>/dB``
(a Richardson-extrapolated central difference of the mean output, relative
step :data:`BIAS_DERIVATIVE_STEP`).
"""

from __future__ import annotations

import numpy as np

from .._validation import as_amplitudes, check_kwargs
from .block import as_block
from .errors import BlockEvaluationError
from .quadrature import gauss_nodes_for_degree
from .resolve import resolve_map
from .rules import gauss_legendre_01

__all__ = ["dual_input_describing_function", "BIAS_DERIVATIVE_STEP"]

#: Relative step of the central difference giving N_B at zero bias (Richardson-extrapolated).
BIAS_DERIVATIVE_STEP = 1e-3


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
    block = as_block(f, None if breakpoints is None else np.abs(np.asarray(breakpoints, float)), name)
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
    n = block._gauss_nodes() or gauss_nodes_for_degree(resolved.degree)
    xk = resolved.edges[1:-1]

    def integrals(Av, Bv):
        s = np.clip((xk[None, :] - Bv[:, None]) / Av[:, None], -1.0, 1.0)
        th = np.concatenate([np.full((Av.size, 1), -0.5 * np.pi), np.arcsin(s),
                             np.full((Av.size, 1), 0.5 * np.pi)], axis=1)
        hh = np.diff(th, axis=1)
        u, w = gauss_legendre_01(n)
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

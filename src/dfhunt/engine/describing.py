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

Where it is computed
--------------------
This module is the facade: :func:`describing_function` accepts a block, a plain
vectorized callable or a python-control nonlinearity.  The machinery lives in
one module per concept:

* :mod:`.resolve` — the map resolved once in ``x``: its kinks and jumps located
  by piecewise-Chebyshev resolution, shared by every amplitude;
* :mod:`.quadrature` — the static SIDF (and :func:`cycle_mean`) by
  Gauss-Legendre rules on the theta-segments between those breakpoints;
* :mod:`.cycles` — memory blocks on their steady-state cycle, frequency-dependent
  blocks over the whole cycle;
* :mod:`.numeric` — the method registry :data:`DF_METHODS` and the dispatch by
  kind of block (:func:`~dfhunt.engine.numeric.first_harmonic`);
* :mod:`.dual_input` — the bias-plus-sinusoid describing function;
* :mod:`.curve` — ``N(A)`` on a grid as a result object.

Why not a fine uniform grid with Richardson extrapolation?  For a kinked map the
trapezoidal error of a uniform theta-grid is ``O(h^2)`` with a coefficient that
oscillates with the kink's position relative to the grid, so extrapolation does
not cancel it; reaching ``1e-6`` on ``np.clip(x, -1, 1)`` over ``logspace(-1, 2)``
needs thousands of samples per amplitude.  Locating the kink once costs about
fifty vectorized sweeps of 17 points and then every amplitude is exact to about
``1e-15`` with a few dozen samples (measured in ``benchmarks/bench_describing_function.py``
and ``tests/engine/test_describing.py``).
"""

from __future__ import annotations

import numpy as np

from .._validation import as_amplitudes, check_kwargs
from .block import Block, as_block
from .curve import DescribingFunctionCurve, describing_function_curve
from .cycles import CYCLE_GAUSS_NODES, CYCLE_SUBSEGMENTS, MAX_WARMUP_CYCLES
from .dual_input import dual_input_describing_function
from .errors import BlockEvaluationError
from .numeric import DF_METHODS
from .quadrature import GAUSS_BASE_NODES, GAUSS_NODES_PER_DEGREE, cycle_mean
from .resolve import MAX_PIECES, MIN_PIECE_FRACTION, RESOLVE_DEGREE, RESOLVE_RTOL, ResolvedMap, resolve_map

# The names below were all defined here before the engine was split into one module per
# concept; they stay importable from this module (and from ``dfhunt.engine``).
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


def _foreign_df(obj, amplitude):
    """python-control nonlinearities with an analytic (scalar) describing function.

    Their API is scalar, so this evaluates elementwise (a loop over amplitudes in
    *their* code); dfhunt blocks never take this path.
    """
    A = as_amplitudes(amplitude, "amplitude")
    flat = A.ravel()
    out = np.empty(flat.shape, dtype=complex)
    with np.errstate(all="ignore"):  # a NaN/inf answer is refused below, naming the amplitude
        for i, a in enumerate(flat):
            out[i] = complex(obj.describing_function(float(a)))
    bad = ~np.isfinite(out)
    if bad.any():
        a = float(flat[np.argmax(bad)])
        raise ValueError(
            f"{type(obj).__name__}.describing_function({a!r}) returned {complex(out[np.argmax(bad)])!r}: the amplitude "
            f"is outside the domain where python-control's formula for this nonlinearity is defined (for "
            "a relay with hysteresis, A must exceed the hysteresis half-width); restrict the amplitudes.")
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
    if (not isinstance(block_or_callable, Block)
            and hasattr(block_or_callable, "describing_function")
            and breakpoints is None and name is None and method in ("auto", "closed_form")):
        if omega is not None:
            raise ValueError("`omega` is not supported for python-control nonlinearities.")
        return _foreign_df(block_or_callable, amplitude)
    block = as_block(block_or_callable, breakpoints, name)
    return block.describing_function(amplitude, omega, method=method)

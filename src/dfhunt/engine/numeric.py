"""How ``N(A)`` is computed: the method registry and the numeric first-harmonic route of a block.

:data:`DF_METHODS` maps ``method=`` ('auto', 'closed_form', 'numeric') to the
closed form a block provides, if any; without one, :func:`numeric_sidf`
integrates.  :func:`first_harmonic` dispatches on the kind of block:

* static (``y = f(x)``): the odd part of the map is resolved once in ``x``
  (:mod:`.resolve`) and integrated over ``theta`` by Gauss-Legendre rules
  (:mod:`.quadrature`);
* memory (hysteresis, backlash): the steady-state cycle (:func:`.cycles.memory_sidf`);
* frequency-dependent (``y = f(x, xdot)``): the whole cycle (:func:`.cycles.rate_sidf`).

The block is used through its hooks (see :class:`dfhunt.engine.block.Block`);
this module does not import it, so :mod:`.block` can import this one.
"""

from __future__ import annotations

import numpy as np

from .cycles import memory_sidf, rate_sidf
from .errors import BlockEvaluationError
from .quadrature import static_sidf
from .resolve import map_scale, resolve_map

__all__ = ["DF_METHODS", "numeric_sidf", "first_harmonic", "AMPLITUDE_CHUNK", "in_chunks"]

#: Amplitudes evaluated at once by a closed form or on the full-cycle paths (memory and
#: frequency-dependent blocks): larger arrays are processed in chunks of this size, each
#: vectorized, so the peak memory does not grow with the number of amplitudes.  (Static maps
#: are chunked by samples, :data:`dfhunt.engine.quadrature.CHUNK_SAMPLES`, after one resolution.)
AMPLITUDE_CHUNK = 10_000


def in_chunks(fn, A, omega=None, size: int = AMPLITUDE_CHUNK):
    """``fn(A, omega)`` evaluated on chunks of at most ``size`` amplitudes, concatenated.

    ``A`` and ``omega`` (or None) are 1-D arrays of the same length; ``fn`` must return
    one value per amplitude, independent of the others (a describing function is).
    """
    if A.size <= size:
        return np.asarray(fn(A, omega))
    parts = [np.asarray(fn(A[k:k + size], None if omega is None else omega[k:k + size]))
             for k in range(0, A.size, size)]  # chunks of amplitudes, each vectorized
    return np.concatenate([np.broadcast_to(p, (min(size, A.size - k),))
                           for p, k in zip(parts, range(0, A.size, size))])

#: Ways of computing ``N(A)``: 'auto' uses a block's closed form when it has one,
#: 'closed_form' insists on it, 'numeric' always integrates (the cross-check route).
#: Each entry maps a block to its closed-form hook, or None for "integrate".
DF_METHODS = {
    "auto": lambda block: block._describing_function if block.has_closed_form else None,
    "closed_form": lambda block: block._describing_function,
    "numeric": lambda block: None,
}


def numeric_sidf(block, A, omega):
    """Numeric ``N(A)`` of a block: its ``_numeric_describing_function`` hook, else :func:`first_harmonic`.

    Parameters
    ----------
    block : Block
    A : ndarray, 1-D
        Amplitudes ``> 0`` inside the block's domain (input unit).
    omega : ndarray, 1-D, or None
        Frequencies (rad/s), same length as ``A``.

    Returns
    -------
    ndarray
        ``N(A)`` (output unit / input unit), shape of ``A``.
    """
    if block._numeric_describing_function is not None:
        return block._numeric_describing_function(A, omega)
    return first_harmonic(block, A, omega)


def first_harmonic(block, A, omega):
    """First-harmonic describing function ``N(A)`` of a static, memory or frequency-dependent block.

    The engine proper, whatever the block's ``describing_function_kind``: a block
    whose gain is not the first harmonic (a series combination, say) can call it
    from its ``_numeric_describing_function`` hook.  Arguments as for
    :func:`numeric_sidf` (validated amplitudes ``> 0``, 1-D).

    Examples
    --------
    >>> import numpy as np
    >>> from dfhunt.engine.block import FunctionBlock
    >>> cubic = FunctionBlock(lambda x: x**3)
    >>> first_harmonic(cubic, np.array([2.0]), None).round(12).tolist()   # 3/4 A^2
    [3.0]
    """
    if block.frequency_dependent:
        return in_chunks(lambda a, w: rate_sidf(block, a, w), A, omega)
    if block.memory:
        return in_chunks(lambda a, w: memory_sidf(block, a, w), A, omega)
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
                           scale=map_scale(block._map, amax, nonfinite_x))
    return static_sidf(f_odd, A, resolved, block._gauss_nodes(), on_nonfinite=nonfinite_x)

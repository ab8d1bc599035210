"""Uniform, vectorized access to the describing function of anything that has one.

:class:`DescribingFunctionEvaluator` wraps a dfhunt block (vectorized, declares
``breakpoints`` and ``domain``), a python-control
``DescribingFunctionNonlinearity`` (scalar: adapted element-wise, not a dfhunt
hot path) or a callable ``N(A)`` / ``N(A, omega)``, and evaluates ``N`` broadcast
over amplitude and frequency arrays.  The limit-cycle solver and the Nyquist
plot use it.
"""

from __future__ import annotations

import inspect
import math

import numpy as np

__all__ = ["DescribingFunctionEvaluator"]


class DescribingFunctionEvaluator:
    """Uniform access to a block's describing function: ``evaluate(A, omega)`` broadcast.

    Parameters
    ----------
    block : dfhunt block, python-control DescribingFunctionNonlinearity, or callable
        Anything with ``describing_function(A[, omega])``, or a callable ``N(A)`` /
        ``N(A, omega)`` vectorized over arrays (two positional parameters mean
        frequency-dependent).

    Attributes
    ----------
    name : str
    frequency_dependent : bool
    vectorized : bool
        False for python-control's scalar blocks.
    breakpoints : tuple of float
        The block's declared breakpoints ``> 0`` (input unit), if any.
    domain : (float, float)
        The block's domain (default ``(0, inf)`` in amplitude).

    Examples
    --------
    >>> import numpy as np
    >>> ev = DescribingFunctionEvaluator(lambda A: 1.0 / A)
    >>> ev.evaluate(np.array([1.0, 4.0]), np.array([[1.0], [2.0]])).shape
    (2, 2)
    """

    def __init__(self, block):
        self.block = block
        self.name = getattr(block, "name", None) or getattr(block, "__name__", type(block).__name__)
        self.vectorized = hasattr(block, "in_domain")  # the dfhunt Block contract
        if hasattr(block, "describing_function"):
            fn = block.describing_function
            self.frequency_dependent = bool(getattr(block, "frequency_dependent", False))
        elif callable(block):
            fn = block
            self.frequency_dependent = _positional_arity(block) >= 2
            self.vectorized = True
        else:
            raise TypeError(
                "`block` must have a describing_function(A[, omega]) method (a dfhunt block or a "
                "python-control DescribingFunctionNonlinearity) or be a callable N(A) / N(A, omega); "
                f"got {type(block).__name__}."
            )
        self._fn = fn
        bps = np.asarray(getattr(block, "breakpoints", ()), dtype=float).ravel()
        self.breakpoints = tuple(float(b) for b in bps if np.isfinite(b) and b > 0)
        dom = getattr(block, "domain", None)
        self.domain = (0.0, math.inf) if dom is None else (float(dom[0]), float(dom[1]))

    def in_domain(self, A):
        """The block's own ``in_domain`` if it has one, else ``lo <= A <= hi`` and ``A > 0``."""
        A = np.asarray(A, dtype=float)
        if hasattr(self.block, "in_domain"):
            return np.asarray(self.block.in_domain(A), dtype=bool) & (A >= 0)
        lo, hi = self.domain
        return (A >= lo) & (A <= hi) & (A > 0)

    def evaluate(self, A, omega=None):
        """``N(A, omega)`` (complex) with the broadcast shape of ``A`` and ``omega``."""
        A = np.asarray(A, dtype=float)
        if self.frequency_dependent:
            w = np.asarray(omega, dtype=float)
            A, w = np.broadcast_arrays(A, w)
            if self.vectorized:
                return np.asarray(self._fn(A, w), dtype=complex) * np.ones(A.shape)
            f = np.frompyfunc(lambda a, b: complex(self._fn(float(a), float(b))), 2, 1)
            return f(A, w).astype(complex)
        if self.vectorized:
            out = np.asarray(self._fn(A), dtype=complex)
        else:  # python-control blocks are scalar-only: adapt (not a dfhunt hot path)
            out = np.frompyfunc(lambda a: complex(self._fn(float(a))), 1, 1)(A).astype(complex)
        out = out * np.ones(A.shape)
        if omega is not None:
            out = out * np.ones(np.shape(omega))
        return out


def _positional_arity(fn) -> int:
    try:
        sig = inspect.signature(fn)
    except (TypeError, ValueError):
        return 1
    n = 0
    for p in sig.parameters.values():
        if p.kind in (p.POSITIONAL_ONLY, p.POSITIONAL_OR_KEYWORD):
            n += 1
        elif p.kind == p.VAR_POSITIONAL:
            return 2
    return n

"""SISO plants whose transfer function may depend on the amplitude: :class:`ParametricPlant`.

The railway wheelset, whose gravitational stiffness sits inside the plant, uses
the amplitude dependence; a constant plant comes from any continuous-time SISO
python-control system (:meth:`ParametricPlant.from_lti`).
"""

from __future__ import annotations

from typing import Callable

import numpy as np

__all__ = ["ParametricPlant"]


def _horner(coeffs, s):
    """Evaluate polynomials (highest power first, coefficients on the last axis) at ``s``."""
    coeffs = np.asarray(coeffs)
    acc = np.zeros(np.broadcast_shapes(coeffs.shape[:-1], np.shape(s)), dtype=complex)
    for k in range(coeffs.shape[-1]):
        acc = acc * s + coeffs[..., k]
    return acc


def _charpoly(A):
    """Characteristic polynomial coefficients of a stack of matrices (Faddeev-LeVerrier), highest first."""
    A = np.asarray(A, dtype=float)
    n = A.shape[-1]
    c = np.zeros(A.shape[:-2] + (n + 1,))
    c[..., 0] = 1.0
    M = np.zeros_like(A)
    eye = np.broadcast_to(np.eye(n), A.shape)
    for k in range(1, n + 1):
        M = A @ M + c[..., k - 1, None, None] * eye
        c[..., k] = -np.trace(A @ M, axis1=-2, axis2=-1) / k
    return c


class ParametricPlant:
    """A SISO plant whose transfer function may depend on the amplitude ``A``.

    ``G(s; A) = num(s; A) / den(s; A)`` with polynomial coefficients (highest
    power first, python-control's convention) returned by ``coefficients(A)``
    for an amplitude array of any shape: arrays of shape ``A.shape + (k,)``, or
    1-D arrays when the plant does not depend on ``A``.

    Parameters
    ----------
    coefficients : callable
        ``coefficients(A) -> (num, den)``.
    name : str, default ''

    Examples
    --------
    >>> import control
    >>> G = ParametricPlant.from_lti(control.tf(8, [1, 2, 2, 1]))
    >>> complex(G.frequency_response(1.0, 2 ** 0.5)).real.__round__(12)
    -2.666666666667
    """

    def __init__(self, coefficients: Callable, name: str = ""):
        if not callable(coefficients):
            raise TypeError("`coefficients` must be callable: coefficients(A) -> (num, den).")
        self._coefficients = coefficients
        self.name = name

    # -- construction ---------------------------------------------------------
    @classmethod
    def from_lti(cls, sys) -> "ParametricPlant":
        """A constant plant from a continuous-time SISO python-control ``tf`` or ``ss``."""
        import control

        if not isinstance(sys, control.LTI):
            raise TypeError(
                f"`G` must be a python-control LTI system (tf or ss) or a ParametricPlant; "
                f"got {type(sys).__name__}."
            )
        if sys.ninputs != 1 or sys.noutputs != 1:
            raise ValueError(
                f"`G` must be SISO; got {sys.ninputs} inputs and {sys.noutputs} outputs. "
                "Select the loop's channel, e.g. G[0, 0]."
            )
        if not control.isctime(sys, strict=False) or (sys.dt not in (0, None)):
            raise ValueError(f"`G` must be continuous time (dt = 0); got dt = {sys.dt}.")
        tf = control.tf(sys)
        num = np.atleast_1d(np.asarray(tf.num[0][0], dtype=float))
        den = np.atleast_1d(np.asarray(tf.den[0][0], dtype=float))
        lead = den[0]
        num, den = num / lead, den / lead
        return cls(lambda A: (num, den), name=getattr(sys, "name", ""))

    @classmethod
    def from_state_space(cls, state_matrix: Callable, B, C, D=0.0, name: str = "") -> "ParametricPlant":
        """``G(s; A) = C (sI - state_matrix(A))^-1 B + D``, vectorized in ``A``.

        ``state_matrix(A)`` returns shape ``A.shape + (n, n)``; ``B`` is ``(n, 1)``,
        ``C`` is ``(1, n)``.  The numerator follows from the matrix determinant
        lemma: ``C adj(sI - M) B = det(sI - M + B C) - det(sI - M)``.
        """
        B = np.asarray(B, dtype=float).reshape(-1, 1)
        C = np.asarray(C, dtype=float).reshape(1, -1)
        D = float(np.asarray(D, dtype=float).reshape(()))
        BC = B @ C

        def coefficients(A):
            M = np.asarray(state_matrix(A), dtype=float)
            den = _charpoly(M)
            num = _charpoly(M - BC) - den + D * den
            return num, den

        return cls(coefficients, name=name)

    # -- evaluation -----------------------------------------------------------
    def polynomials(self, A):
        """``(num, den)`` coefficient arrays at amplitude(s) ``A``."""
        num, den = self._coefficients(np.asarray(A, dtype=float))
        return np.asarray(num, dtype=float), np.asarray(den, dtype=float)

    def parts(self, A, omega):
        """``(num(j omega; A), den(j omega; A))`` broadcast over ``A`` and ``omega``."""
        A = np.asarray(A, dtype=float)
        num, den = self.polynomials(A)
        s = 1j * np.asarray(omega, dtype=float)
        return _horner(num, s), _horner(den, s)

    def frequency_response(self, A, omega):
        """``G(j omega; A)`` (complex), broadcast over ``A`` and ``omega``."""
        n, d = self.parts(A, omega)
        with np.errstate(divide="ignore", invalid="ignore"):
            return n / d

    def at(self, A: float):
        """The plant at one amplitude as a python-control ``TransferFunction``."""
        import control

        num, den = self.polynomials(float(A))
        return control.tf(np.trim_zeros(num, "f") if np.any(num) else [0.0], den)

    def poles_and_zeros(self, A) -> np.ndarray:
        """Poles and zeros at amplitudes ``A`` (flattened array, for frequency grids)."""
        out = []
        for a in np.atleast_1d(np.asarray(A, dtype=float)).ravel():
            num, den = self.polynomials(a)
            out.append(np.roots(den))
            nz = np.trim_zeros(num, "f")
            if nz.size > 1:
                out.append(np.roots(nz))
        return np.concatenate(out) if out else np.zeros(0, dtype=complex)

"""Phase conditions: the extra equation that fixes where ``t = 0`` lies on a periodic orbit.

A periodic orbit is a curve, so its initial state is fixed by one more equation
beside ``phi_T(x0) = x0``.  Each condition provides its ``value(x, args)``, its
``gradient(x, args)`` (row of the Newton Jacobian) and its
``parameter_derivative(x, args, dfdp)`` (continuation); :data:`PHASE_CONDITIONS`
registers them by name.
"""

from __future__ import annotations

import numpy as np

__all__ = ["ExtremumPhase", "HyperplanePhase", "PHASE_CONDITIONS", "make_phase"]


class ExtremumPhase:
    """Phase condition ``f_j(x0) = 0``: ``t = 0`` at an extremum of component ``j``."""

    name = "extremum"

    def __init__(self, fun, jacf, index):
        self.fun, self.jacf, self.index = fun, jacf, index

    def value(self, x, a):
        return float(np.asarray(self.fun(0.0, x, *a))[self.index])

    def gradient(self, x, a):
        return self.jacf(0.0, x, *a)[self.index]

    def parameter_derivative(self, x, a, dfdp):
        return float(dfdp(0.0, x, *a)[self.index])


class HyperplanePhase:
    """Phase condition ``n . (x0 - x_ref) = 0`` with ``n = f(x_ref)``: a Poincare section
    through the first guess, orthogonal to the flow there (linear, hence robust)."""

    name = "hyperplane"

    def __init__(self, fun, x_ref, args):
        f = np.asarray(fun(0.0, x_ref, *args), dtype=float)
        norm = np.linalg.norm(f)
        if not norm > 0:
            raise ValueError(
                "the hyperplane phase condition needs f(initial_state) != 0; the guess is an "
                "equilibrium. Start from a point on (or near) the orbit."
            )
        self.normal = f / norm
        self.x_ref = np.array(x_ref, dtype=float)
        self.index = -1

    def value(self, x, a):
        return float(self.normal @ (x - self.x_ref))

    def gradient(self, x, a):
        return self.normal

    def parameter_derivative(self, x, a, dfdp):
        return 0.0


#: Registry of phase conditions: name -> factory ``(fun, jac, index, x_ref, args) -> condition``.
PHASE_CONDITIONS = {
    "extremum": lambda fun, jacf, index, x_ref, args: ExtremumPhase(fun, jacf, index),
    "hyperplane": lambda fun, jacf, index, x_ref, args: HyperplanePhase(fun, x_ref, args),
}


def make_phase(kind, fun, jacf, index, x_ref, args):
    """The phase condition ``kind`` (a key of :data:`PHASE_CONDITIONS`) through ``x_ref``.

    ``index`` is the state component of the ``'extremum'`` condition; ``jacf`` the
    Jacobian callable of ``fun``; ``args`` the extra arguments of ``fun``.
    """
    try:
        factory = PHASE_CONDITIONS[kind]
    except KeyError:
        raise ValueError(
            f"`phase_condition` must be one of {', '.join(PHASE_CONDITIONS)}; got {kind!r}."
        ) from None
    return factory(fun, jacf, index, x_ref, args)

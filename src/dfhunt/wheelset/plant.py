"""The wheelset as a python-control LTI plant with its nonlinear terms pulled out.

Equations of motion (report Section 2, linear creep, knife-edge rail):

.. math::

    m \\ddot y + \\frac{2 f_L}{V} \\dot y - 2 f_L \\psi + k_y y + F_g(y) + F_f(y) = 0

    C \\ddot\\psi + \\frac{2 f_T l^2}{V}\\dot\\psi + k_\\psi \\psi - M_N
        + \\frac{2 f_T l}{r_0}\\,\\frac{\\Delta r(y)}{2} = 0,\\qquad M_N = K_a(y)\\,\\psi

(the conicity term ``2 f_T l (r1-r2)/(r1+r2)`` with ``r1 + r2 ~ 2 r0``, as in the
report).  The linear part, with states ``y, y_dot, psi, psi_dot``, is a
:class:`control.StateSpace` whose inputs are the isolated nonlinear terms

=================  ====================================================  ==========
input              meaning                                               unit
=================  ====================================================  ==========
``delta_r_half``   ``Delta_r(y)/2``, output of the conicity block          length
``F_g``            lateral gravitational force                           force
``M_N``            yaw gravitational moment ``K_a(y) psi``               force length
``F_flange``       flange contact force                                  force
=================  ====================================================  ==========

and whose outputs are the signals those blocks read: ``y`` and ``psi``.

The state matrix of the cone (errata item 1: row 2 column 3 is ``2 f_L / m``,
row 4 column 4 is ``-2 f_T l^2/(V C)``) is :meth:`Wheelset.state_matrix`.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import TYPE_CHECKING

import numpy as np

from .._validation import check_positive
from .parameters import WheelsetParameters

if TYPE_CHECKING:  # python-control is imported where its objects are made (seconds to import)
    import control

__all__ = ["Wheelset", "STATE_NAMES", "INPUT_NAMES", "OUTPUT_NAMES"]

STATE_NAMES = ("y", "y_dot", "psi", "psi_dot")
INPUT_NAMES = ("delta_r_half", "F_g", "M_N", "F_flange")
OUTPUT_NAMES = ("y", "psi")


@dataclass(frozen=True)
class Wheelset:
    """A suspended wheelset on straight track (report Sections 2 and 3).

    Parameters
    ----------
    params : WheelsetParameters

    Examples
    --------
    >>> ws = Wheelset(WheelsetParameters.from_preset("garg-base"))
    >>> G = ws.plant(150.0)
    >>> G.ninputs, G.noutputs, G.nstates
    (4, 2, 4)
    """

    params: WheelsetParameters

    def __post_init__(self):
        if not isinstance(self.params, WheelsetParameters):
            raise TypeError(
                f"`params` must be a WheelsetParameters; got {type(self.params).__name__}. "
                "Use WheelsetParameters.from_preset('garg-base') or build one."
            )

    def _speed(self, speed):
        V = np.asarray(speed, dtype=float)
        if V.size and (not np.all(np.isfinite(V)) or np.any(V <= 0)):
            bad = V[~(np.isfinite(V) & (V > 0))].ravel()[0]
            raise ValueError(
                f"`speed` must be finite and > 0 ({self.params.units.length}/s); got {bad!r}."
            )
        return V

    def state_matrix(self, speed, conicity=0.0, lateral_stiffness=0.0, yaw_stiffness=0.0):
        """Quasi-linear state matrix ``A`` (vectorized), shape ``broadcast + (4, 4)``.

        Parameters
        ----------
        speed : array_like
            Forward speed ``V`` (length/s), > 0.
        conicity : array_like, default 0
            (Effective) conicity ``alpha`` multiplying ``y`` in the yaw equation
            through ``2 f_T l alpha / r0`` (dimensionless).
        lateral_stiffness : array_like, default 0
            Added lateral stiffness (force/length), e.g. ``K_g*`` (+ ``K_f*``).
        yaw_stiffness : array_like, default 0
            Yaw gravitational stiffness ``K_a*`` (force length/rad), which
            *reduces* the yaw stiffness: ``k_psi - K_a*``.

        Returns
        -------
        ndarray
            ``A`` such that ``x' = A x`` with ``x = (y, y_dot, psi, psi_dot)``.
        """
        p = self.params
        V = self._speed(speed)
        alpha, kg, ka = (np.asarray(v, dtype=float) for v in (conicity, lateral_stiffness, yaw_stiffness))
        shape = np.broadcast_shapes(V.shape, alpha.shape, kg.shape, ka.shape)
        A = np.zeros(shape + (4, 4))
        A[..., 0, 1] = 1.0
        A[..., 1, 0] = -(p.k_y + kg) / p.m
        A[..., 1, 1] = -2.0 * p.f_L / (V * p.m)
        A[..., 1, 2] = 2.0 * p.f_L / p.m
        A[..., 2, 3] = 1.0
        A[..., 3, 0] = -2.0 * p.f_T * p.l * alpha / (p.r0 * p.C)
        A[..., 3, 2] = -(p.k_psi - ka) / p.C
        A[..., 3, 3] = -2.0 * p.f_T * p.l**2 / (V * p.C)
        return A

    def characteristic_coefficients(self, speed, conicity=0.0, lateral_stiffness=0.0,
                                    yaw_stiffness=0.0):
        """Coefficients ``(a3, a2, a1, a0)`` of ``s^4 + a3 s^3 + a2 s^2 + a1 s + a0`` (vectorized).

        Report Section 3, with ``k_y -> k_y + lateral_stiffness`` and
        ``k_psi -> k_psi - yaw_stiffness``.
        """
        p = self.params
        V = self._speed(speed)
        alpha, kg, ka = (np.asarray(v, dtype=float) for v in (conicity, lateral_stiffness, yaw_stiffness))
        ky = p.k_y + kg
        kp = p.k_psi - ka
        cL = 2.0 * p.f_L / (p.m * V)
        cT = 2.0 * p.f_T * p.l**2 / (p.C * V)
        a3 = cL + cT
        a2 = kp / p.C + ky / p.m + cL * cT
        a1 = cL * kp / p.C + cT * ky / p.m
        a0 = ky * kp / (p.m * p.C) + 4.0 * p.f_T * p.f_L * p.l * alpha / (p.r0 * p.m * p.C)
        return np.broadcast_arrays(a3, a2, a1, a0)

    def plant(self, speed: float) -> control.StateSpace:
        """Linear part at speed ``V`` as a named :class:`control.StateSpace`.

        Inputs ``delta_r_half, F_g, M_N, F_flange``; outputs ``y, psi``; states
        ``y, y_dot, psi, psi_dot``.  Closing the loop with a conicity gain
        ``alpha`` (``delta_r_half = alpha y``) recovers :meth:`state_matrix`.
        """
        V = float(check_positive(speed, "speed", f"{self.params.units.length}/s"))
        self.params.check_scales(speed=V)
        p = self.params
        A = self.state_matrix(V)
        B = np.zeros((4, 4))
        B[3, 0] = -2.0 * p.f_T * p.l / (p.r0 * p.C)
        B[1, 1] = -1.0 / p.m
        B[3, 2] = 1.0 / p.C
        B[1, 3] = -1.0 / p.m
        Cm = np.zeros((2, 4))
        Cm[0, 0] = 1.0
        Cm[1, 2] = 1.0
        import control

        return control.ss(A, B, Cm, np.zeros((2, 4)), states=list(STATE_NAMES),
                          inputs=list(INPUT_NAMES), outputs=list(OUTPUT_NAMES),
                          name="wheelset")

    def conicity_loop(self, speed: float, lateral_stiffness: float = 0.0,
                      yaw_stiffness: float = 0.0) -> control.StateSpace:
        """SISO loop seen by the conicity block: from ``-delta_r_half`` to ``y``.

        The other amplitude-dependent terms enter as the gains
        ``lateral_stiffness`` (``F_g = K y``) and ``yaw_stiffness`` (``M_N = K_a psi``)
        folded into the plant, so that the hunting condition is
        ``1 + G(j omega) N(Y) = 0`` with ``N`` the conicity describing function
        (negative-feedback convention of python-control's describing-function tools).
        """
        V = float(check_positive(speed, "speed", f"{self.params.units.length}/s"))
        self.params.check_scales(speed=V)
        p = self.params
        A = self.state_matrix(V, 0.0, lateral_stiffness, yaw_stiffness)
        B = np.zeros((4, 1))
        B[3, 0] = 2.0 * p.f_T * p.l / (p.r0 * p.C)  # input is -delta_r_half
        Cm = np.array([[1.0, 0.0, 0.0, 0.0]])
        import control

        return control.ss(A, B, Cm, np.zeros((1, 1)), states=list(STATE_NAMES),
                          inputs=["minus_delta_r_half"], outputs=["y"],
                          name="conicity_loop")

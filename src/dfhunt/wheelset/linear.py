"""Linear stability of the wheelset on a cone, by three independent routes.

``linear_stability(params, conicity, method=...)`` returns the critical speed,
the frequency of the oscillation at the stability boundary (the imaginary
eigenvalue) and the kinematic frequency ``V_cr / beta``.  The routes:

``"eigenvalues"``
    The speed at which the spectral abscissa of the closed-loop state matrix
    (report Section 3, errata item 1) crosses zero, found by bracketing and
    Brent's method; the frequency is the imaginary part of the critical pair.
``"routh-hurwitz"``
    The Hurwitz determinant ``H3 = a3 a2 a1 - a1^2 - a3^2 a0`` of
    ``s^4 + a3 s^3 + a2 s^2 + a1 s + a0``.  With ``a3 = c/V``, ``a1 = d/V`` and
    ``a2 = e + f/V^2`` it vanishes at ``V^2 = c d f / (d^2 + c^2 a0 - c d e)``;
    the frequency there is ``sqrt(a1/a3)``.
``"closed-form"``
    The report's ``omega_k^2 = X/(S Z)`` with the squared ``Z`` (errata item 2).

All three accept an added lateral stiffness (``K_g``) and a yaw gravitational
stiffness (``K_a``), so the same routes check the quasi-linear describing-function
model.  Routes are registered in :data:`LINEAR_METHODS`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np
from scipy.optimize import brentq

from .._validation import check_choice, check_finite, check_kwargs, check_positive
from ..results import RecordResult, to_jsonable
from .closed_form import hunting_condition
from .parameters import WheelsetParameters
from .plant import Wheelset

__all__ = ["LinearStability", "linear_stability", "LINEAR_METHODS", "spectral_abscissa"]

#: Relative tolerance of the eigenvalue route's root finding.
EIGEN_XTOL_REL = 1e-14
#: Speed grid (as multiples of the closed-form estimate) that brackets the crossing.
EIGEN_BRACKET_FACTORS = np.geomspace(1e-3, 1e3, 61)


@dataclass(frozen=True, repr=False)
class LinearStability(RecordResult):
    """Linear stability boundary of a wheelset on a cone.

    A record: its table (``to_csv``, ``to_pandas``) is one row.

    Attributes
    ----------
    critical_speed : float
        Speed above which small motions grow (length/s); ``inf`` if the model
        is stable at every speed.
    oscillation_frequency : float
        Frequency of the oscillation at the boundary, imaginary part of the
        critical eigenvalue (rad/s); NaN when ``critical_speed`` is inf.
    kinematic_frequency : float
        ``V_cr / beta`` with ``beta = sqrt(r0 l / alpha)`` (rad/s).
    conicity : float
        Cone conicity ``alpha`` (1).
    method : str
        Route used.
    stable_at_all_speeds : bool
    units : Mapping[str, str]
    """

    critical_speed: float
    oscillation_frequency: float
    kinematic_frequency: float
    conicity: float
    method: str
    stable_at_all_speeds: bool
    units: Mapping[str, str] = field(default_factory=dict)

    no_plot_reason = ("three numbers for one cone (critical speed and two frequencies); for a "
                      "picture plot critical_speed_curve or bifurcation_diagram")

    def to_dict(self) -> dict:
        """JSON-safe dictionary with a ``units`` mapping."""
        return {
            "critical_speed": to_jsonable(self.critical_speed),
            "oscillation_frequency": to_jsonable(self.oscillation_frequency),
            "kinematic_frequency": to_jsonable(self.kinematic_frequency),
            "conicity": self.conicity,
            "method": self.method,
            "stable_at_all_speeds": self.stable_at_all_speeds,
            "units": dict(self.units),
        }


def spectral_abscissa(params: WheelsetParameters, speed, conicity, lateral_stiffness=0.0,
                      yaw_stiffness=0.0):
    """Largest real part of the eigenvalues of the quasi-linear state matrix (1/s), vectorized."""
    A = Wheelset(params).state_matrix(speed, conicity, lateral_stiffness, yaw_stiffness)
    return np.max(np.linalg.eigvals(A).real, axis=-1)


def _routh(params, alpha, kg, ka):
    p = params
    cL, cT = 2 * p.f_L / p.m, 2 * p.f_T * p.l**2 / p.C
    ky, kp = p.k_y + kg, p.k_psi - ka
    c = cL + cT
    d = cL * kp / p.C + cT * ky / p.m
    e = kp / p.C + ky / p.m
    f = cL * cT
    a0 = ky * kp / (p.m * p.C) + 4 * p.f_T * p.f_L * p.l * alpha / (p.r0 * p.m * p.C)
    den = d * d + c * c * a0 - c * d * e
    if not (den > 0 and d > 0 and c > 0):
        return math.inf, math.nan
    return math.sqrt(c * d * f / den), math.sqrt(d / c)


def _closed_form(params, alpha, kg, ka):
    hc = hunting_condition(params, alpha, kg, ka)
    V = float(hc["critical_speed"])
    if not math.isfinite(V) or V <= 0:
        return math.inf, math.nan
    return V, float(hc["frequency"])


def _eigenvalues(params, alpha, kg, ka):
    guess, _ = _routh(params, alpha, kg, ka)
    if not math.isfinite(guess):
        guess = math.sqrt(params.r0 * params.l / alpha) * math.sqrt(params.k_psi / params.C)
    speeds = guess * EIGEN_BRACKET_FACTORS
    sa = spectral_abscissa(params, speeds, alpha, kg, ka)
    sign_change = np.nonzero((sa[:-1] < 0) & (sa[1:] >= 0))[0]
    if sign_change.size == 0:
        return math.inf, math.nan
    i = sign_change[0]
    fun = lambda V: float(spectral_abscissa(params, V, alpha, kg, ka))
    V = brentq(fun, speeds[i], speeds[i + 1], xtol=EIGEN_XTOL_REL * speeds[i],
               rtol=4 * np.finfo(float).eps, maxiter=500)
    ev = np.linalg.eigvals(Wheelset(params).state_matrix(V, alpha, kg, ka))
    crit = ev[np.argmax(ev.real)]
    return V, abs(float(crit.imag))


#: Registry of linear-stability routes: name -> function(params, alpha, K_g, K_a) -> (V_cr, omega).
LINEAR_METHODS: dict[str, Callable] = {
    "eigenvalues": _eigenvalues,
    "routh-hurwitz": _routh,
    "closed-form": _closed_form,
}


def linear_stability(params: WheelsetParameters, conicity: float, *, method: str = "eigenvalues",
                     lateral_stiffness: float = 0.0, yaw_stiffness: float = 0.0,
                     **kwargs) -> LinearStability:
    """Critical speed and frequencies of the wheelset on a cone of conicity ``alpha``.

    Parameters
    ----------
    params : WheelsetParameters
    conicity : float
        Cone conicity ``alpha`` (1), > 0.
    method : {'eigenvalues', 'routh-hurwitz', 'closed-form'}
        Route (see module docstring); all agree to rounding.
    lateral_stiffness : float, default 0
        Added lateral stiffness, e.g. gravitational ``K_g`` (force/length).
    yaw_stiffness : float, default 0
        Yaw gravitational stiffness ``K_a`` (force length/rad).

    Returns
    -------
    LinearStability

    Examples
    --------
    >>> from dfhunt.wheelset.parameters import get_preset
    >>> r = linear_stability(get_preset("garg-base"), 0.05)
    >>> round(r.critical_speed, 3), round(r.oscillation_frequency, 3), round(r.kinematic_frequency, 3)
    (184.16, 21.146, 21.265)
    """
    check_kwargs(kwargs, "linear_stability")
    alpha = check_positive(conicity, "conicity")
    kg = check_finite(lateral_stiffness, "lateral_stiffness", params.unit_of("k_y"))
    ka = check_finite(yaw_stiffness, "yaw_stiffness", params.unit_of("k_psi"))
    route = check_choice(method, LINEAR_METHODS, "method")
    V, omega = route(params, alpha, kg, ka)
    beta = math.sqrt(params.r0 * params.l / alpha)
    L, T = params.units.length, params.units.time
    return LinearStability(
        critical_speed=V,
        oscillation_frequency=omega,
        kinematic_frequency=V / beta if math.isfinite(V) else math.nan,
        conicity=alpha,
        method=method,
        stable_at_all_speeds=not math.isfinite(V),
        units={"critical_speed": f"{L}/{T}", "oscillation_frequency": f"rad/{T}",
               "kinematic_frequency": f"rad/{T}", "conicity": "1"},
    )

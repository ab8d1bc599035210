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
model.  Routes are registered in :data:`LINEAR_METHODS`; every route is vectorized,
so a parameter family (:mod:`~dfhunt.wheelset.parameters`) or an array of
conicities is computed at once, with the numbers of a loop over its members.

:func:`hurwitz_stable` is the sign test behind the Routh-Hurwitz route: the
quartic ``s^4 + a3 s^3 + a2 s^2 + a1 s + a0`` has every root in the left half
plane exactly when every coefficient and ``H3`` are positive (Lienard-Chipart).
It tells stable from unstable like the sign of the spectral abscissa, without
eigenvalues, and :func:`hurwitz_margin` is a continuous function with that sign
for refining a stability boundary.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np

from .._validation import check_choice, check_finite, check_kwargs, check_positive
from ..engine.roots import grouped_bracketed_roots
from ..results import RecordResult, to_jsonable
from .closed_form import hunting_condition
from .parameters import WheelsetParameters
from .plant import Wheelset

__all__ = ["LinearStability", "linear_stability", "LINEAR_METHODS", "spectral_abscissa",
           "hurwitz_stable", "hurwitz_margin", "hurwitz_frequency"]

#: Relative tolerance of the eigenvalue route's root finding.
EIGEN_XTOL_REL = 1e-14
#: Speed grid (as multiples of the closed-form estimate) that brackets the crossing.
EIGEN_BRACKET_FACTORS = np.geomspace(1e-3, 1e3, 61)
#: Iterations allowed to the eigenvalue route's root refinement.
EIGEN_MAXITER = 500


@dataclass(frozen=True, repr=False)
class LinearStability(RecordResult):
    """Linear stability boundary of a wheelset on a cone.

    A record: its table (``to_csv``, ``to_pandas``) is one row.  For a parameter family
    or an array of conicities every attribute but ``method`` and ``units`` is an array of
    their broadcast shape.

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
            "conicity": to_jsonable(self.conicity),
            "method": self.method,
            "stable_at_all_speeds": to_jsonable(self.stable_at_all_speeds),
            "units": dict(self.units),
        }


def spectral_abscissa(params: WheelsetParameters, speed, conicity, lateral_stiffness=0.0,
                      yaw_stiffness=0.0):
    """Largest real part of the eigenvalues of the quasi-linear state matrix (1/s), vectorized."""
    A = Wheelset(params).state_matrix(speed, conicity, lateral_stiffness, yaw_stiffness)
    return np.max(np.linalg.eigvals(A).real, axis=-1)


def _coefficients(params, speed, conicity, lateral_stiffness, yaw_stiffness):
    return Wheelset(params).characteristic_coefficients(speed, conicity, lateral_stiffness,
                                                        yaw_stiffness)


def hurwitz_stable(params: WheelsetParameters, speed, conicity, lateral_stiffness=0.0,
                   yaw_stiffness=0.0) -> np.ndarray:
    """True where every eigenvalue of the quasi-linear model has a negative real part (vectorized).

    The Lienard-Chipart test on ``s^4 + a3 s^3 + a2 s^2 + a1 s + a0``
    (:meth:`Wheelset.characteristic_coefficients`): every ``a_i > 0`` and
    ``H3 = a3 a2 a1 - a1^2 - a3^2 a0 > 0``.  The same flags as
    ``spectral_abscissa(...) < 0``, at a hundredth of the cost (no eigenvalues).

    Parameters
    ----------
    params : WheelsetParameters
    speed : array_like
        Forward speed (length/s), > 0.
    conicity, lateral_stiffness, yaw_stiffness : array_like
        As in :func:`spectral_abscissa`; everything broadcasts.

    Returns
    -------
    ndarray of bool
    """
    return hurwitz_margin(params, speed, conicity, lateral_stiffness, yaw_stiffness) > 0


def hurwitz_margin(params: WheelsetParameters, speed, conicity, lateral_stiffness=0.0,
                   yaw_stiffness=0.0) -> np.ndarray:
    """A continuous function of the speed, > 0 exactly where the quasi-linear model is stable.

    ``H3`` where every coefficient is positive, else the smallest coefficient (<= 0):
    its zero in speed is the stability boundary (``H3 = 0``: a complex pair crosses,
    a Hopf point; ``a0 = 0``: a real eigenvalue crosses, a divergence).  Units mix
    between the two branches; only the sign and the zero matter.
    """
    a3, a2, a1, a0 = _coefficients(params, speed, conicity, lateral_stiffness, yaw_stiffness)
    h3 = a3 * a2 * a1 - a1 * a1 - a3 * a3 * a0
    low = np.minimum(np.minimum(a3, a2), np.minimum(a1, a0))
    return np.where(low > 0, h3, low)


def hurwitz_frequency(params: WheelsetParameters, speed, conicity, lateral_stiffness=0.0,
                      yaw_stiffness=0.0) -> np.ndarray:
    """``sqrt(a1/a3)`` (rad/s): the frequency of the imaginary pair on a Hopf boundary ``H3 = 0``.

    0 where a coefficient is <= 0 (beyond such a boundary a real eigenvalue is unstable:
    no oscillation), so that it can stand in for ``|Im|`` of the critical eigenvalue.
    """
    a3, a2, a1, a0 = _coefficients(params, speed, conicity, lateral_stiffness, yaw_stiffness)
    low = np.minimum(np.minimum(a3, a2), np.minimum(a1, a0))
    with np.errstate(invalid="ignore", divide="ignore"):
        return np.where(low > 0, np.sqrt(np.abs(a1 / a3)), 0.0)


def _routh(params, alpha, kg, ka):
    p = params
    cL, cT = 2 * p.f_L / p.m, 2 * p.f_T * (p.l * p.l) / p.C
    ky, kp = p.k_y + kg, p.k_psi - ka
    c = cL + cT
    d = cL * kp / p.C + cT * ky / p.m
    e = kp / p.C + ky / p.m
    f = cL * cT
    a0 = ky * kp / (p.m * p.C) + 4 * p.f_T * p.f_L * p.l * alpha / (p.r0 * p.m * p.C)
    den = d * d + c * c * a0 - c * d * e
    ok = (den > 0) & (d > 0) & (c > 0)
    with np.errstate(invalid="ignore", divide="ignore"):
        V = np.where(ok, np.sqrt(np.where(ok, c * d * f / np.where(ok, den, 1.0), 0.0)), math.inf)
        w = np.where(ok, np.sqrt(np.where(ok, d / c, 0.0)), math.nan)
    return V, w


def _closed_form(params, alpha, kg, ka):
    hc = hunting_condition(params, alpha, kg, ka)
    V = np.asarray(hc["critical_speed"])
    ok = np.isfinite(V) & (V > 0)
    return np.where(ok, V, math.inf), np.where(ok, hc["frequency"], math.nan)


def _eigenvalues(params, alpha, kg, ka):
    """Bracket the spectral abscissa's first sign change on a speed grid, refine it (vectorized).

    Every element is refined on its own (:func:`grouped_bracketed_roots`), so a family
    gives the numbers of a loop over its members.
    """
    shape = np.broadcast_shapes(params.shape, np.shape(alpha), np.shape(kg), np.shape(ka))
    alpha, kg, ka = (np.broadcast_to(np.asarray(v, dtype=float), shape) for v in (alpha, kg, ka))
    guess, _ = _routh(params, alpha, kg, ka)
    with np.errstate(invalid="ignore", divide="ignore"):
        fallback = np.sqrt(params.r0 * params.l / alpha) * np.sqrt(params.k_psi / params.C)
    guess = np.broadcast_to(np.where(np.isfinite(guess), guess, fallback), shape)
    pe = _right_aligned(params, len(shape)).expand_dims(1)
    speeds = guess[..., None] * EIGEN_BRACKET_FACTORS
    sa = spectral_abscissa(pe, speeds, alpha[..., None], kg[..., None], ka[..., None])
    cross = (sa[..., :-1] < 0) & (sa[..., 1:] >= 0)
    has = cross.any(axis=-1).ravel()
    first = np.argmax(cross, axis=-1).ravel()
    V = np.full(has.shape, math.inf)
    W = np.full(has.shape, math.nan)
    rows = np.flatnonzero(has)
    if rows.size:
        j = first[rows]
        flat = lambda a: np.ascontiguousarray(np.broadcast_to(a, shape)).ravel()  # noqa: E731
        al, g, k = flat(alpha)[rows], flat(kg)[rows], flat(ka)[rows]
        pr = _right_aligned(params, len(shape)).take(_family_index(params, shape)[rows])
        sp = speeds.reshape(-1, speeds.shape[-1])[rows]
        sg = sa.reshape(-1, sa.shape[-1])[rows]

        def fun(v, idx):
            return spectral_abscissa(_subset(pr, idx), v, al[idx], g[idx], k[idx])

        lo, hi = sp[np.arange(rows.size), j], sp[np.arange(rows.size), j + 1]
        v = grouped_bracketed_roots(fun, lo, hi, sg[np.arange(rows.size), j],
                                    sg[np.arange(rows.size), j + 1], xtol_rel=EIGEN_XTOL_REL,
                                    maxiter=EIGEN_MAXITER)
        ev = np.linalg.eigvals(Wheelset(pr).state_matrix(v, al, g, k))
        crit = np.take_along_axis(ev, np.argmax(ev.real, axis=-1)[..., None], axis=-1)[..., 0]
        V[rows], W[rows] = v, np.abs(crit.imag)
    return V.reshape(shape), W.reshape(shape)


def _right_aligned(params, ndim):
    """``params`` with every array field right-aligned to ``ndim`` dimensions."""
    if not params.is_family:
        return params
    import dataclasses

    changes = {}
    for n in params.varied:
        v = getattr(params, n)
        changes[n] = v.reshape((1,) * (ndim - v.ndim) + v.shape)
    return dataclasses.replace(params, **changes)


def _family_index(params, shape):
    """Flat index of the family member of every element of ``shape`` (C order)."""
    if not params.is_family:
        return np.zeros(math.prod(shape), dtype=np.intp)
    fam = np.arange(params.size).reshape(params.shape)
    return np.ascontiguousarray(np.broadcast_to(fam, shape)).ravel()


def _subset(params, idx):
    """The members ``idx`` of a 1-D family (``params`` itself for a single wheelset)."""
    return params.take(idx) if params.is_family else params


#: Registry of linear-stability routes: name -> function(params, alpha, K_g, K_a) -> (V_cr, omega).
LINEAR_METHODS: dict[str, Callable] = {
    "eigenvalues": _eigenvalues,
    "routh-hurwitz": _routh,
    "closed-form": _closed_form,
}


def linear_stability(params: WheelsetParameters, conicity, *, method: str = "eigenvalues",
                     lateral_stiffness=0.0, yaw_stiffness=0.0,
                     **kwargs) -> LinearStability:
    """Critical speed and frequencies of the wheelset on a cone of conicity ``alpha``.

    Parameters
    ----------
    params : WheelsetParameters
        One wheelset or a family (array fields), computed at once.
    conicity : float or array_like
        Cone conicity ``alpha`` (1), > 0.
    method : {'eigenvalues', 'routh-hurwitz', 'closed-form'}
        Route (see module docstring); all agree to rounding.
    lateral_stiffness : float or array_like, default 0
        Added lateral stiffness, e.g. gravitational ``K_g`` (force/length).
    yaw_stiffness : float or array_like, default 0
        Yaw gravitational stiffness ``K_a`` (force length/rad).

    Returns
    -------
    LinearStability
        Floats for a single wheelset and scalar arguments; otherwise arrays of the
        broadcast shape of ``params.shape`` and the arguments, each entry the number
        the single computation gives.

    Examples
    --------
    >>> from dfhunt.wheelset.parameters import get_preset
    >>> r = linear_stability(get_preset("garg-base"), 0.05)
    >>> round(r.critical_speed, 3), round(r.oscillation_frequency, 3), round(r.kinematic_frequency, 3)
    (184.16, 21.146, 21.265)
    >>> fam = linear_stability(get_preset("garg-base").sweep(k_psi=[5e4, 1e5, 5e5]), 0.05)
    >>> [round(v, 2) for v in fam.critical_speed.tolist()]
    [173.87, 184.16, 270.98]
    """
    check_kwargs(kwargs, "linear_stability")
    arrays = params.is_family or any(np.ndim(v) for v in (conicity, lateral_stiffness, yaw_stiffness))
    if arrays:
        alpha = _checked_array(conicity, "conicity", "1", positive=True)
        kg = _checked_array(lateral_stiffness, "lateral_stiffness", params.unit_of("k_y"))
        ka = _checked_array(yaw_stiffness, "yaw_stiffness", params.unit_of("k_psi"))
    else:
        alpha = check_positive(conicity, "conicity")
        kg = check_finite(lateral_stiffness, "lateral_stiffness", params.unit_of("k_y"))
        ka = check_finite(yaw_stiffness, "yaw_stiffness", params.unit_of("k_psi"))
    route = check_choice(method, LINEAR_METHODS, "method")
    V, omega = (np.asarray(x, dtype=float) for x in route(params, alpha, kg, ka))
    with np.errstate(invalid="ignore", divide="ignore"):
        beta = np.sqrt(params.r0 * params.l / alpha)
        kin = np.where(np.isfinite(V), V / beta, math.nan)
    shape = np.broadcast_shapes(V.shape, np.shape(alpha), params.shape)
    out = lambda x: np.array(np.broadcast_to(x, shape)) if arrays else float(x)  # noqa: E731
    L, T = params.units.length, params.units.time
    return LinearStability(
        critical_speed=out(V),
        oscillation_frequency=out(omega),
        kinematic_frequency=out(kin),
        conicity=out(alpha),
        method=method,
        stable_at_all_speeds=np.array(np.broadcast_to(~np.isfinite(V), shape)) if arrays
        else not math.isfinite(float(V)),
        units={"critical_speed": f"{L}/{T}", "oscillation_frequency": f"rad/{T}",
               "kinematic_frequency": f"rad/{T}", "conicity": "1"},
    )


def _checked_array(value, name, unit, *, positive=False):
    """A float array of ``value``: finite (and > 0 when ``positive``), with an error naming ``name``."""
    try:
        arr = np.asarray(value, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"`{name}` must hold numbers ({unit}); got {value!r}.") from None
    ok = np.isfinite(arr) & ((arr > 0) if positive else True)
    if not np.all(ok):
        bad = float(arr[~ok].ravel()[0])
        need = "finite and > 0" if positive else "finite"
        raise ValueError(f"`{name}` must be {need} ({unit}); got {bad!r}.")
    return arr

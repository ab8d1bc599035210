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

Two linear models
-----------------
``linear_stability(params, conicity)`` is the report's Section 3 model: a cone
of conicity ``alpha`` with **no** gravitational stiffness (``K_g = K_a = 0``).
For garg-base and ``alpha = 0.05`` it gives 184.160 ft/s.

``linear_stability(params, profile=prof)`` linearises the profile at the centred
position — the limit ``Y1 -> 0`` of the report's ``V_cr(Y1)`` scheme: the centred
conicity, the profile's own gravitational stiffness ``K_g*(0)`` (in series with
``params.k_track``) and yaw gravitational stiffness ``K_a*(0)``.  A straight cone
has ``K_g = 2 W alpha / l`` and ``K_a = W l alpha``; for garg-base on
``cone:0.05`` (115.92 lbf/ft in series with the 1e6 lbf/ft track, 362.25 lbf
ft/rad) the boundary is 184.258 ft/s with ``omega_k = 21.276`` rad/s — the
report's text value "184.26 ft/sec", which is therefore not a misprint of
184.160 but the other model.  On the report's new conical wheel the same
linearisation gives the Hopf speed 181.124 ft/s; its sign decides whether the
centred wheelset is stable (:func:`dfhunt.wheelset.verdict.centre_stability`).  Each result names its
model (:attr:`LinearStability.model`, :data:`LINEAR_MODELS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np

from ..._validation import check_choice, check_finite, check_kwargs, check_positive
from ...engine.roots import grouped_bracketed_roots
from ...results import RecordResult, to_jsonable
from ..closed_form import hunting_condition
from ..parameters import WheelsetParameters, check_params
from ._hurwitz import hurwitz_frequency, hurwitz_margin, hurwitz_stable, spectral_abscissa
from ..plant import Wheelset
from ..report_df import series_stiffness

__all__ = ["LinearStability", "linear_stability", "LINEAR_METHODS", "LINEAR_MODELS", "spectral_abscissa",
           "hurwitz_stable", "hurwitz_margin", "hurwitz_frequency", "profile_linearisation",
           "linear_cross_check", "LINEAR_ROUTES_RTOL", "linear_routes_spread", "member_label",
           "named_members", "CROSS_CHECK_NAMED_MEMBERS"]

#: The linear models a :class:`LinearStability` can describe: key -> what it is.
LINEAR_MODELS = {
    "section-3-cone": "report Section 3: a straight cone of conicity alpha, no gravitational "
                      "stiffness (K_g = K_a = 0)",
    "profile-linearised": "the profile linearised at y = 0 (the V_cr(Y1) scheme at Y1 -> 0): its "
                          "centred conicity, gravitational stiffness K_g*(0) in series with k_track, "
                          "and yaw gravitational stiffness K_a*(0)",
    "quasi-linear": "a cone of conicity alpha with the given lateral (K_g) and yaw (K_a) stiffnesses",
}


#: Relative tolerance of the eigenvalue route's root finding.
EIGEN_XTOL_REL = 1e-14
#: Relative agreement of the three routes' critical speeds required by :func:`linear_cross_check`
#: (they agree to ~1e-12 on real wheelsets; far beyond it the model is ill-conditioned).
LINEAR_ROUTES_RTOL = 1e-6
#: Speed grid (as multiples of the closed-form estimate) that brackets the crossing.
EIGEN_BRACKET_FACTORS = np.geomspace(1e-3, 1e3, 61)
#: Iterations allowed to the eigenvalue route's root refinement.
EIGEN_MAXITER = 500


@dataclass(frozen=True, repr=False)
class LinearStability(RecordResult):
    """Linear stability boundary of a wheelset on a cone.

    A record: its table (``to_csv``, ``to_pandas``) is one row.  For a parameter family
    or an array of conicities every numeric attribute is an array of their broadcast shape.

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
        Cone (or centred) conicity ``alpha`` (1).
    method : str
        Route used.
    stable_at_all_speeds : bool
    lateral_stiffness : float
        ``K_g`` added to ``k_y`` (force/length; 0 in the Section 3 model).
    yaw_stiffness : float
        ``K_a`` subtracted from ``k_psi`` (force length/rad; 0 in the Section 3 model).
    model : str
        Which linear model (a key of :data:`LINEAR_MODELS`).
    profile : str or None
        Name of the linearised profile (``model == 'profile-linearised'``).
    k_track : float or None
        The track stiffness in series with the profile's ``K_g`` (force/length; inf:
        rigid), for ``model == 'profile-linearised'``.
    units : Mapping[str, str]
    """

    critical_speed: float
    oscillation_frequency: float
    kinematic_frequency: float
    conicity: float
    method: str
    stable_at_all_speeds: bool
    lateral_stiffness: float = 0.0
    yaw_stiffness: float = 0.0
    model: str = "section-3-cone"
    profile: str | None = None
    k_track: float | None = None
    units: Mapping[str, str] = field(default_factory=dict)

    no_plot_reason = ("three numbers for one cone (critical speed and two frequencies); for a "
                      "picture plot critical_speed_curve or bifurcation_diagram")

    @property
    def model_description(self) -> str:
        """One sentence naming the model and its stiffnesses (a family's values as their range)."""
        from ._text import describe_linear_model

        return describe_linear_model(self)

    def stable_at(self, speed) -> np.ndarray:
        """Whether the centred wheelset is linearly (asymptotically) stable at ``speed`` (vectorized).

        ``speed < critical_speed`` (length/time): the Hurwitz determinant of the
        4th-order model changes sign only at the critical speed.
        """
        return np.asarray(speed, dtype=float) < self.critical_speed

    def to_dict(self) -> dict:
        """JSON-safe dictionary with a ``units`` mapping and the ``model``."""
        return {
            "critical_speed": to_jsonable(self.critical_speed),
            "oscillation_frequency": to_jsonable(self.oscillation_frequency),
            "kinematic_frequency": to_jsonable(self.kinematic_frequency),
            "conicity": to_jsonable(self.conicity),
            "method": self.method,
            "stable_at_all_speeds": to_jsonable(self.stable_at_all_speeds),
            "model": self.model,
            "model_description": self.model_description,
            "profile": self.profile,
            "lateral_stiffness": to_jsonable(self.lateral_stiffness),
            "yaw_stiffness": to_jsonable(self.yaw_stiffness),
            "k_track": to_jsonable(self.k_track),
            "units": dict(self.units),
        }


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


def profile_linearisation(params: WheelsetParameters, profile,
                          lateral_blocks=()) -> tuple[float, float, float]:
    """The profile's centred (zero-amplitude) conicity, ``K_g`` and ``K_a``.

    Parameters
    ----------
    params : WheelsetParameters
        One wheelset, or a family: then ``K_g`` and ``K_a`` are arrays of ``params.shape``
        (the profile protocol takes one axle load and half gauge, so it is evaluated once per
        distinct ``(W, l)`` pair, not per member).
    profile : PolynomialProfile or any object of the profile protocol
        In the length unit of ``params``.
    lateral_blocks : sequence, default ()
        Extra lateral-force blocks (e.g. the flange deadband spring); their
        describing functions at zero amplitude add to ``K_g`` (a deadband adds 0).

    Returns
    -------
    conicity : float
        ``alpha_e*(0) = Delta_r'(0)/2`` (1; both describing-function variants agree at 0).
    lateral_stiffness : float
        ``K_g*(0)`` in series with ``params.k_track`` (force/length).
    yaw_stiffness : float
        ``K_a*(0)`` (force length/rad).

    Examples
    --------
    A cone: ``K_g = 2 W alpha / l`` (here in series with the 1e6 lbf/ft track),
    ``K_a = W l alpha``.

    >>> from dfhunt.wheelset.parameters import get_preset
    >>> from dfhunt.wheelset.profile import PolynomialProfile
    >>> p = get_preset("garg-base")
    >>> a, kg, ka = profile_linearisation(p, PolynomialProfile.cone(0.05))
    >>> a, round(kg, 4), round(ka, 2)
    (0.05, 115.9066, 362.25)
    """
    if profile.length_unit != params.units.length:
        raise ValueError(
            f"profile length unit {profile.length_unit!r} differs from the parameters' "
            f"{params.units.length!r}; convert with profile.to_length_unit({params.units.length!r})."
        )
    p = params
    alpha = float(np.asarray(profile.conicity_df(0.0)))
    kg = _centred(profile.gravitational_stiffness_df, p)
    with np.errstate(invalid="ignore", divide="ignore"):
        kg = np.where(np.isinf(p.k_track), kg, kg * p.k_track / (kg + p.k_track)) if p.is_family \
            else float(series_stiffness(kg, p.k_track))
    ka = _centred(profile.yaw_gravitational_stiffness_df, p)
    for blk in lateral_blocks:
        k0 = float(np.real(np.asarray(blk.describing_function(0.0))))
        if not math.isfinite(k0):
            raise ValueError(
                f"lateral block {getattr(blk, 'name', blk)!r} has no finite describing function at "
                "zero amplitude, so the centred wheelset cannot be linearised with it."
            )
        kg = kg + k0
    return alpha, kg, ka


def _centred(method, params):
    """``method(0, W, l)`` of a profile (float), or an array of ``params.shape`` for a family.

    Evaluated once per distinct ``(W, l)`` pair (a loop over pairs, not over members).
    """
    if np.ndim(params.W) == 0 and np.ndim(params.l) == 0:
        return float(np.asarray(method(0.0, float(params.W), float(params.l))))
    W, l = (np.ascontiguousarray(params.values_of(n)).ravel() for n in ("W", "l"))
    pairs, inverse = np.unique(np.stack([W, l], axis=-1), axis=0, return_inverse=True)
    values = np.array([float(np.asarray(method(0.0, float(w), float(ll)))) for w, ll in pairs])
    return values[inverse.ravel()].reshape(params.shape)


def linear_stability(params: WheelsetParameters, conicity=None, *, profile=None,
                     method: str = "eigenvalues", lateral_stiffness=0.0, yaw_stiffness=0.0,
                     lateral_blocks=(), **kwargs) -> LinearStability:
    """Critical speed and frequencies of the centred wheelset: on a cone, or on a linearised profile.

    Parameters
    ----------
    params : WheelsetParameters
        One wheelset or a family (array fields), computed at once (with ``conicity`` or
        ``profile``).
    conicity : float or array_like, optional
        Cone conicity ``alpha`` (1), > 0: the report's Section 3 model
        (``model = 'section-3-cone'``; with ``lateral_stiffness`` or ``yaw_stiffness``:
        ``'quasi-linear'``).
    profile : PolynomialProfile or any object of the profile protocol, optional
        Instead of ``conicity``: linearise the profile at ``y = 0`` with its own
        gravitational stiffnesses (:func:`profile_linearisation`;
        ``model = 'profile-linearised'``).  For ``cone:0.05`` on garg-base this is
        the report's text value 184.26 ft/s (184.258), not the Section 3 184.160.
    method : {'eigenvalues', 'routh-hurwitz', 'closed-form'}
        Route (see module docstring); all agree to rounding.
    lateral_stiffness : float or array_like, default 0
        Added lateral stiffness, e.g. gravitational ``K_g`` (force/length).  Not with ``profile``.
    yaw_stiffness : float or array_like, default 0
        Yaw gravitational stiffness ``K_a`` (force length/rad).  Not with ``profile``.
    lateral_blocks : sequence, default ()
        With ``profile``: extra lateral blocks linearised at zero amplitude
        (:func:`profile_linearisation`).

    Returns
    -------
    LinearStability
        Floats for a single wheelset and scalar arguments; otherwise arrays of the
        broadcast shape of ``params.shape`` and the arguments, each entry the number
        the single computation gives.

    Examples
    --------
    >>> from dfhunt.wheelset.parameters import get_preset
    >>> from dfhunt.wheelset.profile import PolynomialProfile
    >>> r = linear_stability(get_preset("garg-base"), 0.05)
    >>> round(r.critical_speed, 3), round(r.oscillation_frequency, 3), round(r.kinematic_frequency, 3)
    (184.16, 21.146, 21.265)
    >>> r.model
    'section-3-cone'
    >>> c = linear_stability(get_preset("garg-base"), profile=PolynomialProfile.cone(0.05))
    >>> round(c.critical_speed, 3), round(c.kinematic_frequency, 3), c.model
    (184.258, 21.276, 'profile-linearised')
    >>> fam = linear_stability(get_preset("garg-base").sweep(k_psi=[5e4, 1e5, 5e5]), 0.05)
    >>> [round(v, 2) for v in fam.critical_speed.tolist()]
    [173.87, 184.16, 270.98]
    """
    check_kwargs(kwargs, "linear_stability")
    check_params(params, "linear_stability")
    name = None
    if profile is not None:
        if conicity is not None:
            raise ValueError(
                "pass either `conicity` (the Section 3 cone, no gravitational stiffness) or "
                "`profile` (linearised with its own K_g, K_a), not both."
            )
        if np.any(np.asarray(lateral_stiffness) != 0.0) or np.any(np.asarray(yaw_stiffness) != 0.0):
            raise ValueError(
                "`lateral_stiffness` and `yaw_stiffness` come from the profile when `profile` is "
                "given; pass them with `conicity` instead."
            )
        alpha, kg, ka = profile_linearisation(params, profile, lateral_blocks)
        if not alpha > 0:
            raise ValueError(
                f"profile {getattr(profile, 'name', '')!r} has centred conicity {alpha:g} <= 0: the "
                "linear model has no kinematic oscillation (beta undefined); use a profile with "
                "Delta_r'(0) > 0."
            )
        model, name = "profile-linearised", str(getattr(profile, "name", "") or "custom")
        arrays = params.is_family
    elif tuple(lateral_blocks):
        raise ValueError("`lateral_blocks` are linearised with a `profile`; pass `profile=` too.")
    elif conicity is None:
        raise ValueError(
            "`conicity` (a cone, report Section 3) or `profile` (linearised at y = 0) is needed; "
            "e.g. linear_stability(params, 0.05) or linear_stability(params, profile=prof)."
        )
    else:
        arrays = params.is_family or any(np.ndim(v) for v in (conicity, lateral_stiffness, yaw_stiffness))
        if arrays:
            alpha = _checked_array(conicity, "conicity", "1", positive=True)
            kg = _checked_array(lateral_stiffness, "lateral_stiffness", params.unit_of("k_y"))
            ka = _checked_array(yaw_stiffness, "yaw_stiffness", params.unit_of("k_psi"))
        else:
            alpha = check_positive(conicity, "conicity")
            kg = check_finite(lateral_stiffness, "lateral_stiffness", params.unit_of("k_y"))
            ka = check_finite(yaw_stiffness, "yaw_stiffness", params.unit_of("k_psi"))
        model = "section-3-cone" if np.all(np.asarray(kg) == 0.0) and np.all(np.asarray(ka) == 0.0) \
            else "quasi-linear"
    params.check_scales(conicity=alpha)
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
        lateral_stiffness=out(kg),
        yaw_stiffness=out(ka),
        model=model,
        profile=name,
        k_track=(None if model != "profile-linearised" else np.array(params.values_of("k_track"))
                 if "k_track" in params.varied else float(params.k_track)),
        units={"critical_speed": f"{L}/{T}", "oscillation_frequency": f"rad/{T}",
               "kinematic_frequency": f"rad/{T}", "conicity": "1",
               "lateral_stiffness": params.unit_of("k_y"), "yaw_stiffness": params.unit_of("k_psi"),
               "k_track": params.unit_of("k_y")},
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


def linear_routes_spread(results: Mapping[str, LinearStability]):
    """Relative spread ``max |V_i - V_j| / min V`` of the routes' critical speeds, member by member.

    ``results``: route name -> :class:`LinearStability` of one wheelset or family.  Returns a
    float (an array of the family's shape), 0 where every route finds the model stable at every
    speed, ``inf`` where some find a critical speed and others none.

    Examples
    --------
    >>> from dfhunt.wheelset.parameters import get_preset
    >>> fam = get_preset("garg-base").sweep(f_T=[1e-15, 4e5])
    >>> spread = linear_routes_spread({m: linear_stability(fam, 0.05, method=m) for m in LINEAR_METHODS})
    >>> (spread > 1e3).tolist(), (spread < 1e-10).tolist()
    ([True, False], [False, True])
    """
    V = np.stack([np.asarray(r.critical_speed, dtype=float) for r in results.values()])  # (route, ...)
    none = np.all(np.isinf(V), axis=0)  # every route: stable at every speed
    with np.errstate(invalid="ignore"):
        each = np.where(none, 0.0, np.where(np.all(np.isfinite(V), axis=0),
                                            np.ptp(V, axis=0) / np.min(V, axis=0), np.inf))
    return float(each) if np.ndim(each) == 0 else each


#: Most family members a refusal of :func:`linear_cross_check` names.
CROSS_CHECK_NAMED_MEMBERS = 3


def member_label(params: WheelsetParameters, index) -> str:
    """``"f_T = 1e-15"``: the varied values of family member ``index`` (a tuple), for messages."""
    return ", ".join(f"{n} = {float(params.values_of(n)[index]):g}" for n in params.varied) \
        or f"member {tuple(int(i) for i in index)}"


def named_members(params: WheelsetParameters, bad, describe) -> str:
    """``"k_y = 2000: <describe(index)>; ... and 4 more"``: the first
    :data:`CROSS_CHECK_NAMED_MEMBERS` family members of ``bad`` (indices, worst first) named by
    :func:`member_label`, for a refusal's message."""
    named = "; ".join(f"{member_label(params, tuple(int(i) for i in b))}: {describe(tuple(b))}"
                      for b in bad[:CROSS_CHECK_NAMED_MEMBERS])
    extra = len(bad) - CROSS_CHECK_NAMED_MEMBERS
    return named + (f" and {extra} more" if extra > 0 else "")


def linear_cross_check(params: WheelsetParameters, conicity=None, *, rtol: float = LINEAR_ROUTES_RTOL,
                       **kwargs):
    """Every route of :data:`LINEAR_METHODS`, refused unless their critical speeds agree to ``rtol``.

    ``conicity`` and the keyword arguments (``profile=``, ``lateral_stiffness=``, ...) are
    those of :func:`linear_stability`; a family is checked member by member.

    Returns
    -------
    results : dict of LinearStability
        By route name.
    spread : float
        ``max |V_i - V_j| / V`` over the routes (0 when all are stable at every speed).

    Raises
    ------
    ValueError
        The routes disagree beyond ``rtol`` (or some find a critical speed and others
        none): the model is ill-conditioned for these parameters and no number is
        trustworthy; the message lists each route's answer.

    Examples
    --------
    >>> from dfhunt.wheelset.parameters import get_preset
    >>> results, spread = linear_cross_check(get_preset("garg-base"), 0.05)
    >>> sorted(results), spread < 1e-10
    (['closed-form', 'eigenvalues', 'routh-hurwitz'], True)
    """
    results = {m: linear_stability(params, conicity, method=m, **kwargs) for m in LINEAR_METHODS}
    each = linear_routes_spread(results)
    spread = float(np.max(each))
    if not spread <= rtol:
        raise ValueError(_disagreement(params, results, each, rtol))
    return results, spread


def _disagreement(params, results, each, rtol) -> str:
    """The refusal of :func:`linear_cross_check`: each route's answer (for a family: for up to
    :data:`CROSS_CHECK_NAMED_MEMBERS` members, named by their varied values)."""
    u = next(iter(results.values())).units["critical_speed"]
    V = {m: np.asarray(r.critical_speed, dtype=float) for m, r in results.items()}

    def answers(idx):
        return ", ".join(f"{m} " + ("stable at every speed" if math.isinf(float(v[idx]))
                                    else f"{float(v[idx]):.4g} {u}") for m, v in V.items())

    tail = (f"more than {rtol:g}): the model is ill-conditioned for these parameters, so no critical "
            "speed is reported; check for parameters many decades apart from the others (e.g. a "
            "creep coefficient near zero)")
    if np.ndim(each) == 0:
        return (f"the linear-stability routes disagree ({answers(())}; relative spread "
                f"{float(each):.1e}, {tail}")
    bad = np.argwhere(~(each <= rtol))  # the worst first
    bad = bad[np.argsort(-np.nan_to_num(each[tuple(bad.T)], nan=np.inf), kind="stable")]
    return (f"the linear-stability routes disagree for {len(bad)} of {each.size} members "
            f"({named_members(params, bad, answers)}; "
            f"relative spread up to {float(np.nanmax(np.where(np.isnan(each), np.inf, each))):.1e}, {tail}; "
            "drop those values from the family")

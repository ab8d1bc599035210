"""The speed at which a hunting limit cycle of a given amplitude exists (continuation in speed).

For every lateral amplitude ``Y`` the quasi-linear wheelset
(:class:`~dfhunt.wheelset.quasilinear.QuasiLinearWheelset`) loses stability at one
speed ``V(Y)``: there ``A(Y, V)`` has the imaginary pair ``+-j omega`` of a cycle of
amplitude ``Y``.  The curve ``V(Y)`` read sideways is the bifurcation diagram
(:mod:`.bifurcation`).  Three routes, registered in :data:`SPEED_METHODS`, agree to
about 1e-11:

``"closed-form"``
    The report's ``V_cr(Y1)`` (:func:`~dfhunt.wheelset.closed_form.critical_speed_curve`).
``"harmonic-balance"``
    ``det(j omega I - A(Y, V)) = 0`` solved for ``(V, omega)`` by Newton's method.
``"nyquist"``
    ``1 + alpha_e*(Y) G_{Y,V}(j omega) = 0`` with ``G`` the conicity loop.

The last two start from the lowest stable-to-unstable crossing of the spectral
abscissa on a speed grid (:data:`SPEED_BRACKET_FACTORS`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping

import numpy as np

from .._validation import as_amplitudes, check_choice, check_kwargs
from ..engine.roots import bracketed_roots, newton2
from ..results import TabularResult, describe_blocks
from .closed_form import closed_form_columns, critical_speed_curve, decode_reasons
from .creep import describe_creep
from .creep._balance import creep_speed_route
from .model import ModelParts, as_hunting_model
from .linear import hurwitz_frequency, hurwitz_margin
from .parameters import WheelsetParameters
from .plant import Wheelset
from .quasilinear import QuasiLinearWheelset

__all__ = ["CriticalSpeedAtAmplitude", "critical_speed_at_amplitude", "SPEED_METHODS",
           "SPEED_BRACKET_FACTORS", "SPEED_START_XTOL_REL"]

#: Speed grid for the starting brackets, as multiples of ``beta_e sqrt(k_psi / C)``.
SPEED_BRACKET_FACTORS = np.geomspace(1e-2, 1e2, 41)
#: Relative accuracy of the starting speeds; each route's Newton iteration then converges.
SPEED_START_XTOL_REL = 1e-4


def _speed_brackets(problem: QuasiLinearWheelset, Y: np.ndarray):
    """Lowest stable->unstable crossing in speed of the quasi-linear model, refined; per amplitude.

    Stability on the speed grid comes from the Hurwitz sign test on the characteristic
    polynomial (:func:`~dfhunt.wheelset.linear.hurwitz_stable`: the flags of the spectral
    abscissa's sign, without eigenvalues), the crossing is refined on
    :func:`~dfhunt.wheelset.linear.hurwitz_margin` and its frequency is
    :func:`~dfhunt.wheelset.linear.hurwitz_frequency`.  Returns ``V, omega`` (NaN where
    the quasi-linear system never loses stability on the bracket grid).  Used as starting
    values; each route then solves its own equation.
    """
    p = problem.params
    alpha = problem.conicity(Y)
    kg, ka = problem.lateral_stiffness(Y), problem.yaw_stiffness(Y)
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.sqrt(p.r0 * p.l / alpha) * math.sqrt(p.k_psi / p.C)
    ok = np.isfinite(scale) & (alpha > 0)
    scale = np.where(ok, scale, 1.0)
    Vg = scale[:, None] * SPEED_BRACKET_FACTORS[None, :]

    margin = hurwitz_margin(p, Vg, alpha[:, None], kg[:, None], ka[:, None])
    stable = margin > 0
    cross = stable[:, :-1] & ~stable[:, 1:]
    has = ok & cross.any(axis=1)
    j = np.argmax(cross, axis=1)
    rows = np.nonzero(has)[0]
    V = np.full(Y.shape, np.nan)
    W = np.full(Y.shape, np.nan)
    if rows.size:
        jr = j[rows]
        ar, gr, kr = alpha[rows], kg[rows], ka[rows]
        v = bracketed_roots(lambda vv: hurwitz_margin(p, vv, ar, gr, kr), Vg[rows, jr],
                            Vg[rows, jr + 1], margin[rows, jr], margin[rows, jr + 1],
                            xtol_rel=SPEED_START_XTOL_REL)
        V[rows] = v
        # a complex pair crosses where every coefficient stays positive beyond the boundary
        # (H3 < 0); a coefficient <= 0 there means a real eigenvalue: no oscillation (0)
        hopf = hurwitz_frequency(p, Vg[rows, jr + 1], ar, gr, kr) > 0
        W[rows] = np.where(hopf, hurwitz_frequency(p, v, ar, gr, kr), 0.0)
    return V, W


def _speed_closed_form(problem, Y):
    """The closed form in chunks of amplitudes (bounded memory); the reasons as an object array
    of shared strings (:func:`~dfhunt.wheelset.closed_form.decode_reasons`)."""
    from .quasilinear import CHUNK_POINTS

    p, Y = problem.params, np.asarray(Y, dtype=float)
    if Y.ndim != 1 or p.is_family:  # a grid of another shape: all at once
        c = critical_speed_curve(p, problem.profile, Y, conicity_df=problem.conicity_df,
                                 lateral_blocks=problem.lateral_blocks)
        return c.V_cr, c.frequency, c.valid, c.reason
    V, W = np.empty(Y.shape), np.empty(Y.shape)
    valid, code, labels = np.empty(Y.shape, dtype=bool), np.empty(Y.shape, dtype=np.uint8), ()
    for lo in range(0, Y.size, CHUNK_POINTS):
        y = as_amplitudes(Y[lo:lo + CHUNK_POINTS], "amplitudes", p.units.length)
        cols = closed_form_columns(p, problem.profile, y, problem.conicity_df, problem.lateral_blocks,
                                   coded=True)
        sl = slice(lo, lo + y.size)
        V[sl], W[sl], valid[sl] = cols["V_cr"], cols["frequency"], cols["valid"]
        code[sl], labels = cols["reason"]
    return V, W, valid, decode_reasons(code, labels)


def _flag_missing(problem, Y, V, W):
    valid = np.isfinite(V) & np.isfinite(W) & (W > 0) & np.asarray(problem.profile.in_domain(Y))
    reason = np.where(valid, "", "no stability boundary of the quasi-linear system at this amplitude")
    reason = np.where(np.asarray(problem.profile.in_domain(Y)), reason,
                      "outside the profile's validity interval")
    return valid, reason.astype(str)


def _speed_harmonic_balance(problem, Y):
    V0, W0 = _speed_brackets(problem, Y)
    V, W = V0.copy(), W0.copy()
    m = np.isfinite(V0)
    if np.any(m):
        v, w, _ = newton2(lambda vv, ww: problem.characteristic_determinant(Y[m], vv, ww), V0[m], W0[m])
        V[m], W[m] = v, w
    return (V, W) + _flag_missing(problem, Y, V, W)


def _speed_nyquist(problem, Y):
    """``1 + alpha_e*(Y) G_{Y,V}(j omega) = 0`` for ``(V, omega)``; G from the conicity loop."""
    p = problem.params
    V0, W0 = _speed_brackets(problem, Y)
    V, W = V0.copy(), W0.copy()
    m = np.isfinite(V0)
    if np.any(m):
        ws = Wheelset(p)
        loop = ws.conicity_loop(float(np.nanmedian(V0)))  # B and C do not depend on V
        B = np.asarray(loop.B, dtype=complex)
        C = np.asarray(loop.C, dtype=complex)
        ym = Y[m]
        alpha = problem.conicity(ym)
        kg = problem.lateral_stiffness(ym)
        ka = problem.yaw_stiffness(ym)

        def residual(vv, ww):
            M = -ws.state_matrix(vv, 0.0, kg, ka).astype(complex)
            M = M + 1j * ww[..., None, None] * np.eye(M.shape[-1])
            x = np.linalg.solve(M, np.broadcast_to(B, M.shape[:-2] + B.shape))
            G = (C @ x)[..., 0, 0]
            return 1.0 + alpha * G

        v, w, _ = newton2(residual, V0[m], W0[m])
        V[m], W[m] = v, w
    return (V, W) + _flag_missing(problem, Y, V, W)


#: Registry of speed-at-amplitude routes: name -> f(problem, Y) -> (V, omega, valid, reason).
SPEED_METHODS: dict[str, Callable] = {
    "closed-form": _speed_closed_form,
    "harmonic-balance": _speed_harmonic_balance,
    "nyquist": _speed_nyquist,
}


@dataclass(frozen=True, repr=False)
class CriticalSpeedAtAmplitude(ModelParts, TabularResult):
    """Result of :func:`critical_speed_at_amplitude`: the speed of a cycle of each amplitude.

    Every array has the shape of the amplitudes passed in; the table
    (:meth:`columns`, :meth:`to_csv`) is their flattened version.

    Attributes
    ----------
    amplitude : ndarray
        Lateral amplitude ``Y`` (length).
    speed : ndarray
        ``V(Y)`` (length/time): the speed at which a limit cycle of amplitude ``Y``
        exists — the quasi-linear system's stability boundary; NaN where ``valid`` is False.
    frequency : ndarray
        Cycle frequency there (rad/time).
    valid : ndarray of bool
    reason : ndarray of str
        Why a row is invalid ('' if valid).
    method : str
        Route (a key of :data:`SPEED_METHODS`).
    conicity_df : str
        Name of the conicity describing function (errata item 5).
    model : HuntingModel
        The model of the speeds (:class:`~dfhunt.wheelset.model.HuntingModel`); its ``params``,
        ``profile``, ``lateral_blocks`` and ``creep`` are properties of the result.
    units : Mapping[str, str]
    """

    amplitude: np.ndarray
    speed: np.ndarray
    frequency: np.ndarray
    valid: np.ndarray
    reason: np.ndarray
    method: str
    conicity_df: str
    model: object = field(repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = ("amplitude", "speed", "frequency", "valid", "reason")

    def columns(self) -> dict:
        """The flattened columns (one row per amplitude, in C order)."""
        return {name: np.ravel(getattr(self, name)) for name in self._columns}

    def _metadata(self):
        return {
            "shape": list(np.shape(self.amplitude)), "method": self.method,
            "conicity_df": self.conicity_df, "params": self.params.to_dict(),
            "profile": self.profile.to_dict() if hasattr(self.profile, "to_dict") else str(self.profile),
            "lateral_blocks": describe_blocks(self.lateral_blocks),
            "creep": describe_creep(self.creep),
        }

    def plot(self, ax=None, **kwargs):
        """``V(Y)`` against ``Y``; see :func:`dfhunt.plotting.curves.speed_at_amplitude_plot`."""
        from ..plotting.curves import speed_at_amplitude_plot

        return speed_at_amplitude_plot(self, ax=ax, **kwargs)

    _repr_span_columns: ClassVar[tuple[str, ...]] = ("speed",)

    def _repr_items(self):
        return super()._repr_items() + [f"shape={np.shape(self.amplitude)}"]


def critical_speed_at_amplitude(params, profile=None, amplitudes=None, *,
                                method: str = "harmonic-balance", conicity_df=None,
                                lateral_blocks=(), creep=None, **kwargs) -> CriticalSpeedAtAmplitude:
    """Speed ``V(Y)`` at which a cycle of amplitude ``Y`` exists, by any route (vectorized).

    Parameters
    ----------
    params, profile, conicity_df, lateral_blocks
        As in :func:`~dfhunt.wheelset.hunting.hunting_limit_cycles`.
    amplitudes : array_like
        Lateral amplitudes ``Y`` (length), any shape, inside the validity interval.
    method : {'closed-form', 'harmonic-balance', 'nyquist'}
        ``'harmonic-balance'`` solves ``det(j omega I - A(Y, V)) = 0`` for ``(V, omega)``;
        ``'nyquist'`` solves ``1 + alpha_e*(Y) G_{Y,V}(j omega) = 0``; both start
        from the spectral abscissa's sign change on a speed grid.
    creep : CreepModel or spec, optional
        Creep-force saturation, e.g. ``"she:0.3"`` (harmonic-balance route only,
        :func:`dfhunt.wheelset.creep._balance.creep_speed_route`); default linear creep.

    Returns
    -------
    CriticalSpeedAtAmplitude
        ``speed`` (length/time), ``frequency`` (rad/time), ``valid`` (bool) and
        ``reason`` (str), each of the amplitudes' shape.

    Examples
    --------
    The report's Appendix C prints ``V_cr`` = 181.1411 and 184.0901 ft/s at ``Y1`` = 0.005
    and 0.075 ft (within 6e-7 on the tread, README):

    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> r = critical_speed_at_amplitude(get_preset("garg-base"), get_profile("garg-conical-new"),
    ...                                 [0.005, 0.075])
    >>> [round(float(v), 3) for v in r.speed]
    [181.141, 184.09]
    """
    check_kwargs(kwargs, "critical_speed_at_amplitude")
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                             conicity_df=conicity_df, what="critical_speed_at_amplitude")
    if amplitudes is None:
        raise TypeError("critical_speed_at_amplitude(): `amplitudes` is required.")
    method, creep = model.diagram_method(method or "harmonic-balance"), model.creep
    params, profile = model.params, model.profile
    problem = model.quasilinear()
    route = check_choice(method, SPEED_METHODS, "method")
    if not creep.is_linear:
        route = creep_speed_route(creep, SPEED_BRACKET_FACTORS)
    L, T = params.units.length, params.units.time
    Y = as_amplitudes(amplitudes, "amplitudes", L)
    shape = Y.shape
    V, W, valid, reason = route(problem, Y.ravel())
    return CriticalSpeedAtAmplitude(
        amplitude=Y, speed=V.reshape(shape), frequency=W.reshape(shape),
        valid=np.asarray(valid).reshape(shape), reason=np.asarray(reason).astype(str).reshape(shape),
        method=method, conicity_df=problem.conicity_df.name, model=model,
        units={"amplitude": L, "speed": f"{L}/{T}", "frequency": f"rad/{T}", "valid": "", "reason": ""},
    )

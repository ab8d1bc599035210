"""Hunting limit cycles of the wheelset at a given speed, by three independent routes.

With the profile nonlinearities replaced by their describing functions at the
lateral amplitude ``Y`` the wheelset is the quasi-linear system
``x' = A(Y, V) x`` (:class:`~dfhunt.wheelset.quasilinear.QuasiLinearWheelset`).  A
(describing-function) limit cycle of amplitude ``Y`` and frequency ``omega`` at
speed ``V`` is a pair of imaginary eigenvalues ``+-j omega`` of ``A(Y, V)``.  The
routes, registered in :data:`HUNTING_METHODS`:

``"closed-form"``
    The report's ``V_cr(Y1)`` curve (:func:`~dfhunt.wheelset.closed_form.critical_speed_curve`,
    Section 4) inverted: the amplitudes where ``V_cr(Y) = V``.
``"harmonic-balance"``
    The multi-block harmonic balance ``det(j omega I - A(Y, V)) = 0``, a complex
    equation in the two unknowns ``(Y, omega)``: bracketed by the sign changes of
    the spectral abscissa of ``A(Y, V)`` on the amplitude grid, refined by Newton's
    method on the determinant.
``"nyquist"``
    The conicity block in the loop around :meth:`Wheelset.conicity_loop`, with
    ``K_g*(Y)`` and ``K_a*(Y)`` inside the (amplitude-dependent) plant: the
    intersections of ``G_Y(j omega)`` with ``-1/alpha_e*(Y)``, found by the generic
    engine :func:`dfhunt.engine.limit_cycles.find_limit_cycles`.

All three find *every* cycle whose amplitude lies in the profile's validity
interval (bracketing on a fine vectorized grid, then refining), and agree to
about 1e-12 relative for the same conicity describing function.  Two cycles closer together
than the grid spacing — within about 1e-8 (relative) of the speed of a fold — share
one grid cell and are not bracketed; refine ``amplitudes`` there.  Near the Hopf
point the amplitude is ill-conditioned (``V(Y) - V(0) ~ Y^2``), so the routes agree
only to ``eps / (Y dV/dY)`` relative.

Stability
---------
At speed ``V`` the quasi-linear system of amplitude ``Y`` is unstable exactly when
``V > V_cr(Y)`` (the Hurwitz determinant of the 4th-order model changes sign only
at ``V_cr``).  A cycle at ``Y*`` is therefore *stable* (orbitally, in the
describing-function sense) when ``dV_cr/dY > 0`` there: a larger amplitude sees a
stable quasi-linear system and decays back, a smaller one sees an unstable system
and grows.  This is the Loeb criterion of the Nyquist route and the sign of
``d Re(s)/dY < 0`` of the harmonic-balance route, which the tests cross-check.

The same cycles against speed — the speed at which a cycle of a given amplitude
exists, the bifurcation diagram, Hopf point and folds — are in
:mod:`.speed_at_amplitude` and :mod:`.bifurcation`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping

import numpy as np

from .._validation import check_choice, check_kwargs, check_positive
from ..engine.limit_cycles import find_limit_cycles
from ..engine.loci import NyquistLoci, nyquist_loci
from ..engine.roots import bracketed_roots, newton2, sign_change_brackets
from ..results import RecordResult, ResultCollection, describe_blocks, to_jsonable
from .closed_form import critical_speed_curve
from .creep import describe_creep
from .creep._balance import creep_hunting_route
from .model import HuntingModel, ModelParts, as_hunting_model
from .parameters import check_params
from .quasilinear import QuasiLinearWheelset
from .verdict import cycles_verdict, saturation_caveat

__all__ = ["HuntingCycle", "HuntingLimitCycles", "hunting_limit_cycles", "HUNTING_METHODS"]

#: Amplitudes of the ``-1/N`` locus drawn by :meth:`HuntingLimitCycles.plot` (Nyquist picture).
NYQUIST_PLOT_AMPLITUDES = 401
#: Frequencies (rad/time, log-spaced) of the ``G_Y(j omega)`` curves of that picture.
NYQUIST_PLOT_OMEGA = (1.0, 1e3, 800)

# ----------------------------------------------------------------------------
# results
# ----------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class HuntingCycle(RecordResult):
    """One hunting limit cycle (describing-function sense).

    Attributes
    ----------
    amplitude : float
        Lateral amplitude ``Y`` of the wheelset (length).
    frequency : float
        Angular frequency of the oscillation (rad/time).
    stable : bool
        Orbital stability in the describing-function sense (see the module docstring).
    speed : float
        Forward speed ``V`` (length/time).
    method : str
        Route that found the cycle.
    residual : float
        The route's own relative residual at the solution (1): ``|V_cr(Y)/V - 1|``
        (closed form), ``1/cond(j omega I - A)`` (harmonic balance) or
        ``|1 + G N|`` (Nyquist).
    effective_conicity : float
        ``alpha_e*(Y)`` (1).
    wavelength : float
        Hunting wavelength ``2 pi V / omega`` (length).
    yaw_amplitude : float
        Amplitude of the yaw angle ``psi`` in the cycle (rad), from the lateral equation
        of the quasi-linear model: ``psi = (k_y + K - m w^2 + j w 2 f_L/V) y / (2 f_L)``
        with ``K`` the lateral stiffness describing functions.
    yaw_phase : float
        Phase of ``psi`` relative to ``y`` (rad, in ``(-pi, pi]``; > 0: yaw leads).
    units : Mapping[str, str]
        Unit of every field (the preset's length and time).
    """

    amplitude: float
    frequency: float
    stable: bool
    speed: float
    method: str
    residual: float
    effective_conicity: float
    wavelength: float
    yaw_amplitude: float = math.nan
    yaw_phase: float = math.nan
    units: Mapping[str, str] = field(default_factory=dict, repr=False, compare=False)


@dataclass(frozen=True, repr=False)
class HuntingLimitCycles(ModelParts, ResultCollection):
    """Result of :func:`hunting_limit_cycles`: every cycle at one speed, sorted by amplitude.

    A sequence of :class:`HuntingCycle` (``len``, ``result[i]``, iteration) whose
    columns are arrays: ``result.amplitude``, ``result.frequency``, ``result.stable`` ...

    Attributes
    ----------
    cycles : tuple of HuntingCycle
        The cycles found in the searched amplitude interval (possibly none).
    speed : float
        Forward speed (length/time).
    method : str
        Route used (a key of :data:`HUNTING_METHODS`).
    conicity_df : str
        Name of the conicity describing function (errata item 5).
    amplitude_range : (float, float)
        Searched amplitude interval (length).
    model : HuntingModel
        What was solved (:class:`~dfhunt.wheelset.model.HuntingModel`, with the conicity DF
        of the cycles); ``params``, ``profile``, ``lateral_blocks`` and ``creep`` (the creep law
        and friction coefficient) are its fields (properties of the result), and its
        quasi-linear system (:meth:`~dfhunt.wheelset.model.HuntingModel.quasilinear`) gives
        :meth:`nyquist_problem`.
    units : Mapping[str, str]
        Unit of every column and scalar.
    centre_stable : bool or None
        Linear stability of the centred wheelset at this speed (the profile
        linearised with its zero-amplitude ``K_g``, ``K_a``;
        :func:`dfhunt.wheelset.verdict.centre_stability`).
    regime : str
        A key of :data:`dfhunt.wheelset.verdict.REGIMES`.
    centre_critical_speed : float
        Linear critical speed of that linearisation (length/time; inf if none).
    verdict : str
        What the cycles found mean, in one sentence (:func:`dfhunt.wheelset.verdict.stability_verdict`).
    """

    cycles: tuple
    speed: float
    method: str
    conicity_df: str
    amplitude_range: tuple
    model: HuntingModel = field(repr=False)
    units: Mapping[str, str] = field(default_factory=dict)
    centre_stable: bool | None = None
    regime: str = ""
    verdict: str = ""
    centre_critical_speed: float = math.nan

    def plot(self, ax=None, **kwargs):
        """Nyquist picture of the conicity loop at this speed (:meth:`nyquist_loci`); see
        :func:`dfhunt.plotting.nyquist.hunting_nyquist_plot`."""
        from ..plotting.nyquist import hunting_nyquist_plot

        if not self.creep.is_linear:
            raise ValueError(
                "the Nyquist picture has one SISO block in the loop and cannot show creep saturation "
                f"({self.creep.label}); plot bifurcation_diagram(..., creep=...) instead.")

        return hunting_nyquist_plot(self, ax=ax, **kwargs)

    def nyquist_problem(self):
        """``(plant, block, amplitudes)`` of the Nyquist route at this speed (for plotting)."""
        prob = self.model.quasilinear()
        lo, hi = self.amplitude_range
        return (prob.nyquist_plant(self.speed), prob.conicity_block(),
                np.linspace(lo, hi, NYQUIST_PLOT_AMPLITUDES))

    def nyquist_loci(self) -> NyquistLoci:
        """The Nyquist picture of this result, whatever route found the cycles: the conicity
        loop ``G_Y(j omega)`` at each cycle's amplitude (the middle amplitude without a
        cycle), the locus ``-1/alpha_e*(Y)`` on :data:`NYQUIST_PLOT_AMPLITUDES` amplitudes
        of the searched range, and the cycles (:func:`dfhunt.engine.loci.nyquist_loci`)."""
        plant, block, Y = self.nyquist_problem()
        L, T = self.params.units.length, self.params.units.time
        return nyquist_loci(plant, block, Y[Y > 0], np.geomspace(*NYQUIST_PLOT_OMEGA),
                            cycle_amplitude=self.amplitude, cycle_frequency=self.frequency,
                            cycle_stable=self.stable, units={"amplitude": L, "omega": f"rad/{T}"})

    _columns: ClassVar[tuple[str, ...]] = (
        "amplitude", "frequency", "stable", "residual", "effective_conicity",
        "wavelength", "yaw_amplitude", "yaw_phase",
    )

    def to_dict(self) -> dict:
        """JSON-safe: ``{"cycles": [...], "speed", "method", ..., "units": {...}}``."""
        return {
            "cycles": [c.to_dict() for c in self.cycles],
            "speed": self.speed,
            "method": self.method,
            "conicity_df": self.conicity_df,
            "amplitude_range": list(self.amplitude_range),
            "centre_stable": self.centre_stable,
            "centre_critical_speed": to_jsonable(self.centre_critical_speed),
            "regime": self.regime,
            "verdict": self.verdict,
            "params": self.params.to_dict(),
            "profile": self.profile.to_dict() if hasattr(self.profile, "to_dict") else str(self.profile),
            "lateral_blocks": describe_blocks(self.lateral_blocks),
            "creep": describe_creep(self.creep),
            "units": dict(self.units),
        }


# ----------------------------------------------------------------------------
# routes: each returns a list of dicts (amplitude, frequency, stable, residual)
# ----------------------------------------------------------------------------
def _closed_form_route(problem: QuasiLinearWheelset, V: float, Y: np.ndarray) -> list[dict]:
    """Invert the report's ``V_cr(Y)`` curve: roots of ``V_cr(Y)/V - 1`` on the grid."""
    p = problem.params
    kw = dict(conicity_df=problem.conicity_df, lateral_blocks=problem.lateral_blocks)

    def g(y):
        c = critical_speed_curve(p, problem.profile, y, **kw)
        return c.V_cr / V - 1.0, c

    f, curve = g(Y)
    idx = sign_change_brackets(Y, f, curve.valid & np.isfinite(f))
    if idx.size == 0:
        return []
    roots = bracketed_roots(lambda y: g(y)[0], Y[idx], Y[idx + 1], f[idx], f[idx + 1])
    fr, c = g(roots)
    # dV_cr/dY > 0 at the root  <=>  stable (module docstring); the bracket ends give the sign.
    stable = f[idx + 1] > f[idx]
    return [
        {"amplitude": float(y), "frequency": float(w), "stable": bool(s), "residual": float(abs(r))}
        for y, w, s, r in zip(roots, c.frequency, stable, fr)
    ]


def _harmonic_balance_route(problem: QuasiLinearWheelset, V: float, Y: np.ndarray) -> list[dict]:
    """``det(j omega I - A(Y, V)) = 0``: bracket on the spectral abscissa, polish by Newton."""

    def critical(y):
        return problem.critical_eigenvalue(y, V)

    sig, om = critical(Y)
    # a Hopf crossing needs a complex pair (a real eigenvalue through 0 is a static divergence)
    idx = sign_change_brackets(Y, sig, np.isfinite(sig))
    idx = idx[(om[idx] > 0) & (om[idx + 1] > 0)]
    if idx.size == 0:
        return []
    y0 = bracketed_roots(lambda y: critical(y)[0], Y[idx], Y[idx + 1], sig[idx], sig[idx + 1])
    w0 = critical(y0)[1]
    y1, w1, loeb = newton2(lambda y, w: problem.characteristic_determinant(y, V, w), y0, w0)
    res = problem.inverse_condition(y1, V, w1)
    return [
        {"amplitude": float(y), "frequency": float(w), "stable": bool(lb > 0), "residual": float(r)}
        for y, w, lb, r in zip(y1, w1, loeb, res)
    ]


def _nyquist_route(problem: QuasiLinearWheelset, V: float, Y: np.ndarray) -> list[dict]:
    """Intersections of ``G_Y(j omega)`` with ``-1/alpha_e*(Y)`` by the generic SISO engine."""
    res = find_limit_cycles(problem.nyquist_plant(V), problem.conicity_block(), amplitudes=Y)
    if res.unconverged:
        raise ValueError(
            f"the Nyquist route left {len(res.unconverged)} candidate(s) unconverged at V = {V:g}: "
            f"{res.unconverged[:3]}; refine the amplitude grid or use method='harmonic-balance'."
        )
    return [
        {"amplitude": c.amplitude, "frequency": c.frequency, "stable": c.stable,
         "residual": c.residual}
        for c in res.cycles
    ]


#: Registry of hunting routes: name -> function(problem, speed, amplitude_grid) -> list of cycles.
HUNTING_METHODS: dict[str, Callable] = {
    "closed-form": _closed_form_route,
    "harmonic-balance": _harmonic_balance_route,
    "nyquist": _nyquist_route,
}


def hunting_limit_cycles(params, profile=None, speed: float | None = None, *,
                         method: str | None = None, conicity_df=None,
                         lateral_blocks=(), amplitudes=None, creep=None, **kwargs) -> HuntingLimitCycles:
    """All hunting limit cycles of the wheelset at ``speed`` (describing-function analysis).

    Parameters
    ----------
    params : HuntingModel or WheelsetParameters
        The model (:class:`~dfhunt.wheelset.model.HuntingModel`), or parameters that build one
        with ``profile``, ``conicity_df``, ``lateral_blocks`` and ``creep``.
    profile : PolynomialProfile or any object of the profile protocol
        In the length unit of ``params`` (:mod:`dfhunt.wheelset.profile`); not with a model.
    speed : float
        Forward speed ``V`` (length/time), > 0 (by keyword with a model).
    method : {'closed-form', 'harmonic-balance', 'nyquist'}, optional
        Route (module docstring); all agree to rounding.  Default 'closed-form', or
        'harmonic-balance' with creep saturation (the only route that includes it).
    conicity_df : {'report', 'sidf'} or ConicityDF, default 'report'
        Effective-conicity describing function (errata item 5;
        :func:`~dfhunt.wheelset.report_df.get_conicity_df`).
    lateral_blocks : sequence, default ()
        Extra lateral-force blocks (e.g. a flange deadband spring) whose describing
        functions ``N(Y)`` (force/length) add to the lateral stiffness in every route.
    amplitudes : array_like, optional
        Amplitude grid (length) on which cycles are bracketed before refinement;
        default :data:`~dfhunt.wheelset.quasilinear.DEFAULT_AMPLITUDE_POINTS` points over
        ``[0, profile.max_amplitude]``.  Must lie in the validity interval.
    creep : CreepModel or spec, optional
        Creep-force saturation, e.g. ``"she:0.3"`` (:func:`dfhunt.wheelset.creep.creep_model`);
        default linear creep.  Solved by the vector harmonic balance
        (:mod:`dfhunt.wheelset.creep._balance`); the closed-form and Nyquist routes refuse it.

    Returns
    -------
    HuntingLimitCycles
        ``.cycles`` sorted by amplitude.

    Raises
    ------
    ValueError
        Unknown ``method`` or ``conicity_df``, bad ``speed``, amplitudes outside the
        profile's validity interval, a profile in another length unit, or a profile
        without a finite validity interval and no ``amplitudes``.

    References
    ----------
    Garg, Section 4 (describing functions, computational scheme) and Appendix C.

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> r = hunting_limit_cycles(get_preset("garg-base"), get_profile("garg-conical-new"), 150.0)
    >>> [(round(c.amplitude, 4), round(c.frequency, 3), c.stable) for c in r.cycles]
    [(0.1359, 22.949, False)]
    """
    check_kwargs(kwargs, "hunting_limit_cycles")
    if not isinstance(params, HuntingModel):
        check_params(params, "hunting_limit_cycles")  # the error names this function
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                             conicity_df=conicity_df, what="hunting_limit_cycles")
    method, creep, p, profile = model.diagram_method(method), model.creep, model.params, model.profile
    L, T = p.units.length, p.units.time
    if speed is None:
        raise TypeError("hunting_limit_cycles(): `speed` is required.")
    V = check_positive(speed, "speed", f"{L}/{T}")
    p.check_scales(speed=V)
    problem = model.quasilinear()
    route = check_choice(method, HUNTING_METHODS, "method")
    if not creep.is_linear:
        route = creep_hunting_route(creep)
    Y = problem.amplitude_grid(amplitudes)
    found = sorted(route(problem, V, Y), key=lambda c: c["amplitude"])
    Yc = np.array([c["amplitude"] for c in found])
    wc = np.array([c["frequency"] for c in found])
    alpha = problem.conicity(Yc)
    ratio = problem.yaw_ratio(Yc, wc, V)
    units = {"amplitude": L, "frequency": f"rad/{T}", "stable": "", "speed": f"{L}/{T}",
             "residual": "1", "effective_conicity": "1", "wavelength": L, "yaw_amplitude": "rad",
             "yaw_phase": "rad"}
    cycles = tuple(
        HuntingCycle(amplitude=c["amplitude"], frequency=c["frequency"], stable=c["stable"],
                     speed=V, method=method, residual=c["residual"],
                     effective_conicity=float(a), wavelength=2.0 * math.pi * V / c["frequency"],
                     yaw_amplitude=c.get("yaw_amplitude", float(abs(q) * c["amplitude"])),
                     yaw_phase=c.get("yaw_phase", float(np.angle(q))), units=units)
        for c, a, q in zip(found, alpha, ratio)
    )
    said = cycles_verdict(p, profile, V, [c.amplitude for c in cycles], [c.stable for c in cycles],
                          lateral_blocks=problem.lateral_blocks, limit=float(Y[-1]))
    caveat = saturation_caveat(creep, [c.amplitude for c in cycles], [c.stable for c in cycles],
                               speed=V, length_unit=L)
    if caveat:
        said["verdict"] = f"{said['verdict']} {caveat}"
    return HuntingLimitCycles(
        cycles=cycles, speed=V, method=method, conicity_df=problem.conicity_df.name,
        amplitude_range=(float(Y[0]), float(Y[-1])), model=model,
        units={**units, "centre_critical_speed": f"{L}/{T}", "amplitude_range": L},
        centre_stable=said["centre_stable"], regime=said["regime"], verdict=said["verdict"],
        centre_critical_speed=said["critical_speed"],
    )

"""Exact periodic orbits (hunting limit cycles) of the nonlinear wheelset equations.

The describing function predicts a hunting limit cycle of amplitude ``Y`` and
frequency ``omega`` (:func:`dfhunt.wheelset.hunting.hunting_limit_cycles`).  This
module finds the *exact* periodic orbits of the nonlinear equations of motion
(:mod:`dfhunt.wheelset.time_domain`) by single shooting with Floquet
multipliers (:mod:`dfhunt.engine.periodic`), starting from that prediction:

* the guess is ``y = Y cos(omega t)`` with ``psi`` from the lateral equation
  of the quasi-linear model, ``psi = ((k_y + K_g* - m omega^2) y + (2 f_L/V) y')/(2 f_L)``;
* the phase condition is ``y_dot(0) = 0`` (``t = 0`` at an extremum of ``y``);
* the amplitude is ``max_t |y(t)|`` over the orbit;
* stability: every Floquet multiplier but the trivial one (``= 1``, whose
  computed distance from 1 is reported as a check of the monodromy matrix)
  inside the unit circle.

:func:`~dfhunt.wheelset.speed_branch.orbit_branch` follows the family of orbits in
the speed by pseudo-arclength continuation (through the fold where the stable and
unstable cycles meet); :func:`~dfhunt.wheelset.df_accuracy.describing_function_accuracy`
tabulates the amplitude and frequency errors of the conicity describing functions
against the exact orbits.

The time-domain model has no series track spring: every function here uses
``params.replace(k_track=inf)`` for the describing-function guesses and
records that in its result (:func:`rigid_track`).

Every function takes ``creep=`` (creep-force saturation, :mod:`dfhunt.wheelset.creep`):
the equations of motion saturate their creep forces, the describing-function guesses
come from the vector harmonic balance (with the yaw phasor it solves), and every result
records the creep law and friction coefficient.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping, Sequence

import numpy as np

from .._validation import check_kwargs, check_positive
from ..engine.periodic import DEFAULT_ATOL, DEFAULT_RTOL, PeriodicOrbit, shoot_periodic_orbit
from ..results import ResultCollection, TabularResult, describe_blocks, to_jsonable
from .creep import describe_creep
from .hunting import hunting_limit_cycles
from .model import HuntingModel, ModelParts, as_hunting_model
from .parameters import WheelsetParameters
from .plant import STATE_NAMES
from .report_df import CONICITY_DFS, DEFAULT_CONICITY_DF, get_conicity_df

from .verdict import cycles_verdict

__all__ = [
    "WheelsetOrbit", "WheelsetOrbits", "periodic_orbit", "periodic_orbits",
    "describing_function_guesses", "guess_state", "rigid_track", "distinct_orbits",
    "orbit_rejection_reason", "ORBIT_RTOL", "ORBIT_ATOL", "ORBIT_MAX_ITERATIONS",
]

#: Relative tolerance of the orbit integration: amplitudes converge to ~1e-9 relative.
ORBIT_RTOL = DEFAULT_RTOL
#: Absolute tolerance of the orbit integration (state units).
ORBIT_ATOL = DEFAULT_ATOL
#: Factors by which :func:`periodic_orbit` scales a describing-function guess inwards when
#: shooting from it fails (a guess just outside an unstable cycle escapes within one period).
INWARD_RETRY_FACTORS = (0.95, 0.9)
#: Two orbits at one speed are the same when their amplitudes agree to this relative tolerance.
SAME_ORBIT_RTOL = 1e-5
#: Orbits whose amplitude is below this fraction of the profile's validity limit are
#: too close to the equilibrium to be told apart from it by shooting.
MIN_AMPLITUDE_FRACTION = 1e-3
#: ``conicity_df`` value of :func:`periodic_orbits` asking for the guesses of every registered
#: conicity describing function.
BOTH_CONICITY_DFS = "both"
#: Newton iterations of the shooting allowed by default.
ORBIT_MAX_ITERATIONS = 25


def rigid_track(params: WheelsetParameters) -> WheelsetParameters:
    """``params`` with ``k_track = inf``: the time-domain model has no series track spring.

    A :class:`~dfhunt.wheelset.model.HuntingModel` gives its own
    :meth:`~dfhunt.wheelset.model.HuntingModel.rigid_track` (the one rule, with the model's
    other parts).
    """
    if isinstance(params, HuntingModel):
        return params.rigid_track()
    return params if math.isinf(params.k_track) else params.replace(k_track=math.inf)


# -- results ----------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class WheelsetOrbit(ModelParts, TabularResult):
    """An exact periodic orbit (hunting limit cycle) of the nonlinear wheelset equations.

    The table (``columns``, ``to_csv``) is one period of the motion.

    Attributes
    ----------
    speed : float
        Forward speed ``V`` (length/time).
    amplitude : float
        ``max_t |y(t)|`` over the orbit (length).
    yaw_amplitude : float
        ``max_t |psi(t)|`` (rad).
    frequency : float
        ``2 pi / period`` (rad/time).
    period : float
        (time).
    floquet_multipliers : ndarray of complex
        Eigenvalues of the monodromy matrix, the trivial one first (1).
    stable : bool
        All non-trivial multipliers inside the unit circle.
    max_nontrivial_modulus : float
        Largest non-trivial multiplier modulus (1).
    trivial_multiplier_error : float
        ``|mu_trivial - 1|``, the accuracy check of the monodromy matrix (1).
    initial_state : ndarray, shape (4,)
        ``(y, y_dot, psi, psi_dot)`` at ``t = 0`` (``y_dot = 0``).
    iterations : int
        Newton iterations of the shooting.
    guess : str
        Where the starting guess came from.
    t, y, y_dot, psi, psi_dot : ndarray
        One period, uniformly sampled (time, length, length/time, rad, rad/time).
    model : HuntingModel
        The model of the equations, with ``k_track = inf``
        (:class:`~dfhunt.wheelset.model.HuntingModel`); its ``params``, ``profile``,
        ``lateral_blocks`` and ``creep`` are properties of the result.
    units : Mapping[str, str]
    period_reduced_from : float or None
        ``None``, or the period ``k T`` of the k-fold traversal the shooting
        converged to from a guess at ``1/k`` of the frequency, reduced to this
        minimal orbit (time; :mod:`dfhunt.engine.periodic.minimal`).
    """

    speed: float
    amplitude: float
    yaw_amplitude: float
    frequency: float
    period: float
    floquet_multipliers: np.ndarray
    stable: bool
    max_nontrivial_modulus: float
    trivial_multiplier_error: float
    initial_state: np.ndarray
    iterations: int
    guess: str
    t: np.ndarray
    y: np.ndarray
    y_dot: np.ndarray
    psi: np.ndarray
    psi_dot: np.ndarray
    model: HuntingModel = field(repr=False)
    units: Mapping[str, str] = field(default_factory=dict)
    orbit: PeriodicOrbit = field(default=None, repr=False, compare=False)
    period_reduced_from: float | None = None

    _columns: ClassVar[tuple[str, ...]] = ("t", "y", "y_dot", "psi", "psi_dot")
    _summary: ClassVar[tuple[str, ...]] = (
        "speed", "amplitude", "yaw_amplitude", "frequency", "period", "stable",
        "max_nontrivial_modulus", "trivial_multiplier_error", "iterations", "guess",
        "period_reduced_from",
    )

    def summary(self) -> dict:
        """JSON-safe summary without the trajectory (multipliers split into real/imag)."""
        out = {k: to_jsonable(getattr(self, k)) for k in self._summary}
        out["floquet_multipliers"] = to_jsonable(self.floquet_multipliers)
        out["initial_state"] = dict(zip(STATE_NAMES, (float(v) for v in self.initial_state)))
        out["lateral_blocks"] = describe_blocks(self.lateral_blocks)
        out["creep"] = describe_creep(self.creep)
        return out

    def _metadata(self):
        out = self.summary()
        out["params"] = self.params.to_dict()
        out["profile"] = self.profile.to_dict()
        return out

    @classmethod
    def from_periodic_orbit(cls, orbit: PeriodicOrbit, speed, model: HuntingModel,
                            guess: str) -> "WheelsetOrbit":
        """The wheelset's view of an engine orbit (states ``y, y_dot, psi, psi_dot``) at ``speed``
        of the equations of ``model``."""
        return cls(
            speed=float(speed), amplitude=orbit.max_abs(0), yaw_amplitude=orbit.max_abs(2),
            frequency=orbit.frequency, period=orbit.period,
            floquet_multipliers=orbit.floquet_multipliers, stable=orbit.stable,
            max_nontrivial_modulus=orbit.max_nontrivial_modulus,
            trivial_multiplier_error=orbit.trivial_multiplier_error,
            initial_state=orbit.initial_state, iterations=orbit.iterations, guess=guess,
            t=orbit.time, y=orbit.states[0], y_dot=orbit.states[1], psi=orbit.states[2],
            psi_dot=orbit.states[3], model=model, units=_orbit_units(model.params), orbit=orbit,
            period_reduced_from=orbit.period_reduced_from,
        )

    def plot(self, ax=None, **kwargs):
        """Phase portrait and time history; see :func:`dfhunt.plotting.orbits.orbit_plot`."""
        from ..plotting.orbits import orbit_plot

        return orbit_plot(self, ax=ax, **kwargs)


def _orbit_units(params):
    L, T = params.units.length, params.units.time
    return {"t": T, "y": L, "y_dot": f"{L}/{T}", "psi": "rad", "psi_dot": f"rad/{T}",
            "speed": f"{L}/{T}", "amplitude": L, "yaw_amplitude": "rad", "frequency": f"rad/{T}",
            "period": T, "floquet_multipliers": "1", "max_nontrivial_modulus": "1",
            "trivial_multiplier_error": "1", "period_reduced_from": T}


@dataclass(frozen=True, repr=False)
class WheelsetOrbits(ResultCollection):
    """All exact periodic orbits found at one speed (result of :func:`periodic_orbits`).

    A sequence of :class:`WheelsetOrbit` (``len``, ``result[i]``, iteration); the table
    (``columns``, ``to_csv``) is one row per orbit, and every column is an attribute
    (``result.amplitude``, ``result.stable`` ...).

    Attributes
    ----------
    orbits : tuple of WheelsetOrbit
        Distinct orbits, by increasing amplitude.
    speed : float
        (length/time).
    conicity_df : str
        Conicity describing function of the guesses (a name, or ``'both'``).
    failures : tuple of str
        Guesses from which no orbit was found, with the reason.
    units : Mapping[str, str]
    centre_stable : bool or None
        Linear stability of the centred wheelset at this speed (rigid track; the
        profile linearised with its zero-amplitude ``K_g``, ``K_a``).
    regime : str
        A key of :data:`dfhunt.wheelset.verdict.REGIMES`.
    centre_critical_speed : float
        Linear critical speed of that linearisation (length/time; inf if none).
    verdict : str
        What the orbits found mean, in one sentence (only the orbits reached from
        the guesses count: a missed orbit changes it).
    """

    orbits: tuple
    speed: float
    conicity_df: str
    failures: tuple
    units: Mapping[str, str] = field(default_factory=dict)
    lateral_blocks: tuple = field(default=(), repr=False)
    creep: object = field(default=None, repr=False)
    centre_stable: bool | None = None
    regime: str = ""
    verdict: str = ""
    centre_critical_speed: float = math.nan

    _items: ClassVar[str] = "orbits"
    _columns: ClassVar[tuple[str, ...]] = (
        "amplitude", "yaw_amplitude", "frequency", "period", "stable", "max_nontrivial_modulus",
        "trivial_multiplier_error", "iterations", "guess",
    )
    _column_dtypes: ClassVar[Mapping[str, type]] = {"stable": bool, "iterations": int, "guess": str}

    def to_dict(self) -> dict:
        """``{"orbits": [summary, ...], "speed", "conicity_df", "failures", "units"}``."""
        return {"orbits": [o.summary() for o in self.orbits], "speed": self.speed,
                "conicity_df": self.conicity_df, "failures": list(self.failures),
                "centre_stable": self.centre_stable,
                "centre_critical_speed": to_jsonable(self.centre_critical_speed),
                "regime": self.regime, "verdict": self.verdict,
                "lateral_blocks": describe_blocks(self.lateral_blocks),
                "creep": describe_creep(self.creep), "units": dict(self.units)}

    def plot(self, ax=None, **kwargs):
        """All orbits in the ``(y, psi)`` plane; see :func:`dfhunt.plotting.orbits.orbits_plot`."""
        from ..plotting.orbits import orbits_plot

        return orbits_plot(self, ax=ax, **kwargs)


# -- guesses ------------------------------------------------------------------------------------
def describing_function_guesses(params: WheelsetParameters, profile, speed: float, *,
                                conicity_df=DEFAULT_CONICITY_DF, lateral_blocks=(), creep=None) -> tuple:
    """The describing-function limit cycles at ``speed`` (rigid track), as orbit guesses.

    Uses :func:`dfhunt.wheelset.hunting.hunting_limit_cycles` (closed-form
    route, conicity describing function ``conicity_df``; the harmonic-balance route with
    creep saturation) with ``params.replace(k_track=inf)``.

    Returns
    -------
    tuple of HuntingCycle
        With ``amplitude`` (length), ``frequency`` (rad/time) and ``stable``.
    """
    return tuple(hunting_limit_cycles(rigid_track(params), profile, speed, method=None,
                                      conicity_df=conicity_df, lateral_blocks=tuple(lateral_blocks),
                                      creep=creep).cycles)


def guess_state(params: WheelsetParameters, profile, speed: float, amplitude: float,
                frequency: float, lateral_blocks=()):
    """The state on a describing-function cycle at ``t = 0``, and its period.

    ``y = Y cos(omega t)``, so ``y(0) = Y``, ``y_dot(0) = 0``, and ``psi`` from the
    quasi-linear lateral equation
    ``psi = ((k_y + K_g*(Y) - m omega^2) y + (2 f_L/V) y') / (2 f_L)`` (rigid track).

    Returns
    -------
    state : ndarray, shape (4,)
        ``(y, y_dot, psi, psi_dot)`` (length, length/time, rad, rad/time).
    period : float
        ``2 pi / omega`` (time).
    """
    blocks = tuple(lateral_blocks)
    p = params
    Y, w, V = float(amplitude), float(frequency), float(speed)
    kg = float(np.asarray(profile.gravitational_stiffness_df(Y, p.W, p.l)))
    for blk in blocks:
        df = getattr(blk, "describing_function", None)
        if callable(df):
            kg += float(np.real(np.asarray(df(Y))))
    psi0 = (p.k_y + kg - p.m * w * w) * Y / (2.0 * p.f_L)
    psid0 = -Y * w * w / V
    return np.array([Y, 0.0, psi0, psid0]), 2.0 * math.pi / w


def _as_guess(guess, params, profile, speed, conicity_df, blocks, creep=None):
    """``(state, period, label)`` from any accepted kind of guess."""
    if isinstance(guess, WheelsetOrbit):
        return guess.initial_state.copy(), guess.period, f"orbit at V={guess.speed:g}"
    if isinstance(guess, PeriodicOrbit):
        return guess.initial_state.copy(), guess.period, "periodic orbit"
    if hasattr(guess, "amplitude") and hasattr(guess, "frequency"):
        x, T = guess_state(params, profile, speed, guess.amplitude, guess.frequency, blocks)
        if creep is not None and not creep.is_linear and math.isfinite(getattr(guess, "yaw_phase", math.nan)):
            # the vector balance solved the yaw phasor: psi = Psi cos(omega t + phase)
            amp, ph = guess.yaw_amplitude, guess.yaw_phase
            x[2], x[3] = amp * math.cos(ph), -guess.frequency * amp * math.sin(ph)
        kind = "stable" if getattr(guess, "stable", False) else "unstable"
        return x, T, f"describing-function cycle Y={guess.amplitude:.6g} ({kind})"
    if isinstance(guess, (tuple, list)) and len(guess) == 2:
        Y, w = (float(v) for v in guess)
        check_positive(Y, "guess amplitude", params.units.length)
        check_positive(w, "guess frequency", f"rad/{params.units.time}")
        x, T = guess_state(params, profile, speed, Y, w, blocks)
        return x, T, f"(Y, omega) = ({Y:.6g}, {w:.6g})"
    if guess is None:
        cycles = describing_function_guesses(params, profile, speed, conicity_df=conicity_df,
                                             lateral_blocks=blocks, creep=creep)
        if len(cycles) != 1:
            found = ", ".join(f"Y={c.amplitude:.4g} ({'stable' if c.stable else 'unstable'})"
                              for c in cycles) or "none"
            raise ValueError(
                f"`guess` is needed: the describing function ({get_conicity_df(conicity_df).name}) "
                f"predicts "
                f"{len(cycles)} limit cycles at V={speed:g} ({found}); pass one of them "
                "(hunting_limit_cycles(...).cycles[i]) or an (amplitude, frequency) pair, "
                "or use periodic_orbits() for all of them."
            )
        return _as_guess(cycles[0], params, profile, speed, conicity_df, blocks, creep)
    raise ValueError(
        f"`guess` must be None, a HuntingCycle, a WheelsetOrbit or an (amplitude, frequency) "
        f"pair; got {type(guess).__name__}."
    )


# -- one orbit -----------------------------------------------------------------------------------
def _shoot(eq, speed, x, T, *, rtol, atol, max_iterations):
    return shoot_periodic_orbit(eq.rhs, x, T, args=(speed,), jac=eq.jacobian, phase_index=0,
                                rtol=rtol, atol=atol, max_iterations=max_iterations)


def orbit_rejection_reason(orbit: PeriodicOrbit, profile, length_unit: str) -> str:
    """Why an engine orbit is no hunting orbit of the wheelset ('' if it is one).

    Not converged, reaching beyond the profile's validity limit, or collapsed onto the
    equilibrium (amplitude below :data:`MIN_AMPLITUDE_FRACTION` of the limit).
    """
    L = length_unit
    if not orbit.converged:
        return orbit.reason
    amp = orbit.max_abs(0)
    if amp > profile.max_amplitude:
        return (f"the orbit reaches |y| = {amp:.4g} {L}, beyond the profile's validity limit "
                f"{profile.max_amplitude:g} {L}")
    if math.isfinite(profile.max_amplitude) and amp < MIN_AMPLITUDE_FRACTION * profile.max_amplitude:
        return f"collapsed onto the equilibrium (amplitude {amp:.3g} {L})"
    return ""


def periodic_orbit(params, profile=None, speed: float | None = None, *, guess=None,
                   conicity_df=None, lateral_blocks=(), rtol: float = ORBIT_RTOL,
                   atol: float = ORBIT_ATOL, max_iterations: int = ORBIT_MAX_ITERATIONS,
                   creep=None, **kwargs) -> WheelsetOrbit:
    """The exact periodic orbit of the nonlinear wheelset equations near a guess.

    Parameters
    ----------
    params : HuntingModel or WheelsetParameters
        The model (its rigid track, :meth:`~dfhunt.wheelset.model.HuntingModel.rigid_track`:
        the time-domain model has no track spring), or parameters that build one with
        ``profile``, ``lateral_blocks`` and ``creep``.
    profile : PolynomialProfile or any object of the profile protocol
        Not with a model.
    speed : float
        Forward speed ``V`` (length/time); by keyword with a model.
    guess : HuntingCycle, WheelsetOrbit, (amplitude, frequency) or None
        Starting point.  ``None``: the describing-function cycle at this speed
        (``conicity_df``) if there is exactly one.
    conicity_df : {'report', 'sidf'} or ConicityDF, default 'report'
        Conicity describing function of the guess when ``guess`` is None ('sidf'
        predicts the exact orbits better, docs/ground_truth.md).
    lateral_blocks : sequence of callables, default ()
        Extra lateral forces (vectorized ``y -> force``, e.g. a flange spring).
    rtol, atol : float
        Integration tolerances of the shooting.
    max_iterations : int
        Newton iterations allowed.
    creep : CreepModel or spec, optional
        Creep-force saturation, e.g. ``"she:0.3"`` (:func:`dfhunt.wheelset.creep.creep_model`);
        default linear creep.

    Returns
    -------
    WheelsetOrbit

    Raises
    ------
    ValueError
        No orbit found from the guess (the message says why), the orbit leaves
        the profile's validity interval, or ambiguous/invalid ``guess``.

    Notes
    -----
    A describing-function guess lying outside an unstable cycle escapes to the
    flange region within one period; when shooting from it fails the guess is
    scaled inwards by :data:`INWARD_RETRY_FACTORS` in turn (recorded in ``guess``).

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    >>> o = periodic_orbit(p, prof, 150.0, conicity_df="sidf")
    >>> round(o.amplitude, 4), o.stable, o.trivial_multiplier_error < 1e-7
    (0.1228, False, True)
    """
    check_kwargs(kwargs, "periodic_orbit")
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                             conicity_df=conicity_df, what="periodic_orbit").rigid_track()
    p, profile, blocks, conicity_df = model.params, model.profile, model.lateral_blocks, model.conicity_df
    L, T = p.units.length, p.units.time
    if speed is None:
        raise TypeError("periodic_orbit(): `speed` is required.")
    V = check_positive(speed, "speed", f"{L}/{T}")
    p.check_scales(speed=V)
    eq = model.equations()
    x, Tg, label = _as_guess(guess, p, profile, V, conicity_df, blocks, eq.creep)

    def attempt(x0):
        try:
            o = _shoot(eq, V, x0, Tg, rtol=rtol, atol=atol, max_iterations=max_iterations)
            return o, orbit_rejection_reason(o, profile, L)
        except ValueError as exc:  # the engine could not integrate the final iterate
            return None, str(exc).rstrip(".")

    orbit, why = attempt(x)
    if why and not isinstance(guess, (WheelsetOrbit, PeriodicOrbit)):
        # A describing-function guess outside an unstable cycle runs into the flange region
        # within one period, where the profile fit is meaningless and the integration fails;
        # move the guess inwards, keeping its shape and frequency.
        for factor in INWARD_RETRY_FACTORS:
            orbit, why2 = attempt(factor * x)
            if not why2:
                label += f", moved inwards to {factor:g} x"
                why = ""
                break
    if why:
        raise ValueError(
            f"no periodic orbit found at V={V:g} {L}/{T} from the guess {label}: {why}. "
            "Try another guess (the other conicity_df, or a nearby orbit)."
        )
    return WheelsetOrbit.from_periodic_orbit(orbit, V, model, label)


def distinct_orbits(orbits) -> list:
    """The orbits with distinct amplitudes (within :data:`SAME_ORBIT_RTOL`), by increasing amplitude."""
    out = []
    for o in sorted(orbits, key=lambda o: o.amplitude):
        if out and abs(o.amplitude - out[-1].amplitude) <= SAME_ORBIT_RTOL * o.amplitude:
            continue
        out.append(o)
    return out


def periodic_orbits(params, profile=None, speed: float | None = None, *,
                    conicity_df=None, lateral_blocks=(), guesses=None,
                    rtol: float = ORBIT_RTOL, atol: float = ORBIT_ATOL, creep=None,
                    **kwargs) -> WheelsetOrbits:
    """Every exact orbit reached from the describing-function cycles at ``speed``.

    Parameters
    ----------
    params, profile, speed, conicity_df, lateral_blocks, rtol, atol, creep
        As in :func:`periodic_orbit`.  ``conicity_df`` may also be ``'both'``:
        guesses from every registered conicity describing function.
    guesses : sequence, optional
        Extra guesses (any kind :func:`periodic_orbit` accepts), e.g. orbits at
        a nearby speed.

    Returns
    -------
    WheelsetOrbits
        Distinct orbits by increasing amplitude; guesses that led nowhere are
        listed in ``failures``.
    """
    check_kwargs(kwargs, "periodic_orbits")
    both = isinstance(conicity_df, str) and conicity_df == BOTH_CONICITY_DFS
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                             conicity_df=None if both else conicity_df,
                             what="periodic_orbits").rigid_track()
    variants = tuple(CONICITY_DFS.values()) if both else (model.conicity_df,)
    p, profile, blocks, creep = model.params, model.profile, model.lateral_blocks, model.creep
    if speed is None:
        raise TypeError("periodic_orbits(): `speed` is required.")
    V = check_positive(speed, "speed", f"{p.units.length}/{p.units.time}")
    p.check_scales(speed=V)
    all_guesses = list(guesses or ())
    for v in variants:
        all_guesses += list(describing_function_guesses(p, profile, V, conicity_df=v,
                                                        lateral_blocks=blocks, creep=creep))
    first = model.with_conicity_df(variants[0])
    found, failures = [], []
    for g in all_guesses:
        try:
            found.append(periodic_orbit(first, speed=V, guess=g, rtol=rtol, atol=atol))
        except ValueError as exc:
            failures.append(str(exc))
    label = conicity_df if len(variants) > 1 else variants[0].name
    orbits = tuple(distinct_orbits(found))
    said = cycles_verdict(p, profile, V, [o.amplitude for o in orbits], [o.stable for o in orbits],
                          lateral_blocks=blocks, what="orbit")
    return WheelsetOrbits(orbits=orbits, speed=V, conicity_df=label, failures=tuple(failures),
                          units=_orbit_units(p), lateral_blocks=blocks, creep=creep,
                          centre_stable=said["centre_stable"], regime=said["regime"],
                          verdict=said["verdict"], centre_critical_speed=said["critical_speed"])

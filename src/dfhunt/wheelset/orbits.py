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

:func:`orbit_branch` follows the family of orbits in the speed by
pseudo-arclength continuation (through the fold where the stable and unstable
cycles meet); :func:`describing_function_accuracy` tabulates the amplitude and
frequency errors of the describing-function variants against the exact orbits.

The time-domain model has no series track spring: every function here uses
``params.replace(k_track=inf)`` for the describing-function guesses and
records that in its result.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping, Sequence

import numpy as np

from .._validation import check_kwargs, check_positive
from ..engine.periodic import (
    DEFAULT_ATOL,
    DEFAULT_RTOL,
    PeriodicOrbit,
    continue_periodic_orbits,
    shoot_periodic_orbit,
)
from ..results import TabularResult, describe_blocks, to_jsonable
from .parameters import WheelsetParameters
from .plant import STATE_NAMES
from .report_df import CONICITY_DF_VARIANTS
from .time_domain import WheelsetEquations

__all__ = [
    "WheelsetOrbit", "WheelsetOrbits", "SpeedBranch", "DFAccuracyTable",
    "periodic_orbit", "periodic_orbits", "orbit_branch", "fold_orbit", "describing_function_accuracy",
    "describing_function_guesses", "guess_state", "ORBIT_RTOL", "ORBIT_ATOL",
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


def _rigid(params: WheelsetParameters) -> WheelsetParameters:
    return params if math.isinf(params.k_track) else params.replace(k_track=math.inf)


# -- results ----------------------------------------------------------------------------------
@dataclass(frozen=True)
class WheelsetOrbit(TabularResult):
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
    params, profile, lateral_blocks
        Inputs (``params`` with ``k_track = inf``).
    units : Mapping[str, str]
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
    params: WheelsetParameters = field(repr=False)
    profile: object = field(repr=False)
    lateral_blocks: tuple = field(default=(), repr=False)
    units: Mapping[str, str] = field(default_factory=dict)
    orbit: PeriodicOrbit = field(default=None, repr=False, compare=False)

    _columns: ClassVar[tuple[str, ...]] = ("t", "y", "y_dot", "psi", "psi_dot")
    _summary: ClassVar[tuple[str, ...]] = (
        "speed", "amplitude", "yaw_amplitude", "frequency", "period", "stable",
        "max_nontrivial_modulus", "trivial_multiplier_error", "iterations", "guess",
    )

    def summary(self) -> dict:
        """JSON-safe summary without the trajectory (multipliers split into real/imag)."""
        out = {k: to_jsonable(getattr(self, k)) for k in self._summary}
        out["floquet_multipliers"] = to_jsonable(self.floquet_multipliers)
        out["initial_state"] = dict(zip(STATE_NAMES, (float(v) for v in self.initial_state)))
        out["lateral_blocks"] = describe_blocks(self.lateral_blocks)
        return out

    def _metadata(self):
        out = self.summary()
        out["params"] = self.params.to_dict()
        out["profile"] = self.profile.to_dict()
        return out

    def plot(self, ax=None, **kwargs):
        """Phase portrait and time history; see :func:`dfhunt.plotting.orbits.orbit_plot`."""
        from ..plotting.orbits import orbit_plot

        return orbit_plot(self, ax=ax, **kwargs)


def _orbit_units(params):
    L, T = params.units.length, params.units.time
    return {"t": T, "y": L, "y_dot": f"{L}/{T}", "psi": "rad", "psi_dot": f"rad/{T}",
            "speed": f"{L}/{T}", "amplitude": L, "yaw_amplitude": "rad", "frequency": f"rad/{T}",
            "period": T, "floquet_multipliers": "1", "max_nontrivial_modulus": "1",
            "trivial_multiplier_error": "1"}


def _wrap(orbit: PeriodicOrbit, speed, params, profile, blocks, guess) -> WheelsetOrbit:
    return WheelsetOrbit(
        speed=float(speed), amplitude=orbit.max_abs(0), yaw_amplitude=orbit.max_abs(2),
        frequency=orbit.frequency, period=orbit.period,
        floquet_multipliers=orbit.floquet_multipliers, stable=orbit.stable,
        max_nontrivial_modulus=orbit.max_nontrivial_modulus,
        trivial_multiplier_error=orbit.trivial_multiplier_error,
        initial_state=orbit.initial_state, iterations=orbit.iterations, guess=guess,
        t=orbit.time, y=orbit.states[0], y_dot=orbit.states[1], psi=orbit.states[2],
        psi_dot=orbit.states[3], params=params, profile=profile, lateral_blocks=tuple(blocks),
        units=_orbit_units(params), orbit=orbit,
    )


@dataclass(frozen=True)
class WheelsetOrbits:
    """All exact periodic orbits found at one speed (result of :func:`periodic_orbits`).

    Attributes
    ----------
    orbits : tuple of WheelsetOrbit
        Distinct orbits, by increasing amplitude.
    speed : float
        (length/time).
    conicity_df : str
        Variant of the describing-function guesses.
    failures : tuple of str
        Guesses from which no orbit was found, with the reason.
    units : Mapping[str, str]
    """

    orbits: tuple
    speed: float
    conicity_df: str
    failures: tuple
    units: Mapping[str, str] = field(default_factory=dict)
    lateral_blocks: tuple = field(default=(), repr=False)

    def __len__(self):
        return len(self.orbits)

    def __iter__(self):
        return iter(self.orbits)

    def __getitem__(self, i):
        return self.orbits[i]

    def to_dict(self) -> dict:
        """``{"orbits": [summary, ...], "speed", "conicity_df", "failures", "units"}``."""
        return {"orbits": [o.summary() for o in self.orbits], "speed": self.speed,
                "conicity_df": self.conicity_df, "failures": list(self.failures),
                "lateral_blocks": describe_blocks(self.lateral_blocks), "units": dict(self.units)}

    def plot(self, ax=None, **kwargs):
        """All orbits in the ``(y, psi)`` plane; see :func:`dfhunt.plotting.orbits.orbits_plot`."""
        from ..plotting.orbits import orbits_plot

        return orbits_plot(self, ax=ax, **kwargs)


# -- guesses ------------------------------------------------------------------------------------
def describing_function_guesses(params: WheelsetParameters, profile, speed: float, *,
                                conicity_df: str = "sidf", lateral_blocks=()) -> tuple:
    """The describing-function limit cycles at ``speed`` (rigid track), as orbit guesses.

    Uses :func:`dfhunt.wheelset.hunting.hunting_limit_cycles` (closed-form
    route) with ``params.replace(k_track=inf)``.

    Returns
    -------
    tuple of HuntingCycle
        With ``amplitude`` (length), ``frequency`` (rad/time) and ``stable``.
    """
    from .hunting import hunting_limit_cycles

    return tuple(hunting_limit_cycles(_rigid(params), profile, speed, method="closed-form",
                                      conicity_df=conicity_df,
                                      lateral_blocks=tuple(lateral_blocks)).cycles)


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


def _as_guess(guess, params, profile, speed, conicity_df, blocks):
    """``(state, period, label)`` from any accepted kind of guess."""
    if isinstance(guess, WheelsetOrbit):
        return guess.initial_state.copy(), guess.period, f"orbit at V={guess.speed:g}"
    if isinstance(guess, PeriodicOrbit):
        return guess.initial_state.copy(), guess.period, "periodic orbit"
    if hasattr(guess, "amplitude") and hasattr(guess, "frequency"):
        x, T = guess_state(params, profile, speed, guess.amplitude, guess.frequency, blocks)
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
                                             lateral_blocks=blocks)
        if len(cycles) != 1:
            found = ", ".join(f"Y={c.amplitude:.4g} ({'stable' if c.stable else 'unstable'})"
                              for c in cycles) or "none"
            raise ValueError(
                f"`guess` is needed: the describing function ({conicity_df}) predicts "
                f"{len(cycles)} limit cycles at V={speed:g} ({found}); pass one of them "
                "(hunting_limit_cycles(...).cycles[i]) or an (amplitude, frequency) pair, "
                "or use periodic_orbits() for all of them."
            )
        return _as_guess(cycles[0], params, profile, speed, conicity_df, blocks)
    raise ValueError(
        f"`guess` must be None, a HuntingCycle, a WheelsetOrbit or an (amplitude, frequency) "
        f"pair; got {type(guess).__name__}."
    )


# -- one orbit -----------------------------------------------------------------------------------
def _shoot(eq, speed, x, T, *, rtol, atol, max_iterations):
    return shoot_periodic_orbit(eq.rhs, x, T, args=(speed,), jac=eq.jacobian, phase_index=0,
                                rtol=rtol, atol=atol, max_iterations=max_iterations)


def _check_orbit(orbit, profile, L, speed, label):
    """Reason the orbit is unusable ('' if fine)."""
    if not orbit.converged:
        return orbit.reason
    amp = orbit.max_abs(0)
    if amp > profile.max_amplitude:
        return (f"the orbit reaches |y| = {amp:.4g} {L}, beyond the profile's validity limit "
                f"{profile.max_amplitude:g} {L}")
    if math.isfinite(profile.max_amplitude) and amp < MIN_AMPLITUDE_FRACTION * profile.max_amplitude:
        return f"collapsed onto the equilibrium (amplitude {amp:.3g} {L})"
    return ""


def periodic_orbit(params: WheelsetParameters, profile, speed: float, *, guess=None,
                   conicity_df: str = "sidf", lateral_blocks=(), rtol: float = ORBIT_RTOL,
                   atol: float = ORBIT_ATOL, max_iterations: int = 25, **kwargs) -> WheelsetOrbit:
    """The exact periodic orbit of the nonlinear wheelset equations near a guess.

    Parameters
    ----------
    params : WheelsetParameters
        ``k_track`` is replaced by ``inf`` (the time-domain model has no track spring).
    profile : PolynomialProfile or any object of the profile protocol
    speed : float
        Forward speed ``V`` (length/time).
    guess : HuntingCycle, WheelsetOrbit, (amplitude, frequency) or None
        Starting point.  ``None``: the describing-function cycle at this speed
        (``conicity_df`` variant) if there is exactly one.
    conicity_df : {'report', 'sidf'}, default 'sidf'
        Variant used for describing-function guesses.
    lateral_blocks : sequence of callables, default ()
        Extra lateral forces (vectorized ``y -> force``, e.g. a flange spring).
    rtol, atol : float
        Integration tolerances of the shooting.
    max_iterations : int
        Newton iterations allowed.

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
    >>> o = periodic_orbit(p, prof, 150.0)
    >>> round(o.amplitude, 4), o.stable, o.trivial_multiplier_error < 1e-7
    (0.1228, False, True)
    """
    check_kwargs(kwargs, "periodic_orbit")
    if conicity_df not in CONICITY_DF_VARIANTS:
        raise ValueError(f"`conicity_df` must be one of {CONICITY_DF_VARIANTS}; got {conicity_df!r}.")
    p = _rigid(params)
    L, T = p.units.length, p.units.time
    V = check_positive(speed, "speed", f"{L}/{T}")
    blocks = tuple(lateral_blocks)
    eq = WheelsetEquations(p, profile, blocks)
    x, Tg, label = _as_guess(guess, p, profile, V, conicity_df, blocks)

    def attempt(x0):
        try:
            o = _shoot(eq, V, x0, Tg, rtol=rtol, atol=atol, max_iterations=max_iterations)
            return o, _check_orbit(o, profile, L, V, label)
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
            "Try another guess (the other conicity_df variant, or a nearby orbit)."
        )
    return _wrap(orbit, V, p, profile, blocks, label)


def _distinct(orbits):
    out = []
    for o in sorted(orbits, key=lambda o: o.amplitude):
        if out and abs(o.amplitude - out[-1].amplitude) <= SAME_ORBIT_RTOL * o.amplitude:
            continue
        out.append(o)
    return out


def periodic_orbits(params: WheelsetParameters, profile, speed: float, *, conicity_df: str = "sidf",
                    lateral_blocks=(), guesses=None, rtol: float = ORBIT_RTOL,
                    atol: float = ORBIT_ATOL, **kwargs) -> WheelsetOrbits:
    """Every exact orbit reached from the describing-function cycles at ``speed``.

    Parameters
    ----------
    params, profile, speed, conicity_df, lateral_blocks, rtol, atol
        As in :func:`periodic_orbit`.  ``conicity_df`` may also be ``'both'``:
        guesses from both variants.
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
    variants = CONICITY_DF_VARIANTS if conicity_df == "both" else (conicity_df,)
    for v in variants:
        if v not in CONICITY_DF_VARIANTS:
            raise ValueError(
                f"`conicity_df` must be one of {CONICITY_DF_VARIANTS + ('both',)}; got {conicity_df!r}.")
    p = _rigid(params)
    V = check_positive(speed, "speed", f"{p.units.length}/{p.units.time}")
    blocks = tuple(lateral_blocks)
    all_guesses = list(guesses or ())
    for v in variants:
        all_guesses += list(describing_function_guesses(p, profile, V, conicity_df=v,
                                                        lateral_blocks=blocks))
    found, failures = [], []
    for g in all_guesses:
        try:
            found.append(periodic_orbit(p, profile, V, guess=g, conicity_df=variants[0],
                                        lateral_blocks=blocks, rtol=rtol, atol=atol))
        except ValueError as exc:
            failures.append(str(exc))
    return WheelsetOrbits(orbits=tuple(_distinct(found)), speed=V,
                          conicity_df=conicity_df, failures=tuple(failures),
                          units=_orbit_units(p), lateral_blocks=blocks)


# -- continuation in speed -------------------------------------------------------------------------
@dataclass(frozen=True)
class SpeedBranch(TabularResult):
    """A family of exact orbits followed in the speed (result of :func:`orbit_branch`).

    One row per orbit, in branch order (increasing amplitude).

    Attributes
    ----------
    speed : ndarray
        (length/time).
    amplitude : ndarray
        ``max |y|`` (length).
    yaw_amplitude : ndarray
        ``max |psi|`` (rad).
    frequency : ndarray
        (rad/time).
    stable : ndarray of bool
    max_nontrivial_modulus, trivial_multiplier_error : ndarray
        Floquet stability measure and monodromy accuracy check (1).
    stop_reasons : tuple of str
        Why the continuation ended at the small- and at the large-amplitude end.
    orbits : tuple of WheelsetOrbit
    params, profile
    units : Mapping[str, str]
    """

    speed: np.ndarray
    amplitude: np.ndarray
    yaw_amplitude: np.ndarray
    frequency: np.ndarray
    stable: np.ndarray
    max_nontrivial_modulus: np.ndarray
    trivial_multiplier_error: np.ndarray
    stop_reasons: tuple
    orbits: tuple = field(repr=False)
    params: WheelsetParameters = field(repr=False)
    profile: object = field(repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = (
        "speed", "amplitude", "yaw_amplitude", "frequency", "stable", "max_nontrivial_modulus",
        "trivial_multiplier_error",
    )

    def _metadata(self):
        return {"stop_reasons": list(self.stop_reasons), "params": self.params.to_dict(),
                "profile": self.profile.to_dict(),
                "lateral_blocks": describe_blocks(self.orbits[0].lateral_blocks) if self.orbits else []}

    def __len__(self):
        return len(self.orbits)

    def fold(self) -> tuple[float, float]:
        """``(amplitude, speed)`` of the fastest orbit of the branch (length, length/time).

        When the branch turns (stable below, unstable above) this brackets the fold:
        its speed is a lower bound of the fold speed, tighter for a smaller
        continuation step (continue around it with a small ``step`` for more digits).
        """
        i = int(np.argmax(self.speed))
        return float(self.amplitude[i]), float(self.speed[i])

    def plot(self, ax=None, **kwargs):
        """Bifurcation diagram; see :func:`dfhunt.plotting.orbits.branch_plot`."""
        from ..plotting.orbits import branch_plot

        return branch_plot(self, ax=ax, **kwargs)


#: First continuation step, in the scaled arclength (y scaled by the profile's validity limit,
#: speed by itself).
BRANCH_STEP = 0.04
#: Default largest continuation step, as a multiple of the first one.
BRANCH_MAX_STEP_FACTOR = 2.5
#: Smallest amplitude followed towards the Hopf point, as a fraction of the validity limit.
BRANCH_MIN_AMPLITUDE_FRACTION = 0.02


def orbit_branch(params: WheelsetParameters, profile, speed_range, *, start=None,
                 start_speed: float | None = None, conicity_df: str = "sidf", lateral_blocks=(),
                 step: float = BRANCH_STEP, max_step: float | None = None, max_points: int = 200,
                 min_amplitude: float | None = None,
                 progress: Callable | None = None, rtol: float = ORBIT_RTOL, atol: float = ORBIT_ATOL,
                 **kwargs) -> SpeedBranch:
    """Follow the hunting orbits in the speed by pseudo-arclength continuation.

    From a starting orbit the branch is continued both ways — towards smaller
    amplitudes (the Hopf point) and towards larger ones (through the fold where
    stable and unstable cycles meet, down to the flange) — until the speed
    leaves ``speed_range``, the amplitude drops below ``min_amplitude`` or the
    orbit reaches the profile's validity limit.

    Parameters
    ----------
    params, profile, conicity_df, lateral_blocks, rtol, atol
        As in :func:`periodic_orbit`.
    speed_range : (float, float)
        Speeds (length/time) the branch may visit.
    start : WheelsetOrbit or guess, optional
        Starting orbit (or any guess :func:`periodic_orbit` accepts); default:
        the smallest-amplitude orbit reached from the describing-function cycles
        at ``start_speed``.
    start_speed : float, optional
        Default: the middle of ``speed_range``.
    step : float
        First step in the scaled arclength (``y`` scaled by the profile's
        validity limit, the speed by the starting speed).
    max_step : float, optional
        Largest step (default ``BRANCH_MAX_STEP_FACTOR * step``), which sets how
        finely the fold is resolved.
    max_points : int
        Largest number of orbits per direction.
    min_amplitude : float, optional
        Default ``BRANCH_MIN_AMPLITUDE_FRACTION * profile.max_amplitude``.
    progress : callable ``progress(count, orbit)``, optional
        Called for every new orbit (``orbit`` a :class:`~dfhunt.engine.periodic.PeriodicOrbit`
        whose ``parameter`` is the speed).

    Returns
    -------
    SpeedBranch
    """
    check_kwargs(kwargs, "orbit_branch")
    p = _rigid(params)
    L, T = p.units.length, p.units.time
    try:
        lo, hi = sorted(float(v) for v in speed_range)
    except (TypeError, ValueError):
        raise ValueError(f"`speed_range` must be (V_min, V_max) ({L}/{T}); got {speed_range!r}.") from None
    check_positive(lo, "speed_range[0]", f"{L}/{T}")
    blocks = tuple(lateral_blocks)
    eq = WheelsetEquations(p, profile, blocks)
    if isinstance(start, WheelsetOrbit):
        first = start
    else:
        V0 = 0.5 * (lo + hi) if start_speed is None else check_positive(start_speed, "start_speed")
        if start is None:
            found = periodic_orbits(p, profile, V0, conicity_df=conicity_df, lateral_blocks=blocks,
                                    rtol=rtol, atol=atol)
            if not found.orbits:
                raise ValueError(
                    f"no orbit found at start_speed={V0:g} {L}/{T} from the describing-function "
                    f"cycles ({'; '.join(found.failures) or 'the describing function predicts none'}); "
                    "choose a start_speed where a limit cycle exists."
                )
            first = found.orbits[0]
        else:
            first = periodic_orbit(p, profile, V0, guess=start, conicity_df=conicity_df,
                                   lateral_blocks=blocks, rtol=rtol, atol=atol)
    ymax = profile.max_amplitude
    yscale = ymax if math.isfinite(ymax) else 4.0 * first.amplitude
    ymin = BRANCH_MIN_AMPLITUDE_FRACTION * yscale if min_amplitude is None else float(min_amplitude)
    orb0 = first.orbit
    smax = np.max(np.abs(orb0.states), axis=1)
    ratio = yscale / max(first.amplitude, 1e-300)
    scales = np.concatenate([np.maximum(smax * ratio, 1e-300), [orb0.period, first.speed]])

    sign = math.copysign(1.0, first.initial_state[0])

    def stop(o):
        amp = o.max_abs(0)
        if math.copysign(1.0, o.initial_state[0]) != sign:
            # y(0) changed sign: the orbit shrank through the Hopf point and re-emerged
            # half a period out of phase (the same family traced again)
            return f"passed through the Hopf point near V = {o.parameter:.6g} {L}/{T}"
        if not lo <= o.parameter <= hi:
            return f"speed {o.parameter:.6g} {L}/{T} left the range [{lo:g}, {hi:g}]"
        if amp > ymax:
            return f"amplitude {amp:.4g} {L} beyond the profile's validity limit {ymax:g} {L}"
        if amp < ymin:
            return f"amplitude {amp:.3g} {L} below min_amplitude {ymin:.3g} {L} (near the Hopf point)"
        return None

    halves, reasons = [], []
    for d in (-1.0, 1.0):
        direction = np.zeros(6)
        direction[0] = d * sign
        br = continue_periodic_orbits(eq.rhs, orb0, first.speed, step=step, method="pseudo-arclength",
                                      jac=eq.jacobian, parameter_derivative=eq.speed_derivative,
                                      scales=scales, max_points=max_points, stop=stop,
                                      max_step=BRANCH_MAX_STEP_FACTOR * step if max_step is None
                                      else float(max_step),
                                      progress=progress, direction=direction)
        pts = [o for o in br.orbits[1:] if stop(o) is None]
        halves.append(pts)
        reasons.append(br.stop_reason)
    seq = list(reversed(halves[0])) + [orb0] + halves[1]
    orbits = tuple(
        first if o is orb0 else _wrap(o, o.parameter, p, profile, blocks, "continuation")
        for o in seq
    )
    col = lambda name, dtype=float: np.array([getattr(o, name) for o in orbits], dtype=dtype)  # noqa: E731
    units = {"speed": f"{L}/{T}", "amplitude": L, "yaw_amplitude": "rad", "frequency": f"rad/{T}",
             "stable": "", "max_nontrivial_modulus": "1", "trivial_multiplier_error": "1"}
    return SpeedBranch(
        speed=col("speed"), amplitude=col("amplitude"), yaw_amplitude=col("yaw_amplitude"),
        frequency=col("frequency"), stable=col("stable", bool),
        max_nontrivial_modulus=col("max_nontrivial_modulus"),
        trivial_multiplier_error=col("trivial_multiplier_error"), stop_reasons=tuple(reasons),
        orbits=orbits, params=p, profile=profile, units=units,
    )


#: Relative amplitude tolerance of the fold maximization in :func:`fold_orbit`.
FOLD_XTOL_REL = 1e-7


def fold_orbit(params: WheelsetParameters, profile, branch: SpeedBranch | None = None, *,
               speed_range=None, start_speed: float | None = None, lateral_blocks=(),
               **kwargs) -> WheelsetOrbit:
    """The orbit at the fold of the hunting branch: the highest speed with a limit cycle.

    Above this speed no hunting cycle exists inside the profile's validity: every
    motion grows to the flange.  The fold is the maximum of the speed along the
    branch; it is found by maximizing ``V(Y)`` over the amplitude ``Y = |y(0)|`` with
    the orbits parametrized by amplitude (shooting with the speed free,
    :func:`dfhunt.engine.periodic.shoot_with_free_parameter`), bracketed by the
    fastest orbit of ``branch`` and its neighbours.

    Parameters
    ----------
    params, profile, lateral_blocks
        As in :func:`periodic_orbit`.
    branch : SpeedBranch, optional
        A branch through the fold (:func:`orbit_branch`); computed from
        ``speed_range`` and ``start_speed`` if omitted.
    speed_range : (float, float), optional
        Needed when ``branch`` is omitted.
    start_speed : float, optional

    Returns
    -------
    WheelsetOrbit
        Its ``speed`` is the fold speed (length/time); one non-trivial Floquet
        multiplier is 1 there (a saddle-node of cycles), up to the tolerances.

    Raises
    ------
    ValueError
        If the branch has no interior speed maximum (no fold inside it).
    """
    from scipy.optimize import minimize_scalar

    from ..engine.periodic import shoot_with_free_parameter

    check_kwargs(kwargs, "fold_orbit")
    p = _rigid(params)
    L, T = p.units.length, p.units.time
    blocks = tuple(lateral_blocks)
    if branch is None:
        if speed_range is None:
            raise ValueError("pass `branch` (from orbit_branch) or a `speed_range` (V_min, V_max) to "
                             "compute one.")
        branch = orbit_branch(p, profile, speed_range, start_speed=start_speed,
                              lateral_blocks=blocks)
    i = int(np.argmax(branch.speed))
    if not 0 < i < len(branch) - 1:
        raise ValueError(
            f"the branch has no fold inside it: its fastest orbit (V = {branch.speed[i]:.6g} {L}/{T}) "
            "is an end point; widen the speed range of orbit_branch."
        )
    eq = WheelsetEquations(p, profile, blocks)
    seeds = [branch.orbits[k] for k in (i - 1, i, i + 1)]
    sign = math.copysign(1.0, seeds[1].initial_state[0])
    bounds = sorted(abs(s.initial_state[0]) for s in (seeds[0], seeds[2]))
    cache = {}
    e0 = np.zeros(6)
    e0[0] = 1.0

    known = [(s.orbit, s.speed) for s in seeds]  # (orbit, speed) pairs to start Newton from

    def solve(Y):
        if Y in cache:
            return cache[Y]
        near, V_near = min(known, key=lambda ov: abs(abs(ov[0].initial_state[0]) - Y))
        orb = shoot_with_free_parameter(eq.rhs, near, V_near, e0, sign * Y, jac=eq.jacobian,
                                        parameter_derivative=eq.speed_derivative)
        if not orb.converged:
            raise ValueError(f"fold search failed at amplitude {Y:.6g} {L}: {orb.reason}")
        cache[Y] = orb
        known.append((orb, orb.parameter))
        return orb

    res = minimize_scalar(lambda Y: -solve(Y).parameter, bounds=tuple(bounds), method="bounded",
                          options={"xatol": FOLD_XTOL_REL * bounds[1]})
    orb = solve(res.x)
    return _wrap(orb, orb.parameter, p, profile, blocks, "fold of the branch")


# -- describing-function accuracy ----------------------------------------------------------------
@dataclass(frozen=True)
class DFAccuracyTable(TabularResult):
    """Describing-function limit cycles against the exact orbits, one row per exact orbit.

    Attributes
    ----------
    speed : ndarray
        (length/time).
    stable : ndarray of bool
        Floquet stability of the exact orbit.
    amplitude, frequency : ndarray
        Exact orbit: ``max |y|`` (length) and ``2 pi / T`` (rad/time).
    predicted_amplitude, predicted_frequency : Mapping[str, ndarray]
        Per conicity variant: the describing-function cycle of the same stability
        nearest in amplitude (NaN if the variant predicts none; see ``reason``).
    amplitude_error, frequency_error : Mapping[str, ndarray]
        Per variant: relative errors ``(predicted - exact) / exact`` (1).
    reason : ndarray of str
        Why a prediction is missing ('' if all variants predict the cycle).
    spurious : tuple of (str, float, float, bool)
        Describing-function cycles ``(variant, speed, amplitude, stable)`` with
        no exact counterpart.
    variants : tuple of str
    params, profile
    units : Mapping[str, str]
    """

    speed: np.ndarray
    stable: np.ndarray
    amplitude: np.ndarray
    frequency: np.ndarray
    predicted_amplitude: Mapping[str, np.ndarray]
    predicted_frequency: Mapping[str, np.ndarray]
    amplitude_error: Mapping[str, np.ndarray]
    frequency_error: Mapping[str, np.ndarray]
    reason: np.ndarray
    spurious: tuple
    variants: tuple
    params: WheelsetParameters = field(repr=False)
    profile: object = field(repr=False)
    orbits: tuple = field(default=(), repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    def columns(self) -> dict:
        cols = {"speed": self.speed, "stable": self.stable, "amplitude": self.amplitude,
                "frequency": self.frequency}
        for v in self.variants:
            cols[f"amplitude_{v}"] = self.predicted_amplitude[v]
            cols[f"frequency_{v}"] = self.predicted_frequency[v]
            cols[f"amplitude_error_{v}"] = self.amplitude_error[v]
            cols[f"frequency_error_{v}"] = self.frequency_error[v]
        cols["reason"] = self.reason
        return cols

    def _metadata(self):
        return {"variants": list(self.variants), "summary": to_jsonable(self.summary()),
                "spurious": [list(s) for s in self.spurious], "verdict": self.verdict(),
                "params": self.params.to_dict(), "profile": self.profile.to_dict(),
                "lateral_blocks": describe_blocks(self.orbits[0].lateral_blocks) if self.orbits else []}

    def summary(self) -> dict:
        """Per variant: RMS and max |relative error| of amplitude and frequency over the
        matched rows, and the counts of matched, missed and spurious cycles."""
        out = {}
        for v in self.variants:
            ea, ef = self.amplitude_error[v], self.frequency_error[v]
            m = np.isfinite(ea)
            out[v] = {
                "rms_amplitude_error": float(np.sqrt(np.mean(ea[m] ** 2))) if m.any() else math.nan,
                "max_amplitude_error": float(np.max(np.abs(ea[m]))) if m.any() else math.nan,
                "rms_frequency_error": float(np.sqrt(np.mean(ef[m] ** 2))) if m.any() else math.nan,
                "max_frequency_error": float(np.max(np.abs(ef[m]))) if m.any() else math.nan,
                "matched": int(m.sum()), "missed": int((~m).sum()),
                "spurious": sum(1 for s in self.spurious if s[0] == v),
            }
        return out

    def verdict(self) -> str:
        """One sentence: which variant predicts the exact amplitudes better, by how much."""
        s = self.summary()
        ranked = sorted(self.variants, key=lambda v: (s[v]["missed"], s[v]["rms_amplitude_error"]))
        if len(ranked) < 2:
            v = ranked[0]
            return f"{v}: RMS amplitude error {100 * s[v]['rms_amplitude_error']:.3g} %"
        b, w = ranked[0], ranked[1]
        return (
            f"'{b}' predicts the exact orbits better: RMS relative amplitude error "
            f"{100 * s[b]['rms_amplitude_error']:.3g} % vs {100 * s[w]['rms_amplitude_error']:.3g} % "
            f"(max {100 * s[b]['max_amplitude_error']:.3g} % vs {100 * s[w]['max_amplitude_error']:.3g} %), "
            f"frequency RMS {100 * s[b]['rms_frequency_error']:.3g} % vs "
            f"{100 * s[w]['rms_frequency_error']:.3g} %, over {s[b]['matched']} orbits; "
            f"missed cycles {s[b]['missed']} vs {s[w]['missed']}, spurious {s[b]['spurious']} vs "
            f"{s[w]['spurious']}."
        )

    def plot(self, ax=None, **kwargs):
        """Amplitude against speed, exact and predicted; see
        :func:`dfhunt.plotting.orbits.accuracy_plot`."""
        from ..plotting.orbits import accuracy_plot

        return accuracy_plot(self, ax=ax, **kwargs)


#: Number of natural-continuation steps :func:`describing_function_accuracy` starts with when
#: it follows an orbit from one speed of its grid to the next.
SWEEP_CONTINUATION_STEPS = 4


def _continue_to(eq, orbit: WheelsetOrbit, V, params, profile, blocks):
    """``orbit`` followed in speed to ``V`` by natural continuation, or None if it cannot be."""
    step = abs(V - orbit.speed) / SWEEP_CONTINUATION_STEPS
    if step == 0:
        return None
    start = orbit.orbit
    br = continue_periodic_orbits(eq.rhs, start, orbit.speed, stop_parameter=V, step=step,
                                  method="natural", jac=eq.jacobian,
                                  parameter_derivative=eq.speed_derivative, max_points=50)
    last = br.orbits[-1]
    if len(br) < 2 or abs(last.parameter - V) > 1e-9 * V:
        return None
    out = _wrap(last, V, params, profile, blocks, f"continued from the orbit at V={orbit.speed:g}")
    if _check_orbit(last, profile, params.units.length, V, ""):
        return None
    return out


#: A describing-function cycle matches an exact orbit of the same stability when their
#: amplitudes differ by less than this fraction of the exact amplitude.
MATCH_RTOL = 0.5


def describing_function_accuracy(params: WheelsetParameters, profile, speeds, *,
                                 variants: Sequence[str] = CONICITY_DF_VARIANTS, lateral_blocks=(),
                                 progress: Callable | None = None, rtol: float = ORBIT_RTOL,
                                 atol: float = ORBIT_ATOL, **kwargs) -> DFAccuracyTable:
    """How well each describing-function variant predicts the exact hunting orbits.

    At every speed the exact orbits are found by shooting from the cycles of
    every conicity variant (not only those compared) and from the exact orbits
    of the previous speed;
    each exact orbit is paired, per variant, with the predicted cycle of the
    same stability nearest in amplitude.

    Parameters
    ----------
    params : WheelsetParameters
        ``k_track`` is replaced by ``inf`` (no track spring in the time domain).
    profile : PolynomialProfile or any object of the profile protocol
    speeds : array_like
        Speeds (length/time), any order (processed from the fastest down, each
        speed's exact orbits seeding the next).
    variants : sequence of {'report', 'sidf'}
    lateral_blocks : sequence of callables
    progress : callable ``progress(i, n, speed, orbits)``, optional
        Called after every speed (``i`` counts the speeds done).
    rtol, atol : float
        Shooting tolerances.

    Returns
    -------
    DFAccuracyTable
        Rows sorted by speed, then amplitude; :meth:`DFAccuracyTable.summary`
        and :meth:`DFAccuracyTable.verdict` compare the variants.
    """
    check_kwargs(kwargs, "describing_function_accuracy")
    variants = tuple(variants)
    for v in variants:
        if v not in CONICITY_DF_VARIANTS:
            raise ValueError(f"`variants` entries must be in {CONICITY_DF_VARIANTS}; got {v!r}.")
    p = _rigid(params)
    L, T = p.units.length, p.units.time
    V_all = np.unique(np.asarray(speeds, dtype=float).ravel())
    if V_all.size == 0 or not np.all(np.isfinite(V_all)) or np.any(V_all <= 0):
        raise ValueError(f"`speeds` must be finite and > 0 ({L}/{T}); got {speeds!r}.")
    blocks = tuple(lateral_blocks)
    eq = WheelsetEquations(p, profile, blocks)
    rows = []
    spurious = []
    all_orbits = []
    previous = ()
    # From the fastest speed down: the exact orbits of one speed are good guesses for the next
    # (the unstable large cycles are hard to reach from a describing-function guess alone).
    for i, V in enumerate(V_all[::-1]):
        # every variant's cycles seed the search, whichever variants are compared: the exact
        # orbits must not depend on the choice
        predicted = {v: describing_function_guesses(p, profile, V, conicity_df=v, lateral_blocks=blocks)
                     for v in CONICITY_DF_VARIANTS}
        guesses = list(previous) + [c for v in CONICITY_DF_VARIANTS for c in predicted[v]]
        found = []
        for g in guesses:
            try:
                found.append(periodic_orbit(p, profile, V, guess=g, lateral_blocks=blocks,
                                            rtol=rtol, atol=atol))
            except ValueError:
                pass
        exact = _distinct(found)
        if len(exact) < len(previous):
            # an orbit of the previous speed was not reached by shooting at this one (a large
            # unstable cycle, say): follow it there by natural continuation in speed instead
            for o in previous:
                got = _continue_to(eq, o, V, p, profile, blocks)
                if got is not None:
                    found.append(got)
            exact = _distinct(found)
        all_orbits.extend(exact)
        previous = tuple(exact)
        used = {v: set() for v in variants}
        for o in exact:
            row = {"speed": V, "stable": o.stable, "amplitude": o.amplitude, "frequency": o.frequency,
                   "reason": []}
            for v in variants:
                cands = [(abs(c.amplitude - o.amplitude), k, c) for k, c in enumerate(predicted[v])
                         if bool(c.stable) == o.stable]
                cands = [c for c in cands if c[0] < MATCH_RTOL * o.amplitude]
                if cands:
                    _, k, c = min(cands, key=lambda c: c[0])
                    used[v].add(k)
                    row[v] = (c.amplitude, c.frequency)
                else:
                    row[v] = (math.nan, math.nan)
                    row["reason"].append(f"no {v} cycle of this stability")
            rows.append(row)
        for v in variants:
            for k, c in enumerate(predicted[v]):
                if k not in used[v]:
                    spurious.append((v, float(V), float(c.amplitude), bool(c.stable)))
        if progress is not None:
            progress(i + 1, V_all.size, float(V), exact)
    rows.sort(key=lambda r: (r["speed"], r["amplitude"]))
    spurious.sort(key=lambda s: (s[1], s[2]))
    col = lambda k, dtype=float: np.array([r[k] for r in rows], dtype=dtype)  # noqa: E731
    amp, freq = col("amplitude"), col("frequency")
    pa = {v: np.array([r[v][0] for r in rows], dtype=float) for v in variants}
    pf = {v: np.array([r[v][1] for r in rows], dtype=float) for v in variants}
    units = {"speed": f"{L}/{T}", "stable": "", "amplitude": L, "frequency": f"rad/{T}", "reason": ""}
    for v in variants:
        units.update({f"amplitude_{v}": L, f"frequency_{v}": f"rad/{T}",
                      f"amplitude_error_{v}": "1", f"frequency_error_{v}": "1"})
    return DFAccuracyTable(
        speed=col("speed"), stable=col("stable", bool), amplitude=amp, frequency=freq,
        predicted_amplitude=pa, predicted_frequency=pf,
        amplitude_error={v: (pa[v] - amp) / amp for v in variants},
        frequency_error={v: (pf[v] - freq) / freq for v in variants},
        reason=np.array(["; ".join(r["reason"]) for r in rows], dtype=str),
        spurious=tuple(spurious), variants=variants, params=p, profile=profile,
        orbits=tuple(all_orbits), units=units,
    )

"""Exact hunting orbits followed in the speed: the branch through the fold, and the fold itself.

From one exact periodic orbit (:mod:`.orbits`) :func:`orbit_branch` continues the
family of orbits in the speed by pseudo-arclength continuation
(:func:`dfhunt.engine.periodic.continue_periodic_orbits`) both ways: towards the
Hopf point and through the fold where the stable and unstable cycles meet, to the
profile's validity limit.  :func:`fold_orbit` locates the fold — the highest
speed with a hunting cycle — to the integration tolerance, by maximizing the
speed over the amplitude with the speed free in the shooting
(:func:`dfhunt.engine.periodic.shoot_with_free_parameter`).

As in :mod:`.orbits`, the time-domain model has no series track spring
(:func:`~dfhunt.wheelset.orbits.rigid_track`).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, ClassVar, Mapping

import numpy as np

from .._validation import check_kwargs, check_positive
from ..engine.periodic import continue_periodic_orbits, shoot_with_free_parameter
from ..results import TabularResult, describe_blocks
from .orbits import (
    ORBIT_ATOL,
    ORBIT_RTOL,
    WheelsetOrbit,
    periodic_orbit,
    periodic_orbits,
)
from .creep import describe_creep
from .model import HuntingModel, ModelParts, as_hunting_model

__all__ = ["SpeedBranch", "orbit_branch", "fold_orbit", "BRANCH_STEP", "BRANCH_MAX_STEP_FACTOR",
           "BRANCH_MIN_AMPLITUDE_FRACTION", "BRANCH_MAX_POINTS", "ORBIT_FOLD_XTOL_REL"]

@dataclass(frozen=True, repr=False)
class SpeedBranch(ModelParts, TabularResult):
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
    model : HuntingModel
        The model of the equations (:class:`~dfhunt.wheelset.model.HuntingModel`); its
        ``params``, ``profile``, ``lateral_blocks`` and ``creep`` are properties of the result.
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
    model: HuntingModel = field(repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = (
        "speed", "amplitude", "yaw_amplitude", "frequency", "stable", "max_nontrivial_modulus",
        "trivial_multiplier_error",
    )

    def _metadata(self):
        return {"stop_reasons": list(self.stop_reasons), "params": self.params.to_dict(),
                "profile": self.profile.to_dict(), "creep": describe_creep(self.creep),
                "lateral_blocks": describe_blocks(self.orbits[0].lateral_blocks) if self.orbits else []}

    def __len__(self):
        return len(self.orbits)

    def fold(self) -> tuple[float, float]:
        """``(amplitude, speed)`` of the fastest orbit of the branch (length, length/time).

        When the branch turns (stable below, unstable above) this brackets the fold:
        its speed is a lower bound of the fold speed, tighter for a smaller
        continuation step (continue around it with a small ``step`` for more digits,
        or use :func:`fold_orbit`).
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
#: Default largest number of orbits per direction of :func:`orbit_branch`.
BRANCH_MAX_POINTS = 200
#: Amplitude scale of the arclength for a profile without a finite validity limit, as a
#: multiple of the starting orbit's amplitude.
BRANCH_UNBOUNDED_SCALE_FACTOR = 4.0
#: Floor of the arclength scales (a state that stays zero on the orbit must not divide by 0).
SCALE_FLOOR = 1e-300


def orbit_branch(params, profile=None, speed_range=None, *, start=None,
                 start_speed: float | None = None, conicity_df=None, lateral_blocks=(),
                 step: float = BRANCH_STEP, max_step: float | None = None,
                 max_points: int = BRANCH_MAX_POINTS,
                 min_amplitude: float | None = None,
                 progress: Callable | None = None, rtol: float = ORBIT_RTOL, atol: float = ORBIT_ATOL,
                 creep=None, **kwargs) -> SpeedBranch:
    """Follow the hunting orbits in the speed by pseudo-arclength continuation.

    From a starting orbit the branch is continued both ways — towards smaller
    amplitudes (the Hopf point) and towards larger ones (through the fold where
    stable and unstable cycles meet, down to the flange) — until the speed
    leaves ``speed_range``, the amplitude drops below ``min_amplitude`` or the
    orbit reaches the profile's validity limit.

    Parameters
    ----------
    params : HuntingModel or WheelsetParameters
        The model (its rigid track is used, :meth:`~dfhunt.wheelset.model.HuntingModel.rigid_track`),
        or parameters that build one with ``profile``, ``lateral_blocks`` and ``creep``.
    profile, conicity_df, lateral_blocks, rtol, atol, creep
        As in :func:`~dfhunt.wheelset.orbits.periodic_orbit` (with a model: leave out
        ``profile``, ``lateral_blocks`` and ``creep``).
    speed_range : (float, float)
        Speeds (length/time) the branch may visit (required; by keyword with a model).
    start : WheelsetOrbit or guess, optional
        Starting orbit (or any guess :func:`~dfhunt.wheelset.orbits.periodic_orbit`
        accepts); default:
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
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                             conicity_df=conicity_df, what="orbit_branch").rigid_track()
    p, profile, blocks, creep = model.params, model.profile, model.lateral_blocks, model.creep
    L, T = p.units.length, p.units.time
    if speed_range is None:
        raise TypeError("orbit_branch(): `speed_range` (V_min, V_max) is required.")
    try:
        lo, hi = sorted(float(v) for v in speed_range)
    except (TypeError, ValueError):
        raise ValueError(f"`speed_range` must be (V_min, V_max) ({L}/{T}); got {speed_range!r}.") from None
    check_positive(lo, "speed_range[0]", f"{L}/{T}")
    eq = model.equations()
    if isinstance(start, WheelsetOrbit):
        first = start
    else:
        V0 = 0.5 * (lo + hi) if start_speed is None else check_positive(start_speed, "start_speed")
        if start is None:
            found = periodic_orbits(model, speed=V0, rtol=rtol, atol=atol)
            if not found.orbits:
                raise ValueError(
                    f"no orbit found at start_speed={V0:g} {L}/{T} from the describing-function "
                    f"cycles ({'; '.join(found.failures) or 'the describing function predicts none'}); "
                    "choose a start_speed where a limit cycle exists."
                )
            first = found.orbits[0]
        else:
            first = periodic_orbit(model, speed=V0, guess=start,
                                   rtol=rtol, atol=atol)
    ymax = profile.max_amplitude
    yscale = ymax if math.isfinite(ymax) else BRANCH_UNBOUNDED_SCALE_FACTOR * first.amplitude
    ymin = BRANCH_MIN_AMPLITUDE_FRACTION * yscale if min_amplitude is None else float(min_amplitude)
    orb0 = first.orbit
    smax = np.max(np.abs(orb0.states), axis=1)
    ratio = yscale / max(first.amplitude, SCALE_FLOOR)
    scales = np.concatenate([np.maximum(smax * ratio, SCALE_FLOOR), [orb0.period, first.speed]])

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
        first if o is orb0 else WheelsetOrbit.from_periodic_orbit(o, o.parameter, model, "continuation")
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
        orbits=orbits, model=model, units=units,
    )


#: Relative amplitude tolerance of the fold maximization in :func:`fold_orbit` (the
#: describing-function diagram's folds have their own,
#: :data:`~dfhunt.wheelset.bifurcation.DIAGRAM_FOLD_XTOL_REL`).
ORBIT_FOLD_XTOL_REL = 1e-7


def fold_orbit(params, profile=None, branch: SpeedBranch | None = None, *,
               speed_range=None, start_speed: float | None = None, lateral_blocks=(), creep=None,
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
    params : HuntingModel or WheelsetParameters
        The model (its rigid track), or parameters that build one with ``profile``,
        ``lateral_blocks`` and ``creep``.
    profile, lateral_blocks, creep
        As in :func:`~dfhunt.wheelset.orbits.periodic_orbit` (``creep`` defaults to the branch's;
        not with a model).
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
    check_kwargs(kwargs, "fold_orbit")
    if creep is None and branch is not None and not isinstance(params, HuntingModel):
        creep = branch.creep
    model = as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                             what="fold_orbit").rigid_track()
    p, profile, blocks = model.params, model.profile, model.lateral_blocks
    L, T = p.units.length, p.units.time
    if branch is None:
        if speed_range is None:
            raise ValueError("pass `branch` (from orbit_branch) or a `speed_range` (V_min, V_max) to "
                             "compute one.")
        branch = orbit_branch(model, speed_range=speed_range, start_speed=start_speed)
    i = int(np.argmax(branch.speed))
    if not 0 < i < len(branch) - 1:
        raise ValueError(
            f"the branch has no fold inside it: its fastest orbit (V = {branch.speed[i]:.6g} {L}/{T}) "
            "is an end point; widen the speed range of orbit_branch."
        )
    eq = model.equations()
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

    from scipy.optimize import minimize_scalar  # here, not at import (start-up time)

    res = minimize_scalar(lambda Y: -solve(Y).parameter, bounds=tuple(bounds), method="bounded",
                          options={"xatol": ORBIT_FOLD_XTOL_REL * bounds[1]})
    orb = solve(res.x)
    return WheelsetOrbit.from_periodic_orbit(orb, orb.parameter, model, "fold of the branch")

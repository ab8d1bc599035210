"""Exact periodic orbits of a vehicle's nonlinear equations, their Floquet multipliers and branch.

The ground truth of the vehicle's hunting, by the generic shooting and continuation of
:mod:`dfhunt.engine.periodic` on :class:`~dfhunt.vehicle.VehicleEquations` (every wheelset on
its own profile, lateral blocks and creep):

* :func:`vehicle_periodic_orbit` — one orbit at a fixed speed, from a guess (an orbit, or a
  leading-wheelset amplitude: the critical mode of the quasi-linear vehicle at that amplitude);
* :func:`vehicle_orbit_branch` — the family of orbits born at the vehicle's Hopf point,
  followed by pseudo-arclength continuation in the speed until a wheelset reaches its
  profile's validity limit (minimal period, as for the wheelset);
* :func:`vehicle_exact_speeds` — the assessment's speeds from that branch: Hopf speed and kind,
  the highest speed with a cycle (the fold) and the lowest.

The branch is started at the Hopf point of the profile-linearised vehicle
(:func:`~dfhunt.vehicle.vehicle_linear_stability` with ``profile=``, rigid track) from its critical
eigenvector scaled to a small amplitude of the leading wheelset, with the speed left free
(:func:`dfhunt.engine.periodic.shoot_with_free_parameter`): so no describing function enters the
ground truth.  As for the wheelset, the time domain has no series track spring: the Hopf speed is
that of the rigid-track vehicle.

Every shooting uses the engine's economies (:func:`_fast`): the variational equations in one
vectorized call (:meth:`VehicleEquations.variational`), the integrations restarted on the lateral
blocks' kinks with each block held on its piece (:attr:`VehicleEquations.switches`), Newton ended
on its contraction estimate and, along the branch, the next tangent from the orbit's own
integration (``docs/vehicles.md``, *Cost*).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from ..engine.periodic import (DEFAULT_ATOL, DEFAULT_RTOL, ORBIT_SAMPLES, PeriodicOrbit,
                               continue_periodic_orbits, shoot_periodic_orbit,
                               shoot_with_free_parameter)
from ..results import RecordResult, SpeedFields, TabularResult, to_jsonable
from ._assembly import Vehicle
from ._equations import VehicleEquations

__all__ = ["VehicleOrbit", "VehicleOrbitBranch", "VehicleExactSpeeds", "vehicle_periodic_orbit",
           "vehicle_orbit_branch", "vehicle_exact_speeds", "rigid_track_vehicle",
           "VEHICLE_START_FRACTION", "VEHICLE_BRANCH_POINTS"]

#: The branch starts at this fraction of the smallest validity limit of the wheelsets (length).
VEHICLE_START_FRACTION = 0.02
#: Largest number of orbits of a branch (the bogie of ``docs/vehicles.md`` needs 122 from its Hopf
#: point, through the flange, back to the equilibrium at its second Hopf point).
VEHICLE_BRANCH_POINTS = 160
#: Why a branch ended that came back to the equilibrium: its leading wheelset's amplitude fell
#: below the branch's start (after growing past twice it), near a Hopf point of the centred vehicle.
RETURN_REASON = ("the branch returned to the equilibrium (y_1 below the branch's start "
                 "amplitude), at a Hopf point of the centred vehicle")
#: Relative speed window around the last orbit searched for that Hopf point.
RETURN_HOPF_WINDOW = 0.05
#: First pseudo-arclength step of the branch (scaled units, :func:`continue_periodic_orbits`).
VEHICLE_BRANCH_STEP = 0.04
#: Largest pseudo-arclength step of the branch (scaled units: the states scaled to the smallest
#: validity limit, the period, the Hopf speed).
VEHICLE_BRANCH_MAX_STEP = 0.1
#: Relative speed range searched around the Hopf speed (a branch leaving it ends there).
VEHICLE_SPEED_RANGE = (0.3, 3.0)
#: Integration tolerances of the branch's shooting (relative; absolute in state units): looser
#: than a single orbit's (:data:`dfhunt.engine.periodic.DEFAULT_RTOL`), as a vehicle has order
#: 8-14 and its monodromy matrix costs order^2 variational equations; speeds move by ~1e-9.
VEHICLE_BRANCH_RTOL = 1e-9
VEHICLE_BRANCH_ATOL = 1e-12
#: Amplitude tolerance (relative) of the search for a speed extremum of the branch.
EXTREMUM_AMPLITUDE_RTOL = 1e-4
#: The end orbit of the branch is shot at ``(1 - margin)`` times the validity limit.
VEHICLE_VALIDITY_MARGIN = 1e-6


def _fast(eq: VehicleEquations) -> dict:
    """The engine's economies for the vehicle's equations: the variational equations in one
    vectorized call, every integration restarted on the lateral blocks' kinks (the flange) with
    each block locked on its piece, and Newton ended on its contraction estimate (the orbit
    within ``xtol`` all the same)."""
    return {"variational": eq.variational, "switches": eq.switches, "contraction_stop": True}


def rigid_track_vehicle(vehicle: Vehicle) -> Vehicle:
    """The vehicle with every wheelset's ``k_track = inf`` (the time domain's model)."""
    if all(math.isinf(w.k_track) for w in vehicle.wheelsets):
        return vehicle
    wheelsets = tuple(dataclasses.replace(w, k_track=math.inf) for w in vehicle.wheelsets)
    return dataclasses.replace(vehicle, wheelsets=wheelsets, builder=None)


def _units(vehicle: Vehicle) -> dict:
    L, T = vehicle.units.length, vehicle.units.time
    amp = {f"amplitude_{q}": ("rad" if q.startswith(("psi", "phi")) else L) for q in vehicle.coordinates}
    return {"speed": f"{L}/{T}", "period": T, "frequency": f"rad/{T}", "max_multiplier": "1",
            "trivial_multiplier_error": "1", **amp}


def _amplitudes(vehicle: Vehicle, orbit: PeriodicOrbit) -> dict:
    return {q: float(orbit.max_abs(2 * i)) for i, q in enumerate(vehicle.coordinates)}


@dataclass(frozen=True, repr=False)
class VehicleOrbit(RecordResult):
    """One exact periodic orbit of a vehicle.

    Attributes
    ----------
    vehicle : str
    speed : float
        Forward speed (length/time).
    period, frequency : float
        Minimal period (time) and ``2 pi / period`` (rad/time).
    amplitudes : Mapping[str, float]
        ``max_t |q(t)|`` of every coordinate (``y_f``, ``y_1``, ``psi_1``, ...): length for
        lateral displacements, rad for angles.
    stable : bool
        Every non-trivial Floquet multiplier inside the unit circle.
    max_multiplier : float
        Largest modulus of the non-trivial Floquet multipliers (1).
    trivial_multiplier_error : float
        ``|mu_trivial - 1|``: the accuracy of the monodromy matrix (1).
    guess : str
        Where the shooting started.
    orbit : PeriodicOrbit
        The engine's orbit (states, monodromy, multipliers).
    units : Mapping[str, str]
    """

    vehicle: str
    speed: float
    period: float
    frequency: float
    amplitudes: Mapping
    stable: bool
    max_multiplier: float
    trivial_multiplier_error: float
    guess: str = ""
    orbit: PeriodicOrbit = field(default=None, repr=False, compare=False)
    coordinates: tuple = field(default=(), repr=False)
    lead: str = field(default="y_1", repr=False)
    units: Mapping = field(default_factory=dict)

    no_plot_reason = None

    @classmethod
    def from_orbit(cls, vehicle: Vehicle, orbit: PeriodicOrbit, speed: float, guess: str = ""):
        return cls(vehicle=vehicle.name, speed=float(speed), period=float(orbit.period),
                   frequency=2.0 * math.pi / float(orbit.period), amplitudes=_amplitudes(vehicle, orbit),
                   stable=bool(orbit.stable), max_multiplier=float(orbit.max_nontrivial_modulus),
                   trivial_multiplier_error=float(orbit.trivial_multiplier_error), guess=guess,
                   orbit=orbit, coordinates=tuple(vehicle.coordinates),
                   lead=f"y_{vehicle.wheelsets[0].name}", units=_units(vehicle))

    @property
    def amplitude(self) -> float:
        """The leading wheelset's lateral amplitude ``max |y_1|`` (length)."""
        return self.amplitudes[self.lead]

    def to_dict(self) -> dict:
        out = {f: to_jsonable(getattr(self, f)) for f in (
            "vehicle", "speed", "period", "frequency", "stable", "max_multiplier",
            "trivial_multiplier_error", "guess")}
        out["amplitudes"] = {k: float(v) for k, v in self.amplitudes.items()}
        out["floquet_multipliers"] = to_jsonable(self.orbit.floquet_multipliers) if self.orbit else []
        out["units"] = dict(self.units)
        return out

    def columns(self) -> dict:
        row = {f: np.array([getattr(self, f)]) for f in ("speed", "period", "frequency", "stable",
                                                          "max_multiplier", "trivial_multiplier_error")}
        row.update({f"amplitude_{q}": np.array([a]) for q, a in self.amplitudes.items()})
        return row

    def _repr_items(self):
        u = self.units
        amps = ", ".join(f"{q}={a:.4g}" for q, a in self.amplitudes.items() if q.startswith("y_"))
        return [f"vehicle={self.vehicle}", f"speed={self.speed:.6g} {u.get('speed', '')}",
                f"frequency={self.frequency:.6g} {u.get('frequency', '')}",
                f"{'stable' if self.stable else 'unstable'} (max |mu| = {self.max_multiplier:.4g})",
                f"amplitudes [{u.get('amplitude_' + self.coordinates[0], '')}]: {amps}"]

    def plot(self, ax=None, **kwargs):
        """Every lateral displacement over one period; see :func:`dfhunt.plotting.vehicle.vehicle_orbit_plot`."""
        from ..plotting.vehicle import vehicle_orbit_plot

        return vehicle_orbit_plot(self, ax=ax, **kwargs)


def _critical_mode(vehicle: Vehicle, speed: float, gains) -> tuple:
    """The eigenvalue with ``Im > 0`` closest to the imaginary axis and its eigenvector."""
    A = vehicle.state_matrix(speed, *gains)
    lam, vec = np.linalg.eig(A)
    upper = np.flatnonzero(lam.imag > 1e-9 * max(1.0, abs(speed)))
    if upper.size == 0:
        raise ValueError(f"the vehicle {vehicle.name!r} has no oscillatory mode at {speed:g} "
                         f"{vehicle.units.length}/{vehicle.units.time}.")
    k = upper[np.argmin(np.abs(lam[upper].real))]
    return lam[k], vec[:, k]


def _mode_guess(vehicle: Vehicle, eq: VehicleEquations, speed: float, amplitude: float,
                gains) -> PeriodicOrbit:
    """An unconverged 'orbit' along the critical mode: ``x(t) = Re(v e^{i omega t})`` scaled so that
    ``y_1(0) = amplitude`` — the starting guess of the shooting."""
    lam, v = _critical_mode(vehicle, speed, gains)
    j = int(eq.lateral_state_indices()[0])
    v = v * (amplitude / v[j])
    T = 2.0 * math.pi / lam.imag
    t = np.linspace(0.0, T, ORBIT_SAMPLES)
    states = np.real(v[:, None] * np.exp(1j * lam.imag * t)[None, :])
    n = v.size
    return PeriodicOrbit(initial_state=states[:, 0].copy(), period=T, monodromy=np.eye(n),
                         floquet_multipliers=np.ones(n, dtype=complex), time=t, states=states,
                         parameter=float(speed), converged=False, reason="a guess", iterations=0,
                         residual=math.inf, phase_index=j, phase_condition="extremum",
                         rtol=VEHICLE_BRANCH_RTOL, atol=VEHICLE_BRANCH_ATOL)


def _df_gains(vehicle: Vehicle, eq: VehicleEquations, amplitude: float):
    """Each wheelset's describing-function gains at ``amplitude`` (rigid track): the shape of the guess."""
    a, kg, ka = [], [], []
    for w, prof, blocks in zip(vehicle.wheelsets, eq.profiles, eq.lateral_blocks):
        Y = min(float(amplitude), float(prof.max_amplitude))
        a.append(float(np.asarray(prof.conicity_df(Y))))
        k = float(np.asarray(prof.gravitational_stiffness_df(Y, w.load, w.l)))
        k += sum(float(np.real(np.asarray(b.describing_function(Y)))) for b in blocks
                 if callable(getattr(b, "describing_function", None)))
        kg.append(k)
        ka.append(float(np.asarray(prof.yaw_gravitational_stiffness_df(Y, w.load, w.l))))
    return np.array(a), np.array(kg), np.array(ka)


def _rejection(eq: VehicleEquations, orbit: PeriodicOrbit) -> str:
    """Why an engine orbit is no hunting orbit of the vehicle ('' if it is one)."""
    if not orbit.converged:
        return orbit.reason or "not converged"
    L = eq.vehicle.units.length
    for w, j, limit in zip(eq.vehicle.wheelsets, eq.lateral_state_indices(), eq.max_amplitudes):
        amp = orbit.max_abs(int(j))
        if amp > limit:
            return (f"wheelset {w.name} reaches |y| = {amp:.4g} {L}, beyond its profile's validity "
                    f"limit {limit:g} {L}")
    lead = orbit.max_abs(int(eq.lateral_state_indices()[0]))
    smallest = float(np.min(eq.max_amplitudes))
    if math.isfinite(smallest) and lead < 1e-3 * smallest:
        return f"collapsed onto the equilibrium (amplitude {lead:.3g} {L})"
    return ""


def vehicle_periodic_orbit(vehicle: Vehicle, profile, speed: float, *, guess, lateral_blocks=(),
                           creep=None, rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
                           max_iterations: int = 25) -> VehicleOrbit:
    """The exact periodic orbit of the vehicle's nonlinear equations at ``speed`` near a guess.

    Parameters
    ----------
    vehicle : Vehicle
        Its rigid track is used (:func:`rigid_track_vehicle`).
    profile : profile or sequence of profiles
        One for every wheelset or one each (vehicle's length unit).
    speed : float
        Forward speed (length/time), > 0.
    guess : VehicleOrbit or float
        A nearby orbit, or the leading wheelset's amplitude (length): the shooting then starts
        on the critical mode of the quasi-linear vehicle at that amplitude (each wheelset's
        describing-function gains at it).
    lateral_blocks, creep
        As in :class:`~dfhunt.vehicle.VehicleEquations`.
    rtol, atol : float
        Integration tolerances of the shooting.
    max_iterations : int
        Newton iterations allowed.

    Returns
    -------
    VehicleOrbit

    Raises
    ------
    ValueError
        No orbit from the guess (with the reason), or one beyond a profile's validity.
    """
    vehicle = rigid_track_vehicle(vehicle)
    eq = VehicleEquations(vehicle, profile, lateral_blocks, creep)
    V = float(vehicle._speed(speed))
    if isinstance(guess, VehicleOrbit):
        x, T, label = guess.orbit.initial_state, guess.period, f"orbit at V={guess.speed:g}"
    else:
        Y = float(guess)
        if not (math.isfinite(Y) and Y > 0):
            raise ValueError(f"`guess` must be a VehicleOrbit or an amplitude > 0 "
                             f"({vehicle.units.length}); got {guess!r}.")
        g = _mode_guess(vehicle, eq, V, Y, _df_gains(vehicle, eq, Y))
        x, T, label = g.initial_state, g.period, f"critical mode at y_1 = {Y:g} {vehicle.units.length}"
    j = int(eq.lateral_state_indices()[0])
    try:
        orbit = shoot_periodic_orbit(eq.rhs, x, T, args=(V,), jac=eq.jacobian, **_fast(eq),
                                     phase_index=j, rtol=rtol, atol=atol, max_iterations=max_iterations)
        why = _rejection(eq, orbit)
    except ValueError as exc:
        why = str(exc).rstrip(".")
    if why:
        L, Tu = vehicle.units.length, vehicle.units.time
        raise ValueError(f"no periodic orbit of {vehicle.name!r} found at V={V:g} {L}/{Tu} from the "
                         f"guess {label}: {why}. Try another guess (a nearby orbit).")
    return VehicleOrbit.from_orbit(vehicle, orbit, V, label)


@dataclass(frozen=True, repr=False)
class VehicleOrbitBranch(TabularResult):
    """A family of exact orbits of a vehicle followed in the speed.

    Attributes
    ----------
    vehicle : str
    orbits : tuple of VehicleOrbit
        In branch order, from the Hopf point outwards.
    end : str
        Why the branch ended (validity limit reached, speed range left, ...).
    units : Mapping[str, str]
        Of the columns: ``speed`` (length/time), ``period`` (time), ``frequency`` (rad/time),
        ``stable``, ``max_multiplier`` (1) and ``amplitude_<coordinate>`` (length or rad).
    """

    vehicle: str
    orbits: tuple
    end: str
    units: Mapping = field(default_factory=dict)

    def __len__(self):
        return len(self.orbits)

    def columns(self) -> dict:
        if not self.orbits:
            return {k: np.zeros(0) for k in self.units}
        rows = [o.columns() for o in self.orbits]
        return {k: np.concatenate([r[k] for r in rows]) for k in rows[0]}

    @property
    def speeds(self) -> np.ndarray:
        """Speed of every orbit (length/time)."""
        return np.array([o.speed for o in self.orbits])

    @property
    def amplitudes(self) -> np.ndarray:
        """The leading wheelset's amplitude of every orbit (length)."""
        return np.array([o.amplitude for o in self.orbits])

    @property
    def stable(self) -> np.ndarray:
        return np.array([o.stable for o in self.orbits], dtype=bool)

    def _metadata(self):
        return {"vehicle": self.vehicle, "end": self.end, "orbits": len(self.orbits)}

    def _repr_items(self):
        u = self.units.get("speed", "")
        if not self.orbits:
            return [f"vehicle={self.vehicle}", "no orbits", f"end: {self.end}"]
        V, A = self.speeds, self.amplitudes
        return [f"vehicle={self.vehicle}", f"{len(self.orbits)} orbits",
                f"speed {V.min():.6g} .. {V.max():.6g} {u}",
                f"y_1 {A.min():.4g} .. {A.max():.4g} {self.units.get('amplitude_y_1', '')}",
                f"end: {self.end}"]

    def plot(self, ax=None, **kwargs):
        """Every wheelset's amplitude against speed; see :func:`dfhunt.plotting.vehicle.vehicle_branch_plot`."""
        from ..plotting.vehicle import vehicle_branch_plot

        return vehicle_branch_plot(self, ax=ax, **kwargs)


def _start_orbit(vehicle, eq, hopf, amplitude):
    """The small orbit near the Hopf point, the speed free (``y_1(0) = amplitude`` fixed)."""
    gains = (np.array(hopf.conicity), np.array(hopf.lateral_stiffness), np.array(hopf.yaw_stiffness))
    seed = _mode_guess(vehicle, eq, hopf.critical_speed, amplitude, gains)
    n = seed.initial_state.size
    c = np.zeros(n + 2)
    c[seed.phase_index] = 1.0
    orbit = shoot_with_free_parameter(eq.rhs, seed, hopf.critical_speed, c, amplitude,
                                      jac=eq.jacobian, **_fast(eq), parameter_derivative=eq.speed_derivative)
    why = _rejection(eq, orbit)
    if why:
        raise ValueError(f"the exact branch of {vehicle.name!r} could not be started at the Hopf "
                         f"point ({hopf.critical_speed:.6g} {hopf.units['critical_speed']}, y_1 = "
                         f"{amplitude:g} {vehicle.units.length}): {why}.")
    return orbit


def vehicle_orbit_branch(vehicle: Vehicle, profile, *, lateral_blocks=(), creep=None,
                         max_points: int = VEHICLE_BRANCH_POINTS, step: float = VEHICLE_BRANCH_STEP,
                         progress=None) -> VehicleOrbitBranch:
    """The exact orbits born at the vehicle's Hopf point, followed until a profile's validity ends.

    Parameters
    ----------
    vehicle : Vehicle
        Its rigid track is used (:func:`rigid_track_vehicle`).
    profile : profile or sequence of profiles
        One for every wheelset or one each, of finite validity (the branch ends there).
    lateral_blocks, creep
        As in :class:`~dfhunt.vehicle.VehicleEquations`.
    max_points : int, default :data:`VEHICLE_BRANCH_POINTS`
    step : float
        First pseudo-arclength step (scaled units).
    progress : callable ``progress(count, orbit)``, optional
        Called after every orbit (the CLI's progress lines).

    Returns
    -------
    VehicleOrbitBranch
        Starting with the orbit of ``y_1 = VEHICLE_START_FRACTION`` times the smallest validity
        limit and ending, when reached, with the orbit whose leading wheelset touches its limit.
    """
    from ._linear import vehicle_linear_stability

    vehicle = rigid_track_vehicle(vehicle)
    eq = VehicleEquations(vehicle, profile, lateral_blocks, creep)
    limits = eq.max_amplitudes
    if not np.all(np.isfinite(limits)):
        raise ValueError("every wheelset's profile needs a finite validity limit (max_amplitude): the "
                         "branch is followed up to it.")
    hopf = vehicle_linear_stability(vehicle, profile=eq.profiles, lateral_blocks=eq.lateral_blocks)
    if not (hopf.kind == "hopf" and math.isfinite(hopf.critical_speed)):
        raise ValueError(f"the profile-linearised vehicle {vehicle.name!r} has no Hopf point "
                         f"({hopf.kind}): there is no branch of hunting orbits to follow.")
    Y0 = VEHICLE_START_FRACTION * float(np.min(limits))
    first = _start_orbit(vehicle, eq, hopf, Y0)
    Vh = hopf.critical_speed
    j = first.phase_index
    lo, hi = VEHICLE_SPEED_RANGE

    peak = [Y0]

    def stop(o):
        amp = o.max_abs(j)
        if o.converged and peak[0] > 2.0 * Y0 and amp < Y0:  # back (or collapsed) to the centre
            return RETURN_REASON
        why = _rejection(eq, o)
        if why:
            return why
        if not lo * Vh <= o.parameter <= hi * Vh:
            return f"the speed left {lo:g} .. {hi:g} x the Hopf speed"
        peak[0] = max(peak[0], amp)
        return None

    n = first.initial_state.size
    direction = np.zeros(n + 2)
    direction[j] = 1.0  # growing amplitude of the leading wheelset
    cb = None if progress is None else (lambda k, o: progress(k, VehicleOrbit.from_orbit(vehicle, o, o.parameter)))
    smax = np.max(np.abs(first.states), axis=1)
    scales = np.concatenate([np.maximum(smax * (float(np.min(limits)) / Y0), 1e-12),
                             [first.period, Vh]])
    branch = continue_periodic_orbits(eq.rhs, first, first.parameter, step=step, jac=eq.jacobian,
                                      scales=scales, **_fast(eq),
                                      parameter_derivative=eq.speed_derivative, max_points=max_points,
                                      stop=stop, direction=direction, progress=cb,
                                      max_step=VEHICLE_BRANCH_MAX_STEP, tangent_from_orbit=True)
    orbits = [VehicleOrbit.from_orbit(vehicle, o, o.parameter, "continuation") for o in branch.orbits
              if not _rejection(eq, o)]
    end = branch.stop_reason
    last = _validity_orbit(vehicle, eq, orbits[-1] if orbits else None, limits)
    if last is not None:
        orbits.append(last)
        end = f"the leading wheelset reached its validity limit {limits[0]:g} {vehicle.units.length}"
    return VehicleOrbitBranch(vehicle=vehicle.name, orbits=tuple(orbits), end=end, units=_units(vehicle))


def _validity_orbit(vehicle, eq, near: VehicleOrbit | None, limits):
    """The orbit whose leading wheelset's ``y_1(0)`` is its validity limit (speed free), or None."""
    if near is None or near.amplitude < 0.5 * limits[0]:
        return None
    o = near.orbit
    c = np.zeros(o.initial_state.size + 2)
    c[o.phase_index] = 1.0
    target = (1.0 - VEHICLE_VALIDITY_MARGIN) * limits[0] * np.sign(o.initial_state[o.phase_index])
    try:
        end = shoot_with_free_parameter(eq.rhs, o, near.speed, c, target, jac=eq.jacobian, **_fast(eq),
                                        parameter_derivative=eq.speed_derivative)
    except ValueError:
        return None
    if not end.converged or np.any([end.max_abs(int(k)) > lim * (1 + 1e-6)
                                    for k, lim in zip(eq.lateral_state_indices(), limits)]):
        return None
    return VehicleOrbit.from_orbit(vehicle, end, end.parameter, "validity limit")


@dataclass(frozen=True, repr=False)
class VehicleExactSpeeds(SpeedFields, RecordResult):
    """The assessment's speeds of a vehicle from its exact orbits (rigid track).

    Attributes
    ----------
    vehicle : str
    hopf_speed : float
        Linear critical speed of the profile-linearised vehicle (length/time).
    hopf_kind : str
        ``'supercritical'`` (the smallest orbit lies above the Hopf speed and is stable),
        ``'subcritical'`` (below it, unstable) or ``'undetermined'``.
    fold_speed, fold_amplitude : float
        Highest speed with a cycle (length/time) and the leading wheelset's amplitude there
        (length).
    fold_at : str
        ``'fold'`` (an interior maximum of the branch, an exact orbit found by a bounded search
        over the amplitude), ``'hopf'`` (an end at a Hopf point: the branch's first, or the one a
        branch that came back to the equilibrium ends at, :data:`RETURN_REASON`, amplitude 0),
        ``'validity limit'`` or ``'end of branch'`` (an incomplete branch's last orbit).
    lowest_speed, lowest_speed_amplitude : float
        Lowest speed with a cycle inside the validity (length/time) and its amplitude.
    lowest_speed_at : str
        ``'hopf'``, ``'fold'`` (an interior minimum), ``'validity limit'`` or ``'end of branch'``.
    complete : bool
        The branch reached the leading wheelset's validity limit or came back to the equilibrium
        at a Hopf point (else the speeds hold for the
        part followed; ``end`` says why it stopped).
    end : str
    branch : VehicleOrbitBranch
    units : Mapping[str, str]
    """

    vehicle: str
    complete: bool
    end: str
    branch: VehicleOrbitBranch = field(default=None, repr=False, compare=False)
    units: Mapping = field(default_factory=dict)

    no_plot_reason = None
    _first_fields = ("vehicle",)  # then the speed fields (SpeedFields), as its tables had them

    def to_dict(self) -> dict:
        out = {f.name: to_jsonable(getattr(self, f.name)) for f in self._ordered_fields()
               if f.name not in ("branch", "units")}
        out["units"] = dict(self.units)
        return out

    def plot(self, ax=None, **kwargs):
        """The branch these speeds come from (:meth:`VehicleOrbitBranch.plot`)."""
        return self.branch.plot(ax=ax, **kwargs)


def _orbit_at_amplitude(eq, near: VehicleOrbit, amplitude: float) -> PeriodicOrbit:
    """The orbit with ``y_1(0) = +-amplitude`` (the sign of ``near``'s), the speed free."""
    o = near.orbit
    c = np.zeros(o.initial_state.size + 2)
    c[o.phase_index] = 1.0
    target = amplitude * np.sign(o.initial_state[o.phase_index])
    found = shoot_with_free_parameter(eq.rhs, o, near.speed, c, target, jac=eq.jacobian, **_fast(eq),
                                      parameter_derivative=eq.speed_derivative)
    if not found.converged:
        raise ValueError(found.reason)
    return found


def _refine_extremum(vehicle, eq, orbits, k: int, highest: bool):
    """The speed extremum of the branch between orbits ``k - 1`` and ``k + 1`` (``k`` the extreme
    one), maximising (``highest``) or minimising the speed over the amplitude ``y_1(0)`` with the
    speed free: a bounded scalar search (Brent) of exact orbits, so the extremum's speed is that
    of an exact orbit (insensitive, to first order, to the amplitude found)."""
    from scipy.optimize import minimize_scalar

    lo, hi = sorted((orbits[k - 1].amplitude, orbits[k + 1].amplitude))
    sign = -1.0 if highest else 1.0
    cache = {}

    def f(a):
        o = _orbit_at_amplitude(eq, orbits[k], a)
        cache[a] = o
        return sign * o.parameter

    res = minimize_scalar(f, bounds=(lo, hi), method="bounded",
                          options={"xatol": EXTREMUM_AMPLITUDE_RTOL * orbits[k].amplitude})
    o = cache.get(res.x) or _orbit_at_amplitude(eq, orbits[k], res.x)
    return VehicleOrbit.from_orbit(vehicle, o, o.parameter, "speed extremum (Brent over y_1)")


def _return_hopf(vehicle: Vehicle, eq: VehicleEquations, speed: float) -> float:
    """The Hopf point of the profile-linearised centred vehicle nearest to ``speed`` (within
    :data:`RETURN_HOPF_WINDOW`): where a branch that came back to the equilibrium ends; NaN if
    the spectral abscissa of :meth:`Vehicle.state_matrix` does not cross zero there."""
    from scipy.optimize import brentq

    from ._linear import spectral_abscissa, vehicle_profile_linearisation

    gains = vehicle_profile_linearisation(vehicle, eq.profiles, eq.lateral_blocks)
    grid = speed * (1.0 + np.linspace(-RETURN_HOPF_WINDOW, RETURN_HOPF_WINDOW, 81))
    g = spectral_abscissa(vehicle, grid, *gains)
    cross = np.flatnonzero(np.sign(g[:-1]) != np.sign(g[1:]))
    if cross.size == 0:
        return math.nan
    i = int(cross[np.argmin(np.abs(grid[cross] - speed))])
    return float(brentq(lambda v: float(spectral_abscissa(vehicle, v, *gains)), grid[i], grid[i + 1],
                        xtol=1e-13 * speed))


def vehicle_exact_speeds(vehicle: Vehicle, profile, *, lateral_blocks=(), creep=None,
                         max_points: int = VEHICLE_BRANCH_POINTS, progress=None) -> VehicleExactSpeeds:
    """Hopf speed and kind, fold and lowest speeds of a vehicle from its exact orbit branch.

    Arguments as :func:`vehicle_orbit_branch`.  The Hopf speed is that of the
    profile-linearised rigid-track vehicle (the describing functions are exact at zero
    amplitude), the others come from :func:`vehicle_orbit_branch`.

    Returns
    -------
    VehicleExactSpeeds
    """
    from ._linear import vehicle_linear_stability

    rigid = rigid_track_vehicle(vehicle)
    eq = VehicleEquations(rigid, profile, lateral_blocks, creep)
    hopf = vehicle_linear_stability(rigid, profile=eq.profiles, lateral_blocks=eq.lateral_blocks)
    branch = vehicle_orbit_branch(vehicle, profile, lateral_blocks=lateral_blocks, creep=creep,
                                  max_points=max_points, progress=progress)
    Vh = hopf.critical_speed
    V = np.concatenate([[Vh], branch.speeds])
    A = np.concatenate([[0.0], branch.amplitudes])
    first = branch.orbits[0]
    kind = ("supercritical" if first.speed > Vh and first.stable else
            "subcritical" if first.speed < Vh and not first.stable else "undetermined")
    returned = branch.end == RETURN_REASON and math.isfinite(
        end_hopf := _return_hopf(rigid, eq, branch.orbits[-1].speed))
    if returned:  # the branch ends on the Hopf point it came back to, at zero amplitude
        V, A = np.append(V, end_hopf), np.append(A, 0.0)
    complete = returned or (bool(branch.orbits) and branch.orbits[-1].guess == "validity limit")
    speeds = {}
    orbits = branch.orbits
    for name, pick in (("fold", np.argmax), ("lowest_speed", np.argmin)):
        k = int(pick(V))
        if 2 <= k <= len(orbits) - 1:  # an interior extremum: orbits k - 2 .. k around it
            o = _refine_extremum(rigid, eq, orbits, k - 1, name == "fold")
            speeds[name] = (o.speed, o.amplitude, "fold")
        else:
            at_hopf = k == 0 or (returned and k == V.size - 1)
            speeds[name] = (float(V[k]), float(A[k]), "hopf" if at_hopf else
                            "validity limit" if complete else "end of branch")
    L, T = rigid.units.length, rigid.units.time
    return VehicleExactSpeeds(
        vehicle=vehicle.name, hopf_speed=float(Vh), hopf_kind=kind,
        fold_speed=speeds["fold"][0], fold_amplitude=speeds["fold"][1], fold_at=speeds["fold"][2],
        lowest_speed=speeds["lowest_speed"][0], lowest_speed_amplitude=speeds["lowest_speed"][1],
        lowest_speed_at=speeds["lowest_speed"][2], complete=complete, end=branch.end, branch=branch,
        units={"hopf_speed": f"{L}/{T}", "fold_speed": f"{L}/{T}", "fold_amplitude": L,
               "lowest_speed": f"{L}/{T}", "lowest_speed_amplitude": L})

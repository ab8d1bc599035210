"""Time-domain simulation of a vehicle's nonlinear equations (:class:`VehicleEquations`).

:func:`vehicle_simulate` integrates the equations with :func:`scipy.integrate.solve_ivp` and
stops with a terminal event when a wheelset's ``|y_i|`` reaches its profile's validity limit
(the flange region, where the profile's fit ends), as :func:`dfhunt.wheelset.simulate` does
for the single wheelset.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .._validation import check_finite
from ..results import TabularResult
from ..wheelset.time_domain import SIMULATION_ATOL, SIMULATION_RTOL, TERMINATIONS
from ._assembly import Vehicle
from ._equations import VehicleEquations
from ._orbits import rigid_track_vehicle

__all__ = ["VehicleSimulation", "vehicle_simulate"]


@dataclass(frozen=True, repr=False)
class VehicleSimulation(TabularResult):
    """The motion of a vehicle in time (:func:`vehicle_simulate`).

    Attributes
    ----------
    vehicle : str
    t : ndarray
        Time (time unit), uniform samples (plus the event time, if any).
    states : Mapping[str, ndarray]
        Every state at ``t`` (:attr:`Vehicle.state_names`: ``y_f, y_f_dot, ..., psi_2_dot``).
    speed : float
        Forward speed (length/time).
    termination : str
        A key of :data:`dfhunt.wheelset.time_domain.TERMINATIONS`.
    message : str
    event_time : float or None
        When a wheelset reached its profile's validity limit.
    units : Mapping[str, str]
    """

    vehicle: str
    t: np.ndarray
    states: Mapping
    speed: float
    termination: str
    message: str
    event_time: float | None
    lead: str = field(default="y_1", repr=False)
    max_amplitudes: tuple = field(default=(), repr=False)
    units: Mapping = field(default_factory=dict)

    def columns(self) -> dict:
        return {"t": np.asarray(self.t), **{k: np.asarray(v) for k, v in self.states.items()}}

    def _metadata(self):
        return {"vehicle": self.vehicle, "speed": self.speed, "termination": self.termination,
                "message": self.message, "event_time": self.event_time}

    @property
    def final_amplitude(self) -> float:
        """``max |y_1|`` over the last tenth of the run (length)."""
        y = np.asarray(self.states[self.lead])
        return float(np.max(np.abs(y[-max(2, y.size // 10):]))) if y.size else math.nan

    def _repr_items(self):
        u = self.units
        return [f"vehicle={self.vehicle}", f"speed={self.speed:.6g} {u.get('speed', '')}",
                f"t = {self.t[0]:.4g} .. {self.t[-1]:.4g} {u.get('t', '')}", self.termination,
                f"final max |{self.lead}| = {self.final_amplitude:.4g} {u.get(self.lead, '')}"]

    def plot(self, ax=None, **kwargs):
        """Every lateral displacement against time."""
        from ..plotting.handle import PlotHandle, get_axes

        fig, ax = get_axes(ax, figsize=(7, 4))
        lines = []
        for q, x in self.states.items():
            if q.startswith("y_") and not q.endswith("_dot"):
                lines += ax.plot(self.t, x, label=q, **kwargs)
        for lim in self.max_amplitudes[:1]:
            if math.isfinite(lim):
                for sgn in (1, -1):
                    ax.axhline(sgn * lim, color="0.5", ls=":", lw=1)
        ax.set_xlabel(f"time t [{self.units['t']}]")
        ax.set_ylabel(f"lateral displacement [{self.units[self.lead]}]")
        ax.set_title(f"{self.vehicle} at V = {self.speed:.6g} {self.units['speed']} "
                     f"({self.termination}; dotted: validity limit)", fontsize=10)
        legend = ax.legend(fontsize="small")
        return PlotHandle([[lines]], np.array([[ax]]), fig, legend)


def _initial_state(vehicle: Vehicle, initial_state) -> np.ndarray:
    names = vehicle.state_names
    if isinstance(initial_state, Mapping):
        unknown = sorted(set(initial_state) - set(names))
        if unknown:
            raise ValueError(f"`initial_state` has unknown key {unknown[0]!r}; the states of "
                             f"{vehicle.name!r} are {', '.join(names)} (missing ones are 0).")
        x = [initial_state.get(k, 0.0) for k in names]
    else:
        x = list(np.asarray(initial_state, dtype=float).ravel())
        if len(x) != len(names):
            raise ValueError(f"`initial_state` must hold {len(names)} values ({', '.join(names)}) "
                             f"or be a mapping; got {len(x)}.")
    return np.array([check_finite(v, f"initial_state[{k!r}]") for v, k in zip(x, names)])


def vehicle_simulate(vehicle: Vehicle, profile, speed: float, initial_state, t_span, *,
                     lateral_blocks=(), creep=None, rtol: float = SIMULATION_RTOL,
                     atol: float = SIMULATION_ATOL, samples: int = 4001,
                     method: str = "DOP853") -> VehicleSimulation:
    """Integrate the vehicle's nonlinear equations in time.

    Parameters
    ----------
    vehicle : Vehicle
        Its rigid track is used (no series track spring in the time domain).
    profile, lateral_blocks, creep
        As in :class:`~dfhunt.vehicle.VehicleEquations`.
    speed : float
        Forward speed (length/time), > 0.
    initial_state : mapping or sequence
        The states by name (missing ones 0), or all of them in :attr:`Vehicle.state_names` order.
    t_span : float or (float, float)
        Time interval (time unit); one number ``t1`` means ``(0, t1)``.
    rtol, atol : float
        Tolerances of :func:`scipy.integrate.solve_ivp`.
    samples : int
        Uniform output samples.
    method : str, default 'DOP853'

    Returns
    -------
    VehicleSimulation
    """
    from scipy.integrate import solve_ivp

    vehicle = rigid_track_vehicle(vehicle)
    eq = VehicleEquations(vehicle, profile, lateral_blocks, creep)
    V = float(vehicle._speed(speed))
    L, T = vehicle.units.length, vehicle.units.time
    span = np.atleast_1d(np.asarray(t_span, dtype=float))
    span = np.array([0.0, span[0]]) if span.size == 1 else span
    if span.size != 2 or not np.all(np.isfinite(span)) or not span[1] > span[0]:
        raise ValueError(f"`t_span` must be (t0, t1) with t1 > t0 ({T}), or t1 > 0; got {t_span!r}.")
    x0 = _initial_state(vehicle, initial_state)
    idx, limits = eq.lateral_state_indices(), eq.max_amplitudes
    if np.any(np.abs(x0[idx]) > limits):
        raise ValueError(f"an initial |y_i| lies outside its profile's validity limit "
                         f"({', '.join(f'{x:g}' for x in limits)} {L}); start nearer the centre.")

    def leave(t, x):
        return float(np.min(limits - np.abs(x[idx])))

    leave.terminal, leave.direction = True, -1
    finite = bool(np.all(np.isfinite(limits)))
    sol = solve_ivp(lambda t, x: eq.rhs(t, x, V), tuple(span), x0, method=method, rtol=rtol,
                    atol=atol, dense_output=True, events=[leave] if finite else None)
    t_out = np.linspace(span[0], span[1], int(samples))
    event_time = None
    if sol.status == 1:
        event_time = float(sol.t_events[0][0])
        t_out = np.concatenate([t_out[t_out < event_time], [event_time]])
        termination, message = "left-profile", (f"a wheelset reached its profile's validity limit at "
                                                f"t = {event_time:.6g} {T}; the model ends there")
    elif sol.status == 0:
        termination, message = "completed", TERMINATIONS["completed"]
    else:
        termination, message = "failed", f"integration failed: {sol.message}"
        t_out = t_out[t_out <= sol.t[-1]]
    X = sol.sol(t_out) if t_out.size else np.zeros((x0.size, 0))
    units = {"t": T, "speed": f"{L}/{T}"}
    for name in vehicle.state_names:
        base = L if name.startswith("y_") else "rad"
        units[name] = f"{base}/{T}" if name.endswith("_dot") else base
    return VehicleSimulation(vehicle=vehicle.name, t=t_out, states=dict(zip(vehicle.state_names, X)),
                             speed=V, termination=termination, message=message, event_time=event_time,
                             lead=f"y_{vehicle.wheelsets[0].name}", max_amplitudes=tuple(limits),
                             units=units)

"""The time-domain simulation of the nonlinear wheelset equations.

:func:`simulate` integrates the equations of motion (:mod:`dfhunt.wheelset.equations`,
report Section 2; re-exported here) with :func:`scipy.integrate.solve_ivp` and stops with
a terminal event when ``|y|`` leaves the profile's validity interval (the flange region:
the fit of the report's new conical wheel is meaningless beyond it, errata item 10).
There is no series track spring in the time domain: compare with describing-function
results computed with ``params.replace(k_track=inf)``.

States are ``x = (y, y_dot, psi, psi_dot)`` (length, length/time, rad, rad/time).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import check_finite, check_kwargs, check_positive
from ..results import TabularResult, describe_blocks
from .creep import describe_creep
from .equations import (  # noqa: F401 (the equations' names, re-exported where they were)
    MAP_FD_FRACTION, WheelsetEquations, lateral_block_maps, profile_maps, profile_terms,
    saturated_creep_forces,
)
from .model import HuntingModel, ModelParts, as_hunting_model
from .plant import STATE_NAMES

__all__ = ["WheelsetEquations", "Simulation", "simulate", "profile_maps", "profile_terms",
           "lateral_block_maps", "saturated_creep_forces", "TERMINATIONS",
           "SIMULATION_RTOL", "SIMULATION_ATOL"]

#: Default relative tolerance of :func:`simulate`.
SIMULATION_RTOL = 1e-10
#: Default absolute tolerance of :func:`simulate` (state units).
SIMULATION_ATOL = 1e-12
#: Default number of uniformly spaced output samples of :func:`simulate`.
SIMULATION_SAMPLES = 4001

#: Termination reasons of a :class:`Simulation`.
TERMINATIONS = {
    "completed": "reached the end of the time span",
    "left-profile": "|y| reached the profile's validity limit (flange region): the model ends there",
    "failed": "the integrator failed",
}


# -- simulation -------------------------------------------------------------------------------
@dataclass(frozen=True, repr=False)
class Simulation(ModelParts, TabularResult):
    """Result of :func:`simulate`: the wheelset's motion in time.

    Attributes
    ----------
    t : ndarray
        Time (time unit), uniformly sampled (plus the event time, if any).
    y, y_dot, psi, psi_dot : ndarray
        Lateral displacement (length), lateral velocity (length/time), yaw
        angle (rad) and yaw rate (rad/time) at ``t``.
    speed : float
        Forward speed ``V`` (length/time).
    termination : str
        A key of :data:`TERMINATIONS`: ``'completed'``, ``'left-profile'`` or ``'failed'``.
    message : str
        Human-readable termination message.
    event_time : float or None
        Time at which ``|y|`` reached the profile's validity limit (None if it did not).
    extremum_times, extremum_values : ndarray
        Times and values of the extrema of ``y`` (zeros of ``y_dot``, located by
        the integrator's event root finder), in order.
    max_amplitude : float
        Validity limit of the profile (length).
    rtol, atol : float
        Integration tolerances.
    model : HuntingModel
        What was integrated (:class:`~dfhunt.wheelset.model.HuntingModel`); ``params``,
        ``profile``, ``lateral_blocks`` and ``creep`` (the creep law and friction coefficient,
        :mod:`dfhunt.wheelset.creep`) are its fields (properties of the result).
    units : Mapping[str, str]
    """

    t: np.ndarray
    y: np.ndarray
    y_dot: np.ndarray
    psi: np.ndarray
    psi_dot: np.ndarray
    speed: float
    termination: str
    message: str
    event_time: float | None
    extremum_times: np.ndarray
    extremum_values: np.ndarray
    max_amplitude: float
    rtol: float
    atol: float
    model: HuntingModel = field(repr=False)
    units: Mapping[str, str] = field(default_factory=dict)

    _columns: ClassVar[tuple[str, ...]] = ("t", "y", "y_dot", "psi", "psi_dot")

    def _repr_units(self):
        L, T = self.units.get("y", ""), self.units.get("t", "")
        return {**self.units, "speed": self.units.get("y_dot", ""), "event_time": T,
                "max_amplitude": L}

    def _metadata(self):
        from ..results import to_jsonable

        return {
            "speed": self.speed, "termination": self.termination, "message": self.message,
            "event_time": to_jsonable(self.event_time),
            "extremum_times": to_jsonable(self.extremum_times),
            "extremum_values": to_jsonable(self.extremum_values),
            "final_amplitude": to_jsonable(self.final_amplitude),
            "amplitude_trend": self.amplitude_trend,
            "max_amplitude": to_jsonable(self.max_amplitude),
            "rtol": self.rtol, "atol": self.atol,
            "params": self.params.to_dict(), "profile": self.profile.to_dict(),
            "lateral_blocks": describe_blocks(self.lateral_blocks),
            "creep": describe_creep(self.creep),
        }

    @property
    def final_amplitude(self) -> float:
        """``|y|`` amplitude of the last cycle: the larger of the last two extrema (length).

        NaN if the motion has fewer than two extrema (see :attr:`extremum_values`).
        """
        v = np.abs(self.extremum_values)
        return float(np.max(v[-2:])) if v.size >= 2 else math.nan

    @property
    def amplitude_trend(self) -> str:
        """``'growing'``, ``'decaying'`` or ``'steady'`` over the last full cycle, from the
        extrema of ``y`` one period apart; ``'left-profile'`` if the motion left the profile,
        ``'unknown'`` with fewer than four extrema."""
        if self.termination == "left-profile":
            return "left-profile"
        v = np.abs(self.extremum_values)
        if v.size < 4:
            return "unknown"
        ratio = v[-1] / v[-3]
        if abs(ratio - 1.0) <= STEADY_RATIO_TOL:
            return "steady"
        return "growing" if ratio > 1.0 else "decaying"

    def plot(self, ax=None, **kwargs):
        """Plot ``y`` and ``psi`` against time; see :func:`dfhunt.plotting.time_domain.simulation_plot`."""
        from ..plotting.time_domain import simulation_plot

        return simulation_plot(self, ax=ax, **kwargs)


#: Relative change of the extremum of ``y`` over one cycle below which a motion is 'steady'.
STEADY_RATIO_TOL = 1e-6


def _initial_state(initial_state, L, T):
    if isinstance(initial_state, Mapping):
        unknown = set(initial_state) - set(STATE_NAMES)
        if unknown:
            raise ValueError(
                f"`initial_state` has unknown key(s) {sorted(unknown)}; use {list(STATE_NAMES)} "
                "(missing ones are 0)."
            )
        x = [initial_state.get(k, 0.0) for k in STATE_NAMES]
    else:
        x = list(np.asarray(initial_state, dtype=float).ravel())
        if len(x) != 4:
            raise ValueError(
                f"`initial_state` must hold 4 values (y, y_dot, psi, psi_dot) or be a mapping; "
                f"got {len(x)} values."
            )
    units = (L, f"{L}/{T}", "rad", f"rad/{T}")
    return np.array([check_finite(v, f"initial_state[{k!r}]", u)
                     for v, k, u in zip(x, STATE_NAMES, units)])


def simulate(params, profile=None, speed: float | None = None, initial_state=None, t_span=None, *,
             lateral_blocks=(), rtol: float = SIMULATION_RTOL, atol: float = SIMULATION_ATOL,
             max_step: float | None = None, method: str = "DOP853", t_eval=None,
             samples: int = SIMULATION_SAMPLES, creep=None, **kwargs) -> Simulation:
    """Integrate the nonlinear wheelset equations (report Section 2) in time.

    Parameters
    ----------
    params : WheelsetParameters or HuntingModel
        ``k_track`` is not used (no series track spring in the time domain).  A
        :class:`~dfhunt.wheelset.model.HuntingModel` holds the profile, the lateral blocks and
        the creep law (leave ``profile``, ``lateral_blocks`` and ``creep`` out).
    profile : PolynomialProfile or any object of the profile protocol
        In the length unit of ``params`` (required with a ``WheelsetParameters``).
    speed : float
        Forward speed ``V`` (length/time), > 0.
    initial_state : mapping or sequence of 4 floats
        ``y`` (length), ``y_dot`` (length/time), ``psi`` (rad), ``psi_dot``
        (rad/time); a mapping may omit states (0).  ``|y|`` must lie inside the
        profile's validity interval.
    t_span : (float, float) or float
        Time interval (time unit); a single number means ``(0, t_span)``.
    lateral_blocks : sequence of callables, default ()
        Extra lateral forces (see :class:`WheelsetEquations`).
    rtol, atol : float
        Tolerances of :func:`scipy.integrate.solve_ivp` (``atol`` in state units).
    max_step : float, optional
        Largest integration step (time unit); default unbounded.
    method : str, default 'DOP853'
        ``solve_ivp`` method.
    t_eval : array_like, optional
        Output times; default ``samples`` uniform points over the time span
        (truncated at the event, which is appended).
    samples : int, default 4001
    creep : CreepModel or spec, optional
        Creep-force saturation, e.g. ``"she:0.3"`` (:func:`dfhunt.wheelset.creep.creep_model`);
        default linear creep.

    Returns
    -------
    Simulation
        ``termination == 'left-profile'`` when ``|y|`` reached
        ``profile.max_amplitude`` (terminal event, time in ``event_time``).

    Raises
    ------
    ValueError
        Bad speed, time span or initial state, or an initial ``|y|`` outside the
        profile's validity interval.

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, get_profile
    >>> p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    >>> s = simulate(p, prof, 150.0, {"y": 0.02}, 2.0)
    >>> s.termination, s.amplitude_trend
    ('completed', 'decaying')
    >>> simulate(p, prof, 150.0, {"y": 0.16}, 5.0).termination
    'left-profile'
    """
    check_kwargs(kwargs, "simulate")
    model = _simulation_model(params, profile, lateral_blocks, creep)
    params, profile = model.params, model.profile
    if speed is None or initial_state is None or t_span is None:
        raise TypeError("simulate(): `speed`, `initial_state` and `t_span` are required.")
    L, T = params.units.length, params.units.time
    V = check_positive(speed, "speed", f"{L}/{T}")
    params.check_scales(speed=V)
    span = np.atleast_1d(np.asarray(t_span, dtype=float))
    if span.size == 1:
        span = np.array([0.0, span[0]])
    if span.size != 2 or not np.all(np.isfinite(span)) or not span[1] > span[0]:
        raise ValueError(f"`t_span` must be (t0, t1) with t1 > t0 ({T}), or t1 > 0; got {t_span!r}.")
    x0 = _initial_state(initial_state, L, T)
    ymax = float(profile.max_amplitude)
    if abs(x0[0]) > ymax:
        raise ValueError(
            f"initial |y| = {abs(x0[0]):g} {L} lies outside the profile's validity interval "
            f"|y| <= {ymax:g} {L}; start closer to the track centre."
        )
    eq = model.equations()
    fun = lambda t, x: eq.rhs(t, x, V)  # noqa: E731

    def leave_profile(t, x):
        return ymax - abs(x[0])

    leave_profile.terminal = True
    leave_profile.direction = -1

    def extremum(t, x):
        return x[1]

    events = [extremum] + ([leave_profile] if math.isfinite(ymax) else [])
    if t_eval is None:
        t_out = np.linspace(span[0], span[1], int(samples))
    else:
        t_out = np.asarray(t_eval, dtype=float)
    from scipy.integrate import solve_ivp  # here, not at import: scipy.integrate takes ~1 s to import

    sol = solve_ivp(fun, tuple(span), x0, method=method, rtol=rtol, atol=atol,
                    max_step=math.inf if max_step is None else float(max_step),
                    dense_output=True, events=events)
    event_time = None
    if sol.status == 1:
        termination = "left-profile"
        event_time = float(sol.t_events[1][0])
        t_out = np.concatenate([t_out[t_out < event_time], [event_time]])
        message = (f"|y| reached the profile's validity limit {ymax:g} {L} at t = {event_time:.6g} {T} "
                   "(flange region); the model ends there")
    elif sol.status == 0:
        termination = "completed"
        message = TERMINATIONS["completed"]
    else:
        termination = "failed"
        message = f"integration failed: {sol.message}"
        t_out = t_out[t_out <= sol.t[-1]]
    X = sol.sol(t_out) if t_out.size else np.zeros((4, 0))
    ext_t = np.asarray(sol.t_events[0], dtype=float)
    ext_y = np.asarray(sol.y_events[0][:, 0], dtype=float) if ext_t.size else np.zeros(0)
    units = {"t": T, "y": L, "y_dot": f"{L}/{T}", "psi": "rad", "psi_dot": f"rad/{T}"}
    return Simulation(
        t=t_out, y=X[0], y_dot=X[1], psi=X[2], psi_dot=X[3], speed=V, termination=termination,
        message=message, event_time=event_time, extremum_times=ext_t, extremum_values=ext_y,
        max_amplitude=ymax, rtol=rtol, atol=atol, model=model, units=units,
    )


def _simulation_model(params, profile, lateral_blocks, creep) -> HuntingModel:
    """The :class:`HuntingModel` of :func:`simulate` with its equations: a model as given, or
    one built around the equations of ``params, profile`` (whose checks and messages apply)."""
    if isinstance(params, HuntingModel):
        return as_hunting_model(params, profile, lateral_blocks=lateral_blocks, creep=creep,
                                what="simulate")
    if profile is None:
        raise TypeError("simulate(): `profile` is required with a WheelsetParameters (or pass a "
                        "HuntingModel).")
    eq = WheelsetEquations(params, profile, tuple(lateral_blocks), creep)
    model = HuntingModel(eq.params, eq.profile, eq.lateral_blocks, eq.creep)
    model.cached("equations", lambda: eq)  # the same equations, not built twice
    return model

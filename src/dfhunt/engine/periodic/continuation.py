"""Continuation of periodic orbits in a parameter: one driver, two predictor-corrector steps.

Families of orbits ``x' = f(x, p)`` are followed in the parameter ``p`` by the
methods of :data:`CONTINUATION_METHODS`:

``"natural"``
    Steps in ``p``; each point is corrected by Newton at fixed ``p`` from a
    secant prediction.  Cheap, but stops at a fold (where ``dp/ds = 0``).
``"pseudo-arclength"``
    Keller's method: the unknowns ``(x0, T, p)`` are corrected on the hyperplane
    orthogonal to the branch tangent, in scaled variables, so folds are passed.

A method only predicts and corrects one point; the driver (:func:`_follow`)
owns the step control shared by both: a failed correction shrinks the step by
:data:`STEP_SHRINK` until it falls below ``min_step``, a correction that
converged within :data:`FAST_CONVERGENCE_ITERATIONS` Newton iterations grows it
by :data:`STEP_GROWTH` up to ``max_step``, and the branch ends on the end of the
parameter range, on ``stop``, or after ``max_points`` orbits.  Every orbit on a
branch has its minimal period: a start orbit traversed k times is reduced
(:mod:`.minimal`), and a correction that lands on a repeated traversal (another
family, or a period-k bifurcation) counts as a failed one.

References
----------
Seydel, *Practical Bifurcation and Stability Analysis*, Springer, 3rd ed. 2010, ch. 4.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Callable, Sequence

import numpy as np

from ..._validation import check_choice, check_kwargs, check_positive
from .flow import DEFAULT_METHOD, integrate_variational, make_jacobian, make_parameter_derivative
from .minimal import reduce_to_minimal_period, traversal_count
from .orbit import OrbitBranch, PeriodicOrbit
from .phase import make_phase
from .shooting import (
    NEWTON_MAX_ITERATIONS,
    NEWTON_XTOL_FACTOR,
    NewtonResult,
    orbit_from,
    shoot_fixed,
    shooting_newton,
)

__all__ = [
    "continue_periodic_orbits",
    "CONTINUATION_METHODS",
    "DEFAULT_CONTINUATION_STEP",
    "DEFAULT_MAX_POINTS",
    "DEFAULT_MIN_STEP_FRACTION",
    "DEFAULT_MAX_STEP_FACTOR",
    "STEP_SHRINK",
    "STEP_GROWTH",
    "FAST_CONVERGENCE_ITERATIONS",
    "ARCLENGTH_MAX_ITERATIONS",
    "PARAMETER_END_RTOL",
]

#: Default first step (in ``p`` for 'natural', in the scaled arclength for 'pseudo-arclength').
DEFAULT_CONTINUATION_STEP = 0.05
#: Default largest number of orbits on a branch.
DEFAULT_MAX_POINTS = 200
#: Default ``min_step`` as a fraction of the first step (six halvings of it).
DEFAULT_MIN_STEP_FRACTION = 1.0 / 64.0
#: Default ``max_step`` as a multiple of the first step.
DEFAULT_MAX_STEP_FACTOR = 8.0
#: A correction that fails multiplies the step by this factor and is tried again.
STEP_SHRINK = 0.5
#: A correction that converged within FAST_CONVERGENCE_ITERATIONS multiplies the next step by this.
STEP_GROWTH = 1.5
#: Newton iterations at or below which a correction counts as easy (the step may grow).
FAST_CONVERGENCE_ITERATIONS = 3
#: Most Newton iterations of a pseudo-arclength correction (a slow one means: shrink the step).
ARCLENGTH_MAX_ITERATIONS = 8
#: Natural continuation has reached ``stop_parameter`` within this relative distance.
PARAMETER_END_RTOL = 1e-12
#: Why a branch that reached the end of its parameter range stopped.
_END_OF_RANGE = "reached the end of the parameter range"


@dataclasses.dataclass(frozen=True)
class _Settings:
    fun: Callable
    jacf: Callable
    dfdp: Callable
    args: tuple
    phase_index: int
    phase_condition: str
    rtol: float
    atol: float
    method: str
    max_iterations: int
    xtol: float
    contraction_stop: bool = False
    tangent_from_orbit: bool = False


def _phase_at(cfg: _Settings, orbit):
    """The phase condition for the next point: the orbit's own kind, through ``orbit``."""
    return make_phase(cfg.phase_condition, cfg.fun, cfg.jacf, cfg.phase_index,
                      orbit.initial_state, (orbit.parameter,) + cfg.args)


def _correct_at(cfg: _Settings, x, T, p, phase) -> NewtonResult:
    """Newton correction of ``(x0, T)`` at the fixed parameter ``p``."""
    res = shooting_newton(cfg.fun, cfg.jacf, x, T, (p,) + cfg.args, phase=phase, rtol=cfg.rtol,
                          atol=cfg.atol, method=cfg.method, max_iterations=cfg.max_iterations,
                          xtol=cfg.xtol, contraction_stop=cfg.contraction_stop)
    return res._replace(p=p)


def _orbit_at(cfg: _Settings, res: NewtonResult, phase) -> PeriodicOrbit:
    """The converged orbit of a correction."""
    return orbit_from(cfg.fun, cfg.jacf, res.x, res.T, (res.p,) + cfg.args, rtol=cfg.rtol,
                      atol=cfg.atol, method=cfg.method, parameter=res.p, converged=True, reason="",
                      iterations=res.iterations, residual=res.residual, phase=phase,
                      dfdp=cfg.dfdp if cfg.tangent_from_orbit else None)


def _tangent(cfg: _Settings, orbit, scales, previous=None):
    """Unit tangent of the branch (scaled variables) at a converged orbit."""
    n = orbit.initial_state.size
    x, T, p = orbit.initial_state, orbit.period, orbit.parameter
    a = (p,) + cfg.args
    flow = getattr(orbit, "_flow", None)
    if flow is not None and flow[2] is not None:  # integrated with the orbit itself
        xT, M, s = flow
    else:
        xT, M, s, _ = integrate_variational(cfg.fun, cfg.jacf, x, T, a, rtol=cfg.rtol,
                                            atol=cfg.atol, method=cfg.method, dfdp=cfg.dfdp)
    fT = np.asarray(cfg.fun(0.0, xT, *a))
    A = np.zeros((n + 1, n + 2))
    A[:n, :n] = M - np.eye(n)
    A[:n, n] = fT
    A[:n, n + 1] = s
    phase = _phase_at(cfg, orbit)
    A[n, :n] = phase.gradient(x, a)
    A[n, n + 1] = phase.parameter_derivative(x, a, cfg.dfdp)
    A = A * scales[None, :]  # derivative with respect to the scaled unknowns
    _, _, vh = np.linalg.svd(A)
    t = vh[-1]
    t /= np.linalg.norm(t)
    if previous is not None and np.dot(t, previous) < 0:
        t = -t
    return t


class _Natural:
    """Natural continuation: a step ``h`` in ``p``, secant predictor, correction at fixed ``p``."""

    failure_hint = "; a fold?"

    def __init__(self, cfg: _Settings, orbit, p0, stop_p, scales, direction):
        self.cfg, self.stop_p = cfg, stop_p
        if direction is not None:
            self.sign = math.copysign(1.0, float(np.ravel(direction)[-1]))
        else:
            self.sign = math.copysign(1.0, stop_p - p0) if stop_p is not None else 1.0
        self.previous = None  # (x0, T) and p of the orbit before the current one

    @staticmethod
    def _unknowns(orbit):
        return np.concatenate([orbit.initial_state, [orbit.period]])

    def correct(self, cur, h):
        """``(NewtonResult, phase)`` of the next point, or None when ``cur`` ends the range."""
        u = self._unknowns(cur)
        p_new = cur.parameter + self.sign * h
        if self.stop_p is not None and (p_new - self.stop_p) * self.sign > 0:
            if abs(cur.parameter - self.stop_p) <= PARAMETER_END_RTOL * max(abs(self.stop_p), 1.0):
                return None
            p_new = self.stop_p
        if self.previous is None:
            guess = u
        else:
            u_prev, p_prev = self.previous
            guess = u + (u - u_prev) * (p_new - cur.parameter) / (cur.parameter - p_prev)
        phase = _phase_at(self.cfg, cur)
        return _correct_at(self.cfg, guess[:-1], guess[-1], p_new, phase), phase

    def land(self, cur, res, phase):
        """The point to keep and whether the range ends with it (the step never overshoots)."""
        return res, False

    def accept(self, cur, new):
        self.previous = (self._unknowns(cur), cur.parameter)


class _PseudoArclength:
    """Keller's pseudo-arclength continuation in the scaled unknowns ``(x0, T, p)``."""

    failure_hint = ""

    def __init__(self, cfg: _Settings, orbit, p0, stop_p, scales, direction):
        self.cfg, self.scales = cfg, scales
        t = _tangent(cfg, orbit, scales)
        if direction is not None:
            if np.dot(t, direction) < 0:
                t = -t
        else:
            want = math.copysign(1.0, stop_p - p0) if stop_p is not None else 1.0
            if t[-1] * want < 0:
                t = -t
        self.tangent = t
        self.range = None if stop_p is None else (min(p0, stop_p), max(p0, stop_p))

    def correct(self, cur, h):
        """Predict along the tangent, correct on the hyperplane orthogonal to it."""
        cfg, t, scales = self.cfg, self.tangent, self.scales
        u = np.concatenate([cur.initial_state, [cur.period, cur.parameter]])
        pred = u + h * t * scales
        phase = _phase_at(cfg, cur)
        res = shooting_newton(
            cfg.fun, cfg.jacf, pred[:-2], pred[-2], cfg.args, phase=phase,
            rtol=cfg.rtol, atol=cfg.atol, method=cfg.method,
            max_iterations=min(cfg.max_iterations, ARCLENGTH_MAX_ITERATIONS),
            xtol=cfg.xtol, p=pred[-1], tangent=t, anchor=pred, scales=scales, dfdp=cfg.dfdp,
            contraction_stop=cfg.contraction_stop)
        return res, phase

    def land(self, cur, res, phase):
        """A point beyond the range is replaced by one exactly on its end (corrected at fixed ``p``)."""
        if self.range is None or self.range[0] <= res.p <= self.range[1]:
            return res, False
        p_end = self.range[0] if res.p < self.range[0] else self.range[1]
        u = np.concatenate([cur.initial_state, [cur.period]])
        frac = (p_end - cur.parameter) / (res.p - cur.parameter)
        guess = u + frac * (np.concatenate([res.x, [res.T]]) - u)
        end = _correct_at(self.cfg, guess[:-1], guess[-1], p_end, phase)
        return (end if end.converged else None), True

    def accept(self, cur, new):
        self.tangent = _tangent(self.cfg, new, self.scales, previous=self.tangent)


#: Registry of continuation methods: name -> predictor-corrector step used by the one driver.
CONTINUATION_METHODS: dict[str, type] = {
    "natural": _Natural,
    "pseudo-arclength": _PseudoArclength,
}


def _follow(method, cfg: _Settings, orbit, step, n_max, stop, progress, min_step, max_step):
    """The continuation loop shared by every method: step control and stopping rules."""
    orbits = [orbit]
    h = abs(step)
    while len(orbits) < n_max:
        cur = orbits[-1]
        attempt = method.correct(cur, h)
        if attempt is None:
            return orbits, _END_OF_RANGE
        res, phase = attempt
        if not res.converged:
            h *= STEP_SHRINK
            if h < min_step:
                return orbits, (f"step below min_step at parameter {cur.parameter:g} "
                                f"({res.reason}{method.failure_hint})")
            continue
        res, at_end = method.land(cur, res, phase)
        if res is not None:
            new = _orbit_at(cfg, res, phase)
            k = traversal_count(new)
            if k > 1:
                # the corrector jumped onto a k-fold traversal of an orbit of period T/k: a
                # different family, or the end of this one at a period-k bifurcation
                h *= STEP_SHRINK
                if h < min_step:
                    return orbits, (
                        f"step below min_step at parameter {cur.parameter:g} (the correction "
                        f"converged onto an orbit traversed {k} times, period {new.period / k:.6g}: "
                        f"a period-{k} bifurcation of the orbits of that period?)")
                continue
            orbits.append(new)
            if progress is not None:
                progress(len(orbits), new)
        if at_end:
            return orbits, _END_OF_RANGE
        why = stop(new) if stop is not None else None
        if why:
            return orbits, why
        method.accept(cur, new)
        if res.iterations <= FAST_CONVERGENCE_ITERATIONS:
            h = min(h * STEP_GROWTH, max_step)
    return orbits, f"reached max_points={n_max}"


def continue_periodic_orbits(fun, orbit: PeriodicOrbit, parameter: float, *, stop_parameter=None,
                             step: float = DEFAULT_CONTINUATION_STEP, method: str = "pseudo-arclength",
                             args=(), jac=None, parameter_derivative=None,
                             scales: Sequence[float] | None = None,
                             max_points: int = DEFAULT_MAX_POINTS, min_step: float | None = None,
                             max_step: float | None = None, stop=None, progress=None,
                             max_iterations: int = NEWTON_MAX_ITERATIONS, xtol=None,
                             direction=None, variational=None, switches=None,
                             contraction_stop: bool = False, tangent_from_orbit: bool = False,
                             **kwargs) -> OrbitBranch:
    """Follow a family of periodic orbits of ``x' = fun(t, x, p, *args)`` in the parameter ``p``.

    Parameters
    ----------
    fun : callable ``fun(t, x, p, *args) -> (n,)``
    orbit : PeriodicOrbit
        A converged orbit at ``p = parameter`` (its tolerances and phase index are reused).
    parameter : float
        Parameter value of ``orbit``.
    stop_parameter : float, optional
        End of the parameter range; the branch starts towards it and ends on it.
    step : float, default 0.05
        First step: in ``p`` for ``'natural'``; in the scaled arclength for
        ``'pseudo-arclength'`` (1 = one scale unit).
    method : {'natural', 'pseudo-arclength'}
    jac : callable ``jac(t, x, p, *args)``, optional
    parameter_derivative : callable ``(t, x, p, *args) -> (n,)``, optional
        ``df/dp``; central differences if omitted.
    scales : sequence of n + 2 floats, optional
        Scales of ``(x0, T, p)`` for the arclength metric; default: the orbit's
        component-wise maximum, its period and ``max(|p|, 1)``.
    max_points : int, default 200
    min_step, max_step : float, optional
        Step-size bounds (defaults ``step/64`` and ``8 step``:
        :data:`DEFAULT_MIN_STEP_FRACTION`, :data:`DEFAULT_MAX_STEP_FACTOR`).
    stop : callable ``stop(orbit) -> str or None``, optional
        Returns a reason to end the branch (e.g. amplitude out of range).
    progress : callable ``progress(count, orbit)``, optional
        Called after every new point (CLI progress reports).
    direction : array_like of n + 2 floats, optional
        Which way to go along the branch: the first tangent (in the unknowns
        ``(x0, T, p)``, scaled) has a positive dot product with it.  Default:
        towards ``stop_parameter``, else increasing ``p``.  ``'natural'`` uses
        the sign of its last entry.
    variational : callable ``variational(t, z, p, *args) -> dz/dt``, optional
        The variational equations (with the parameter sensitivity when ``z`` holds it) in one
        call, consistent with ``fun``, ``jac`` and ``parameter_derivative``
        (:func:`~dfhunt.engine.periodic.shoot_periodic_orbit`).
    switches : callable ``switches(x, p, *args) -> (m,)``, optional
        Where ``fun`` has kinks (:func:`~dfhunt.engine.periodic.shoot_periodic_orbit`).
    contraction_stop : bool, default False
        End each correction on Newton's contraction estimate instead of a confirming
        iteration (:func:`~dfhunt.engine.periodic.shooting.shooting_newton`): one integration
        fewer per orbit, the orbit within ``xtol`` all the same.
    tangent_from_orbit : bool, default False
        Integrate the parameter sensitivity with each orbit's monodromy and take the next
        tangent from that integration (one integration fewer per orbit; the sensitivity then
        also takes part in the orbit's step-size control).

    Returns
    -------
    OrbitBranch

    Examples
    --------
    >>> from dfhunt.engine.periodic import shoot_periodic_orbit
    >>> def hopf(t, x, mu, w=2.0):
    ...     r2 = x[0]**2 + x[1]**2
    ...     return np.array([(mu - r2) * x[0] - w * x[1], w * x[0] + (mu - r2) * x[1]])
    >>> o = shoot_periodic_orbit(hopf, [0.5, 0.0], np.pi, args=(0.25,))
    >>> b = continue_periodic_orbits(hopf, o, 0.25, stop_parameter=1.0, step=0.2)
    >>> round(float(b.parameters[-1]), 12), round(b.orbits[-1].max_abs(0), 8)
    (1.0, 1.0)
    """
    check_kwargs(kwargs, "continue_periodic_orbits")
    method_class = check_choice(method, CONTINUATION_METHODS, "continuation method")
    if not orbit.converged:
        raise ValueError(f"`orbit` must be converged to start a continuation; it is not ({orbit.reason}).")
    step = check_positive(step, "step")
    p0 = float(parameter)
    # a flow kept from the orbit's own integration is the tangent's only at that parameter
    kept = orbit._flow if orbit.parameter is not None and float(orbit.parameter) == p0 else None
    orbit = dataclasses.replace(orbit, parameter=p0, _flow=kept)
    jacf = make_jacobian(fun, jac, variational, switches)
    dfdp = make_parameter_derivative(fun, parameter_derivative)
    if traversal_count(orbit) > 1:
        # a start orbit traversed k times is reduced to its minimal period first
        phase = make_phase(orbit.phase_condition, fun, jacf, orbit.phase_index, orbit.initial_state,
                           (p0,) + tuple(args))
        orbit = reduce_to_minimal_period(orbit, lambda x1, T1: shoot_fixed(
            fun, jacf, x1, T1, (p0,) + tuple(args), phase=phase, rtol=orbit.rtol, atol=orbit.atol,
            method=DEFAULT_METHOD, max_iterations=max_iterations,
            xtol=NEWTON_XTOL_FACTOR * orbit.rtol if xtol is None else float(xtol), parameter=p0))
    n = orbit.initial_state.size
    if scales is None:
        sx = np.max(np.abs(orbit.states), axis=1)
        sx = np.where(sx > 0, sx, 1.0)
        scales = np.concatenate([sx, [orbit.period, max(abs(p0), 1.0)]])
    scales = np.asarray(scales, dtype=float)
    if scales.shape != (n + 2,) or not np.all(scales > 0):
        raise ValueError(f"`scales` must hold n + 2 = {n + 2} positive numbers (x0, T, p); got {scales}.")
    cfg = _Settings(fun, jacf, dfdp, tuple(args), orbit.phase_index, orbit.phase_condition,
                    orbit.rtol, orbit.atol, DEFAULT_METHOD, max_iterations,
                    NEWTON_XTOL_FACTOR * orbit.rtol if xtol is None else float(xtol),
                    bool(contraction_stop), bool(tangent_from_orbit))
    min_step = step * DEFAULT_MIN_STEP_FRACTION if min_step is None else float(min_step)
    max_step = step * DEFAULT_MAX_STEP_FACTOR if max_step is None else float(max_step)
    if direction is not None:
        direction = np.asarray(direction, dtype=float)
        if direction.shape != (n + 2,):
            raise ValueError(f"`direction` must hold n + 2 = {n + 2} numbers (x0, T, p); got {direction}.")
    stop_p = None if stop_parameter is None else float(stop_parameter)
    stepper = method_class(cfg, orbit, p0, stop_p, scales, direction)
    orbits, why = _follow(stepper, cfg, orbit, step, int(max_points), stop, progress, min_step, max_step)
    return OrbitBranch(orbits=tuple(orbits), method=method, stop_reason=why)

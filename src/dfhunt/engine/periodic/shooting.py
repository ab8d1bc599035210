"""Single shooting: a periodic orbit of unknown period as a zero of ``F(x0, T)``, by damped Newton.

For an autonomous system ``x' = f(x, *args)`` a periodic orbit is a zero of

.. math::

    F(x_0, T) = \\begin{pmatrix} \\varphi_T(x_0) - x_0 \\\\ g(x_0) \\end{pmatrix},

where ``g`` is the phase condition (:mod:`.phase`).  Newton's method needs the
Jacobian ``[[M - I, f(phi_T(x0))], [grad g(x0), 0]]``, whose block ``M`` — the
monodromy matrix — comes from the variational equations (:mod:`.flow`).  With
the parameter ``p`` as a further unknown, one linear condition on
``(x0, T, p)`` closes the system (:func:`shoot_with_free_parameter`; the
pseudo-arclength corrector of :mod:`.continuation`).
"""

from __future__ import annotations

import math
from typing import NamedTuple

import numpy as np

from ..._validation import check_kwargs, check_positive
from .flow import (
    DEFAULT_ATOL,
    DEFAULT_METHOD,
    DEFAULT_RTOL,
    IntegrationFailure,
    StateSolution,
    floquet_multipliers,
    integrate_variational,
    make_jacobian,
    make_parameter_derivative,
)
from .minimal import reduce_to_minimal_period
from .orbit import ORBIT_SAMPLES, PeriodicOrbit
from .phase import make_phase

__all__ = [
    "shoot_periodic_orbit",
    "shoot_with_free_parameter",
    "shooting_newton",
    "NewtonResult",
    "orbit_from",
    "shoot_fixed",
    "NEWTON_XTOL_FACTOR",
    "NEWTON_MAX_ITERATIONS",
    "BACKTRACK_GROWTH",
    "BACKTRACK_MAX_HALVINGS",
    "COLLAPSE_FRACTION",
    "CONTRACTION_MAX",
]

#: Newton stops when the scaled correction is below this multiple of ``rtol``.
NEWTON_XTOL_FACTOR = 100.0
#: Largest number of Newton iterations per orbit.
NEWTON_MAX_ITERATIONS = 25
#: A Newton step whose residual grows by more than this factor is halved (damping).
BACKTRACK_GROWTH = 2.0
#: Largest number of successive step halvings before Newton's method gives up.
BACKTRACK_MAX_HALVINGS = 6
#: A Newton solution whose state norm fell below this fraction of the guess is the equilibrium.
COLLAPSE_FRACTION = 1e-6
#: Largest contraction ``|delta_k| / |delta_k-1|`` for which ``contraction_stop`` trusts its
#: estimate of the remaining error (:func:`shooting_newton`).
CONTRACTION_MAX = 0.5


class NewtonResult(NamedTuple):
    """Outcome of :func:`shooting_newton` (a tuple, so it also unpacks in this order)."""

    x: np.ndarray        #: initial state (state units)
    T: float             #: period (time)
    p: float | None      #: parameter (None at fixed parameter)
    iterations: int
    residual: float      #: scaled residual of the shooting equations (1)
    converged: bool
    reason: str          #: why not converged ('' if converged)


def _scale(x, atol, rtol):
    return np.maximum(np.max(np.abs(x)), atol / rtol)


def orbit_from(fun, jacf, x0, T, args, *, rtol, atol, method, parameter, converged, reason,
                iterations, residual, phase, dfdp=None):
    """The :class:`PeriodicOrbit` through ``x0`` with period ``T``: monodromy, multipliers, samples.

    With ``dfdp`` the parameter sensitivity is integrated too and kept (``_flow``), for the next
    tangent of a continuation."""
    xT, M, s, sol = integrate_variational(fun, jacf, x0, T, args, rtol=rtol, atol=atol,
                                          method=method, dense=True, dfdp=dfdp)
    n = x0.size
    t = np.linspace(0.0, T, ORBIT_SAMPLES)
    states = sol.sol(t)[:n]
    dense = StateSolution(sol.sol, n)
    return PeriodicOrbit(
        initial_state=x0.copy(), period=float(T), monodromy=M,
        floquet_multipliers=floquet_multipliers(M), time=t, states=states,
        parameter=None if parameter is None else float(parameter), converged=converged,
        reason=reason, iterations=iterations, residual=float(residual), phase_index=phase.index,
        phase_condition=phase.name,
        rtol=rtol, atol=atol, _solution=dense, _flow=None if dfdp is None else (xT, M, s),
    )


def _newton_system(fun, jacf, x, T, p, args, *, phase, rtol, atol, method, arclength,
                   tangent, anchor, scales, dfdp):
    """Residual ``R`` and Jacobian ``A`` of the shooting equations (scaled), and the scale."""
    n = x.size
    a = ((p,) + tuple(args)) if arclength else args
    xT, M, s, _ = integrate_variational(fun, jacf, x, T, a, rtol=rtol, atol=atol,
                                        method=method, dfdp=dfdp if arclength else None)
    fT = np.asarray(fun(0.0, xT, *a), dtype=float)
    sc = _scale(x, atol, rtol)
    R = np.concatenate([(xT - x) / sc, [phase.value(x, a) / sc]])
    A = np.zeros((n + 1, n + 1))
    A[:n, :n] = M - np.eye(n)
    A[:n, n] = fT
    A[n, :n] = phase.gradient(x, a)
    if arclength:
        dfj_dp = phase.parameter_derivative(x, a, dfdp)
        A = np.hstack([A, np.concatenate([s, [dfj_dp]])[:, None]])
        A[:n + 1] /= sc
        u = np.concatenate([x, [T, p]])
        g = float(np.dot(tangent, (u - anchor) / scales))
        A = np.vstack([A, tangent / scales])
        R = np.concatenate([R, [g]])
    else:
        A[:n + 1] /= sc
    return R, A, sc


def _contraction_done(step, previous, xtol) -> bool:
    """Newton's contraction ``theta = |delta_k| / |delta_k-1|`` says the iterate just taken is
    within ``xtol`` of the solution: ``theta / (1 - theta) |delta_k| <= xtol`` with ``theta < 1/2``
    (Deuflhard's a-posteriori estimate), so the confirming iteration can be skipped."""
    if previous is None or not previous > 0:
        return False
    theta = step / previous
    return theta < CONTRACTION_MAX and theta / (1.0 - theta) * step <= xtol


def shooting_newton(fun, jacf, x, T, args, *, phase, rtol, atol, method, max_iterations, xtol,
                    p=None, tangent=None, anchor=None, scales=None, dfdp=None,
                    contraction_stop=False) -> NewtonResult:
    """Damped Newton iteration for (x0, T) at fixed args, or (x0, T, p) on an arclength hyperplane.

    With ``tangent`` (and ``anchor``, ``scales``, ``dfdp``, ``p``) the parameter is
    the last unknown and the extra row is ``(tangent / scales) . (u - anchor) = 0``
    with ``u = (x0, T, p)``.

    A step whose residual grows by more than :data:`BACKTRACK_GROWTH` (or whose
    integration fails, or whose period is <= 0) is halved, up to
    :data:`BACKTRACK_MAX_HALVINGS` times.  With ``contraction_stop`` an undamped iteration also
    ends Newton's method when its contraction estimate puts the new iterate within ``xtol``
    (:func:`_contraction_done`): one integration fewer than confirming it.

    Returns a :class:`NewtonResult` ``(x, T, p, iterations, residual, converged, reason)``.
    """
    n = x.size
    arclength = tangent is not None
    x0_norm = float(np.max(np.abs(x)))
    opts = dict(phase=phase, rtol=rtol, atol=atol, method=method, arclength=arclength,
                tangent=tangent, anchor=anchor, scales=scales, dfdp=dfdp)
    base = None  # (x, T, p, delta, residual norm) of the last accepted point
    lam = 1.0
    halvings = 0
    resid = math.inf
    step = math.inf
    previous = None  # the last undamped correction (contraction estimate)
    for it in range(1, max_iterations + 1):
        bad = None
        if not T > 0:
            bad = "the period became <= 0"
        else:
            try:
                R, A, sc = _newton_system(fun, jacf, x, T, p, args, **opts)
                if not (np.all(np.isfinite(A)) and np.all(np.isfinite(R))):
                    bad = "non-finite Newton system (the orbit diverged)"
            except IntegrationFailure as exc:
                bad = f"the trajectory could not be integrated over one period ({exc})"
        if bad is None and base is not None and np.max(np.abs(R)) > BACKTRACK_GROWTH * base[4]:
            bad = "the residual grew"
        if bad is not None:
            if base is None or halvings >= BACKTRACK_MAX_HALVINGS:
                return NewtonResult(x, T, p, it, resid, False, bad)
            halvings += 1
            lam *= 0.5
            bx, bT, bp, bd, _ = base
            x, T = bx + lam * bd[:n], bT + lam * bd[n]
            if arclength:
                p = bp + lam * bd[n + 1]
            continue
        try:
            delta = np.linalg.solve(A, -R)
        except np.linalg.LinAlgError:
            delta = np.linalg.lstsq(A, -R, rcond=None)[0]
        resid = float(np.max(np.abs(R[:n + 1])))
        base = (x, T, p, delta, float(np.max(np.abs(R))))
        undamped = lam == 1.0  # x was reached by the whole previous correction
        lam, halvings = 1.0, 0
        x = x + delta[:n]
        T = T + delta[n]
        if arclength:
            p = p + delta[n + 1]
            step = float(np.max(np.abs(delta / scales)))
        else:
            step = max(float(np.max(np.abs(delta[:n]))) / sc, abs(delta[n]) / abs(T))
        if float(np.max(np.abs(x))) < COLLAPSE_FRACTION * x0_norm:
            return NewtonResult(x, T, p, it, resid, False, "collapsed onto the equilibrium")
        if (step <= xtol or (contraction_stop and undamped and _contraction_done(step, previous, xtol))) \
                and T > 0:
            return NewtonResult(x, T, p, it, resid, True, "")
        previous = step  # applied in full (a damped retry starts from base, undamped False)
    return NewtonResult(x, T, p, max_iterations, resid, False, (
        f"Newton's method did not converge in {max_iterations} iterations "
        f"(last scaled correction {step:.2e})"))


def shoot_fixed(fun, jacf, x, T, args, *, phase, rtol, atol, method, max_iterations, xtol,
                parameter=None, contraction_stop=False) -> PeriodicOrbit:
    """Newton's method for ``(x0, T)`` at fixed ``args``, and the :class:`PeriodicOrbit` it ends on.

    ``converged`` False with a ``reason`` if Newton failed; raises ValueError when
    the last iterate cannot be integrated over one period.  No period reduction
    (see :func:`shoot_periodic_orbit`).
    """
    x, T, _, it, resid, ok, reason = shooting_newton(fun, jacf, x, T, args, phase=phase,
                                                     rtol=rtol, atol=atol, method=method,
                                                     max_iterations=max_iterations, xtol=xtol,
                                                     contraction_stop=contraction_stop)
    if not (T > 0 and np.all(np.isfinite(x))):
        raise ValueError(f"shooting failed: {reason}; start from a better guess.")
    try:
        return orbit_from(fun, jacf, x, T, args, rtol=rtol, atol=atol, method=method,
                          parameter=parameter, converged=ok, reason=reason, iterations=it,
                          residual=resid, phase=phase)
    except IntegrationFailure as exc:
        raise ValueError(
            f"shooting failed: {reason or f'the final orbit integration failed ({exc})'}; "
            "start from a better guess"
        ) from None


def shoot_periodic_orbit(fun, initial_state, period, *, args=(), jac=None, phase_index: int = 0,
                         phase_condition: str = "extremum",
                         rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
                         method: str = DEFAULT_METHOD, max_iterations: int = NEWTON_MAX_ITERATIONS,
                         xtol: float | None = None, variational=None, switches=None,
                         contraction_stop: bool = False, **kwargs) -> PeriodicOrbit:
    """A periodic orbit of ``x' = fun(t, x, *args)`` by single shooting with unknown period.

    Parameters
    ----------
    fun : callable ``fun(t, x, *args) -> (n,)``
        Autonomous right-hand side (``t`` is ignored by the mathematics).
    initial_state : array_like, shape (n,)
        Guess of a point on the orbit, ideally near an extremum of component
        ``phase_index``.
    period : float
        Guess of the period (> 0).
    args : tuple
        Extra arguments of ``fun`` and ``jac``.
    jac : callable ``jac(t, x, *args) -> (n, n)``, optional
        Jacobian ``df/dx``; central differences if omitted.
    phase_index : int, default 0
        Component ``j`` of the ``'extremum'`` phase condition ``f_j(x0) = 0``.
    phase_condition : {'extremum', 'hyperplane'}, default 'extremum'
        ``'extremum'``: ``t = 0`` at an extremum of component ``phase_index``
        (e.g. ``y_dot(0) = 0``); ``'hyperplane'``: ``x0`` on the hyperplane
        through the guess orthogonal to the flow there (linear, more robust
        from a poor guess).
    rtol, atol : float
        Integration tolerances (state units for ``atol``).
    method : str, default 'DOP853'
        :func:`scipy.integrate.solve_ivp` method.
    max_iterations : int
        Newton iterations allowed.
    xtol : float, optional
        Convergence threshold on the scaled Newton correction (default ``100 rtol``).
    variational : callable ``variational(t, z, *args) -> dz/dt``, optional
        The variational equations' right-hand side in one call, ``z = (x, Phi.ravel())``
        (and ``s`` with a free parameter; :func:`dfhunt.engine.periodic.flow.integrate_variational`),
        consistent with ``fun`` and ``jac`` (which it needs): a faster route to the same monodromy.
    switches : callable ``switches(x, *args) -> (m,)``, optional
        Smooth functions whose zeros are the kinks of a continuous, piecewise-smooth ``fun`` (a
        deadband spring's ``y^2 - b^2``): every integration stops and restarts on them
        (:func:`dfhunt.engine.periodic.flow.integrate_switching`) instead of shrinking its steps.
    contraction_stop : bool, default False
        End Newton's method on its contraction estimate instead of a confirming iteration
        (:func:`shooting_newton`; one integration fewer, the orbit within ``xtol`` all the same).

    Returns
    -------
    PeriodicOrbit
        ``converged`` False with a ``reason`` if Newton failed.  Always of minimal
        period: when Newton's method converges to a k-fold traversal (a guess at
        about ``1/k`` of the frequency), the orbit is re-shot with the period
        ``T/k`` and ``period_reduced_from`` records ``T``
        (:func:`dfhunt.engine.periodic.minimal.reduce_to_minimal_period`).

    Raises
    ------
    ValueError
        Invalid input, or the last Newton iterate cannot be integrated over one
        period; :class:`~dfhunt.engine.periodic.minimal.MinimalPeriodError` (a
        ValueError) when a repeated traversal is detected but the reduced orbit
        cannot be confirmed.

    Examples
    --------
    Hopf normal form ``r' = r (mu - r^2), theta' = omega`` with ``mu = 0.25``,
    ``omega = 2``: the orbit is ``r = 0.5``, ``T = pi``, and the non-trivial
    multiplier is ``exp(-2 mu T)``.

    >>> def hopf(t, x, mu=0.25, w=2.0):
    ...     r2 = x[0]**2 + x[1]**2
    ...     return np.array([(mu - r2) * x[0] - w * x[1], w * x[0] + (mu - r2) * x[1]])
    >>> orb = shoot_periodic_orbit(hopf, [0.6, 0.0], 3.0)
    >>> round(orb.period, 9), round(orb.max_abs(0), 9)
    (3.141592654, 0.5)
    >>> bool(abs(orb.floquet_multipliers[1] - np.exp(-0.5 * np.pi)) < 1e-9), orb.stable
    (True, True)
    """
    check_kwargs(kwargs, "shoot_periodic_orbit")
    x = np.asarray(initial_state, dtype=float).ravel().copy()
    T = check_positive(period, "period")
    n = x.size
    if not 0 <= phase_index < n:
        raise ValueError(f"`phase_index` must be in [0, {n}); got {phase_index}.")
    args = tuple(args)
    jacf = make_jacobian(fun, jac, variational, switches)
    phase = make_phase(phase_condition, fun, jacf, phase_index, x, args)
    xtol = NEWTON_XTOL_FACTOR * rtol if xtol is None else float(xtol)
    opts = dict(phase=phase, rtol=rtol, atol=atol, method=method, max_iterations=max_iterations,
                xtol=xtol, parameter=None, contraction_stop=contraction_stop)
    orbit = shoot_fixed(fun, jacf, x, T, args, **opts)
    if not orbit.converged:
        return orbit
    return reduce_to_minimal_period(orbit, lambda x1, T1: shoot_fixed(fun, jacf, x1, T1, args, **opts))


def shoot_with_free_parameter(fun, orbit: PeriodicOrbit, parameter: float, constraint, value: float,
                              *, args=(), jac=None, parameter_derivative=None,
                              max_iterations: int = NEWTON_MAX_ITERATIONS, xtol=None,
                              variational=None, switches=None, contraction_stop: bool = False,
                              **kwargs) -> PeriodicOrbit:
    """A periodic orbit of ``x' = fun(t, x, p, *args)`` with the parameter ``p`` unknown.

    The extra unknown ``p`` is fixed by one linear condition on ``u = (x0, T, p)``:
    ``constraint . u = value`` — e.g. ``constraint = e_j`` fixes ``x0[j]``, so that
    the family is parametrized by an amplitude instead of the parameter (useful
    at a fold, where ``p`` is not a good parameter).

    Parameters
    ----------
    fun : callable ``fun(t, x, p, *args) -> (n,)``
    orbit : PeriodicOrbit
        A nearby orbit: the starting guess (its tolerances and phase condition are reused).
    parameter : float
        The parameter value of ``orbit`` (the guess for ``p``).
    constraint : array_like of n + 2 floats
    value : float
    args, jac, parameter_derivative, max_iterations, xtol, variational, switches, contraction_stop
        As in :func:`dfhunt.engine.periodic.continue_periodic_orbits`.

    Returns
    -------
    PeriodicOrbit
        With ``parameter`` set; ``converged`` False with a ``reason`` if Newton failed.
        Of minimal period: a k-fold traversal is re-shot at the parameter found with
        the period ``T/k`` (``period_reduced_from``), which keeps a constraint on
        ``x0`` and ``p`` satisfied (not one on ``T``).

    Examples
    --------
    The Hopf normal form's orbit of radius 0.8 exists at ``mu = 0.64``:

    >>> def hopf(t, x, mu, w=2.0):
    ...     r2 = x[0]**2 + x[1]**2
    ...     return np.array([(mu - r2) * x[0] - w * x[1], w * x[0] + (mu - r2) * x[1]])
    >>> o = shoot_periodic_orbit(hopf, [0.5, 0.0], np.pi, args=(0.25,))
    >>> o2 = shoot_with_free_parameter(hopf, o, 0.25, [1.0, 0.0, 0.0, 0.0], 0.8)
    >>> round(o2.parameter, 10), round(o2.max_abs(0), 10)
    (0.64, 0.8)
    """
    check_kwargs(kwargs, "shoot_with_free_parameter")
    n = orbit.initial_state.size
    c = np.asarray(constraint, dtype=float).ravel()
    if c.shape != (n + 2,) or not np.any(c != 0):
        raise ValueError(
            f"`constraint` must hold n + 2 = {n + 2} numbers (x0, T, p), not all zero; got {c}."
        )
    norm = float(np.linalg.norm(c))
    c = c / norm
    jacf = make_jacobian(fun, jac, variational, switches)
    dfdp = make_parameter_derivative(fun, parameter_derivative)
    args = tuple(args)
    p0 = float(parameter)
    phase = make_phase(orbit.phase_condition, fun, jacf, orbit.phase_index, orbit.initial_state,
                       (p0,) + args)
    # shooting_newton's arclength row is (t / s) . (u - anchor) = 0; with t = c s it is
    # c . u = value, while the scales s (the orbit's size, its period, the parameter) measure convergence
    sx = np.max(np.abs(orbit.states), axis=1)
    scales = np.concatenate([np.where(sx > 0, sx, 1.0), [orbit.period, max(abs(p0), 1.0)]])
    anchor = c * (float(value) / norm)
    xtol = NEWTON_XTOL_FACTOR * orbit.rtol if xtol is None else float(xtol)
    x, T, p, it, resid, ok, reason = shooting_newton(
        fun, jacf, orbit.initial_state.copy(), orbit.period, args, phase=phase, rtol=orbit.rtol,
        atol=orbit.atol, method=DEFAULT_METHOD, max_iterations=max_iterations, xtol=xtol, p=p0,
        tangent=c * scales, anchor=anchor, scales=scales, dfdp=dfdp,
        contraction_stop=contraction_stop)
    if not (T > 0 and np.all(np.isfinite(x)) and math.isfinite(p)):
        raise ValueError(f"shooting failed: {reason}; start from a nearer orbit.")
    try:
        found = orbit_from(fun, jacf, x, T, (p,) + args, rtol=orbit.rtol, atol=orbit.atol,
                           method=DEFAULT_METHOD, parameter=p, converged=ok, reason=reason,
                           iterations=it, residual=resid, phase=phase)
    except IntegrationFailure as exc:
        raise ValueError(f"shooting failed: {reason or exc}; start from a nearer orbit") from None
    if not found.converged:
        return found
    # a repeated traversal is re-shot at the parameter found, with the period T/k
    a = (p,) + args
    fixed = dict(phase=make_phase(orbit.phase_condition, fun, jacf, orbit.phase_index,
                                  found.initial_state, a),
                 rtol=orbit.rtol, atol=orbit.atol, method=DEFAULT_METHOD,
                 max_iterations=max_iterations, xtol=xtol, parameter=p)
    return reduce_to_minimal_period(found, lambda x1, T1: shoot_fixed(fun, jacf, x1, T1, a, **fixed))

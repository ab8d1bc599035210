"""Periodic orbits of autonomous ODEs: shooting, monodromy, Floquet multipliers, continuation.

Generic machinery, knowing nothing about railways.  For an autonomous system
``x' = f(x, *args)`` a periodic orbit of unknown period ``T`` is a zero of

.. math::

    F(x_0, T) = \\begin{pmatrix} \\varphi_T(x_0) - x_0 \\\\ f_j(x_0) \\end{pmatrix},

where ``phi_T`` is the flow and the *phase condition* ``f_j(x_0) = 0`` puts
``t = 0`` at an extremum of the state component ``j`` (``phase_index``).
Newton's method needs the Jacobian ``[[M - I, f(phi_T(x0))], [grad f_j(x0), 0]]``
whose block ``M = d phi_T / d x_0`` — the *monodromy matrix* at the orbit — is
integrated together with the orbit from the variational equations
``Phi' = J(x) Phi, Phi(0) = I`` (single shooting).

The eigenvalues of ``M`` are the Floquet multipliers.  One of them is exactly 1
(the direction along the orbit); its computed distance from 1,
:attr:`PeriodicOrbit.trivial_multiplier_error`, measures the accuracy of the
monodromy matrix.  The orbit is (orbitally, asymptotically) stable when every
other multiplier lies inside the unit circle.

Families of orbits ``x' = f(x, p)`` are followed in the parameter ``p`` by the
methods of :data:`CONTINUATION_METHODS`:

``"natural"``
    Steps in ``p``; each point is corrected by Newton at fixed ``p`` from a
    secant prediction.  Cheap, but stops at a fold (where ``dp/ds = 0``).
``"pseudo-arclength"``
    Keller's method: the unknowns ``(x0, T, p)`` are corrected on the hyperplane
    orthogonal to the branch tangent, in scaled variables, so folds are passed.

References
----------
Seydel, *Practical Bifurcation and Stability Analysis*, Springer, 3rd ed. 2010,
ch. 7 (periodic orbits, shooting, Floquet multipliers) and ch. 4 (continuation).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np
from scipy.integrate import solve_ivp
from scipy.optimize import minimize_scalar

from .._validation import check_kwargs, check_positive

__all__ = [
    "PeriodicOrbit",
    "OrbitBranch",
    "shoot_periodic_orbit",
    "monodromy_matrix",
    "floquet_multipliers",
    "continue_periodic_orbits",
    "shoot_with_free_parameter",
    "CONTINUATION_METHODS",
    "PHASE_CONDITIONS",
    "DEFAULT_RTOL",
    "DEFAULT_ATOL",
]

#: Default relative tolerance of the orbit (and variational) integration.
DEFAULT_RTOL = 1e-11
#: Default absolute tolerance of the orbit (and variational) integration.
DEFAULT_ATOL = 1e-13
#: Default integration method (an explicit 8th-order Runge-Kutta).
DEFAULT_METHOD = "DOP853"
#: Newton stops when the scaled correction is below this multiple of ``rtol``.
NEWTON_XTOL_FACTOR = 100.0
#: Largest number of Newton iterations per orbit.
NEWTON_MAX_ITERATIONS = 25
#: Relative step of the central finite differences used when no Jacobian is given
#: (``eps**(1/3)``, balancing truncation and rounding errors).
FD_REL_STEP = float(np.finfo(float).eps) ** (1.0 / 3.0)
#: Tolerance floor of the variational equations when a derivative comes from finite
#: differences: their rounding noise (~ ``eps**(2/3)``) would otherwise stall the step control.
FD_VARIATIONAL_TOL = 1e-8
#: Number of samples per period kept in a :class:`PeriodicOrbit`.
ORBIT_SAMPLES = 513
#: Natural continuation has reached ``stop_parameter`` within this relative distance.
PARAMETER_END_RTOL = 1e-12
#: A Newton step whose residual grows by more than this factor is halved (damping).
BACKTRACK_GROWTH = 2.0
#: Largest number of successive step halvings before Newton's method gives up.
BACKTRACK_MAX_HALVINGS = 6
#: A Newton solution whose state norm fell below this fraction of the guess is the equilibrium.
COLLAPSE_FRACTION = 1e-6


@dataclass(frozen=True)
class PeriodicOrbit:
    """A periodic orbit found by shooting.

    Attributes
    ----------
    initial_state : ndarray, shape (n,)
        State at ``t = 0`` (satisfies the phase condition), units of the state.
    period : float
        Period ``T`` (time unit of the system).
    monodromy : ndarray, shape (n, n)
        ``d phi_T / d x0`` at the orbit (1).
    floquet_multipliers : ndarray of complex, shape (n,)
        Eigenvalues of :attr:`monodromy`; the trivial one (closest to 1) first,
        the others by decreasing modulus.
    time : ndarray, shape (ORBIT_SAMPLES,)
        Uniform samples of one period, ``0 .. T``.
    states : ndarray, shape (n, ORBIT_SAMPLES)
        The orbit at :attr:`time`.
    parameter : float or None
        Continuation parameter value (None for a fixed-parameter orbit).
    converged : bool
        Newton's method converged (``residual`` and the last correction below tolerance).
    reason : str
        Why the orbit is not converged ('' if it is).
    iterations : int
        Newton iterations used.
    residual : float
        Max-norm of ``phi_T(x0) - x0`` scaled by the state scale, and of the
        phase condition (1).
    phase_index : int
        Component ``j`` of the phase condition ``f_j(x0) = 0`` (-1 for the
        hyperplane condition).
    phase_condition : str
        ``'extremum'`` or ``'hyperplane'`` (see :func:`shoot_periodic_orbit`).
    rtol, atol : float
        Integration tolerances.
    """

    initial_state: np.ndarray
    period: float
    monodromy: np.ndarray
    floquet_multipliers: np.ndarray
    time: np.ndarray
    states: np.ndarray
    parameter: float | None
    converged: bool
    reason: str
    iterations: int
    residual: float
    phase_index: int
    phase_condition: str
    rtol: float
    atol: float
    _solution: object = field(default=None, repr=False, compare=False)

    @property
    def frequency(self) -> float:
        """Angular frequency ``2 pi / T`` (rad per time unit)."""
        return 2.0 * math.pi / self.period

    @property
    def trivial_multiplier(self) -> complex:
        """The multiplier closest to 1 (exactly 1 in exact arithmetic)."""
        return complex(self.floquet_multipliers[0])

    @property
    def trivial_multiplier_error(self) -> float:
        """``|mu_trivial - 1|``: a check on the accuracy of the monodromy matrix (1)."""
        return abs(self.trivial_multiplier - 1.0)

    @property
    def nontrivial_multipliers(self) -> np.ndarray:
        """All multipliers but the trivial one, by decreasing modulus."""
        return self.floquet_multipliers[1:]

    @property
    def max_nontrivial_modulus(self) -> float:
        """Largest modulus among the non-trivial multipliers (1)."""
        nt = self.nontrivial_multipliers
        return float(np.max(np.abs(nt))) if nt.size else 0.0

    @property
    def floquet_exponents(self) -> np.ndarray:
        """``log(mu) / T`` (1 per time unit; imaginary parts modulo ``2 pi / T``)."""
        with np.errstate(divide="ignore"):
            return np.log(self.floquet_multipliers.astype(complex)) / self.period

    @property
    def stable(self) -> bool:
        """Converged and every non-trivial multiplier strictly inside the unit circle."""
        return bool(self.converged and self.max_nontrivial_modulus < 1.0)

    def max_abs(self, component: int = 0) -> float:
        """``max_t |x_component(t)|`` over the orbit, refined on the dense output."""
        x = self.states[component]
        i = int(np.argmax(np.abs(x)))
        best = float(abs(x[i]))
        sol = self._solution
        if sol is None:
            return best
        lo = self.time[max(i - 1, 0)]
        hi = self.time[min(i + 1, len(self.time) - 1)]
        if hi <= lo:
            return best
        res = minimize_scalar(lambda t: -abs(float(sol(t)[component])), bounds=(lo, hi),
                              method="bounded", options={"xatol": 1e-14 * self.period})
        return max(best, float(-res.fun))

    def state_at(self, t) -> np.ndarray:
        """The orbit at times ``t`` (any shape; periodic extension), shape ``(n,) + t.shape``."""
        t = np.asarray(t, dtype=float)
        tt = np.mod(t, self.period)
        if self._solution is None:
            return np.stack([np.interp(tt, self.time, s) for s in self.states])
        return np.asarray(self._solution(tt.ravel())).reshape((-1,) + t.shape)


@dataclass(frozen=True)
class OrbitBranch:
    """A family of periodic orbits followed in a parameter.

    Attributes
    ----------
    orbits : tuple of PeriodicOrbit
        The converged orbits in branch order (``orbit.parameter`` set).
    method : str
        Continuation method (a key of :data:`CONTINUATION_METHODS`).
    stop_reason : str
        Why the continuation stopped.
    """

    orbits: tuple
    method: str
    stop_reason: str

    @property
    def parameters(self) -> np.ndarray:
        """Parameter value of every orbit."""
        return np.array([o.parameter for o in self.orbits], dtype=float)

    @property
    def periods(self) -> np.ndarray:
        """Period of every orbit."""
        return np.array([o.period for o in self.orbits], dtype=float)

    def __len__(self):
        return len(self.orbits)


# -- the flow and its derivatives ------------------------------------------------------------
def _fd_jacobian(fun, t, x, args):
    """Central-difference Jacobian ``d f / d x`` (n x n)."""
    n = x.size
    J = np.empty((n, n))
    for k in range(n):
        h = FD_REL_STEP * max(abs(x[k]), 1.0)
        e = np.zeros(n)
        e[k] = h
        J[:, k] = (np.asarray(fun(t, x + e, *args)) - np.asarray(fun(t, x - e, *args))) / (2 * h)
    return J


class _Derivative:
    """A derivative callable, remembering whether it is a finite-difference approximation."""

    def __init__(self, func, finite_difference):
        self._func = func
        self.finite_difference = finite_difference

    def __call__(self, t, x, *args):
        return self._func(t, x, *args)


def _make_jac(fun, jac):
    if jac is None:
        return _Derivative(lambda t, x, *args: _fd_jacobian(fun, t, x, args), True)
    return _Derivative(lambda t, x, *args: np.asarray(jac(t, x, *args), dtype=float), False)


def _make_dfdp(fun, dfdp):
    if dfdp is None:
        return _Derivative(lambda t, x, *args: _fd_parameter_derivative(fun, t, x, args), True)
    return _Derivative(lambda t, x, *args: np.asarray(dfdp(t, x, *args), dtype=float), False)


def _fd_parameter_derivative(fun, t, x, args):
    p = float(args[0])
    h = FD_REL_STEP * max(abs(p), 1.0)
    fp = np.asarray(fun(t, x, p + h, *args[1:]))
    fm = np.asarray(fun(t, x, p - h, *args[1:]))
    return (fp - fm) / (2 * h)


def _integrate_variational(fun, jacf, x0, T, args, *, rtol, atol, method, dfdp=None,
                           dense=False, max_step=math.inf):
    """Integrate x, Phi (and the parameter sensitivity s if ``dfdp``) over [0, T]."""
    n = x0.size
    with_p = dfdp is not None

    def rhs(t, z):
        x = z[:n]
        J = jacf(t, x, *args)
        out = np.empty_like(z)
        out[:n] = fun(t, x, *args)
        Phi = z[n:n + n * n].reshape(n, n)
        out[n:n + n * n] = (J @ Phi).ravel()
        if with_p:
            out[n + n * n:] = J @ z[n + n * n:] + dfdp(t, x, *args)
        return out

    z0 = np.concatenate([x0, np.eye(n).ravel(), np.zeros(n) if with_p else np.zeros(0)])
    # Tolerances: the orbit states at (rtol, atol); Phi and s (O(1) per unit seed) at rtol, or at
    # the finite-difference noise floor when a derivative is approximated.
    fd = getattr(jacf, "finite_difference", True) or (
        with_p and getattr(dfdp, "finite_difference", True))
    var_tol = max(rtol, FD_VARIATIONAL_TOL) if fd else rtol
    atol_vec = np.concatenate([np.broadcast_to(np.asarray(atol, dtype=float), (n,)),
                               np.full(z0.size - n, var_tol)])
    rtol_vec = np.concatenate([np.full(n, rtol), np.full(z0.size - n, var_tol)])
    sol = solve_ivp(rhs, (0.0, T), z0, method=method, rtol=rtol_vec, atol=atol_vec,
                    dense_output=dense, max_step=max_step)
    if sol.status != 0:
        raise _IntegrationFailure(sol.message)
    zT = sol.y[:, -1]
    xT = zT[:n]
    M = zT[n:n + n * n].reshape(n, n)
    s = zT[n + n * n:] if with_p else None
    return xT, M, s, sol


class _IntegrationFailure(RuntimeError):
    pass


def monodromy_matrix(fun, x0, period, *, args=(), jac=None, rtol=DEFAULT_RTOL, atol=DEFAULT_ATOL,
                     method=DEFAULT_METHOD):
    """Flow ``phi_T(x0)`` and its derivative ``d phi_T / d x0`` by the variational equations.

    Parameters
    ----------
    fun : callable ``fun(t, x, *args) -> (n,)``
    x0 : array_like, shape (n,)
    period : float
        Integration time ``T`` (> 0).
    args : tuple
        Extra arguments of ``fun`` and ``jac``.
    jac : callable ``jac(t, x, *args) -> (n, n)``, optional
        Jacobian of ``fun``; central differences if omitted.
    rtol, atol : float
        Tolerances of :func:`scipy.integrate.solve_ivp`.
    method : str
        ``solve_ivp`` method.

    Returns
    -------
    xT : ndarray, shape (n,)
    M : ndarray, shape (n, n)

    Examples
    --------
    >>> xT, M = monodromy_matrix(lambda t, x: -x, [1.0], 1.0)
    >>> round(float(M[0, 0]), 9), round(float(xT[0]), 9)
    (0.367879441, 0.367879441)
    """
    x0 = np.asarray(x0, dtype=float).ravel()
    T = check_positive(period, "period")
    xT, M, _, _ = _integrate_variational(fun, _make_jac(fun, jac), x0, T, tuple(args),
                                         rtol=rtol, atol=atol, method=method)
    return xT, M


def floquet_multipliers(monodromy) -> np.ndarray:
    """Eigenvalues of a monodromy matrix, the one closest to 1 first, then by decreasing modulus.

    >>> mu = floquet_multipliers(np.diag([0.5, 1.0, -2.0]))
    >>> [complex(m) for m in mu]
    [(1+0j), (-2+0j), (0.5+0j)]
    """
    mu = np.linalg.eigvals(np.asarray(monodromy, dtype=float)).astype(complex)
    i = int(np.argmin(np.abs(mu - 1.0)))
    rest = np.delete(mu, i)
    rest = rest[np.argsort(-np.abs(rest), kind="stable")]
    return np.concatenate([[mu[i]], rest])


# -- Newton's method -----------------------------------------------------------------------
def _scale(x, atol, rtol):
    return np.maximum(np.max(np.abs(x)), atol / rtol)


def _orbit_from(fun, jacf, x0, T, args, *, rtol, atol, method, parameter, converged, reason,
                iterations, residual, phase):
    xT, M, _, sol = _integrate_variational(fun, jacf, x0, T, args, rtol=rtol, atol=atol,
                                           method=method, dense=True)
    n = x0.size
    t = np.linspace(0.0, T, ORBIT_SAMPLES)
    states = sol.sol(t)[:n]
    dense = _StateSolution(sol.sol, n)
    return PeriodicOrbit(
        initial_state=x0.copy(), period=float(T), monodromy=M,
        floquet_multipliers=floquet_multipliers(M), time=t, states=states,
        parameter=None if parameter is None else float(parameter), converged=converged,
        reason=reason, iterations=iterations, residual=float(residual), phase_index=phase.index,
        phase_condition=phase.name,
        rtol=rtol, atol=atol, _solution=dense,
    )


class _StateSolution:
    """The state part of a variational dense output."""

    def __init__(self, sol, n):
        self._sol = sol
        self._n = n

    def __call__(self, t):
        return self._sol(t)[:self._n]


class _ExtremumPhase:
    """Phase condition ``f_j(x0) = 0``: ``t = 0`` at an extremum of component ``j``."""

    name = "extremum"

    def __init__(self, fun, jacf, index):
        self.fun, self.jacf, self.index = fun, jacf, index

    def value(self, x, a):
        return float(np.asarray(self.fun(0.0, x, *a))[self.index])

    def gradient(self, x, a):
        return self.jacf(0.0, x, *a)[self.index]

    def parameter_derivative(self, x, a, dfdp):
        return float(dfdp(0.0, x, *a)[self.index])


class _HyperplanePhase:
    """Phase condition ``n . (x0 - x_ref) = 0`` with ``n = f(x_ref)``: a Poincare section
    through the first guess, orthogonal to the flow there (linear, hence robust)."""

    name = "hyperplane"

    def __init__(self, fun, x_ref, args):
        f = np.asarray(fun(0.0, x_ref, *args), dtype=float)
        norm = np.linalg.norm(f)
        if not norm > 0:
            raise ValueError(
                "the hyperplane phase condition needs f(initial_state) != 0; the guess is an "
                "equilibrium. Start from a point on (or near) the orbit."
            )
        self.normal = f / norm
        self.x_ref = np.array(x_ref, dtype=float)
        self.index = -1

    def value(self, x, a):
        return float(self.normal @ (x - self.x_ref))

    def gradient(self, x, a):
        return self.normal

    def parameter_derivative(self, x, a, dfdp):
        return 0.0


#: Registry of phase conditions: name -> factory ``(fun, jac, index, x_ref, args) -> condition``.
PHASE_CONDITIONS = {
    "extremum": lambda fun, jacf, index, x_ref, args: _ExtremumPhase(fun, jacf, index),
    "hyperplane": lambda fun, jacf, index, x_ref, args: _HyperplanePhase(fun, x_ref, args),
}


def _make_phase(kind, fun, jacf, index, x_ref, args):
    try:
        factory = PHASE_CONDITIONS[kind]
    except KeyError:
        raise ValueError(
            f"`phase_condition` must be one of {', '.join(PHASE_CONDITIONS)}; got {kind!r}."
        ) from None
    return factory(fun, jacf, index, x_ref, args)


def _newton_system(fun, jacf, x, T, p, args, *, phase, rtol, atol, method, arclength,
                   tangent, anchor, scales, dfdp):
    """Residual ``R`` and Jacobian ``A`` of the shooting equations (scaled), and the scale."""
    n = x.size
    a = ((p,) + tuple(args)) if arclength else args
    xT, M, s, _ = _integrate_variational(fun, jacf, x, T, a, rtol=rtol, atol=atol,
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


def _newton(fun, jacf, x, T, args, *, phase, rtol, atol, method, max_iterations, xtol,
            p=None, tangent=None, anchor=None, scales=None, dfdp=None):
    """Damped Newton iteration for (x0, T) at fixed args, or (x0, T, p) on an arclength hyperplane.

    A step whose residual grows by more than :data:`BACKTRACK_GROWTH` (or whose
    integration fails, or whose period is <= 0) is halved, up to
    :data:`BACKTRACK_MAX_HALVINGS` times.

    Returns ``(x, T, p, iterations, residual, converged, reason)``.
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
    for it in range(1, max_iterations + 1):
        bad = None
        if not T > 0:
            bad = "the period became <= 0"
        else:
            try:
                R, A, sc = _newton_system(fun, jacf, x, T, p, args, **opts)
                if not (np.all(np.isfinite(A)) and np.all(np.isfinite(R))):
                    bad = "non-finite Newton system (the orbit diverged)"
            except _IntegrationFailure as exc:
                bad = f"the trajectory could not be integrated over one period ({exc})"
        if bad is None and base is not None and np.max(np.abs(R)) > BACKTRACK_GROWTH * base[4]:
            bad = "the residual grew"
        if bad is not None:
            if base is None or halvings >= BACKTRACK_MAX_HALVINGS:
                return x, T, p, it, resid, False, bad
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
        lam, halvings = 1.0, 0
        x = x + delta[:n]
        T = T + delta[n]
        if arclength:
            p = p + delta[n + 1]
            step = float(np.max(np.abs(delta / scales)))
        else:
            step = max(float(np.max(np.abs(delta[:n]))) / sc, abs(delta[n]) / abs(T))
        if float(np.max(np.abs(x))) < COLLAPSE_FRACTION * x0_norm:
            return x, T, p, it, resid, False, "collapsed onto the equilibrium"
        if step <= xtol and T > 0:
            return x, T, p, it, resid, True, ""
    return x, T, p, max_iterations, resid, False, (
        f"Newton's method did not converge in {max_iterations} iterations "
        f"(last scaled correction {step:.2e})")


def shoot_periodic_orbit(fun, initial_state, period, *, args=(), jac=None, phase_index: int = 0,
                         phase_condition: str = "extremum",
                         rtol: float = DEFAULT_RTOL, atol: float = DEFAULT_ATOL,
                         method: str = DEFAULT_METHOD, max_iterations: int = NEWTON_MAX_ITERATIONS,
                         xtol: float | None = None, **kwargs) -> PeriodicOrbit:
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

    Returns
    -------
    PeriodicOrbit
        ``converged`` False with a ``reason`` if Newton failed.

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
    jacf = _make_jac(fun, jac)
    phase = _make_phase(phase_condition, fun, jacf, phase_index, x, args)
    xtol = NEWTON_XTOL_FACTOR * rtol if xtol is None else float(xtol)
    x, T, _, it, resid, ok, reason = _newton(fun, jacf, x, T, args, phase=phase,
                                             rtol=rtol, atol=atol, method=method,
                                             max_iterations=max_iterations, xtol=xtol)
    if not (T > 0 and np.all(np.isfinite(x))):
        raise ValueError(f"shooting failed: {reason}; start from a better guess.")
    try:
        return _orbit_from(fun, jacf, x, T, args, rtol=rtol, atol=atol, method=method,
                           parameter=None, converged=ok, reason=reason, iterations=it,
                           residual=resid, phase=phase)
    except _IntegrationFailure as exc:
        raise ValueError(
            f"shooting failed: {reason or f'the final orbit integration failed ({exc})'}; "
            "start from a better guess"
        ) from None


# -- continuation ------------------------------------------------------------------------------
@dataclass(frozen=True)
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


def _phase_at(cfg: _Settings, orbit):
    """The phase condition for the next point: the orbit's own kind, through ``orbit``."""
    return _make_phase(cfg.phase_condition, cfg.fun, cfg.jacf, cfg.phase_index,
                       orbit.initial_state, (orbit.parameter,) + cfg.args)


def _correct_at(cfg: _Settings, x, T, p, phase):
    a = (p,) + cfg.args
    x, T, _, it, resid, ok, reason = _newton(cfg.fun, cfg.jacf, x, T, a, phase=phase,
                                             rtol=cfg.rtol, atol=cfg.atol, method=cfg.method,
                                             max_iterations=cfg.max_iterations, xtol=cfg.xtol)
    return x, T, p, it, resid, ok, reason


def _natural(cfg: _Settings, orbit, p0, step, stop_p, scales, n_max, stop, progress, min_step,
             max_step, direction=None):
    orbits = [orbit]
    if direction is not None:
        direction = math.copysign(1.0, float(np.ravel(direction)[-1]))
    else:
        direction = math.copysign(1.0, stop_p - p0) if stop_p is not None else 1.0
    h = abs(step)
    prev = None
    while len(orbits) < n_max:
        cur = orbits[-1]
        u = np.concatenate([cur.initial_state, [cur.period]])
        p_new = cur.parameter + direction * h
        if stop_p is not None and (p_new - stop_p) * direction > 0:
            if abs(cur.parameter - stop_p) <= PARAMETER_END_RTOL * max(abs(stop_p), 1.0):
                return orbits, "reached the end of the parameter range"
            p_new = stop_p
        guess = u if prev is None else u + (u - prev[0]) * (p_new - cur.parameter) / (cur.parameter - prev[1])
        phase = _phase_at(cfg, cur)
        x, T, p, it, resid, ok, reason = _correct_at(cfg, guess[:-1], guess[-1], p_new, phase)
        if not ok:
            h *= 0.5
            if h < min_step:
                return orbits, f"step below min_step at parameter {cur.parameter:g} ({reason}; a fold?)"
            continue
        new = _orbit_from(cfg.fun, cfg.jacf, x, T, (p,) + cfg.args, rtol=cfg.rtol, atol=cfg.atol,
                          method=cfg.method, parameter=p, converged=True, reason="", iterations=it,
                          residual=resid, phase=phase)
        prev = (u, cur.parameter)
        orbits.append(new)
        if progress is not None:
            progress(len(orbits), new)
        why = stop(new) if stop is not None else None
        if why:
            return orbits, why
        if it <= 3:
            h = min(h * 1.5, max_step)
    return orbits, f"reached max_points={n_max}"


def _tangent(cfg: _Settings, orbit, scales, previous=None):
    """Unit tangent of the branch (scaled variables) at a converged orbit."""
    n = orbit.initial_state.size
    x, T, p = orbit.initial_state, orbit.period, orbit.parameter
    a = (p,) + cfg.args
    xT, M, s, _ = _integrate_variational(cfg.fun, cfg.jacf, x, T, a, rtol=cfg.rtol, atol=cfg.atol,
                                         method=cfg.method, dfdp=cfg.dfdp)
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


def _pseudo_arclength(cfg: _Settings, orbit, p0, step, stop_p, scales, n_max, stop, progress,
                      min_step, max_step, direction=None):
    orbits = [orbit]
    t = _tangent(cfg, orbit, scales)
    if direction is not None:
        if np.dot(t, direction) < 0:
            t = -t
    else:
        want = (math.copysign(1.0, stop_p - p0) if stop_p is not None else 1.0)
        if t[-1] * want < 0:
            t = -t
    h = abs(step)
    lo_hi = None if stop_p is None else (min(p0, stop_p), max(p0, stop_p))
    while len(orbits) < n_max:
        cur = orbits[-1]
        u = np.concatenate([cur.initial_state, [cur.period, cur.parameter]])
        pred = u + h * t * scales
        phase = _phase_at(cfg, cur)
        x, T, p, it, resid, ok, reason = _newton(
            cfg.fun, cfg.jacf, pred[:-2], pred[-2], cfg.args, phase=phase,
            rtol=cfg.rtol, atol=cfg.atol, method=cfg.method, max_iterations=min(cfg.max_iterations, 8),
            xtol=cfg.xtol, p=pred[-1], tangent=t, anchor=pred, scales=scales, dfdp=cfg.dfdp)
        if not ok:
            h *= 0.5
            if h < min_step:
                return orbits, f"step below min_step at parameter {cur.parameter:g} ({reason})"
            continue
        if lo_hi is not None and not (lo_hi[0] <= p <= lo_hi[1]):
            # Land exactly on the end of the range with a fixed-parameter correction.
            p_end = lo_hi[0] if p < lo_hi[0] else lo_hi[1]
            frac = (p_end - cur.parameter) / (p - cur.parameter)
            guess = u[:-1] + frac * (np.concatenate([x, [T]]) - u[:-1])
            x2, T2, _, it2, resid2, ok2, _ = _correct_at(cfg, guess[:-1], guess[-1], p_end, phase)
            if ok2:
                new = _orbit_from(cfg.fun, cfg.jacf, x2, T2, (p_end,) + cfg.args, rtol=cfg.rtol,
                                  atol=cfg.atol, method=cfg.method, parameter=p_end, converged=True,
                                  reason="", iterations=it2, residual=resid2, phase=phase)
                orbits.append(new)
                if progress is not None:
                    progress(len(orbits), new)
            return orbits, "reached the end of the parameter range"
        new = _orbit_from(cfg.fun, cfg.jacf, x, T, (p,) + cfg.args, rtol=cfg.rtol, atol=cfg.atol,
                          method=cfg.method, parameter=p, converged=True, reason="", iterations=it,
                          residual=resid, phase=phase)
        orbits.append(new)
        if progress is not None:
            progress(len(orbits), new)
        why = stop(new) if stop is not None else None
        if why:
            return orbits, why
        t = _tangent(cfg, new, scales, previous=t)
        if it <= 3:
            h = min(h * 1.5, max_step)
    return orbits, f"reached max_points={n_max}"


#: Registry of continuation methods: name -> driver.
CONTINUATION_METHODS: dict[str, Callable] = {
    "natural": _natural,
    "pseudo-arclength": _pseudo_arclength,
}


def continue_periodic_orbits(fun, orbit: PeriodicOrbit, parameter: float, *, stop_parameter=None,
                             step: float = 0.05, method: str = "pseudo-arclength", args=(),
                             jac=None, parameter_derivative=None, scales: Sequence[float] | None = None,
                             max_points: int = 200, min_step: float | None = None,
                             max_step: float | None = None, stop=None, progress=None,
                             max_iterations: int = NEWTON_MAX_ITERATIONS, xtol=None,
                             direction=None, **kwargs) -> OrbitBranch:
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
    max_points : int
    min_step, max_step : float, optional
        Step-size bounds (defaults ``step/64`` and ``8 step``).
    stop : callable ``stop(orbit) -> str or None``, optional
        Returns a reason to end the branch (e.g. amplitude out of range).
    progress : callable ``progress(count, orbit)``, optional
        Called after every new point (CLI progress reports).
    direction : array_like of n + 2 floats, optional
        Which way to go along the branch: the first tangent (in the unknowns
        ``(x0, T, p)``, scaled) has a positive dot product with it.  Default:
        towards ``stop_parameter``, else increasing ``p``.  ``'natural'`` uses
        the sign of its last entry.

    Returns
    -------
    OrbitBranch

    Examples
    --------
    >>> def hopf(t, x, mu, w=2.0):
    ...     r2 = x[0]**2 + x[1]**2
    ...     return np.array([(mu - r2) * x[0] - w * x[1], w * x[0] + (mu - r2) * x[1]])
    >>> o = shoot_periodic_orbit(hopf, [0.5, 0.0], np.pi, args=(0.25,))
    >>> b = continue_periodic_orbits(hopf, o, 0.25, stop_parameter=1.0, step=0.2)
    >>> round(float(b.parameters[-1]), 12), round(b.orbits[-1].max_abs(0), 8)
    (1.0, 1.0)
    """
    check_kwargs(kwargs, "continue_periodic_orbits")
    try:
        driver = CONTINUATION_METHODS[method]
    except KeyError:
        raise ValueError(
            f"unknown continuation method {method!r}; available: {', '.join(CONTINUATION_METHODS)}"
        ) from None
    if not orbit.converged:
        raise ValueError(f"`orbit` must be converged to start a continuation; it is not ({orbit.reason}).")
    step = check_positive(step, "step")
    p0 = float(parameter)
    orbit = PeriodicOrbit(**{**{f: getattr(orbit, f) for f in orbit.__dataclass_fields__},
                             "parameter": p0})
    n = orbit.initial_state.size
    if scales is None:
        sx = np.max(np.abs(orbit.states), axis=1)
        sx = np.where(sx > 0, sx, 1.0)
        scales = np.concatenate([sx, [orbit.period, max(abs(p0), 1.0)]])
    scales = np.asarray(scales, dtype=float)
    if scales.shape != (n + 2,) or not np.all(scales > 0):
        raise ValueError(f"`scales` must hold n + 2 = {n + 2} positive numbers (x0, T, p); got {scales}.")
    jacf = _make_jac(fun, jac)
    dfdp = _make_dfdp(fun, parameter_derivative)
    cfg = _Settings(fun, jacf, dfdp, tuple(args), orbit.phase_index, orbit.phase_condition,
                    orbit.rtol, orbit.atol,
                    DEFAULT_METHOD, max_iterations,
                    NEWTON_XTOL_FACTOR * orbit.rtol if xtol is None else float(xtol))
    min_step = step / 64 if min_step is None else float(min_step)
    max_step = step * 8 if max_step is None else float(max_step)
    if direction is not None:
        direction = np.asarray(direction, dtype=float)
        if direction.shape != (n + 2,):
            raise ValueError(f"`direction` must hold n + 2 = {n + 2} numbers (x0, T, p); got {direction}.")
    orbits, why = driver(cfg, orbit, p0, step, None if stop_parameter is None else float(stop_parameter),
                         scales, int(max_points), stop, progress, min_step, max_step, direction)
    return OrbitBranch(orbits=tuple(orbits), method=method, stop_reason=why)


def shoot_with_free_parameter(fun, orbit: PeriodicOrbit, parameter: float, constraint, value: float,
                              *, args=(), jac=None, parameter_derivative=None,
                              max_iterations: int = NEWTON_MAX_ITERATIONS, xtol=None,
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
    args, jac, parameter_derivative, max_iterations, xtol
        As in :func:`continue_periodic_orbits`.

    Returns
    -------
    PeriodicOrbit
        With ``parameter`` set; ``converged`` False with a ``reason`` if Newton failed.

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
    jacf = _make_jac(fun, jac)
    dfdp = _make_dfdp(fun, parameter_derivative)
    args = tuple(args)
    p0 = float(parameter)
    phase = _make_phase(orbit.phase_condition, fun, jacf, orbit.phase_index, orbit.initial_state,
                        (p0,) + args)
    # _newton's arclength row is  (t / s) . (u - anchor) = 0; with t = c s it is c . u = value,
    # while the scales s (the orbit's size, its period, the parameter) measure convergence
    sx = np.max(np.abs(orbit.states), axis=1)
    scales = np.concatenate([np.where(sx > 0, sx, 1.0), [orbit.period, max(abs(p0), 1.0)]])
    anchor = c * (float(value) / norm)
    xtol = NEWTON_XTOL_FACTOR * orbit.rtol if xtol is None else float(xtol)
    x, T, p, it, resid, ok, reason = _newton(
        fun, jacf, orbit.initial_state.copy(), orbit.period, args, phase=phase, rtol=orbit.rtol,
        atol=orbit.atol, method=DEFAULT_METHOD, max_iterations=max_iterations, xtol=xtol, p=p0,
        tangent=c * scales, anchor=anchor, scales=scales, dfdp=dfdp)
    if not (T > 0 and np.all(np.isfinite(x)) and math.isfinite(p)):
        raise ValueError(f"shooting failed: {reason}; start from a nearer orbit.")
    try:
        return _orbit_from(fun, jacf, x, T, (p,) + args, rtol=orbit.rtol, atol=orbit.atol,
                           method=DEFAULT_METHOD, parameter=p, converged=ok, reason=reason,
                           iterations=it, residual=resid, phase=phase)
    except _IntegrationFailure as exc:
        raise ValueError(f"shooting failed: {reason or exc}; start from a nearer orbit") from None

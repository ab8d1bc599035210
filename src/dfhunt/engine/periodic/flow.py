"""The flow of ``x' = f(x, *args)`` and its derivatives: variational equations, monodromy, Floquet multipliers.

``phi_T(x0)`` and ``M = d phi_T / d x0`` are integrated together from the
variational equations ``Phi' = J(x) Phi, Phi(0) = I`` (and, for continuation,
the parameter sensitivity ``s' = J s + df/dp``).  When no Jacobian (or
``df/dp``) is given, central differences of relative step
:data:`VECTOR_FIELD_FD_REL_STEP` replace it, and the variational tolerance is
floored at :data:`FD_VARIATIONAL_TOL`.
"""

from __future__ import annotations

import math

import numpy as np

from ..._validation import check_positive

__all__ = [
    "monodromy_matrix",
    "floquet_multipliers",
    "integrate_variational",
    "integrate_switching",
    "make_jacobian",
    "make_parameter_derivative",
    "IntegrationFailure",
    "StateSolution",
    "DEFAULT_RTOL",
    "DEFAULT_ATOL",
    "DEFAULT_METHOD",
    "VECTOR_FIELD_FD_REL_STEP",
    "FD_VARIATIONAL_TOL",
]

#: Default relative tolerance of the orbit (and variational) integration.
DEFAULT_RTOL = 1e-11
#: Default absolute tolerance of the orbit (and variational) integration.
DEFAULT_ATOL = 1e-13
#: Default integration method (an explicit 8th-order Runge-Kutta).
DEFAULT_METHOD = "DOP853"
#: Relative step of the central finite differences of the vector field (its Jacobian ``df/dx``
#: and ``df/dp``) used when no derivative is given (``eps**(1/3)``, balancing truncation and
#: rounding errors).
VECTOR_FIELD_FD_REL_STEP = float(np.finfo(float).eps) ** (1.0 / 3.0)
#: Tolerance floor of the variational equations when a derivative comes from finite
#: differences: their rounding noise (~ ``eps**(2/3)``) would otherwise stall the step control.
FD_VARIATIONAL_TOL = 1e-8


def _fd_jacobian(fun, t, x, args):
    """Central-difference Jacobian ``d f / d x`` (n x n)."""
    n = x.size
    J = np.empty((n, n))
    for k in range(n):
        h = VECTOR_FIELD_FD_REL_STEP * max(abs(x[k]), 1.0)
        e = np.zeros(n)
        e[k] = h
        J[:, k] = (np.asarray(fun(t, x + e, *args)) - np.asarray(fun(t, x - e, *args))) / (2 * h)
    return J


class _Derivative:
    """A derivative callable, remembering whether it is a finite-difference approximation
    (and, for a Jacobian, the system's fused variational right-hand side, if it has one)."""

    def __init__(self, func, finite_difference, variational=None, switches=None):
        self._func = func
        self.finite_difference = finite_difference
        self.variational = variational
        self.switches = switches

    def __call__(self, t, x, *args):
        return self._func(t, x, *args)


def make_jacobian(fun, jac, variational=None, switches=None):
    """``jac`` as a derivative callable ``(t, x, *args) -> (n, n)``; central differences if None.

    ``variational``, optional: ``variational(t, z, *args) -> dz/dt``, the right-hand side of the
    variational equations in one call (layout of :func:`integrate_variational`), consistent with
    ``fun``, ``jac`` and the parameter derivative; it needs ``jac``.  ``switches``, optional:
    ``switches(x, *args) -> (m,)``, the switching functions of :func:`integrate_switching` (where
    ``fun`` has kinks); the integrations of the orbit then stop and restart on them.
    """
    if jac is None:
        if variational is not None:
            raise ValueError("`variational` needs the Jacobian `jac` it is consistent with.")
        return _Derivative(lambda t, x, *args: _fd_jacobian(fun, t, x, args), True,
                           switches=switches)
    return _Derivative(lambda t, x, *args: np.asarray(jac(t, x, *args), dtype=float), False,
                       variational, switches)


def make_parameter_derivative(fun, dfdp):
    """``dfdp`` as a derivative callable ``(t, x, p, *args) -> (n,)``; central differences in ``p`` if None."""
    if dfdp is None:
        return _Derivative(lambda t, x, *args: _fd_parameter_derivative(fun, t, x, args), True)
    return _Derivative(lambda t, x, *args: np.asarray(dfdp(t, x, *args), dtype=float), False)


def _fd_parameter_derivative(fun, t, x, args):
    p = float(args[0])
    h = VECTOR_FIELD_FD_REL_STEP * max(abs(p), 1.0)
    fp = np.asarray(fun(t, x, p + h, *args[1:]))
    fm = np.asarray(fun(t, x, p - h, *args[1:]))
    return (fp - fm) / (2 * h)


def integrate_variational(fun, jacf, x0, T, args, *, rtol, atol, method, dfdp=None,
                          dense=False, max_step=math.inf):
    """Integrate x, Phi (and the parameter sensitivity s if ``dfdp``) over [0, T].

    The integrated vector is ``z = (x, Phi.ravel(), s)`` (``Phi`` row by row); when ``jacf``
    carries the system's fused ``variational`` right-hand side (:func:`make_jacobian`) it
    gives ``dz/dt`` in one call, else ``fun``, ``jacf`` and ``dfdp`` are called in turn.

    Returns ``(xT, M, s, sol)``: the state at ``T``, the monodromy matrix, the sensitivity
    (None without ``dfdp``) and :func:`scipy.integrate.solve_ivp`'s solution; raises
    :class:`IntegrationFailure` when the integration fails.
    """
    n = x0.size
    with_p = dfdp is not None
    fused = getattr(jacf, "variational", None)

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

    if fused is not None:
        rhs = lambda t, z: fused(t, z, *args)  # noqa: E731
    z0 = np.concatenate([x0, np.eye(n).ravel(), np.zeros(n) if with_p else np.zeros(0)])
    # Tolerances: the orbit states at (rtol, atol); Phi and s (O(1) per unit seed) at rtol, or at
    # the finite-difference noise floor when a derivative is approximated.
    fd = getattr(jacf, "finite_difference", True) or (
        with_p and getattr(dfdp, "finite_difference", True))
    var_tol = max(rtol, FD_VARIATIONAL_TOL) if fd else rtol
    atol_vec = np.concatenate([np.broadcast_to(np.asarray(atol, dtype=float), (n,)),
                               np.full(z0.size - n, var_tol)])
    rtol_vec = np.concatenate([np.full(n, rtol), np.full(z0.size - n, var_tol)])
    from scipy.integrate import solve_ivp  # here, not at import: scipy.integrate takes ~1 s to import

    switches = getattr(jacf, "switches", None)
    if switches is not None:
        sol = integrate_switching(rhs, z0, T, lambda z: switches(z[:n], *args), method=method,
                                  rtol=rtol_vec, atol=atol_vec, dense=dense, max_step=max_step,
                                  lock=getattr(switches, "lock", None))
    else:
        sol = solve_ivp(rhs, (0.0, T), z0, method=method, rtol=rtol_vec, atol=atol_vec,
                        dense_output=dense, max_step=max_step)
    if sol.status != 0:
        raise IntegrationFailure(sol.message)
    zT = sol.y[:, -1]
    xT = zT[:n]
    M = zT[n:n + n * n].reshape(n, n)
    s = zT[n + n * n:] if with_p else None
    return xT, M, s, sol


class _PiecewiseSolution:
    """What :func:`integrate_switching` returns: the attributes of ``solve_ivp``'s result it uses."""

    def __init__(self, t, y, sol, nfev, status, message, switch_times):
        self.t, self.y, self.sol, self.nfev = t, y, sol, nfev
        self.status, self.message, self.switch_times = status, message, switch_times


def _first_crossing(solver, g_of, k_list):
    """The earliest root in the last step of the switching functions ``k_list`` (Brent on the
    step's dense output), and that switch."""
    from scipy.optimize import brentq

    dense = solver.dense_output()
    a, b = solver.t_old, solver.t
    tol = 4.0 * np.finfo(float).eps * max(abs(a), abs(b), 1.0)
    ga, gb = g_of(dense(a)), g_of(dense(b))
    roots = []
    for k in k_list:
        if ga[k] * gb[k] > 0:  # the sign changed within rounding of the step's end
            roots.append((b, k))
            continue
        roots.append((brentq(lambda t, k=k: g_of(dense(t))[k], a, b, xtol=tol,
                             rtol=4 * np.finfo(float).eps), k))
    t_star, k = min(roots)
    return t_star, k, dense


def integrate_switching(rhs, z0, T, switches, *, method, rtol, atol, dense=False, max_step=math.inf,
                        lock=None):
    """Integrate ``z' = rhs(t, z)`` over ``[0, T]``, restarting the solver where a switching
    function changes sign.

    ``switches(z) -> (m,)`` are smooth functions whose zeros are where ``rhs`` is not smooth
    (e.g. ``y^2 - b^2`` at the breakpoints ``|y| = b`` of a piecewise-linear spring): a
    high-order step across a kink is accurate only when tiny, so the solver is stopped on the
    kink (Brent on its dense output) and restarted there, with its last step size.  The vector
    field must be continuous across the kink: the flow and its variational equations continue
    without a jump (no saltation).  ``lock(side)``, optional, is told before every segment on which
    side ``sign(switches)`` each kink is (``lock(None)`` at the end): a system that then extends
    each smooth piece across its kink (e.g. a piecewise-linear spring by the tangent of its locked
    piece) lets the step across the kink be accepted without shrinking, and the restart is exact.

    Returns an object with ``t`` (the step ends), ``y`` (the states there, one column each), ``sol``
    (the dense output over ``[0, T]`` if ``dense``), ``nfev``, ``status`` (0 or -1), ``message``
    and ``switch_times``.
    """
    import scipy.integrate as integrate

    cls = getattr(integrate, method)
    side = np.sign(switches(z0))
    lock = lock or (lambda side: None)
    lock(side)
    try:
        return _segments(cls, rhs, z0, T, switches, side, lock, rtol=rtol, atol=atol, dense=dense,
                         max_step=max_step)
    finally:
        lock(None)


def _segments(cls, rhs, z0, T, switches, side, lock, *, rtol, atol, dense, max_step):
    """The loop of :func:`integrate_switching`: step, and restart on the first kink crossed."""
    from scipy.integrate import OdeSolution

    solver = cls(rhs, 0.0, z0, T, rtol=rtol, atol=atol, max_step=max_step)
    ts, ys, interpolants, crossings, nfev = [0.0], [z0], [], [], 0
    while solver.status == "running":
        message = solver.step()
        if solver.status == "failed":
            return _PiecewiseSolution(np.array(ts), np.array(ys).T, None, nfev + solver.nfev, -1,
                                      message, tuple(crossings))
        now = np.sign(switches(solver.y))
        if np.any(side == 0):
            side = np.where(side == 0, now, side)
            lock(side)
        changed = np.flatnonzero((now != side) & (now != 0))
        if changed.size == 0:
            ts.append(solver.t)
            ys.append(solver.y)
            if dense:
                interpolants.append(solver.dense_output())
            continue
        t_star, k, step_dense = _first_crossing(solver, switches, changed)
        z_star = step_dense(t_star)
        side[k] = -side[k]
        lock(side)
        crossings.append(t_star)
        ts.append(t_star)
        ys.append(z_star)
        interpolants.append(step_dense)
        nfev += solver.nfev
        if T - t_star <= 4.0 * np.finfo(float).eps * max(T, 1.0):
            solver = None
            break
        h = min(solver.step_size, T - t_star)
        solver = cls(rhs, t_star, z_star, T, rtol=rtol, atol=atol, max_step=max_step, first_step=h)
    nfev += 0 if solver is None else solver.nfev
    sol = OdeSolution(np.array(ts), interpolants) if dense else None
    return _PiecewiseSolution(np.array(ts), np.array(ys).T, sol, nfev, 0, "", tuple(crossings))


class IntegrationFailure(RuntimeError):
    """The trajectory could not be integrated over the requested time (the solver's message)."""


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
    xT, M, _, _ = integrate_variational(fun, make_jacobian(fun, jac), x0, T, tuple(args),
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


class StateSolution:
    """The state part of a variational dense output: ``sol(t)`` -> shape ``(n,) + t.shape``."""

    def __init__(self, sol, n):
        self._sol = sol
        self._n = n

    def __call__(self, t):
        return self._sol(t)[:self._n]

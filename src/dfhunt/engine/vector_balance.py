"""First-harmonic balance for loops with a static *vector* nonlinearity.

A SISO block sees one sinusoid; a vector nonlinearity ``phi: R^k -> R^k`` sees
``k`` sinusoids of one frequency with different phases, so on the cycle its input
moves on an ellipse and its first harmonic is not a scalar gain.  This module
balances the first harmonics of loops

.. math:: \\dot x = A(p, Y)\\,x + B(p, Y)\\,\\varphi\\big(C(p, Y)\\,x\\big),

with ``x`` in ``R^n``, a free parameter ``p`` (e.g. a speed) and an amplitude ``Y``
of one state, ``x_i = Re(X_i e^{j omega t})`` with ``X_i = Y`` real (the phase
reference, :attr:`VectorLoop.amplitude_index`).  ``A`` may depend on ``Y`` through the
describing functions of SISO blocks acting on that state (the quasi-linear model of
today's multi-block harmonic balance), ``B`` and ``C`` on ``p`` and ``Y`` too.

The balance
-----------
``((sigma + j omega) I - A) X - B Phi(C X) = 0`` with ``X = Y Z``, ``Z_i = 1``: ``n``
complex equations in ``2n`` real unknowns chosen from ``sigma, omega, p, Y`` (two of
them) and ``Z`` (``2n - 2`` reals).  A limit cycle has ``sigma = 0``:

* :func:`balance_at_amplitudes` — at given amplitudes, solve for ``(omega, p, Z)``
  (the bifurcation diagram ``p(Y)``);
* :func:`balance_at_parameter` — at a given ``p``, every cycle: the *perturbed*
  balance gives the growth rate ``sigma(Y)`` of a slowly varying cycle of amplitude
  ``Y`` on a grid, its sign changes bracket the cycles, which are refined with
  ``(omega, Y, Z)`` free.

Starting values come from the loop with ``phi`` replaced by its linearization
``J_0`` (an eigenproblem), then a homotopy ``phi_lambda = (1 - lambda) J_0 v +
lambda phi(v)``, ``lambda`` from 0 to 1 in :data:`HOMOTOPY_STEPS` steps, each solved by
Newton's method vectorized over all amplitudes.

Stability
---------
From the perturbed harmonic balance: a cycle is stable when a slightly larger
amplitude decays and a smaller one grows, ``d sigma / d Y < 0`` at fixed ``p``
(:attr:`BalanceSolution.growth_slope`), computed exactly at the cycle by the implicit
function theorem: ``d sigma/dY = -[J_z^{-1} dR/dY]_sigma`` with ``J_z`` the Jacobian of
the real residual in ``(sigma, omega, Z)``.  By Cramer's rule its sign is that of the
ratio of two Jacobian determinants — the Loeb criterion generalised: for a SISO loop
``1 + G(s) N(A) = 0`` it *is* Loeb's ``U_A V_omega - U_omega V_A > 0``, and for the
quasi-linear loop without vector map (``phi = None``) it is the sign of
``d Re(lambda)/dY`` of the critical eigenvalue.

Examples
--------
The textbook loop ``G(s) = K / (s (s + 1) (s + 2))`` around a unit saturation: the
cycle sits where ``G(j omega)`` is real, ``omega = sqrt(2)``, with ``N(A) = 6/K``.

>>> from dfhunt.engine.vector_maps import DiagonalMap
>>> from dfhunt.nonlinearities import saturation
>>> K = 20.0
>>> A = np.array([[0., 1, 0], [0, 0, 1], [0, -2, -3]])
>>> loop = VectorLoop(lambda p, Y: (A, np.array([[0.], [0], [K]]), np.array([[-1., 0, 0]])),
...                   DiagonalMap([saturation(1.0)]))
>>> c = balance_at_parameter(loop, 1.0, np.linspace(0.0, 20.0, 81)).cycles[0]
>>> round(c["frequency"], 9), round(float(saturation(1.0).describing_function(c["amplitude"]).real), 9), c["stable"]
(1.414213562, 0.3, True)
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass
from typing import Callable

import numpy as np

from .._validation import as_amplitudes
from .balance_results import BalanceCycles, BalanceSolution
from .vector_maps import VectorMap

__all__ = [
    "VectorLoop", "balance_at_amplitudes", "balance_at_parameter",
    "perturbed_balance", "HOMOTOPY_STEPS", "HOMOTOPY_XTOL", "HOMOTOPY_ACCEPT", "BALANCE_NEWTON_MAXITER",
    "BALANCE_NEWTON_PATIENCE", "BALANCE_NEWTON_GIVE_UP", "BALANCE_NEWTON_XTOL", "BALANCE_NEWTON_MAX_STEP",
    "BALANCE_FD_REL_STEP", "BALANCE_ACCEPT_RESIDUAL", "WARM_START_ACCEPT", "BEYOND_BALANCE_END_REASON",
    "CONTINUATION_NEWTON_MAXITER",
]

#: Steps of the homotopy from the linearized map to the map (lambda = 1/steps, ..., 1).
HOMOTOPY_STEPS = 4
#: Newton tolerance and accepted residual of the intermediate homotopy steps.
HOMOTOPY_XTOL = 1e-7
HOMOTOPY_ACCEPT = 1e-5
#: Newton iterations allowed per homotopy step.
BALANCE_NEWTON_MAXITER = 40
#: After this many iterations a row whose relative residual is still above the next one is dropped.
BALANCE_NEWTON_PATIENCE = 12
BALANCE_NEWTON_GIVE_UP = 1e-4
#: Newton stops when every scaled update is below this.
BALANCE_NEWTON_XTOL = 1e-13
#: Largest Newton step of a scalar unknown, as a fraction of its scale.
BALANCE_NEWTON_MAX_STEP = 0.5
#: Relative step of central finite differences in the parameter and the amplitude.
BALANCE_FD_REL_STEP = 6e-6
#: Relative residual above which a Newton result is not accepted as a solution.
BALANCE_ACCEPT_RESIDUAL = 1e-9


# ---------------------------------------------------------------------------------------------
# the loop and its balance
# ---------------------------------------------------------------------------------------------
@dataclass(frozen=True)
class VectorLoop:
    """The loop ``x' = A(p, Y) x + B(p, Y) phi(C(p, Y) x)`` (module docstring).

    Attributes
    ----------
    matrices : callable ``(p, Y) -> (A, B, C)``
        Vectorized row by row (row ``i`` from ``p[i]``, ``Y[i]`` only): ``p`` and ``Y`` are 1-D
        arrays of one length ``N`` (or broadcastable);
        ``A`` is ``(N, n, n)`` (or ``(n, n)``), ``B`` ``(N, n, k)``, ``C`` ``(N, k, n)``;
        ``B`` and ``C`` may be None without a vector map.
    phi : VectorMap or None
    amplitude_index : int
        The state whose amplitude is ``Y`` and whose phase is the reference.
    amplitude_scale : float
        Typical amplitude (state unit): steps and tolerances in ``Y`` scale with it.
    name : str
    """

    matrices: Callable
    phi: VectorMap | None = None
    amplitude_index: int = 0
    amplitude_scale: float = 1.0
    name: str = "loop"

    def evaluate(self, p, Y):
        """``(A, B, C)`` broadcast to ``(N, n, n)``, ``(N, n, k)``, ``(N, k, n)``."""
        p = np.atleast_1d(np.asarray(p, dtype=float))
        Y = np.atleast_1d(np.asarray(Y, dtype=float))
        N = np.broadcast_shapes(p.shape, Y.shape)[0]
        A, B, C = self.matrices(np.broadcast_to(p, (N,)), np.broadcast_to(Y, (N,)))
        A = np.asarray(A, dtype=float)
        n = A.shape[-1]
        A = np.broadcast_to(A, (N, n, n))
        k = 0 if self.phi is None else self.phi.dimension
        B = np.zeros((N, n, 0)) if (B is None or k == 0) else np.broadcast_to(np.asarray(B, float), (N, n, k))
        C = np.zeros((N, 0, n)) if (C is None or k == 0) else np.broadcast_to(np.asarray(C, float), (N, k, n))
        return A, B, C


def _phi_tilde(loop, Y, W, lam, jacobian):
    """``Phi(Y W)/Y`` under the homotopy (``J_0 W`` at ``Y = 0``) and its Jacobian in ``W``."""
    N = W.shape[0]
    k = W.shape[1]
    if k == 0:
        return np.zeros((N, 0), complex), np.zeros((N, 0, 0), complex)
    J0 = loop.phi.linearization()
    lin = W @ J0.T.astype(complex)
    J0c = np.concatenate([J0, 1j * J0], axis=-1).astype(complex)
    if lam == 0.0:
        return lin, np.broadcast_to(J0c, (N, k, 2 * k))
    out = lin.copy()
    jac = np.broadcast_to(J0c, (N, k, 2 * k)).copy()
    pos = Y > 0
    if pos.any():
        res = loop.phi.first_harmonic(Y[pos, None] * W[pos], jacobian=jacobian)
        ph, jc = res if jacobian else (res, None)
        out[pos] = (1.0 - lam) * lin[pos] + lam * ph / Y[pos, None]
        if jacobian:
            jac[pos] = (1.0 - lam) * J0c + lam * jc
    return out, jac


def _residual(loop, sigma, omega, p, Y, Z, lam, jacobian=False):
    """``R = ((sigma + j omega) I - A) Z - B Phi~(Y, C Z)`` and, optionally, ``dR/dZ`` columns."""
    A, B, C = loop.evaluate(p, Y)
    n = A.shape[-1]
    W = np.einsum("nkj,nj->nk", C, Z)
    ph, jac = _phi_tilde(loop, Y, W, lam, jacobian)
    s = (sigma + 1j * omega)[:, None, None]
    M = s * np.eye(n) - A
    R = np.einsum("nij,nj->ni", M, Z) - np.einsum("nik,nk->ni", B, ph)
    scale = (np.abs(s[:, 0, 0]) * np.linalg.norm(Z, axis=1) + np.linalg.norm(np.einsum("nij,nj->ni", A, Z), axis=1)
             + np.linalg.norm(np.einsum("nik,nk->ni", B, ph), axis=1))
    if not jacobian:
        return R, scale
    k = W.shape[1]
    BJre = np.einsum("nik,nkl->nil", B, jac[..., :k]) if k else np.zeros((len(Y), n, 0))
    BJim = np.einsum("nik,nkl->nil", B, jac[..., k:]) if k else np.zeros((len(Y), n, 0))
    dre = M - np.einsum("nil,nlj->nij", BJre, C)       # dR/dRe Z_j
    dim = 1j * M - np.einsum("nil,nlj->nij", BJim, C)  # dR/dIm Z_j
    return R, scale, dre, dim, (B, W, ph, jac)


def _jac_times(jac, W):
    """``dPhi~/d(Re W, Im W)`` applied to the complex increment ``W``: ``J_re Re W + J_im Im W``."""
    k = W.shape[1]
    return (np.einsum("nkl,nl->nk", jac[..., :k], W.real) + np.einsum("nkl,nl->nk", jac[..., k:], W.imag))


def _fd_step(name, x, yscale):
    """Central-difference step in ``name`` and where the lower point is allowed (``Y >= 0``)."""
    if name == "Y":
        h = BALANCE_FD_REL_STEP * np.maximum(np.abs(x), yscale)
    else:
        h = BALANCE_FD_REL_STEP * np.maximum(np.abs(x), 1e-300)
    return h, (name != "Y") | (x - h >= 0)


def _chain_column(loop, st, name, lam, yscale, parts):
    """``dR/d(name)`` at fixed ``Z`` by the chain rule through the map's Jacobian.

    Only the matrices ``A, B, C`` are differenced (central; forward at ``Y = 0``): the map's
    first harmonic, the costly part, enters through its exact Jacobian ``jac`` at the point,
    ``d Phi~ = jac . d(C Z)``, and for the amplitude ``dPhi~/dY = (jac . W - Phi~) / Y`` at
    fixed ``W`` (``Phi~(W) = Phi(Y W) / Y``; 0 at ``Y = 0``, where ``Phi~`` is ``J_0 W``).
    """
    B, W, ph, jac = parts
    x = st[name]
    h, lo_ok = _fd_step(name, x, yscale)
    up, dn = dict(st), dict(st)
    up[name] = x + h
    dn[name] = np.where(lo_ok, x - h, x)
    N = x.size
    # both sides in one evaluation of the (row-wise) matrices
    (Au, Ad), (Bu, Bd), (Cu, Cd) = ((M[:N], M[N:]) for M in loop.evaluate(np.r_[up["p"], dn["p"]],
                                                                          np.r_[up["Y"], dn["Y"]]))
    w = np.where(lo_ok, 2 * h, h)[:, None, None]
    Z = st["Z"]
    col = -np.einsum("nij,nj->ni", (Au - Ad) / w, Z)
    if W.shape[1]:
        dph = _jac_times(jac, np.einsum("nkj,nj->nk", (Cu - Cd) / w, Z))
        if name == "Y":
            Y = st["Y"]
            pos = Y > 0
            dph[pos] += (_jac_times(jac[pos], W[pos]) - ph[pos]) / Y[pos, None]
        col = col - np.einsum("nik,nk->ni", (Bu - Bd) / w, ph) - np.einsum("nik,nk->ni", B, dph)
    return col


_SCALARS = ("sigma", "omega", "p", "Y")


def _jacobian(loop, st, free, lam, yscale, extra=None):
    """Real residual and Jacobian in the unknowns ``free + (Re Z', Im Z')``.

    With ``extra`` (a name of ``p``, ``Y``), also the real column ``dR/d(extra)`` at the
    same point (for the implicit function theorem), from the same evaluation of the map.
    """
    R, scale, dre, dim, parts = _residual(loop, st["sigma"], st["omega"], st["p"], st["Y"], st["Z"], lam, True)
    n = R.shape[1]
    keep = [j for j in range(n) if j != loop.amplitude_index]
    cols = []
    for name in free:
        if name == "sigma":
            cols.append(st["Z"])
        elif name == "omega":
            cols.append(1j * st["Z"])
        else:
            cols.append(_chain_column(loop, st, name, lam, yscale, parts))
    Jc = np.concatenate([np.stack(cols, axis=-1), dre[:, :, keep], dim[:, :, keep]], axis=-1)
    J = np.concatenate([Jc.real, Jc.imag], axis=1)
    r = np.concatenate([R.real, R.imag], axis=1)
    rel = np.linalg.norm(R, axis=1) / np.where(scale > 0, scale, 1.0)
    if extra is None:
        return r, J, rel
    e = _chain_column(loop, st, extra, lam, yscale, parts)
    return r, J, rel, np.concatenate([e.real, e.imag], axis=1)


def _scale_of(name, st, yscale):
    if name == "Y":
        return np.maximum(np.abs(st["Y"]), yscale)
    if name == "sigma":
        return np.maximum(np.abs(st["omega"]), np.abs(st["sigma"]))
    return np.abs(st[name])


def _newton(loop, st, free, lam, yscale, active=None, maxiter=BALANCE_NEWTON_MAXITER, xtol=BALANCE_NEWTON_XTOL,
            accept=BALANCE_ACCEPT_RESIDUAL, derivatives=False):
    """Vectorized Newton on the balance in ``free`` and ``Z``; returns (state, converged, residual).

    With ``derivatives`` (``free = ("omega", "p")``, ``lam = 1``), also ``(slope, tangent)`` of
    :func:`_derivatives` from the Jacobian of each row's last iteration (the point one step,
    below ``xtol``, before the converged one): no further evaluation of the map.
    """
    st = {k: np.array(v, dtype=complex if k == "Z" else float) for k, v in st.items()}
    N = st["Y"].size
    n = st["Z"].shape[1]
    keep = [j for j in range(n) if j != loop.amplitude_index]
    todo = np.ones(N, bool) if active is None else np.array(active, bool)
    done = np.zeros(N, bool)
    res = np.full(N, np.inf)
    if derivatives:
        slope, tangent = np.full(N, np.nan), np.full((N, 2 * n), np.nan)
    for it in range(maxiter):
        rows = np.nonzero(todo & ~done)[0]
        if rows.size == 0:
            break
        sub = {k: v[rows] for k, v in st.items()}
        if derivatives:
            r, J, rel, rhs = _jacobian(loop, sub, ("sigma",) + tuple(free), lam, yscale, extra="Y")
            slope[rows] = _solve_rows(np.delete(J, 2, axis=2), rhs)[:, 0]
            J = J[:, :, 1:]
            tangent[rows] = _solve_rows(J, rhs)
        else:
            r, J, rel = _jacobian(loop, sub, free, lam, yscale)
        res[rows] = rel
        ok = np.all(np.isfinite(J), axis=(1, 2)) & np.all(np.isfinite(r), axis=1)
        with np.errstate(all="ignore"):
            try:
                dz = -np.linalg.solve(np.where(ok[:, None, None], J, np.eye(2 * n)),
                                      np.where(ok[:, None], r, 0.0)[..., None])[..., 0]
            except np.linalg.LinAlgError:
                dz = np.stack([_safe_solve(Ji, -ri) for Ji, ri in zip(J, r)])
        ok &= np.all(np.isfinite(dz), axis=1)
        todo[rows[~ok]] = False
        conv = np.ones(rows.size, bool)
        for i, name in enumerate(free):
            sc = _scale_of(name, sub, yscale)
            step = np.clip(dz[:, i], -BALANCE_NEWTON_MAX_STEP * sc, BALANCE_NEWTON_MAX_STEP * sc)
            conv &= np.abs(dz[:, i]) <= xtol * sc
            st[name][rows] = np.where(ok, sub[name] + step, sub[name])
        m = len(free)
        nk = len(keep)
        dZ = dz[:, m:m + nk] + 1j * dz[:, m + nk:]
        zs = np.max(np.abs(sub["Z"]), axis=1)
        conv &= np.max(np.abs(dZ), axis=1, initial=0.0) <= xtol * zs
        Znew = sub["Z"].copy()
        Znew[:, keep] += dZ
        st["Z"][rows] = np.where(ok[:, None], Znew, sub["Z"])
        if "Y" in free:  # the balance is even in Y: keep the amplitude a magnitude
            st["Y"][rows] = np.abs(st["Y"][rows])
        done[rows[conv & ok]] = True
        if it >= BALANCE_NEWTON_PATIENCE:  # Newton converges quadratically or not at all: stop the hopeless
            todo[rows[rel > BALANCE_NEWTON_GIVE_UP]] = False
    if done.any():
        idx = np.nonzero(done)[0]
        sub = {k: v[idx] for k, v in st.items()}
        R, scale = _residual(loop, sub["sigma"], sub["omega"], sub["p"], sub["Y"], sub["Z"], lam)
        res[idx] = np.linalg.norm(R, axis=1) / np.where(scale > 0, scale, 1.0)
    if derivatives:
        return st, done & (res <= accept), res, (slope, tangent)
    return st, done & (res <= accept), res


def _safe_solve(J, r):
    try:
        return np.linalg.solve(J, r)
    except np.linalg.LinAlgError:
        return np.full(r.shape, np.nan)


def _critical_eigen(loop, p, Y):
    """Critical eigenpair (largest real part, ``Im > 0``) of the linearized loop, ``Z_i = 1``."""
    A, B, C = loop.evaluate(p, Y)
    k = B.shape[-1]
    if k:
        J0 = loop.phi.linearization()
        A = A + B @ J0 @ C
    lam, vec = np.linalg.eig(A)
    re = np.where(lam.imag > 0, lam.real, -np.inf)
    j = np.argmax(re, axis=-1)
    lc = np.take_along_axis(lam, j[:, None], axis=-1)[:, 0]
    v = np.take_along_axis(vec, j[:, None, None], axis=-1)[..., 0]
    vi = v[:, loop.amplitude_index]
    with np.errstate(all="ignore"):
        Z = v / vi[:, None]
    ok = np.isfinite(re.max(axis=-1)) & (np.abs(vi) > 1e-12 * np.max(np.abs(v), axis=1))
    return lc, Z, ok


def _homotopy(loop, st, free, yscale, ok):
    """Newton from the linearized loop (lambda = 0) to the map (lambda = 1), all rows at once."""
    if loop.phi is None:
        st, conv, res = _newton(loop, st, free, 1.0, yscale, active=ok)
        return st, conv & ok, res
    conv = ok.copy()
    res = np.full(ok.shape, np.inf)
    for lam in np.linspace(0.0, 1.0, HOMOTOPY_STEPS + 1):
        final = lam == 1.0  # the intermediate steps only carry the start along: loose tolerances
        st, c, res = _newton(loop, st, free, float(lam), yscale, active=conv,
                             xtol=BALANCE_NEWTON_XTOL if final else HOMOTOPY_XTOL,
                             accept=BALANCE_ACCEPT_RESIDUAL if final else HOMOTOPY_ACCEPT)
        conv &= c
    return st, conv, res


def _growth_slope(loop, st, yscale):
    """``d sigma/dY`` at fixed ``p`` along the perturbed balance (implicit function theorem)."""
    r, J, _, rhs = _jacobian(loop, st, ("sigma", "omega"), 1.0, yscale, extra="Y")
    with np.errstate(all="ignore"):
        try:
            dz = -np.linalg.solve(J, rhs[..., None])[..., 0]
        except np.linalg.LinAlgError:
            dz = np.stack([_safe_solve(Ji, -ri) for Ji, ri in zip(J, rhs)])
    return dz[:, 0]


def _solve_rows(J, rhs):
    """``-J^{-1} rhs`` row by row (NaN rows where ``J`` is singular)."""
    with np.errstate(all="ignore"):
        try:
            return -np.linalg.solve(J, rhs[..., None])[..., 0]
        except np.linalg.LinAlgError:
            return np.stack([_safe_solve(Ji, -ri) for Ji, ri in zip(J, rhs)])


def _derivatives(loop, st, yscale):
    """``d sigma/dY`` at fixed ``p`` and the tangent ``d(omega, p, Z')/dY`` along ``sigma = 0``.

    Both by the implicit function theorem from one Jacobian of the residual at the converged
    point: columns ``(sigma, omega, p, Z')`` and ``dR/dY``.  The growth slope is
    :func:`_growth_slope` (the same columns, the same solve); the tangent drops the ``sigma``
    column instead of ``p``.  Returns ``(slope, tangent)``, ``tangent`` of shape
    ``(N, 2 + 2 (n - 1))`` in the unknowns of :func:`_newton` with ``free = ("omega", "p")``.
    """
    r, J, _, rhs = _jacobian(loop, st, ("sigma", "omega", "p"), 1.0, yscale, extra="Y")
    slope = _solve_rows(np.delete(J, 2, axis=2), rhs)[:, 0]
    return slope, _solve_rows(J[:, :, 1:], rhs)


def _solution(st, valid, reason, res, slope, parameter_slope=None):
    Y, p = st["Y"], st["p"]
    nan = np.where(valid, 1.0, np.nan)
    Z = st["Z"]
    dp = np.full(Y.shape, np.nan) if parameter_slope is None else parameter_slope * nan
    return BalanceSolution(
        amplitude=Y.copy(), parameter=p * nan, frequency=st["omega"] * nan, growth_rate=st["sigma"] * nan,
        growth_slope=slope * nan, parameter_slope=dp, stable=valid & (slope < 0), valid=valid,
        reason=np.asarray(reason).astype(str), residual=res, states=Y[:, None] * Z * nan[:, None],
        map_input=np.zeros((Y.size, 0), complex), units={})


def _with_map_input(loop, sol):
    A, B, C = loop.evaluate(np.nan_to_num(sol.parameter, nan=1.0), sol.amplitude)
    V = np.einsum("nkj,nj->nk", C, sol.states)
    return dataclasses.replace(sol, map_input=V)


def perturbed_balance(loop: VectorLoop, parameter: float, amplitudes) -> BalanceSolution:
    """The perturbed balance at fixed ``p``: growth rate ``sigma(Y)`` and frequency on a grid.

    ``sigma(Y) > 0``: a cycle of amplitude ``Y`` grows; the limit cycles are its zeros.
    Rows where the linearized loop has no complex critical eigenvalue, or Newton
    failed along the homotopy, are not valid (``reason`` says which).
    """
    Y = as_amplitudes(amplitudes, "amplitudes").ravel()
    p = np.full(Y.shape, float(parameter))
    lc, Z, ok = _critical_eigen(loop, p, Y)
    st = {"sigma": np.where(ok, lc.real, 0.0), "omega": np.where(ok, lc.imag, 1.0), "p": p, "Y": Y.copy(),
          "Z": np.where(ok[:, None], Z, 1.0)}
    st, conv, res = _homotopy(loop, st, ("sigma", "omega"), loop.amplitude_scale, ok)
    valid = conv & (st["omega"] > 0)
    reason = np.where(valid, "", np.where(ok, "the perturbed balance did not converge",
                                          "no oscillatory critical mode of the linearized loop"))
    slope = np.full(Y.shape, np.nan)
    if valid.any():
        slope[valid] = _growth_slope(loop, {k: v[valid] for k, v in st.items()}, loop.amplitude_scale)
    return _with_map_input(loop, _solution(st, valid, reason, res, slope))


def balance_at_parameter(loop: VectorLoop, parameter: float, amplitudes) -> BalanceCycles:
    """Every limit cycle of the loop at parameter ``p`` with amplitude on the grid's range.

    The perturbed balance :func:`perturbed_balance` on ``amplitudes`` brackets the
    cycles (sign changes of ``sigma(Y)``), each refined by Newton's method in
    ``(omega, Y, Z)`` at ``sigma = 0``; stability from ``d sigma/dY`` at the cycle.
    Two cycles closer than one grid cell are not separated: refine the grid.
    """
    grow = perturbed_balance(loop, parameter, amplitudes)
    s = grow.growth_rate
    ok = grow.valid[:-1] & grow.valid[1:]
    sg = np.sign(s)
    idx = np.nonzero(ok & (sg[:-1] * sg[1:] < 0))[0]
    cycles = []
    if idx.size:
        y0, y1, s0, s1 = grow.amplitude[idx], grow.amplitude[idx + 1], s[idx], s[idx + 1]
        f = s0 / (s0 - s1)
        Y = y0 + f * (y1 - y0)
        Z0 = grow.states[idx] / np.where(y0 > 0, y0, 1.0)[:, None]
        Z1 = grow.states[idx + 1] / y1[:, None]
        Z0 = np.where(y0[:, None] > 0, Z0, Z1)
        Z = (1 - f)[:, None] * Z0 + f[:, None] * Z1
        st = {"sigma": np.zeros(idx.size), "omega": (1 - f) * grow.frequency[idx] + f * grow.frequency[idx + 1],
              "p": np.full(idx.size, float(parameter)), "Y": Y, "Z": Z}
        st, conv, res = _newton(loop, st, ("omega", "Y"), 1.0, loop.amplitude_scale)
        good = np.nonzero(conv & (st["Y"] > 0) & (st["omega"] > 0))[0]
        if good.size:
            sub = {k: v[good] for k, v in st.items()}
            slope = _growth_slope(loop, sub, loop.amplitude_scale)
            A, B, C = loop.evaluate(sub["p"], sub["Y"])
            X = sub["Y"][:, None] * sub["Z"]
            V = np.einsum("nkj,nj->nk", C, X)
            for i in np.argsort(sub["Y"]):  # bookkeeping over the (few) cycles found
                cycles.append({"amplitude": float(sub["Y"][i]), "frequency": float(sub["omega"][i]),
                               "stable": bool(slope[i] < 0), "growth_slope": float(slope[i]),
                               "residual": float(res[good][i]), "states": X[i], "map_input": V[i]})
    return BalanceCycles(cycles=tuple(cycles), parameter=float(parameter), growth=grow)


def balance_at_amplitudes(loop: VectorLoop, amplitudes, parameter_grid, *, start=None,
                          stride=None) -> BalanceSolution:
    """The parameter ``p(Y)`` and frequency at which a cycle of amplitude ``Y`` exists (vectorized).

    Parameters
    ----------
    loop : VectorLoop
    amplitudes : array_like
        ``Y >= 0`` (1-D); ``Y = 0`` gives the Hopf point of the linearized loop.
    parameter_grid : array_like
        Increasing parameter values ``(m,)`` or per amplitude ``(N, m)`` on which the
        linearized loop's lowest loss of stability (a complex pair crossing the
        imaginary axis) is bracketed to start Newton's method.
    start : BalanceSolution, optional
        A solution of the same loop on increasing amplitudes (e.g. the diagram's grid):
        an amplitude between two of its valid rows starts Newton's method from their
        linear interpolation, on the map itself (continuation, no homotopy); it is kept
        when Newton converges near the interpolated start (:data:`WARM_START_ACCEPT`),
        else it is solved from the linearized loop as without ``start``.
    stride : int, optional
        Continuation along increasing ``amplitudes`` (:func:`_continued_balance`): one
        amplitude in ``stride`` solved first (recursively, the coarsest level from the
        linearized loop), the others started between their two solved neighbours from the
        cubic through their values and tangents; past the last solved row, row by row from
        its tangent.  Where that Newton does not converge, and at an amplitude whose two
        neighbours both have no balance, the continued branch has ended
        (:data:`BEYOND_BALANCE_END_REASON`, no homotopy tried).  Not with ``start``.
        Default: every amplitude solved from the linearized loop (or from ``start``).

    Returns
    -------
    BalanceSolution
        ``growth_rate`` 0, ``stable`` from ``d sigma/dY < 0`` at fixed ``p``,
        ``parameter_slope`` ``dp/dY`` by the implicit function theorem.
    """
    Y = as_amplitudes(amplitudes, "amplitudes").ravel()
    N = Y.size
    G = np.asarray(parameter_grid, dtype=float)
    G = np.broadcast_to(G, (N, G.shape[-1])) if G.ndim == 1 else G
    if G.shape[0] != N or G.shape[1] < 2:
        raise ValueError(f"`parameter_grid` must have shape (m,) or ({N}, m) with m >= 2; got {G.shape}.")
    if stride is not None:
        _check_stride(stride, start, Y)
        return _continued_balance(loop, Y, G, int(stride))
    conv, res = np.zeros(N, bool), np.full(N, np.inf)
    reason = np.full(N, "", dtype=object)
    pieces = []
    slope, dp, known = np.full(N, np.nan), np.full(N, np.nan), np.zeros(N, bool)
    warm = _warm_started(loop, start, Y)
    if warm is not None:
        rows, sw, cw, rw, (gw, tw) = warm
        pieces.append((rows[cw], {k: v[cw] for k, v in sw.items()}))
        conv[rows[cw]], res[rows[cw]] = True, rw[cw]
        slope[rows[cw]], dp[rows[cw]], known[rows[cw]] = gw[cw], tw[cw, 1], True
    cold = np.nonzero(~conv)[0]
    if cold.size or N == 0:  # (no rows: as without `start`)
        sc, cc, rc, why = _balance_from_linearization(loop, Y[cold], G[cold])
        pieces.append((cold, sc))
        conv[cold], res[cold], reason[cold] = cc, rc, why
    st = {k: np.empty((N,) + v.shape[1:], v.dtype) for k, v in pieces[-1][1].items()} if pieces else {}
    for rows, part in pieces:
        for k, v in part.items():
            st[k][rows] = v
    valid = conv & (st["omega"] > 0)
    reason = np.where(valid, "", reason)
    todo = valid & ~known
    if todo.any():
        slope[todo], tangent = _derivatives(loop, {k: v[todo] for k, v in st.items()}, loop.amplitude_scale)
        dp[todo] = tangent[:, 1]
    return _with_map_input(loop, _solution(st, valid, reason, res, slope, dp))


def _balance_from_linearization(loop, Y, G):
    """Bracket the linearized loop's loss of stability on ``G``, then the homotopy (``p``, ``omega`` free)."""
    N, m = G.shape
    lc, _, okg = _critical_eigen(loop, G.ravel(), np.repeat(Y, m))
    sig = np.where(okg, lc.real, np.nan).reshape(N, m)
    cross = (sig[:, :-1] < 0) & (sig[:, 1:] >= 0)
    has = cross.any(axis=1)
    j = np.argmax(cross, axis=1)
    rows = np.arange(N)
    s0, s1 = sig[rows, j], sig[rows, np.minimum(j + 1, m - 1)]
    with np.errstate(all="ignore"):
        f = np.where(has, s0 / (s0 - s1), 0.5)
    g0, g1 = G[rows, j], G[rows, np.minimum(j + 1, m - 1)]
    p0 = np.where(has, g0 + f * (g1 - g0), g0)
    lc0, Z0, ok0 = _critical_eigen(loop, p0, Y)
    ok = has & ok0
    st = {"sigma": np.zeros(N), "omega": np.where(ok, lc0.imag, 1.0), "p": p0, "Y": Y.copy(),
          "Z": np.where(ok[:, None], Z0, 1.0)}
    st, conv, res = _homotopy(loop, st, ("omega", "p"), loop.amplitude_scale, ok)
    reason = np.where(
        ~has, "the linearized loop does not lose stability on the parameter grid",
        "no harmonic balance reached at this amplitude along the homotopy from the linearized map "
        "(with a saturating map a cycle of this amplitude may exist at no parameter)")
    return st, conv, res, reason


#: A warm-started row is kept when its parameter and frequency are within this fraction of the
#: values interpolated between the two neighbouring rows it started from, or within the
#: difference of those two rows' values (else it is solved from the linearized loop).
WARM_START_ACCEPT = 1e-2


def _warm_started(loop, start, Y):
    """Rows of ``Y`` between two valid rows of ``start``, solved by Newton from their interpolation.

    Returns None without such rows, else ``(rows, state, converged, residual, (slope, tangent))``
    where ``converged`` already includes the :data:`WARM_START_ACCEPT` check and the derivatives
    are those of :func:`_newton`.
    """
    if start is None:
        return None
    Ys = np.asarray(start.amplitude, dtype=float)
    if Ys.size < 2 or not np.all(np.diff(Ys) > 0):
        return None
    i = np.clip(np.searchsorted(Ys, Y, side="right") - 1, 0, Ys.size - 2)
    ok = start.valid[i] & start.valid[i + 1] & (Y >= Ys[i]) & (Y <= Ys[i + 1])
    if not ok.any():
        return None
    rows = np.nonzero(ok)[0]
    i = i[rows]
    y0, y1 = Ys[i], Ys[i + 1]
    f = (Y[rows] - y0) / (y1 - y0)
    with np.errstate(all="ignore"):
        Z = start.states / np.where(Ys > 0, Ys, np.nan)[:, None]
    Z = np.where(np.isfinite(Z), Z, np.roll(Z, -1, axis=0))  # Y = 0: the shape of the next row
    lin = lambda v: (1 - f) * v[i] + f * v[i + 1]  # noqa: E731
    st = {"sigma": np.zeros(rows.size), "omega": lin(start.frequency), "p": lin(start.parameter),
          "Y": Y[rows].copy(), "Z": (1 - f)[:, None] * Z[i] + f[:, None] * Z[i + 1]}
    guess = {k: (st[k].copy(), np.abs(v[i + 1] - v[i]))
             for k, v in (("p", start.parameter), ("omega", start.frequency))}
    st, conv, res, derivs = _newton(loop, st, ("omega", "p"), 1.0, loop.amplitude_scale, derivatives=True)
    near = np.ones(rows.size, bool)
    for k, (g, step) in guess.items():  # within the neighbours' difference, or WARM_START_ACCEPT
        near &= np.abs(st[k] - g) <= np.maximum(WARM_START_ACCEPT * np.abs(g), step)
    return rows, st, conv & near & np.all(np.isfinite(Z[i]) & np.isfinite(Z[i + 1]), axis=1), res, derivs


#: Newton iterations allowed from the tangent of the branch's last row (:func:`_continued_balance`):
#: Newton converges in 2-4 from there (and a row given up on is retried from a nearer one); a row
#: beyond the end of a branch running off to ``p -> inf`` would only walk on by
#: :data:`BALANCE_NEWTON_MAX_STEP` per iteration.
CONTINUATION_NEWTON_MAXITER = 8

#: The reason of a row not solved by the continuation (:func:`_continued_balance`).
BEYOND_BALANCE_END_REASON = (
    "no harmonic balance: beyond the end of the branch continued from the smallest amplitude (Newton "
    "from the branch's last cycle does not converge; with a saturating map a cycle of this amplitude "
    "may exist at no parameter)")


def _check_stride(stride, start, Y):
    if isinstance(stride, bool) or int(stride) != stride or stride < 2:
        raise ValueError(
            f"`stride` must be an integer >= 2 (one amplitude in `stride` solved first); got {stride!r}.")
    if start is not None:
        raise ValueError("`stride` (continuation along the amplitudes) and `start` (a solution to start from) "
                         "exclude each other; give one.")
    if Y.size > 1 and not np.all(np.diff(Y) > 0):
        raise ValueError("`amplitudes` must be strictly increasing for the continuation (`stride`); sort them "
                         "or leave `stride` out.")


def _levels(N, stride):
    """Nested row sets, finest first: each the previous one's every ``stride``-th row and its last."""
    levels = [np.arange(N)]
    while levels[-1].size >= 2 * stride:
        rows = levels[-1]
        levels.append(np.unique(np.r_[rows[::stride], rows[-1]]))
    return levels


class _Branch:
    """The rows of a continued balance: unknowns, tangents and the status of every amplitude."""

    def __init__(self, loop, Y, G):
        N, n = Y.size, loop.evaluate(1.0, Y[:1])[0].shape[-1]
        self.loop, self.Y, self.G = loop, Y, G
        self.st = {"sigma": np.zeros(N), "omega": np.ones(N), "p": np.ones(N), "Y": Y.copy(),
                   "Z": np.ones((N, n), complex)}
        self.keep = [j for j in range(n) if j != loop.amplitude_index]
        self.tangent = np.zeros((N, 2 + 2 * len(self.keep)))
        self.valid, self.res = np.zeros(N, bool), np.full(N, np.inf)
        self.slope = np.full(N, np.nan)
        self.reason = np.full(N, BEYOND_BALANCE_END_REASON, dtype=object)

    def store(self, rows, st, conv, res, reason="", derivatives=None):
        """Keep the solved rows (``st`` restricted to ``rows``) and their derivatives.

        ``derivatives``: :func:`_derivatives` of the converged rows already computed.
        """
        for k, v in st.items():
            self.st[k][rows] = v
        ok = conv & (st["omega"] > 0)
        self.valid[rows], self.res[rows] = ok, res
        self.reason[rows] = np.where(ok, "", reason)
        good = rows[ok]
        if good.size and derivatives is not None:
            self.slope[good], self.tangent[good] = derivatives[0][ok], derivatives[1][ok]
        elif good.size:
            self.slope[good], self.tangent[good] = _derivatives(
                self.loop, {k: v[good] for k, v in self.st.items()}, self.loop.amplitude_scale)

    def cold(self, rows):
        """Rows solved from the linearized loop (the route without continuation)."""
        if rows.size:
            st, conv, res, why = _balance_from_linearization(self.loop, self.Y[rows], self.G[rows])
            self.store(rows, st, conv, res, why)

    def _dZ(self, rows):
        nk = len(self.keep)
        dZ = np.zeros((rows.size, self.st["Z"].shape[1]), complex)
        dZ[:, self.keep] = self.tangent[rows, 2:2 + nk] + 1j * self.tangent[rows, 2 + nk:]
        return dZ

    def _newton_from(self, rows, guess, spread):
        """Newton from ``guess`` at ``rows``; keeps the results near it (within ``spread`` or
        :data:`WARM_START_ACCEPT`, as ``start``).  Returns (converged but not near, not converged)."""
        guess = {"sigma": np.zeros(rows.size), "Y": self.Y[rows].copy(), **guess}
        guess["Z"][:, self.loop.amplitude_index] = 1.0
        sol, conv, res, (slope, tan) = _newton(self.loop, guess, ("omega", "p"), 1.0, self.loop.amplitude_scale,
                                               derivatives=True)
        near = np.ones(rows.size, bool)
        for k in ("p", "omega"):
            g = guess[k]
            near &= np.abs(sol[k] - g) <= np.maximum(WARM_START_ACCEPT * np.abs(g), spread[k])
        ok = conv & near & (sol["omega"] > 0)
        self.store(rows[ok], {k: v[ok] for k, v in sol.items()}, conv[ok], res[ok],
                   derivatives=(slope[ok], tan[ok]))
        return rows[conv & ~ok], rows[~conv]

    def warm(self, rows, lo, hi):
        """Rows between the solved ``lo`` and ``hi``: Newton from the cubic Hermite predictor.

        Returns the rows whose Newton result is not accepted (to be solved cold).
        """
        Y, st, T = self.Y, self.st, self.tangent
        h = Y[hi] - Y[lo]
        f = (Y[rows] - Y[lo]) / h
        f2, f3 = f * f, f * f * f
        w = [2 * f3 - 3 * f2 + 1, (f3 - 2 * f2 + f) * h, 3 * f2 - 2 * f3, (f3 - f2) * h]  # Hermite basis

        def cubic(q0, q1, d0, d1):
            sh = (-1,) + (1,) * (q0.ndim - 1)
            return sum(c.reshape(sh) * q for c, q in zip(w, (q0, d0, q1, d1)))

        guess = {}
        for k, j in (("omega", 0), ("p", 1)):
            q0, q1 = st[k][lo], st[k][hi]
            g = cubic(q0, q1, T[lo, j], T[hi, j])
            # a cubic leaving the sign of its ends (steep tangents near the end of a branch
            # overshoot) is not trusted: the linear interpolation instead
            wild = ~np.isfinite(g) | (g * q0 <= 0) | (g * q1 <= 0)
            guess[k] = np.where(wild, (1 - f) * q0 + f * q1, g)
        guess["Z"] = cubic(st["Z"][lo], st["Z"][hi], self._dZ(lo), self._dZ(hi))
        far, failed = self._newton_from(rows, guess, {k: np.abs(st[k][hi] - st[k][lo]) for k in ("p", "omega")})
        return np.r_[far, failed]

    def extend(self, rows, anchor):
        """Rows beyond the branch's last solved row ``anchor``: Newton from its tangent.

        A converged row is kept when it is near the prediction (as :meth:`warm`) or when the
        secant from the anchor lies between the tangents at both ends (in ``p`` and ``omega``:
        the same branch, its slope monotone in between; a branch growing faster than its
        tangent, e.g. towards ``p -> inf``, passes).  A row where Newton does not converge lies
        beyond the end of the continued branch (:data:`BEYOND_BALANCE_END_REASON`).  Returns
        the converged rows not kept (to be solved cold).
        """
        dY = self.Y[rows] - self.Y[anchor]
        st, T = self.st, self.tangent
        guess = {"sigma": np.zeros(rows.size), "Y": self.Y[rows].copy(),
                 "Z": st["Z"][anchor] + dY[:, None] * self._dZ(anchor)}
        for k, j in (("omega", 0), ("p", 1)):
            a = st[k][anchor]
            rate = dY * T[anchor, j] / a
            # growing away from 0: linear in 1/q, exact to first order and for q ~ 1/(Y_end - Y)
            # towards the end of a branch with q -> inf; else linear in q, never flipping its sign
            g = np.where((rate > 0) & (rate < 0.5), a / (1.0 - np.clip(rate, 0.0, 0.5)), a * (1.0 + rate))
            guess[k] = np.where(np.isfinite(g) & (g * a > 0), g, a)
        sol, conv, res = _newton(self.loop, guess, ("omega", "p"), 1.0, self.loop.amplitude_scale,
                                 maxiter=CONTINUATION_NEWTON_MAXITER)
        ok = np.nonzero(conv & (sol["omega"] > 0))[0]
        if not ok.size:
            return rows[:0]
        sub = {k: v[ok] for k, v in sol.items()}
        slope, tan = _derivatives(self.loop, sub, self.loop.amplitude_scale)
        keep = np.ones(ok.size, bool)
        for k, j in (("omega", 0), ("p", 1)):
            g, a = guess[k][ok], st[k][anchor[ok]]
            secant = (sub[k] - a) / dY[ok]
            lo, hi = np.minimum(T[anchor[ok], j], tan[:, j]), np.maximum(T[anchor[ok], j], tan[:, j])
            near = np.abs(sub[k] - g) <= np.maximum(WARM_START_ACCEPT * np.abs(g), np.abs(g - a))
            keep &= near | ((secant >= lo) & (secant <= hi))
        self.store(rows[ok[keep]], {k: v[keep] for k, v in sub.items()}, conv[ok[keep]], res[ok[keep]],
                   derivatives=(slope[keep], tan[keep]))
        return rows[ok[~keep]]


def _continue_edges(b, rows):
    """Continue the branch on ``rows`` (one level) from each valid row into an invalid neighbour.

    Waves, each vectorized over every edge of the valid rows: a row not valid next to a valid
    one is extended from it (:meth:`_Branch.extend`), once from each side, until no wave adds
    a row.  A row given up on a coarser level, farther from its anchor, is so retried from
    its nearest solved neighbour.
    """
    tried = np.zeros((rows.size, 2), bool)  # extended from the left / from the right neighbour
    while True:
        v = b.valid[rows]
        left = np.r_[False, v[:-1] & ~v[1:]] & ~tried[:, 0]
        right = np.r_[~v[:-1] & v[1:], False] & ~tried[:, 1]
        cand = np.nonzero(left | right)[0]
        if not cand.size:
            return
        from_left = left[cand]
        tried[cand[from_left], 0] = True
        tried[cand[~from_left], 1] = True
        anchor = rows[np.where(from_left, cand - 1, cand + 1)]
        b.cold(np.sort(b.extend(rows[cand], anchor)))


def _continued_balance(loop, Y, G, stride):
    """:func:`balance_at_amplitudes` by continuation along increasing amplitudes (its ``stride``).

    The coarsest level of :func:`_levels` is solved from the linearized loop.  On each finer
    level a new row lies between two rows of the coarser one: both valid, Newton from the
    cubic through their values and tangents; one valid (the edge of the branch), Newton from
    the valid one's tangent, and a row where it does not converge is beyond the branch's end;
    neither valid, not solved: no branch reaches it from the rows around it (both
    :data:`BEYOND_BALANCE_END_REASON`).  Then the level's edges are continued row by row
    (:func:`_continue_edges`).  A Newton result away from its prediction (another branch) is
    solved cold, as without continuation.
    """
    b = _Branch(loop, Y, G)
    levels = _levels(Y.size, stride)
    b.cold(levels[-1])
    for coarse, fine in zip(levels[:0:-1], levels[-2::-1]):
        new = np.setdiff1d(fine, coarse, assume_unique=True)
        j = np.searchsorted(coarse, new)
        lo, hi = coarse[j - 1], coarse[j]
        both, one = b.valid[lo] & b.valid[hi], b.valid[lo] != b.valid[hi]
        rejected = b.warm(new[both], lo[both], hi[both]) if both.any() else new[:0]
        if one.any():
            rejected = np.r_[rejected, b.extend(new[one], np.where(b.valid[lo], lo, hi)[one])]
        b.cold(np.sort(rejected))
        _continue_edges(b, fine)
    sol = _solution(b.st, b.valid, np.asarray(b.reason).astype(str), b.res, b.slope, b.tangent[:, 1])
    return _with_map_input(loop, sol)

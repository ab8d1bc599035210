"""The vehicle's branch followed through its turning points in ``Y_1`` (pseudo-arclength).

The continuation of :func:`~dfhunt.vehicle._balance.continuation` takes the leading wheelset's
amplitude ``Y_1`` as the parameter of the branch; where the branch turns back in ``Y_1`` (e.g.
the leading wheelset held by its flange while the trailing one and the frame keep growing) no
cycle continues it at a larger ``Y_1`` and that continuation stops, inside the validity.  From
there the branch is followed in its **pseudo-arclength** ``s``: the unknowns are the scaled

    x = (Y_1 / Y_s, V / V_0, omega / omega_0, Re Q', Im Q')

(``Y_s`` the model's amplitude scale, ``V_0``, ``omega_0`` the Hopf point's speed and frequency,
``Q'`` the free mode-shape entries), ``2n`` balance equations and one more,
``t . (x - x_a) = Delta s`` (``x_a`` the last cycle found, ``t`` the branch's unit tangent there,
the null vector of the balance's Jacobian), so that ``Y_1`` may fall as well as rise.  Steps are
solved in blocks of rows at once (each row its own ``Delta s`` from the same anchor), the block
doubling while every row converges near its prediction and the step halving where none does,
until a wheelset leaves its profile's validity (the end of the branch's valid part), the branch
returns to ``Y_1 = 0`` (another Hopf point of the centred vehicle, e.g. where the critical mode
restabilises: solved there exactly, the branch's last row and one of its speeds), the speed
exceeds :data:`ARCLENGTH_SPEED_FACTOR` times the Hopf speed, the leading wheelset comes to rest
(it is the reference), :data:`ARCLENGTH_MAX_ROWS` rows are taken, or no step converges (the
balance ends: a genuine balance end, as with saturated creep).

Every row of the branch -- the ``Y_1`` grid's and the arclength steps' -- gets the cumulative
scaled chord length ``s`` from the Hopf point (:func:`chord_lengths`), and any ``s`` between two
rows is solved with the chord of those rows as the extra equation (:func:`solve_on_branch`): the
diagram's folds are the roots of ``dV/ds`` (the sign of ``dV/ds`` from the tangent, since ``s``
is any increasing parameter of the branch), and stability by the slope rule is ``dV/ds > 0``
along the branch oriented from the Hopf point (it is ``dV/dY_1 > 0`` where ``Y_1`` rises and
stays right through a turning point in ``Y_1``, where the cycle's stability does not change).
"""

from __future__ import annotations

import numpy as np

from ._balance import BALANCE_RESIDUAL, BALANCE_XTOL, VehicleBalance

__all__ = ["ARCLENGTH_SPEED_FACTOR", "ARCLENGTH_MAX_ROWS", "ARCLENGTH_BLOCK", "follow_branch",
           "chord_lengths", "solve_on_branch", "SPEED_LIMIT_REASON", "REST_REASON", "ROWS_LIMIT_REASON",
           "TURNED_REASON", "HOPF_END_REASON"]

#: The branch is not followed beyond this multiple of the Hopf speed.
ARCLENGTH_SPEED_FACTOR = 3.0
#: Largest number of arclength rows after the ``Y_1`` grid.
ARCLENGTH_MAX_ROWS = 4000
#: Largest block of arclength rows solved at once.
ARCLENGTH_BLOCK = 64
#: Smallest step, as a fraction of the first one, before the branch is declared lost.
ARCLENGTH_MIN_STEP = 1.0 / 256
#: Largest step, as a multiple of the first one.
ARCLENGTH_MAX_STEP = 16.0
#: A row stays on the branch when its distance from its prediction (scaled) is below this share of
#: its step: further, Newton has jumped (to another branch, or across a fold of the hyperplane).
ARCLENGTH_JUMP = 0.5
#: Newton iterations per block of arclength rows.
ARCLENGTH_MAXITER = 12
#: Above this scaled size of a mode-shape entry the leading wheelset is (nearly) at rest.
ARCLENGTH_REST = 1e3

SPEED_LIMIT_REASON = (f"the branch is not followed beyond {ARCLENGTH_SPEED_FACTOR:g} times the Hopf speed "
                      "(it runs off to high speed inside the validity)")
REST_REASON = ("the leading wheelset comes to rest on the branch: it cannot be the reference of the "
               "continuation beyond here")
ROWS_LIMIT_REASON = f"the branch is not followed beyond {ARCLENGTH_MAX_ROWS} arclength steps"
#: The reason after the last row of a branch that returns to zero amplitude at another Hopf point
#: of the centred vehicle (its last row): a proper end of the branch, whose speed is a speed of the
#: diagram (``'hopf'``), not a balance end.
HOPF_END_REASON = ("the branch returns to zero amplitude at another Hopf point of the centred vehicle "
                   "(the previous row)")
TURNED_REASON = ("the harmonic balance finds no cycle continuing the branch beyond here (pseudo-arclength "
                 "continuation through the turning points of Y_1: the balance ends)")


class _Scaled:
    """The unknowns ``(Y_1, V, omega, Re Q', Im Q')`` scaled by ``(Y_s, V_0, omega_0, 1, ...)``."""

    def __init__(self, bal, v0, w0):
        k = bal.free.size
        self.bal = bal
        self.sc = np.r_[bal.model.amplitude_scale, v0, w0, np.ones(2 * k)]

    def x(self, Y1, V, W, Q):
        return np.concatenate([Y1[:, None], self.bal.pack(V, W, Q)], axis=1) / self.sc

    def parts(self, x):
        u = x * self.sc
        V, W, Q = self.bal.unpack(u[:, 1:])
        return u[:, 0], V, W, Q

    def system(self, x, normal, target):
        """The balance's real residual with the hyperplane ``normal . x = target`` appended, its
        scaled Jacobian ``(N, 2n + 1, 2n + 1)`` and the relative residual."""
        Y1, V, W, Q = self.parts(x)
        R, scale, J = self.bal.residual(Y1, V, W, Q, jacobian=True, amplitude_column=True)
        r = np.concatenate([R.real, R.imag, (np.einsum("nk,nk->n", normal, x) - target)[:, None]], axis=1)
        Js = np.concatenate([J * self.sc, normal[:, None, :]], axis=1)
        rel = np.linalg.norm(R, axis=-1) / scale
        return r, Js, rel

    def newton(self, x, normal, target, maxiter=ARCLENGTH_MAXITER):
        """Newton's method on every row at once; returns ``x, converged, tangent`` (the tangent
        ``dx/d target`` of each row from its last Jacobian)."""
        x = x.copy()
        N = x.shape[0]
        active = np.ones(N, dtype=bool)
        done = np.zeros(N, dtype=bool)
        tangent = np.full(x.shape, np.nan)
        e = np.zeros(x.shape[1])
        e[-1] = 1.0
        for _ in range(maxiter):
            idx = np.flatnonzero(active)
            if not idx.size:
                break
            with np.errstate(all="ignore"):
                r, J, rel = self.system(x[idx], normal[idx], target[idx])
                ok = np.all(np.isfinite(J), axis=(1, 2)) & np.all(np.isfinite(r), axis=1)
                dx = np.zeros_like(r)
                tan = np.full(r.shape, np.nan)
                if ok.any():
                    try:
                        sol = np.linalg.solve(J[ok], np.stack([-r[ok], np.broadcast_to(e, r[ok].shape)], -1))
                    except np.linalg.LinAlgError:
                        sol = np.linalg.pinv(J[ok]) @ np.stack([-r[ok], np.broadcast_to(e, r[ok].shape)], -1)
                    dx[ok], tan[ok] = sol[..., 0], sol[..., 1]
            x[idx] += np.where(ok[:, None], dx, 0.0)
            tangent[idx] = tan
            small = ok & (np.max(np.abs(dx), axis=1) < BALANCE_XTOL * np.maximum(np.max(np.abs(x[idx]), axis=1), 1.0))
            active[idx[~ok]] = False
            done[idx[small]] = True
            active[idx[small]] = False
        Y1, V, W, Q = self.parts(x)
        with np.errstate(all="ignore"):
            R, scale = self.bal.residual(Y1, np.where(V > 0, V, 1.0), W, Q, jacobian=False)
            rel = np.linalg.norm(R, axis=-1) / scale
        good = done & np.isfinite(rel) & (rel < BALANCE_RESIDUAL) & (V > 0) & (W > 0)
        return x, good, tangent


def _unit(t, orient):
    """Unit rows of ``t`` oriented like ``orient``."""
    t = t / np.linalg.norm(t, axis=-1, keepdims=True)
    return np.where((np.einsum("nk,nk->n", t, orient) < 0)[:, None], -t, t)


def follow_branch(model, Y1, V, W, Q, v0, w0):
    """The branch beyond its last two rows ``(Y1, V, W, Q)[-2:]`` in pseudo-arclength.

    Returns ``(Y1, V, W, Q, converged, reason)`` of the rows after them (the last one, not
    converged, carries why the branch is not followed further; or the first row that leaves a
    wheelset's validity, converged, where the branch's valid part ends).
    """
    bal = VehicleBalance(model)
    S = _Scaled(bal, v0, w0)
    xs = S.x(Y1[-2:], V[-2:], W[-2:], Q[-2:])
    h0 = float(np.linalg.norm(xs[1] - xs[0]))
    limits = np.array([p.max_amplitude for p in model.profiles])
    anchor, orient = xs[1], (xs[1] - xs[0]) / h0
    t = _tangent(S, anchor, orient)
    h, m = h0, 4
    rows, reason = [], TURNED_REASON
    while True:
        k = np.arange(1, m + 1)
        target = np.full(m, anchor @ t) + k * h
        x, ok, tan = S.newton(anchor + (k * h)[:, None] * t, np.broadcast_to(t, (m, t.size)), target)
        pred = anchor + (k * h)[:, None] * t
        ok &= np.linalg.norm(x - pred, axis=1) <= ARCLENGTH_JUMP * k * h
        take = int(np.argmin(ok)) if not ok.all() else m
        if take == 0:
            if h <= ARCLENGTH_MIN_STEP * h0:
                break
            h, m = 0.5 * h, 1
            continue
        x = x[:take]
        y1, v, w, q = S.parts(x)
        stop, why = _stop(bal, y1, v, q, limits, v0, len(rows))
        if stop < take:  # a row ends the branch's valid part (kept) or beyond the speed limit (not)
            keep = stop + 1 if why is None else stop
            rows.extend(x[:keep])
            reason = why
            break
        rows.extend(x)
        anchor = x[-1]
        t = _unit(tan[take - 1][None], t[None])[0]
        if take == m:
            m = min(2 * m, ARCLENGTH_BLOCK)
            h = min(2.0 * h, ARCLENGTH_MAX_STEP * h0) if m == ARCLENGTH_BLOCK else h
        else:
            m = max(1, take)
    X = np.array(rows).reshape(-1, xs.shape[1])
    if reason == HOPF_END_REASON:  # back at zero amplitude: the other Hopf point, solved at Y_1 = 0
        X, reason = _hopf_end(S, X, xs[1])
    y1, v, w, q = S.parts(X)
    conv = np.ones(X.shape[0], dtype=bool)
    why = np.full(X.shape[0], "", dtype=object)
    if reason is not None:  # a closing row that carries why the branch ends here
        y1, v, w = (np.r_[a, np.nan] for a in (y1, v, w))
        q = np.concatenate([q, np.full((1, q.shape[1]), np.nan, dtype=complex)])
        conv, why = np.append(conv, False), np.append(why, np.array([reason], dtype=object))
    return y1, v, w, q, conv, why.astype(str)


def _hopf_end(S, X, before):
    """The rows with the Hopf point where the branch returns to ``Y_1 = 0`` appended (the balance at
    ``Y_1 = 0``, Newton from the last row, or ``before`` without one: the centred vehicle's
    eigenproblem), and the reason."""
    _, V, W, Q = S.parts(X[-1:] if X.shape[0] else before[None])
    v, w, q, ok = S.bal.newton(np.zeros(1), V, W, Q)
    if not ok[0]:
        return X, TURNED_REASON
    return np.concatenate([X, S.x(np.zeros(1), v, w, q)]), HOPF_END_REASON


def _tangent(S, x, orient):
    """The unit tangent of the branch at ``x`` (a solved row), oriented like ``orient``."""
    _, J, _ = S.system(x[None], orient[None], np.array([orient @ x]))
    e = np.zeros(x.size)
    e[-1] = 1.0
    return _unit(np.linalg.solve(J, e[None, :, None])[..., 0], orient[None])[0]


def _stop(bal, Y1, V, Q, limits, v0, done):
    """``(index, reason)`` of the first row ending the branch (``reason`` None: it leaves the validity
    there and is kept), or ``(len, None)``."""
    amps = bal.amplitudes(Y1, Q)
    checks = [(np.any(amps > limits, axis=1), None), (V > ARCLENGTH_SPEED_FACTOR * v0, SPEED_LIMIT_REASON),
              (np.max(np.abs(Q), axis=1) > ARCLENGTH_REST, REST_REASON), (Y1 <= 0, HOPF_END_REASON),
              (done + np.arange(1, Y1.size + 1) > ARCLENGTH_MAX_ROWS, ROWS_LIMIT_REASON)]
    first, why = Y1.size, None
    for hit, reason in checks:  # the few stop conditions: the earliest row wins
        if hit.any() and int(np.argmax(hit)) < first:
            first, why = int(np.argmax(hit)), reason
    return first, why


def chord_lengths(model, Y1, V, W, Q, v0, w0):
    """Cumulative scaled chord length ``s`` of the rows (NaN rows carry the last length) and the
    rows' scaled unknowns."""
    S = _Scaled(VehicleBalance(model), v0, w0)
    x = S.x(Y1, V, W, Q)
    d = np.linalg.norm(np.diff(x, axis=0), axis=1)
    return np.r_[0.0, np.cumsum(np.where(np.isfinite(d), d, 0.0))], x


def solve_on_branch(model, s, grid_s, grid_x, v0, w0):
    """``Y_1, V, omega, Q, dV/ds, converged`` at arclengths ``s`` on the branch of the rows
    ``grid_x`` (scaled unknowns of :func:`chord_lengths`, valid rows only, at ``grid_s``): each
    ``s`` solved with the chord of its two rows as the extra equation (module docstring)."""
    S = _Scaled(VehicleBalance(model), v0, w0)
    s = np.atleast_1d(np.asarray(s, dtype=float))
    j = np.clip(np.searchsorted(grid_s, s, side="right") - 1, 0, grid_s.size - 2)
    x0, x1 = grid_x[j], grid_x[j + 1]
    span = grid_s[j + 1] - grid_s[j]
    f = (s - grid_s[j]) / span
    c = x1 - x0
    x, ok, tan = S.newton(x0 + f[:, None] * c, c, np.einsum("nk,nk->n", c, x0) + f * np.einsum("nk,nk->n", c, c))
    Y1, V, W, Q = S.parts(x)
    slope = tan[:, 1] * S.sc[1] / span * np.einsum("nk,nk->n", c, c)
    return Y1, V, W, Q, slope, ok

"""The vehicle's harmonic balance: each wheelset's blocks at its own amplitude.

A first-harmonic cycle of the quasi-linear vehicle with the leading wheelset at amplitude
``Y_1`` is ``q(t) = Re(Y_1 Q e^{j omega t})`` with ``Q`` the complex mode shape of every
coordinate, ``Q_{y_1} = 1`` (the amplitude and phase reference).  Every wheelset ``i`` sees
its own amplitude ``Y_i = Y_1 |Q_{y_i}|``, and its profile terms and lateral blocks are their
describing functions there (:meth:`VehicleHuntingModel.gains`).  The balance is

    (-omega^2 M + j omega C(V) + K(V, Y_1 |Q_y|)) Q = 0,

``n`` complex equations (``n`` coordinates) in the ``2n`` real unknowns ``V``, ``omega`` and
the ``n - 1`` free complex entries of ``Q``: for every ``Y_1`` the speed ``V(Y_1)``, the
frequency and the other wheelsets' (and bodies') amplitudes and phases.  It is the statement
that ``A(V, Y)`` has the pair ``+-j omega`` whose eigenvector gives back the amplitudes
``Y_i / Y_1 = |Q_{y_i}|`` (a fixed point), solved by Newton's method on all unknowns at once
with the analytic Jacobian (the describing functions' slopes by forward differences),
vectorized over amplitudes.

The branch is a continuation in ``Y_1`` from the Hopf point: at ``Y_1 = 0`` the balance is the
linear eigenproblem of the profile-linearised vehicle (started from
:func:`~dfhunt.vehicle.vehicle_linear_stability`); then blocks of amplitudes of doubling size
(at most :data:`CONTINUATION_BLOCK`) are solved at once, each warm-started by extrapolating the
last solved amplitudes (halved where a row does not converge) -- the loop is over blocks, not
amplitudes.  Where the branch turns back in ``Y_1`` this continuation stops; the branch goes on in
pseudo-arclength (:mod:`dfhunt.vehicle._arclength`, with the residual's ``Y_1`` column).  With
saturated creep each wheelset's creep forces enter through its own radial map at its own input
(:mod:`dfhunt.vehicle._saturation`).
"""

from __future__ import annotations

import math

import numpy as np

from ._saturation import CreepSaturation

__all__ = ["CONTINUATION_BLOCK", "BALANCE_XTOL", "BALANCE_RESIDUAL", "HOPF_MODE_FLOOR"]

#: Largest block of amplitudes solved at once in the continuation.
CONTINUATION_BLOCK = 256
#: Newton stops when every relative update is below this (quadratic convergence: the last
#: update leaves an error at rounding).
BALANCE_XTOL = 1e-11
#: A relative residual at which a row has converged without a further step (rounding level).
BALANCE_EXACT = 1e-15
#: Newton iterations per block.
BALANCE_MAXITER = 30
#: After this many iterations a row whose relative residual is above :data:`BALANCE_GIVE_UP` is
#: dropped (Newton converges quadratically from a good warm start: it is not coming).
BALANCE_PATIENCE = 8
BALANCE_GIVE_UP = 1e-6
#: Largest relative residual ``|D Q| / (|D| |Q|)`` accepted as a cycle.
BALANCE_RESIDUAL = 1e-10
#: Relative step of the describing functions' forward differences (of the amplitude scale).
DF_REL_STEP = 1e-7
#: Below this share of the largest wheelset amplitude, the leading wheelset does not move in the
#: Hopf mode and cannot be the continuation's reference.
HOPF_MODE_FLOOR = 1e-6


class VehicleBalance:
    """The residual and Jacobian of the balance for one model (module docstring)."""

    def __init__(self, model):
        v = model.vehicle
        self.model, self.vehicle = model, v
        coords = v.coordinates
        self.iy = np.array([coords.index(f"y_{w.name}") for w in v.wheelsets])
        self.ip = np.array([coords.index(f"psi_{w.name}") for w in v.wheelsets])
        self.ref = int(self.iy[0])
        self.n = len(coords)
        self.free = np.array([k for k in range(self.n) if k != self.ref])
        w = v.wheelsets
        self.yaw_gain = np.array([2.0 * p.f11 * p.l / p.r0 for p in w])
        self.Cs = v.suspension[1]
        self.h = DF_REL_STEP * model.amplitude_scale
        self.creep = CreepSaturation(model) if not model.creep.is_linear else None

    def amplitudes(self, Y1, Q):
        """Every wheelset's amplitude ``|Y_1| |Q_{y_i}|`` (length), shape ``(N, wheelsets)`` (a
        Newton step of the arclength continuation may take ``Y_1`` through 0: the balance is even)."""
        return np.abs(Y1)[:, None] * np.abs(Q[:, self.iy])

    def residual(self, Y1, V, W, Q, jacobian=True, amplitude_column=False):
        """``R = D Q`` (plus the creep saturation's part), its scale and, with ``jacobian``, the
        real Jacobian in ``(V, omega, Re Q', Im Q')`` -- with ``amplitude_column`` in ``(Y_1, V,
        omega, Re Q', Im Q')`` (the pseudo-arclength continuation's unknowns)."""
        model = self.model
        amps = self.amplitudes(Y1, Q)
        gains = model.gains(amps)
        # a row outside the DFs' domain (NaN gains, e.g. beyond a contact table) or with a
        # speed <= 0 has no residual: NaN, so that Newton drops it instead of raising
        bad = ~(np.all(np.isfinite(np.stack(gains)), axis=(0, 2)) & (V > 0) & np.isfinite(W)
                & np.all(np.isfinite(Q), axis=1))
        if bad.any():
            gains = tuple(np.where(bad[:, None], 0.0, g) for g in gains)
            V = np.where(bad, 1.0, V)
        m, C, K = self.vehicle.matrices(V, *gains)
        Wc = W[:, None, None]
        D = -Wc**2 * np.diag(m) + 1j * Wc * C + K
        R = np.einsum("nij,nj->ni", D, Q)
        scale = np.linalg.norm(D, axis=(-2, -1)) * np.linalg.norm(Q, axis=-1)
        sat = None
        if self.creep is not None:
            sat = self.creep.terms(self, Y1, V, W, Q, gains[0], jacobian)
            R = R + sat[0]
        R[bad] = np.nan
        if not jacobian:
            return R, scale
        cols = [1j * W[:, None] * np.einsum("nij,nj->ni", -(C - self.Cs) / V[:, None, None], Q),
                np.einsum("nij,nj->ni", -2.0 * W[:, None, None] * np.diag(m) + 1j * C, Q)]
        dK, da = self._gain_slopes(amps, gains, Q)  # (N, wheelsets, n): d(K Q)/dY_i; d alpha/dY_i
        res, ims = [], []
        for k in self.free:  # the few coordinates: real and imaginary part of each
            base = D[:, :, k]
            re, im = base.copy(), 1j * base
            hit = np.flatnonzero(self.iy == k)
            if hit.size:  # a wheelset's lateral entry: its amplitude Y_1 |Q_k| moves its gains
                i = int(hit[0])
                mag = np.abs(Q[:, k])
                with np.errstate(invalid="ignore", divide="ignore"):
                    ur = np.where(mag > 0, Q[:, k].real / mag, 0.0)
                    ui = np.where(mag > 0, Q[:, k].imag / mag, 0.0)
                re = re + dK[:, i] * (Y1 * ur)[:, None]
                im = im + dK[:, i] * (Y1 * ui)[:, None]
            res.append(re)
            ims.append(im)
        lead = []
        if amplitude_column:  # d(K Q)/dY_1 through every Y_i = Y_1 |Q_{y_i}|
            lead = [np.einsum("nwj,nw->nj", dK, np.abs(Q[:, self.iy]))]
        Jc = np.stack(lead + cols + res + ims, axis=-1)  # (N, n, columns) complex residual per real unknown
        if sat is not None:
            Jc = Jc + self.creep.columns(self, Y1, V, W, Q, gains[0], da, sat[1], amplitude_column)
        J = np.concatenate([Jc.real, Jc.imag], axis=1)
        return R, scale, J

    def _gain_slopes(self, amps, gains, Q):
        """``d(K Q)/dY_i`` of every wheelset, and ``d alpha_i/dY_i``: forward differences of its
        describing functions from the gains already evaluated (the Jacobian's accuracy only sets
        Newton's rate)."""
        N, nw = amps.shape
        out = np.zeros((N, nw, self.n), dtype=complex)
        slopes = np.zeros((N, nw))
        h = self.h
        for i in range(nw):  # a few wheelsets
            up = self.model.wheelset_gains(i, amps[:, i] + h)
            da, dkg, dka = ((u - g[:, i]) / h for u, g in zip(up, gains))
            qy, qp = Q[:, self.iy[i]], Q[:, self.ip[i]]
            out[:, i, self.iy[i]] = dkg * qy
            out[:, i, self.ip[i]] = self.yaw_gain[i] * da * qy - dka * qp
            slopes[:, i] = da
        return out, slopes

    def pack(self, V, W, Q):
        F = Q[:, self.free]
        return np.concatenate([V[:, None], W[:, None], F.real, F.imag], axis=1)

    def unpack(self, u):
        k = self.free.size
        Q = np.zeros((u.shape[0], self.n), dtype=complex)
        Q[:, self.ref] = 1.0
        Q[:, self.free] = u[:, 2:2 + k] + 1j * u[:, 2 + k:]
        return u[:, 0], u[:, 1], Q

    def newton(self, Y1, V, W, Q):
        """Newton's method on every row at once; returns ``V, W, Q, converged``."""
        u = self.pack(V, W, Q)
        active = np.ones(u.shape[0], dtype=bool)
        for it in range(BALANCE_MAXITER):
            idx = np.flatnonzero(active)
            if not idx.size:
                break
            Vi, Wi, Qi = self.unpack(u[idx])
            with np.errstate(all="ignore"):
                R, scale, J = self.residual(Y1[idx], Vi, Wi, Qi)
                exact = np.linalg.norm(R, axis=-1) <= BALANCE_EXACT * scale
                r = np.concatenate([R.real, R.imag], axis=1)
                ok = np.all(np.isfinite(J), axis=(1, 2)) & np.all(np.isfinite(r), axis=1)
                du = np.zeros_like(r)
                if ok.any():
                    try:
                        du[ok] = -np.linalg.solve(J[ok], r[ok][..., None])[..., 0]
                    except np.linalg.LinAlgError:  # an exactly singular row: least squares
                        du[ok] = -(np.linalg.pinv(J[ok]) @ r[ok][..., None])[..., 0]
            # cap the speed and frequency steps at half their value
            for c in (0, 1):
                lim = 0.5 * np.abs(u[idx, c])
                du[:, c] = np.clip(du[:, c], -lim, lim)
            u[idx] += np.where(ok[:, None], du, 0.0)
            size = np.maximum(np.abs(u[idx]), 1.0)
            small = (np.max(np.abs(du) / size, axis=1) < BALANCE_XTOL) | exact
            bad = ~ok | ~np.all(np.isfinite(u[idx]), axis=1) | (u[idx, 0] <= 0)
            if it >= BALANCE_PATIENCE:  # a row still far from a solution is not converging
                bad |= ~(np.linalg.norm(R, axis=-1) <= BALANCE_GIVE_UP * scale)
            active[idx[small | bad]] = False
        V, W, Q = self.unpack(u)
        with np.errstate(all="ignore"):
            R, scale = self.residual(Y1, np.where(V > 0, V, 1.0), W, Q, jacobian=False)
            rel = np.linalg.norm(R, axis=-1) / scale
        good = np.isfinite(rel) & (rel < BALANCE_RESIDUAL) & (V > 0) & np.all(np.isfinite(u), axis=1)
        # the frequency's sign is a convention: omega > 0 (conjugate mode)
        neg = W < 0
        W = np.where(neg, -W, W)
        Q = np.where(neg[:, None], np.conj(Q), Q)
        return V, W, Q, good


def hopf_start(model):
    """``(V0, omega0, Q0)`` of the Hopf point: the profile-linearised vehicle's critical mode.

    Raises ``ValueError`` when the vehicle has no Hopf point or its critical mode leaves the
    leading wheelset at rest (it cannot be the continuation's reference).
    """
    from ._linear import vehicle_linear_stability

    v = model.vehicle
    a, kg, ka = (g[0] for g in model.gains(np.zeros((1, model.wheelsets))))
    if not np.all(a > 0):
        raise ValueError(f"the profile has centred conicity {float(a.min()):.4g} <= 0 on a wheelset "
                         f"of {v.name!r}: the centred vehicle has no kinematic oscillation and no Hopf "
                         "point to start the cycles from; use a profile with Delta_r'(0) > 0.")
    lin = vehicle_linear_stability(v, a, lateral_stiffness=kg, yaw_stiffness=ka)
    if lin.kind != "hopf":
        raise ValueError(f"vehicle {v.name!r} on this profile has no Hopf point ({lin.kind}); the "
                         "describing-function branch starts at one.")
    shape = np.array([lin.mode_shape[q] for q in v.coordinates])
    bal = VehicleBalance(model)
    ys = np.abs(shape[bal.iy])
    if ys[0] < HOPF_MODE_FLOOR * ys.max():
        raise ValueError(
            f"the critical mode of {v.name!r} at its Hopf point ({lin.critical_speed:.6g} "
            f"{lin.units['critical_speed']}) leaves the leading wheelset at rest (|y_1| = "
            f"{ys[0] / ys.max():.2g} of the largest wheelset amplitude): the continuation in the "
            "leading wheelset's amplitude cannot follow it; list the wheelset that moves first.")
    return lin.critical_speed, lin.oscillation_frequency, shape / shape[bal.ref]


def continuation(model, Y):
    """``V, omega, Q, converged`` along the increasing amplitudes ``Y`` (length, ``Y[0] = 0``
    allowed) from the Hopf point (module docstring)."""
    bal = VehicleBalance(model)
    N = Y.size
    V, W = np.full(N, np.nan), np.full(N, np.nan)
    Q = np.full((N, bal.n), np.nan, dtype=complex)
    conv = np.zeros(N, dtype=bool)
    v0, w0, q0 = hopf_start(model)
    known_y, known = [0.0], [bal.pack(np.array([v0]), np.array([w0]), q0[None])[0]]
    i, size = 0, 1
    while i < N:
        rows = np.arange(i, min(N, i + size))
        guess = _extrapolate(np.array(known_y), np.array(known), Y[rows])
        v, w, q, ok = bal.newton(Y[rows], *bal.unpack(guess))
        ok &= _continuous(v, guess[:, 0])
        first_bad = int(np.argmin(ok)) if not ok.all() else rows.size
        if first_bad == 0:
            if size == 1:
                break  # the branch is lost here: every further row is left unsolved
            size = max(1, size // 4)
            continue
        take = rows[:first_bad]
        V[take], W[take], Q[take], conv[take] = v[:first_bad], w[:first_bad], q[:first_bad], True
        known_y = (known_y + list(Y[take]))[-2:]
        known = (known + list(bal.pack(V[take], W[take], Q[take])))[-2:]
        i = int(take[-1]) + 1
        # a row that failed: the next block starts there with one row (then doubles again)
        size = min(CONTINUATION_BLOCK, size * 2) if first_bad == rows.size else 1
    return V, W, Q, conv


def _extrapolate(ys, us, Y):
    """Linear extrapolation of the unknowns from the last (one or two) solved amplitudes."""
    if ys.size < 2 or ys[-1] == ys[-2]:
        return np.repeat(us[-1:], Y.size, axis=0)
    slope = (us[-1] - us[-2]) / (ys[-1] - ys[-2])
    return us[-1] + (Y - ys[-1])[:, None] * slope


def _continuous(V, predicted):
    """A row stays on the branch when its speed is within 25 % of the prediction (no jump)."""
    return np.abs(V - predicted) <= 0.25 * np.abs(predicted)


def solve_at(model, Y, grid_Y, grid_u):
    """``V, omega, Q, converged`` at any amplitudes ``Y``, warm-started from a solved grid."""
    bal = VehicleBalance(model)
    ok = np.all(np.isfinite(grid_u), axis=1)
    gy, gu = grid_Y[ok], grid_u[ok]
    guess = np.stack([np.interp(Y, gy, gu[:, c]) for c in range(gu.shape[1])], axis=1)
    return bal.newton(np.asarray(Y, dtype=float), *bal.unpack(guess))


def packed(model, V, W, Q):
    """The unknowns of the balance as one real array per row (``solve_at``'s grid)."""
    return VehicleBalance(model).pack(V, W, Q)


def other_modes_stable(model, Y1, V, W, Q):
    """Whether every eigenvalue of ``A(V, Y)`` but the cycle's pair ``+-j omega`` has a real part
    <= 0 (to rounding).

    The slope rule of the diagram's stability (``dV/dY_1 > 0``) presumes it; a row where another
    mode of the quasi-linear vehicle is unstable holds an unstable cycle whatever the slope.  A
    mode at rounding of zero is another mode at its own boundary (e.g. a second identical
    wheelset at the Hopf point), not unstable.  With saturated creep ``A`` has each wheelset's
    creep forces at their equivalent gain on the cycle
    (:meth:`~dfhunt.vehicle._saturation.CreepSaturation.equivalent_gains`).
    """
    bal = VehicleBalance(model)
    ok = np.isfinite(V)
    out = np.zeros(V.shape, dtype=bool)
    if not ok.any():
        return out
    amps = bal.amplitudes(Y1[ok], Q[ok])
    if bal.creep is None:
        A = model.state_matrix(V[ok], amps)
    else:
        A = bal.creep.state_matrix(bal, Y1[ok], V[ok], W[ok], Q[ok], model.gains(amps))
    ev = np.linalg.eigvals(A)
    rows = np.arange(ev.shape[0])
    others = np.ones(ev.shape, dtype=bool)
    for sign in (1.0, -1.0):  # drop the cycle's pair: the eigenvalues nearest +j omega, -j omega
        others[rows, np.argmin(np.abs(ev - sign * 1j * W[ok, None]), axis=-1)] = False
    tol = 1e-9 * np.max(np.abs(ev), axis=-1)
    out[ok] = np.max(np.where(others, ev.real, -np.inf), axis=-1) <= tol
    return out


def mode_dict(vehicle, Y1, Q) -> dict:
    """``{coordinate: (amplitude, phase in degrees)}`` of one cycle (length or rad; phase relative
    to the leading wheelset's lateral displacement)."""
    return {c: (float(Y1 * abs(q)), float(math.degrees(np.angle(q))))
            for c, q in zip(vehicle.coordinates, Q)}

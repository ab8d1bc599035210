"""Each wheelset's creep saturation in the vehicle's harmonic balance, at its own amplitude.

With a saturating creep law (``creep="she:0.3"``) the creep forces of wheelset ``i`` are not the
linear ``2 f22 xi_y``, ``2 f11 l xi_x`` of :meth:`Vehicle.matrices` but those of the radial
saturation of its two normalised creepages (the single wheelset's loop,
:func:`dfhunt.wheelset.creep._balance.creep_loop`): on the cycle ``q = Re(Y_1 Q e^{j omega t})``
its map input is the phasor pair

.. math::

    U_i = \\frac{1}{\\mu N_i}\\begin{pmatrix} f_{11}\\,(j\\omega\\,l\\,Q_{\\psi_i}/V
          + \\alpha_i^*(Y_i)\\,Q_{y_i}/r_0) \\\\ f_{22}\\,(j\\omega\\,Q_{y_i}/V - Q_{\\psi_i})\\end{pmatrix}
    \\quad\\text{(per unit } Y_1\\text{)},

``mu N_i = mu W_i / 2`` its Coulomb limit (or the creep model's ``normal_force``), and the first
harmonic ``Phi(Y_1 U_i) / Y_1`` of the creep law's radial map
(:class:`~dfhunt.engine.vector_maps.RadialMap`, exact quadrature on the ellipse) replaces
``U_i``: the balance becomes

    D(V, omega, Y) Q + sum_i B_i (Phi(Y_1 U_i) / Y_1 - U_i) = 0,

``B_i`` putting ``2 mu N_i`` times the lateral channel into ``y_i`` and ``2 l mu N_i`` times the
longitudinal one into ``psi_i``.  With the linear law (``Phi(U) = U``) the extra term vanishes:
the linear-creep balance; as ``Y_1 -> 0`` it vanishes to second order (``S'(0) = 1``), so the
Hopf point does not move.  Every wheelset's map is evaluated at its own input in one quadrature
call (all rows and wheelsets at once), with the map's exact Jacobian for Newton's method.
"""

from __future__ import annotations

import numpy as np

__all__ = ["CreepSaturation"]


class CreepSaturation:
    """The creep-saturation terms of the balance and their Jacobian columns (module docstring)."""

    def __init__(self, model):
        from ..wheelset.creep._balance import creep_saturation_map

        creep = model.creep
        ws = model.vehicle.wheelsets
        self.map = creep_saturation_map(creep)
        self.s0 = float(self.map.linearization()[0, 0])
        get = lambda name: np.array([float(getattr(w, name)) for w in ws])  # noqa: E731
        self.f11, self.f22, self.r0, self.l = get("f11"), get("f22"), get("r0"), get("l")
        normal = 0.5 * get("load") if creep.normal_force is None else np.full(len(ws), float(creep.normal_force))
        self.mu_n = creep.mu * normal

    def inputs(self, bal, V, W, Q, alpha):
        """The map inputs ``U`` per unit ``Y_1``, shape ``(N, wheelsets, 2)`` (module docstring)."""
        qy, qp = Q[:, bal.iy], Q[:, bal.ip]
        jw = (1j * W / V)[:, None]
        U = np.empty(qy.shape + (2,), dtype=complex)
        U[..., 0] = self.f11 * (jw * self.l * qp + alpha * qy / self.r0) / self.mu_n
        U[..., 1] = self.f22 * (jw * qy - qp) / self.mu_n
        return U

    def harmonic(self, Y1, U, jacobian):
        """``Phi(Y_1 U) / Y_1`` and its Jacobian ``(N, wheelsets, 2, 4)`` in ``(Re U, Im U)``
        (the linearization ``S'(0) U`` at ``Y_1 = 0``)."""
        N, nw, _ = U.shape
        phi = self.s0 * U
        eye = np.concatenate([np.eye(2), 1j * np.eye(2)], axis=-1)
        jac = np.broadcast_to(self.s0 * eye, (N, nw, 2, 4)).astype(complex)
        pos = (Y1 > 0) & np.all(np.isfinite(U), axis=(1, 2))
        if pos.any():
            y = Y1[pos][:, None, None]
            out = self.map.first_harmonic((y * U[pos]).reshape(-1, 2), jacobian=jacobian)
            ph, jc = out if jacobian else (out, None)
            phi[pos] = ph.reshape(-1, nw, 2) / y
            if jacobian:
                jac[pos] = jc.reshape(-1, nw, 2, 4)
        return phi, jac

    def _into(self, bal, G):
        """``sum_i B_i G_i``: ``(..., wheelsets, 2)`` creep-force channels onto the ``n`` coordinates."""
        out = np.zeros(G.shape[:-2] + (bal.n,), dtype=complex)
        out[..., bal.iy] += 2.0 * self.mu_n * G[..., 1]
        out[..., bal.ip] += 2.0 * self.l * self.mu_n * G[..., 0]
        return out

    def terms(self, bal, Y1, V, W, Q, alpha, jacobian):
        """The residual's creep-saturation part ``(N, n)`` and what :meth:`columns` needs."""
        U = self.inputs(bal, V, W, Q, alpha)
        phi, jac = self.harmonic(Y1, U, jacobian)
        return self._into(bal, phi - U), (U, phi, jac)

    @staticmethod
    def _apply(jac, dU):
        """``J_re Re dU + J_im Im dU`` of every wheelset: ``jac (N, w, 2, 4)``, ``dU (N, c, w, 2)``."""
        return (np.einsum("nwkl,ncwl->ncwk", jac[..., :2], dU.real)
                + np.einsum("nwkl,ncwl->ncwk", jac[..., 2:], dU.imag))

    def columns(self, bal, Y1, V, W, Q, alpha, dalpha, parts, amplitude_column):
        """The creep part of the Jacobian's complex columns, ``(N, n, columns)`` in the order of
        :meth:`~dfhunt.vehicle._balance.VehicleBalance.residual` (``Y_1`` first with ``amplitude_column``)."""
        U, phi, jac = parts
        N, nw = U.shape[:2]
        qy, qp = Q[:, bal.iy], Q[:, bal.ip]
        a = self.f11 / self.mu_n
        b = self.f22 / self.mu_n
        Vc, Wc = V[:, None], W[:, None]
        # map inputs' derivatives: the speed, the frequency, then Re and Im of every free Q entry
        dV = np.stack([a * (-1j * Wc * self.l * qp / Vc**2), b * (-1j * Wc * qy / Vc**2)], -1)
        dW = np.stack([a * (1j * self.l * qp / Vc), b * (1j * qy / Vc)], -1)
        cols = [dV, dW]
        mag = np.abs(qy)
        with np.errstate(invalid="ignore", divide="ignore"):
            unit = np.where(mag > 0, qy / np.where(mag > 0, mag, 1.0), 0.0)
        for part in (1.0, 1j):  # Re Q_k, then Im Q_k
            for k in bal.free:
                d = np.zeros((N, nw, 2), dtype=complex)
                hit_y, hit_p = np.flatnonzero(bal.iy == k), np.flatnonzero(bal.ip == k)
                for i in hit_y:  # the lateral entry: the creepages, and alpha_i through Y_i
                    dY = Y1 * (unit[:, i].real if part == 1.0 else unit[:, i].imag)
                    d[:, i, 0] = a[i] * (part * alpha[:, i] + qy[:, i] * dalpha[:, i] * dY) / self.r0[i]
                    d[:, i, 1] = b[i] * part * 1j * W / V
                for i in hit_p:
                    d[:, i, 0] = a[i] * part * 1j * W * self.l[i] / V
                    d[:, i, 1] = -b[i] * part
                cols.append(d)
        dU = np.stack(cols, axis=1)  # (N, columns, wheelsets, 2)
        eye = np.concatenate([np.eye(2), 1j * np.eye(2)], axis=-1)
        G = self._apply(jac - eye, dU)
        if amplitude_column:  # alpha_i through Y_i = Y_1 |Q_{y_i}|, and Phi(Y_1 U) / Y_1 at fixed U
            dA = np.zeros((N, 1, nw, 2), dtype=complex)
            dA[:, 0, :, 0] = a * qy * dalpha * mag / self.r0
            gy = self._apply(jac - eye, dA)[:, 0]
            pos = Y1 > 0
            with np.errstate(invalid="ignore", divide="ignore"):
                explicit = (self._apply(jac, U[:, None])[:, 0] - phi) / np.where(pos, Y1, 1.0)[:, None, None]
            gy = gy + np.where(pos[:, None, None], explicit, 0.0)
            G = np.concatenate([gy[:, None], G], axis=1)
        return np.moveaxis(self._into(bal, G), 1, 2)

    def equivalent_gains(self, bal, Y1, V, W, Q, alpha):
        """Each wheelset's equivalent creep gain on the cycle, ``Re(U^H Phi) / |U|^2`` (1; ``S'(0)``
        for a wheelset at rest), shape ``(N, wheelsets)``: the least-squares scalar gain of its
        saturation's first harmonic, the vector analogue of a SISO describing function."""
        U = self.inputs(bal, V, W, Q, alpha)
        phi, _ = self.harmonic(Y1, U, False)
        den = np.sum(np.abs(U) ** 2, axis=-1)
        num = np.sum(np.conj(U) * phi, axis=-1).real
        with np.errstate(invalid="ignore", divide="ignore"):
            return np.where(den > 0, num / np.where(den > 0, den, 1.0), self.s0)

    def state_matrix(self, bal, Y1, V, W, Q, gains):
        """``A`` of the quasi-linear vehicle with every wheelset's creep forces scaled by its
        :meth:`equivalent_gains` (the other modes' test of the diagram's stability)."""
        eps = self.equivalent_gains(bal, Y1, V, W, Q, gains[0])
        m, C, K = bal.vehicle.matrices(V, *gains)
        cut = 1.0 - eps
        Vw = V[:, None]
        iy, ip = bal.iy, bal.ip
        C[:, iy, iy] -= cut * 2.0 * self.f22 / Vw
        C[:, ip, ip] -= cut * 2.0 * self.f11 * self.l**2 / Vw
        K[:, iy, ip] += cut * 2.0 * self.f22
        K[:, ip, iy] -= cut * 2.0 * self.f11 * self.l * gains[0] / self.r0
        return bal.vehicle.first_order(m, C, K)

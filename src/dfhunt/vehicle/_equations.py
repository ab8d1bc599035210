"""The nonlinear equations of motion of a vehicle: ``M q'' + C_s q' + K_s q + f_w(q, q', V) = 0``.

The suspension gives the linear terms ``K_s q + C_s q'`` (:attr:`Vehicle.suspension`); every
wheelset ``i`` adds, at its lateral and yaw coordinates, the terms of the single wheelset's
equations (report Section 2, :mod:`dfhunt.wheelset.time_domain`) with **its own** profile, lateral
blocks (e.g. a flange deadband) and creep coefficients:

.. math::

    f_{y_i} = \\frac{2 f_{22}}{V} \\dot y_i - 2 f_{22} \\psi_i + F_{g,i}(y_i) + \\sum_k F_{k,i}(y_i)

    f_{\\psi_i} = \\frac{2 f_{11} l^2}{V} \\dot\\psi_i + \\frac{2 f_{11} l}{r_0}\\frac{\\Delta r_i(y_i)}{2}
        - K_{a,i}(y_i)\\,\\psi_i

(with creep saturation the creep terms become ``2 f22 xi_y eps`` and ``2 f11 l xi_x eps``, the
saturation factor of each wheelset at its own creepages and its own ``mu N``,
:func:`dfhunt.wheelset.time_domain.saturated_creep_forces`).  Replacing ``Delta_r/2`` by
``alpha y``, ``F_g`` by ``K_g y`` and ``K_a`` by a constant gives :meth:`Vehicle.state_matrix`
exactly; the one-wheelset vehicle gives :class:`~dfhunt.wheelset.time_domain.WheelsetEquations`.
As there, the time domain has no series track spring (``k_track`` is not used).

States interleave each coordinate with its rate (:attr:`Vehicle.state_names`).
"""

from __future__ import annotations

import math

import numpy as np

from ..wheelset.creep import CreepModel, creep_model
from ..wheelset.time_domain import lateral_block_maps, profile_maps, profile_terms, saturated_creep_forces
from ._assembly import Vehicle

__all__ = ["VehicleEquations", "per_wheelset", "blocks_per_wheelset"]


def per_wheelset(value, n: int, what: str) -> tuple:
    """``value`` for every wheelset: one item for all, or a list/tuple of ``n`` (one each)."""
    items = tuple(value) if isinstance(value, (list, tuple)) else (value,) * n
    if len(items) != n:
        raise ValueError(f"`{what}` takes one for every wheelset or one per wheelset ({n}); got "
                         f"{len(items)}.")
    return items


def profiles_per_wheelset(profiles, vehicle: Vehicle) -> tuple:
    """One profile for every wheelset, or one each, checked to be in the vehicle's length unit."""
    n = vehicle.n_wheelsets
    items = tuple(profiles) if isinstance(profiles, (list, tuple)) else (profiles,)
    if len(items) == 1:
        items = items * n
    if len(items) != n:
        raise ValueError(f"`profiles` takes one profile for every wheelset or one per wheelset "
                         f"({n} for {vehicle.name!r}); got {len(items)}.")
    L = vehicle.units.length
    for w, prof in zip(vehicle.wheelsets, items):
        if not hasattr(prof, "length_unit"):
            raise TypeError(f"`profiles`: wheelset {w.name} needs a wheel-rail profile (e.g. "
                            f"PolynomialProfile(...)); got {type(prof).__name__}.")
        if prof.length_unit != L:
            raise ValueError(f"profile {getattr(prof, 'name', '')!r} of wheelset {w.name} is in "
                             f"{prof.length_unit!r}, the vehicle {vehicle.name!r} in {L!r}: convert it "
                             f"with profile.to_length_unit({L!r}).")
    return items


def blocks_per_wheelset(lateral_blocks, n: int) -> tuple:
    """Lateral blocks: a flat sequence applies to every wheelset; a list of ``n`` sequences, one each."""
    blocks = tuple(lateral_blocks)
    if blocks and all(isinstance(b, (list, tuple)) for b in blocks):
        return per_wheelset(list(tuple(b) for b in blocks), n, "lateral_blocks")
    return (blocks,) * n


class VehicleEquations:
    """Right-hand side, Jacobian and speed derivative of a vehicle's nonlinear equations.

    Parameters
    ----------
    vehicle : Vehicle
    profile : profile or sequence of profiles
        One profile (the profile protocol of :mod:`dfhunt.wheelset.profile`) for every
        wheelset, or one per wheelset, in the vehicle's length unit.
    lateral_blocks : sequence, default ()
        Extra lateral forces ``y -> force`` of every wheelset (vectorized callables, e.g.
        :class:`dfhunt.nonlinearities.DeadbandSpring`), or one sequence per wheelset.
    creep : CreepModel or spec, optional
        Creep saturation of every wheelset (``"she:0.3"``), each at its own ``mu W/2``;
        default linear creep.

    Examples
    --------
    >>> from dfhunt.vehicle import get_vehicle
    >>> from dfhunt.wheelset import PolynomialProfile
    >>> v = get_vehicle("cooperrider-dytsi")
    >>> eq = VehicleEquations(v, PolynomialProfile.cone(0.1, length_unit="m"))
    >>> eq.rhs(0.0, np.zeros(v.order), 30.0).tolist() == [0.0] * v.order
    True
    """

    def __init__(self, vehicle: Vehicle, profile, lateral_blocks=(), creep=None):
        if not isinstance(vehicle, Vehicle):
            raise TypeError(f"`vehicle` must be a Vehicle; got {type(vehicle).__name__}.")
        n = vehicle.n_wheelsets
        self.vehicle = vehicle
        self.profiles = profiles_per_wheelset(profile, vehicle)
        self.lateral_blocks = blocks_per_wheelset(lateral_blocks, n)
        self.creep = creep if isinstance(creep, CreepModel) else creep_model(creep)
        self._m = vehicle.mass_vector
        self._Ks, self._Cs = vehicle.suspension
        iy, ip, f11, f22, r0, l = vehicle._wheelset_index
        self._wheelsets = []
        for k, (w, prof, blocks) in enumerate(zip(vehicle.wheelsets, self.profiles, self.lateral_blocks)):
            scale = prof.max_amplitude if math.isfinite(prof.max_amplitude) else 1.0
            mu_n = math.nan if self.creep.is_linear else self.creep.mu * (
                0.5 * w.load if self.creep.normal_force is None else self.creep.normal_force)
            self._wheelsets.append((int(iy[k]), int(ip[k]), w, profile_maps(prof, w.load, w.l),
                                    lateral_block_maps(blocks, scale), mu_n))
        self._fast = None if not self.creep.is_linear else self._fast_layout()
        self._linear_at = (None, None, None)
        self._kinks = _Kinks(self)

    @property
    def order(self) -> int:
        return self.vehicle.order

    @property
    def max_amplitudes(self) -> np.ndarray:
        """Each wheelset's validity limit of ``|y_i|`` (length): its profile's ``max_amplitude``."""
        return np.array([float(p.max_amplitude) for p in self.profiles])

    def lateral_state_indices(self) -> np.ndarray:
        """Indices of every wheelset's ``y_i`` in the state vector."""
        return np.array([2 * w[0] for w in self._wheelsets])

    def _wheelset_terms(self, q, qd, V, with_gradient: bool):
        """Forces ``f`` on the coordinates and (optionally) ``df/dq``, ``df/dq'``."""
        n = q.size
        f = np.zeros(n)
        dq = np.zeros((n, n)) if with_gradient else None
        dqd = np.zeros((n, n)) if with_gradient else None
        linear = self.creep.is_linear
        for iy, ip, w, maps, blocks, mu_n in self._wheelsets:
            y, psi = q[iy], q[ip]
            c, dc, fg, dfg, ka, dka = profile_terms(maps, blocks, float(y))
            if linear:
                f[iy] += 2.0 * w.f22 / V * qd[iy] - 2.0 * w.f22 * psi + fg
                f[ip] += 2.0 * w.f11 * w.l**2 / V * qd[ip] + 2.0 * w.f11 * w.l / w.r0 * c - ka * psi
                if with_gradient:
                    dq[iy, iy] += dfg
                    dq[iy, ip] -= 2.0 * w.f22
                    dqd[iy, iy] += 2.0 * w.f22 / V
                    dq[ip, iy] += 2.0 * w.f11 * w.l / w.r0 * dc - dka * psi
                    dq[ip, ip] -= ka
                    dqd[ip, ip] += 2.0 * w.f11 * w.l**2 / V
                continue
            local = (y, qd[iy], psi, qd[ip])
            F, M, dF, dM = saturated_creep_forces(self.creep.law, mu_n, w.f11, w.f22, w.l, w.r0,
                                                  local, c, V, dc if with_gradient else None)
            f[iy] += F + fg
            f[ip] += M - ka * psi
            if with_gradient:
                for row, grad in ((iy, dF), (ip, dM)):
                    dq[row, iy] += grad[0]
                    dqd[row, iy] += grad[1]
                    dq[row, ip] += grad[2]
                    dqd[row, ip] += grad[3]
                dq[iy, iy] += dfg
                dq[ip, iy] -= dka * psi
                dq[ip, ip] -= ka
        return f, dq, dqd

    # -- kinks ---------------------------------------------------------------------------------
    @property
    def switches(self):
        """The kinks of the lateral blocks (:class:`_Kinks`: switching functions, and the piece of
        each block the fast :meth:`variational` is locked on), or None if no block declares
        breakpoints."""
        return self._kinks if self._kinks.size and self._fast is not None else None

    def switching_functions(self, x, speed=None):
        """``y_i^2 - b^2`` for every breakpoint ``|y| = b > 0`` of every lateral block of every
        wheelset (length^2): their zeros are the kinks of :meth:`rhs`."""
        return self._kinks(x, speed)

    # -- the variational equations in one call ------------------------------------------------
    def _fast_layout(self) -> dict:
        """Index arrays and constants of the vectorized linear-creep terms; wheelsets sharing a
        profile, load, gauge and blocks are evaluated together (one call of their maps)."""
        iy = np.array([w[0] for w in self._wheelsets])
        ip = np.array([w[1] for w in self._wheelsets])
        groups = {}
        for k, (_, _, w, maps, blocks, _) in enumerate(self._wheelsets):
            key = (id(self.profiles[k]), w.load, w.l, tuple(id(b) for b in self.lateral_blocks[k]))
            groups.setdefault(key, (maps, blocks, []))[2].append(k)
        n_w = len(self._wheelsets)
        whole = len(groups) == 1
        kc = np.array([2.0 * w.f11 * w.l / w.r0 for _, _, w, *_ in self._wheelsets])
        n = self.vehicle.order
        ry, rp, cy, cp = 2 * iy + 1, 2 * ip + 1, 2 * iy, 2 * ip
        return {"cy": cy, "cp": cp, "rows": np.concatenate([ry, rp]),
                # flat indices of the Jacobian's entries (y_i'', y_i), (psi_i'', y_i), (psi_i'', psi_i)
                "entries": np.concatenate([ry * n + cy, rp * n + cy, rp * n + cp]),
                "inv_my": 1.0 / self._m[iy], "inv_mp": 1.0 / self._m[ip], "kc_mp": kc / self._m[ip],
                "n_w": n_w, "groups": [(maps, blocks, slice(None) if whole else np.array(idx))
                                       for maps, blocks, idx in groups.values()]}

    def _profile_arrays(self, y):
        """``(Delta_r/2, slope, F_g + sum F_k, slope, K_a, slope)`` of every wheelset at its ``y``."""
        groups = self._fast["groups"]
        out = None if len(groups) == 1 else [np.empty(self._fast["n_w"]) for _ in range(6)]
        for maps, blocks, idx in groups:
            yk = y[idx]
            terms = list(maps.terms(yk))
            for blk in blocks:
                f, df = blk.terms(yk)
                terms[2] = terms[2] + f
                terms[3] = terms[3] + df
            if out is None:
                return terms
            for o, v in zip(out, terms):
                o[idx] = v
        return out

    def _linear_matrices(self, V):
        """``(A0, B)``: the state matrix without the profile terms and its derivative ``dA0/dV``
        (linear creep: the right-hand side is ``A0 x`` plus terms in the ``y_i``, ``psi_i``)."""
        if self._linear_at[0] == V:
            return self._linear_at[1:]
        n = self.vehicle.order // 2
        dq, dqd = np.zeros((n, n)), np.zeros((n, n))
        for iy, ip, w, *_ in self._wheelsets:
            dq[iy, ip] -= 2.0 * w.f22
            dqd[iy, iy] += 2.0 * w.f22 / V
            dqd[ip, ip] += 2.0 * w.f11 * w.l**2 / V
        A = np.zeros((2 * n, 2 * n))
        A[2 * np.arange(n), 2 * np.arange(n) + 1] = 1.0
        A[1::2, 0::2] = -(self._Ks + dq) / self._m[:, None]
        A[1::2, 1::2] = -(self._Cs + dqd) / self._m[:, None]
        B = np.zeros((2 * n, 2 * n))
        B[1::2, 1::2] = dqd / (V * self._m[:, None])
        self._linear_at = (V, A, B)
        return A, B

    def variational(self, t, z, speed):
        """``dz/dt`` of the variational equations, ``z = (x, Phi.ravel(), s)`` (``s`` optional):
        ``(rhs, J Phi, J s + d rhs/dV)`` in one call — the layout of
        :func:`dfhunt.engine.periodic.flow.integrate_variational`.  With linear creep the
        speed-dependent linear part is one matrix product and every wheelset's profile and
        lateral-block terms are evaluated together; with saturated creep :meth:`jacobian`'s terms
        are computed once for all three parts."""
        n = self.vehicle.order
        x = z[:n]
        Phi = z[n:n + n * n].reshape(n, n)
        s = z[n + n * n:] if z.size > n + n * n else None
        out = np.empty_like(z)
        if self._fast is None:
            J = self.jacobian(t, x, speed)
            out[:n] = self.rhs(t, x, speed)
            out[n:n + n * n] = (J @ Phi).ravel()
            if s is not None:
                out[n + n * n:] = J @ s + self.speed_derivative(t, x, speed)
            return out
        fast = self._fast
        A, B = self._linear_matrices(speed)
        psi = x[fast["cp"]]
        c, dc, fg, dfg, ka, dka = self._profile_arrays(x[fast["cy"]])
        if self._kinks.side is not None:
            fg, dfg = self._kinks.locked(x, fg, dfg)
        inv_my, inv_mp, kc_mp = fast["inv_my"], fast["inv_mp"], fast["kc_mp"]
        ka_mp = ka * inv_mp
        f = A @ x
        f[fast["rows"]] -= np.concatenate([fg * inv_my, kc_mp * c - ka_mp * psi])
        out[:n] = f
        J = A.ravel().copy()
        J[fast["entries"]] += np.concatenate([-dfg * inv_my, (dka * psi) * inv_mp - kc_mp * dc, ka_mp])
        J = J.reshape(n, n)
        np.matmul(J, Phi, out=out[n:n + n * n].reshape(n, n))
        if s is not None:
            out[n + n * n:] = J @ s + B @ x
        return out

    def rhs(self, t, x, speed):
        """``dx/dt`` at state ``x`` (order,) and speed ``V`` (length/time)."""
        q, qd = x[0::2], x[1::2]
        f, _, _ = self._wheelset_terms(q, qd, speed, False)
        out = np.empty(x.size)
        out[0::2] = qd
        out[1::2] = -(self._Ks @ q + self._Cs @ qd + f) / self._m
        return out

    def jacobian(self, t, x, speed):
        """``d rhs / d x`` (order x order)."""
        q, qd = x[0::2], x[1::2]
        _, dq, dqd = self._wheelset_terms(q, qd, speed, True)
        n = q.size
        J = np.zeros((2 * n, 2 * n))
        J[2 * np.arange(n), 2 * np.arange(n) + 1] = 1.0
        J[1::2, 0::2] = -(self._Ks + dq) / self._m[:, None]
        J[1::2, 1::2] = -(self._Cs + dqd) / self._m[:, None]
        return J

    def speed_derivative(self, t, x, speed):
        """``d rhs / d V`` (order,): the creep terms depend on ``V`` through ``q'/V`` only."""
        q, qd = x[0::2], x[1::2]
        _, _, dqd = self._wheelset_terms(q, qd, speed, True)
        out = np.zeros(x.size)
        out[1::2] = (dqd @ qd) / (speed * self._m)
        return out


#: Relative offset from a breakpoint at which :class:`_Kinks` reads a piece's one-sided slope.
KINK_SLOPE_OFFSET = 1e-9


def _single_symmetric_kink(block) -> float | None:
    """The ``b > 0`` of a block whose only non-smooth points are ``|y| = b`` and whose slope is
    analytic (a ``derivative``), else None: the blocks :class:`_Kinks` locks exactly.

    A block without a ``derivative`` has its slope by differences, whose step would straddle the
    kink (the "one-sided" slope would average both pieces); one with several kinks per side needs
    more than one lock per block.  Such blocks are integrated
    without switching (correct, with smaller steps across their kinks).
    """
    if not callable(getattr(block, "derivative", None)):
        return None
    # breakpoints are |y| of the non-smooth points (Block.breakpoints); 0 is no piece boundary of |y|
    kinks = {float(b) for b in np.ravel(getattr(block, "breakpoints", ())) if b > 0}
    return kinks.pop() if len(kinks) == 1 else None


class _Kinks:
    """The breakpoints ``|y_i| = b`` of every wheelset's lateral blocks as switching functions
    ``y_i^2 - b^2``, and the piece each is locked on during an integration segment.

    :func:`dfhunt.engine.periodic.flow.integrate_switching` locks every block on the piece its
    segment starts in (:meth:`lock`): the fast :meth:`VehicleEquations.variational` then evaluates
    a block beyond its breakpoint by the locked piece's tangent at the breakpoint (exact for a
    piecewise-linear spring such as the flange deadband), so the vector field of a segment is
    smooth and a step across the kink is accurate; the integration restarts on the kink.
    """

    def __init__(self, eq: VehicleEquations):
        rows = []
        for k, (ws, blocks) in enumerate(zip(eq._wheelsets, eq.lateral_blocks)):
            for blk, lat in zip(blocks, ws[4]):
                b = _single_symmetric_kink(blk)
                if b is not None:
                    rows.append((2 * ws[0], k, lat, b))
        self._rows = rows
        self.index = np.array([r[0] for r in rows], dtype=int)
        self.b2 = np.array([r[3] ** 2 for r in rows])
        self.size = len(rows)
        self.side = None

    def __call__(self, x, speed=None):
        y = x[self.index]
        return y * y - self.b2

    def lock(self, side):
        """Lock every block on the side ``sign(y^2 - b^2)`` of each breakpoint (``0``: not locked);
        ``None`` unlocks all."""
        self.side = None if side is None else np.array(side, dtype=float)
        if side is not None:
            self._outside, self._free = self.side > 0, self.side == 0

    def locked(self, x, fg, dfg):
        """``F_g + sum F_k`` and its slope with every block on its locked piece (length unit)."""
        y = x[self.index]
        off = (y * y > self.b2) != self._outside
        if not off.any():
            return fg, dfg
        off = np.flatnonzero(off & ~self._free)
        if off.size == 0:
            return fg, dfg
        fg, dfg = fg.copy(), dfg.copy()
        for r in off:
            i, k, lat, b = self._rows[r]
            y = float(x[i])
            yc = math.copysign(b, y)
            inner = yc * (1.0 + self.side[r] * KINK_SLOPE_OFFSET)  # on the locked side of b
            f0, _ = lat.terms(np.array([yc]))
            _, slope = lat.terms(np.array([inner]))
            f_now, df_now = lat.terms(np.array([y]))
            fg[k] += f0[0] + slope[0] * (y - yc) - f_now[0]
            dfg[k] += slope[0] - df_now[0]
        return fg, dfg

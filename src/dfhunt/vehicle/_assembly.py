"""A vehicle assembled from bodies, wheelsets and suspension elements: ``M q'' + C q' + K q = f``.

The coordinates ``q`` are the free coordinates of every body (``y_f, psi_f, phi_f``) followed
by those of every wheelset (``y_1, psi_1, y_2, psi_2, ...``); the states interleave each
coordinate with its rate (``y_f, y_f_dot, psi_f, psi_f_dot, ...``), so that the one-wheelset
vehicle has the states of :class:`dfhunt.wheelset.Wheelset`.  The suspension gives
speed-independent ``K_s`` and ``C_s`` (sums of ``count k g g^T`` over the elements, ``g`` the
gradient of an element's deflection); each wheelset adds its creep and profile terms, with the
quasi-linear gains of its *own* profile: conicity ``alpha_i`` (through ``Delta_r/2 = alpha_i
y_i``), lateral gravitational stiffness ``K_g,i`` and yaw gravitational stiffness ``K_a,i``.
"""

from __future__ import annotations

import functools
import math
from dataclasses import dataclass, field
from typing import Callable, Mapping

import numpy as np

from ..engine.routh import characteristic_polynomial
from ..units import SI, UnitSystem
from ._parts import Body, LateralSpring, Preload, RollSpring, WheelsetPart, YawSpring

__all__ = ["Vehicle", "WHEELSET_INPUTS"]

#: The isolated nonlinear terms of each wheelset, the plant's inputs (suffixed ``_<name>``):
#: ``Delta_r/2`` (length), the lateral gravitational force ``F_g`` (force), the yaw
#: gravitational moment ``M_N = K_a psi`` (force length) and the flange force (force).
WHEELSET_INPUTS = ("delta_r_half", "F_g", "M_N", "F_flange")

_ELEMENTS = (LateralSpring, YawSpring, RollSpring)


def _gains(value, n: int, what: str) -> np.ndarray:
    """A gain per wheelset on the last axis: a scalar applies to every wheelset."""
    g = np.asarray(value, dtype=float)
    if g.ndim == 0:
        g = g[None]
    if g.shape[-1] not in (1, n):
        raise ValueError(
            f"`{what}` takes one value for every wheelset or one per wheelset on its last axis "
            f"({n} wheelsets); got shape {g.shape}.")
    if not np.all(np.isfinite(g)):
        raise ValueError(f"`{what}` must be finite; got {value!r}.")
    return g


@dataclass(frozen=True, repr=False)
class Vehicle:
    """A rail vehicle on straight track: bodies, wheelsets and the suspension between them.

    Parameters
    ----------
    name : str
        The vehicle's name (a preset name, or the user's).
    bodies : tuple of Body
        Bogie frames (or a car body); may be empty (a suspended wheelset alone).
    wheelsets : tuple of WheelsetPart
        At least one, leading wheelset first.
    elements : tuple of LateralSpring, YawSpring, RollSpring, Preload
        The suspension: each element joins two parts (by name) or a part and the fixed car
        body (``None``).
    units : UnitSystem, default SI
        The unit system of every number of the parts.
    parameters : Mapping, default {}
        The named parameters the vehicle was built from (a preset's table), varied by
        :meth:`replace`.
    builder : callable, optional
        ``builder(parameters) -> Vehicle``, used by :meth:`replace`.

    Examples
    --------
    A single suspended wheelset as a vehicle (report Section 2, garg-base numbers, ft/lbf):

    >>> from dfhunt.units import US_CUSTOMARY
    >>> ws = WheelsetPart("1", mass=90.0, yaw_inertia=360.0, f11=4e5, f22=4e5, r0=1.5, l=2.5,
    ...                   load=2898.0)
    >>> v = Vehicle("wheelset", (), (ws,), (LateralSpring("1", None, 5e4, count=1),
    ...             YawSpring("1", None, 1e5, count=1)), units=US_CUSTOMARY)
    >>> v.coordinates, v.order
    (('y_1', 'psi_1'), 4)
    """

    name: str
    bodies: tuple
    wheelsets: tuple
    elements: tuple
    units: UnitSystem = SI
    parameters: Mapping = field(default_factory=dict)
    builder: Callable | None = field(default=None, compare=False)

    def __post_init__(self):
        object.__setattr__(self, "bodies", tuple(self.bodies))
        object.__setattr__(self, "wheelsets", tuple(self.wheelsets))
        object.__setattr__(self, "elements", tuple(self.elements))
        if not self.wheelsets:
            raise ValueError("a vehicle needs at least one WheelsetPart in `wheelsets`.")
        for part, kind in [(b, Body) for b in self.bodies] + [(w, WheelsetPart) for w in self.wheelsets]:
            if not isinstance(part, kind):
                raise TypeError(f"expected a {kind.__name__}; got {type(part).__name__}.")
        names = [p.name for p in self.bodies + self.wheelsets]
        dup = {n for n in names if names.count(n) > 1}
        if dup:
            raise ValueError(f"every part needs its own name; {sorted(dup)[0]!r} is used twice.")
        for e in self.elements:
            self._check_element(e, set(names))

    def __repr__(self) -> str:
        L = self.units.length
        bodies = ", ".join(f"{b.name} ({' '.join(b.dofs) or 'held'})" for b in self.bodies) or "none"
        wheelsets = ", ".join(f"{w.name} at x = {w.x:+.4g} {L}" for w in self.wheelsets)
        return (f"Vehicle {self.name!r} ({self.units.name}: {L}, {self.units.force}, {self.units.mass}, "
                f"{self.units.time}): {self.order} states\n  bodies: {bodies}; wheelsets: {wheelsets}; "
                f"{len(self.elements)} suspension elements")

    def _check_element(self, e, names):
        if not isinstance(e, _ELEMENTS + (Preload,)):
            raise TypeError(f"an element must be one of LateralSpring, YawSpring, RollSpring, "
                            f"Preload; got {type(e).__name__}.")
        ends = (e.body,) if isinstance(e, Preload) else (e.a, e.b)
        for end in ends:
            if end is not None and end not in names:
                raise ValueError(f"element {type(e).__name__} names the part {end!r}, which is not "
                                 f"in the vehicle (parts: {', '.join(sorted(names))}).")

    # -- coordinates ---------------------------------------------------------------------
    @functools.cached_property
    def _index(self) -> dict:
        out = {}
        for part in self.bodies + self.wheelsets:
            for dof in part.dofs:
                out[(part.name, dof)] = len(out)
        return out

    @property
    def coordinates(self) -> tuple:
        """Names of the coordinates ``q`` (``y_f``, ``psi_1``, ...), in order."""
        return tuple(f"{dof}_{name}" for name, dof in self._index)

    @property
    def state_names(self) -> tuple:
        """Names of the states: each coordinate followed by its rate (``y_1, y_1_dot, ...``)."""
        return tuple(s for q in self.coordinates for s in (q, f"{q}_dot"))

    @property
    def order(self) -> int:
        """Number of states, the degree of the characteristic polynomial."""
        return 2 * len(self._index)

    @property
    def n_wheelsets(self) -> int:
        return len(self.wheelsets)

    @functools.cached_property
    def mass_vector(self) -> np.ndarray:
        """The diagonal of ``M``: the mass or inertia of every coordinate."""
        parts = {p.name: p for p in self.bodies + self.wheelsets}
        return np.array([parts[name].inertia(dof) for name, dof in self._index])

    def _gradient(self, element) -> np.ndarray:
        g = np.zeros(len(self._index))
        for end in ("a", "b"):
            part = getattr(element, end)
            if part is None:
                continue
            for dof, coef in element.gradient(end).items():
                i = self._index.get((part, dof))
                if i is not None:
                    g[i] += coef
        return g

    @functools.cached_property
    def suspension(self) -> tuple:
        """``(K_s, C_s)``: the suspension's stiffness and damping matrices (speed-independent)."""
        n = len(self._index)
        K, C = np.zeros((n, n)), np.zeros((n, n))
        for e in self.elements:
            if isinstance(e, Preload):
                i = self._index.get((e.body, "phi"))
                if i is not None:
                    K[i, i] += e.count * e.force * e.height
                continue
            g = self._gradient(e)
            K += e.count * e.stiffness * np.outer(g, g)
            C += e.count * e.damping * np.outer(g, g)
        return K, C

    @functools.cached_property
    def _wheelset_index(self):
        iy = np.array([self._index[(w.name, "y")] for w in self.wheelsets])
        ip = np.array([self._index[(w.name, "psi")] for w in self.wheelsets])
        f = lambda name: np.array([getattr(w, name) for w in self.wheelsets], dtype=float)  # noqa: E731
        return iy, ip, f("f11"), f("f22"), f("r0"), f("l")

    # -- matrices -----------------------------------------------------------------------
    def _speed(self, speed) -> np.ndarray:
        V = np.asarray(speed, dtype=float)
        if V.size and (not np.all(np.isfinite(V)) or np.any(V <= 0)):
            bad = V[~(np.isfinite(V) & (V > 0))].ravel()[0]
            raise ValueError(f"`speed` must be finite and > 0 ({self.units.length}/"
                             f"{self.units.time}); got {bad!r}.")
        return V

    def matrices(self, speed, conicity=0.0, lateral_stiffness=0.0, yaw_stiffness=0.0):
        """``(M, C, K)`` of the quasi-linear vehicle at ``speed`` (vectorized).

        Parameters
        ----------
        speed : array_like
            Forward speed ``V`` (length/time), > 0.
        conicity, lateral_stiffness, yaw_stiffness : array_like, default 0
            Each wheelset's quasi-linear gains (1, force/length, force length/rad) on the
            **last** axis: a scalar (or last axis of length 1) applies to every wheelset,
            a last axis of length :attr:`n_wheelsets` gives each its own.  The other axes
            broadcast against ``speed``.

        Returns
        -------
        M : ndarray, shape ``(n,)``
            Diagonal of the mass matrix.
        C, K : ndarray, shape ``batch + (n, n)``
        """
        V = self._speed(speed)
        nw = self.n_wheelsets
        a, kg, ka = (_gains(x, nw, w) for x, w in ((conicity, "conicity"),
                     (lateral_stiffness, "lateral_stiffness"), (yaw_stiffness, "yaw_stiffness")))
        batch = np.broadcast_shapes(V.shape, a.shape[:-1], kg.shape[:-1], ka.shape[:-1])
        Ks, Cs = self.suspension
        n = Ks.shape[0]
        K = np.broadcast_to(Ks, batch + (n, n)).copy()
        C = np.broadcast_to(Cs, batch + (n, n)).copy()
        iy, ip, f11, f22, r0, l = self._wheelset_index
        Vw = V[..., None]
        C[..., iy, iy] += 2.0 * f22 / Vw
        C[..., ip, ip] += 2.0 * f11 * l * l / Vw
        K[..., iy, ip] += -2.0 * f22
        K[..., iy, iy] += kg
        K[..., ip, iy] += 2.0 * f11 * l * a / r0
        K[..., ip, ip] -= ka
        return self.mass_vector, C, K

    def state_matrix(self, speed, conicity=0.0, lateral_stiffness=0.0, yaw_stiffness=0.0):
        """Quasi-linear state matrix ``A`` with ``x' = A x``, shape ``batch + (order, order)``.

        Arguments as :meth:`matrices`; states as :attr:`state_names`.
        """
        return self.first_order(*self.matrices(speed, conicity, lateral_stiffness, yaw_stiffness))

    @staticmethod
    def first_order(m, C, K):
        """The state matrix of ``diag(m) q'' + C q' + K q = 0`` in the interleaved states
        (:attr:`state_names`): ``m`` of shape ``(n,)``, ``C``, ``K`` of shape ``batch + (n, n)``."""
        n = m.size
        A = np.zeros(C.shape[:-2] + (2 * n, 2 * n))
        A[..., 2 * np.arange(n), 2 * np.arange(n) + 1] = 1.0
        A[..., 1::2, 0::2] = -K / m[:, None]
        A[..., 1::2, 1::2] = -C / m[:, None]
        return A

    def characteristic_coefficients(self, speed, conicity=0.0, lateral_stiffness=0.0,
                                    yaw_stiffness=0.0) -> np.ndarray:
        """Monic characteristic polynomial ``det(M s^2 + C s + K) / det(M)``, highest power first.

        Shape ``batch + (order + 1,)``; from determinants, not eigenvalues
        (:func:`dfhunt.engine.routh.characteristic_polynomial`).
        """
        m, C, K = self.matrices(speed, conicity, lateral_stiffness, yaw_stiffness)
        return characteristic_polynomial(m, C, K)

    def input_matrix(self, speed) -> np.ndarray:
        """``B`` of the plant: the columns of every wheelset's :data:`WHEELSET_INPUTS`."""
        m = self.mass_vector
        iy, ip, f11, _, r0, l = self._wheelset_index
        B = np.zeros((self.order, len(WHEELSET_INPUTS) * self.n_wheelsets))
        for w in range(self.n_wheelsets):
            col = len(WHEELSET_INPUTS) * w
            B[2 * ip[w] + 1, col] = -2.0 * f11[w] * l[w] / (r0[w] * m[ip[w]])
            B[2 * iy[w] + 1, col + 1] = -1.0 / m[iy[w]]
            B[2 * ip[w] + 1, col + 2] = 1.0 / m[ip[w]]
            B[2 * iy[w] + 1, col + 3] = -1.0 / m[iy[w]]
        return B

    def plant(self, speed: float):
        """The linear part at ``speed`` as a named :class:`control.StateSpace`.

        Inputs: every wheelset's :data:`WHEELSET_INPUTS` (``delta_r_half_1, F_g_1, M_N_1,
        F_flange_1, delta_r_half_2, ...``); outputs: every coordinate (``y_f, ..., y_1,
        psi_1, ...``); states :attr:`state_names`.  Closing each wheelset's loop with
        ``delta_r_half_i = alpha y_i`` recovers :meth:`state_matrix` at that conicity.
        """
        import control

        V = float(self._speed(speed))
        A = self.state_matrix(V)
        B = self.input_matrix(V)
        Cm = np.zeros((len(self._index), self.order))
        Cm[np.arange(len(self._index)), 2 * np.arange(len(self._index))] = 1.0
        inputs = [f"{s}_{w.name}" for w in self.wheelsets for s in WHEELSET_INPUTS]
        return control.ss(A, B, Cm, np.zeros((Cm.shape[0], B.shape[1])),
                          states=list(self.state_names), inputs=inputs,
                          outputs=list(self.coordinates), name=self.name)

    # -- variations ---------------------------------------------------------------------
    def replace(self, **changes) -> "Vehicle":
        """The same vehicle with some of its named :attr:`parameters` changed (rebuilt)."""
        if self.builder is None:
            raise ValueError(f"vehicle {self.name!r} was built by hand (no `builder`): build the "
                             "changed vehicle from its parts instead.")
        unknown = [k for k in changes if k not in self.parameters]
        if unknown:
            raise ValueError(f"vehicle {self.name!r} has no parameter {unknown[0]!r}; parameters: "
                             f"{', '.join(self.parameters)}.")
        return self.builder({**self.parameters, **changes})

    @property
    def half_wheelbase(self) -> float:
        """Half the distance between the outermost wheelsets (length); 0 for one wheelset."""
        xs = [w.x for w in self.wheelsets]
        return (max(xs) - min(xs)) / 2.0

    def kinematic_frequency(self, speed, conicity) -> dict:
        """Kinematic frequencies at ``speed`` on a cone of ``conicity`` (rad/time).

        ``'wheelset'``: Klingel's ``V sqrt(alpha / (r0 l))`` of the leading wheelset.
        ``'rigid_bogie'``: the rigid two-axle bogie in the limit where creep dominates inertia,

            V sqrt(alpha / (r0 l) * f11 l^2 / (f11 l^2 + f22 u^2)),

        ``u`` the half wheelbase, from the quasi-static creep balance of the bogie (lateral
        forces: ``y' = V psi``; yaw moments: ``(f11 l^2 + f22 u^2) psi' = -V f11 l alpha y / r0``).
        For ``f11 = f22`` it is the classic ``V sqrt(alpha / (r0 l) l^2 / (l^2 + u^2))``.  NaN for
        one wheelset.
        """
        w = self.wheelsets[0]
        base = np.asarray(speed, dtype=float) * np.sqrt(np.asarray(conicity, dtype=float) / (w.r0 * w.l))
        u = self.half_wheelbase
        share = w.f11 * w.l**2 / (w.f11 * w.l**2 + w.f22 * u**2)
        rigid = base * math.sqrt(share) if u > 0 else np.nan * base
        return {"wheelset": base, "rigid_bogie": rigid}

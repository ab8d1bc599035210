"""The nonlinear equations of motion of the wheelset (report Section 2).

The ground truth against which every describing-function prediction is judged
(linear creep, knife-edge rail, same sign conventions as :mod:`dfhunt.wheelset.plant`):


.. math::

    m \\ddot y + \\frac{2 f_L}{V}\\dot y - 2 f_L \\psi + k_y y + F_g(y)
        + \\sum_i F_i(y) = 0

    C \\ddot\\psi + \\frac{2 f_T l^2}{V}\\dot\\psi + k_\\psi \\psi - K_a(y)\\,\\psi
        + \\frac{2 f_T l}{r_0}\\,\\frac{\\Delta r(y)}{2} = 0

with the profile maps of the *profile protocol* (:mod:`dfhunt.wheelset.profile`):
``conicity_map(y) = Delta_r/2``, ``gravitational_force(y, W, l) = F_g`` and
``yaw_gravitational_stiffness(y, W, l) = K_a`` — the same maps whose describing
functions the harmonic-balance analysis uses, so ground truth and describing
function describe one model.  ``F_i`` are optional extra lateral blocks
(``lateral_blocks``: any vectorized callable ``y -> force``, e.g. a flange
deadband spring).  With creep saturation (``creep=``, :mod:`dfhunt.wheelset.creep`)
the creep terms become ``2 f_L xi_y eps`` and ``2 f_T l xi_x eps`` with the creepages
``xi_y = y'/V - psi``, ``xi_x = l psi'/V + (Delta_r/2)/r0`` and the saturation factor
``eps = S(u)/u``, ``u = sqrt((f_T xi_x)^2 + (f_L xi_y)^2) / (mu W/2)`` (``docs/creep.md``).
There is no series track spring in the time domain: compare
with describing-function results computed with ``params.replace(k_track=inf)``.

States are ``x = (y, y_dot, psi, psi_dot)`` (length, length/time, rad, rad/time).
:class:`WheelsetEquations` holds the right-hand side, its Jacobian and its
derivative with respect to the speed (for shooting and continuation,
:mod:`dfhunt.wheelset.orbits`); :func:`~dfhunt.wheelset.time_domain.simulate` integrates
them in time.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from .creep import CreepModel, creep_model
from .parameters import WheelsetParameters

__all__ = ["WheelsetEquations", "profile_maps", "profile_terms", "lateral_block_maps",
           "saturated_creep_forces", "MAP_FD_FRACTION"]

#: Step of the 5-point finite-difference slope of a map without an analytic derivative,
#: as a fraction of the map's length scale (profile validity limit, else 1 length unit).
MAP_FD_FRACTION = 1e-4


# -- the profile maps -----------------------------------------------------------------------
class _PolynomialMaps:
    """``Delta_r/2``, ``F_g``, ``K_a`` and their slopes for a polynomial profile, exactly.

    The monomial coefficients are those of the profile's own formulas
    (``odd_coefficients``, ``gravitational_force_coefficients``, ``K_a = W l sum_odd
    n a_n y^(n-1)``); a scalar evaluation costs two small matrix-vector products.
    """

    def __init__(self, profile, W, l):
        a = np.array(profile.coefficients, dtype=float)
        N = len(a) - 1
        cm = np.zeros(N + 2)
        cm[: N + 1] = profile.odd_coefficients
        fg = np.zeros(N + 2)
        c = profile.gravitational_force_coefficients(W, l)
        fg[: len(c)] = c
        ka = np.zeros(N + 2)
        for n in range(1, N + 1, 2):
            ka[n - 1] = W * l * n * a[n]
        self._C = np.vstack([cm, fg, ka])
        k = np.arange(1, N + 2)
        self._D = self._C[:, 1:] * k[None, :]  # coefficients of the slopes
        self._powers = np.arange(N + 2)

    def __call__(self, y: float):
        pw = y ** self._powers
        v = self._C @ pw
        d = self._D @ pw[:-1]
        return v[0], d[0], v[1], d[1], v[2], d[2]

    def values(self, y):
        y = np.asarray(y, dtype=float)
        pw = y[..., None] ** self._powers
        v = pw @ self._C.T
        return v[..., 0], v[..., 1], v[..., 2]

    def terms(self, y):
        """``(Delta_r/2, slope, F_g, slope, K_a, slope)`` at every point of a 1-D array ``y``."""
        pw = np.asarray(y, dtype=float)[:, None] ** self._powers
        v = pw @ self._C.T
        d = pw[:, :-1] @ self._D.T
        return v[:, 0], d[:, 0], v[:, 1], d[:, 1], v[:, 2], d[:, 2]


def _five_point(fn, y, h):
    """Value and 4th-order central-difference slope of a vectorized map at scalar ``y``."""
    pts = np.array([y, y + h, y - h, y + 2 * h, y - 2 * h])
    f = np.asarray(fn(pts), dtype=float)
    slope = (8.0 * (f[1] - f[2]) - (f[3] - f[4])) / (12.0 * h)
    return float(f[0]), float(slope)


def _five_point_array(fn, y, h):
    """:func:`_five_point` at every point of a 1-D array ``y`` (one call of ``fn``)."""
    pts = y[None, :] + h * np.array([0.0, 1.0, -1.0, 2.0, -2.0])[:, None]
    f = np.asarray(fn(pts.ravel()), dtype=float).reshape(pts.shape)
    return f[0], (8.0 * (f[1] - f[2]) - (f[3] - f[4])) / (12.0 * h)


class _GenericMaps:
    """The profile protocol's maps (any profile), slopes by 5-point differences."""

    def __init__(self, profile, W, l):
        self._maps = (profile.conicity_map,
                      lambda y: profile.gravitational_force(y, W, l),
                      lambda y: profile.yaw_gravitational_stiffness(y, W, l))
        scale = profile.max_amplitude if math.isfinite(profile.max_amplitude) else 1.0
        self._h = MAP_FD_FRACTION * scale

    def __call__(self, y: float):
        out = []
        for fn in self._maps:
            out.extend(_five_point(fn, y, self._h))
        return tuple(out)

    def values(self, y):
        return tuple(np.asarray(fn(y), dtype=float) for fn in self._maps)

    def terms(self, y):
        """``(Delta_r/2, slope, F_g, slope, K_a, slope)`` at every point of a 1-D array ``y``."""
        out = []
        for fn in self._maps:
            out.extend(_five_point_array(fn, np.asarray(y, dtype=float), self._h))
        return tuple(out)


def profile_maps(profile, W: float, l: float):
    """The three profile maps of the equations of motion, with their slopes.

    The one place that decides how the profile enters the time domain: a
    :class:`~dfhunt.wheelset.profile.PolynomialProfile` is evaluated exactly from
    its coefficients, any other object of the profile protocol through its maps
    ``conicity_map``, ``gravitational_force`` and ``yaw_gravitational_stiffness``.
    These are the maps the blocks of :mod:`dfhunt.nonlinearities.profile_terms`
    wrap; the blocks themselves are not called because they refuse inputs
    outside the validity interval, which an integrator's trial stages may visit
    just before the terminal event of :func:`simulate` stops the motion there.

    Returns
    -------
    callable
        ``maps(y) -> (Delta_r/2, d(Delta_r/2)/dy, F_g, dF_g/dy, K_a, dK_a/dy)`` at a
        scalar ``y``; ``maps.values(y)`` gives ``(Delta_r/2, F_g, K_a)`` for an array.
    """
    if hasattr(profile, "coefficients") and hasattr(profile, "gravitational_force_coefficients"):
        return _PolynomialMaps(profile, W, l)
    return _GenericMaps(profile, W, l)


class _LateralBlock:
    """A vectorized lateral-force map with its slope (``derivative`` if offered, else differences)."""

    def __init__(self, block, index, scale):
        if not callable(block):
            raise ValueError(
                f"`lateral_blocks[{index}]` must be a vectorized callable y -> lateral force; "
                f"got {type(block).__name__}."
            )
        self.block = block
        self._deriv = getattr(block, "derivative", None)
        # a static dfhunt block without its per-call checks (the integration stays in its domain)
        # when it has no domain to refuse (a finite domain keeps the checked call's refusal)
        static = not (getattr(block, "memory", False) or getattr(block, "frequency_dependent", False))
        lo, hi = getattr(block, "domain", (0.0, 0.0))
        unbounded = static and math.isinf(lo) and math.isinf(hi)
        self._value = getattr(block, "map_unchecked", block) if unbounded else block
        self._h = MAP_FD_FRACTION * scale

    def __call__(self, y: float):
        if callable(self._deriv):
            return float(np.asarray(self._value(np.array([y])))[0]), float(
                np.asarray(self._deriv(np.array([y])))[0])
        return _five_point(self.block, y, self._h)

    def terms(self, y):
        """``(force, slope)`` at every point of a 1-D float array ``y`` (one call of the block each;
        a vectorized block keeps the shape)."""
        if callable(self._deriv):
            return self._value(y), self._deriv(y)
        return _five_point_array(self.block, np.asarray(y, dtype=float), self._h)


def lateral_block_maps(blocks, scale: float) -> tuple:
    """The lateral blocks as maps ``y -> (force, slope)`` at a scalar ``y`` (``scale``: the length
    scale of their finite-difference slopes, the profile's validity limit or 1 length unit)."""
    return tuple(_LateralBlock(b, i, scale) for i, b in enumerate(blocks))


def profile_terms(maps, blocks, y: float) -> tuple:
    """``(Delta_r/2, slope, F_g + sum F_i, slope, K_a, slope)`` at a scalar ``y``: the
    :func:`profile_maps` ``maps`` with the :func:`lateral_block_maps` ``blocks`` added to ``F_g``."""
    c, dc, fg, dfg, ka, dka = maps(y)
    for blk in blocks:
        f, df = blk(y)
        fg += f
        dfg += df
    return c, dc, fg, dfg, ka, dka


def saturated_creep_forces(law, mu_n: float, f_long: float, f_lat: float, l: float, r0: float,
                           x, c: float, V: float, dc=None):
    """Saturated creep force and yaw moment of one wheelset (``docs/creep.md``).

    ``F = 2 f_lat xi_y eps`` (force) and ``M = 2 f_long l xi_x eps`` (force length) with the
    creepages ``xi_x = l psi'/V + c/r0``, ``xi_y = y'/V - psi`` of the wheelset's local state
    ``x = (y, y_dot, psi, psi_dot)``, ``c = Delta_r/2`` and ``eps = S(u)/u`` of the creep law
    ``law`` at ``u = |(f_long xi_x, f_lat xi_y)| / mu_n``.  With ``dc`` (the slope of
    ``Delta_r/2``) also their gradients in ``x``; else ``None, None``.
    """
    xi_x = l * x[3] / V + c / r0
    xi_y = x[1] / V - x[2]
    v1, v2 = f_long * xi_x / mu_n, f_lat * xi_y / mu_n
    u = math.hypot(v1, v2)
    eps, slope = law.ratio_and_slope(u)
    F = 2.0 * f_lat * xi_y * eps
    M = 2.0 * f_long * l * xi_x * eps
    if dc is None:
        return F, M, None, None
    # d(v eps(|v|))/dv = eps I + (S'(u) - eps) n n^T with n = v/u; F = 2 mu N phi_2, M = 2 l mu N phi_1
    if u > 0.0:
        n1, n2 = v1 / u, v2 / u
    else:
        n1 = n2 = 0.0
    g = slope - eps
    J11, J12, J22 = eps + g * n1 * n1, g * n1 * n2, eps + g * n2 * n2
    dv1 = np.array([f_long * dc / r0, 0.0, 0.0, f_long * l / V])  # mu N dv1/dx
    dv2 = np.array([0.0, f_lat / V, -f_lat, 0.0])                   # mu N dv2/dx
    dF = 2.0 * (J12 * dv1 + J22 * dv2)
    dM = 2.0 * l * (J11 * dv1 + J12 * dv2)
    return F, M, dF, dM


@dataclass(frozen=True)
class WheelsetEquations:
    """Right-hand side of the nonlinear wheelset equations (report Section 2).

    Parameters
    ----------
    params : WheelsetParameters
        ``k_track`` is ignored: the time-domain model has no series track spring.
    profile : PolynomialProfile or any object of the profile protocol
        In the length unit of ``params``.
    lateral_blocks : sequence of callables, default ()
        Extra lateral forces ``F_i(y)`` (force), vectorized maps of ``y``; an
        optional ``derivative(y)`` attribute gives their slope.
    creep : CreepModel or spec, optional
        Creep-force saturation (anything :func:`dfhunt.wheelset.creep.creep_model`
        accepts, e.g. ``"she:0.3"``); default linear creep (the report's model).

    Examples
    --------
    >>> from dfhunt.wheelset import get_preset, PolynomialProfile
    >>> eq = WheelsetEquations(get_preset("garg-base"), PolynomialProfile.cone(0.05))
    >>> eq.rhs(0.0, np.array([0.01, 0.0, 0.0, 0.0]), 100.0).round(6).tolist()
    [0.0, -5.568436, 0.0, -1.851852]
    """

    params: WheelsetParameters
    profile: object
    lateral_blocks: tuple = ()
    creep: object = None
    _maps: object = field(default=None, repr=False, compare=False)
    _blocks: tuple = field(default=(), repr=False, compare=False)

    def __post_init__(self):
        p = self.params
        if not isinstance(p, WheelsetParameters):
            raise ValueError(f"`params` must be a WheelsetParameters; got {type(p).__name__}.")
        p.require_single("the nonlinear wheelset equations")
        if self.profile.length_unit != p.units.length:
            raise ValueError(
                f"profile length unit {self.profile.length_unit!r} differs from the parameters' "
                f"{p.units.length!r}; convert with profile.to_length_unit({p.units.length!r})."
            )
        blocks = tuple(self.lateral_blocks)
        object.__setattr__(self, "lateral_blocks", blocks)
        object.__setattr__(self, "_maps", profile_maps(self.profile, p.W, p.l))
        scale = self.profile.max_amplitude if math.isfinite(self.profile.max_amplitude) else 1.0
        object.__setattr__(self, "_blocks", lateral_block_maps(blocks, scale))
        if not isinstance(self.creep, CreepModel):  # a model's creep is resolved already
            object.__setattr__(self, "creep", creep_model(self.creep))

    # -- pieces ---------------------------------------------------------------------------
    def _terms(self, y):
        return profile_terms(self._maps, self._blocks, y)

    def rhs(self, t, x, speed):
        """``dx/dt`` at state ``x`` (4,) and speed ``V`` (length/time)."""
        p = self.params
        y, yd, psi, psid = x
        c, _, fg, _, ka, _ = self._terms(float(y))
        V = speed
        if not self.creep.is_linear:
            F, M, _, _ = self._saturated_creep(x, c, V)
            return np.array([yd, (-F - p.k_y * y - fg) / p.m, psid,
                             (-(p.k_psi - ka) * psi - M) / p.C])
        return np.array([
            yd,
            (-2.0 * p.f_L / V * yd + 2.0 * p.f_L * psi - p.k_y * y - fg) / p.m,
            psid,
            (-2.0 * p.f_T * p.l**2 / V * psid - p.k_psi * psi + ka * psi
             - 2.0 * p.f_T * p.l / p.r0 * c) / p.C,
        ])

    def jacobian(self, t, x, speed):
        """``d rhs / d x`` (4 x 4)."""
        p = self.params
        y, yd, psi, psid = x
        c, dc, _, dfg, ka, dka = self._terms(float(y))
        V = speed
        if not self.creep.is_linear:
            _, _, dF, dM = self._saturated_creep(x, c, V, dc)
            J = np.zeros((4, 4))
            J[0, 1] = 1.0
            J[1] = -dF / p.m
            J[1, 0] -= (p.k_y + dfg) / p.m
            J[2, 3] = 1.0
            J[3] = -dM / p.C
            J[3, 0] += dka * psi / p.C
            J[3, 2] += (ka - p.k_psi) / p.C
            return J
        J = np.zeros((4, 4))
        J[0, 1] = 1.0
        J[1, 0] = -(p.k_y + dfg) / p.m
        J[1, 1] = -2.0 * p.f_L / (V * p.m)
        J[1, 2] = 2.0 * p.f_L / p.m
        J[2, 3] = 1.0
        J[3, 0] = (dka * psi - 2.0 * p.f_T * p.l / p.r0 * dc) / p.C
        J[3, 2] = (ka - p.k_psi) / p.C
        J[3, 3] = -2.0 * p.f_T * p.l**2 / (V * p.C)
        return J

    def speed_derivative(self, t, x, speed):
        """``d rhs / d V`` (4,), for continuation in the speed."""
        p = self.params
        V = speed
        if not self.creep.is_linear:
            c = self._terms(float(x[0]))[0]
            _, _, dF, dM = self._saturated_creep(x, c, V, 0.0)
            # the creepages depend on V through y'/V and l psi'/V only
            dF_dV = -(dF[1] * x[1] + dF[3] * x[3]) / V
            dM_dV = -(dM[1] * x[1] + dM[3] * x[3]) / V
            return np.array([0.0, -dF_dV / p.m, 0.0, -dM_dV / p.C])
        return np.array([0.0, 2.0 * p.f_L / (p.m * V * V) * x[1], 0.0,
                         2.0 * p.f_T * p.l**2 / (p.C * V * V) * x[3]])

    def creepages(self, x, speed):
        """``(xi_x, xi_y)`` (1): longitudinal ``l psi'/V + (Delta_r/2)/r0`` and lateral ``y'/V - psi``."""
        p = self.params
        c = self._terms(float(x[0]))[0]
        return p.l * x[3] / speed + c / p.r0, x[1] / speed - x[2]

    def _saturated_creep(self, x, c, V, dc=None):
        """Creep force and yaw moment with their state gradients (:func:`saturated_creep_forces`)."""
        p = self.params
        return saturated_creep_forces(self.creep.law, self.creep.coulomb_limit(p), p.f_T, p.f_L,
                                      p.l, p.r0, x, c, V, dc)

    def forces(self, y) -> dict:
        """The nonlinear terms at lateral positions ``y`` (array): ``Delta_r/2`` (length),
        ``F_g`` (force, lateral blocks included), ``K_a`` (force length/rad)."""
        c, fg, ka = self._maps.values(y)
        for blk in self.lateral_blocks:
            fg = fg + np.asarray(blk(np.asarray(y, dtype=float)), dtype=float)
        return {"delta_r_half": c, "F_g": fg, "K_a": ka}

"""Linear stability of a vehicle: eigenvalues against Routh-Hurwitz, any order.

Two independent routes to the critical speed of the centred vehicle on given quasi-linear
gains (a cone of conicity ``alpha`` on every wheelset: the report's Section 3 model):

``'eigenvalues'``
    the spectral abscissa of :meth:`Vehicle.state_matrix` on a speed grid, its first sign
    change refined by bracketing;
``'routh-hurwitz'``
    the Routh array of the characteristic polynomial ``det(M s^2 + C s + K) / det(M)``,
    computed from determinants (:mod:`dfhunt.engine.routh`), its first sign change refined
    the same way; the frequency from the array's ``s^2`` row.

:func:`vehicle_linear_cross_check` runs both and refuses a disagreement.  The single
wheelset's closed form (report Section 3) is a quartic's: it is not a route for a vehicle.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Mapping

import numpy as np

from .._validation import check_choice
from ..engine.roots import grouped_bracketed_roots
from ..engine.routh import routh_crossing_frequency, routh_margin
from ..results import RecordResult, to_jsonable
from ._assembly import Vehicle
from ._equations import blocks_per_wheelset, per_wheelset

__all__ = ["VehicleLinearStability", "vehicle_linear_stability", "vehicle_linear_cross_check",
           "VEHICLE_LINEAR_METHODS", "VEHICLE_SPEED_GRID", "vehicle_profile_linearisation", "VEHICLE_ROUTES_RTOL", "spectral_abscissa"]

#: Speeds (length/time) searched for the first loss of stability: 0.1 to 2000, geometric.
VEHICLE_SPEED_GRID = np.geomspace(0.1, 2000.0, 241)
#: Relative tolerance of the refined critical speed.
VEHICLE_XTOL_REL = 1e-13
#: Largest relative disagreement of the two routes accepted by :func:`vehicle_linear_cross_check`.
VEHICLE_ROUTES_RTOL = 1e-6


def spectral_abscissa(vehicle: Vehicle, speed, conicity=0.0, lateral_stiffness=0.0,
                      yaw_stiffness=0.0) -> np.ndarray:
    """Largest real part of the eigenvalues of :meth:`Vehicle.state_matrix` (1/time), vectorized."""
    A = vehicle.state_matrix(speed, conicity, lateral_stiffness, yaw_stiffness)
    return np.max(np.linalg.eigvals(A).real, axis=-1)


def _routh_function(vehicle, gains):
    def fun(v, idx=None):
        return routh_margin(vehicle.characteristic_coefficients(v, *gains))
    return fun


def _eigen_function(vehicle, gains):
    def fun(v, idx=None):
        return spectral_abscissa(vehicle, v, *gains)
    return fun


def _first_crossing(fun, speeds):
    """``(V_cr, kind)`` of the first sign change of ``fun`` from > 0 (stable) to <= 0 on ``speeds``."""
    margin = fun(speeds)
    stable = margin > 0
    if not stable[0]:
        return math.nan, "unstable at the lowest speed searched"
    lost = np.flatnonzero(~stable)
    if not lost.size:
        return math.inf, "stable at every speed searched"
    j = lost[0]
    lo, hi = speeds[j - 1: j], speeds[j: j + 1]
    V = grouped_bracketed_roots(lambda v, idx: fun(v), lo, hi, margin[j - 1: j], margin[j: j + 1],
                                xtol_rel=VEHICLE_XTOL_REL)
    return float(V[0]), "boundary"


def _eigen_route(vehicle, gains, speeds):
    V, kind = _first_crossing(lambda v: -spectral_abscissa(vehicle, v, *gains), speeds)
    if not math.isfinite(V):
        return V, math.nan, kind, None
    A = vehicle.state_matrix(V, *gains)
    ev, vec = np.linalg.eig(A)
    k = int(np.argmax(ev.real))
    return V, abs(float(ev[k].imag)), kind, vec[0::2, k]


def _routh_route(vehicle, gains, speeds):
    V, kind = _first_crossing(_routh_function(vehicle, gains), speeds)
    if not math.isfinite(V):
        return V, math.nan, kind, None
    w = float(routh_crossing_frequency(vehicle.characteristic_coefficients(V, *gains)))
    return V, (w if math.isfinite(w) else 0.0), kind, None


#: Registry of the vehicle's linear routes: name -> ``route(vehicle, gains, speeds)``.
VEHICLE_LINEAR_METHODS = {"eigenvalues": _eigen_route, "routh-hurwitz": _routh_route}


@dataclass(frozen=True, repr=False)
class VehicleLinearStability(RecordResult):
    """Linear stability boundary of a vehicle on quasi-linear wheelset gains.

    Attributes
    ----------
    vehicle : str
        The vehicle's name.
    critical_speed : float
        Lowest speed at which the centred vehicle loses stability (length/time); ``inf``
        when stable at every speed of the search, NaN when unstable at its lowest speed.
    oscillation_frequency : float
        Frequency of the critical eigenvalue pair at the boundary (rad/time); 0 for a
        divergence (a real eigenvalue crossing).
    kind : str
        ``'hopf'``, ``'divergence'``, or why there is no boundary.
    kinematic_frequency, rigid_bogie_frequency : float
        At the critical speed: ``V sqrt(alpha / (r0 l))`` of the leading wheelset and the
        rigid bogie's (:meth:`Vehicle.kinematic_frequency`) (rad/time; NaN for one wheelset
        or a vehicle on gains other than a cone).
    conicity : tuple of float
        The conicity of every wheelset (1).
    method : str
    model : str
        ``'section-3-cone'`` (``K_g = K_a = 0``), ``'profile-linearised'`` or ``'quasi-linear'``.
    lateral_stiffness, yaw_stiffness : tuple of float
        Every wheelset's ``K_g`` (force/length) and ``K_a`` (force length/rad).
    order : int
        Number of states (the degree of the characteristic polynomial).
    mode_shape : Mapping[str, complex]
        (``'eigenvalues'``) every coordinate of the critical eigenvector, scaled so that
        the leading wheelset's lateral displacement is 1: amplitude ratio and phase.
    units : Mapping[str, str]
    """

    vehicle: str
    critical_speed: float
    oscillation_frequency: float
    kind: str
    kinematic_frequency: float
    rigid_bogie_frequency: float
    conicity: tuple
    method: str
    order: int
    model: str = "section-3-cone"
    lateral_stiffness: tuple = ()
    yaw_stiffness: tuple = ()
    mode_shape: Mapping = field(default_factory=dict)
    units: Mapping = field(default_factory=dict)

    no_plot_reason = "a few numbers at one boundary; plot a bifurcation diagram for a picture"

    def to_dict(self) -> dict:
        """JSON-safe dictionary (complex mode shape as real/imag) with a ``units`` mapping."""
        out = {f: to_jsonable(getattr(self, f)) for f in (
            "vehicle", "critical_speed", "oscillation_frequency", "kind", "kinematic_frequency",
            "rigid_bogie_frequency", "method", "order", "model")}
        for f in ("conicity", "lateral_stiffness", "yaw_stiffness"):
            out[f] = list(getattr(self, f))
        out["mode_shape"] = {k: to_jsonable(v) for k, v in self.mode_shape.items()}
        out["units"] = dict(self.units)
        return out

    def _repr_items(self):
        u = self.units.get("critical_speed", "")
        return [f"vehicle={self.vehicle}", f"critical_speed={self.critical_speed:.6g} {u}",
                f"oscillation_frequency={self.oscillation_frequency:.6g} "
                f"{self.units.get('oscillation_frequency', '')}", f"kind={self.kind}",
                f"method={self.method}", f"order={self.order}"]


def _mode_shape(vehicle, vec):
    if vec is None:
        return {}
    lead = vehicle.coordinates.index(f"y_{vehicle.wheelsets[0].name}")
    ref = vec[lead] if abs(vec[lead]) > 0 else vec[np.argmax(np.abs(vec))]
    return {q: complex(v / ref) for q, v in zip(vehicle.coordinates, vec)}


def _each_wheelset(value, n: int, what: str) -> np.ndarray:
    """``value`` as one finite number per wheelset (a scalar applies to all), or ``ValueError``."""
    try:
        g = np.asarray(value, dtype=float)
        out = np.broadcast_to(g, (n,)) if g.ndim <= 1 else None
    except (TypeError, ValueError):
        out = None
    if out is None or not np.all(np.isfinite(out)):
        raise ValueError(f"`{what}` takes one finite number for every wheelset or one per wheelset "
                         f"({n}); got {value!r}.")
    return out


def vehicle_profile_linearisation(vehicle: Vehicle, profile, lateral_blocks=()) -> tuple:
    """Each wheelset's centred conicity, ``K_g`` and ``K_a`` on its own profile (``Y -> 0``).

    Parameters
    ----------
    vehicle : Vehicle
    profile : profile or sequence of profiles
        One profile for every wheelset, or one per wheelset (the profile protocol of
        :mod:`dfhunt.wheelset.profile`), in the vehicle's length unit.
    lateral_blocks : sequence, default ()
        Extra lateral blocks of every wheelset (e.g. the flange deadband spring), or one
        sequence per wheelset (as :class:`~dfhunt.vehicle.VehicleEquations` takes them), each
        wheelset's linearised at zero amplitude.

    Returns
    -------
    conicity, lateral_stiffness, yaw_stiffness : ndarray, shape ``(n_wheelsets,)``
        ``alpha_e*(0)`` (1), ``K_g*(0)`` in series with each wheelset's ``k_track``
        (force/length) plus the blocks' describing functions at 0, and ``K_a*(0)``
        (force length/rad), each with the wheelset's own load and ``l``.
    """
    from ..wheelset.report_df import series_stiffness

    profiles = per_wheelset(profile, vehicle.n_wheelsets, "profile")
    blocks_each = blocks_per_wheelset(lateral_blocks, vehicle.n_wheelsets)
    out = []
    for w, prof, blocks in zip(vehicle.wheelsets, profiles, blocks_each):
        if getattr(prof, "length_unit", None) != vehicle.units.length:
            raise ValueError(
                f"profile {getattr(prof, 'name', '')!r} is in {getattr(prof, 'length_unit', '?')!r}, "
                f"the vehicle in {vehicle.units.length!r}: convert it with "
                f"profile.to_length_unit({vehicle.units.length!r}).")
        alpha = float(np.asarray(prof.conicity_df(0.0)))
        kg = float(series_stiffness(float(np.asarray(prof.gravitational_stiffness_df(0.0, w.load, w.l))),
                                    w.k_track))
        kg += sum(float(np.real(np.asarray(b.describing_function(0.0)))) for b in blocks)
        ka = float(np.asarray(prof.yaw_gravitational_stiffness_df(0.0, w.load, w.l)))
        out.append((alpha, kg, ka))
    return tuple(np.array(x) for x in zip(*out))


def vehicle_linear_stability(vehicle: Vehicle, conicity=None, *, profile=None,
                             lateral_stiffness=0.0, yaw_stiffness=0.0, lateral_blocks=(),
                             method: str = "eigenvalues", speeds=None) -> VehicleLinearStability:
    """Critical speed of the centred vehicle with the given gains on every wheelset.

    Parameters
    ----------
    vehicle : Vehicle
    conicity : float or sequence of float, optional
        Conicity of every wheelset (1), or one per wheelset, > 0.  With the default zero
        gravitational stiffnesses this is the report's Section 3 cone on every wheelset.
    profile : profile or sequence of profiles, optional
        Instead of ``conicity``: linearise the profile of every wheelset (one for all or one
        each) at ``y = 0`` with its own ``K_g``, ``K_a`` (:func:`vehicle_profile_linearisation`).
    lateral_blocks : sequence, default ()
        With ``profile``: every wheelset's extra lateral blocks, linearised at zero amplitude.
    lateral_stiffness, yaw_stiffness : float or sequence, default 0
        Gravitational stiffnesses ``K_g`` (force/length) and ``K_a`` (force length/rad) of
        every wheelset or one per wheelset (a profile linearised at ``y = 0``).
    method : {'eigenvalues', 'routh-hurwitz'}
    speeds : array_like, optional
        Increasing speeds (length/time) searched for the first loss of stability; default
        :data:`VEHICLE_SPEED_GRID`.

    Returns
    -------
    VehicleLinearStability

    Examples
    --------
    >>> from dfhunt.vehicle import get_vehicle
    >>> r = vehicle_linear_stability(get_vehicle("cooperrider-dytsi"), 0.1)
    >>> r.kind, r.order, r.units["critical_speed"]
    ('hopf', 14, 'm/s')
    """
    if not isinstance(vehicle, Vehicle):
        raise TypeError(f"`vehicle` must be a Vehicle (dfhunt.vehicle.get_vehicle); got "
                        f"{type(vehicle).__name__}.")
    route = check_choice(method, VEHICLE_LINEAR_METHODS, "method",
                         hint="(the closed form is the single wheelset's quartic: not a vehicle route)")
    nw = vehicle.n_wheelsets
    model = "section-3-cone"
    if profile is not None:
        if conicity is not None or np.any(lateral_stiffness) or np.any(yaw_stiffness):
            raise ValueError("pass either `conicity` (with optional gains) or `profile` (linearised "
                             "with its own K_g, K_a), not both.")
        conicity, lateral_stiffness, yaw_stiffness = vehicle_profile_linearisation(
            vehicle, profile, lateral_blocks)
        model = "profile-linearised"
        flat = [w.name for w, a in zip(vehicle.wheelsets, conicity) if not a > 0]
        if flat:
            raise ValueError(
                f"the profile has centred conicity {float(min(conicity)):.4g} <= 0 on wheelset "
                f"{flat[0]} of {vehicle.name!r}: the linear model has no kinematic oscillation, so "
                "there is no linear critical speed; use a profile with Delta_r'(0) > 0.")
    elif conicity is None:
        raise ValueError("`conicity` (a cone on every wheelset) or `profile` is needed; e.g. "
                         "vehicle_linear_stability(get_vehicle('cooperrider-dytsi'), 0.1).")
    elif tuple(lateral_blocks):
        raise ValueError("`lateral_blocks` are linearised with a `profile`; pass `profile=` too.")
    elif np.any(lateral_stiffness) or np.any(yaw_stiffness):
        model = "quasi-linear"
    gains = tuple(_each_wheelset(g, nw, name) for g, name in (
        (conicity, "conicity"), (lateral_stiffness, "lateral_stiffness"), (yaw_stiffness, "yaw_stiffness")))
    alpha = gains[0]
    if not np.all(alpha > 0):
        raise ValueError(f"`conicity` must be > 0 on every wheelset; got {alpha.tolist()}.")
    grid = VEHICLE_SPEED_GRID if speeds is None else np.asarray(speeds, dtype=float)
    if grid.ndim != 1 or grid.size < 2 or not np.all(np.diff(grid) > 0) or not grid[0] > 0:
        raise ValueError("`speeds` must be increasing positive speeds (length/time), at least two.")
    V, omega, kind, vec = route(vehicle, gains, grid)
    if kind == "boundary":
        kind = "hopf" if omega > 1e-9 * max(1.0, V) else "divergence"
    cone = model == "section-3-cone"
    kin = vehicle.kinematic_frequency(V, alpha[0]) if cone and math.isfinite(V) else {}
    L, T = vehicle.units.length, vehicle.units.time
    return VehicleLinearStability(
        vehicle=vehicle.name, critical_speed=V, oscillation_frequency=omega, kind=kind,
        kinematic_frequency=float(kin.get("wheelset", math.nan)),
        rigid_bogie_frequency=float(kin.get("rigid_bogie", math.nan)),
        conicity=tuple(float(a) for a in alpha), method=method, order=vehicle.order, model=model,
        lateral_stiffness=tuple(float(g) for g in gains[1]),
        yaw_stiffness=tuple(float(g) for g in gains[2]),
        mode_shape=_mode_shape(vehicle, vec),
        units={"critical_speed": f"{L}/{T}", "oscillation_frequency": f"rad/{T}",
               "kinematic_frequency": f"rad/{T}", "rigid_bogie_frequency": f"rad/{T}",
               "conicity": "1", "lateral_stiffness": f"{vehicle.units.force}/{L}",
               "yaw_stiffness": f"{vehicle.units.force} {L}/rad", "mode_shape": f"{L}/{L} or rad/{L}"},
    )


def vehicle_linear_cross_check(vehicle: Vehicle, conicity=None, *, rtol: float = VEHICLE_ROUTES_RTOL,
                               **kwargs) -> dict:
    """Both routes; refuse (``ValueError`` naming both answers) when they disagree beyond ``rtol``.

    Returns ``{'eigenvalues': ..., 'routh-hurwitz': ..., 'spread': relative difference}``.
    """
    res = {m: vehicle_linear_stability(vehicle, conicity, method=m, **kwargs)
           for m in VEHICLE_LINEAR_METHODS}
    a, b = (res[m].critical_speed for m in VEHICLE_LINEAR_METHODS)
    if math.isfinite(a) and math.isfinite(b):
        spread = abs(a - b) / abs(a)
    else:
        spread = 0.0 if (a == b or (math.isnan(a) and math.isnan(b))) else math.inf
    if not spread <= rtol:
        u = res["eigenvalues"].units["critical_speed"]
        raise ValueError(f"the linear routes disagree for vehicle {vehicle.name!r}: eigenvalues "
                         f"{a:.9g} {u}, Routh-Hurwitz {b:.9g} {u} (relative {spread:.2g} > {rtol:g}); "
                         "the result is not reliable for these parameters.")
    res["spread"] = spread
    return res

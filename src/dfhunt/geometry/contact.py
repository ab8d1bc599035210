"""Rigid contact geometry of a wheelset on two rails: rolling radii, ``Delta_r(y)``, contact angles.

The wheelset is a rigid body; each wheel touches its rail where the vertical
gap between the two profiles is smallest (the wheel is lowered onto the
rails).  For every lateral displacement ``y`` of the wheelset (positive
towards the right rail, so that ``Delta_r = r_right - r_left`` grows with
``y``) the result holds the rolling radii, ``Delta_r``, the contact angles,
the contact-point positions on wheels and rails and where the contact point
jumps.

Set-up (:class:`ContactSetup`), all lengths in mm.  Its defaults are the EN 15302
reference set-up of cases E1/E2 (wheel diameters 920/920 mm, gauge
1435.16 mm) with the conventions established by reproducing the standard's
reference ``Delta_r`` from the reference profiles (``docs/geometry.md``):

* profiles in the frame of :mod:`dfhunt.geometry.profiles` (``y`` negative
  towards the track centre, ``z`` up; wheel origin on the measuring circle
  70 mm outboard of the flange back; rails as installed, cant included);
* the **gauge** is measured between the gauge points, the points of the rail
  heads' gauge faces ``gauge_depth`` = 14 mm below the top of rail (the
  highest point of the installed rail profile);
* the wheels' flange backs are ``flange_back_spacing`` = 1360 mm apart, so the
  measuring circles are ``1360 + 2 * 70 = 1500`` mm apart;
* ``rail_inclination`` = 0: the rail data are taken as installed (the EN 15302
  and Manchester-benchmark rails are already canted 1:40); give ``atan(1/40)``
  for an upright rail drawing;
* **no wheelset roll** (``roll=False``): each wheel is lowered onto its rail
  independently, which reproduces the reference best.  ``roll=True`` solves the
  rigid-body roll angle for which both wheels touch (Newton iterations on the
  difference of the two minimum gaps).  Then it matters where ``y`` is
  measured: at the axle centre (``lateral_reference='axle'``, the default) the
  wheels' rail-level points move by ``y + r0 sin(roll)``, which raises
  ``Delta_r`` by about ``2 tan(gamma) r0 roll`` (2 mm on the reference flanks);
  at rail level (``'rail'``) the reference is reproduced within 0.2 / 0.1 mm
  (E1 / E2) — the remaining difference is the relative rotation of wheel and
  rail, to which the conformal worn profiles are sensitive.

With ``knife_edge=True`` each rail is the report's knife edge (Garg,
Section 4): contact at a fixed lateral position in the track, the wheel's
measuring circle when centred (plus ``knife_edge_position``), so that
``r_right = r0 + g(y) - g(0)`` exactly.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from .._validation import check_finite, check_kwargs, check_positive
from ..results import TabularResult
from .profiles import MEASURING_DISTANCE_MM, ProfileData

__all__ = ["ContactSetup", "ContactGeometry", "contact_geometry", "gauge_point",
           "DEFAULT_Y_GRID", "EN15302_SETUP", "LATERAL_REFERENCES"]

#: Default lateral displacements (mm): -8 .. 8 mm in 0.1 mm steps.
DEFAULT_Y_GRID = np.round(np.arange(-80, 81) * 0.1, 10)
#: Elements per vectorized block of the contact search (y values x wheel samples).
BLOCK_ELEMENTS = 2_000_000
#: Where the lateral displacement ``y`` is measured when the wheelset rolls: name ->
#: ``f(y, roll, r0) = lateral displacement of the axle centre`` (mm).  'axle': ``y`` is the axle
#: centre's; 'rail': ``y`` is that of the wheelset's points at rail level, ``r0`` below the axle,
#: so the axle moves by ``y - r0 sin(roll)``.  Without roll both are the same.
LATERAL_REFERENCES = {
    "axle": lambda y, phi, r0: y,
    "rail": lambda y, phi, r0: y - r0 * np.sin(phi),
}
#: Newton iterations and tolerance (rad) of the wheelset roll angle.
ROLL_ITERATIONS = 40
ROLL_TOLERANCE = 1e-12
ROLL_STEP = 1e-7


@dataclass(frozen=True)
class ContactSetup:
    """Geometry of the wheelset on the track (mm, rad).

    Parameters
    ----------
    gauge : float, default 1435.16
        Track gauge between the gauge points (mm).
    gauge_depth : float, default 14
        Depth of the gauge points below the top of rail (mm).
    flange_back_spacing : float, default 1360
        Distance between the wheels' flange backs (mm).
    measuring_distance : float, default 70
        Distance of the measuring circle from the flange back (mm).
    radius_right, radius_left : float, default 460
        Wheel radii on the measuring circles (mm).
    rail_inclination : float, default 0
        Cant (rad) added to the rail data, top towards the track centre; 0 takes the
        data as installed.
    roll : bool, default False
        Solve the wheelset roll angle (see the module docstring).
    knife_edge : bool, default False
        Knife-edge rails (the report's assumption).
    knife_edge_position : float, default 0
        Wheel coordinate (mm) touched by the knife edge when centred.
    resolution : float, default 0.01
        Spacing (mm) of the wheel samples of the contact search; the minimum is
        refined below it by a parabola.
    jump_threshold : float, default 3.0
        A move of the wheel contact point larger than this (mm) between two
        consecutive ``y`` is reported as a contact-point jump.
    lateral_reference : {'axle', 'rail'}, default 'axle'
        With ``roll``: whether ``y`` is the lateral displacement of the axle
        centre or of the wheelset at rail level (:data:`LATERAL_REFERENCES`).
    """

    gauge: float = 1435.16
    gauge_depth: float = 14.0
    flange_back_spacing: float = 1360.0
    measuring_distance: float = MEASURING_DISTANCE_MM
    radius_right: float = 460.0
    radius_left: float = 460.0
    rail_inclination: float = 0.0
    roll: bool = False
    knife_edge: bool = False
    knife_edge_position: float = 0.0
    resolution: float = 0.01
    jump_threshold: float = 3.0
    lateral_reference: str = "axle"

    def __post_init__(self):
        if self.lateral_reference not in LATERAL_REFERENCES:
            raise ValueError(
                f"`lateral_reference` must be one of {sorted(LATERAL_REFERENCES)}; got "
                f"{self.lateral_reference!r}."
            )
        for name in ("gauge", "gauge_depth", "flange_back_spacing", "measuring_distance",
                     "radius_right", "radius_left", "resolution", "jump_threshold"):
            object.__setattr__(self, name, check_positive(getattr(self, name), name, "mm"))
        object.__setattr__(self, "rail_inclination",
                           check_finite(self.rail_inclination, "rail_inclination", "rad"))
        object.__setattr__(self, "knife_edge_position",
                           check_finite(self.knife_edge_position, "knife_edge_position", "mm"))
        if abs(self.rail_inclination) > 0.2:
            raise ValueError(
                f"`rail_inclination` must be a small angle in rad (1:40 is {math.atan(1 / 40):.5f}); "
                f"got {self.rail_inclination}."
            )
        if self.resolution > 0.5:
            raise ValueError(f"`resolution` must be <= 0.5 mm; got {self.resolution}.")

    def replace(self, **changes) -> "ContactSetup":
        """A copy with some fields changed (validated); unknown names raise."""
        names = {f.name for f in dataclasses.fields(self)}
        unknown = set(changes) - names
        if unknown:
            raise TypeError(f"ContactSetup has no field(s) {sorted(unknown)}; fields: {sorted(names)}")
        return dataclasses.replace(self, **changes)

    @property
    def measuring_circle_spacing(self) -> float:
        """Distance between the two measuring circles (mm): ``flange_back_spacing + 2 measuring_distance``."""
        return self.flange_back_spacing + 2.0 * self.measuring_distance

    def to_dict(self) -> dict:
        """JSON-safe description."""
        return dataclasses.asdict(self)


#: The EN 15302 reference set-up of cases E1 and E2 (the defaults).
EN15302_SETUP = ContactSetup()


def gauge_point(rail: ProfileData, depth: float = 14.0) -> tuple[float, float]:
    """Gauge point of a rail profile: on the gauge face, ``depth`` below the top of rail.

    The top of rail is the highest point of the profile; the gauge point is the
    first point below it by ``depth`` when walking from the top towards the
    track centre (negative ``y``).

    Returns
    -------
    (y, z) : float (mm)

    Raises
    ------
    ValueError
        If the profile does not reach ``depth`` below its top on the gauge side.

    Examples
    --------
    >>> y = np.linspace(-36, 36, 721)
    >>> rail = ProfileData(y, -y ** 2 / 60, "rail")          # a parabolic head
    >>> [round(v, 6) for v in gauge_point(rail)]
    [-28.982753, -14.0]
    """
    from scipy.optimize import brentq

    d = check_positive(depth, "gauge_depth", "mm")
    ys, zs = rail.graph()
    spl = rail.spline()
    fine = np.linspace(ys[0], ys[-1], max(20001, 20 * ys.size))
    zf = spl(fine)
    itop = int(np.argmax(zf))
    z_top = float(zf[itop])
    level = z_top - d
    below = np.flatnonzero(zf[: itop + 1][::-1] < level)
    if below.size == 0:
        raise ValueError(
            f"rail profile {rail.name!r} does not reach {d:g} mm below its top (z = {z_top:g} mm) on "
            "the gauge side; the gauge point is undefined. Use a profile that covers the gauge face "
            "or a smaller `gauge_depth`."
        )
    j = itop - int(below[0])
    y_gp = brentq(lambda t: float(spl(t)) - level, fine[j], fine[j + 1], xtol=1e-12)
    return float(y_gp), float(level)


@dataclass(frozen=True, repr=False)
class ContactGeometry(TabularResult):
    """Rigid contact geometry against the wheelset's lateral displacement.

    Attributes
    ----------
    y : ndarray
        Lateral displacement of the wheelset (mm), positive towards the right rail.
    delta_r : ndarray
        Rolling-radius difference ``r_right - r_left`` (mm).
    r_right, r_left : ndarray
        Rolling radii (mm).
    contact_angle_right, contact_angle_left : ndarray
        Contact angles (rad) in the track frame: inclination of the common
        tangent at the contact point, positive when the contact normal points
        towards the track centre (flange side), as for the tread cone; without
        roll ``tan`` of them is the wheel profile slope at the contact point,
        with roll the slope turned by ``+roll`` (right) / ``-roll`` (left).
    y_wheel_right, y_wheel_left : ndarray
        Contact point on each wheel profile (mm, wheel coordinates).
    y_rail_right, y_rail_left : ndarray
        Contact point on each rail profile (mm, rail coordinates).
    roll : ndarray
        Wheelset roll angle (rad), positive raising the right wheel; 0 without ``roll``.
    jump_right, jump_left : ndarray of bool
        True where the wheel contact point moved by more than
        ``setup.jump_threshold`` since the previous ``y``.
    second_gap_right, second_gap_left : ndarray
        Separation (mm) at the competing contact point: the lowest other local
        minimum of the wheel-rail gap farther than ``setup.jump_threshold`` along
        the wheel from the contact point (NaN if there is none).  Near 0 means (near) two-point contact, where the contact point is
        about to jump; NaN with knife-edge rails.
    y_wheel2_right, y_wheel2_left : ndarray
        Wheel coordinate (mm) of that competing point.
    valid : ndarray of bool
    reason : ndarray of str
        E.g. contact at the end of the profile data (flange climbing, data too short).
    setup : ContactSetup
    wheel_right, wheel_left, rail_right, rail_left : str
        Names of the profiles.
    units : Mapping[str, str]
    notes : tuple of str
        Frame remarks on the profiles (:func:`dfhunt.geometry.frame.check_frame`) and how
        wheels were normalised into the frame; empty when there is nothing to say.
    """

    y: np.ndarray
    delta_r: np.ndarray
    r_right: np.ndarray
    r_left: np.ndarray
    contact_angle_right: np.ndarray
    contact_angle_left: np.ndarray
    y_wheel_right: np.ndarray
    y_wheel_left: np.ndarray
    y_rail_right: np.ndarray
    y_rail_left: np.ndarray
    roll: np.ndarray
    jump_right: np.ndarray
    jump_left: np.ndarray
    second_gap_right: np.ndarray
    second_gap_left: np.ndarray
    y_wheel2_right: np.ndarray
    y_wheel2_left: np.ndarray
    valid: np.ndarray
    reason: np.ndarray
    setup: ContactSetup
    wheel_right: str = ""
    wheel_left: str = ""
    rail_right: str = ""
    rail_left: str = ""
    units: Mapping[str, str] = field(default_factory=dict)
    notes: tuple = ()

    _columns: ClassVar[tuple[str, ...]] = (
        "y", "delta_r", "r_right", "r_left", "contact_angle_right", "contact_angle_left",
        "y_wheel_right", "y_wheel_left", "y_rail_right", "y_rail_left", "roll",
        "jump_right", "jump_left", "second_gap_right", "second_gap_left", "y_wheel2_right",
        "y_wheel2_left", "valid", "reason",
    )

    def _metadata(self):
        return {"setup": self.setup.to_dict(), "wheel_right": self.wheel_right,
                "wheel_left": self.wheel_left, "rail_right": self.rail_right,
                "rail_left": self.rail_left, "notes": list(self.notes)}

    @property
    def jumps(self) -> list[dict]:
        """Contact-point jumps: ``[{'side', 'y_from', 'y_to', 'wheel_from', 'wheel_to'}, ...]`` (mm)."""
        out = []
        for side, flags, yw in (("right", self.jump_right, self.y_wheel_right),
                                ("left", self.jump_left, self.y_wheel_left)):
            for i in np.flatnonzero(flags):
                out.append({"side": side, "y_from": float(self.y[i - 1]), "y_to": float(self.y[i]),
                            "wheel_from": float(yw[i - 1]), "wheel_to": float(yw[i])})
        return out

    def valid_range(self) -> tuple[float, float]:
        """The contiguous interval of ``y`` around the centred position where every row is valid (mm)."""
        i0 = int(np.argmin(np.abs(self.y)))
        if not self.valid[i0]:
            raise ValueError("the row nearest y = 0 is invalid; see `reason`.")
        lo = i0
        while lo > 0 and self.valid[lo - 1]:
            lo -= 1
        hi = i0
        while hi < self.y.size - 1 and self.valid[hi + 1]:
            hi += 1
        return float(self.y[lo]), float(self.y[hi])

    def delta_r_table(self):
        """The valid part of ``Delta_r(y)`` as a :class:`~dfhunt.geometry.conicity.DeltaRTable` (mm)."""
        from .delta_r import DeltaRTable

        lo, hi = self.valid_range()
        m = (self.y >= lo) & (self.y <= hi)
        return DeltaRTable(self.y[m], self.delta_r[m], "mm",
                           f"{self.wheel_right}/{self.wheel_left} on {self.rail_right}")

    def equivalent_conicity(self, amplitudes, method: str = "en15302", **kwargs):
        """Equivalent conicity of this ``Delta_r``; see :func:`dfhunt.geometry.equivalent_conicity`."""
        from .conicity import equivalent_conicity

        kwargs.setdefault("r0", 0.5 * (self.setup.radius_right + self.setup.radius_left))
        kwargs.setdefault("e", 0.5 * self.setup.measuring_circle_spacing)
        res = equivalent_conicity(self.delta_r_table(), amplitudes, method, **kwargs)
        return dataclasses.replace(res, notes=tuple(self.notes) + res.notes) if self.notes else res

    def to_profile(self, **kwargs):
        """This table as a profile-protocol object; see :meth:`TabulatedProfile.from_contact`."""
        from .tabulated import TabulatedProfile

        return TabulatedProfile.from_contact(self, **kwargs)

    def plot(self, quantity: str = "delta_r", ax=None, **kwargs):
        """Plot a column against ``y``; see :func:`dfhunt.plotting.geometry.contact_plot`."""
        from ..plotting.geometry import contact_plot

        return contact_plot(self, quantity=quantity, ax=ax, **kwargs)


class _Side:
    """One wheel on one rail, in the rail's local frame."""

    def __init__(self, wheel: ProfileData, rail: ProfileData, setup: ContactSetup, radius: float):
        if wheel.kind != "wheel":
            raise ValueError(f"profile {wheel.name!r} is a {wheel.kind} profile; a wheel is needed.")
        if rail is None and not setup.knife_edge:
            raise ValueError("`rail` is None: a rail profile is needed unless knife_edge=True.")
        if rail is not None and rail.kind != "rail" and not setup.knife_edge:
            raise ValueError(f"profile {rail.name!r} is a {rail.kind} profile; a rail is needed.")
        if setup.rail_inclination and not setup.knife_edge:
            rail = rail.rotated(setup.rail_inclination)
        self.wheel, self.rail = wheel, rail
        self.zw = wheel.spline()
        self.dzw = self.zw.derivative()
        yw, _ = wheel.graph()
        n = int(math.floor((yw[-1] - yw[0]) / setup.resolution)) + 1
        self.yw = yw[0] + setup.resolution * np.arange(n)
        self.zeta = self.zw(self.yw) - radius  # wheel surface below the axle (wheelset frame)
        self.radius = radius
        self.h = setup.resolution
        self.jump_threshold = setup.jump_threshold
        d = 0.5 * setup.measuring_circle_spacing  # wheel origin from the track centre
        if setup.knife_edge:
            self.knife = True
            self.dw = 0.0
            self.y_knife = setup.knife_edge_position
            self.zr = None
        else:
            self.knife = False
            self.zr = rail.spline()
            yr, _ = rail.graph()
            self.yr_lo, self.yr_hi = float(yr[0]), float(yr[-1])
            y_gp, _ = gauge_point(rail, setup.gauge_depth)
            c = 0.5 * setup.gauge - y_gp  # rail origin from the track centre
            self.dw = d - c  # wheel origin in rail coordinates, centred wheelset
        self.d = d

    def solve(self, u, phi, side_sign):
        """Contact for outward displacements ``u`` (mm) and roll ``phi`` (rad, + raises the right)."""
        if self.knife:
            yc = self.y_knife - u
            ok = (yc >= self.yw[0]) & (yc <= self.yw[-1])
            ycc = np.clip(yc, self.yw[0], self.yw[-1])
            gap = np.zeros_like(u)
            reason = np.where(ok, "", "knife edge outside the wheel profile data")
            return ycc, ycc + u, gap, reason, np.full(u.shape, np.nan), np.full(u.shape, np.nan)
        n_u = u.size
        out_y = np.empty(n_u)
        out_gap = np.empty(n_u)
        out_yr = np.empty(n_u)
        out_sep = np.empty(n_u)
        out_y2 = np.empty(n_u)
        edge = np.zeros(n_u, dtype=bool)
        M = self.yw.size
        step = max(1, BLOCK_ELEMENTS // M)
        for b0 in range(0, n_u, step):
            sl = slice(b0, min(n_u, b0 + step))
            uu = u[sl][:, None]
            ph = phi[sl][:, None] * side_sign
            cs, sn = np.cos(ph), np.sin(ph)
            # wheel point (eta = d + yw outward, zeta) rotated by the roll, in rail coordinates
            eta = self.d + self.yw[None, :]
            yr = cs * eta - sn * self.zeta[None, :] - self.d + self.dw + uu
            zwt = sn * eta + cs * self.zeta[None, :]
            inside = (yr >= self.yr_lo) & (yr <= self.yr_hi)
            g = np.where(inside, zwt - self.zr(np.clip(yr, self.yr_lo, self.yr_hi)), np.inf)
            k = np.argmin(g, axis=1)
            rows = np.arange(k.size)
            km = np.clip(k, 1, M - 2)
            g0, g1, g2 = g[rows, km - 1], g[rows, km], g[rows, km + 1]
            den = g0 - 2.0 * g1 + g2
            with np.errstate(invalid="ignore", divide="ignore"):
                off = np.where(np.isfinite(den) & (den > 0), 0.5 * (g0 - g2) / den, 0.0)
            off = np.clip(off, -0.5, 0.5)
            out_y[sl] = self.yw[km] + off * self.h
            yr_k, yr_n = yr[rows, km], yr[rows, np.where(off >= 0, km + 1, km - 1)]
            out_yr[sl] = yr_k + np.abs(off) * (yr_n - yr_k)
            out_gap[sl] = np.where(np.isfinite(den) & (den > 0), g1 - 0.125 * (g0 - g2) * off * 2, g1)
            edge[sl] = (k == 0) | (k == M - 1) | ~np.isfinite(g0) | ~np.isfinite(g2)
            # competing contact: the lowest gap farther than jump_threshold from the contact point
            far = np.abs(self.yw[None, :] - self.yw[k][:, None]) > self.jump_threshold
            local_min = np.zeros(g.shape, dtype=bool)
            local_min[:, 1:-1] = (g[:, 1:-1] < g[:, :-2]) & (g[:, 1:-1] <= g[:, 2:])
            g_far = np.where(far & local_min, g, np.inf)
            k2 = np.argmin(g_far, axis=1)
            sep = g_far[rows, k2] - g[rows, k]
            out_sep[sl] = np.where(np.isfinite(sep), sep, np.nan)
            out_y2[sl] = np.where(np.isfinite(sep), self.yw[k2], np.nan)
        y_rail = out_yr
        reason = np.where(edge, "contact at the end of the wheel or rail profile data "
                                "(flange climbing or profile data too short)", "")
        return out_y, y_rail, out_gap, reason, out_sep, out_y2


def contact_geometry(wheel: ProfileData, rail: ProfileData, y=None, *,
                     left_wheel: ProfileData | None = None, left_rail: ProfileData | None = None,
                     setup: ContactSetup | None = None, **kwargs) -> ContactGeometry:
    """Rigid contact geometry of a wheelset on two rails (vectorized over ``y``).

    Parameters
    ----------
    wheel : ProfileData
        Right wheel profile (and the left one unless ``left_wheel`` is given),
        in the frame of :mod:`dfhunt.geometry.profiles`.
    rail : ProfileData or None
        Right rail profile (and the left one unless ``left_rail`` is given);
        ignored (may be None) with ``knife_edge=True``.
    y : array_like, optional
        Lateral displacements (mm), 1-D, increasing; default :data:`DEFAULT_Y_GRID`.
    left_wheel, left_rail : ProfileData, optional
        Profiles of the left side, each in its own local frame (flange towards
        the track centre at negative ``y``): a mirror image is not needed.
    setup : ContactSetup, optional
        Default :data:`EN15302_SETUP`.  Keyword arguments named like its fields
        override it (``gauge=1435``, ``roll=True``, ...).

    Returns
    -------
    ContactGeometry

    Raises
    ------
    ValueError
        Profiles of the wrong kind or not in dfhunt's frame (a mirrored wheel, one whose
        origin is not on the measuring circle: :func:`dfhunt.geometry.frame.check_frame`),
        a rail without a gauge point, bad ``y``.

    Examples
    --------
    >>> yy = np.linspace(-70, 60, 1301)
    >>> cone = ProfileData(yy, 0.05 * yy, "wheel")            # a 1:20 cone (radius falls outboard)
    >>> g = contact_geometry(cone, None, [-2.0, 0.0, 2.0], knife_edge=True)
    >>> [round(float(v), 9) for v in g.delta_r]                 # 2 * 0.05 * y
    [-0.2, 0.0, 0.2]
    """
    setup = EN15302_SETUP if setup is None else setup
    if not isinstance(setup, ContactSetup):
        raise ValueError(f"`setup` must be a ContactSetup; got {type(setup).__name__}.")
    if kwargs:
        fields = {f.name for f in dataclasses.fields(ContactSetup)}
        unknown = {k: v for k, v in kwargs.items() if k not in fields}
        check_kwargs(unknown, "contact_geometry")
        setup = setup.replace(**kwargs)
    yq = DEFAULT_Y_GRID if y is None else np.asarray(y, dtype=float)
    if yq.ndim != 1 or yq.size < 1:
        raise ValueError("`y` must be a non-empty 1-D array of lateral displacements (mm).")
    if not np.all(np.isfinite(yq)):
        raise ValueError("`y` must be finite (mm).")
    if yq.size > 1 and np.any(np.diff(yq) <= 0):
        raise ValueError("`y` must be strictly increasing (mm); sort it and drop duplicates.")
    right = _Side(wheel, rail, setup, setup.radius_right)
    left = _Side(left_wheel if left_wheel is not None else wheel,
                 left_rail if left_rail is not None else rail, setup, setup.radius_left)
    from .frame import frame_notes  # profiles in the wrong frame raise here, naming the fix

    notes = frame_notes([right.wheel, left.wheel] + ([] if setup.knife_edge else [right.rail, left.rail]))
    phi = np.zeros_like(yq)
    r_mean = 0.5 * (setup.radius_right + setup.radius_left)
    to_axle = LATERAL_REFERENCES[setup.lateral_reference]
    if setup.roll and not setup.knife_edge:
        def gap_difference(ph):
            ya = to_axle(yq, ph, r_mean)
            return right.solve(ya, ph, 1.0)[2] - left.solve(-ya, ph, -1.0)[2]

        for _ in range(ROLL_ITERATIONS):
            f = gap_difference(phi)
            df = (gap_difference(phi + ROLL_STEP) - f) / ROLL_STEP
            dphi = np.where(df != 0, -f / np.where(df != 0, df, 1.0), 0.0)
            phi = phi + dphi
            if np.max(np.abs(dphi)) < ROLL_TOLERANCE:
                break
    y_axle = to_axle(yq, phi, r_mean)
    ywR, yrR, _, reasonR, sepR, y2R = right.solve(y_axle, phi, 1.0)
    ywL, yrL, _, reasonL, sepL, y2L = left.solve(-y_axle, phi, -1.0)
    rR = setup.radius_right - right.zw(ywR)
    rL = setup.radius_left - left.zw(ywL)
    # contact angle in the track frame: slope of the wheel at the contact point (positive on the
    # flange side), turned by the roll (which raises the right wheel's outer side)
    aR = np.arctan(right.dzw(ywR)) + phi
    aL = np.arctan(left.dzw(ywL)) - phi
    jR = np.r_[False, np.abs(np.diff(ywR)) > setup.jump_threshold]
    jL = np.r_[False, np.abs(np.diff(ywL)) > setup.jump_threshold]
    reason = np.array([("right: " + a if a else "") + ("; " if a and b else "") + ("left: " + b if b else "")
                       for a, b in zip(reasonR, reasonL)], dtype=object)
    valid = reason == ""
    ang = "rad"
    units = {"y": "mm", "delta_r": "mm", "r_right": "mm", "r_left": "mm",
             "contact_angle_right": ang, "contact_angle_left": ang, "y_wheel_right": "mm",
             "y_wheel_left": "mm", "y_rail_right": "mm", "y_rail_left": "mm", "roll": ang,
             "jump_right": "", "jump_left": "", "second_gap_right": "mm", "second_gap_left": "mm",
             "y_wheel2_right": "mm", "y_wheel2_left": "mm", "valid": "", "reason": ""}
    return ContactGeometry(
        y=yq, delta_r=rR - rL, r_right=rR, r_left=rL, contact_angle_right=aR,
        contact_angle_left=aL, y_wheel_right=ywR, y_wheel_left=ywL, y_rail_right=yrR,
        y_rail_left=yrL, roll=phi, jump_right=jR, jump_left=jL, second_gap_right=sepR,
        second_gap_left=sepL, y_wheel2_right=y2R, y_wheel2_left=y2L, valid=valid,
        reason=reason.astype(str), setup=setup, wheel_right=right.wheel.name,
        wheel_left=left.wheel.name,
        rail_right="knife edge" if setup.knife_edge else right.rail.name,
        rail_left="knife edge" if setup.knife_edge else left.rail.name,
        units=units, notes=notes,
    )

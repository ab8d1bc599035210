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

The search is defined on wheel samples every ``resolution`` mm: the sample with
the smallest gap wins and a parabola through it and its neighbours refines it;
the lowest other local minimum of the sampled gap is the competing contact.
Only the samples that can be either are evaluated: those next to the places
where the gap's slope along the wheel can vanish, located from the two splines'
coefficients without evaluating either profile (without roll the gap is
piecewise cubic along the wheel and its slope a quadratic on each piece; with
roll the turned wheel's slope and the rail's are bounded on each sample
interval), and the ends of the part of the wheel over the rail.  The result is
bit for bit what evaluating every sample for every ``y`` gives, at a small
fraction of the cost (``benchmarks/bench_geometry.py``).
"""

from __future__ import annotations

import dataclasses
from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from ..._validation import check_kwargs
from ...results import TabularResult
from ._search import ContactSide
from ._setup import (
    EN15302_SETUP,
    LATERAL_REFERENCES,
    ROLL_ITERATIONS,
    ROLL_STEP,
    ROLL_TOLERANCE,
    ContactSetup,
    gauge_point,
)
from ..profiles import ProfileData

__all__ = ["ContactGeometry", "contact_geometry", "DEFAULT_Y_GRID"]

#: Default lateral displacements (mm): -8 .. 8 mm in 0.1 mm steps.
DEFAULT_Y_GRID = np.round(np.arange(-80, 81) * 0.1, 10)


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
        the wheel from the contact point (NaN if there is none; an empty field in the CSV,
        whose units line says ``(empty: none)``).  Near 0 means (near) two-point contact,
        where the contact point is about to jump; NaN with knife-edge rails.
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
    curvature_wheel_right, curvature_wheel_left, curvature_rail_right, curvature_rail_left : ndarray
        Lateral curvature (1/mm) of each profile at its contact point, ``z''/(1 + z'^2)^(3/2)``
        averaged over +-2 mm (:mod:`dfhunt.geometry.contact._curvature`), positive where the
        profile is convex upward (a crowned rail head is negative); NaN on a knife edge.
    wheel_slope_right, wheel_slope_left : ndarray
        Slope (1) of each wheel profile at its contact point in the wheel's own frame (the
        contact angle without the roll), for the wheel's curvature along its circumference.
    r2_right, r2_left, contact_angle2_right, contact_angle2_left, y_rail2_right, y_rail2_left : ndarray
        Rolling radius (mm), contact angle (rad, as ``contact_angle_*``) and rail coordinate (mm)
        of the competing point at ``y_wheel2_*`` (NaN where there is none): what a two-point
        contact's second patch needs (:func:`dfhunt.geometry.contact_patches`).
    curvature_wheel2_right, curvature_wheel2_left, curvature_rail2_right, curvature_rail2_left, wheel_slope2_right, wheel_slope2_left : ndarray
        The profiles' curvatures (1/mm) and the wheel's own slope (1) there, as for the contact point.

    Notes
    -----
    :meth:`relative_curvatures` gives the gap's relative curvatures ``A``, ``B`` of each side
    and :func:`dfhunt.geometry.contact_patches` Hertz's patches, normal loads and Kalker's creep
    coefficients.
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
    curvature_wheel_right: np.ndarray | None = field(default=None, repr=False)
    curvature_wheel_left: np.ndarray | None = field(default=None, repr=False)
    curvature_rail_right: np.ndarray | None = field(default=None, repr=False)
    curvature_rail_left: np.ndarray | None = field(default=None, repr=False)
    wheel_slope_right: np.ndarray | None = field(default=None, repr=False)
    wheel_slope_left: np.ndarray | None = field(default=None, repr=False)
    r2_right: np.ndarray | None = field(default=None, repr=False)
    r2_left: np.ndarray | None = field(default=None, repr=False)
    contact_angle2_right: np.ndarray | None = field(default=None, repr=False)
    contact_angle2_left: np.ndarray | None = field(default=None, repr=False)
    y_rail2_right: np.ndarray | None = field(default=None, repr=False)
    y_rail2_left: np.ndarray | None = field(default=None, repr=False)
    curvature_wheel2_right: np.ndarray | None = field(default=None, repr=False)
    curvature_wheel2_left: np.ndarray | None = field(default=None, repr=False)
    curvature_rail2_right: np.ndarray | None = field(default=None, repr=False)
    curvature_rail2_left: np.ndarray | None = field(default=None, repr=False)
    wheel_slope2_right: np.ndarray | None = field(default=None, repr=False)
    wheel_slope2_left: np.ndarray | None = field(default=None, repr=False)

    _columns: ClassVar[tuple[str, ...]] = (
        "y", "delta_r", "r_right", "r_left", "contact_angle_right", "contact_angle_left",
        "y_wheel_right", "y_wheel_left", "y_rail_right", "y_rail_left", "roll",
        "jump_right", "jump_left", "second_gap_right", "second_gap_left", "y_wheel2_right",
        "y_wheel2_left", "valid", "reason",
    )
    #: The curvature fields, kept out of the table (and so out of ``dfhunt contact``'s output,
    #: which ``--load`` extends with the patches instead).
    CURVATURE_FIELDS: ClassVar[tuple[str, ...]] = (
        "curvature_wheel_right", "curvature_wheel_left", "curvature_rail_right",
        "curvature_rail_left", "wheel_slope_right", "wheel_slope_left")
    #: The competing point's fields, kept out of the table likewise.
    SECOND_POINT_FIELDS: ClassVar[tuple[str, ...]] = tuple(
        f"{q}_{s}" for q in ("r2", "contact_angle2", "y_rail2", "curvature_wheel2", "curvature_rail2",
                             "wheel_slope2") for s in ("right", "left"))

    def relative_curvatures(self, side: str, point: int = 1) -> tuple[np.ndarray, np.ndarray]:
        """``(A, B)`` (1/mm) of the ``'right'`` or ``'left'`` contact: the gap ``A x^2 + B y^2``
        along and across the rolling direction (:func:`dfhunt.geometry.contact._curvature.relative_curvatures`);
        ``point=2``: at the competing point (NaN where there is none)."""
        from ._curvature import relative_curvatures

        if side not in ("right", "left"):
            raise ValueError(f"`side` must be 'right' or 'left'; got {side!r}.")
        if point not in (1, 2):
            raise ValueError(f"`point` must be 1 (the contact point) or 2 (the competing one); got {point!r}.")
        two = "2" if point == 2 else ""
        if point == 2 and getattr(self, f"r2_{side}") is None:
            nan = np.full(self.y.shape, np.nan)
            return nan, nan
        return relative_curvatures(getattr(self, f"r{two}_{side}"), getattr(self, f"wheel_slope{two}_{side}"),
                                   getattr(self, f"curvature_wheel{two}_{side}"),
                                   getattr(self, f"curvature_rail{two}_{side}"))

    def _metadata(self):
        return {"setup": self.setup.to_dict(), "wheel_right": self.wheel_right,
                "wheel_left": self.wheel_left, "rail_right": self.rail_right,
                "rail_left": self.rail_left, "notes": list(self.notes)}

    #: NaN there means "no second contact point": an empty CSV field (``Result.to_csv``).
    _empty_when_nan: ClassVar[tuple[str, ...]] = (
        "second_gap_right", "second_gap_left", "y_wheel2_right", "y_wheel2_left")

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
        from ..delta_r import DeltaRTable

        lo, hi = self.valid_range()
        m = (self.y >= lo) & (self.y <= hi)
        return DeltaRTable(self.y[m], self.delta_r[m], "mm",
                           f"{self.wheel_right}/{self.wheel_left} on {self.rail_right}")

    def equivalent_conicity(self, amplitudes, method: str = "en15302", **kwargs):
        """Equivalent conicity of this ``Delta_r``; see :func:`dfhunt.geometry.equivalent_conicity`."""
        from ..conicity import equivalent_conicity

        kwargs.setdefault("r0", 0.5 * (self.setup.radius_right + self.setup.radius_left))
        kwargs.setdefault("e", 0.5 * self.setup.measuring_circle_spacing)
        res = equivalent_conicity(self.delta_r_table(), amplitudes, method, **kwargs)
        return dataclasses.replace(res, notes=tuple(self.notes) + res.notes) if self.notes else res

    def to_profile(self, **kwargs):
        """This table as a profile-protocol object; see :meth:`TabulatedProfile.from_contact`."""
        from ..tabulated import TabulatedProfile

        return TabulatedProfile.from_contact(self, **kwargs)

    def plot(self, quantity: str = "delta_r", ax=None, **kwargs):
        """Plot a column against ``y``; see :func:`dfhunt.plotting.geometry.contact_plot`."""
        from ...plotting.geometry import contact_plot

        return contact_plot(self, quantity=quantity, ax=ax, **kwargs)


def _solve_sides(right, left, y_axle, phi):
    """The contact search of both sides: ``right.solve(y)`` and ``left.solve(-y)``.

    Without roll, when both sides are one :class:`ContactSide` (a symmetric pair), the search
    runs once on the displacements of both sides together (each row's result is its own,
    whatever it is computed with) and is shared out: half the work on a symmetric grid.
    """
    if left is not right or np.any(phi != 0):
        return right.solve(y_axle, phi, 1.0), left.solve(-y_axle, phi, -1.0)
    u, inverse = np.unique(np.concatenate([y_axle, -y_axle]), return_inverse=True)
    both = right.solve(u, np.zeros_like(u), 1.0)
    n = y_axle.size
    return tuple(v[inverse[:n]] for v in both), tuple(v[inverse[n:]] for v in both)


def _profile_argument(value, kind: str, name: str):
    """``value`` as a :class:`ProfileData`: a built-in name or a file read as a ``kind`` profile;
    ``None`` and profiles pass; anything else is refused with what is accepted."""
    import os

    if value is None or isinstance(value, ProfileData):
        return value
    if isinstance(value, (str, os.PathLike)):
        from ..builtin import load_profile

        return load_profile(value, kind=kind)
    raise TypeError(f"`{name}` must be a ProfileData, a built-in profile name or a file path; got "
                    f"{type(value).__name__}.")


def contact_geometry(wheel: ProfileData, rail: ProfileData, y=None, *,
                     left_wheel: ProfileData | None = None, left_rail: ProfileData | None = None,
                     setup: ContactSetup | None = None, **kwargs) -> ContactGeometry:
    """Rigid contact geometry of a wheelset on two rails (vectorized over ``y``).

    Parameters
    ----------
    wheel : ProfileData, str or path-like
        Right wheel profile (and the left one unless ``left_wheel`` is given),
        in the frame of :mod:`dfhunt.geometry.profiles`; a built-in name (``'s1002'``) or a
        file is read by :func:`~dfhunt.geometry.load_profile`.
    rail : ProfileData, str, path-like or None
        Right rail profile (and the left one unless ``left_rail`` is given), read like
        ``wheel``; ignored (may be None) with ``knife_edge=True``.
    y : array_like, optional
        Lateral displacements (mm), 1-D, increasing; default :data:`DEFAULT_Y_GRID`.
    left_wheel, left_rail : ProfileData, str or path-like, optional
        Profiles of the left side (read like ``wheel``), each in its own local frame (flange towards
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
    wheel, rail = _profile_argument(wheel, "wheel", "wheel"), _profile_argument(rail, "rail", "rail")
    left_wheel = _profile_argument(left_wheel, "wheel", "left_wheel")
    left_rail = _profile_argument(left_rail, "rail", "left_rail")
    cache: dict = {}  # splines and gauge points shared by the two sides
    right = ContactSide(wheel, rail, setup, setup.radius_right, cache)
    # a symmetric pair (the same wheel and rail and radius both sides): the left wheel at
    # displacement y is the right one at -y, so one side's search serves both (_solve_sides)
    mirror = ((left_wheel is None or left_wheel is wheel) and (left_rail is None or left_rail is rail)
              and setup.radius_left == setup.radius_right)
    left = right if mirror else ContactSide(left_wheel if left_wheel is not None else wheel,
                                            left_rail if left_rail is not None else rail, setup,
                                            setup.radius_left, cache)
    from ..frame import frame_notes  # profiles in the wrong frame raise here, naming the fix

    notes = frame_notes([right.wheel, left.wheel] + ([] if setup.knife_edge else [right.rail, left.rail]))
    phi = np.zeros_like(yq)
    r_mean = 0.5 * (setup.radius_right + setup.radius_left)
    to_axle = LATERAL_REFERENCES[setup.lateral_reference]
    if setup.roll and not setup.knife_edge:
        def gap_difference(ph):
            ya = to_axle(yq, ph, r_mean)
            return (right.solve(ya, ph, 1.0, competing=False)[2]
                    - left.solve(-ya, ph, -1.0, competing=False)[2])

        for _ in range(ROLL_ITERATIONS):
            f = gap_difference(phi)
            df = (gap_difference(phi + ROLL_STEP) - f) / ROLL_STEP
            dphi = np.where(df != 0, -f / np.where(df != 0, df, 1.0), 0.0)
            phi = phi + dphi
            if np.max(np.abs(dphi)) < ROLL_TOLERANCE:
                break
    y_axle = to_axle(yq, phi, r_mean)
    (ywR, yrR, _, reasonR, sepR, y2R), (ywL, yrL, _, reasonL, sepL, y2L) = _solve_sides(
        right, left, y_axle, phi)
    rR = setup.radius_right - right.zw(ywR)
    rL = setup.radius_left - left.zw(ywL)
    # contact angle in the track frame: slope of the wheel at the contact point (positive on the
    # flange side), turned by the roll (which raises the right wheel's outer side)
    aR = np.arctan(right.dzw(ywR)) + phi
    aL = np.arctan(left.dzw(ywL)) - phi
    from ._curvature import side_curvatures

    kwR, krR, swR = side_curvatures(right, ywR, yrR)
    kwL, krL, swL = side_curvatures(left, ywL, yrL)
    second = {**_second_point(right, y2R, y_axle, phi, "right"), **_second_point(left, y2L, -y_axle, -phi, "left")}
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
             "y_wheel2_right": "mm", "y_wheel2_left": "mm", "valid": "", "reason": "",
             "curvature_wheel_right": "1/mm", "curvature_wheel_left": "1/mm",
             "curvature_rail_right": "1/mm", "curvature_rail_left": "1/mm",
             "wheel_slope_right": "1", "wheel_slope_left": "1"}
    return ContactGeometry(
        y=yq, delta_r=rR - rL, r_right=rR, r_left=rL, contact_angle_right=aR,
        contact_angle_left=aL, y_wheel_right=ywR, y_wheel_left=ywL, y_rail_right=yrR,
        y_rail_left=yrL, roll=phi, jump_right=jR, jump_left=jL, second_gap_right=sepR,
        second_gap_left=sepL, y_wheel2_right=y2R, y_wheel2_left=y2L, valid=valid,
        reason=reason.astype(str), setup=setup, wheel_right=right.wheel.name,
        wheel_left=left.wheel.name,
        rail_right="knife edge" if setup.knife_edge else right.rail.name,
        rail_left="knife edge" if setup.knife_edge else left.rail.name,
        units=units, notes=notes, curvature_wheel_right=kwR, curvature_wheel_left=kwL,
        curvature_rail_right=krR, curvature_rail_left=krL, wheel_slope_right=swR,
        wheel_slope_left=swL, **second,
    )


def _second_point(side: ContactSide, y_wheel2, u, ph, name: str) -> dict:
    """The competing point's fields of one side (``SECOND_POINT_FIELDS``): NaN where there is none.

    ``u`` the side's outward displacement and ``ph`` its roll (rad), as given to its search; the
    rail coordinate is the search's own map of a wheel point (:meth:`ContactSide._rail_y`).
    """
    from ._curvature import side_curvatures

    fin = np.isfinite(y_wheel2)
    nan = np.full(np.shape(y_wheel2), np.nan)
    if side.knife or not fin.any():
        return {f"{q}_{name}": nan for q in ("r2", "contact_angle2", "y_rail2", "curvature_wheel2",
                                             "curvature_rail2", "wheel_slope2")}
    yw = np.where(fin, y_wheel2, side.yw[0])
    zeta = side.zw(yw) - side.radius
    yr = np.cos(ph) * (side.d + yw) - np.sin(ph) * zeta - side.d + side.dw + u
    kw, kr, sw = side_curvatures(side, yw, np.clip(yr, side.yr_lo, side.yr_hi))
    values = {"r2": -zeta, "contact_angle2": np.arctan(sw) + ph, "y_rail2": yr, "curvature_wheel2": kw,
              "curvature_rail2": kr, "wheel_slope2": sw}
    return {f"{q}_{name}": np.where(fin, v, np.nan) for q, v in values.items()}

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
Without roll the rail coordinate of a wheel point is a shift of its wheel
coordinate, and the gap is piecewise cubic along the wheel; the search then
evaluates only the few samples near the places where the gap's slope vanishes
(located from the spline coefficients, without evaluating either profile) and
returns bit for bit what evaluating every sample for every ``y`` returns, at
about a twentieth of the cost (S1002/UIC60 on the default grid: 6 ms instead
of 120 ms; ``benchmarks/bench_geometry.py``).  With roll every sample is
evaluated.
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
#: Elements per vectorized block of the dense contact search used with roll (y values x wheel samples).
BLOCK_ELEMENTS = 2_000_000
#: Bound (mm) on the rounding error of one computed gap sample, per unit of ``1 + steepest rail
#: slope``; measured against extended precision the error stays below 4e-12 mm on S1002, EN 15302
#: and upright UIC60 rails (slopes up to 330), over 1000 times less.  The sparse search (no roll)
#: looks at every wheel sample within one spacing of a point where the gap's slope along the
#: wheel is below ``2 GAP_ROUNDING (1 + max rail slope) / resolution``; no other sample can be a
#: local minimum of the sampled gap.
GAP_ROUNDING = 1e-9
#: Pieces per block in the coarse stage of the sparse search.
PIECE_BLOCK = 16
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


@dataclass(frozen=True)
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

    _columns: ClassVar[tuple[str, ...]] = (
        "y", "delta_r", "r_right", "r_left", "contact_angle_right", "contact_angle_left",
        "y_wheel_right", "y_wheel_left", "y_rail_right", "y_rail_left", "roll",
        "jump_right", "jump_left", "second_gap_right", "second_gap_left", "y_wheel2_right",
        "y_wheel2_left", "valid", "reason",
    )

    def _metadata(self):
        return {"setup": self.setup.to_dict(), "wheel_right": self.wheel_right,
                "wheel_left": self.wheel_left, "rail_right": self.rail_right,
                "rail_left": self.rail_left}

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
        from .conicity import DeltaRTable

        lo, hi = self.valid_range()
        m = (self.y >= lo) & (self.y <= hi)
        return DeltaRTable(self.y[m], self.delta_r[m], "mm",
                           f"{self.wheel_right}/{self.wheel_left} on {self.rail_right}")

    def equivalent_conicity(self, amplitudes, method: str = "en15302", **kwargs):
        """Equivalent conicity of this ``Delta_r``; see :func:`dfhunt.geometry.equivalent_conicity`."""
        from .conicity import equivalent_conicity

        kwargs.setdefault("r0", 0.5 * (self.setup.radius_right + self.setup.radius_left))
        kwargs.setdefault("e", 0.5 * self.setup.measuring_circle_spacing)
        return equivalent_conicity(self.delta_r_table(), amplitudes, method, **kwargs)

    def to_profile(self, **kwargs):
        """This table as a profile-protocol object; see :meth:`TabulatedProfile.from_contact`."""
        from .tabulated import TabulatedProfile

        return TabulatedProfile.from_contact(self, **kwargs)

    def plot(self, quantity: str = "delta_r", ax=None, **kwargs):
        """Plot a column against ``y``; see :func:`dfhunt.plotting.geometry.contact_plot`."""
        from ..plotting.geometry import contact_plot

        return contact_plot(self, quantity=quantity, ax=ax, **kwargs)


def _expand(first, last):
    """Ragged ranges ``first[i] .. last[i]`` (inclusive) flattened: ``(owner i, value)`` pairs."""
    count = np.maximum(last - first + 1, 0)
    owner = np.repeat(np.arange(first.size), count)
    start = np.cumsum(count) - count
    return owner, first[owner] + (np.arange(owner.size) - start[owner])


def _first_per_row(row, *keys):
    """Index (into the arrays) of the first element of each row after sorting by ``keys``.

    ``row`` must be sorted; returns ``(rows present, positions)`` — the element with the
    smallest ``keys[0]``, ties broken by ``keys[1]``, ... (``np.argmin`` semantics when the
    last key is the sample index).
    """
    order = np.lexsort(tuple(reversed(keys)) + (row,))
    r = row[order]
    head = np.ones(r.size, dtype=bool)
    head[1:] = r[1:] != r[:-1]
    return r[head], order[head]


class _Side:
    """One wheel on one rail, in the rail's local frame.

    The contact search is defined on the wheel samples ``yw`` (spacing
    ``setup.resolution``): for each displacement the sample with the smallest
    vertical gap wins, its neighbours refine it by a parabola, and the lowest
    other local minimum of the sampled gap farther than ``jump_threshold``
    along the wheel is the competing contact.  Without roll this is solved
    sparsely (:meth:`_solve_sparse`); with roll densely (:meth:`_solve_dense`).
    """

    def __init__(self, wheel: ProfileData, rail: ProfileData, setup: ContactSetup, radius: float,
                 cache: dict | None = None):
        if wheel.kind != "wheel":
            raise ValueError(f"profile {wheel.name!r} is a {wheel.kind} profile; a wheel is needed.")
        if rail is None and not setup.knife_edge:
            raise ValueError("`rail` is None: a rail profile is needed unless knife_edge=True.")
        if rail is not None and rail.kind != "rail" and not setup.knife_edge:
            raise ValueError(f"profile {rail.name!r} is a {rail.kind} profile; a rail is needed.")
        cache = {} if cache is None else cache
        if setup.rail_inclination and not setup.knife_edge:
            key = ("rotated", id(rail), setup.rail_inclination)
            if key not in cache:
                cache[key] = (rail, rail.rotated(setup.rail_inclination))
            rail = cache[key][1]
        self.wheel, self.rail = wheel, rail
        self.zw, yw, self.dzw = _spline_of(wheel, cache, derivative=True)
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
            self.zr, yr, _ = _spline_of(rail, cache)
            self.yr_lo, self.yr_hi = float(yr[0]), float(yr[-1])
            key = ("gauge point", id(rail), setup.gauge_depth)
            if key not in cache:
                cache[key] = (rail, gauge_point(rail, setup.gauge_depth))
            y_gp, _ = cache[key][1]
            c = 0.5 * setup.gauge - y_gp  # rail origin from the track centre
            self.dw = d - c  # wheel origin in rail coordinates, centred wheelset
            self.eta = d + self.yw  # wheel samples from the track centre (outward)
            # slope of the gap below which a sample may be a local minimum of the sampled gap
            # (see _candidates): rounding of one gap sample <= GAP_ROUNDING (1 + max rail slope)
            self.wheel_slopes = _slope_ranges(self.zw)
            self.rail_slopes = _slope_ranges(self.zr)
            rail_slope = max(-self.rail_slopes[0].min(), self.rail_slopes[1].max())
            self.slope_tol = 2.0 * GAP_ROUNDING * (1.0 + rail_slope) / self.h
        self.d = d

    # -- exact samples of the search ------------------------------------------------
    def _rail_y(self, u, k):
        """Rail coordinate (mm) of wheel sample ``k`` at displacement ``u``, no roll.

        The operations are those of the dense search (:meth:`_solve_dense` with zero roll),
        so that both see bit-identical samples.
        """
        return self.eta[k] - self.d + self.dw + u

    def _gap(self, u, k):
        """Vertical gap (mm; inf off the rail data) of wheel sample ``k`` at ``u``, and its rail ``y``."""
        yr = self._rail_y(u, k)
        inside = (yr >= self.yr_lo) & (yr <= self.yr_hi)
        g = np.where(inside, self.zeta[k] - self.zr(np.clip(yr, self.yr_lo, self.yr_hi)), np.inf)
        return g, yr

    def _first_sample(self, u, above_lo: bool):
        """First sample (0 .. M) whose rail ``y`` is ``>= yr_lo`` (or ``> yr_hi``), per ``u``.

        The rail coordinate of the samples never decreases along the wheel (every
        operation of :meth:`_rail_y` is monotone), so a vectorized bisection finds it exactly.
        """
        M = self.yw.size
        lo = np.zeros(u.size, dtype=np.intp)
        hi = np.full(u.size, M, dtype=np.intp)
        while True:
            act = lo < hi
            if not act.any():
                return lo
            mid = (lo + hi) // 2
            yr = self._rail_y(u, np.minimum(mid, M - 1))
            hit = (yr >= self.yr_lo) if above_lo else (yr > self.yr_hi)
            hi = np.where(act & hit, mid, hi)
            lo = np.where(act & ~hit, mid + 1, lo)

    def _candidates(self, s, kf, kl):
        """Samples that may be local minima of the sampled gap, per row: ``(row, k)``.

        Without roll the gap along the wheel, ``G(t) = z_w(t) - r - z_r(t + s)``, is
        piecewise cubic, a wheel piece ``p`` against a rail piece ``q`` where they overlap
        once shifted by ``s``.  A sample ``k`` can only be a local minimum of the computed
        samples (``g[k] < g[k-1]``, ``g[k] <= g[k+1]``, each within ``delta`` of ``G``) if
        ``|G'|`` gets below ``eps = 2 delta / h`` somewhere in ``[t[k-1], t[k+1]]``.  Such
        places are found exactly, coarse to fine: blocks of pieces whose slope ranges come
        within ``eps`` of each other, then pairs of pieces, then the rows ``s`` for which the
        pair overlaps, then the range of the quadratic ``G'`` on the overlap and on each
        sample interval of it.  Neither wheel nor rail is evaluated.
        """
        xw, cw, xr, cr = self.zw.x, self.zw.c, self.zr.x, self.zr.c
        (w_lo, w_hi, wb_lo, wb_hi), (r_lo, r_hi, rb_lo, rb_hi) = self.wheel_slopes, self.rail_slopes
        nw, nq, nb = xw.size - 1, xr.size - 1, PIECE_BLOCK
        eps = self.slope_tol
        t_lo, t_hi = self.yw[kf], self.yw[kl]
        s_min, s_max = float(s.min()), float(s.max())
        # 1. blocks of wheel pieces against the blocks of rail pieces they can meet
        p0 = np.arange(0, nw, nb)
        p1 = np.minimum(p0 + nb, nw)
        qa = np.clip(np.searchsorted(xr, xw[p0] + s_min, "right") - 2, 0, nq - 1)
        qb = np.clip(np.searchsorted(xr, xw[p1] + s_max, "left"), 0, nq - 1)
        ib, jb = _expand(qa // nb, qb // nb)
        near = (wb_lo[ib] <= rb_hi[jb] + 2 * eps) & (wb_hi[ib] >= rb_lo[jb] - 2 * eps)
        ib, jb = ib[near], jb[near]
        # 2. their pairs of pieces, kept if slopes and positions can meet
        off = np.arange(nb)
        p = (ib[:, None, None] * nb + off[None, :, None] + 0 * off[None, None, :]).ravel()
        q = (jb[:, None, None] * nb + 0 * off[None, :, None] + off[None, None, :]).ravel()
        ok = (p < nw) & (q < nq)
        p, q = p[ok], q[ok]
        sa = xr[q] - xw[p + 1]  # the pair overlaps for shifts sa <= s <= sb
        sb = xr[q + 1] - xw[p]
        ok = ((w_lo[p] <= r_hi[q] + 2 * eps) & (w_hi[p] >= r_lo[q] - 2 * eps)
              & (sb >= s_min) & (sa <= s_max))
        p, q, sa, sb = p[ok], q[ok], sa[ok], sb[ok]
        # 3. the rows (shifts) for which each pair overlaps
        order = np.argsort(s, kind="stable")
        ss = s[order]
        i3, j = _expand(np.searchsorted(ss, sa, "left"), np.searchsorted(ss, sb, "right") - 1)
        r, p, q = order[j], p[i3], q[i3]
        sr = s[r]
        lo = np.maximum(np.maximum(xw[p], xr[q] - sr), t_lo[r])
        L = np.minimum(np.minimum(xw[p + 1], xr[q + 1] - sr), t_hi[r]) - lo
        ok = L >= 0
        r, p, q, sr, lo, L = r[ok], p[ok], q[ok], sr[ok], lo[ok], L[ok]
        # G'(lo + x) = A x^2 + B x + C on 0 <= x <= L
        al = lo - xw[p]
        be = lo + sr - xr[q]
        a0, a1, a2 = cw[0, p], cw[1, p], cw[2, p]
        b0, b1, b2 = cr[0, q], cr[1, q], cr[2, q]
        A = 3.0 * (a0 - b0)
        B = (6.0 * a0 * al + 2.0 * a1) - (6.0 * b0 * be + 2.0 * b1)
        C = ((3.0 * a0 * al + 2.0 * a1) * al + a2) - ((3.0 * b0 * be + 2.0 * b1) * be + b2)
        keep = _quadratic_meets(A, B, C, 0.0, L, eps)
        A, B, C, lo, L, r = A[keep], B[keep], C[keep], lo[keep], L[keep], r[keep]
        # 4. the sample intervals [t[j], t[j+1]] of those pieces on which |G'| <= eps somewhere
        y0, h = self.yw[0], self.h
        ja = np.floor((lo - y0) / h).astype(np.intp)
        jb = np.floor((lo + L - y0) / h).astype(np.intp)
        i4, j = _expand(ja, jb)
        xa = np.maximum(y0 + j * h - lo[i4], 0.0)
        xb = np.minimum(y0 + (j + 1) * h - lo[i4], L[i4])
        hit = _quadratic_meets(A[i4], B[i4], C[i4], xa, np.maximum(xa, xb), eps)
        # samples j and j + 1 border such an interval; one more each side covers rounding
        rows = np.repeat(r[i4][hit], 4)
        ks = (j[hit][:, None] + np.arange(-1, 3)).ravel()
        return rows, ks

    # -- the search -----------------------------------------------------------------
    def solve(self, u, phi, side_sign, competing: bool = True):
        """Contact for outward displacements ``u`` (mm) and roll ``phi`` (rad, + raises the right).

        Returns ``(y_wheel, y_rail, gap, reason, second_gap, y_wheel2)``; with
        ``competing=False`` the last two are NaN (not searched).
        """
        if self.knife:
            yc = self.y_knife - u
            ok = (yc >= self.yw[0]) & (yc <= self.yw[-1])
            ycc = np.clip(yc, self.yw[0], self.yw[-1])
            gap = np.zeros_like(u)
            reason = np.where(ok, "", "knife edge outside the wheel profile data")
            return ycc, ycc + u, gap, reason, np.full(u.shape, np.nan), np.full(u.shape, np.nan)
        if np.any(phi != 0):
            out = self._solve_dense(u, phi, side_sign, competing)
        else:
            out = self._solve_sparse(u, competing)
        out_y, y_rail, out_gap, edge, out_sep, out_y2 = out
        reason = np.where(edge, "contact at the end of the wheel or rail profile data "
                                "(flange climbing or profile data too short)", "")
        return out_y, y_rail, out_gap, reason, out_sep, out_y2

    def _refine(self, k, g0, g1, g2, yr_m, yr_k, yr_p):
        """Parabolic refinement about sample ``km = clip(k, 1, M - 2)`` from its three gaps."""
        M = self.yw.size
        km = np.clip(k, 1, M - 2)
        with np.errstate(invalid="ignore", divide="ignore"):  # inf gaps: no rail under the wheel
            den = g0 - 2.0 * g1 + g2
            off = np.where(np.isfinite(den) & (den > 0), 0.5 * (g0 - g2) / den, 0.0)
            off = np.clip(off, -0.5, 0.5)
            y_wheel = self.yw[km] + off * self.h
            yr_n = np.where(off >= 0, yr_p, yr_m)
            y_rail = yr_k + np.abs(off) * (yr_n - yr_k)
            gap = np.where(np.isfinite(den) & (den > 0), g1 - 0.125 * (g0 - g2) * off * 2, g1)
        edge = (k == 0) | (k == M - 1) | ~np.isfinite(g0) | ~np.isfinite(g2)
        return y_wheel, y_rail, gap, edge

    def _solve_sparse(self, u, competing=True):
        """The search without roll, on the few samples that can matter (exactly the dense result).

        The global minimum of the sampled gap is its first smallest local minimum or
        a sample at an end of the finite range; the competing contact is a local
        minimum: :meth:`_candidates` holds all of them.  Each is tested with the
        dense search's own comparisons on its exactly evaluated neighbours.
        """
        n, M = u.size, self.yw.size
        kf = self._first_sample(u, True)       # first sample on the rail data
        kl = self._first_sample(u, False) - 1  # last one
        rows_ok = np.flatnonzero(kf <= kl)     # rows with some sample on the rail
        if rows_ok.size:
            rc, kc = self._candidates(self.dw + u[rows_ok], kf[rows_ok], kl[rows_ok])
        else:
            rc = kc = np.zeros(0, dtype=np.intp)
        rc = np.r_[rc, np.arange(rows_ok.size), np.arange(rows_ok.size)]
        kc = np.r_[kc, kf[rows_ok], kl[rows_ok]]
        rc = rows_ok[rc]
        kc = np.clip(kc, kf[rc], kl[rc])
        key = np.unique(rc * M + kc)
        rc, kc = key // M, key % M
        uc = u[rc]
        g, _ = self._gap(uc, kc)
        gm, _ = self._gap(uc, np.maximum(kc - 1, 0))
        gp, _ = self._gap(uc, np.minimum(kc + 1, M - 1))
        local_min = (kc >= 1) & (kc <= M - 2) & (g < gm) & (g <= gp)
        # global minimum: first smallest sample (np.argmin over the row; 0 for a row off the rail)
        k = np.zeros(n, dtype=np.intp)
        rr, pos = _first_per_row(rc, g, kc)
        k[rr] = kc[pos]
        g_min = np.full(n, np.inf)
        g_min[rr] = g[pos]
        # parabola through the three samples about it
        km = np.clip(k, 1, M - 2)
        g0, yr_m = self._gap(u, km - 1)
        g1, yr_k = self._gap(u, km)
        g2, yr_p = self._gap(u, km + 1)
        y_wheel, y_rail, gap, edge = self._refine(k, g0, g1, g2, yr_m, yr_k, yr_p)
        sep = np.full(n, np.nan)
        y2 = np.full(n, np.nan)
        if competing:
            far = np.abs(self.yw[kc] - self.yw[k[rc]]) > self.jump_threshold
            g_far = np.where(far & local_min, g, np.inf)
            rr, pos = _first_per_row(rc, g_far, kc)
            d = g_far[pos] - g_min[rr]
            fin = np.isfinite(d)
            sep[rr[fin]] = d[fin]
            y2[rr[fin]] = self.yw[kc[pos[fin]]]
        return y_wheel, y_rail, gap, edge, sep, y2

    def _solve_dense(self, u, phi, side_sign, competing=True):
        """The search on every wheel sample (needed with roll, where the rail coordinate is
        not a shift of the wheel's), in blocks of :data:`BLOCK_ELEMENTS`."""
        n_u = u.size
        out_y = np.empty(n_u)
        out_gap = np.empty(n_u)
        out_yr = np.empty(n_u)
        out_sep = np.full(n_u, np.nan)
        out_y2 = np.full(n_u, np.nan)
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
            out_y[sl], out_yr[sl], out_gap[sl], edge[sl] = self._refine(
                k, g[rows, km - 1], g[rows, km], g[rows, km + 1],
                yr[rows, km - 1], yr[rows, km], yr[rows, km + 1])
            if not competing:
                continue
            # competing contact: the lowest gap farther than jump_threshold from the contact point
            far = np.abs(self.yw[None, :] - self.yw[k][:, None]) > self.jump_threshold
            local_min = np.zeros(g.shape, dtype=bool)
            local_min[:, 1:-1] = (g[:, 1:-1] < g[:, :-2]) & (g[:, 1:-1] <= g[:, 2:])
            g_far = np.where(far & local_min, g, np.inf)
            k2 = np.argmin(g_far, axis=1)
            sep = g_far[rows, k2] - g[rows, k]
            out_sep[sl] = np.where(np.isfinite(sep), sep, np.nan)
            out_y2[sl] = np.where(np.isfinite(sep), self.yw[k2], np.nan)
        return out_y, out_yr, out_gap, edge, out_sep, out_y2


def _quadratic_meets(A, B, C, xa, xb, eps):
    """Whether ``A x^2 + B x + C`` takes a value in ``[-eps, eps]`` for some ``xa <= x <= xb``.

    Its range there is spanned by the values at the ends and at the vertex, if inside.
    """
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        xv = np.where(A != 0, -B / (2.0 * np.where(A != 0, A, 1.0)), xa)
    xv = np.clip(np.nan_to_num(xv, nan=0.0), xa, xb)
    fa = (A * xa + B) * xa + C
    fb = (A * xb + B) * xb + C
    fv = (A * xv + B) * xv + C
    lo = np.minimum(np.minimum(fa, fb), fv)
    hi = np.maximum(np.maximum(fa, fb), fv)
    return (lo <= eps) & (hi >= -eps)


def _slope_ranges(spl):
    """Range of the slope of each piece of a cubic spline, and of each block of
    :data:`PIECE_BLOCK` pieces: ``(lo, hi, block_lo, block_hi)``."""
    c = spl.c
    dx = np.diff(spl.x)
    A, B, C = 3.0 * c[0], 2.0 * c[1], c[2]
    with np.errstate(invalid="ignore", divide="ignore", over="ignore"):
        xv = np.where(A != 0, -B / (2.0 * np.where(A != 0, A, 1.0)), 0.0)
    xv = np.clip(np.nan_to_num(xv, nan=0.0), 0.0, dx)
    f = np.stack([C, (A * dx + B) * dx + C, (A * xv + B) * xv + C])
    lo, hi = f.min(axis=0), f.max(axis=0)
    starts = np.arange(0, lo.size, PIECE_BLOCK)
    return lo, hi, np.minimum.reduceat(lo, starts), np.maximum.reduceat(hi, starts)


def _spline_of(profile: ProfileData, cache: dict, derivative: bool = False):
    """``(spline, graph y, derivative or None)`` of a profile, computed once per call."""
    key = ("spline", id(profile))
    if key not in cache:
        ys, _ = profile.graph()
        cache[key] = (profile, profile.spline(), ys, None)
    prof, spl, ys, der = cache[key]
    if derivative and der is None:
        der = spl.derivative()
        cache[key] = (prof, spl, ys, der)
    return spl, ys, der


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
        Profiles of the wrong kind, a rail without a gauge point, bad ``y``.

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
    cache: dict = {}  # splines and gauge points shared by the two sides
    right = _Side(wheel, rail, setup, setup.radius_right, cache)
    left = _Side(left_wheel if left_wheel is not None else wheel,
                 left_rail if left_rail is not None else rail, setup, setup.radius_left, cache)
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
        units=units,
    )

"""Tabulated wheel-rail pairs as objects of the wheelset *profile protocol*.

A :class:`TabulatedProfile` holds ``Delta_r(y)`` on a grid — from a contact
computation (:func:`dfhunt.geometry.contact_geometry`), a measured or
published table, or a fitted profile — and gives the wheelset analyses
(:func:`dfhunt.wheelset.critical_speed_curve` and the others) what they ask of
a profile (see :mod:`dfhunt.wheelset.profile`): ``delta_r``,
``conicity_map``, ``gravitational_force``, ``yaw_gravitational_stiffness`` and
their describing functions, vectorized over amplitudes.

Gravitational terms of a real wheel-rail pair
---------------------------------------------
The report derives (Section 2, virtual work, knife-edge rail)

.. math::

    F_g(y) = \\frac{W}{2l}\\,(\\Delta r + y\\,\\Delta r') + \\frac{W}{2}\\,(r_1' + r_2'),\\qquad
    K_a(y) = \\frac{W l}{2}\\,(r_1' - r_2'),

where ``r1' = g'(y)`` and ``r2' = -g'(-y)`` are the wheel slopes at the
knife-edge contact points.  For a real pair the slopes at the contact points
are the tangents of the **contact angles** ``delta_R``, ``delta_L`` (the
common tangent of wheel and rail), so ``r1' -> tan(delta_R)`` and
``r2' -> -tan(delta_L)``:

* ``gravity='contact-angles'`` (default when the table carries contact
  angles, i.e. from :func:`contact_geometry`):
  ``F_g = W/(2l)(Delta_r + y Delta_r') + W/2 (tan delta_R - tan delta_L)``,
  ``K_a = (W l/2)(tan delta_R + tan delta_L)``.  With knife-edge rails this is
  exactly the report's expression.  It is an approximation for real rails in
  that it keeps the report's rigid, roll-free virtual-work model (no
  rail-curvature term in ``K_a``);
* ``gravity='delta-r-only'`` (the only choice for a bare ``Delta_r`` table,
  and recorded as such in :meth:`TabulatedProfile.to_dict` and
  :attr:`gravity_note`): the contact angles are not known, and the
  symmetric-pair approximation ``tan delta_R - tan delta_L ~ 0``,
  ``tan delta_R + tan delta_L ~ Delta_r'`` is used (exact for a cone), i.e.
  ``F_g ~ W/(2l)(Delta_r + y Delta_r')``, ``K_a ~ (W l/2) Delta_r'``.

``Delta_r'`` is the central-difference slope of the table.  Between grid
points everything is interpolated linearly; beyond the grid nothing is
extrapolated: maps return NaN there and :meth:`in_domain` is False, so the
wheelset analyses flag those amplitudes with a reason.

Describing functions (vectorized over amplitudes; by default the exact closed forms of
the interpolated maps, which are piecewise linear — ``Delta_r``, the contact-angle
tangents, ``Delta_r'`` — or piecewise quadratic — ``y Delta_r'`` —, set up once per
profile; the numerical quadratures of :data:`DF_QUADRATURES` for cross-checks):

* ``conicity_df(Y, 'report')`` — cycle mean of ``Delta_r(y)/(2y)``;
* ``conicity_df(Y, 'sidf')`` — first harmonic of ``Delta_r/2``;
* ``gravitational_stiffness_df`` — first harmonic of ``F_g`` (rigid track);
* ``yaw_gravitational_stiffness_df`` — cycle mean of ``K_a``.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ..results import input_repr
from .._validation import as_amplitudes
from ..units import LENGTH_UNITS, length_factor
from ._piecewise_df import SegmentBasis, odd_even_knots, pieces, sum_plan
from .delta_r import DeltaRTable

__all__ = ["TabulatedProfile", "GRAVITY_MODELS", "DF_NODES", "DF_QUADRATURES", "read_tabulated_profile"]

#: Quadrature nodes per cycle of the describing functions.
DF_NODES = 1024
#: Ways of obtaining F_g and K_a; see the module docstring.
GRAVITY_MODELS = {
    "contact-angles": "report's virtual-work F_g, K_a with the knife-edge wheel slopes replaced by "
                      "the tangents of the contact angles",
    "delta-r-only": "APPROXIMATION: contact angles unknown; tan(delta_R) - tan(delta_L) ~ 0 and "
                    "tan(delta_R) + tan(delta_L) ~ dDelta_r/dy (exact for a cone)",
}


def _engine_first_harmonic(f, Y, breakpoints):
    from ..engine.describing import describing_function

    return describing_function(f, Y, breakpoints=breakpoints, name="tabulated map").real


def _engine_cycle_mean(g, Y, breakpoints):
    from ..engine.describing import cycle_mean

    return cycle_mean(g, Y, breakpoints=breakpoints, name="tabulated map")


def _midpoint_samples(Y):
    s = np.sin((np.arange(DF_NODES) + 0.5) * (2.0 * math.pi / DF_NODES))
    return s, Y[:, None] * s[None, :]


def _midpoint_first_harmonic(f, Y, breakpoints):
    s, yq = _midpoint_samples(Y)
    return 2.0 * np.mean(f(yq) * s[None, :], axis=-1) / Y


def _midpoint_cycle_mean(g, Y, breakpoints):
    _, yq = _midpoint_samples(Y)
    return np.mean(g(yq), axis=-1)


#: Quadratures of the describing functions: name -> {'first_harmonic', 'cycle_mean'}.
#: 'exact' (the default, not listed here: it needs the tables, not a callable) — the closed
#: forms of the interpolated maps' first harmonics and cycle means, piece by piece
#: (:mod:`dfhunt.geometry._piecewise_df`), set up once per profile.
#: 'engine' — :func:`dfhunt.engine.describing.describing_function` / ``cycle_mean`` with every
#: table node declared a breakpoint: each linear piece integrated to rounding (exact for the
#: interpolated table).  'midpoint' — the uniform midpoint rule with :data:`DF_NODES` nodes per
#: cycle (second order across the table's kinks; 1e-4 relative on 200-node tables), faster.
DF_QUADRATURES = {
    "engine": {"first_harmonic": _engine_first_harmonic, "cycle_mean": _engine_cycle_mean},
    "midpoint": {"first_harmonic": _midpoint_first_harmonic, "cycle_mean": _midpoint_cycle_mean},
}


#: Every ``quadrature=`` of a :class:`TabulatedProfile`: 'exact' and the :data:`DF_QUADRATURES`.
_QUADRATURE_NAMES = ("exact",) + tuple(DF_QUADRATURES)


def _interp_nan(x, xp, fp):
    x = np.asarray(x, dtype=float)
    out = np.interp(x, xp, fp)
    return np.where((x < xp[0]) | (x > xp[-1]), np.nan, out)


@dataclass(frozen=True)
class TabulatedProfile:
    """A wheel-rail pair given by tables over the lateral displacement: the profile protocol.

    Parameters
    ----------
    y_grid : array_like
        Lateral displacement grid (length unit), strictly increasing, around 0.
    delta_r_grid : array_like
        ``Delta_r = r_right - r_left`` (length unit) on ``y_grid``.
    tan_delta_right, tan_delta_left : array_like, optional
        Tangents of the contact angles (dimensionless); both or neither.
    length_unit : {'mm', 'm', 'ft', 'in'}, default 'mm'
    name : str, default ''
    gravity : {'contact-angles', 'delta-r-only'}, optional
        How ``F_g`` and ``K_a`` are obtained (module docstring).  Default:
        ``'contact-angles'`` when they are given, else ``'delta-r-only'``.
    quadrature : {'exact', 'engine', 'midpoint'}, default 'exact'
        How the describing functions are obtained: ``'exact'`` the closed forms of the
        interpolated (piecewise linear and quadratic) maps; ``'engine'`` and ``'midpoint'``
        numerical quadratures (:data:`DF_QUADRATURES`), for cross-checks.
    notes : tuple of str, default ()
        Where the table came from and what was done to it (unit conversions, frame
        normalisation of the profiles); exported by :meth:`to_dict`.

    Examples
    --------
    >>> y = np.linspace(-8, 8, 161)
    >>> p = TabulatedProfile(y, 2 * 0.2 * y, name="cone 0.2")       # mm
    >>> round(float(p.conicity_df(3.0, "sidf")), 12), p.max_amplitude, p.gravity
    (0.2, 8.0, 'delta-r-only')
    >>> q = p.to_length_unit("ft")
    >>> q.length_unit, round(q.max_amplitude, 6)
    ('ft', 0.026247)
    """

    __repr__ = input_repr
    def _repr_units(self):
        return {"y_grid": self.length_unit, "delta_r_grid": self.length_unit}

    y_grid: np.ndarray
    delta_r_grid: np.ndarray
    tan_delta_right: np.ndarray | None = None
    tan_delta_left: np.ndarray | None = None
    length_unit: str = "mm"
    name: str = ""
    gravity: str | None = None
    quadrature: str = "exact"
    notes: tuple = ()

    def __post_init__(self):
        table = DeltaRTable(self.y_grid, self.delta_r_grid, self.length_unit, self.name)
        y, d = np.array(table.y), np.array(table.delta_r)
        if not y[0] < 0 < y[-1]:
            raise ValueError(
                f"`y` must extend on both sides of the centred position 0; got [{y[0]:g}, {y[-1]:g}]."
            )
        if self.length_unit not in LENGTH_UNITS:
            raise ValueError(f"`length_unit` must be one of {sorted(LENGTH_UNITS)}; got {self.length_unit!r}.")
        given = [self.tan_delta_right is not None, self.tan_delta_left is not None]
        if any(given) and not all(given):
            raise ValueError("give both `tan_delta_right` and `tan_delta_left`, or neither.")
        for nm in ("tan_delta_right", "tan_delta_left"):
            v = getattr(self, nm)
            if v is not None:
                a = np.array(v, dtype=float).ravel()
                if a.shape != y.shape or not np.all(np.isfinite(a)):
                    raise ValueError(f"`{nm}` must be finite and as long as `y` ({y.size}).")
                a.flags.writeable = False
                object.__setattr__(self, nm, a)
        gravity = self.gravity
        if gravity is None:
            gravity = "contact-angles" if all(given) else "delta-r-only"
        if self.quadrature not in _QUADRATURE_NAMES:
            raise ValueError(f"`quadrature` must be one of {list(_QUADRATURE_NAMES)}; got {self.quadrature!r}.")
        if gravity not in GRAVITY_MODELS:
            raise ValueError(f"`gravity` must be one of {sorted(GRAVITY_MODELS)}; got {gravity!r}.")
        if gravity == "contact-angles" and not all(given):
            raise ValueError(
                "gravity='contact-angles' needs `tan_delta_right` and `tan_delta_left`; build the "
                "profile from a contact computation (TabulatedProfile.from_contact) or choose "
                "gravity='delta-r-only' (an approximation)."
            )
        y.flags.writeable = False
        d.flags.writeable = False
        object.__setattr__(self, "y_grid", y)
        object.__setattr__(self, "delta_r_grid", d)
        object.__setattr__(self, "gravity", gravity)
        object.__setattr__(self, "notes", tuple(self.notes))
        slope = np.gradient(d, y)
        slope.flags.writeable = False
        object.__setattr__(self, "_slope", slope)

    # -- construction ---------------------------------------------------------------
    @classmethod
    def from_contact(cls, contact, *, name: str | None = None) -> "TabulatedProfile":
        """From a :class:`~dfhunt.geometry.contact.ContactGeometry` (its valid range around 0), mm."""
        lo, hi = contact.valid_range()
        m = (contact.y >= lo) & (contact.y <= hi)
        nm = name if name is not None else f"{contact.wheel_right}/{contact.wheel_left} on {contact.rail_right}"
        return cls(contact.y[m], contact.delta_r[m], np.tan(contact.contact_angle_right[m]),
                   np.tan(contact.contact_angle_left[m]), "mm", nm, "contact-angles",
                   notes=tuple(getattr(contact, "notes", ())))

    @classmethod
    def from_delta_r(cls, table, *, name: str | None = None) -> "TabulatedProfile":
        """From a :class:`~dfhunt.geometry.conicity.DeltaRTable` (``gravity='delta-r-only'``)."""
        return cls(table.y, table.delta_r, length_unit=table.length_unit,
                   name=table.name if name is None else name, gravity="delta-r-only")

    # -- protocol: validity ---------------------------------------------------------------
    @property
    def max_amplitude(self) -> float:
        """Largest amplitude ``Y`` with ``[-Y, Y]`` inside the table (length unit)."""
        return float(min(self.y_grid[-1], -self.y_grid[0]))

    def in_domain(self, y) -> np.ndarray:
        """Boolean mask ``|y| <= max_amplitude``."""
        return np.abs(np.asarray(y, dtype=float)) <= self.max_amplitude

    @property
    def gravity_note(self) -> str:
        """How ``F_g`` and ``K_a`` are obtained (states any approximation)."""
        return GRAVITY_MODELS[self.gravity]

    def delta_r_table(self) -> DeltaRTable:
        """The ``Delta_r`` table (for :func:`~dfhunt.geometry.equivalent_conicity`)."""
        return DeltaRTable(self.y_grid, self.delta_r_grid, self.length_unit, self.name)

    # -- protocol: maps -----------------------------------------------------------------------
    def delta_r(self, y):
        """``Delta_r(y)`` (length unit) by linear interpolation; NaN outside the table."""
        return _interp_nan(y, self.y_grid, self.delta_r_grid)

    def conicity_map(self, y):
        """``Delta_r(y)/2`` (length unit); NaN outside the table."""
        return 0.5 * self.delta_r(y)

    def delta_r_slope(self, y):
        """``dDelta_r/dy`` (dimensionless), central differences of the table, interpolated."""
        return _interp_nan(y, self.y_grid, self._slope)

    def _tan_sum_diff(self, y):
        """``(tan dR + tan dL, tan dR - tan dL)`` at ``y`` by the profile's gravity model."""
        return _GRAVITY_SLOPES[self.gravity](self, y)

    def gravitational_force(self, y, W: float, l: float):
        """Lateral gravitational force ``F_g(y)`` (force unit of ``W``); see the module docstring."""
        y = np.asarray(y, dtype=float)
        _, diff = self._tan_sum_diff(y)
        return (W / (2.0 * l)) * (self.delta_r(y) + y * self.delta_r_slope(y)) + 0.5 * W * diff

    def yaw_gravitational_stiffness(self, y, W: float, l: float):
        """``K_a(y)`` (force x length / rad); see the module docstring."""
        s, _ = self._tan_sum_diff(np.asarray(y, dtype=float))
        return 0.5 * W * l * s

    # -- protocol: describing functions --------------------------------------------------------
    def _pieces(self) -> dict:
        """The knots of ``|y|`` and the ``(a, b)`` pieces of every map's odd or even part
        (:mod:`~dfhunt.geometry._piecewise_df`), set up on first use and kept."""
        got = self.__dict__.get("_pieces_cache")
        if got is None:
            x, u = self.y_grid, odd_even_knots(self.y_grid)
            maps = {"delta_r_odd": pieces(u, x, self.delta_r_grid, "odd"),
                    "slope_even": pieces(u, x, self._slope, "even")}
            # the sums the describing functions ask for, in groups computed together: the
            # three of the grid (sidf, K_g, K_a), and the report's secant
            grid = [("c", "delta_r_odd", "a"), ("g", "delta_r_odd", "b"), ("g", "slope_even", "a"),
                    ("h", "slope_even", "b")]
            yaw = "slope_even"
            if self.tan_delta_right is not None:
                tr, tl = self.tan_delta_right, self.tan_delta_left
                maps["tan_diff_odd"] = pieces(u, x, tr - tl, "odd")
                maps["tan_sum_even"] = pieces(u, x, tr + tl, "even")
                if self.gravity == "contact-angles":
                    grid += [("c", "tan_diff_odd", "a"), ("g", "tan_diff_odd", "b")]
                    yaw = "tan_sum_even"
            grid += [("t", yaw, "a"), ("c", yaw, "b")]
            plan = sum_plan(maps, [grid, [("L", "delta_r_odd", "a"), ("t", "delta_r_odd", "b")]])
            got = {"u": u, "maps": maps, "plan": plan}
            object.__setattr__(self, "_pieces_cache", got)
        return got

    def _basis(self, Y) -> SegmentBasis:
        """The segment basis of the amplitudes ``Y`` (kept for the next call with the same ``Y``:
        the grid asks for every describing function at the same amplitudes)."""
        key = (Y.shape, Y.tobytes())
        last = self.__dict__.get("_basis_cache")
        if last is not None and last[0] == key:
            return last[1]
        P = self._pieces()
        basis = SegmentBasis(Y, P["u"], P["maps"], P["plan"])
        object.__setattr__(self, "_basis_cache", (key, basis))
        return basis

    def _at_zero(self, what: str, W: float, l: float) -> float:
        """``K_g*(0)`` (the central difference of ``F_g`` over +-1e-9 max_amplitude) or
        ``K_a*(0) = K_a(0)`` for one ``(W, l)``, kept: every evaluation of a grid asks again."""
        cache = self.__dict__.get("_at_zero_cache")
        if cache is None:
            cache = {}
            object.__setattr__(self, "_at_zero_cache", cache)
        key = (what, float(W), float(l))
        if key not in cache:
            if what == "K_g":
                y0 = np.array([-1e-9, 1e-9]) * max(1.0, self.max_amplitude)
                cache[key] = float(np.diff(self.gravitational_force(y0, W, l))[0] / np.diff(y0)[0])
            else:
                cache[key] = float(self.yaw_gravitational_stiffness(0.0, W, l))
        return cache[key]

    def _df(self, amplitude, *specs):
        """Describing functions on the in-table, non-zero amplitudes; NaN beyond the table.

        Each spec is ``(kind, fn, at_zero, exact)``: ``exact(basis)`` gives the closed form
        (``quadrature='exact'``, one basis shared by the specs), ``fn`` the map the numerical
        quadratures integrate (``kind``: 'first_harmonic' or 'cycle_mean'), ``at_zero`` the
        value at ``Y = 0``.  One array per spec.
        """
        Y = as_amplitudes(amplitude, "amplitude", self.length_unit)
        live = (Y > 0) & (Y <= self.max_amplitude)
        Yl = Y[live] if live.any() else None
        basis = self._basis(Yl) if Yl is not None and self.quadrature == "exact" else None
        if basis is not None and Yl.size == Y.size:  # every amplitude inside: no masks
            return [np.asarray(exact(basis), dtype=float).reshape(Y.shape) for _, _, _, exact in specs]
        outs = []
        for kind, fn, at_zero, exact in specs:
            out = np.full(Y.shape, np.nan)
            out[Y == 0] = at_zero
            if basis is not None:
                out[live] = exact(basis)
            elif Yl is not None:
                out[live] = self._quadrature(kind, fn, Yl)
            outs.append(out)
        return outs

    def _quadrature(self, kind: str, fn, Yl):
        """A describing function of ``fn`` by the numerical quadrature ``self.quadrature``."""
        bp = np.unique(np.abs(self.y_grid))
        bp = bp[bp <= Yl.max()]
        lo, hi = float(self.y_grid[0]), float(self.y_grid[-1])

        def inside(x):  # quadratures may sample the end point A a rounding error beyond it
            return fn(np.clip(x, lo, hi))

        return DF_QUADRATURES[self.quadrature][kind](inside, Yl, bp)

    def _conicity_spec(self, variant: str):
        from ..wheelset.report_df import CONICITY_DF_VARIANTS

        if variant not in CONICITY_DF_VARIANTS:
            raise ValueError(f"`variant` must be one of {CONICITY_DF_VARIANTS}; got {variant!r}.")
        slope0 = 0.5 * float(np.interp(0.0, self.y_grid, self._slope))
        yg, dg = self.y_grid, self.delta_r_grid
        if variant == "sidf":
            return ("first_harmonic", lambda x: 0.5 * np.interp(x, yg, dg), slope0,
                    lambda B: 0.5 * B.first_harmonic_linear("delta_r_odd"))

        def secant(x):
            x = np.asarray(x, dtype=float)
            with np.errstate(divide="ignore", invalid="ignore"):
                return np.where(x == 0, slope0, 0.5 * np.interp(x, yg, dg) / np.where(x == 0, 1.0, x))

        return "cycle_mean", secant, slope0, lambda B: 0.5 * B.cycle_mean_secant("delta_r_odd")

    def _lateral_spec(self, W: float, l: float):
        def exact(B):  # F_g = W/(2l) (Delta_r + y Delta_r') + W/2 (tan dR - tan dL)
            k = B.first_harmonic_linear("delta_r_odd") + B.first_harmonic_times_u("slope_even")
            k = (W / (2.0 * l)) * k
            if self.gravity == "contact-angles":
                k = k + 0.5 * W * B.first_harmonic_linear("tan_diff_odd")
            return k

        return ("first_harmonic", lambda x: self.gravitational_force(x, W, l), self._at_zero("K_g", W, l),
                exact)

    def _yaw_spec(self, W: float, l: float):
        key = "tan_sum_even" if self.gravity == "contact-angles" else "slope_even"
        return ("cycle_mean", lambda x: self.yaw_gravitational_stiffness(x, W, l), self._at_zero("K_a", W, l),
                lambda B: 0.5 * W * l * B.cycle_mean_linear(key))

    def conicity_df(self, amplitude, variant: str = "report"):
        """Effective conicity describing function ``alpha_e*(Y)`` (dimensionless).

        ``'report'``: cycle mean of ``Delta_r(y)/(2y)``; ``'sidf'``: first
        harmonic of ``Delta_r/2`` (errata item 5).  ``Y = 0`` gives the centred
        slope ``Delta_r'(0)/2`` for both; ``Y > max_amplitude`` gives NaN (the
        callers flag it through :meth:`in_domain`).
        """
        return self._df(amplitude, self._conicity_spec(variant))[0]

    def gravitational_stiffness_df(self, amplitude, W: float, l: float):
        """First-harmonic describing function ``K_g*(Y)`` of ``F_g`` (force/length), rigid track."""
        return self._df(amplitude, self._lateral_spec(W, l))[0]

    def yaw_gravitational_stiffness_df(self, amplitude, W: float, l: float):
        """Cycle mean ``K_a*(Y)`` of ``K_a(y)`` (force x length / rad)."""
        return self._df(amplitude, self._yaw_spec(W, l))[0]

    def describing_functions(self, amplitude, variant: str, W: float, l: float):
        """``(conicity_df(Y, variant), gravitational_stiffness_df(Y, W, l),
        yaw_gravitational_stiffness_df(Y, W, l))`` — the same numbers, set up once (what the
        closed form evaluates at every amplitude of the grid and of the fold refinement)."""
        return tuple(self._df(amplitude, self._conicity_spec(variant), self._lateral_spec(W, l),
                              self._yaw_spec(W, l)))

    # -- units and export ---------------------------------------------------------------------
    def to_length_unit(self, unit: str) -> "TabulatedProfile":
        """The same pair with ``y`` and ``Delta_r`` in another length unit (``'ft'`` for the report's presets)."""
        f = length_factor(self.length_unit, unit)
        notes = self.notes
        if unit != self.length_unit:
            notes = notes + (f"y and Delta_r converted from {self.length_unit} to {unit} "
                             f"(x {f:.10g})",)
        return TabulatedProfile(self.y_grid * f, self.delta_r_grid * f, self.tan_delta_right,
                                self.tan_delta_left, unit, self.name, self.gravity, self.quadrature,
                                notes)

    def to_dict(self) -> dict:
        """JSON-safe description, including how the gravitational terms are obtained."""
        return {
            "name": self.name, "kind": "tabulated", "length_unit": self.length_unit,
            "validity": [float(self.y_grid[0]), float(self.y_grid[-1])], "max_amplitude": self.max_amplitude,
            "n_points": int(self.y_grid.size), "gravity_model": self.gravity,
            "gravity_note": self.gravity_note, "notes": list(self.notes),
        }


def _slopes_from_contact_angles(p: TabulatedProfile, y):
    tr = _interp_nan(y, p.y_grid, p.tan_delta_right)
    tl = _interp_nan(y, p.y_grid, p.tan_delta_left)
    return tr + tl, tr - tl


def _slopes_from_delta_r(p: TabulatedProfile, y):
    s = p.delta_r_slope(y)
    return s, np.zeros_like(s)


#: The gravity models' slope sums and differences (keys of :data:`GRAVITY_MODELS`).
_GRAVITY_SLOPES = {"contact-angles": _slopes_from_contact_angles,
                   "delta-r-only": _slopes_from_delta_r}


def _contact_columns_profile(cols: dict, units: dict, name: str, source: str) -> "TabulatedProfile":
    """A TabulatedProfile from the columns of a written contact table (valid rows around 0)."""
    need = ("y", "delta_r", "contact_angle_right", "contact_angle_left")
    missing = [k for k in need if k not in cols]
    if missing:
        raise ValueError(f"{source}: a contact table needs the columns {', '.join(need)}; "
                         f"missing {', '.join(missing)}.")
    unit = units.get("y", "mm") or "mm"
    for k in ("y", "delta_r"):
        if (units.get(k) or unit) != unit:
            raise ValueError(f"{source}: columns y and delta_r must share a length unit; got "
                             f"{units.get('y')!r} and {units.get('delta_r')!r}.")
    for k in ("contact_angle_right", "contact_angle_left"):
        if (units.get(k) or "rad") != "rad":
            raise ValueError(f"{source}: column {k} must be in rad; got {units.get(k)!r}.")

    def num(v):
        return np.nan if v in (None, "", "nan") else float(v)

    y = np.array([num(v) for v in cols["y"]])
    d = np.array([num(v) for v in cols["delta_r"]])
    ar = np.array([num(v) for v in cols["contact_angle_right"]])
    al = np.array([num(v) for v in cols["contact_angle_left"]])
    valid = np.ones(y.size, dtype=bool)
    if "valid" in cols:
        valid = np.array([v is True or str(v).lower() == "true" for v in cols["valid"]])
    valid &= np.isfinite(y) & np.isfinite(d) & np.isfinite(ar) & np.isfinite(al)
    if y.size == 0:
        raise ValueError(f"{source}: the contact table has no rows.")
    i0 = int(np.argmin(np.abs(np.where(np.isfinite(y), y, np.inf))))
    if not valid[i0]:
        raise ValueError(f"{source}: the row nearest y = 0 is invalid; the table cannot be used as a "
                         "profile (see its `reason` column).")
    lo = i0
    while lo > 0 and valid[lo - 1]:
        lo -= 1
    hi = i0
    while hi < y.size - 1 and valid[hi + 1]:
        hi += 1
    sl = slice(lo, hi + 1)
    note = (f"read from {source}: rows y in [{y[lo]:g}, {y[hi]:g}] {unit} (the valid rows around y = 0"
            f"{'' if (lo, hi) == (0, y.size - 1) else f', of [{y[0]:g}, {y[-1]:g}]'})")
    return TabulatedProfile(y[sl], d[sl], np.tan(ar[sl]), np.tan(al[sl]), unit, name, "contact-angles",
                            notes=(note,))


def read_tabulated_profile(path, *, name: str | None = None, unit: str = "mm") -> "TabulatedProfile":
    """A wheel-rail pair from a file: a written contact table, or a ``Delta_r`` table.

    Parameters
    ----------
    path : str or path-like
        * the CSV of :meth:`ContactGeometry.to_csv` / ``dfhunt contact --format csv``
          (``# units:`` line, columns ``y, delta_r, ..., contact_angle_right,
          contact_angle_left, ..., valid``) or the JSON of ``dfhunt contact --format json``
          (``ContactGeometry.to_dict()``): ``gravity='contact-angles'``, the valid rows
          around ``y = 0``;
        * a two-column ``y, delta_r`` table in mm (:func:`~dfhunt.geometry.delta_r.read_delta_r_table`,
          which refuses wheel and rail profiles): ``gravity='delta-r-only'`` (an approximation,
          stated in the profile's ``gravity_note``).
    name : str, optional
        Default: the file's stem.
    unit : {'mm', 'm'}, default 'mm'
        Length unit of a two-column ``Delta_r`` table (a contact table states its units).

    Returns
    -------
    TabulatedProfile
        In the file's length unit (mm for dfhunt's files); ``notes`` says where it came from.

    Raises
    ------
    ValueError
        A missing file, a table with missing columns, an invalid centred row, or a file
        that is neither (e.g. a wheel profile: use it with a rail through ``contact_geometry``).
    """
    import csv
    import json
    from pathlib import Path

    from .delta_r import read_delta_r_table

    path = Path(path)
    if not path.is_file():
        raise ValueError(f"profile table {str(path)!r} not found.")
    nm = path.stem if name is None else name
    text = path.read_text(errors="replace")
    if path.suffix.lower() == ".json" or text.lstrip().startswith("{"):
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ValueError(f"{path}: not valid JSON ({exc.msg} at line {exc.lineno}).") from None
        if not (isinstance(data, dict) and isinstance(data.get("columns"), dict)):
            raise ValueError(f"{path}: a JSON profile table must be the output of dfhunt contact "
                             "--format json (an object with 'columns' and 'units').")
        return _contact_columns_profile(data["columns"], data.get("units") or {}, nm, str(path))
    lines = text.splitlines()
    units = {}
    for line in lines:
        s = line.strip()
        if s.startswith("# units:"):
            for item in s[len("# units:"):].split(","):
                if "=" in item:
                    k, v = (t.strip() for t in item.split("=", 1))
                    units[k] = v
            break
    body = [ln for ln in lines if ln.strip() and not ln.lstrip().startswith("#")]
    header = next(csv.reader(body[:1]), []) if body else []
    if "delta_r" in header and ("contact_angle_right" in header or "r_right" in header):
        rows = list(csv.DictReader(body))
        cols = {k: [r.get(k) for r in rows] for k in header}
        return _contact_columns_profile(cols, units, nm, str(path))
    table = read_delta_r_table(path, unit=unit, name=nm)
    prof = TabulatedProfile.from_delta_r(table, name=nm)
    return dataclasses.replace(prof, notes=(
        f"read from {path}: a Delta_r table, y in [{table.y_range[0]:g}, {table.y_range[1]:g}] mm; "
        "no contact angles, so gravity='delta-r-only' (an approximation)",))

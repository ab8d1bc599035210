"""Contact patches of a wheelset on its rails: normal loads, Hertz's ellipses, Kalker's creep coefficients.

From a :class:`~dfhunt.geometry.ContactGeometry` (the rigid contact of both wheels at every
lateral displacement ``y``, with the profiles' curvatures at the contact points) and the axle
load, :func:`contact_patches` computes for each wheel and each ``y``

* the **normal load** from a quasi-static balance of the wheelset, under these assumptions
  (stated in the result's ``assumptions``): each wheel carries half the axle load *vertically*,
  ``N cos(gamma) = W/2`` (a wheelset without roll moment from the vehicle: symmetric suspension
  loads, no cant deficiency; the vertical components of the creep forces neglected), so
  ``N = W / (2 cos(gamma))`` with ``gamma`` the contact angle in the track frame; the lateral
  resultant of the two normal forces, ``W/2 (tan gamma_R - tan gamma_L)``, is the gravitational
  force of the wheelset model (:mod:`dfhunt.geometry.tabulated`), balanced by the suspension and
  the creep forces.  Hence ``N_R cos(gamma_R) + N_L cos(gamma_L) = W`` at every ``y``;
* **Hertz's ellipse** (:func:`dfhunt.contact_mechanics.hertz_contact`) from the relative
  curvatures ``A = cos(gamma_w)/(2 r)``, ``B = (kappa_wheel - kappa_rail)/2``
  (:mod:`dfhunt.geometry.contact._curvature`), wheel and rail of one material;
* **Kalker's creep coefficients** ``f11 = G a b C11``, ``f22 = G a b C22``,
  ``f23 = G (ab)^(3/2) C23`` (:func:`dfhunt.contact_mechanics.creep_coefficients`).

A **two-point contact** — the competing contact point of the same wheel (the lowest other
local minimum of the gap, ``second_gap``) nearer than the wheel's vertical elastic approach — is
solved as multibody codes do (multi-Hertzian contact, :mod:`dfhunt.contact_mechanics.multi_hertz`,
stated as :data:`TWO_POINT_ASSUMPTION`): both points carry load under one rigid vertical approach
of the wheel, ``N1 cos(gamma1) + N2 cos(gamma2) = W/2``, each with its own Hertz patch from its
own curvatures (``second_*`` columns); the wheel's ``f11``, ``f22`` are the sums of the two
patches', ``f23`` and ``second_f23`` each patch's own.  On one point ``second_normal_load`` is 0
and the other ``second_*`` NaN.

A row without a Hertz patch is flagged (``patch_valid`` False, ``patch_reason`` saying where and
why), its numbers NaN: a contact row the rigid contact itself flags; a gap that is not convex
(``B <= 0``: a conformal contact, the wheel hollower than the rail head) at the contact point, or
at a competing point within reach of the approach; a knife-edge rail (no rail curvature).

Units: lengths of the input in mm; ``a``, ``b``, ``approach`` in mm, ``p0`` in MPa, loads and
``f11``, ``f22`` in N, ``f23`` in N m.
"""

from __future__ import annotations

from dataclasses import dataclass, field
from typing import ClassVar, Mapping

import numpy as np

from ..._validation import check_positive
from ...results import RecordResult, TabularResult
from ...units import length_factor

__all__ = ["ContactPatches", "contact_patches", "NORMAL_LOAD_ASSUMPTION", "TWO_POINT_ASSUMPTION", "PATCH_COLUMNS",
           "PATCH_UNITS", "PairCreepCoefficients", "pair_creep_coefficients", "CREEP_COEFFICIENT_SOURCES",
           "with_pair_creep_coefficients"]

#: Where an analysis of a wheel-rail pair takes its creep coefficients ``f_L``, ``f_T`` from.
CREEP_COEFFICIENT_SOURCES = {
    "pair": "the pair's own, Kalker's at y = 0 (pair_creep_coefficients), and its normal load",
    "preset": "the parameter set's f_L, f_T and N = W/2, unchanged",
}

#: The quasi-static balance behind the normal loads, as stated in outputs.
NORMAL_LOAD_ASSUMPTION = (
    "normal loads from a quasi-static balance of the wheelset: each wheel carries half the axle "
    "load vertically, N = W / (2 cos(contact angle)) (no roll moment from the vehicle, vertical "
    "components of the creep forces neglected); the lateral resultant W/2 (tan gR - tan gL) is the "
    "model's gravitational force, balanced by the suspension and creep forces")
#: How a two-point contact shares the load, as stated in outputs (multi-Hertzian contact).
TWO_POINT_ASSUMPTION = (
    "two-point contact (multi-Hertzian, as multibody codes do): where the competing point of a wheel "
    "is nearer than the wheel's vertical elastic approach, both points carry load, each with its own "
    "Hertz patch, under one rigid vertical approach dz of the wheel (normal approach of point k "
    "(dz - gap_k) cos(gamma_k), Hertz's law delta_k = c_k N_k^(2/3)) and the wheel's vertical load "
    "W/2 = N1 cos(gamma1) + N2 cos(gamma2); the wheel's f11 and f22 are the sums of its two patches' "
    "(both patches taken to see the wheel's creepages), f23 is each patch's own (f23 of the contact "
    "point, second_f23 of the other: their spin creepages differ with the contact angle); "
    "normal_load, a, b, p0, approach are the contact point's, second_* the competing point's; the "
    "model's contact angle and gravitational force stay the contact point's")
#: Per-side quantities of a contact-patch table, in column order (each ``_right``, ``_left``).
PATCH_QUANTITIES = ("normal_load", "A", "B", "a", "b", "p0", "approach", "f11", "f22", "f23",
                    "second_normal_load", "second_a", "second_b", "second_p0", "second_approach",
                    "second_f23")
#: Columns of :class:`ContactPatches`.
PATCH_COLUMNS = ("y",) + tuple(f"{q}_{s}" for q in PATCH_QUANTITIES for s in ("right", "left")) + (
    "patch_valid", "patch_reason")
_UNIT_OF = {"normal_load": "N", "A": "1/mm", "B": "1/mm", "a": "mm", "b": "mm", "p0": "MPa",
            "approach": "mm", "f11": "N", "f22": "N", "f23": "N m", "second_normal_load": "N",
            "second_a": "mm", "second_b": "mm", "second_p0": "MPa", "second_approach": "mm",
            "second_f23": "N m"}
#: Units of the columns of :class:`ContactPatches`.
PATCH_UNITS = {"y": "mm", **{f"{q}_{s}": _UNIT_OF[q] for q in PATCH_QUANTITIES for s in ("right", "left")},
               "patch_valid": "", "patch_reason": ""}


@dataclass(frozen=True, repr=False)
class ContactPatches(TabularResult):
    """Normal loads, Hertz's ellipses and Kalker's creep coefficients of both wheels against ``y``.

    Attributes
    ----------
    y : ndarray
        Lateral displacement of the wheelset (mm).
    columns : Mapping[str, ndarray]
        ``<quantity>_right``, ``<quantity>_left`` for each of ``normal_load`` (N), ``A``, ``B``
        (relative curvatures, 1/mm), ``a`` (semi-axis along the rolling direction, mm), ``b``
        (lateral semi-axis, mm), ``p0`` (maximum pressure, MPa), ``approach`` (mm), ``f11``,
        ``f22`` (N), ``f23`` (N m); see :data:`PATCH_COLUMNS`.
    patch_valid : ndarray of bool
        Both wheels have a Hertz patch.
    patch_reason : ndarray of str
        Why not: side, wheel and rail coordinates of the contact and the cause.
    axle_load : float
        ``W`` (N).
    youngs_modulus, poisson : float
        Material of wheel and rail (Pa, 1).
    assumptions : tuple of str
    units : Mapping[str, str]
    """

    y: np.ndarray
    values: Mapping[str, np.ndarray]
    patch_valid: np.ndarray
    patch_reason: np.ndarray
    axle_load: float
    youngs_modulus: float
    poisson: float
    assumptions: tuple = field(default=(), repr=False)
    units: Mapping[str, str] = field(default_factory=lambda: dict(PATCH_UNITS))

    _columns: ClassVar[tuple[str, ...]] = PATCH_COLUMNS
    no_plot_reason: ClassVar[str | None] = None

    def __getattr__(self, name):
        values = self.__dict__.get("values", {})
        if name in values:
            return values[name]
        raise AttributeError(f"{type(self).__name__!s} has no attribute {name!r}")

    def columns(self) -> dict:
        return {"y": self.y, **{k: self.values[k] for k in PATCH_COLUMNS[1:-2]},
                "patch_valid": self.patch_valid, "patch_reason": self.patch_reason}

    def _metadata(self):
        return {"axle_load": self.axle_load, "youngs_modulus": self.youngs_modulus,
                "poisson": self.poisson, "assumptions": list(self.assumptions)}

    def at(self, y: float = 0.0) -> dict:
        """The row at lateral displacement ``y`` (mm; it must be on the grid): column -> value."""
        i = np.flatnonzero(np.isclose(self.y, y, rtol=0.0, atol=1e-9))
        if i.size == 0:
            raise ValueError(f"y = {y:g} mm is not on the grid of this table "
                             f"({self.y[0]:g} .. {self.y[-1]:g} mm); compute the contact there.")
        return {k: v[int(i[0])].item() if hasattr(v[int(i[0])], "item") else v[int(i[0])]
                for k, v in self.columns().items()}

    def plot(self, quantity: str = "a", ax=None, **kwargs):
        """Plot a per-side quantity (``'a'``, ``'f11'``, ...) of both wheels against ``y``; see
        :func:`dfhunt.plotting.geometry.patch_plot`."""
        from ...plotting.geometry import patch_plot

        return patch_plot(self, quantity=quantity, ax=ax, **kwargs)


def _hertz(A, B, N, E, nu):
    """Hertz's patch of curvatures ``A``, ``B`` (1/mm, NaN: none) under ``N`` (N): ``(h, finite)``."""
    from ...contact_mechanics import hertz_contact

    per_m = length_factor("m", "mm")  # 1/mm -> 1/m
    finite = np.isfinite(A) & np.isfinite(B)
    return hertz_contact(np.where(finite, A, 1.0) * per_m, np.where(finite, B, 1.0) * per_m,
                         np.where(np.isfinite(N) & (N > 0), N, 1.0), E, nu), finite


def _reasons(contact, side, B, finite, h, knife):
    """Per row: '' or why the contact point itself has no Hertz patch."""
    reason = np.full(np.shape(B), "", dtype=object)
    if knife:
        reason[:] = "knife-edge rail: no rail-head curvature, outside Hertz's theory"
    conc = h.valid == False  # noqa: E712 - an array
    reason = np.where(~finite & (reason == ""), "no curvature at the contact point", reason)
    return np.where(conc & finite & (reason == ""),
                    np.array([f"gap not convex, B = {v:.3g} 1/mm <= 0 (a conformal contact: the "
                              f"wheel is as hollow as the rail head), outside Hertz's theory"
                              for v in B], dtype=object), reason)


def _second(contact, side, W, E, nu, h1, gamma, ok1):
    """The competing point: ``(two, N1, N2, h2, reason)`` of the load shared by two points.

    ``two`` where the competing point's vertical gap is below the one patch's vertical approach
    (:func:`dfhunt.contact_mechanics.share_normal_load`); a competing point within reach whose gap
    is not convex there (or has no curvature) gives the row's reason instead.
    """
    from ...contact_mechanics import share_normal_load

    mm = length_factor("m", "mm")
    sep = getattr(contact, f"second_gap_{side}")
    gamma2 = getattr(contact, f"contact_angle2_{side}")
    if gamma2 is None:  # a geometry without the competing point's curvatures
        gamma2 = np.full(gamma.shape, np.nan)
    reach = ok1 & np.isfinite(sep) & (sep < h1.approach * mm / np.cos(gamma))
    A2, B2 = contact.relative_curvatures(side, 2)
    N_guess = np.full(gamma.shape, 0.5 * W)
    h2, fin2 = _hertz(A2, B2, N_guess, E, nu)
    good2 = fin2 & (h2.valid == True)  # noqa: E712 - an array
    yw2 = getattr(contact, f"y_wheel2_{side}")
    reason = np.where(reach & ~good2, np.array([
        f"two-point contact: the competing point at wheel y = {u:.4g} mm is {g:.3g} mm away, less "
        f"than the elastic approach, and its gap is not convex there (B = {b:.3g} 1/mm: a conformal "
        "contact), outside Hertz's theory" for u, g, b in zip(yw2, sep, B2)], dtype=object), "")
    two = reach & good2
    c1 = h1.approach / h1.normal_load ** (2.0 / 3.0)  # Hertz's law delta = c N^(2/3), m
    c2 = np.where(two, h2.approach / N_guess ** (2.0 / 3.0), 1.0)
    N1, N2, _ = share_normal_load(0.5 * W, np.where(ok1, c1, 1.0), c2,
                                  np.where(two, sep / mm, np.nan), gamma, np.where(two, gamma2, 0.0))
    two = two & (N2 > 0)  # a gap within rounding of the approach: one point
    h2, _ = _hertz(np.where(two, A2, np.nan), np.where(two, B2, np.nan), np.where(two, N2, 1.0), E, nu)
    return two, N1, N2, h2, reason


def _side(contact, side: str, W: float, E: float, nu: float):
    """Per-side columns (mm, N, MPa) and reasons of :func:`contact_patches`."""
    from ...contact_mechanics import creep_coefficients

    mm = length_factor("m", "mm")
    gamma = getattr(contact, f"contact_angle_{side}")
    N = W / (2.0 * np.cos(gamma))
    A, B = contact.relative_curvatures(side)
    h, finite = _hertz(A, B, N, E, nu)
    reason = _reasons(contact, side, B, finite, h, contact.setup.knife_edge)
    two, N1, N2, h2, reason2 = _second(contact, side, W, E, nu, h, gamma, reason == "")
    reason = np.where(reason == "", reason2, reason)
    if np.any(two):  # the contact point's patch under its share of the load
        h, _ = _hertz(A, B, np.where(two, N1, N), E, nu)
        N = np.where(two, N1, N)
    yw, yr = getattr(contact, f"y_wheel_{side}"), getattr(contact, f"y_rail_{side}")
    where = np.array([f"{side} wheel y = {u:.4g} mm on rail y = {v:.4g} mm" for u, v in zip(yw, yr)],
                     dtype=object)
    ok = reason == ""
    reason = np.where(ok, "", np.char.add(np.char.add(where.astype(str), ": "), reason.astype(str)))
    a, b = np.where(ok, h.a * mm, np.nan), np.where(ok, h.b * mm, np.nan)
    f11, f22, f23 = creep_coefficients(a / mm, b / mm, E, nu)
    a2, b2 = np.where(ok & two, h2.a * mm, np.nan), np.where(ok & two, h2.b * mm, np.nan)
    g11, g22, g23 = creep_coefficients(a2 / mm, b2 / mm, E, nu)
    cols = {"normal_load": N, "A": A, "B": B, "a": a, "b": b,
            "p0": np.where(ok, h.p0 * 1e-6, np.nan), "approach": np.where(ok, h.approach * mm, np.nan),
            "f11": np.where(two, f11 + g11, f11), "f22": np.where(two, f22 + g22, f22), "f23": f23,
            "second_normal_load": np.where(two, N2, 0.0), "second_a": a2, "second_b": b2,
            "second_p0": np.where(ok & two, h2.p0 * 1e-6, np.nan),
            "second_approach": np.where(ok & two, h2.approach * mm, np.nan), "second_f23": g23}
    return cols, ok, reason


def contact_patches(contact, axle_load: float, youngs_modulus: float | None = None,
                    poisson: float | None = None) -> ContactPatches:
    """Normal loads, Hertz's patches and Kalker's creep coefficients of a rigid contact (vectorized).

    Parameters
    ----------
    contact : ContactGeometry
        The rigid contact of :func:`dfhunt.geometry.contact_geometry` (lengths in mm).
    axle_load : float
        ``W`` (N), > 0: the vertical load the two wheels carry together.
    youngs_modulus : float, optional
        Young's modulus of wheel and rail (Pa); default steel,
        :data:`dfhunt.contact_mechanics.STEEL_YOUNGS_MODULUS` (2.1e11).
    poisson : float, optional
        Poisson's ratio (1), in [0, 0.5]; default steel, 0.28.

    Returns
    -------
    ContactPatches

    Raises
    ------
    ValueError
        A non-positive axle load, a modulus or Poisson's ratio out of range.

    Examples
    --------
    >>> from dfhunt.geometry import load_profile, contact_geometry
    >>> g = contact_geometry(load_profile("s1002"), load_profile("uic60"), [-1.0, 0.0, 1.0])
    >>> p = contact_patches(g, 100e3)
    >>> def vertical(side):  # both points of a wheel (y = 0 is a two-point contact)
    ...     second = p.values[f"second_normal_load_{side}"]
    ...     return (p.values[f"normal_load_{side}"] * np.cos(getattr(g, f"contact_angle_{side}"))
    ...             + np.where(second > 0, second * np.cos(getattr(g, f"contact_angle2_{side}")), 0.0))
    >>> bool(np.allclose(vertical("right") + vertical("left"), 100e3, rtol=1e-13))
    True
    >>> [bool(v > 0) for v in p.second_normal_load_right]
    [False, True, False]
    """
    from ...contact_mechanics import STEEL_POISSON, STEEL_YOUNGS_MODULUS, check_material

    W = check_positive(axle_load, "axle_load", "N")
    E, nu = check_material(STEEL_YOUNGS_MODULUS if youngs_modulus is None else youngs_modulus,
                           STEEL_POISSON if poisson is None else poisson)
    contact_reason = np.asarray(contact.reason, dtype=str)
    values, ok, reasons = {}, np.asarray(contact.valid, dtype=bool).copy(), []
    for side in ("right", "left"):
        cols, side_ok, why = _side(contact, side, W, E, nu)
        for q, v in cols.items():
            values[f"{q}_{side}"] = v
        ok &= side_ok
        reasons.append(why)
    reason = np.array([("; ".join(t for t in (c, r, lft) if t))
                       for c, r, lft in zip(contact_reason, *reasons)], dtype=object).astype(str)
    for q in ("a", "b", "p0", "approach", "f11", "f22", "f23", "second_normal_load", "second_a",
              "second_b", "second_p0", "second_approach", "second_f23"):
        for side in ("right", "left"):
            values[f"{q}_{side}"] = np.where(ok, values[f"{q}_{side}"], np.nan)
    shared = any(np.any(values[f"second_normal_load_{side}"] > 0) for side in ("right", "left"))
    said = (NORMAL_LOAD_ASSUMPTION,) + ((TWO_POINT_ASSUMPTION,) if shared else ()) + (
            f"Hertz's patches and Kalker's creep coefficients with E = {E:g} Pa, nu = {nu:g} for wheel "
            "and rail; curvatures averaged over +-2 mm of each profile",)
    return ContactPatches(y=np.asarray(contact.y, dtype=float), values=values, patch_valid=ok,
                          patch_reason=reason, axle_load=W, youngs_modulus=E, poisson=nu,
                          assumptions=said)


@dataclass(frozen=True, repr=False)
class PairCreepCoefficients(RecordResult):
    """Kalker's creep coefficients of a wheel-rail pair at the centred position (``y = 0``).

    The wheelset model has one coefficient per direction for each wheel (its equations carry
    ``2 f_L`` and ``2 f_T``): here the mean of the right and left wheels' (equal on a symmetric
    pair).  :meth:`to_params` puts them into a parameter set: ``f_T = f11`` (longitudinal: the
    yaw damping ``2 f_T l^2 / V`` and the conicity term) and ``f_L = f22`` (lateral: ``2 f_L /
    V``); ``f23`` (spin) has no place in the report's model and is recorded only.  On a
    two-point contact (:data:`TWO_POINT_ASSUMPTION`) ``f11`` and ``f22`` are the sums of the
    wheel's two patches', ``f23``, ``a``, ``b``, ``p0`` the contact point's and ``second_*`` the
    other patch's.

    Attributes
    ----------
    f11, f22 : float
        Longitudinal and lateral creep coefficients per wheel (N), summed over its patches; NaN
        when not ``valid``.
    f23 : float
        Lateral-spin creep coefficient of the contact point's patch (N m).
    a, b : float
        Semi-axes of the contact point's patch (mm), ``a`` along the rolling direction.
    p0 : float
        Its maximum pressure (MPa).
    normal_load : float
        Normal load per wheel (N), summed over its patches (the Coulomb limit's ``N``):
        ``W / (2 cos(contact angle))`` on one point.
    axle_load : float
        ``W`` (N).
    youngs_modulus, poisson : float
        Pa, 1.
    valid : bool
    reason : str
        Why there is no Hertz patch at ``y = 0`` (e.g. a two-point contact).
    pair : str
        The wheel and rail names.
    second_normal_load, second_a, second_b : float
        The competing point's share of the normal load (N; 0 on one point) and its patch's
        semi-axes (mm; NaN on one point).
    """

    f11: float
    f22: float
    f23: float
    a: float
    b: float
    p0: float
    normal_load: float
    axle_load: float
    youngs_modulus: float
    poisson: float
    valid: bool
    reason: str = ""
    pair: str = ""
    second_normal_load: float = 0.0
    second_a: float = float("nan")
    second_b: float = float("nan")
    units: Mapping[str, str] = field(default_factory=lambda: {
        "f11": "N", "f22": "N", "f23": "N m", "a": "mm", "b": "mm", "p0": "MPa", "normal_load": "N",
        "axle_load": "N", "youngs_modulus": "Pa", "poisson": "1", "second_normal_load": "N",
        "second_a": "mm", "second_b": "mm"})

    @property
    def two_point(self) -> bool:
        """Whether a second point of each wheel carries load (a two-point contact)."""
        return bool(self.second_normal_load > 0)

    def statement(self, parameters: tuple = ("f_T", "f_L")) -> str:
        """One sentence for the assumptions of an analysis; ``parameters``: the names ``f11`` and
        ``f22`` become in the model (``()`` for a model that calls them ``f11``, ``f22``)."""
        t, lat = (f" ({n})" for n in parameters) if parameters else ("", "")
        if self.two_point:
            patch = (f"two patches per wheel (a two-point contact), a = {self.a:.4g} mm x b = "
                     f"{self.b:.4g} mm under {self.normal_load - self.second_normal_load:.6g} N and "
                     f"a = {self.second_a:.4g} mm x b = {self.second_b:.4g} mm under "
                     f"{self.second_normal_load:.6g} N, f11 and f22 their sums; " + TWO_POINT_ASSUMPTION)
        else:
            patch = (f"patch a = {self.a:.4g} mm x b = {self.b:.4g} mm, normal load "
                     f"{self.normal_load:.6g} N per wheel")
        return (f"creep coefficients of the pair {self.pair} at y = 0 (Hertz and Kalker's linear "
                f"theory, axle load W = {self.axle_load:.6g} N, E = {self.youngs_modulus:g} Pa, "
                f"nu = {self.poisson:g}): f11 = {self.f11:.6g} N{t}, f22 = {self.f22:.6g} N"
                f"{lat} per wheel, {patch}; " + NORMAL_LOAD_ASSUMPTION)

    def to_params(self, params):
        """``(params, said)``: ``f_T = f11`` and ``f_L = f22`` in the parameters' force unit.

        Raises ``ValueError`` when the centred contact has no Hertz patch (``reason``).
        """
        if not self.valid:
            raise ValueError(f"the pair {self.pair} has no Hertz patch at y = 0 ({self.reason}), so "
                             "its creep coefficients are undefined; use the preset's "
                             "(--creep-coefficients preset) or another set-up")
        per = params.units.factor_to_si({"force": 1})  # N per force unit
        return params.replace(f_T=self.f11 / per, f_L=self.f22 / per), [self.statement()]

    def normal_load_in(self, params) -> float:
        """The normal load per wheel in the parameters' force unit."""
        return self.normal_load / params.units.factor_to_si({"force": 1})


def pair_creep_coefficients(contact, axle_load: float, youngs_modulus: float | None = None,
                            poisson: float | None = None) -> PairCreepCoefficients:
    """Creep coefficients, patch and normal load of a wheel-rail pair at ``y = 0`` (per wheel).

    Parameters
    ----------
    contact : ContactGeometry
        The pair's rigid contact; its grid must hold ``y = 0``.
    axle_load : float
        ``W`` (N).
    youngs_modulus, poisson : float, optional
        Default steel (2.1e11 Pa, 0.28).

    Returns
    -------
    PairCreepCoefficients
        ``valid`` False (NaN numbers, ``reason``) when the centred contact has no Hertz patch.

    Examples
    --------
    >>> from dfhunt.geometry import load_profile, contact_geometry
    >>> g = contact_geometry(load_profile("worn-high-mileage"), load_profile("uic60"), [0.0])
    >>> pc = pair_creep_coefficients(g, 160e3)
    >>> pc.valid, 1e7 < pc.f11 < 1.5e7
    (True, True)
    """
    import dataclasses

    i = np.flatnonzero(np.isclose(np.asarray(contact.y, dtype=float), 0.0, rtol=0.0, atol=1e-9))
    if i.size == 0:
        raise ValueError("`contact` has no row at y = 0 (mm): compute the contact there, e.g. "
                         "contact_geometry(wheel, rail, [0.0]).")
    centre = dataclasses.replace(contact, **{  # the one row, so the patch costs one row
        f.name: getattr(contact, f.name)[int(i[0]):int(i[0]) + 1] for f in dataclasses.fields(contact)
        if isinstance(getattr(contact, f.name), np.ndarray)})
    p = contact_patches(centre, axle_load, youngs_modulus, poisson)
    row = p.at(0.0)

    def mean(q):
        return 0.5 * (row[f"{q}_right"] + row[f"{q}_left"])

    name = f"{contact.wheel_right} on {contact.rail_right}"
    if contact.wheel_left != contact.wheel_right or contact.rail_left != contact.rail_right:
        name = f"{contact.wheel_right}/{contact.wheel_left} on {contact.rail_right}/{contact.rail_left}"
    second = mean("second_normal_load")
    two = bool(second > 0)
    total = mean("normal_load") + second if two else mean("normal_load")
    return PairCreepCoefficients(
        f11=mean("f11"), f22=mean("f22"), f23=mean("f23"), a=mean("a"), b=mean("b"), p0=mean("p0"),
        normal_load=total, axle_load=p.axle_load, youngs_modulus=p.youngs_modulus,
        poisson=p.poisson, valid=bool(row["patch_valid"]), reason=str(row["patch_reason"]), pair=name,
        second_normal_load=second if two else 0.0, second_a=mean("second_a") if two else float("nan"),
        second_b=mean("second_b") if two else float("nan"))


def with_pair_creep_coefficients(source, params, youngs_modulus: float | None = None,
                                 poisson: float | None = None, *, coefficients=None):
    """``(source, coefficients)``: a wheel-rail pair's :class:`~dfhunt.geometry.ProfileSource`
    implying its own creep coefficients, and the :class:`PairCreepCoefficients` they come from.

    ``f_T = f11`` and ``f_L = f22`` at ``y = 0`` under the axle load ``params.W``, in the
    parameters' force unit (:meth:`PairCreepCoefficients.to_params`); the source's
    :meth:`~dfhunt.geometry.ProfileSource.vehicle` then applies them like ``r0`` and ``l`` (a
    value given explicitly is kept).  Raises ``ValueError`` when the centred contact has no
    Hertz patch (a two-point or conformal contact) or the source is not a pair.
    ``coefficients``: the pair's :class:`PairCreepCoefficients` at ``params.W`` when the caller has
    them already (they are not computed again; Hertz's patches are most of a fleet row's cost).
    """
    if getattr(source, "contact", None) is None:
        raise ValueError(f"{getattr(source, 'text', source)!r} is not a wheel-rail pair: only a pair's "
                         "contact gives creep coefficients; use the preset's.")
    per = params.units.factor_to_si({"force": 1})  # N per force unit
    pc = coefficients if coefficients is not None else pair_creep_coefficients(
        source.contact, float(params.W) * per, youngs_modulus, poisson)
    pc.to_params(params)  # refuses a centred contact without a Hertz patch, saying why
    return source.with_creep_coefficients({"f_T": pc.f11 / per, "f_L": pc.f22 / per},
                                          pc.statement()), pc

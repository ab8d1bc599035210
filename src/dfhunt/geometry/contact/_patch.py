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

A row without a Hertz patch is flagged (``patch_valid`` False, ``patch_reason`` saying where and
why), its numbers NaN: a contact row the rigid contact itself flags; a gap that is not convex
(``B <= 0``: a conformal contact, the wheel hollower than the rail head); a **two-point
contact**, where the competing contact point of the same wheel is nearer than the elastic
approach of the patch (the second point touches too and shares the load); a knife-edge rail
(no rail curvature).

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

__all__ = ["ContactPatches", "contact_patches", "NORMAL_LOAD_ASSUMPTION", "PATCH_COLUMNS",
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
#: Per-side quantities of a contact-patch table, in column order (each ``_right``, ``_left``).
PATCH_QUANTITIES = ("normal_load", "A", "B", "a", "b", "p0", "approach", "f11", "f22", "f23")
#: Columns of :class:`ContactPatches`.
PATCH_COLUMNS = ("y",) + tuple(f"{q}_{s}" for q in PATCH_QUANTITIES for s in ("right", "left")) + (
    "patch_valid", "patch_reason")
_UNIT_OF = {"normal_load": "N", "A": "1/mm", "B": "1/mm", "a": "mm", "b": "mm", "p0": "MPa",
            "approach": "mm", "f11": "N", "f22": "N", "f23": "N m"}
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


def _side(contact, side: str, W: float, E: float, nu: float):
    """Per-side columns (mm, N, MPa) and reasons of :func:`contact_patches`."""
    from ...contact_mechanics import creep_coefficients, hertz_contact

    per_m = length_factor("m", "mm")  # 1/mm -> 1/m
    gamma = getattr(contact, f"contact_angle_{side}")
    N = W / (2.0 * np.cos(gamma))
    A, B = contact.relative_curvatures(side)
    knife = contact.setup.knife_edge
    finite = np.isfinite(A) & np.isfinite(B)
    h = hertz_contact(np.where(finite, A, 1.0) * per_m, np.where(finite, B, 1.0) * per_m, N, E, nu)
    mm = length_factor("m", "mm")
    a, b, delta = h.a * mm, h.b * mm, h.approach * mm
    sep = getattr(contact, f"second_gap_{side}")
    yw, yr = getattr(contact, f"y_wheel_{side}"), getattr(contact, f"y_rail_{side}")
    yw2 = getattr(contact, f"y_wheel2_{side}")
    where = np.array([f"{side} wheel y = {u:.4g} mm on rail y = {v:.4g} mm" for u, v in zip(yw, yr)],
                     dtype=object)
    reason = np.full(gamma.shape, "", dtype=object)
    if knife:
        reason[:] = "knife-edge rail: no rail-head curvature, outside Hertz's theory"
    conc = h.valid == False  # noqa: E712 - an array
    reason = np.where(~finite & (reason == ""), "no curvature at the contact point", reason)
    reason = np.where(conc & finite & (reason == ""),
                      np.array([f"gap not convex, B = {v:.3g} 1/mm <= 0 (a conformal contact: the "
                                f"wheel is as hollow as the rail head), outside Hertz's theory"
                                for v in B], dtype=object), reason)
    two = np.isfinite(sep) & np.isfinite(delta) & (sep < delta)
    reason = np.where(two & (reason == ""),
                      np.array([f"two-point contact: the competing point at wheel y = {u:.4g} mm is "
                                f"{s:.3g} mm away, less than the elastic approach {d:.3g} mm, so it "
                                "shares the load (outside single-patch Hertz)"
                                for u, s, d in zip(yw2, sep, delta)], dtype=object), reason)
    ok = reason == ""
    reason = np.where(ok, "", np.char.add(np.char.add(where.astype(str), ": "), reason.astype(str)))
    a, b = np.where(ok, a, np.nan), np.where(ok, b, np.nan)
    f11, f22, f23 = creep_coefficients(a / mm, b / mm, E, nu)
    cols = {"normal_load": N, "A": A, "B": B, "a": a, "b": b,
            "p0": np.where(ok, h.p0 * 1e-6, np.nan), "approach": np.where(ok, delta, np.nan),
            "f11": f11, "f22": f22, "f23": f23}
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
    >>> bool(np.allclose(p.normal_load_right * np.cos(g.contact_angle_right)
    ...                  + p.normal_load_left * np.cos(g.contact_angle_left), 100e3))
    True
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
    for q in ("a", "b", "p0", "approach", "f11", "f22", "f23"):
        for side in ("right", "left"):
            values[f"{q}_{side}"] = np.where(ok, values[f"{q}_{side}"], np.nan)
    said = (NORMAL_LOAD_ASSUMPTION,
            f"Hertz's patches and Kalker's creep coefficients with E = {E:g} Pa, nu = {nu:g} for wheel "
            "and rail; curvatures averaged over +-2 mm of each profile")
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
    V``); ``f23`` (spin) has no place in the report's model and is recorded only.

    Attributes
    ----------
    f11, f22 : float
        Longitudinal and lateral creep coefficients per wheel (N); NaN when not ``valid``.
    f23 : float
        Lateral-spin creep coefficient per wheel (N m).
    a, b : float
        Semi-axes per wheel (mm), ``a`` along the rolling direction.
    p0 : float
        Maximum pressure (MPa).
    normal_load : float
        Normal load per wheel (N), ``W / (2 cos(contact angle))``.
    axle_load : float
        ``W`` (N).
    youngs_modulus, poisson : float
        Pa, 1.
    valid : bool
    reason : str
        Why there is no Hertz patch at ``y = 0`` (e.g. a two-point contact).
    pair : str
        The wheel and rail names.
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
    units: Mapping[str, str] = field(default_factory=lambda: {
        "f11": "N", "f22": "N", "f23": "N m", "a": "mm", "b": "mm", "p0": "MPa", "normal_load": "N",
        "axle_load": "N", "youngs_modulus": "Pa", "poisson": "1"})

    def statement(self) -> str:
        """One sentence for the assumptions of an analysis."""
        return (f"creep coefficients of the pair {self.pair} at y = 0 (Hertz and Kalker's linear "
                f"theory, axle load W = {self.axle_load:.6g} N, E = {self.youngs_modulus:g} Pa, "
                f"nu = {self.poisson:g}): f11 = {self.f11:.6g} N (f_T), f22 = {self.f22:.6g} N "
                f"(f_L) per wheel, patch a = {self.a:.4g} mm x b = {self.b:.4g} mm, normal load "
                f"{self.normal_load:.6g} N per wheel; " + NORMAL_LOAD_ASSUMPTION)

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
    return PairCreepCoefficients(
        f11=mean("f11"), f22=mean("f22"), f23=mean("f23"), a=mean("a"), b=mean("b"), p0=mean("p0"),
        normal_load=mean("normal_load"), axle_load=p.axle_load, youngs_modulus=p.youngs_modulus,
        poisson=p.poisson, valid=bool(row["patch_valid"]), reason=str(row["patch_reason"]), pair=name)


def with_pair_creep_coefficients(source, params, youngs_modulus: float | None = None,
                                 poisson: float | None = None):
    """``(source, coefficients)``: a wheel-rail pair's :class:`~dfhunt.geometry.ProfileSource`
    implying its own creep coefficients, and the :class:`PairCreepCoefficients` they come from.

    ``f_T = f11`` and ``f_L = f22`` at ``y = 0`` under the axle load ``params.W``, in the
    parameters' force unit (:meth:`PairCreepCoefficients.to_params`); the source's
    :meth:`~dfhunt.geometry.ProfileSource.vehicle` then applies them like ``r0`` and ``l`` (a
    value given explicitly is kept).  Raises ``ValueError`` when the centred contact has no
    Hertz patch (a two-point or conformal contact) or the source is not a pair.
    """
    if getattr(source, "contact", None) is None:
        raise ValueError(f"{getattr(source, 'text', source)!r} is not a wheel-rail pair: only a pair's "
                         "contact gives creep coefficients; use the preset's.")
    per = params.units.factor_to_si({"force": 1})  # N per force unit
    pc = pair_creep_coefficients(source.contact, float(params.W) * per, youngs_modulus, poisson)
    pc.to_params(params)  # refuses a centred contact without a Hertz patch, saying why
    return source.with_creep_coefficients({"f_T": pc.f11 / per, "f_L": pc.f22 / per},
                                          pc.statement()), pc

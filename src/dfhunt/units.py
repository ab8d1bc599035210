"""Unit systems.

The report works in US customary engineering units (ft, lbf, slug, s); EN 15302
works in mm.  Every parameter set and every result in dfhunt carries the unit
system it is expressed in, so that numbers never travel without their units.

A :class:`UnitSystem` names the base units of length, force, mass and time and
knows the factor that converts each to SI.  Derived quantities are described by
their *dimension*: a mapping from base dimension to exponent, e.g. a stiffness
is ``{"force": 1, "length": -1}``.
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Mapping

__all__ = ["UnitSystem", "US_CUSTOMARY", "SI", "MM_N_KG_S", "UNIT_SYSTEMS", "get_unit_system",
           "LENGTH_UNITS", "length_factor", "OTHER_UNITS", "quantity_factor"]

#: Base dimensions understood by :class:`UnitSystem`.
BASE_DIMENSIONS = ("mass", "force", "length", "time")

#: Length units known to dfhunt and their size in metres (exact by definition: the
#: international foot is 0.3048 m, the inch 0.0254 m).  The one table of length units:
#: profiles, tables and unit systems all convert through :func:`length_factor`.
LENGTH_UNITS = {"m": 1.0, "mm": 1e-3, "ft": 0.3048, "in": 0.0254}
#: The same, in alphabetical order: how the refusal of an unknown unit lists them.
_SORTED_LENGTH_UNITS = dict(sorted(LENGTH_UNITS.items()))


def length_factor(from_unit: str, to_unit: str = "m") -> float:
    """Factor converting a length in ``from_unit`` to ``to_unit`` (multiply by it).

    Parameters
    ----------
    from_unit, to_unit : str
        Keys of :data:`LENGTH_UNITS` (``'m'``, ``'mm'``, ``'ft'``, ``'in'``).

    Returns
    -------
    float
        ``size(from_unit) / size(to_unit)`` (1); exactly 1.0 for equal units.

    Raises
    ------
    ValueError
        For a unit not in :data:`LENGTH_UNITS`, naming it and listing the known ones.

    Examples
    --------
    >>> length_factor("ft", "mm")
    304.8
    >>> length_factor("in", "ft") == 1 / 12
    True
    """
    for unit in (from_unit, to_unit):
        if not isinstance(unit, str) or unit not in LENGTH_UNITS:
            from ._validation import check_choice  # numpy: loaded only to refuse a unit

            check_choice(unit, _SORTED_LENGTH_UNITS, "length unit", exact=True,
                         hint="(convert the data to one of them first)")
    if from_unit == to_unit:
        return 1.0
    return LENGTH_UNITS[from_unit] / LENGTH_UNITS[to_unit]


@dataclass(frozen=True)
class UnitSystem:
    """A coherent set of base units.

    Parameters
    ----------
    name : str
        Short identifier, e.g. ``"us-customary"``.
    length, force, mass, time : str
        Unit symbols of the base quantities.
    to_si : Mapping[str, float]
        Factor converting one base unit to the SI unit (m, N, kg, s).

    Examples
    --------
    >>> US_CUSTOMARY.unit({"force": 1, "length": -1})
    'lbf/ft'
    >>> round(US_CUSTOMARY.factor_to_si({"length": 1}), 4)
    0.3048
    """

    name: str
    length: str
    force: str
    mass: str
    time: str
    to_si: Mapping[str, float]

    def factor_to_si(self, dimension: Mapping[str, int]) -> float:
        """Factor that converts a quantity of ``dimension`` from this system to SI."""
        factor = 1.0
        for base, power in dimension.items():
            if base not in BASE_DIMENSIONS:
                raise ValueError(
                    f"unknown base dimension {base!r}; expected one of {BASE_DIMENSIONS}"
                )
            factor *= self.to_si[base] ** power
        return factor

    def unit(self, dimension: Mapping[str, int]) -> str:
        """Human-readable unit string of ``dimension`` in this system (``'1'`` if dimensionless)."""
        num, den = [], []
        for base in BASE_DIMENSIONS:
            power = dimension.get(base, 0)
            if power == 0:
                continue
            sym = getattr(self, base)
            target = num if power > 0 else den
            p = abs(power)
            target.append(sym if p == 1 else f"{sym}^{p}")
        if not num and not den:
            return "1"
        text = " ".join(num) if num else "1"
        if den:
            text += "/" + ("/".join(den))
        return text


US_CUSTOMARY = UnitSystem(
    name="us-customary",
    length="ft",
    force="lbf",
    mass="slug",
    time="s",
    to_si={"length": LENGTH_UNITS["ft"], "force": 4.4482216152605, "mass": 14.593902937206364, "time": 1.0},
)
"""The report's units: foot, pound-force, slug, second."""

SI = UnitSystem(
    name="si",
    length="m",
    force="N",
    mass="kg",
    time="s",
    to_si={"length": 1.0, "force": 1.0, "mass": 1.0, "time": 1.0},
)
"""SI units: metre, newton, kilogram, second."""

MM_N_KG_S = UnitSystem(
    name="mm",
    length="mm",
    force="N",
    mass="kg",
    time="s",
    to_si={"length": LENGTH_UNITS["mm"], "force": 1.0, "mass": 1.0, "time": 1.0},
)
"""EN 15302 geometry units: millimetre (force, mass and time in SI)."""

UNIT_SYSTEMS = {u.name: u for u in (US_CUSTOMARY, SI, MM_N_KG_S)}


def get_unit_system(name: str | UnitSystem) -> UnitSystem:
    """Return the unit system called ``name`` (or ``name`` itself if already one)."""
    if isinstance(name, UnitSystem):
        return name
    if name in UNIT_SYSTEMS:
        return UNIT_SYSTEMS[name]
    from ._validation import check_choice  # numpy: loaded only to refuse a name

    return check_choice(name, dict(sorted(UNIT_SYSTEMS.items())), "unit system", exact=True)


#: Units of time, force and mass a quantity may be given in (size in SI); lengths are
#: :data:`LENGTH_UNITS`.  ``rad`` is dimensionless.
OTHER_UNITS = {"s": ("time", 1.0), "min": ("time", 60.0), "h": ("time", 3600.0),
               "N": ("force", 1.0), "kN": ("force", 1e3), "lbf": ("force", 4.4482216152605),
               "kg": ("mass", 1.0), "t": ("mass", 1e3), "slug": ("mass", 14.593902937206364),
               "rad": (None, 1.0)}
#: Speed units written as one symbol (size in m/s): 1 km/h = 1/3.6 m/s.
SPEED_UNITS = {"km/h": 1 / 3.6}


def _parse_unit(text: str) -> tuple[dict, float]:
    """``(dimension, size in SI)`` of a unit such as ``'km/h'``, ``'N/m'``, ``'lbf ft/rad'``."""
    if text.strip() in SPEED_UNITS:
        return {"length": 1, "time": -1}, SPEED_UNITS[text.strip()]
    dim, size = {}, 1.0
    num, _, den = text.partition("/")
    for part, sign in ((num, 1), (den, -1)):
        for sym in part.replace("*", " ").split():
            base, _, power = sym.partition("^")
            p = sign * (int(power) if power else 1)
            if base in LENGTH_UNITS:
                kind, f = "length", length_factor(base, "m")
            elif base in OTHER_UNITS:
                kind, f = OTHER_UNITS[base]
            else:
                known = ", ".join(sorted(LENGTH_UNITS) + sorted(OTHER_UNITS) + sorted(SPEED_UNITS))
                raise ValueError(f"unknown unit {base!r} in {text!r}; known: {known}")
            size *= f ** p
            if kind is not None:
                dim[kind] = dim.get(kind, 0) + p
    return {k: v for k, v in dim.items() if v}, size


def quantity_factor(unit: str, dimension: Mapping[str, int], system: UnitSystem) -> float:
    """Factor converting a value in ``unit`` (e.g. ``'km/h'``) to ``system``'s unit of
    ``dimension`` (multiply by it).

    Raises
    ------
    ValueError
        For an unknown unit, or one of another dimension (naming the expected unit).

    Examples
    --------
    >>> from dfhunt.units import US_CUSTOMARY
    >>> round(quantity_factor("km/h", {"length": 1, "time": -1}, US_CUSTOMARY), 6)
    0.911344
    >>> quantity_factor("N/m", {"force": 1, "length": -1}, SI)
    1.0
    """
    dim, size = _parse_unit(unit)
    want = {k: v for k, v in dimension.items() if v}
    if dim != want:
        raise ValueError(f"unit {unit!r} is not a unit of {system.unit(want)}")
    return size / system.factor_to_si(want)

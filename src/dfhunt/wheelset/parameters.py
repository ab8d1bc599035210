"""Wheelset parameter sets and the report's presets.

A :class:`WheelsetParameters` is a frozen dataclass of the suspended-wheelset
model of the report (Garg, Section 2), tagged with the unit system its numbers
are expressed in.  The presets are

``garg-base``
    Section 6 base case (m = 90 slug, C = 360 lbf ft s^2, k_y = 5e4 lbf/ft,
    k_psi = 1e5 lbf ft/rad, f_L = f_T = 4e5 lbf, r0 = 1.5 ft, l = 2.5 ft), axle
    load W = 32.2 m and, as in the Appendix C program, a lateral track stiffness
    of 1e6 lbf/ft in series with the gravitational stiffness (errata item 7).
``law-brand``
    Appendix B (Law & Brand comparison): r0 = 1.75 ft, k_y = 1e4 lbf/ft,
    k_psi = 105992 lbf ft/rad, f_L = f_T = 3e6 lbf, rigid track (errata item 12).
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass
from typing import ClassVar, Mapping

from .._validation import check_choice, check_positive
from ..units import SI, US_CUSTOMARY, UnitSystem, get_unit_system

__all__ = ["WheelsetParameters", "PRESETS", "get_preset", "available_presets", "GRAVITY_FT_S2"]

#: Acceleration of gravity used by the report (ft/s^2): the axle load is W = 32.2 m.
GRAVITY_FT_S2 = 32.2


@dataclass(frozen=True)
class WheelsetParameters:
    """Parameters of the suspended wheelset (report Section 2).

    Parameters
    ----------
    m : float
        Wheelset mass (slug | kg).
    C : float
        Yaw moment of inertia about the vertical centroidal axis (lbf ft s^2 | kg m^2).
    k_y : float
        Lateral primary suspension stiffness (lbf/ft | N/m).
    k_psi : float
        Yaw primary suspension stiffness (lbf ft/rad | N m/rad).
    f_L : float
        Lateral creep coefficient (lbf | N).
    f_T : float
        Longitudinal (tangential) creep coefficient (lbf | N).
    r0 : float
        Centred rolling radius (ft | m).
    l : float
        Half gauge, half the distance between the contact points (ft | m).
    W : float
        Axle load used by the gravitational stiffness terms (lbf | N).
    k_track : float, default inf
        Lateral track stiffness in series with the gravitational stiffness
        (lbf/ft | N/m); ``inf`` means a rigid track (Appendix C uses 1e6 lbf/ft).
    units : UnitSystem, default US_CUSTOMARY
        The unit system all values are expressed in.
    name : str, default ""
        Label used in plots and outputs.

    Raises
    ------
    ValueError
        If any value is not finite and positive (``k_track`` may be ``inf``).

    Examples
    --------
    >>> p = WheelsetParameters.from_preset("garg-base")
    >>> p.m, p.units.mass
    (90.0, 'slug')
    >>> p.replace(k_y=2e4).k_y
    20000.0
    """

    m: float
    C: float
    k_y: float
    k_psi: float
    f_L: float
    f_T: float
    r0: float
    l: float
    W: float
    k_track: float = math.inf
    units: UnitSystem = US_CUSTOMARY
    name: str = ""

    #: Dimension of every physical field, used for unit conversion and labels.
    DIMENSIONS: ClassVar[Mapping[str, Mapping[str, int]]] = {
        "m": {"mass": 1},
        "C": {"mass": 1, "length": 2},
        "k_y": {"force": 1, "length": -1},
        "k_psi": {"force": 1, "length": 1},
        "f_L": {"force": 1},
        "f_T": {"force": 1},
        "r0": {"length": 1},
        "l": {"length": 1},
        "W": {"force": 1},
        "k_track": {"force": 1, "length": -1},
    }
    #: Long description of every physical field.
    DESCRIPTIONS: ClassVar[Mapping[str, str]] = {
        "m": "wheelset mass",
        "C": "wheelset yaw moment of inertia",
        "k_y": "lateral primary suspension stiffness",
        "k_psi": "yaw primary suspension stiffness",
        "f_L": "lateral creep coefficient",
        "f_T": "longitudinal creep coefficient",
        "r0": "centred rolling radius",
        "l": "half gauge",
        "W": "axle load",
        "k_track": "lateral track stiffness in series with the gravitational stiffness",
    }

    def __post_init__(self):
        object.__setattr__(self, "units", get_unit_system(self.units))
        for name in self.DIMENSIONS:
            unit = self.unit_of(name)
            value = check_positive(getattr(self, name), name, unit, allow_inf=(name == "k_track"))
            object.__setattr__(self, name, value)

    # -- construction ------------------------------------------------------
    @classmethod
    def from_preset(cls, name: str) -> "WheelsetParameters":
        """The preset called ``name`` (see :data:`PRESETS`)."""
        return get_preset(name)

    def replace(self, **changes) -> "WheelsetParameters":
        """A copy with some fields replaced (validated again).

        Raises ``ValueError`` naming an unknown parameter.
        """
        unknown = set(changes) - {f.name for f in dataclasses.fields(self)}
        if unknown:
            raise ValueError(
                f"unknown wheelset parameter(s) {sorted(unknown)}; "
                f"available: {list(self.DIMENSIONS)}"
            )
        return dataclasses.replace(self, **changes)

    # -- units -------------------------------------------------------------
    def unit_of(self, name: str) -> str:
        """Unit string of field ``name`` in this parameter set's unit system."""
        unit = self.units.unit(check_choice(name, self.DIMENSIONS, "wheelset parameter"))
        if name == "k_psi":
            unit += "/rad"
        return unit

    def units_mapping(self) -> dict[str, str]:
        """Mapping parameter name -> unit string."""
        return {name: self.unit_of(name) for name in self.DIMENSIONS}

    def to_units(self, units: str | UnitSystem) -> "WheelsetParameters":
        """The same physical wheelset expressed in another unit system."""
        target = get_unit_system(units)
        values = {}
        for name, dim in self.DIMENSIONS.items():
            factor = self.units.factor_to_si(dim) / target.factor_to_si(dim)
            values[name] = getattr(self, name) * factor
        return dataclasses.replace(self, units=target, **values)

    def to_si(self) -> "WheelsetParameters":
        """The same wheelset in SI units (m, N, kg, s)."""
        return self.to_units(SI)

    def to_dict(self) -> dict:
        """JSON-safe dictionary of values, with a ``units`` mapping (inf as the string 'inf')."""
        out = {}
        for name in self.DIMENSIONS:
            v = getattr(self, name)
            out[name] = "inf" if math.isinf(v) else v
        out["units"] = self.units_mapping()
        out["unit_system"] = self.units.name
        out["name"] = self.name
        return out

    # -- derived quantities --------------------------------------------------
    @property
    def length_unit(self) -> str:
        """Length unit of this parameter set."""
        return self.units.length


def _garg_base() -> WheelsetParameters:
    m = 90.0
    return WheelsetParameters(
        m=m, C=360.0, k_y=5e4, k_psi=1e5, f_L=4e5, f_T=4e5, r0=1.5, l=2.5,
        W=GRAVITY_FT_S2 * m, k_track=1e6, units=US_CUSTOMARY, name="garg-base",
    )


def _law_brand() -> WheelsetParameters:
    m = 90.0
    return WheelsetParameters(
        m=m, C=360.0, k_y=1e4, k_psi=105992.0, f_L=3e6, f_T=3e6, r0=1.75, l=2.5,
        W=GRAVITY_FT_S2 * m, k_track=math.inf, units=US_CUSTOMARY, name="law-brand",
    )


#: Built-in parameter presets (report Section 6 and Appendix B).
PRESETS = {"garg-base": _garg_base(), "law-brand": _law_brand()}


def available_presets() -> list[str]:
    """Names of the built-in parameter presets."""
    return sorted(PRESETS)


def get_preset(name: str) -> WheelsetParameters:
    """Return the preset ``name``; unknown names raise ``ValueError`` listing the available ones."""
    return check_choice(name, PRESETS, "preset")

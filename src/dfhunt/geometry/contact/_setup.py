"""The set-up of a wheelset on its track for the contact computation: gauge, flange-back
spacing, wheel radii, rail inclination, roll, knife edge — and the gauge point of a rail.

Used by :mod:`._search` (one wheel on its rail) and :mod:`._geometry`
(:func:`~dfhunt.geometry.contact.contact_geometry`).  All lengths in mm, angles in rad.
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass

import numpy as np

from ...results import input_repr
from ..._validation import check_finite, check_positive
from ..profiles import MEASURING_DISTANCE_MM, ProfileData

__all__ = ["ContactSetup", "EN15302_SETUP", "gauge_point", "LATERAL_REFERENCES",
           "ROLL_ITERATIONS", "ROLL_TOLERANCE", "ROLL_STEP"]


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
#: Largest length of a contact set-up (mm): a gauge or radius beyond 100 m is a unit slip.
MAX_SETUP_LENGTH_MM = 1e5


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

    __repr__ = input_repr
    _field_units = {"gauge": "mm", "gauge_depth": "mm", "flange_back_spacing": "mm",
                     "measuring_distance": "mm", "radius_right": "mm", "radius_left": "mm",
                     "rail_inclination": "rad", "knife_edge_position": "mm", "resolution": "mm",
                     "jump_threshold": "mm"}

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
            if getattr(self, name) > MAX_SETUP_LENGTH_MM:
                raise ValueError(f"`{name}` = {getattr(self, name):g} mm is not a wheelset dimension (at "
                                 f"most {MAX_SETUP_LENGTH_MM:g} mm); check the unit (mm).")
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

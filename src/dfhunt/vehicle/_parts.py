"""The parts a vehicle is assembled from: bodies, wheelsets and suspension elements.

Kinematics (linear, small motions; straight track).  A body has up to three degrees of
freedom about its centre of mass — lateral ``y``, yaw ``psi`` and roll ``phi`` — and a
wheelset two (``y``, ``psi``; its roll is held at 0).  A point of a body at longitudinal
position ``x`` (forward +) and height ``z`` (up +) above its centre of mass moves laterally by

    y + x psi - z phi,

a point at lateral arm ``s`` moves longitudinally by ``-s psi`` and vertically by ``s phi``
(``shared/vehicles/cooperrider-dytsi.md``: the primary lateral springs, at ``z = -h1``,
deflect by ``e_i = y_f + x_i psi_f + h1 phi_f - y_i``).  An element joins two bodies, or a body
and the fixed car body (``None``), and acts on the *relative* motion of its two ends.
All lengths, forces and masses are in the vehicle's unit system.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

from .._validation import check_finite, check_positive

__all__ = ["Body", "WheelsetPart", "LateralSpring", "YawSpring", "RollSpring", "Preload",
           "BODY_DOFS", "WHEELSET_DOFS"]

#: Degrees of freedom of a body, in the order they appear in the vehicle's coordinates.
BODY_DOFS = ("y", "psi", "phi")
#: Degrees of freedom of a wheelset (its roll is held at 0).
WHEELSET_DOFS = ("y", "psi")


def _name(value, what: str) -> str:
    if not isinstance(value, str) or not value or not value.replace("_", "").isalnum():
        raise ValueError(f"`{what}` must be a short alphanumeric name (e.g. 'f', '1'); got {value!r}.")
    return value


@dataclass(frozen=True)
class Body:
    """A rigid body of the vehicle (a bogie frame), moving laterally, in yaw and in roll.

    Parameters
    ----------
    name : str
        Short name, the suffix of its coordinates (``'f'``: ``y_f``, ``psi_f``, ``phi_f``).
    mass : float
        Mass (kg | slug).
    yaw_inertia, roll_inertia : float
        Moments of inertia about the vertical and longitudinal axes through the centre of
        mass (kg m^2 | slug ft^2 = lbf ft s^2).
    locked : tuple of str, default ()
        Coordinates held at 0 (any of ``'y', 'psi', 'phi'``): ``('phi',)`` locks the roll,
        all three hold the body still (it then acts as the fixed car body).
    """

    name: str
    mass: float
    yaw_inertia: float
    roll_inertia: float
    locked: tuple = ()

    def __post_init__(self):
        _name(self.name, "name")
        for f in ("mass", "yaw_inertia", "roll_inertia"):
            check_positive(getattr(self, f), f)
        bad = [d for d in self.locked if d not in BODY_DOFS]
        if bad:
            raise ValueError(f"`locked` takes coordinates among {BODY_DOFS}; got {bad[0]!r}.")
        object.__setattr__(self, "locked", tuple(self.locked))

    @property
    def dofs(self) -> tuple:
        """The free coordinates, in :data:`BODY_DOFS` order."""
        return tuple(d for d in BODY_DOFS if d not in self.locked)

    def inertia(self, dof: str) -> float:
        """Mass or moment of inertia that goes with coordinate ``dof``."""
        return {"y": self.mass, "psi": self.yaw_inertia, "phi": self.roll_inertia}[dof]


@dataclass(frozen=True)
class WheelsetPart:
    """A wheelset of the vehicle with its own creep coefficients and wheel-rail geometry.

    The creep and profile terms are those of the single wheelset (report Section 2):
    lateral creep ``2 f22 (y'/V - psi)``, longitudinal creep ``2 f11 l (l psi'/V + Delta_r/2 / r0)``
    and the profile's gravitational stiffnesses ``K_g`` (lateral) and ``K_a`` (yaw).

    Parameters
    ----------
    name : str
        Short name, the suffix of its coordinates and signals (``'1'``: ``y_1``, ``delta_r_half_1``).
    mass, yaw_inertia : float
        Mass (kg | slug) and yaw moment of inertia (kg m^2 | lbf ft s^2).
    f11, f22 : float
        Longitudinal and lateral creep coefficients per wheel (N | lbf) — the report's
        ``f_T`` and ``f_L``.
    r0, l : float
        Centred rolling radius and half the distance between the contact points (m | ft).
    load : float
        Vertical load on the wheelset ``W`` (N | lbf), used by the profile's gravitational
        stiffness terms.
    x : float, default 0
        Longitudinal position (m | ft) from the vehicle's reference point, forward +;
        used for the arms of elements and the rigid-bogie kinematic frequency.
    k_track : float, default inf
        Lateral track stiffness in series with the gravitational stiffness (N/m | lbf/ft).
    """

    name: str
    mass: float
    yaw_inertia: float
    f11: float
    f22: float
    r0: float
    l: float
    load: float
    x: float = 0.0
    k_track: float = math.inf

    def __post_init__(self):
        _name(self.name, "name")
        for f in ("mass", "yaw_inertia", "f11", "f22", "r0", "l", "load"):
            check_positive(getattr(self, f), f)
        check_finite(self.x, "x")
        check_positive(self.k_track, "k_track", allow_inf=True)

    @property
    def dofs(self) -> tuple:
        return WHEELSET_DOFS

    def inertia(self, dof: str) -> float:
        return {"y": self.mass, "psi": self.yaw_inertia}[dof]


def _check_element(element, what: str):
    if element.a is None and element.b is None:
        raise ValueError(f"a {what} needs at least one end on a body; both `a` and `b` are None.")
    if element.a is not None and element.a == element.b:
        raise ValueError(f"a {what} joins two different parts; got a = b = {element.a!r}.")
    check_finite(element.stiffness, "stiffness")
    check_finite(element.damping, "damping")
    if element.stiffness < 0 or element.damping < 0:
        raise ValueError(f"a {what}'s `stiffness` and `damping` must be >= 0; got "
                         f"{element.stiffness!r}, {element.damping!r}.")
    if not (isinstance(element.count, int) and element.count >= 1):
        raise ValueError(f"`count` must be a whole number >= 1; got {element.count!r}.")


@dataclass(frozen=True)
class LateralSpring:
    """``count`` lateral springs (and dampers) in parallel between two points.

    The deflection is ``lateral(a at at_a) - lateral(b at at_b)`` with
    ``lateral(x, z) = y + x psi - z phi`` (module docstring).

    Parameters
    ----------
    a, b : str or None
        Names of the parts at the two ends; ``None`` is the fixed car body.
    stiffness : float
        One spring (N/m | lbf/ft).
    damping : float, default 0
        One damper (N s/m | lbf s/ft).
    count : int, default 2
        Number of such elements (one per side: 2).
    at_a, at_b : (float, float), default (0, 0)
        ``(x, z)`` of the attachment in each part's frame (m | ft).
    """

    a: str | None
    b: str | None
    stiffness: float
    damping: float = 0.0
    count: int = 2
    at_a: tuple = (0.0, 0.0)
    at_b: tuple = (0.0, 0.0)

    def __post_init__(self):
        _check_element(self, "lateral spring")

    def gradient(self, end: str):
        """``{dof: coefficient}`` of the deflection in the coordinates of end ``'a'`` or ``'b'``."""
        x, z = self.at_a if end == "a" else self.at_b
        sign = 1.0 if end == "a" else -1.0
        return {"y": sign, "psi": sign * x, "phi": -sign * z}


@dataclass(frozen=True)
class _ArmSprings:
    """``count`` springs (and dampers) at lateral arms ``+-arm`` coupling one rotation of two
    parts (:class:`YawSpring`, :class:`RollSpring`)."""

    a: str | None
    b: str | None
    stiffness: float
    damping: float = 0.0
    count: int = 2
    arm: float = 1.0

    #: The rotation the springs couple, and how an error names the element.
    rotation = ""
    what = ""

    def __post_init__(self):
        _check_element(self, self.what)
        check_positive(self.arm, "arm")

    def gradient(self, end: str):
        """``{dof: coefficient}`` of one spring's deflection in the coordinates of end ``'a'``/``'b'``."""
        return {self.rotation: (1.0 if end == "a" else -1.0) * self.arm}


@dataclass(frozen=True)
class YawSpring(_ArmSprings):
    """``count`` longitudinal springs (and dampers) at lateral arms ``+-arm``: a yaw coupling.

    Each deflects by ``arm (psi_a - psi_b)``; together they give the yaw stiffness
    ``count stiffness arm^2`` (N m/rad | lbf ft/rad).  With ``arm=1`` and ``count=1`` the
    ``stiffness`` is itself a rotational stiffness (the single wheelset's ``k_psi``).

    Parameters
    ----------
    a, b : str or None
    stiffness : float
        One spring (N/m | lbf/ft).
    damping : float, default 0
        One damper (N s/m | lbf s/ft).
    count : int, default 2
    arm : float, default 1
        Lateral arm (m | ft).
    """

    rotation = "psi"
    what = "yaw spring"


@dataclass(frozen=True)
class RollSpring(_ArmSprings):
    """``count`` vertical springs (and dampers) at lateral arms ``+-arm``: a roll coupling.

    Each deflects by ``arm (phi_a - phi_b)`` (a wheelset's roll is 0): roll stiffness
    ``count stiffness arm^2``.  Parameters as :class:`YawSpring`.
    """

    rotation = "phi"
    what = "roll spring"


@dataclass(frozen=True)
class Preload:
    """A static vertical force on a body at a height above its centre of mass.

    When the body rolls by ``phi`` the force exerts the moment ``-force height phi``: a
    roll stiffness ``count force height`` (negative for an upward force above the centre
    of mass: the preloads of ``cooperrider-dytsi`` soften the frame roll).

    Parameters
    ----------
    body : str
    force : float
        One force, upward on the body + (N | lbf): a spring pushing the body up carries
        ``+P0``, a load resting on it ``-S0``.
    height : float
        Height of the point of application above the body's centre of mass (m | ft).
    count : int, default 1
    """

    body: str
    force: float
    height: float
    count: int = 1

    def __post_init__(self):
        _name(self.body, "body")
        check_finite(self.force, "force")
        check_finite(self.height, "height")
        if not (isinstance(self.count, int) and self.count >= 1):
            raise ValueError(f"`count` must be a whole number >= 1; got {self.count!r}.")

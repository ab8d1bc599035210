"""Is a profile in dfhunt's geometry frame?  Detection of the usual frame mistakes.

Every wheel and rail profile in :mod:`dfhunt.geometry` is expected in one frame
(:mod:`dfhunt.geometry.profiles`): ``y`` negative towards the track centre,
``z`` up, a wheel's origin on its measuring circle 70 mm outboard of the flange
back.  Measured files often come in another frame — the origin at the flange
back, the flange on the positive side, ``z`` pointing down — and the rigid
contact then runs on the wrong part of the wheel (on its flange, with rolling
radii 35 mm too large and ``Delta_r`` of the wrong sign) while every row looks
valid.  :func:`check_frame` looks at the shape of the points and says what is
wrong:

Wheels (a *flange* is an interior lowest point at least
:data:`FLANGE_MIN_HEIGHT_MM` below the highest point):

* the flange on the high-``y`` side of the data: the profile is mirrored
  (``Delta_r`` changes sign) — *problem*;
* ``y = 0`` outside the data, or the flange tip outside
  :data:`FLANGE_TIP_WINDOW_MM` (it lies about 15 mm outboard of the flange
  back, at ``y`` about -55 mm): the origin is not on the measuring circle —
  *problem*;
* ``|z(0)| >`` :data:`ORIGIN_HEIGHT_TOL_MM`: the rolling radii are offset by
  ``z(0)`` (``Delta_r`` is not affected) — *remark*;
* with a flange, the data's inboard end more than :data:`FLANGE_BACK_TOL_MM`
  from ``-70`` mm: the data stop short of the flange back, or the origin is
  offset a little — *remark*.

Rails: the highest point (top of rail) at an end of the data means ``z``
points down or the data are not a rail head — *problem*.

Problems make :func:`require_frame` raise (naming the way out,
:meth:`~dfhunt.geometry.profiles.ProfileData.normalized_wheel` or the CLI's
``--normalize-wheel``); remarks are recorded in the results' ``notes``.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from ..results import RecordResult
from .profiles import MEASURING_DISTANCE_MM, ProfileData

__all__ = ["FrameCheck", "check_frame", "require_frame", "frame_notes", "FLANGE_MIN_HEIGHT_MM",
           "FLANGE_TIP_WINDOW_MM", "ORIGIN_HEIGHT_TOL_MM", "FLANGE_BACK_TOL_MM"]

#: Depth (mm) of an interior lowest point below the highest point for it to count as a flange
#: (flanges are 28-36 mm high; a cone over 130 mm at 1:20 drops 6.5 mm, and at its end).
FLANGE_MIN_HEIGHT_MM = 15.0
#: Where the flange tip (lowest point) of a wheel in the dfhunt frame lies (mm): between 5 mm
#: inboard of the flange back (-75) and 40 mm outboard of it (-30); S1002 and R-UIC519-A: -55.
FLANGE_TIP_WINDOW_MM = (-MEASURING_DISTANCE_MM - 5.0, -MEASURING_DISTANCE_MM + 40.0)
#: |z(0)| (mm) above which the origin is remarked not to be on the measuring circle.
ORIGIN_HEIGHT_TOL_MM = 0.5
#: Distance (mm) of the data's inboard end from -70 mm above which it is remarked upon.
FLANGE_BACK_TOL_MM = 2.0
#: Share of the lateral extent at either end of the data counted as "at the end".
END_SHARE = 0.02

_FRAME = ("dfhunt's frame: y negative towards the track centre (flange inboard), z up, the "
          f"wheel's origin on the measuring circle {MEASURING_DISTANCE_MM:g} mm outboard of the "
          "flange back")


@dataclass(frozen=True, repr=False)
class FrameCheck(RecordResult):
    """What :func:`check_frame` found about a profile's frame.

    Attributes
    ----------
    kind, name : str
        Of the profile checked.
    problems : tuple of str
        Why the points cannot be in dfhunt's frame (empty: none found).
    remarks : tuple of str
        Milder observations (origin height, where the data end).
    extent : (float, float)
        Lateral extent of the profile's graph (mm).
    flange_y, flange_height : float
        Wheels: position (mm) and height above it of the highest point (mm) of
        the flange tip (the lowest point); NaN when no flange was found.
    origin_z : float
        ``z(0)`` (mm); NaN when ``y = 0`` is outside the data.
    top_y : float
        Rails: position (mm) of the highest point (top of rail); NaN for wheels.
    """

    no_plot_reason = "a frame check is a few findings about one profile; plot the profile itself"
    _field_units = {"extent": "mm", "flange_y": "mm", "flange_height": "mm", "origin_z": "mm",
                     "top_y": "mm"}

    kind: str
    name: str
    problems: tuple = field(default=())
    remarks: tuple = field(default=())
    extent: tuple = (math.nan, math.nan)
    flange_y: float = math.nan
    flange_height: float = math.nan
    origin_z: float = math.nan
    top_y: float = math.nan

    @property
    def ok(self) -> bool:
        """True when no problem was found (remarks allowed)."""
        return not self.problems

    def message(self) -> str:
        """One sentence: what is wrong (or that nothing is)."""
        if self.ok:
            return f"{self.kind} profile {self.name!r} is in {_FRAME}"
        return (f"{self.kind} profile {self.name!r} is not in {_FRAME}: " + "; ".join(self.problems))

    def to_dict(self) -> dict:
        """JSON-safe description (NaN as None)."""
        def f(v):
            return None if isinstance(v, float) and not math.isfinite(v) else v

        return {"kind": self.kind, "name": self.name, "ok": self.ok, "problems": list(self.problems),
                "remarks": list(self.remarks), "extent": [f(v) for v in self.extent],
                "flange_y": f(self.flange_y), "flange_height": f(self.flange_height),
                "origin_z": f(self.origin_z), "top_y": f(self.top_y),
                "units": {"extent": "mm", "flange_y": "mm", "flange_height": "mm",
                          "origin_z": "mm", "top_y": "mm"}}


def check_frame(profile: ProfileData) -> FrameCheck:
    """Check whether a wheel or rail profile is in dfhunt's frame (see the module docstring).

    Parameters
    ----------
    profile : ProfileData

    Returns
    -------
    FrameCheck
        ``ok`` False with the ``problems`` found, or True (``remarks`` may still be given).

    Examples
    --------
    >>> y = np.linspace(0, 130, 261)                      # origin at the flange back
    >>> z = np.where(y < 30, -28 + (y - 15) ** 2 / 8, 0.025 * (70 - y))
    >>> w = ProfileData(y, z, "wheel", "measured")
    >>> check_frame(w).ok, check_frame(w.normalized_wheel()).ok
    (False, True)
    >>> check_frame(w.normalized_wheel().mirrored()).problems[0][:38]
    'the flange (lowest point, z = -28 mm) '
    """
    if not isinstance(profile, ProfileData):
        raise ValueError(f"`profile` must be a ProfileData; got {type(profile).__name__}.")
    ys, zs = profile.graph()
    lo, hi = float(ys[0]), float(ys[-1])
    span = hi - lo
    near_end = END_SHARE * span
    origin_z = float(np.interp(0.0, ys, zs)) if lo <= 0.0 <= hi else math.nan
    problems, remarks = [], []
    common = dict(kind=profile.kind, name=profile.name, extent=(lo, hi), origin_z=origin_z)
    if profile.kind == "rail":
        j = int(np.argmax(zs))
        top = float(ys[j])
        if top - lo <= near_end or hi - top <= near_end:
            problems.append(
                f"its highest point (z = {zs[j]:.4g} mm) is at the end of the data (y = {top:.4g} mm), "
                "not on a rail head: z seems to point downwards (negate z) or the data are not a rail")
        return FrameCheck(problems=tuple(problems), remarks=tuple(remarks), top_y=top, **common)
    i = int(np.argmin(zs))
    tip, height = float(ys[i]), float(zs.max() - zs[i])
    flange = (tip - lo > near_end) and (hi - tip > near_end) and height >= FLANGE_MIN_HEIGHT_MM
    if flange and tip > 0.5 * (lo + hi):
        problems.append(
            f"the flange (lowest point, z = {zs[i]:.4g} mm) is on the high-y side of the data "
            f"(y = {tip:.4g} mm of [{lo:.4g}, {hi:.4g}] mm): the profile is mirrored, which "
            "reverses the sign of Delta_r")
    elif not lo < 0.0 < hi:
        where = (f"; the data start at the flange back, y = {lo:.4g} mm, so the measuring circle "
                 f"is near y = {lo + MEASURING_DISTANCE_MM:.4g} mm" if flange and lo >= 0 else "")
        problems.append(
            f"y = 0 lies outside the data [{lo:.4g}, {hi:.4g}] mm: the origin is not on the measuring "
            f"circle{where}")
    elif flange and not FLANGE_TIP_WINDOW_MM[0] <= tip <= FLANGE_TIP_WINDOW_MM[1]:
        problems.append(
            f"the flange tip is at y = {tip:.4g} mm, outside [{FLANGE_TIP_WINDOW_MM[0]:g}, "
            f"{FLANGE_TIP_WINDOW_MM[1]:g}] mm: the origin is not on the measuring circle "
            f"({MEASURING_DISTANCE_MM:g} mm outboard of the flange back)")
    if not problems:
        if abs(origin_z) > ORIGIN_HEIGHT_TOL_MM:
            remarks.append(
                f"wheel {profile.name!r}: z(0) = {origin_z:.4g} mm, so the rolling radii are offset by "
                f"{-origin_z:.4g} mm from the radius setting (Delta_r is not affected)")
        if flange and abs(lo + MEASURING_DISTANCE_MM) > FLANGE_BACK_TOL_MM:
            remarks.append(
                f"wheel {profile.name!r}: the data's inboard end is at y = {lo:.4g} mm, not at the "
                f"flange back (-{MEASURING_DISTANCE_MM:g} mm): the data stop short of the flange back, "
                "or the origin is offset from the measuring circle")
    return FrameCheck(problems=tuple(problems), remarks=tuple(remarks),
                      flange_y=tip if flange else math.nan,
                      flange_height=height if flange else math.nan, **common)


def require_frame(profile: ProfileData, *, how_to_fix: str | None = None) -> FrameCheck:
    """:func:`check_frame`, raising ``ValueError`` when a problem is found.

    Parameters
    ----------
    profile : ProfileData
    how_to_fix : str, optional
        The way out named in the error; default: ``normalized_wheel()`` for a
        wheel, negating ``z`` for a rail.

    Returns
    -------
    FrameCheck
        When the frame is fine (its remarks are for the caller's notes).
    """
    chk = check_frame(profile)
    if not chk.ok:
        fix = how_to_fix
        if fix is None:
            fix = ("move it into the frame with ProfileData.normalized_wheel() (CLI: --normalize-wheel)"
                   if profile.kind == "wheel" else "fix the file (z up, gauge face at negative y)")
        raise ValueError(f"{chk.message()}. {fix[0].upper() + fix[1:]}.")
    return chk


def frame_notes(profiles) -> tuple:
    """Check the frame of every distinct profile; raise on a problem, else return the notes.

    The notes are the checks' remarks and the record of any normalisation
    (:meth:`~dfhunt.geometry.profiles.ProfileData.normalized_wheel`) the
    profiles went through — what a result computed from them should carry.
    """
    notes, seen = [], set()
    for p in profiles:
        if p is None or id(p) in seen:
            continue
        seen.add(id(p))
        chk = require_frame(p)
        notes += [f"{p.kind} {p.name!r}: {n}" for n in p.notes if n.startswith("normalized_wheel:")]
        notes += list(chk.remarks)
    return tuple(dict.fromkeys(notes))

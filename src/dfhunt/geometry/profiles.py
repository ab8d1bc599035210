"""Wheel and rail profile point data: reading, validating, normalising.

Every profile in :mod:`dfhunt.geometry` is held in one documented frame, the
frame in which the EN 15302 reference profiles R-UIC519-A/B and S-UIC519-A
are published (established by reproducing the standard's reference
``Delta_r`` functions, see ``docs/geometry.md``):

* ``y`` lateral (mm), **negative towards the track centre** — the flange of a
  wheel and the gauge face of a rail lie at negative ``y``;
* ``z`` vertical (mm), **positive upwards**;
* a *wheel* profile has its origin on the measuring (nominal rolling) circle,
  which lies :data:`MEASURING_DISTANCE_MM` = 70 mm outboard of the flange back;
  the rolling radius at ``y`` is ``R(y) = r_nominal - z(y)``;
* a *rail* profile is given as installed: any rail inclination (cant, 1:40)
  is already in the coordinates (the contact set-up can add one).

Readers:

* :func:`read_profile` — dispatches on the suffix: SIMPACK ``.prw`` (wheel) /
  ``.prr`` (rail), or two-column text / CSV;
* :func:`read_simpack_profile` — SIMPACK profile files: the ``header`` block's
  ``type`` (0 rail, 1 wheel), the ``spline`` block's unit factor
  ``units.len.f`` (user length per metre), ``shift.y/z``, ``rotate``,
  ``bound.*``, ``mirror.y/z`` and ``inversion`` flags, applied in SIMPACK's
  documented order (shift, rotate, bounds, mirror, inversion); SIMPACK's
  ``z`` points downwards and is turned upwards here;
* :func:`read_xy_profile` — two columns ``y z`` (whitespace, comma or
  semicolon separated, ``#``/``!``/``%`` comments, an optional header line)
  in mm or m.

Validation: points must be finite, at least :data:`MIN_POINTS`, free of
consecutive duplicates (or dropped on request), and their lateral extent
must be plausible for the stated unit (a profile read in mm spanning less
than 1 mm was almost certainly in metres).
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from .._validation import check_finite
from ..units import length_factor

__all__ = [
    "ProfileData",
    "read_profile",
    "read_simpack_profile",
    "read_xy_profile",
    "profile_from_points",
    "MEASURING_DISTANCE_MM",
    "PROFILE_KINDS",
    "PROFILE_LENGTH_UNITS",
]

#: Distance (mm) of the measuring circle from the flange back (EN 13715).
MEASURING_DISTANCE_MM = 70.0
#: Accepted values of ``kind``.
PROFILE_KINDS = ("wheel", "rail")
#: Length units a point file may be in (converted to mm by dfhunt.units.length_factor).
PROFILE_LENGTH_UNITS = ("mm", "m")
#: Fewest points a profile may have.
MIN_POINTS = 4
#: Share of the lateral extent the graph z(y) must cover (else the points are out of order).
GRAPH_MIN_COVERAGE = 0.8
#: Plausible lateral extent of a wheel or rail profile (mm): outside, the unit is suspect.
PLAUSIBLE_EXTENT_MM = (5.0, 1000.0)

_SIMPACK_TYPES = {0: "rail", 1: "wheel"}


@dataclass(frozen=True)
class ProfileData:
    """Points of a wheel or rail profile in the dfhunt geometry frame (mm).

    Parameters
    ----------
    y, z : ndarray
        Lateral and vertical coordinates (mm), in point order; ``y`` negative
        towards the track centre, ``z`` upwards (see the module docstring).
    kind : {'wheel', 'rail'}
    name : str, default ''
    source : str, default ''
        Where the points came from (file path), for the record.
    notes : tuple of str, default ()
        What the reader did (unit conversion, flags applied, points dropped).

    Examples
    --------
    >>> p = profile_from_points([-20, -10, 0, 10, 20], [1.0, 0.5, 0, -0.5, -1.0], kind="wheel")
    >>> p.n_points, p.extent
    (5, (-20.0, 20.0))
    >>> round(float(p.height(5.0)), 12)
    -0.25
    """

    y: np.ndarray
    z: np.ndarray
    kind: str
    name: str = ""
    source: str = ""
    notes: tuple = field(default=())

    def __post_init__(self):
        y = np.array(self.y, dtype=float).ravel()
        z = np.array(self.z, dtype=float).ravel()
        if y.shape != z.shape:
            raise ValueError(f"`y` and `z` must have the same length; got {y.size} and {z.size}.")
        if y.size < MIN_POINTS:
            raise ValueError(
                f"a profile needs at least {MIN_POINTS} points; got {y.size}. Check the file "
                "holds its points (SIMPACK: between point.begin and point.end)."
            )
        bad = ~(np.isfinite(y) & np.isfinite(z))
        if np.any(bad):
            i = int(np.flatnonzero(bad)[0])
            raise ValueError(f"profile point {i} is not finite: ({y[i]}, {z[i]}); remove it.")
        if self.kind not in PROFILE_KINDS:
            raise ValueError(f"`kind` must be one of {PROFILE_KINDS}; got {self.kind!r}.")
        y.flags.writeable = False
        z.flags.writeable = False
        object.__setattr__(self, "y", y)
        object.__setattr__(self, "z", z)
        object.__setattr__(self, "notes", tuple(self.notes))

    # -- properties ------------------------------------------------------------
    @property
    def n_points(self) -> int:
        """Number of points."""
        return int(self.y.size)

    @property
    def extent(self) -> tuple[float, float]:
        """``(min y, max y)`` (mm)."""
        return float(self.y.min()), float(self.y.max())

    @property
    def length_unit(self) -> str:
        """Always ``'mm'``: profile data are held in millimetres."""
        return "mm"

    # -- the profile as a function z(y) -------------------------------------------
    def graph(self) -> tuple[np.ndarray, np.ndarray]:
        """The profile as a graph ``z(y)``: points sorted by increasing, strictly monotone ``y``.

        Vertical segments (repeated ``y``, e.g. the vertical sides of a rail
        head or a wheel's flange back) cannot be part of a graph; the longest
        run of points whose ``y`` changes strictly in one direction is kept,
        which always holds the running surface.  Points out of order raise:
        the run must hold half the points and cover :data:`GRAPH_MIN_COVERAGE`
        of the lateral extent.

        Returns
        -------
        y, z : ndarray (mm)
        """
        y, z = self.y, self.z
        dy = np.diff(y)
        direction = 1.0 if np.sum(dy > 0) >= np.sum(dy < 0) else -1.0
        good = np.r_[False, (dy * direction) > 0, False]  # step i -> i+1 keeps the direction
        edges = np.flatnonzero(np.diff(good.astype(np.int8)))
        starts, stops = edges[0::2], edges[1::2]  # runs of good steps [start, stop)
        if starts.size == 0:
            best_len, best_start = 0, 0
        else:
            j = int(np.argmax(stops - starts))
            best_len, best_start = int(stops[j] - starts[j]), int(starts[j])
        if best_len + 1 < MIN_POINTS:
            raise ValueError(
                f"profile {self.name!r} has no monotone run of at least {MIN_POINTS} points in y; "
                "it cannot be used as a graph z(y)."
            )
        span = float(y.max() - y.min())
        covered = abs(float(y[best_start + best_len] - y[best_start]))
        if covered < GRAPH_MIN_COVERAGE * span or best_len + 1 < 0.5 * y.size:
            raise ValueError(
                f"profile {self.name!r}: its points are not in order along the profile (the longest "
                f"run monotone in y has {best_len + 1} of {y.size} points and covers {covered:.3g} of "
                f"{span:.3g} mm); sort the points along "
                "the profile or fix the file."
            )
        sl = slice(best_start, best_start + best_len + 1)
        ys, zs = y[sl], z[sl]
        if direction < 0:
            ys, zs = ys[::-1], zs[::-1]
        return ys.copy(), zs.copy()

    def height(self, y):
        """Height ``z(y)`` (mm) of the graph, by a cubic spline through the points.

        Raises ``ValueError`` for ``y`` outside the graph's extent (no extrapolation).
        """
        ys, _ = self.graph()
        yq = np.asarray(y, dtype=float)
        if np.any((yq < ys[0]) | (yq > ys[-1])):
            raise ValueError(
                f"`y` outside the profile's extent [{ys[0]:g}, {ys[-1]:g}] mm; profiles are "
                "never extrapolated."
            )
        return self.spline()(yq)

    def spline(self):
        """Cubic (not-a-knot) spline ``z(y)`` through the graph points (scipy ``CubicSpline``)."""
        from scipy.interpolate import CubicSpline

        ys, zs = self.graph()
        return CubicSpline(ys, zs)

    # -- transformations ------------------------------------------------------------
    def mirrored(self) -> "ProfileData":
        """The profile mirrored in ``y`` (``y -> -y``)."""
        return self._replace(-self.y, self.z, "mirrored in y")

    def shifted(self, dy: float = 0.0, dz: float = 0.0) -> "ProfileData":
        """The profile translated by ``(dy, dz)`` (mm)."""
        dy = check_finite(dy, "dy", "mm")
        dz = check_finite(dz, "dz", "mm")
        return self._replace(self.y + dy, self.z + dz, f"shifted by ({dy:g}, {dz:g}) mm")

    def rotated(self, angle: float) -> "ProfileData":
        """The profile rotated counter-clockwise by ``angle`` (rad) about the origin.

        With ``y`` outwards and ``z`` up, a positive angle tilts a rail's top
        towards the track centre: ``rotated(math.atan(1/40))`` applies a 1:40 cant.
        """
        a = check_finite(angle, "angle", "rad")
        c, s = math.cos(a), math.sin(a)
        return self._replace(c * self.y - s * self.z, s * self.y + c * self.z,
                             f"rotated by {a:g} rad")

    def normalized_wheel(self, flange_back: float | None = None, *,
                         measuring_distance: float = MEASURING_DISTANCE_MM) -> "ProfileData":
        """A wheel profile moved into the standard frame: flange at negative ``y``,
        origin on the measuring circle, ``z(0) = 0``.

        Parameters
        ----------
        flange_back : float, optional
            Lateral position (mm, in the current coordinates) of the flange back.
            Default: the extreme point of the profile on the flange side.
        measuring_distance : float, default 70
            Distance of the measuring circle from the flange back (mm).

        Examples
        --------
        >>> y = np.linspace(0, 130, 131)              # flange back at y = 0, tread outboard
        >>> z = np.where(y < 30, -20 + (y - 15) ** 2 / 12, 0.05 * (70 - y))
        >>> w = profile_from_points(y, z, kind="wheel").normalized_wheel()
        >>> w.extent, round(float(w.height(0.0)), 12)
        ((-70.0, 60.0), 0.0)
        """
        if self.kind != "wheel":
            raise ValueError("normalized_wheel() applies to wheel profiles only.")
        p = self
        fb = None if flange_back is None else check_finite(flange_back, "flange_back", "mm")
        md = check_finite(measuring_distance, "measuring_distance", "mm")
        # flange side: where the profile reaches lowest (largest radius)
        i_low = int(np.argmin(p.z))
        mirrored = bool(p.y[i_low] > np.median(p.y))
        if mirrored:
            p = p.mirrored()
            fb = None if fb is None else -fb
        if fb is None:
            fb = float(p.y.min())
        p = p.shifted(-(fb + md), 0.0)
        z0 = float(p.height(0.0))
        p = p.shifted(0.0, -z0)
        fb_in = -fb if mirrored else fb
        summary = (f"normalized_wheel: {'mirrored in y (flange was on the positive side); ' if mirrored else ''}"
                   f"flange back at y = {fb_in:.6g} mm of the input moved to y = {-md:g} mm (origin on "
                   f"the measuring circle); z shifted by {-z0:.6g} mm so that z(0) = 0")
        return ProfileData(p.y, p.z, p.kind, p.name, p.source, p.notes + (summary,))

    def to_dict(self) -> dict:
        """JSON-safe description (points included)."""
        return {"kind": self.kind, "name": self.name, "source": self.source,
                "notes": list(self.notes), "y": self.y.tolist(), "z": self.z.tolist(),
                "units": {"y": "mm", "z": "mm"}}

    def _replace(self, y, z, note) -> "ProfileData":
        return ProfileData(y, z, self.kind, self.name, self.source, self.notes + (note,))


def profile_from_points(y, z, *, kind: str, unit: str = "mm", name: str = "",
                        duplicates: str = "raise", source: str = "",
                        notes: tuple = ()) -> ProfileData:
    """A :class:`ProfileData` from coordinate arrays, validated.

    Parameters
    ----------
    y, z : array_like
        Coordinates in ``unit``, already in the dfhunt frame (module docstring).
    kind : {'wheel', 'rail'}
    unit : {'mm', 'm'}, default 'mm'
    duplicates : {'raise', 'drop'}, default 'raise'
        What to do with consecutive identical points.

    Raises
    ------
    ValueError
        Unknown unit, duplicates (with ``duplicates='raise'``), an implausible
        extent for the unit, too few or non-finite points.
    """
    if unit not in PROFILE_LENGTH_UNITS:
        raise ValueError(f"`unit` must be one of {list(PROFILE_LENGTH_UNITS)}; got {unit!r}.")
    if duplicates not in ("raise", "drop"):
        raise ValueError(f"`duplicates` must be 'raise' or 'drop'; got {duplicates!r}.")
    f = length_factor(unit, "mm")
    y = np.asarray(y, dtype=float).ravel() * f
    z = np.asarray(z, dtype=float).ravel() * f
    notes = tuple(notes)
    if unit != "mm":
        notes += (f"converted from {unit} to mm",)
    if y.shape != z.shape:
        raise ValueError(f"`y` and `z` must have the same length; got {y.size} and {z.size}.")
    if y.size >= 2:
        dup = (np.diff(y) == 0) & (np.diff(z) == 0)
        if np.any(dup):
            i = int(np.flatnonzero(dup)[0]) + 1
            if duplicates == "raise":
                raise ValueError(
                    f"profile {name or source!r}: point {i} ({y[i]:g}, {z[i]:g}) mm repeats the "
                    f"previous one ({int(dup.sum())} duplicate(s)); pass duplicates='drop' "
                    "(CLI: --drop-duplicates) to remove them."
                )
            keep = np.r_[True, ~dup]
            notes += (f"dropped {int(dup.sum())} duplicate point(s)",)
            y, z = y[keep], z[keep]
    if y.size >= 1 and np.all(np.isfinite(y)):
        span = float(y.max() - y.min())
        lo, hi = PLAUSIBLE_EXTENT_MM
        if not lo <= span <= hi:
            hint = ("the data look like metres; pass unit='m'" if span < lo and unit == "mm"
                    else "check the unit")
            raise ValueError(
                f"profile {name or source!r}: lateral extent {span:g} mm is implausible for a "
                f"wheel or rail profile (expected {lo:g}..{hi:g} mm); {hint}."
            )
    return ProfileData(y, z, kind, name, source, notes)


# -- readers ---------------------------------------------------------------------
_NUM = r"[-+]?(?:\d+\.?\d*|\.\d+)(?:[eEdD][-+]?\d+)?"


def read_xy_profile(path, *, kind: str, unit: str = "mm", name: str | None = None,
                    duplicates: str = "raise", z_up: bool = True) -> ProfileData:
    """Read a two-column ``y z`` text or CSV file.

    Parameters
    ----------
    path : str or path-like
    kind : {'wheel', 'rail'}
    unit : {'mm', 'm'}, default 'mm'
    z_up : bool, default True
        Whether ``z`` in the file points upwards; ``False`` flips it.
    duplicates : {'raise', 'drop'}

    Lines starting with ``#``, ``!`` or ``%`` are comments; one non-numeric
    header line is skipped; separators may be whitespace, ``,`` or ``;``.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"profile file {str(path)!r} not found.")
    ys, zs = [], []
    header_seen = False
    for lineno, raw in enumerate(path.read_text(errors="replace").splitlines(), 1):
        line = raw.strip()
        if not line or line[0] in "#!%":
            continue
        parts = [p for p in re.split(r"[\s,;]+", line) if p]
        if len(parts) < 2 or not all(re.fullmatch(_NUM, p) for p in parts[:2]):
            if not header_seen and not ys:
                header_seen = True
                continue
            raise ValueError(
                f"{path}: line {lineno} is not two numbers 'y z': {raw.strip()[:60]!r}."
            )
        if len(parts) > 2:
            raise ValueError(f"{path}: line {lineno} has {len(parts)} columns; a profile file has exactly "
                             f"two, y and z: {raw.strip()[:60]!r}.")
        ys.append(float(parts[0].replace("D", "e").replace("d", "e")))
        zs.append(float(parts[1].replace("D", "e").replace("d", "e")))
    if len(ys) < MIN_POINTS:
        what = "no" if not ys else f"only {len(ys)}"
        raise ValueError(
            f"{path}: {what} point lines 'y z' found (a profile needs at least {MIN_POINTS}); "
            "is it a profile file? Plain text takes two numbers per line (y z, an optional first "
            "header line and lines starting with # ! or %), or use a SIMPACK .prw/.prr file.")
    z = np.asarray(zs, dtype=float)
    return profile_from_points(ys, z if z_up else -z, kind=kind, unit=unit,
                               name=name if name is not None else path.stem,
                               duplicates=duplicates, source=str(path))


def _parse_simpack(text: str):
    """Header settings and points of a SIMPACK profile file."""
    settings = {}
    points = []
    in_points = False
    block = ""
    for raw in text.splitlines():
        line = raw.split("!", 1)[0].strip()
        if not line:
            continue
        low = line.lower()
        if low.endswith(".begin") and "=" not in low and not low.startswith("point."):
            block = low[: -len(".begin")]
            continue
        if low.endswith(".end") and "=" not in low and not low.startswith("point."):
            block = ""
            continue
        if low.startswith("point.begin"):
            in_points = True
            continue
        if low.startswith("point.end"):
            in_points = False
            continue
        if in_points:
            parts = line.split()
            try:
                points.append((float(parts[0]), float(parts[1])))
            except (ValueError, IndexError):
                raise ValueError(f"SIMPACK point line is not 'y z': {raw.strip()[:60]!r}") from None
            continue
        if "=" in line:
            key, value = (s.strip() for s in line.split("=", 1))
            key = key.lower()
            if block == "header":
                key = "header." + key
            settings[key] = value.strip().strip("'\"")
    return settings, points


class _SimpackSettings:
    """The settings of a SIMPACK file read as numbers, each refusal naming the file and the key."""

    def __init__(self, path, settings: dict):
        self.path, self.settings = path, settings

    def num(self, key, default):
        v = self.settings.get(key)
        if v is None:
            return default
        try:
            x = float(v.replace("D", "e").replace("d", "e"))
        except ValueError:
            raise ValueError(f"{self.path}: setting {key} = {v!r} is not a number.") from None
        if not math.isfinite(x):
            raise ValueError(f"{self.path}: setting {key} = {v!r} is not a finite number.")
        return x

    def flag(self, key, default=0):
        """An integer setting (a type or an on/off flag): a finite whole number."""
        x = self.num(key, default)
        if x != int(x):
            raise ValueError(f"{self.path}: setting {key} = {self.settings[key]!r} must be a whole number "
                             "(0 off, 1 on).")
        return int(x)

    def kind(self, kind):
        """The profile's kind: the header's ``type``, else ``kind``, else the file's suffix."""
        path, ftype = self.path, self.settings.get("header.type")
        file_kind = None
        if ftype is not None:
            file_kind = _SIMPACK_TYPES.get(self.flag("header.type", -1))
            if file_kind is None:
                raise ValueError(f"{path}: header type = {ftype} is neither 0 (rail) nor 1 (wheel).")
        if kind is None:
            kind = {".prw": "wheel", ".prr": "rail"}.get(path.suffix.lower()) if file_kind is None else file_kind
            if kind is None:
                raise ValueError(f"{path}: cannot tell wheel from rail; pass kind='wheel' or 'rail'.")
        elif file_kind is not None and kind != file_kind:
            raise ValueError(f"{path}: header says {file_kind!r} but kind={kind!r} was requested.")
        return kind


def _simpack_processing(st: _SimpackSettings, y, z, ang_f: float):
    """``(y, z, notes)`` after SIMPACK's shift, rotate, bounds, mirrors and inversion, z turned up."""
    notes = []
    sy, sz = st.num("shift.y", 0.0), st.num("shift.z", 0.0)
    if sy or sz:
        with np.errstate(over="ignore", invalid="ignore"):  # checked below, with the unit factor
            y, z = y + sy, z + sz
        notes.append(f"shift ({sy:g}, {sz:g})")
    rot = st.num("rotate", 0.0) / ang_f
    if not math.isfinite(rot):
        raise ValueError(f"{st.path}: rotate = {st.settings['rotate']!r} with units.ang.f = {ang_f:g} is not "
                         "a finite angle.")
    if rot:
        c, s = math.cos(rot), math.sin(rot)
        with np.errstate(over="ignore", invalid="ignore"):  # checked below, with the unit factor
            y, z = c * y - s * z, s * y + c * z
        notes.append(f"rotate {rot:g} rad")
    for axis in ("y", "z"):
        lo, hi = st.num(f"bound.{axis}.min", 1.0), st.num(f"bound.{axis}.max", 0.0)
        if lo <= hi:
            arr = y if axis == "y" else z
            keep = (arr >= lo) & (arr <= hi)
            y, z = y[keep], z[keep]
            notes.append(f"bound {axis} in [{lo:g}, {hi:g}]")
    if st.flag("mirror.y"):
        y = -y
        notes.append("mirror.y")
    if st.flag("mirror.z"):
        z = -z
        notes.append("mirror.z")
    if st.flag("inversion"):
        y, z = y[::-1], z[::-1]
        notes.append("inversion")
    notes.append("z turned upwards")
    return y, -z, notes  # SIMPACK z points down


def read_simpack_profile(path, *, kind: str | None = None, name: str | None = None,
                         duplicates: str = "raise") -> ProfileData:
    """Read a SIMPACK ``.prw`` (wheel) or ``.prr`` (rail) profile file.

    The header's ``type`` gives the kind (0 rail, 1 wheel); ``units.len.f`` is
    the number of user length units per metre (1000 for mm).  The ``spline``
    block's processing settings are applied in SIMPACK's order: ``shift.y``,
    ``shift.z``; ``rotate`` (about x, angle unit ``units.ang.f`` per rad);
    ``bound.y/z.min/max`` (ignored when min > max, SIMPACK's "no bound");
    ``mirror.y``, ``mirror.z``; ``inversion`` (reverse point order).  Finally
    SIMPACK's downward ``z`` is turned upwards.  Each step taken is recorded in
    :attr:`ProfileData.notes`.
    """
    path = Path(path)
    if not path.is_file():
        raise ValueError(f"profile file {str(path)!r} not found.")
    settings, points = _parse_simpack(path.read_text(errors="replace"))
    if not points:
        raise ValueError(f"{path}: no points between point.begin and point.end; not a SIMPACK profile?")
    st = _SimpackSettings(path, settings)
    kind = st.kind(kind)
    pts = np.asarray(points, dtype=float)
    len_f = st.num("units.len.f", 1.0)
    ang_f = st.num("units.ang.f", 1.0)
    if not len_f > 0 or not ang_f > 0:
        raise ValueError(f"{path}: unit factors units.len.f / units.ang.f must be > 0.")
    y, z, notes = _simpack_processing(st, pts[:, 0].copy(), pts[:, 1].copy(), ang_f)
    with np.errstate(over="ignore", under="ignore", invalid="ignore"):
        unit_mm = length_factor("m", "mm") / len_f
        y_mm, z_mm = y * unit_mm, z * unit_mm
    if not (math.isfinite(unit_mm) and unit_mm > 0 and np.all(np.isfinite(y_mm)) and np.all(np.isfinite(z_mm))):
        raise ValueError(f"{path}: the points are not finite millimetres after shift, rotate and the "
                         f"unit factor units.len.f = {len_f:g} (user length units per metre: 1000 for "
                         "mm, 1 for m); check those settings.")
    notes.append(f"lengths x {unit_mm:g} to mm (units.len.f = {len_f:g})")
    return profile_from_points(y_mm, z_mm, kind=kind, unit="mm",
                               name=name if name is not None else path.stem,
                               duplicates=duplicates, source=str(path), notes=tuple(notes))


def read_profile(path, *, kind: str | None = None, unit: str = "mm", name: str | None = None,
                 duplicates: str = "raise") -> ProfileData:
    """Read a profile file: SIMPACK ``.prw``/``.prr`` or two-column text/CSV.

    Parameters
    ----------
    path : str or path-like
    kind : {'wheel', 'rail'}, optional
        Required for text files; for SIMPACK files taken from the header.
    unit : {'mm', 'm'}, default 'mm'
        Unit of text files (SIMPACK files carry their own factor).
    duplicates : {'raise', 'drop'}, default 'raise'
    """
    path = Path(path)
    if path.suffix.lower() in (".prw", ".prr", ".prf"):
        return read_simpack_profile(path, kind=kind, name=name, duplicates=duplicates)
    if kind is None:
        raise ValueError(f"{path}: pass kind='wheel' or kind='rail' for a text profile file.")
    return read_xy_profile(path, kind=kind, unit=unit, name=name, duplicates=duplicates)

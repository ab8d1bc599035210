"""A synthetic fleet: deterministic worn variants of the S1002 wheel, written as SIMPACK files.

Tests, notebooks and benchmarks need realistic wheel profiles by the hundred, made on the fly
from data the package ships.  Each synthetic wheel is the S1002 profile (in the frame of
:mod:`dfhunt.geometry.profiles`: ``y`` negative towards the flange, ``z`` up, origin on the
measuring circle 70 mm from the flange back, rolling radius ``R = r_nominal - z``) with two
kinds of wear applied to its points, in this order (``docs/fleet.md`` has the figures):

1. **Tread hollowing** of depth ``h`` (mm): material removed from the running band,
   ``z <- z + h B((y - c) / w)`` with the compact C2 bump ``B(u) = (1 - u^2)^3`` for
   ``|u| < 1`` (0 outside), centred at ``c`` near the nominal rolling circle, half-width
   ``w``.  A vertical displacement keeps the profile a graph ``z(y)`` for any ``h``.
2. **Flange thinning** of ``t`` (mm): material removed from the active flank, the flange
   back face staying where it is.  Points move laterally towards the flange back,
   ``y <- y - t F(y)``, with ``F = 1`` on the flange between the root fillet and the tip,
   rising from 0 to 1 across the root fillet (``FLANGE_ROOT_START`` to
   ``FLANGE_ROOT_START - FLANGE_ROOT_LENGTH``) and falling back to 0 across the back of the
   flange (from the tip over ``FLANGE_BACK_TAPER``), both by the smoothstep
   ``S(x) = 3x^2 - 2x^3``.  Every flank point at and below the flange-thickness
   measuring height (10 mm below the measuring circle) moves by exactly ``t``, so without
   hollowing the flange thickness ``Sd`` falls by exactly ``t`` (with hollowing the
   re-referencing of step 3 also moves the measuring height along the flank).  The root transition only stretches the
   profile; the back taper compresses it by ``1 - 1.5 t / FLANGE_BACK_TAPER``, which stays
   positive (a graph) for ``t < FLANGE_BACK_TAPER / 1.5`` (``MAX_FLANGE_THINNING``).
3. The worn profile is moved back into the frame: ``z(0) = 0`` (the measuring system
   re-references the radius on the measuring circle), so hollowing also raises the flange
   height by ``h B(-c / w)``.

The wear of profile ``i`` is drawn from ``numpy.random.default_rng(seed)``: one row of
``rng.uniform(size=(count, 4))`` per profile, scaled to :data:`WEAR_RANGES` (the order of the
columns is the order of :class:`WearParameters`' fields).  Profile ``i`` therefore depends
only on ``seed`` and ``i``: the first ``k`` profiles of a fleet of ``n`` are the fleet of
``k``.  This is a documented parametrisation for exercising the pipeline on realistic shapes,
not a wear model (it has no mileage, no material, no contact mechanics).
"""

from __future__ import annotations

import json
from dataclasses import asdict, dataclass, fields
from pathlib import Path

import numpy as np

from ...results import input_repr
from ..._validation import check_finite

__all__ = [
    "WearParameters", "WEAR_RANGES", "worn_s1002", "apply_wear", "draw_wear", "synthetic_fleet",
    "write_simpack_profile", "flange_thickness", "MANIFEST_NAME",
    "FLANGE_ROOT_START", "FLANGE_ROOT_LENGTH", "FLANGE_BACK_TAPER", "MAX_FLANGE_THINNING",
    "SD_HEIGHT",
]

#: Where the flange-thinning weight starts to rise, on the tread side of the root fillet (mm).
FLANGE_ROOT_START = -26.0
#: Length over which it rises from 0 to 1 (mm); the flank below ``z = -SD_HEIGHT`` lies beyond.
FLANGE_ROOT_LENGTH = 8.0
#: Length over which it falls back to 0 behind the flange tip, towards the flange back (mm).
FLANGE_BACK_TAPER = 12.0
#: Largest flange thinning that keeps the back of the flange a graph (mm), with a 10 % margin.
MAX_FLANGE_THINNING = 0.9 * FLANGE_BACK_TAPER / 1.5
#: Depth below the measuring circle at which the flange thickness Sd is measured (mm, EN 15313).
SD_HEIGHT = 10.0
#: Ranges ``(low, high)`` of the drawn wear parameters (mm), in field order.
WEAR_RANGES = {
    "hollow_depth": (0.0, 2.0),
    "hollow_centre": (-5.0, 5.0),
    "hollow_width": (25.0, 35.0),
    "flange_thinning": (0.0, 4.0),
}
#: Name of the JSON file :func:`synthetic_fleet` writes beside the profiles.
MANIFEST_NAME = "manifest.json"


@dataclass(frozen=True)
class WearParameters:
    """Wear of one synthetic wheel (mm); see the module docstring.

    Attributes
    ----------
    hollow_depth : float
        Depth ``h`` of the tread hollowing at its centre (mm), >= 0.
    hollow_centre : float
        Lateral position ``c`` of its centre (mm, wheel frame; 0 is the measuring circle).
    hollow_width : float
        Half-width ``w`` of the hollowed band (mm), > 0.
    flange_thinning : float
        Reduction ``t`` of the flange thickness (mm), ``0 <= t < MAX_FLANGE_THINNING``.
    """

    __repr__ = input_repr
    _field_units = {"hollow_depth": "mm", "hollow_centre": "mm", "hollow_width": "mm",
                     "flange_thinning": "mm"}

    hollow_depth: float = 0.0
    hollow_centre: float = 0.0
    hollow_width: float = 30.0
    flange_thinning: float = 0.0

    def __post_init__(self):
        for f in fields(self):
            object.__setattr__(self, f.name, check_finite(getattr(self, f.name), f.name, "mm"))
        if self.hollow_depth < 0:
            raise ValueError(f"`hollow_depth` must be >= 0 (mm); got {self.hollow_depth}. "
                             "Hollowing removes material.")
        if self.hollow_width <= 0:
            raise ValueError(f"`hollow_width` must be > 0 (mm); got {self.hollow_width}.")
        if not 0 <= self.flange_thinning < MAX_FLANGE_THINNING:
            raise ValueError(
                f"`flange_thinning` must be in [0, {MAX_FLANGE_THINNING:g}) mm; got "
                f"{self.flange_thinning}. Beyond it the back of the flange would fold over "
                "(see dfhunt.studies.worn_s1002)."
            )

    def to_dict(self) -> dict:
        """The parameters as a plain dict (mm)."""
        return asdict(self)


def _bump(u):
    """``(1 - u^2)^3`` on ``|u| < 1``, 0 outside: C2, compact support."""
    u = np.asarray(u, dtype=float)
    return np.where(np.abs(u) < 1.0, (1.0 - u * u) ** 3, 0.0)


def _smoothstep(x):
    """``3x^2 - 2x^3`` on [0, 1], 0 below, 1 above."""
    x = np.clip(np.asarray(x, dtype=float), 0.0, 1.0)
    return x * x * (3.0 - 2.0 * x)


def flange_weight(y, y_tip: float):
    """The flange-thinning weight ``F(y)`` of the module docstring (dimensionless)."""
    y = np.asarray(y, dtype=float)
    rise = _smoothstep((FLANGE_ROOT_START - y) / FLANGE_ROOT_LENGTH)
    fall = 1.0 - _smoothstep((y_tip - y) / FLANGE_BACK_TAPER)
    return np.where(y >= y_tip, rise, fall)


def apply_wear(base, wear: WearParameters, *, name: str | None = None):
    """Apply ``wear`` to a wheel profile in the standard frame (module docstring).

    Parameters
    ----------
    base : ProfileData
        A wheel profile with its flange at negative ``y`` and its origin on the measuring
        circle (e.g. S1002, :func:`worn_s1002` with no wear).
    wear : WearParameters
    name : str, optional
        Name of the result (default ``base.name + ' worn'``).

    Returns
    -------
    ProfileData
        The same number of points, in the same order.

    Examples
    --------
    >>> from dfhunt.geometry import profile_from_points
    >>> y = np.linspace(-70.0, 60.0, 1301)
    >>> z = 0.05 * y - np.where(y < -30, 0.02 * (y + 30) ** 2, 0.0)       # a flanged cone
    >>> new = profile_from_points(y, z, kind="wheel")
    >>> worn = apply_wear(new, WearParameters(hollow_depth=1.0, hollow_width=30.0))
    >>> round(float(worn.height(20.0) - new.height(20.0)), 9)       # B(20/30) - B(0) = (5/9)^3 - 1
    -0.828532236
    """
    from ...geometry.profiles import ProfileData

    if not isinstance(base, ProfileData) or base.kind != "wheel":
        raise ValueError("`base` must be a wheel ProfileData (dfhunt.geometry.read_profile(..., "
                         "kind='wheel')).")
    if not isinstance(wear, WearParameters):
        raise ValueError(f"`wear` must be a WearParameters; got {type(wear).__name__}.")
    y, z = np.array(base.y), np.array(base.z)
    z = z + wear.hollow_depth * _bump((y - wear.hollow_centre) / wear.hollow_width)
    y_tip = float(y[int(np.argmin(z))])
    y = y - wear.flange_thinning * flange_weight(y, y_tip)
    notes = base.notes + (f"synthetic wear: {json.dumps(wear.to_dict(), sort_keys=True)}",)
    worn = ProfileData(y, z, "wheel", name if name is not None else f"{base.name} worn",
                       base.source, notes)
    z0 = float(worn.height(0.0))
    return ProfileData(y, z - z0, "wheel", worn.name, worn.source,
                       notes + (f"z(0) re-referenced by {-z0:.6g} mm",))


def _base_s1002():
    """The S1002 wheel in the standard frame: the package's built-in profile ``s1002``."""
    from ...geometry.builtin import get_profile_data

    return get_profile_data("s1002")


def worn_s1002(wear: WearParameters | None = None, *, name: str | None = None):
    """The S1002 wheel with ``wear`` applied (:func:`apply_wear`); unworn without ``wear``."""
    base = _base_s1002()
    if wear is None:
        return base
    return apply_wear(base, wear, name=name)


def draw_wear(count: int, seed: int) -> list[WearParameters]:
    """The wear of profiles ``0 .. count-1`` of the fleet ``seed`` (module docstring).

    Examples
    --------
    >>> draw_wear(3, 7)[:2] == draw_wear(2, 7)          # a fleet's prefix is the smaller fleet
    True
    """
    count = _check_count(count)
    u = np.random.default_rng(_check_seed(seed)).uniform(size=(count, len(WEAR_RANGES)))
    lo = np.array([r[0] for r in WEAR_RANGES.values()])
    hi = np.array([r[1] for r in WEAR_RANGES.values()])
    vals = lo + (hi - lo) * u
    return [WearParameters(**dict(zip(WEAR_RANGES, map(float, row)))) for row in vals]


#: Most profiles one synthetic fleet holds (one ~23 kB file each: 23 GB of disk at the limit).
_MAX_COUNT = 1_000_000


def _check_count(count) -> int:
    if isinstance(count, bool) or not isinstance(count, (int, np.integer)) or count < 1:
        raise ValueError(f"`count` must be a positive integer; got {count!r}.")
    if count > _MAX_COUNT:
        raise ValueError(f"`count` {count} is more than {_MAX_COUNT:,} profiles (a ~23 kB file "
                         "each); write the fleet in parts with different seeds or prefixes.")
    return int(count)


def _check_seed(seed) -> int:
    if isinstance(seed, bool) or not isinstance(seed, (int, np.integer)) or seed < 0:
        raise ValueError(f"`seed` must be a non-negative integer; got {seed!r}.")
    return int(seed)


_PRW_HEADER = """\
! SIMPACK wheel profile written by dfhunt {version}
! {comment}
  header.begin
    version       =  1
    type          =  1                       ! 0=rail profile, 1=wheel profile
  header.end
  spline.begin
    comment        = '{comment}'
    mirror.y       =  0
    mirror.z       =  0
    inversion      =  0
    units.len.f    = +1.000000000000000e+03   ! lengths in mm
    units.ang.f    = +1.000000000000000e+00
    point.begin
"""
_PRW_FOOTER = """\
    point.end
  spline.end
"""


def write_simpack_profile(profile, path, *, comment: str = "", overwrite: bool = False) -> str:
    """Write a wheel or rail profile as a SIMPACK ``.prw``/``.prr`` file (mm).

    The points are written in the SIMPACK frame (``z`` downwards) with 17 significant
    digits, so :func:`dfhunt.geometry.read_profile` gives back exactly the same points.

    Parameters
    ----------
    profile : ProfileData
    path : str or path-like
    comment : str, optional
        One line, recorded in the header.
    overwrite : bool, default False
        Replace an existing file (otherwise ``FileExistsError``).

    Returns
    -------
    str
        The path written.
    """
    from ... import __version__
    from ...results import write_text_safely

    comment = " ".join(str(comment).replace("'", "").split())
    text = [_PRW_HEADER.format(version=__version__, comment=comment).replace(
        "type          =  1", f"type          =  {1 if profile.kind == 'wheel' else 0}")]
    text += [f"      {y!r:>24} {-z!r:>24}\n" for y, z in zip(profile.y.tolist(), profile.z.tolist())]
    text.append(_PRW_FOOTER)
    return write_text_safely(path, "".join(text), overwrite=overwrite)


def flange_thickness(profile, *, height: float = SD_HEIGHT) -> float:
    """Flange thickness ``Sd`` (mm): flank position ``height`` below the measuring circle, from
    the flange back at ``-MEASURING_DISTANCE_MM``.

    The flank point is where the graph ``z(y)`` between the flange tip and the measuring circle
    crosses ``z = -height`` (linear interpolation between the points).
    """
    from ...geometry.profiles import MEASURING_DISTANCE_MM

    ys, zs = profile.graph()
    i_tip = int(np.argmin(zs))
    yf, zf = ys[i_tip:], zs[i_tip:]
    yf, zf = yf[yf <= 0], zf[yf <= 0]
    k = np.flatnonzero((zf[:-1] <= -height) & (zf[1:] > -height))
    if k.size == 0:
        raise ValueError(f"profile {profile.name!r}: the flank does not reach {height:g} mm below "
                         "the measuring circle; no flange thickness.")
    j = int(k[0])
    y_cross = yf[j] + (-height - zf[j]) * (yf[j + 1] - yf[j]) / (zf[j + 1] - zf[j])
    return float(y_cross + MEASURING_DISTANCE_MM)


def synthetic_fleet(count: int, seed: int, out, *, prefix: str = "wheel",
                    overwrite: bool = False) -> list[str]:
    """Write ``count`` worn S1002 wheels (SIMPACK ``.prw``) and a manifest into ``out``.

    Parameters
    ----------
    count : int
        Number of profiles.
    seed : int
        Seed of ``numpy.random.default_rng``; the same ``(seed, i)`` always gives the same
        profile ``i`` (module docstring).
    out : str or path-like
        Directory, created if missing; it must not hold a fleet already unless ``overwrite``.
    prefix : str, default 'wheel'
        File names are ``{prefix}_{i:0Nd}.prw``.

    Returns
    -------
    list of str
        The paths written, in index order.  ``out/manifest.json`` records the seed, the
        generator's constants and every profile's :class:`WearParameters` (mm) with its
        flange thickness ``Sd`` (mm).
    """
    count = _check_count(count)
    seed = _check_seed(seed)
    from ... import __version__

    out = Path(out)
    if out.exists() and not out.is_dir():
        raise ValueError(f"`out` {str(out)!r} exists and is not a directory; choose a directory.")
    manifest = out / MANIFEST_NAME
    if manifest.exists() and not overwrite:
        raise FileExistsError(f"{str(manifest)!r} exists: {str(out)!r} already holds a synthetic "
                              "fleet; choose another directory or pass overwrite=True (CLI: --force).")
    from ..._files import check_output_parent, naming_path

    created = not out.exists()
    if created:  # the one rule of outputs: the directory is created, never its parents
        check_output_parent(out)
    wears = draw_wear(count, seed)
    base = _base_s1002()
    with naming_path(out, what="create the fleet directory"):
        out.mkdir(exist_ok=True)
    try:
        return _write_fleet(out, base, wears, seed, prefix, overwrite, manifest, __version__)
    except BaseException:
        if created:  # a fleet that was not written leaves nothing
            import shutil

            shutil.rmtree(out, ignore_errors=True)
        raise


def _write_fleet(out, base, wears, seed, prefix, overwrite, manifest, version) -> list[str]:
    count = len(wears)
    width = max(4, len(str(count - 1)))
    paths, records = [], []
    for i, wear in enumerate(wears):  # one file per profile: I/O, not a hot path
        name = f"{prefix}_{i:0{width}d}"
        worn = apply_wear(base, wear, name=name)
        path = out / f"{name}.prw"
        write_simpack_profile(worn, path, overwrite=overwrite,
                              comment=f"dfhunt synthetic worn S1002, seed {seed}, index {i}: "
                                      + ", ".join(f"{k}={v:.6g} mm" for k, v in wear.to_dict().items()))
        paths.append(str(path))
        records.append({"file": path.name, "index": i, **wear.to_dict(),
                        "flange_thickness": flange_thickness(worn)})
    doc = {
        "generator": "dfhunt.studies.synthetic_fleet", "dfhunt_version": version, "seed": seed,
        "count": count, "base": "S1002", "wear_ranges": WEAR_RANGES,
        "constants": {"FLANGE_ROOT_START": FLANGE_ROOT_START, "FLANGE_ROOT_LENGTH": FLANGE_ROOT_LENGTH,
                      "FLANGE_BACK_TAPER": FLANGE_BACK_TAPER, "SD_HEIGHT": SD_HEIGHT},
        "units": {k: "mm" for k in (*WEAR_RANGES, "flange_thickness")},
        "profiles": records,
    }
    from ...results import write_text_safely

    write_text_safely(manifest, json.dumps(doc, indent=1) + "\n", overwrite=overwrite)
    return paths

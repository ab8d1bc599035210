"""Profile sources: any way of naming a profile, turned into the profile and what it implies.

:func:`profile_source` is the one reader of every profile source dfhunt accepts — a built-in
polynomial name, ``cone:ALPHA``, ``poly:a0,a1,...``, a polynomial JSON file, a contact table
written by ``dfhunt contact``, a two-column ``Delta_r`` table, or a wheel-rail pair
``wheel=W,rail=R[,left-wheel=W][,left-rail=R][,normalize-wheel]`` — and :func:`pair_source`
the one computation of a wheel-rail pair, used by the command line (``--profile``,
``assess --wheel/--rail``), :func:`dfhunt.studies.assess_fleet` and Python alike, so that a
pair gives the same numbers from every route.

Both return a :class:`ProfileSource`: the profile in the length unit asked for **and** what the
source implies about the vehicle, with its assumptions stated:

* a wheel-rail pair implies ``r0`` (the mean wheel radius on the measuring circles of its
  contact set-up, 460 mm for the EN 15302 reference set-up) and ``l`` (half the distance
  between the measuring circles, 750 mm); its contact is rigid and roll-free unless the set-up
  says otherwise, tabulated on :data:`PAIR_Y_GRID_MM` (-12 .. 12 mm in 0.1 mm steps);
* a contact or ``Delta_r`` table and a polynomial imply neither: the vehicle's are kept, and
  :meth:`ProfileSource.vehicle` says so;
* creep coefficients: :attr:`ProfileSource.creep_coefficients` holds the ones a source implies
  (the Hertz/Kalker coefficients of a pair's contact:
  :func:`dfhunt.geometry.with_pair_creep_coefficients`), applied by
  :meth:`ProfileSource.vehicle` like ``r0`` and ``l`` (see :meth:`ProfileSource.with_creep_coefficients`).

Messages name what the caller wrote: Python arguments by default, command-line options when
the CLI passes its own :class:`SourceNames`.  Files are read defensively: binary content,
malformed or deeply nested JSON, wrong types and extra columns are refused naming the file
and the field.
"""

from __future__ import annotations

import dataclasses
import json
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Mapping

__all__ = [
    "ProfileSource", "SourceNames", "PYTHON_NAMES", "profile_source", "pair_source", "get_profile",
    "setup_radius_and_gauge", "load_checked_profile", "load_json_file", "restrict_validity",
    "PAIR_Y_GRID_MM", "PAIR_KEYS", "PAIR_FLAG", "PAIR_FORM", "MAX_JSON_DEPTH",
    "SOURCE_KINDS",
]

#: Lateral grid (mm) of a wheel-rail pair's rigid contact: ``(start, stop, step)``, stop included.
PAIR_Y_GRID_MM = (-12.0, 12.0, 0.1)
#: Keys of the pair form ``wheel=W,rail=R[,left-wheel=W][,left-rail=R][,normalize-wheel]``.
PAIR_KEYS = ("wheel", "rail", "left-wheel", "left-rail")
PAIR_FLAG = "normalize-wheel"
PAIR_FORM = "wheel=W,rail=R[,left-wheel=W][,left-rail=R][,normalize-wheel]"
#: Deepest nesting of a JSON input file (a profile is two levels deep; contact tables three).
MAX_JSON_DEPTH = 64
#: What a source can be (:attr:`ProfileSource.kind`).
SOURCE_KINDS = ("profile", "builtin", "cone", "poly", "json", "contact-table", "delta-r-table", "pair")
#: File suffixes that name a file (a missing one is "not found", not an unknown built-in name).
_FILE_SUFFIXES = (".json", ".csv", ".txt", ".dat", ".prw", ".prr")


@dataclass(frozen=True)
class SourceNames:
    """How messages name what the caller wrote: Python arguments, or the CLI's options.

    Attributes
    ----------
    source, max_amplitude : str
        The profile source and its validity limit (``'`source`'``, ``'--profile'``).
    unit : str
        How to give a file's length unit, ``{}`` standing for the unit (``"unit='{}'"``,
        ``'--profile-unit {}'``).
    normalize : str
        How to move a single wheel file into dfhunt's frame.
    set_value : str
        Where a vehicle parameter given explicitly came from (``'params'``, ``'--set'``).
    set_how : str
        How to give ``r0`` and ``l`` explicitly.
    """

    source: str = "`source`"
    max_amplitude: str = "`max_amplitude`"
    unit: str = "pass unit='{}'"
    normalize: str = "pass normalize=True to move it into the frame"
    set_value: str = "`params`"
    set_how: str = "pass params.replace(r0=..., l=...) to change them"

    def in_caller_words(self, message: str) -> str:
        """``message`` of a lower layer (Python advice) with its advice in the caller's words."""
        return message.replace("pass unit='m'", self.unit.format("m"))


#: The Python caller's names (the default of every function here).
PYTHON_NAMES = SourceNames()


@dataclass(frozen=True)
class ProfileSource:
    """A profile source, read: the profile and the vehicle quantities it implies.

    Attributes
    ----------
    text : str
        The source as given (a name, a spec string or a path), or the profile's name.
    kind : str
        One of :data:`SOURCE_KINDS`.
    profile : PolynomialProfile or TabulatedProfile
        The profile, in ``length_unit``.
    r0, l : float or None
        Centred rolling radius and half gauge the source implies (``length_unit``), or None
        when it implies none (then the vehicle's are kept).
    setup : ContactSetup or None
        The contact set-up of a wheel-rail pair (mm).
    contact : ContactGeometry or None
        The rigid contact of a wheel-rail pair (mm).
    creep_coefficients : mapping or None
        Vehicle parameters of the creep forces the source implies (``{'f_L': ..., 'f_T': ...}``
        in the vehicle's units), or None: the vehicle's are kept.
    assumptions : tuple of str
        What the reading assumed, one sentence each.
    """

    text: str
    kind: str
    profile: object
    r0: float | None = None
    l: float | None = None
    setup: object = None
    contact: object = None
    creep_coefficients: Mapping | None = None
    assumptions: tuple = ()
    setup_mm: Mapping = field(default_factory=dict)  # r0, l of the set-up in mm, for the sentences

    @property
    def length_unit(self) -> str:
        """Length unit of :attr:`profile`, :attr:`r0` and :attr:`l`."""
        return self.profile.length_unit

    def with_creep_coefficients(self, coefficients: Mapping, note: str) -> "ProfileSource":
        """This source implying ``coefficients`` (vehicle parameter -> value), ``note`` saying how
        they were obtained (the hook of a contact-mechanics computation of the pair)."""
        return dataclasses.replace(self, creep_coefficients=dict(coefficients),
                                   assumptions=self.assumptions + (note,))

    def vehicle(self, params, *, given=(), varied=(), names: SourceNames = PYTHON_NAMES):
        """``(params, said)``: ``params`` with what this source implies, and one sentence per value.

        ``r0``, ``l`` and the creep coefficients of the source replace the vehicle's unless named
        in ``given`` (set explicitly: kept, and said to be) or ``varied`` (a study's members:
        each member's value, shown in its row).  A source that implies no ``r0``/``l`` keeps the
        vehicle's; a table says so.
        """
        keep = set(given) | set(varied)
        implied = {"r0": self.r0, "l": self.l, **dict(self.creep_coefficients or {})}
        changes = {k: v for k, v in implied.items() if v is not None and k not in keep}
        said, unit = [], params.units.length
        if self.r0 is None and self.l is None:
            if self.kind in ("contact-table", "delta-r-table"):
                said.append(f"r0 and l are the preset's ({params.name or 'custom'}): a Delta_r or "
                            f"contact table does not give them; {names.set_how}")
            return (params.replace(**changes) if changes else params), said
        if "r0" in changes:
            said.append(f"r0 is the wheel radius on the measuring circle of the contact set-up "
                        f"({self.setup_mm['r0']:g} mm)")
        if "l" in changes:
            said.append(f"l is half the distance between the measuring circles ({self.setup_mm['l']:g} mm)")
        for k in ("r0", "l"):
            if k in given and k not in varied:
                said.append(f"{k} = {getattr(params, k):g} {unit} from {names.set_value} (the contact "
                            f"set-up's is {self.setup_mm[k]:g} mm)")
        return (params.replace(**changes) if changes else params), said

    def to_dict(self) -> dict:
        """JSON-safe record: the source, what it implies, the assumptions."""
        return {"source": self.text, "kind": self.kind, "profile": getattr(self.profile, "name", ""),
                "length_unit": self.length_unit, "r0": self.r0, "l": self.l,
                "setup": None if self.setup is None else self.setup.to_dict(),
                "creep_coefficients": None if self.creep_coefficients is None else dict(self.creep_coefficients),
                "assumptions": list(self.assumptions)}

    def __repr__(self) -> str:
        from .._repr_text import summary_repr  # wrapped at the width every result's repr keeps

        items = [f"{self.kind} {self.text!r}", f"profile={getattr(self.profile, 'name', '')!r}"]
        if self.r0 is not None:
            items += [f"r0={self.r0:.6g} {self.length_unit}", f"l={self.l:.6g} {self.length_unit}"]
        return summary_repr("ProfileSource", "", None, "", items, [])


def setup_radius_and_gauge(setup, length_unit: str) -> tuple[float, float]:
    """``(r0, l)`` of a contact set-up in ``length_unit``: the mean wheel radius on the measuring
    circles and half the distance between them (EN 15302's ``r0`` and ``e``)."""
    from ..units import length_factor

    f = length_factor("mm", length_unit)
    return 0.5 * (setup.radius_right + setup.radius_left) * f, 0.5 * setup.measuring_circle_spacing * f


# -- small readers ------------------------------------------------------------------------
def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _short(v) -> str:
    text = repr(v)
    return text if len(text) <= 60 else text[:57] + "..."


def _is_file(text: str) -> bool:
    """Whether ``text`` names an existing file; a name the system cannot even look up (too
    long, a NUL byte) names none."""
    try:
        return Path(text).is_file()
    except (OSError, ValueError):
        return False


def _json_depth_ok(text: str, limit: int) -> bool:
    """Whether brackets outside strings nest at most ``limit`` deep (scanned without recursion)."""
    import re

    stripped = re.sub(r'"(?:\\.|[^"\\])*"', '""', text)
    depth = 0
    for m in re.finditer(r"[\[\]{}]", stripped):
        depth += 1 if m.group() in "[{" else -1
        if depth > limit:
            return False
    return True


def load_json_file(path, option: str):
    """The JSON content of ``path`` for ``option``; malformed, binary or too deeply nested files refused."""
    path = Path(path)
    try:
        text = path.read_text(encoding="utf-8")
    except UnicodeDecodeError as exc:
        raise ValueError(f"{option}: {str(path)!r} is not UTF-8 text (byte {exc.start}); is it a "
                         "binary file?") from None
    if not _json_depth_ok(text, MAX_JSON_DEPTH):
        raise ValueError(f"{option}: {str(path)!r} nests JSON deeper than {MAX_JSON_DEPTH} levels; "
                         "a profile is an object of lists")
    try:
        return json.loads(text)
    except json.JSONDecodeError as exc:
        raise ValueError(f"{option}: {str(path)!r} is not valid JSON ({exc.msg} at line {exc.lineno})") from None
    except RecursionError:  # pragma: no cover - guarded by the depth scan above
        raise ValueError(f"{option}: {str(path)!r} nests JSON too deeply") from None


def _table_refusal(names: SourceNames) -> str:
    return (f"{names.max_amplitude} applies to polynomial profiles (cone:, poly:, a JSON polynomial "
            "or a built-in fit); a table or wheel-rail pair is valid on its own grid, which "
            f"{names.max_amplitude} cannot change: drop the "
            + ("option" if names.max_amplitude.startswith("--") else "argument"))


def restrict_validity(prof, lim: float, what: str, names: SourceNames = PYTHON_NAMES):
    """A polynomial profile valid for ``|y| <= lim`` (``max_amplitude``); never extended."""
    if lim == math.inf:
        return prof
    if not hasattr(prof, "validity"):
        raise ValueError(_table_refusal(names))
    if lim > prof.max_amplitude:
        raise ValueError(f"{names.max_amplitude} {lim:g} {prof.length_unit} lies beyond {what} "
                         f"(|y| <= {prof.max_amplitude:g} {prof.length_unit}); it can only restrict "
                         "a profile's validity, never extend it")
    lo, hi = prof.validity
    return dataclasses.replace(prof, validity=(max(lo, -lim), min(hi, lim)))


def _in_unit(prof, length_unit: str, what: str):
    """A tabulated profile (mm) in ``length_unit``, its name saying what it is."""
    name = f"{prof.name} ({what}"
    if prof.length_unit != length_unit:
        name += f"; {prof.length_unit} converted to {length_unit}"
        prof = prof.to_length_unit(length_unit)
    return dataclasses.replace(prof, name=name + ")")


def load_checked_profile(source, kind: str, option: str, normalize: bool = False, *,
                         how_to_fix: str = "pass normalize=True to move it into the frame",
                         unit: str = "mm", duplicates: str = "raise", names: SourceNames = PYTHON_NAMES):
    """A wheel or rail from a file or built-in name, refused if it is not in dfhunt's frame.

    A wheel is moved into the frame when ``normalize`` (recorded in its notes); otherwise a
    wheel or rail found in another frame (:func:`dfhunt.geometry.frame.check_frame`) raises
    ``ValueError`` naming ``option`` and ``how_to_fix``.  A two-column file whose numbers look
    like metres is refused with the advice in ``names``' words.
    """
    from .builtin import load_profile
    from .frame import check_frame

    try:
        p = load_profile(source, kind=kind, unit=unit, duplicates=duplicates)
    except ValueError as exc:
        raise ValueError(names.in_caller_words(str(exc))) from None
    if kind == "wheel" and normalize:
        return p.normalized_wheel()
    chk = check_frame(p)
    if not chk.ok:
        fix = (f"; {how_to_fix} (flange inboard, origin on the measuring circle 70 mm outboard of "
               "the flange back, z(0) = 0)") if kind == "wheel" else ""
        label = f"{option}{source}" if option.endswith("=") else f"{option} {source}"
        raise ValueError(f"{label}: {chk.message()}{fix}")
    return p


# -- wheel-rail pairs ---------------------------------------------------------------------
def _pair_grid(y):
    import numpy as np

    if y is not None:
        return np.asarray(y, dtype=float)
    lo, hi, step = PAIR_Y_GRID_MM
    return np.round(lo + step * np.arange(int(round((hi - lo) / step)) + 1), 10)


def pair_source(wheel, rail, *, left_wheel=None, left_rail=None, setup=None, y=None,
                length_unit: str = "ft", text: str | None = None) -> ProfileSource:
    """The rigid contact of a wheel-rail pair as a profile, with the ``r0`` and ``l`` it implies.

    Parameters
    ----------
    wheel, rail : ProfileData
        Right wheel and rail (mm, in dfhunt's frame; :func:`load_checked_profile` reads names
        and files).
    left_wheel, left_rail : ProfileData, optional
        Left profiles if different.
    setup : ContactSetup, optional
        Contact set-up (mm); default the EN 15302 reference set-up.
    y : array_like, optional
        Lateral displacements of the contact (mm); default :data:`PAIR_Y_GRID_MM`.
    length_unit : str, default 'ft'
        Length unit of the profile and of ``r0``, ``l`` (the vehicle's).
    text : str, optional
        The source as given, for the record.

    Returns
    -------
    ProfileSource
        ``kind='pair'``; ``r0``, ``l`` from the set-up (:func:`setup_radius_and_gauge`); the
        contact table's profile has its gravitational terms from the contact angles.
    """
    from .contact import contact_geometry
    from .contact._setup import EN15302_SETUP

    setup = EN15302_SETUP if setup is None else setup
    g = contact_geometry(wheel, rail, _pair_grid(y), left_wheel=left_wheel, left_rail=left_rail,
                         setup=setup)
    names = g.wheel_right + (f"/{g.wheel_left}" if left_wheel is not None else "")
    names += " on " + g.rail_right + (f"/{g.rail_left}" if left_rail is not None else "")
    which = "EN 15302 set-up" if setup == EN15302_SETUP else "contact set-up"
    lo, hi = g.valid_range()
    said = (f"rigid contact of {names} ({which}: gauge {g.setup.gauge:g} mm, flange backs "
            f"{g.setup.flange_back_spacing:g} mm apart, wheel radius {g.setup.radius_right:g} mm, rail "
            f"inclination {g.setup.rail_inclination:g} rad, roll {'on' if g.setup.roll else 'off'}) on "
            f"y = {g.y[0]:g} .. {g.y[-1]:g} mm, valid rows {lo:g} .. {hi:g} mm")
    prof = g.to_profile(name=names)
    prof = _in_unit(dataclasses.replace(prof, notes=prof.notes + (said,)), length_unit,
                    f"rigid contact, {which}")
    r0, l = setup_radius_and_gauge(setup, length_unit)
    mm = dict(zip(("r0", "l"), setup_radius_and_gauge(setup, "mm")))
    # The hook of a pair's creep coefficients (Hertz/Kalker from the contact's curvatures): return
    # source.with_creep_coefficients({"f_L": ..., "f_T": ...}, note) here; vehicle() applies them.
    return ProfileSource(names if text is None else text, "pair", prof, r0, l, setup, g,
                         assumptions=(said, f"r0 = {mm['r0']:g} mm (the wheel radius on the measuring "
                                      f"circle) and l = {mm['l']:g} mm (half the distance between the "
                                      "measuring circles) of the contact set-up"),
                         setup_mm=mm)


def _pair_spec(text: str, names: SourceNames) -> tuple[dict, bool]:
    """``({key: value}, normalize)`` of ``wheel=W,rail=R[,...]``, keys checked."""
    spec, normalize, label = {}, False, f"{names.source} {text!r}"
    for item in (t.strip() for t in text.split(",")):
        if not item:
            continue
        if item == PAIR_FLAG:
            normalize = True
            continue
        if "=" not in item:
            raise ValueError(f"{label}: {item!r} is not KEY=VALUE; a wheel-rail pair is {PAIR_FORM}")
        key, value = (t.strip() for t in item.split("=", 1))
        key = key.replace("_", "-")
        if key not in PAIR_KEYS:
            raise ValueError(f"{label}: unknown key {key!r}; a wheel-rail pair is {PAIR_FORM}")
        if key in spec:
            raise ValueError(f"{label}: {key}= given twice")
        spec[key] = value
    if "wheel" not in spec or "rail" not in spec:
        raise ValueError(f"{label}: a wheel-rail pair needs wheel= and rail=; it is {PAIR_FORM}")
    return spec, normalize


def _pair_from_text(text: str, length_unit: str, unit: str, names: SourceNames) -> ProfileSource:
    spec, normalize = _pair_spec(text, names)
    hint = f"add ',{PAIR_FLAG}' to {names.source} to move it into the frame"
    kw = {"unit": unit, "names": names}
    got = {k: load_checked_profile(spec[k], "wheel", f"{names.source} {k}=", normalize, how_to_fix=hint, **kw)
           for k in ("wheel", "left-wheel") if k in spec}
    got.update({k: load_checked_profile(spec[k], "rail", f"{names.source} {k}=", **kw)
                for k in ("rail", "left-rail") if k in spec})
    return pair_source(got["wheel"], got["rail"], left_wheel=got.get("left-wheel"),
                       left_rail=got.get("left-rail"), length_unit=length_unit, text=text)


# -- polynomials --------------------------------------------------------------------------
def _number(text: str, what: str) -> float:
    """A float from ``text`` (``inf`` allowed, NaN refused), the error naming ``what``."""
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{what}: {text!r} is not a number") from None
    if math.isnan(v):
        raise ValueError(f"{what}: NaN is not allowed")
    return v


def _poly_coefficients(text: str, names: SourceNames) -> tuple:
    fields = text[5:].split(",")
    empty = [f"a{i}" for i, c in enumerate(fields) if not c.strip()]
    if empty:
        raise ValueError(f"{names.source} {_short(text)}: empty coefficient {', '.join(empty)}; give "
                         "every coefficient a0,a1,... (0 for a missing power)")
    coeffs = [_number(c.strip(), f"{names.source} poly:") for c in fields]
    if len(coeffs) < 2:
        raise ValueError(f"{names.source} poly: needs at least a0,a1")
    if not all(math.isfinite(c) for c in coeffs):
        raise ValueError(f"{names.source} poly: coefficients must be finite")
    return tuple(coeffs)


def _json_polynomial(path: Path, text: str, data, length_unit: str, lim: float, names: SourceNames):
    """A :class:`PolynomialProfile` from a JSON object ``{'coefficients': [...], ...}``."""
    from ..units import LENGTH_UNITS
    from ..wheelset.profile import PolynomialProfile

    label = f"{names.source} {text!r}"
    coeffs = data["coefficients"]
    if not isinstance(coeffs, list) or not all(_is_number(c) for c in coeffs):
        raise ValueError(f"{label}: 'coefficients' must be a list of numbers a0, a1, ...; got {_short(coeffs)}")
    validity = data.get("validity")
    if validity is None:
        validity = [-math.inf, math.inf]
    if (not isinstance(validity, list) or len(validity) != 2
            or not all(v is None or _is_number(v) for v in validity)):
        raise ValueError(f"{label}: 'validity' must be a list [lo, hi] of two numbers (null for "
                         f"unlimited); got {_short(validity)}")
    validity = [(-math.inf if i == 0 else math.inf) if v is None else v for i, v in enumerate(validity)]
    unit = data.get("length_unit", length_unit)
    if not isinstance(unit, str) or unit not in LENGTH_UNITS:
        raise ValueError(f"{label}: 'length_unit' must be one of {', '.join(LENGTH_UNITS)}; got {_short(unit)}")
    name = data.get("name", path.stem)
    if not isinstance(name, str):
        raise ValueError(f"{label}: 'name' must be a string; got {_short(name)}")
    prof = PolynomialProfile(tuple(coeffs), tuple(validity), unit, name)
    prof = prof.to_length_unit(length_unit) if unit != length_unit else prof
    return restrict_validity(prof, lim, f"the validity {validity} of {text!r}", names)


# -- files --------------------------------------------------------------------------------
def _file_source(path: Path, text: str, length_unit: str, lim: float, unit: str,
                 names: SourceNames) -> ProfileSource:
    """A profile from a file: polynomial JSON, contact table (CSV/JSON) or Delta_r table."""
    from .delta_r import NotADeltaRTable
    from .tabulated import read_tabulated_profile

    pair_hint = (f"a single wheel or rail profile is not a wheel-rail pair: give both, "
                 f"{names.source} wheel=FILE,rail=FILE")
    suffix = path.suffix.lower()
    if suffix in (".prw", ".prr", ".prf"):
        raise ValueError(f"{names.source} {text!r}: {pair_hint}")
    if suffix == ".json":
        data = load_json_file(path, names.source)
        if isinstance(data, dict) and isinstance(data.get("columns"), dict):
            if lim != math.inf:
                raise ValueError(_table_refusal(names))
            return ProfileSource(text, "contact-table",
                                 _in_unit(read_tabulated_profile(path), length_unit, "contact table"))
        if not isinstance(data, dict) or "coefficients" not in data:
            raise ValueError(f"{names.source}: {text!r} must hold an object with 'coefficients' (a "
                             "polynomial profile) or be the JSON written by dfhunt contact --format json")
        return ProfileSource(text, "json", _json_polynomial(path, text, data, length_unit, lim, names))
    if lim != math.inf:
        raise ValueError(_table_refusal(names))
    try:
        prof = read_tabulated_profile(path, unit=unit)
    except NotADeltaRTable as exc:
        raise ValueError(f"{names.source} {text!r}: not a contact or Delta_r table: {exc.looks_like}; "
                         f"{pair_hint}") from None
    except ValueError as exc:  # e.g. a Delta_r table in metres read as mm: advice in the caller's words
        raise ValueError(names.in_caller_words(str(exc))) from None
    if prof.gravity == "contact-angles":
        return ProfileSource(text, "contact-table", _in_unit(prof, length_unit, "contact table"))
    return ProfileSource(text, "delta-r-table", _in_unit(prof, length_unit, "Delta_r table, gravity 'delta-r-only'"),
                         assumptions=(prof.gravity_note,))


def _builtin_source(text: str, length_unit: str, lim: float, names: SourceNames) -> ProfileSource:
    from .._validation import check_choice
    from ..wheelset.profile import BUILTIN_PROFILES
    from .builtin import PROFILE_DATA

    if text in PROFILE_DATA:
        kind = PROFILE_DATA[text].kind
        other = "rail=uic60" if kind == "wheel" else "wheel=s1002"
        pair = f"wheel={text},{other}" if kind == "wheel" else f"{other},rail={text}"
        raise ValueError(f"{names.source} {text!r} is a built-in {kind} profile, not a wheel-rail pair: "
                         f"give both, e.g. {names.source} {pair}")
    parts = text.split("/")
    if len(parts) == 2 and all(p in PROFILE_DATA for p in parts):
        raise ValueError(f"{names.source} {text!r}: write a wheel-rail pair as {names.source} "
                         f"wheel={parts[0]},rail={parts[1]}")
    prof = check_choice(text, BUILTIN_PROFILES, "profile",
                        hint="(built-in polynomial profiles; or cone:ALPHA, poly:a0,a1,..., a file, or a "
                             "real wheel-rail pair wheel=NAME,rail=NAME)")
    if prof.length_unit != length_unit:
        prof = prof.to_length_unit(length_unit)
    prof = restrict_validity(prof, lim, f"the validity interval of the built-in profile {text!r}", names)
    return ProfileSource(text, "builtin", prof)


def _validity_limit(max_amplitude, names: SourceNames) -> float:
    lim = math.inf if max_amplitude is None else _number(str(max_amplitude), names.max_amplitude)
    if not lim > 0:
        raise ValueError(f"{names.max_amplitude} must be > 0; got {lim}")
    return lim


def profile_source(source, length_unit: str = "ft", *, max_amplitude=None, unit: str = "mm",
                   names: SourceNames = PYTHON_NAMES) -> ProfileSource:
    """Read any profile source into a profile and what it implies (module docstring).

    Parameters
    ----------
    source : str, path-like or profile
        A built-in polynomial name (:func:`dfhunt.wheelset.available_profiles`), ``cone:ALPHA``,
        ``poly:a0,a1,...`` (coefficients in ``length_unit``, none empty), a file (polynomial JSON
        ``{'coefficients': [...], 'validity': [lo, hi], 'length_unit': 'ft'}``; a contact table
        written by ``dfhunt contact``, CSV or JSON; a two-column ``Delta_r`` table), a wheel-rail
        pair :data:`PAIR_FORM` (files or built-in names, see
        :func:`~dfhunt.geometry.available_profile_data`) — an existing file wins over any other
        reading — or a profile object (returned as it is, implying nothing).
    length_unit : str, default 'ft'
        Length unit of the profile returned (the vehicle's; tables and pairs in mm are converted).
    max_amplitude : float, optional
        Validity limit ``|y| <= max_amplitude`` (``length_unit``) of a cone, polynomial or
        built-in profile (it can only restrict a validity); tables and pairs refuse it.
    unit : {'mm', 'm'}, default 'mm'
        Length unit of the data in the files: two-column wheel and rail profiles of a pair and
        ``Delta_r`` tables.
    names : SourceNames, optional
        How messages name the arguments (the CLI passes its options).

    Returns
    -------
    ProfileSource

    Raises
    ------
    ValueError
        A malformed spec (an empty ``poly:`` coefficient included), a missing or malformed
        file, a single wheel or rail, an unknown name; a ``Delta_r`` table spanning less than
        1 mm in ``y`` when read in mm (metres, most likely).
    """
    if not isinstance(source, (str, Path)):
        if not hasattr(source, "max_amplitude"):
            raise ValueError(f"{names.source} must be a profile source string, a path or a profile; "
                             f"got {type(source).__name__}")
        return ProfileSource(getattr(source, "name", ""), "profile", source)
    text = str(source)
    lim = _validity_limit(max_amplitude, names)
    is_file = _is_file(text)
    if text.startswith("cone:") and not is_file:
        from ..wheelset.profile import PolynomialProfile

        alpha = _number(text[5:], f"{names.source} cone:ALPHA")
        return ProfileSource(text, "cone", PolynomialProfile.cone(alpha, max_amplitude=lim,
                                                                  length_unit=length_unit, name=text))
    if text.startswith("poly:") and not is_file:
        from ..wheelset.profile import PolynomialProfile

        prof = PolynomialProfile(_poly_coefficients(text, names), (-lim, lim), length_unit, text)
        return ProfileSource(text, "poly", prof)
    if is_file:
        return _file_source(Path(text), text, length_unit, lim, unit, names)
    if "=" in text:
        if lim != math.inf:
            raise ValueError(_table_refusal(names))
        return _pair_from_text(text, length_unit, unit, names)
    if Path(text).suffix.lower() in _FILE_SUFFIXES:
        raise ValueError(f"{names.source}: file {text!r} not found")
    return _builtin_source(text, length_unit, lim, names)


def get_profile(source, length_unit: str = "ft", *, max_amplitude=None, unit: str = "mm"):
    """The profile of any profile source (:func:`profile_source`'s ``.profile``).

    ``get_profile("garg-conical-new")``, ``get_profile("cone:0.05")`` and
    ``get_profile("wheel=s1002,rail=uic60")`` all work; for a wheel-rail pair, the ``r0`` and
    ``l`` it implies are in :func:`profile_source`'s result (``.vehicle(params)``).

    >>> get_profile("cone:0.05").coefficients
    (0.0, 0.05)
    """
    return profile_source(source, length_unit, max_amplitude=max_amplitude, unit=unit).profile

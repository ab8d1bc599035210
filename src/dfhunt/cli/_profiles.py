"""``--profile``: every profile source the wheelset commands accept, parsed into a profile.

A built-in polynomial name, ``cone:ALPHA``, ``poly:a0,a1,...``, a file (polynomial
JSON, a contact table written by ``dfhunt contact``, a two-column ``Delta_r`` table)
or a wheel-rail pair.  Like :mod:`._common` it imports nothing heavy at module level.
Files are read defensively: binary content, malformed or deeply nested JSON, wrong
types and extra columns are refused with one line naming the file and the field.
"""

from __future__ import annotations

import json
import math
from pathlib import Path
from typing import TYPE_CHECKING

from ._numbers import parse_float

if TYPE_CHECKING:  # annotations only; never imported at run time
    from ..wheelset.parameters import WheelsetParameters

__all__ = [
    "DEFAULT_PROFILE", "PAIR_Y_GRID_MM", "PAIR_KEYS", "PAIR_FLAG", "PROFILE_HELP", "MAX_JSON_DEPTH",
    "add_profile_options", "parse_profile", "profile_from_args", "load_json_file", "restrict_validity",
    "load_checked_profile", "PAIR_SETUP_HELP", "is_pair_spec",
    "finer_pair_profiles", "setup_radius_and_gauge",
    "pair_radius_and_gauge", "table_radius_and_gauge_note",
]

DEFAULT_PROFILE = "garg-conical-new"

#: Lateral grid (mm) of the rigid contact when ``--profile`` names a wheel-rail pair: -12 .. 12 mm.
PAIR_Y_GRID_MM = (-12.0, 12.0, 0.1)
#: Keys of the pair form ``--profile wheel=W,rail=R[,left-wheel=W][,left-rail=R][,normalize-wheel]``.
PAIR_KEYS = ("wheel", "rail", "left-wheel", "left-rail")
PAIR_FLAG = "normalize-wheel"

PROFILE_HELP = (
    "the wheel-rail profile, one of: a built-in name (garg-conical-new); cone:ALPHA; "
    "poly:a0,a1,a2,... (coefficients in the preset's length unit); a JSON file "
    "{'coefficients': [...], 'validity': [lo, hi], 'length_unit': 'ft'}; a contact table written by "
    "'dfhunt contact --format csv' (or json); a two-column Delta_r table 'y, delta_r' (mm); or a "
    "wheel-rail pair wheel=W,rail=R[,left-wheel=W][,left-rail=R][,normalize-wheel], W and R files or "
    "built-in names (wheels s1002, worn-high-mileage, en15302-r-uic519-a, en15302-r-uic519-b; rails "
    "uic60, uic60-upright, en15302-s-uic519-a), whose rigid contact (EN 15302 set-up, y = -12..12 mm) "
    "is tabulated. Tables and pairs are in mm and are converted to the preset's length unit "
    "(1 ft = 304.8 mm); the preset's r0 and l are kept (set them with --set)"
)

#: The end of the ``--profile`` help of the commands that take ``r0`` and ``l`` of a pair's
#: contact set-up (``assess``, ``study``; :func:`pair_radius_and_gauge`).
PAIR_SETUP_HELP = (
    "; for a wheel-rail pair r0 is the wheel radius on the measuring circle of the contact set-up "
    "(460 mm) and l half the distance between the measuring circles (750 mm) unless --set r0=... / "
    "--set l=... give them; a contact or Delta_r table keeps the preset's r0 and l"
)


def add_profile_options(parser, *, default: str | None = DEFAULT_PROFILE, pair_setup: bool = False) -> None:
    """``--profile PROF`` and ``--max-amplitude`` (validity of poly:/cone: profiles).

    ``pair_setup``: the command takes ``r0`` and ``l`` of a wheel-rail pair's contact set-up
    (:func:`pair_radius_and_gauge`), and its help says so instead of "the preset's are kept".
    """
    text = PROFILE_HELP
    if pair_setup:
        text = text[:text.rindex("; the preset's r0 and l are kept")] + PAIR_SETUP_HELP
    parser.add_argument("--profile", default=default, required=default is None,
                        help=text + (f" (default {default})" if default else ""))
    parser.add_argument("--max-amplitude", type=float, default=None, metavar="YMAX",
                        help="validity limit |y| <= YMAX of a cone:/poly: profile (length unit); "
                             "default: unlimited, which the output states")


def _in_unit(prof, length_unit: str, what: str):
    """A tabulated profile (mm) in the preset's length unit, its name saying what it is."""
    import dataclasses

    name = f"{prof.name} ({what}"
    if prof.length_unit != length_unit:
        name += f"; {prof.length_unit} converted to {length_unit}"
        prof = prof.to_length_unit(length_unit)
    return dataclasses.replace(prof, name=name + ")")


def load_checked_profile(source, kind: str, option: str, normalize: bool = False, *,
                         how_to_fix: str = "pass --normalize-wheel to move it into the frame",
                         unit: str = "mm", duplicates: str = "raise"):
    """A wheel or rail from a file or built-in name, refused if it is not in dfhunt's frame.

    A wheel is moved into the frame when ``normalize`` (recorded in its notes); otherwise a
    wheel or rail found in another frame (:func:`dfhunt.geometry.frame.check_frame`) raises
    :class:`~dfhunt.cli.CLIError` naming ``option`` and ``how_to_fix``.
    """
    from ..geometry.builtin import load_profile
    from ..geometry.frame import check_frame
    from . import CLIError

    p = load_profile(source, kind=kind, unit=unit, duplicates=duplicates)
    if kind == "wheel" and normalize:
        return p.normalized_wheel()
    chk = check_frame(p)
    if not chk.ok:
        fix = (f"; {how_to_fix} (flange inboard, origin on the measuring circle 70 mm outboard of "
               "the flange back, z(0) = 0)") if kind == "wheel" else ""
        label = f"{option}{source}" if option.endswith("=") else f"{option} {source}"
        raise CLIError(f"{label}: {chk.message()}{fix}")
    return p


def finer_pair_profiles(args, params: WheelsetParameters, factors=None):
    """The ``--profile`` wheel-rail pair tabulated again on grids ``factors`` times finer
    (default :data:`dfhunt.geometry.fold_resolution.REFINEMENTS`), or None when ``--profile``
    is not a pair: the tables that test which folds the pair's table resolves."""
    from ..geometry.fold_resolution import REFINEMENTS

    text = args.profile
    if not is_pair_spec(text):
        return None
    factors = REFINEMENTS if factors is None else factors
    return [_pair_profile(text, params.units.length, PAIR_Y_GRID_MM[2] / f) for f in factors]


def _pair_profile(text: str, length_unit: str, step: float | None = None):
    """``wheel=W,rail=R[,left-wheel=W][,left-rail=R][,normalize-wheel]``: the pair's rigid contact,
    tabulated (on :data:`PAIR_Y_GRID_MM`, or with grid ``step`` mm)."""
    import dataclasses

    import numpy as np

    from ..geometry.contact import contact_geometry

    form = "wheel=W,rail=R[,left-wheel=W][,left-rail=R][,normalize-wheel]"
    spec, normalize = {}, False
    for item in (t.strip() for t in text.split(",")):
        if not item:
            continue
        if item == PAIR_FLAG:
            normalize = True
            continue
        if "=" not in item:
            raise ValueError(f"--profile {text!r}: {item!r} is not KEY=VALUE; a wheel-rail pair is {form}")
        key, value = (t.strip() for t in item.split("=", 1))
        key = key.replace("_", "-")
        if key not in PAIR_KEYS:
            raise ValueError(f"--profile {text!r}: unknown key {key!r}; a wheel-rail pair is {form}")
        if key in spec:
            raise ValueError(f"--profile {text!r}: {key}= given twice")
        spec[key] = value
    if "wheel" not in spec or "rail" not in spec:
        raise ValueError(f"--profile {text!r}: a wheel-rail pair needs wheel= and rail=; it is {form}")
    hint = f"add ',{PAIR_FLAG}' to --profile to move it into the frame"
    wheels = {k: load_checked_profile(spec[k], "wheel", f"--profile {k}=", normalize, how_to_fix=hint)
              for k in ("wheel", "left-wheel") if k in spec}
    rails = {k: load_checked_profile(spec[k], "rail", f"--profile {k}=", False)
             for k in ("rail", "left-rail") if k in spec}
    lo, hi, default_step = PAIR_Y_GRID_MM
    step = default_step if step is None else step
    n = int(round((hi - lo) / step))
    y = np.round(lo + step * np.arange(n + 1), 10)
    g = contact_geometry(wheels["wheel"], rails["rail"], y, left_wheel=wheels.get("left-wheel"),
                         left_rail=rails.get("left-rail"))
    names = wheels["wheel"].name + (f"/{wheels['left-wheel'].name}" if "left-wheel" in wheels else "")
    names += " on " + rails["rail"].name + (f"/{rails['left-rail'].name}" if "left-rail" in rails else "")
    prof = g.to_profile(name=names)
    prof = dataclasses.replace(prof, notes=prof.notes + (
        f"rigid contact of {names} (EN 15302 set-up: gauge {g.setup.gauge:g} mm, flange backs "
        f"{g.setup.flange_back_spacing:g} mm, wheel radius {g.setup.radius_right:g} mm, no roll) "
        f"on y = {lo:g} .. {hi:g} mm, valid rows {g.valid_range()[0]:g} .. {g.valid_range()[1]:g} mm",))
    return _in_unit(prof, length_unit, "rigid contact, EN 15302 set-up")


#: Deepest nesting of a JSON input file (a profile is two levels deep; contact tables three).
MAX_JSON_DEPTH = 64
_MAX_AMPLITUDE_TABLE = ("--max-amplitude applies to polynomial profiles (cone:, poly:, a JSON polynomial "
                        "or a built-in fit); a table or wheel-rail pair is valid on its own grid, which "
                        "--max-amplitude cannot change: drop the option")


def _is_number(v) -> bool:
    return isinstance(v, (int, float)) and not isinstance(v, bool)


def _short(v) -> str:
    text = repr(v)
    return text if len(text) <= 60 else text[:57] + "..."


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


def restrict_validity(prof, lim: float, what: str):
    """A polynomial profile valid for ``|y| <= lim`` (``--max-amplitude``); never extended."""
    import dataclasses

    if lim == math.inf:
        return prof
    if not hasattr(prof, "validity"):
        raise ValueError(_MAX_AMPLITUDE_TABLE)
    if lim > prof.max_amplitude:
        raise ValueError(f"--max-amplitude {lim:g} {prof.length_unit} lies beyond {what} "
                         f"(|y| <= {prof.max_amplitude:g} {prof.length_unit}); it can only restrict "
                         "a profile's validity, never extend it")
    lo, hi = prof.validity
    return dataclasses.replace(prof, validity=(max(lo, -lim), min(hi, lim)))


def _file_profile(path: Path, text: str, length_unit: str, lim: float):
    """A profile from a file: polynomial JSON, contact table (CSV/JSON) or Delta_r table."""
    from ..geometry.delta_r import NotADeltaRTable
    from ..geometry.tabulated import read_tabulated_profile
    from ..wheelset.profile import PolynomialProfile

    pair_hint = ("a single wheel or rail profile is not a wheel-rail pair: give both, "
                 "--profile wheel=FILE,rail=FILE")
    suffix = path.suffix.lower()
    if suffix in (".prw", ".prr", ".prf"):
        raise ValueError(f"--profile {text!r}: {pair_hint}")
    if suffix == ".json":
        data = load_json_file(path, "--profile")
        if isinstance(data, dict) and isinstance(data.get("columns"), dict):
            if lim != math.inf:
                raise ValueError(_MAX_AMPLITUDE_TABLE)
            return _in_unit(read_tabulated_profile(path), length_unit, "contact table")
        if not isinstance(data, dict) or "coefficients" not in data:
            raise ValueError(f"--profile: {text!r} must hold an object with 'coefficients' (a polynomial "
                             "profile) or be the JSON written by dfhunt contact --format json")
        coeffs = data["coefficients"]
        if not isinstance(coeffs, list) or not all(_is_number(c) for c in coeffs):
            raise ValueError(f"--profile {text!r}: 'coefficients' must be a list of numbers a0, a1, ...; "
                             f"got {_short(coeffs)}")
        validity = data.get("validity")
        if validity is None:
            validity = [-math.inf, math.inf]
        if (not isinstance(validity, list) or len(validity) != 2
                or not all(v is None or _is_number(v) for v in validity)):
            raise ValueError(f"--profile {text!r}: 'validity' must be a list [lo, hi] of two numbers "
                             f"(null for unlimited); got {_short(validity)}")
        validity = [(-math.inf if i == 0 else math.inf) if v is None else v for i, v in enumerate(validity)]
        unit = data.get("length_unit", length_unit)
        from ..units import LENGTH_UNITS

        if not isinstance(unit, str) or unit not in LENGTH_UNITS:
            raise ValueError(f"--profile {text!r}: 'length_unit' must be one of {', '.join(LENGTH_UNITS)}; "
                             f"got {_short(unit)}")
        name = data.get("name", path.stem)
        if not isinstance(name, str):
            raise ValueError(f"--profile {text!r}: 'name' must be a string; got {_short(name)}")
        prof = PolynomialProfile(tuple(coeffs), tuple(validity), unit, name)
        prof = prof.to_length_unit(length_unit) if unit != length_unit else prof
        return restrict_validity(prof, lim, f"the validity {validity} of {text!r}")
    if lim != math.inf:
        raise ValueError(_MAX_AMPLITUDE_TABLE)
    try:
        prof = read_tabulated_profile(path)
    except NotADeltaRTable as exc:
        raise ValueError(f"--profile {text!r}: not a contact or Delta_r table: {exc.looks_like}; "
                         f"{pair_hint}") from None
    what = "contact table" if prof.gravity == "contact-angles" else "Delta_r table, gravity 'delta-r-only'"
    return _in_unit(prof, length_unit, what)


def parse_profile(text: str, length_unit: str, max_amplitude: float | None = None):
    """A profile for the wheelset analyses from any source named on the command line.

    ``text`` is a built-in polynomial name, ``cone:ALPHA``, ``poly:a0,a1,...``, a file
    (polynomial JSON; a contact table written by ``dfhunt contact``, CSV or JSON; a
    two-column ``Delta_r`` table in mm) or a wheel-rail pair
    ``wheel=W,rail=R[,left-wheel=W][,left-rail=R][,normalize-wheel]`` (files or built-in
    profile names; see :data:`PROFILE_HELP`).  An existing file wins over any other
    reading of ``text``.  Tables and pairs (mm) come back as
    :class:`~dfhunt.geometry.tabulated.TabulatedProfile` converted to ``length_unit``.
    """
    from ..wheelset.profile import PolynomialProfile, get_profile

    lim = math.inf if max_amplitude is None else parse_float(str(max_amplitude), "--max-amplitude")
    if not lim > 0:
        raise ValueError(f"--max-amplitude must be > 0; got {lim}")
    path = Path(text)
    is_file = path.is_file()
    if text.startswith("cone:") and not is_file:
        alpha = parse_float(text[5:], "--profile cone:ALPHA")
        return PolynomialProfile.cone(alpha, max_amplitude=lim, length_unit=length_unit, name=text)
    if text.startswith("poly:") and not is_file:
        body = text[5:]
        coeffs = [parse_float(c.strip(), "--profile poly:") for c in body.split(",") if c.strip()]
        if len(coeffs) < 2:
            raise ValueError("--profile poly: needs at least a0,a1")
        if not all(math.isfinite(c) for c in coeffs):
            raise ValueError("--profile poly: coefficients must be finite")
        return PolynomialProfile(tuple(coeffs), (-lim, lim), length_unit, text)
    if is_file:
        return _file_profile(path, text, length_unit, lim)
    if "=" in text:
        if lim != math.inf:
            raise ValueError(_MAX_AMPLITUDE_TABLE)
        return _pair_profile(text, length_unit)
    if path.suffix.lower() in (".json", ".csv", ".txt", ".dat", ".prw", ".prr"):
        raise ValueError(f"--profile: file {text!r} not found")
    from ..geometry.builtin import PROFILE_DATA

    if text in PROFILE_DATA:
        kind = PROFILE_DATA[text].kind
        other = "rail=uic60" if kind == "wheel" else "wheel=s1002"
        pair = f"wheel={text},{other}" if kind == "wheel" else f"{other},rail={text}"
        raise ValueError(f"--profile {text!r} is a built-in {kind} profile, not a wheel-rail pair: "
                         f"give both, e.g. --profile {pair}")
    parts = text.split("/")
    if len(parts) == 2 and all(p in PROFILE_DATA for p in parts):
        raise ValueError(f"--profile {text!r}: write a wheel-rail pair as --profile "
                         f"wheel={parts[0]},rail={parts[1]}")
    try:
        prof = get_profile(text)
    except ValueError as exc:
        raise ValueError(f"{exc}; real wheel-rail pairs: wheel=NAME,rail=NAME (see --help)") from None
    if prof.length_unit != length_unit:
        prof = prof.to_length_unit(length_unit)
    return restrict_validity(prof, lim, f"the validity interval of the built-in profile {text!r}")


def is_pair_spec(text: str) -> bool:
    """Whether :func:`parse_profile` reads ``text`` as a wheel-rail pair ``wheel=W,rail=R,...``."""
    return (not text.startswith(("cone:", "poly:")) and "=" in text) and not Path(text).is_file()


def setup_radius_and_gauge(args, params: WheelsetParameters, setup, varied=()):
    """``(params, said)``: ``r0`` and ``l`` of a contact set-up unless ``--set`` gave them, and why.

    ``r0`` becomes the mean wheel radius on the measuring circles and ``l`` half the distance
    between them (:func:`dfhunt.studies.params_for_contact`, in the parameters' length unit);
    a name given by ``--set`` in ``args.overrides`` keeps its value (and is said to), and so
    does a name in ``varied`` (``study --vary``: each member's value, shown in its row).
    ``said`` holds one sentence per value, for the output's assumptions.
    """
    from ..studies.assessment import params_for_contact

    overrides = {item.split("=", 1)[0].strip() for item in args.overrides}
    setup_params = params_for_contact(params, setup)
    changes = {k: getattr(setup_params, k) for k in ("r0", "l") if k not in overrides | set(varied)}
    said = []
    if "r0" in changes:
        said.append(f"r0 is the wheel radius on the measuring circle of the contact set-up "
                    f"({0.5 * (setup.radius_right + setup.radius_left):g} mm)")
    if "l" in changes:
        said.append(f"l is half the distance between the measuring circles "
                    f"({0.5 * setup.measuring_circle_spacing:g} mm)")
    unit = params.units.length
    for k, setup_value in (("r0", 0.5 * (setup.radius_right + setup.radius_left)),
                           ("l", 0.5 * setup.measuring_circle_spacing)):
        if k in overrides and k not in varied:
            said.append(f"{k} = {getattr(params, k):g} {unit} from --set (the contact set-up's is "
                        f"{setup_value:g} mm)")
    return (params.replace(**changes) if changes else params), said


def table_radius_and_gauge_note(params: WheelsetParameters) -> str:
    """The assumption stated when a contact or ``Delta_r`` table keeps the preset's ``r0`` and ``l``."""
    return (f"r0 and l are the preset's ({params.name or 'custom'}): a Delta_r or contact table "
            "does not give them; --set r0=... --set l=... to change them")


def pair_radius_and_gauge(args, params: WheelsetParameters, varied=()):
    """``(params, said)`` for ``--profile``: a wheel-rail pair's ``r0`` and ``l`` (EN 15302 set-up).

    A ``--profile wheel=W,rail=R`` pair is computed on the default
    :class:`~dfhunt.geometry.ContactSetup`, so its ``r0`` and ``l`` are that set-up's
    (:func:`setup_radius_and_gauge`), as ``dfhunt assess`` and ``dfhunt fleet`` use them.  Any
    other profile source leaves ``params`` as they are (``said`` empty).
    """
    if not is_pair_spec(args.profile):
        return params, []
    from ..geometry import ContactSetup

    return setup_radius_and_gauge(args, params, ContactSetup(), varied)


def profile_from_args(args, params: WheelsetParameters):
    """The profile named by ``args.profile`` in the parameters' length unit."""
    return parse_profile(args.profile, params.units.length, getattr(args, "max_amplitude", None))

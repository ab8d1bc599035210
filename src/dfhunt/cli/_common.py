"""Option parsing shared by the sub-commands: model, profiles, amplitude ranges, output.

The ``add_*`` functions run while the parser is built (``dfhunt --help``), so this
module imports nothing heavy at module level: numpy and the compute layers are
imported inside the functions that parse values or write results, which run only
for the command being executed.  The choices the parser lists come from
:mod:`._choices`.
"""

from __future__ import annotations

import io
import json
import math
import sys
from decimal import Decimal, InvalidOperation
from pathlib import Path
from typing import TYPE_CHECKING

from ._choices import CONICITY_DF_VARIANTS, PRESETS

if TYPE_CHECKING:  # annotations only; never imported at run time
    import numpy as np

    from ..wheelset.parameters import WheelsetParameters
    from ..wheelset.profile import PolynomialProfile

__all__ = [
    "add_conicity_df_option", "add_creep_option", "check_creep_option", "creep_from_args",
    "add_output_options", "emit_result", "prepare_output_dir",
    "add_model_options", "params_from_args", "parse_range", "parse_amplitudes",
    "add_profile_options", "profile_from_args", "parse_profile", "print_json", "print_table",
    "parse_float", "load_checked_profile",
]

DEFAULT_PRESET = "garg-base"
DEFAULT_PROFILE = "garg-conical-new"


def parse_float(text: str, name: str) -> float:
    """A finite float from ``text`` (``inf`` allowed), with an error naming ``name``."""
    try:
        v = float(text)
    except (TypeError, ValueError):
        raise ValueError(f"{name}: {text!r} is not a number") from None
    if math.isnan(v):
        raise ValueError(f"{name}: NaN is not allowed")
    return v


def add_model_options(parser) -> None:
    """``--preset P`` and repeatable ``--set NAME=VALUE``."""
    parser.add_argument("--preset", default=DEFAULT_PRESET,
                        help=f"parameter preset ({', '.join(PRESETS)}; default {DEFAULT_PRESET})")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                        help="override a parameter in the preset's units, e.g. --set k_y=2e4 or "
                             "--set k_track=inf (repeatable)")


def params_from_args(args) -> WheelsetParameters:
    """The preset of ``args.preset`` with ``args.overrides`` applied (validated)."""
    from ..wheelset.parameters import WheelsetParameters, get_preset

    params = get_preset(args.preset)
    changes = {}
    for item in args.overrides:
        if "=" not in item:
            raise ValueError(f"--set expects NAME=VALUE; got {item!r}")
        name, value = (s.strip() for s in item.split("=", 1))
        if name not in WheelsetParameters.DIMENSIONS:
            raise ValueError(
                f"--set: unknown parameter {name!r}; available: {', '.join(WheelsetParameters.DIMENSIONS)}"
            )
        changes[name] = parse_float(value, f"--set {name}")
    return params.replace(**changes) if changes else params


#: Most points of a ``START:STOP:STEP`` range or comma list (counted from the numbers, before
#: any grid is built).
MAX_RANGE_POINTS = 1_000_000
#: Numbers on the command line must be representable as normal floats: this is the largest
#: magnitude (a little below the float maximum 1.8e308) ...
MAX_MAGNITUDE = Decimal("1e308")
#: ... and this the smallest non-zero one (floats below 2.2e-308 lose precision).
MIN_MAGNITUDE = Decimal("1e-300")


def _range_number(part: str, name: str, text: str) -> Decimal:
    """One of START, STOP, STEP as a Decimal inside the float range (checked before any arithmetic)."""
    try:
        d = Decimal(part.strip())
    except InvalidOperation:
        raise ValueError(f"{name}: {text!r} must be START:STOP:STEP with numbers") from None
    if not d.is_finite():
        raise ValueError(f"{name}: {text!r} must contain finite numbers")
    if d and not (MIN_MAGNITUDE <= abs(d) <= MAX_MAGNITUDE):
        raise ValueError(f"{name}: {part.strip()!r} in {text!r} is outside the range of numbers dfhunt "
                         f"computes with (magnitudes {float(MIN_MAGNITUDE):g} .. {float(MAX_MAGNITUDE):g}, or 0)")
    return d


def parse_range(text: str, name: str = "--amplitudes", *, max_points: int = MAX_RANGE_POINTS) -> np.ndarray:
    """Parse ``START:STOP:STEP`` (STOP included when on the grid) or a comma list.

    Grid points are computed in decimal arithmetic, so ``0.005:0.195:0.01`` is
    exactly 20 points.  The text is checked before numpy is imported, so a malformed
    value is refused at once; the number of points is computed from the three
    numbers (each within the float range) and refused beyond ``max_points`` before
    any point is made.  Points that collapse onto one float (a STEP below the float
    resolution at START) are refused too.
    """
    text = text.strip()
    if not text:
        raise ValueError(f"{name}: empty value; use START:STOP:STEP or a comma list")
    if ":" in text:
        parts = text.split(":")
        if len(parts) != 3:
            raise ValueError(f"{name}: {text!r} must be START:STOP:STEP (three numbers)")
        start, stop, step = (_range_number(p, name, text) for p in parts)
        if step <= 0:
            raise ValueError(f"{name}: STEP must be > 0; got {step}")
        if stop < start:
            raise ValueError(f"{name}: STOP ({stop}) must be >= START ({start})")
        # every operand is within 1e-300 .. 1e308, so the quotient is at most ~1e616: no
        # Decimal overflow, and it is compared before it becomes an int
        count = (stop - start) / step
        if count >= max_points:
            raise ValueError(f"{name}: {text!r} gives {_count_text(count)} points, more than the "
                             f"{max_points:,} allowed; use a larger STEP")
        n = int(count)
        values = [float(start + i * step) for i in range(n + 1)]
        if any(b <= a for a, b in zip(values, values[1:])):
            raise ValueError(f"{name}: STEP {step} is below the float resolution near {start}: grid "
                             "points would coincide; use a larger STEP")
    else:
        items = [p.strip() for p in text.split(",") if p.strip()]
        if len(items) > max_points:
            raise ValueError(f"{name}: {len(items):,} values, more than the {max_points:,} allowed")
        values = [parse_float(p, name) for p in items]
        if not values:
            raise ValueError(f"{name}: {text!r} holds no numbers")
        if not all(math.isfinite(v) for v in values):
            raise ValueError(f"{name}: values must be finite; got {text!r}")
    import numpy as np

    return np.array(values)


def _count_text(count: Decimal) -> str:
    """A point count for a message: exact below a billion, else as a power of ten."""
    return f"{int(count) + 1:,}" if count < 10**9 else f"about 1e{count.adjusted()}"


def parse_amplitudes(text: str, name: str = "--amplitudes") -> np.ndarray:
    """An amplitude grid (>= 0) from ``START:STOP:STEP`` or a comma list."""
    arr = parse_range(text, name)
    import numpy as np

    if np.any(arr < 0):
        raise ValueError(f"{name}: amplitudes must be >= 0; got {arr[arr < 0][0]}")
    return arr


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


def add_profile_options(parser, *, default: str | None = DEFAULT_PROFILE) -> None:
    """``--profile PROF`` and ``--max-amplitude`` (validity of poly:/cone: profiles)."""
    parser.add_argument("--profile", default=default, required=default is None,
                        help=PROFILE_HELP + (f" (default {default})" if default else ""))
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


def _pair_profile(text: str, length_unit: str):
    """``wheel=W,rail=R[,left-wheel=W][,left-rail=R][,normalize-wheel]``: the pair's rigid contact, tabulated."""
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
    lo, hi, step = PAIR_Y_GRID_MM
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


def profile_from_args(args, params: WheelsetParameters):
    """The profile named by ``args.profile`` in the parameters' length unit."""
    return parse_profile(args.profile, params.units.length, getattr(args, "max_amplitude", None))


def print_json(data, stream=None) -> None:
    """Print ``data`` as indented JSON (NaN/inf as null)."""
    from ..results import to_jsonable

    stream = stream or sys.stdout
    stream.write(json.dumps(to_jsonable(data), indent=2, allow_nan=False) + "\n")


def print_table(columns: dict, units: dict, stream=None, *, floatfmt: str = "{:.6g}") -> None:
    """Print columns as an aligned text table with a units row."""
    import numpy as np

    stream = stream or sys.stdout
    names = list(columns)
    rows = []
    n = len(next(iter(columns.values()))) if columns else 0
    for i in range(n):
        row = []
        for k in names:
            v = columns[k][i]
            if isinstance(v, (bool, np.bool_)):
                row.append("yes" if v else "no")
            elif isinstance(v, (float, np.floating)):
                row.append(floatfmt.format(float(v)))
            else:
                row.append(str(v))
        rows.append(row)
    head = [names, [f"[{units.get(k, '')}]" if units.get(k) else "" for k in names]]
    widths = [max(len(r[j]) for r in head + rows) for j in range(len(names))]
    for r in head + rows:
        stream.write("  ".join(c.rjust(w) for c, w in zip(r, widths)).rstrip() + "\n")


def add_flange_option(parser) -> None:
    """``--flange CLEARANCE:STIFFNESS[:SERIES]`` (preset units): the flange deadband spring."""
    parser.add_argument("--flange", default=None, metavar="CLEARANCE:STIFFNESS",
                        help="flange contact as a deadband spring: clearance (length) and flange/rail "
                             "lateral stiffness (force/length) in the preset's units, optionally "
                             ":SERIES for a track stiffness in series, e.g. --flange 0.03:2e5")


def flange_from_args(args, params, profile=None) -> tuple:
    """The lateral blocks named by ``--flange`` (empty tuple without the option).

    A clearance at or beyond the profile's validity limit is refused: the flange
    could never touch, which is certainly not what was meant.
    """
    text = getattr(args, "flange", None)
    if text is None:
        return ()
    if not text.strip():
        raise ValueError("--flange: empty value; give CLEARANCE:STIFFNESS[:SERIES], e.g. --flange 0.03:2e5, "
                         "or leave the option out")
    parts = text.split(":")
    if len(parts) not in (2, 3):
        raise ValueError(f"--flange expects CLEARANCE:STIFFNESS[:SERIES]; got {text!r}")
    values = [parse_float(p, "--flange") for p in parts]
    if profile is not None and values[0] >= profile.max_amplitude:
        raise ValueError(
            f"--flange: clearance {values[0]:g} {params.units.length} is not inside the profile's "
            f"validity interval |y| <= {profile.max_amplitude:g} {params.units.length}, so the flange "
            "could never touch; use a smaller clearance or a profile valid further out"
        )
    from ..wheelset.flange import flange_contact

    return (flange_contact(*values, params=params),)


def add_output_options(parser, formats=("csv", "json", "table"), default="table") -> None:
    """``--format``, ``--output FILE`` and ``--force`` for commands printing one result."""
    parser.add_argument("--format", choices=formats, default=default)
    parser.add_argument("--output", metavar="FILE", help="write to FILE instead of standard output")
    parser.add_argument("--force", action="store_true", help="allow --output to replace an existing file")


def check_output_option(args) -> None:
    """Refuse an empty ``--output`` (it would print to standard output) or an existing one without ``--force``, before any computing."""
    out = getattr(args, "output", None)
    if out is None:
        return
    if not out.strip():
        raise ValueError("--output: empty file name; give a FILE, or leave the option out to print")
    if Path(out).exists() and not getattr(args, "force", False):
        raise FileExistsError(f"--output {out!r} exists; refusing to overwrite it (use --force to replace "
                              "it, or choose another file)")


def emit_result(result, args, note: str, table_columns) -> None:
    """Write ``result`` as csv/json/table (``args.format``) to stdout or ``args.output``.

    The CSV keeps the result's ``# units:`` line first and adds ``# note`` after it;
    JSON carries the note as ``"note"``; the table prints it as a comment line.
    An existing ``--output`` file is replaced only with ``--force``.
    """
    from ..results import write_text_safely

    check_output_option(args)
    if args.format == "csv":
        head, rest = result.to_csv().split("\n", 1)
        text = head + "\n" + f"# {note}\n" + rest
    elif args.format == "json":
        buf = io.StringIO()
        data = result.to_dict()
        data["note"] = note
        print_json(data, buf)
        text = buf.getvalue()
    else:
        buf = io.StringIO()
        buf.write(f"# {note}\n")
        cols = result.columns()
        print_table({k: cols[k] for k in table_columns}, result.units, buf)
        text = buf.getvalue()
    if args.output is not None:
        write_text_safely(args.output, text, overwrite=args.force)
        print(f"wrote {args.output}", file=sys.stderr)
    else:
        sys.stdout.write(text)


def prepare_output_dir(path, force: bool):
    """Create ``--out DIR``; refuse an existing non-directory, or a non-empty one without ``--force``."""
    from . import CLIError

    path = Path(path)
    if path.exists() and not path.is_dir():
        raise CLIError(f"--out {str(path)!r} exists and is not a directory; choose a directory")
    if path.is_dir() and any(path.iterdir()) and not force:
        raise CLIError(
            f"output directory {str(path)!r} is not empty; refusing to write into it "
            "(use --force to replace dfhunt's files there, or choose another --out)"
        )
    path.mkdir(parents=True, exist_ok=True)
    return path


def add_conicity_df_option(parser, *, default: str = "report", allow_both: bool = False,
                           purpose: str = "") -> None:
    """``--conicity-df report|sidf[|both]``: which effective-conicity describing function (errata 5)."""
    choices = CONICITY_DF_VARIANTS + (("both",) if allow_both else ())
    parser.add_argument(
        "--conicity-df", choices=choices, default=default,
        help="effective-conicity describing function: 'report' (the report's cycle mean) or 'sidf' "
             "(the true first harmonic, which predicts the exact orbits better)"
             + (", or 'both'" if allow_both else "") + (f"; {purpose}" if purpose else "")
             + f" (default {default})")


def add_creep_option(parser) -> None:
    """``--creep LAW[:MU]``: creep-force saturation (``linear``, ``she:0.3``, ``polach:0.15``, ...)."""
    parser.add_argument(
        "--creep", default=None, metavar="LAW[:MU]",
        help="creep law and friction coefficient: 'linear' (the report's model, default), "
             "'she:MU' (Shen-Hedrick-Elkins), 'polach:MU' or any registered law; "
             "a law without MU uses mu = 0.3 and says so")


def check_creep_option(args) -> None:
    """Refuse a malformed ``--creep LAW[:MU]`` before any model layer is imported."""
    text = getattr(args, "creep", None)
    if text is None:
        return
    name, sep, mu = text.partition(":")
    if not name.strip():
        raise ValueError(f"--creep: {text!r} names no creep law; use LAW[:MU], e.g. she:0.3")
    if sep:
        value = parse_float(mu, "--creep MU")
        if not value > 0:
            raise ValueError(f"--creep: the friction coefficient must be > 0; got {mu!r}")


def creep_from_args(args):
    """The :class:`~dfhunt.wheelset.creep.CreepModel` named by ``--creep`` (linear without it)."""
    check_creep_option(args)
    from ..wheelset.creep import creep_model

    text = getattr(args, "creep", None)
    try:
        return creep_model(text)
    except ValueError as exc:
        raise ValueError(f"--creep: {exc}") from None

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
from pathlib import Path
from typing import TYPE_CHECKING

from ._choices import CONICITY_DF_VARIANTS, PRESETS, VEHICLE_PRESETS
from ._numbers import MAX_RANGE_POINTS, parse_amplitudes, parse_assignment, parse_float, parse_range, split_unit
from ._outdir import OutputDirectory
from ._profiles import (
    DEFAULT_PROFILE,
    PAIR_Y_GRID_MM,
    PROFILE_HELP,
    add_profile_options,
    add_profile_unit_option,
    load_checked_profile,
)
from ._pair_creep import source_from_args

if TYPE_CHECKING:  # annotations only; never imported at run time
    from ..wheelset.parameters import WheelsetParameters

__all__ = [
    "add_conicity_df_option", "add_creep_option", "check_creep_option", "creep_from_args",
    "creep_parameters_message",
    "add_output_options", "check_output_option", "emit_result", "OutputDirectory",
    "add_model_options", "overrides_from_args", "other_unit_hint", "params_from_args", "parse_range", "parse_amplitudes", "MAX_RANGE_POINTS",
    "add_profile_options", "add_profile_unit_option", "source_from_args",
    "print_json", "print_table", "parse_float", "add_flange_option", "flange_from_args",
    "load_checked_profile", "unit_factor", "quantity_option", "units_note", "speed_text", "split_unit", "SPEED", "LENGTH",
    "DEFAULT_PRESET", "DEFAULT_PROFILE", "PAIR_Y_GRID_MM", "PROFILE_HELP",
]

DEFAULT_PRESET = "garg-base"


def add_model_options(parser, *, vehicles: bool = False) -> None:
    """``--preset P`` and repeatable ``--set NAME=VALUE``; ``vehicles``: the command also takes
    the vehicle presets (:data:`VEHICLE_PRESETS`)."""
    names = PRESETS + VEHICLE_PRESETS if vehicles else PRESETS
    parser.add_argument("--preset", default=DEFAULT_PRESET,
                        type=lambda text: preset_name(text, vehicles=vehicles),
                        help=f"parameter preset ({', '.join(names)}; default {DEFAULT_PRESET})")
    parser.add_argument("--set", dest="overrides", action="append", default=[], metavar="NAME=VALUE",
                        help="override a parameter, in the preset's units or with a unit after the "
                             "value (converted and stated), e.g. --set k_y=2e4, --set k_y=5e4N/m or "
                             "--set k_track=inf (repeatable)")


#: Dimension of the quantities the options take (``--speed``, ``--amplitudes``).
SPEED = {"length": 1, "time": -1}
LENGTH = {"length": 1}


def unit_factor(unit: str, option: str, dimension, params, record: dict | None = None) -> float:
    """Factor from ``unit`` (given after an option's value, e.g. ``--speed 200km/h``) to the
    preset's unit of ``dimension``, with the conversion stated on stderr once the command has
    succeeded; 1 without a unit.

    With ``record`` (a dict), the conversion is also stored there as
    ``record[option] = {"from": unit, "to": preset unit, "factor": f}`` so that the command
    can state it in its output (:func:`units_note`, JSON ``"converted"``)."""
    if not unit:
        return 1.0
    from ..units import quantity_factor

    try:
        f = quantity_factor(unit, dimension, params.units)
    except ValueError as exc:
        raise ValueError(f"{option}: {exc}") from None
    to = params.units.unit(dimension)
    if unit.replace(" ", "") == to.replace(" ", ""):
        return f  # the unit the command computes in: nothing converted, nothing to say
    from . import say_on_success

    say_on_success(f"{option}: {unit} converted to {to} (x {f:.6g})")
    if record is not None:
        record[option] = {"from": unit, "to": to, "factor": f}
    return f


def quantity_option(text: str | None, option: str, parse):
    """``(values, unit)`` of an option's value with an optional unit after it
    (``'150:250:10km/h'``): ``parse`` reads the number(s) before any model is loaded;
    ``(None, '')`` for an absent option.  Convert with :func:`unit_factor` once the
    preset's units are known."""
    if text is None:
        return None, ""
    number, unit = split_unit(text)
    return parse(number, option), unit


def units_note(record: dict) -> str:
    """One ``units:`` sentence stating every conversion of ``record`` (``''`` for none):
    :func:`dfhunt.studies.formatting.units_note` (imported here only when there is one)."""
    if not record:
        return ""
    from ..studies.formatting import units_note as note

    return note(record)


def speed_text(v: float, params) -> str:
    """A speed in the preset's unit and in km/h."""
    si = params.units.factor_to_si(SPEED)
    return f"{v:g} {params.units.unit(SPEED)} ({v * si * 3.6:.1f} km/h)"


def preset_name(text: str, *, vehicles: bool = False) -> str:
    """``--preset``'s value checked at parse time, before any numerics: a name of
    :data:`PRESETS` (and, with ``vehicles``, :data:`VEHICLE_PRESETS`; any case), else a usage
    error with the nearest name."""
    import argparse

    from .._names import did_you_mean, match_name

    names = PRESETS + VEHICLE_PRESETS if vehicles else PRESETS
    name = match_name(text, names)
    if name is None:
        vehicle = match_name(text, VEHICLE_PRESETS)
        why = (f" ({vehicle} is a vehicle preset: `dfhunt linear`, `limit-cycles`, `bifurcation`, "
               "`assess`, `study` and `fleet` take vehicles so far)"
               if vehicle else "")
        raise argparse.ArgumentTypeError(
            f"unknown preset {text!r}{did_you_mean(text, names)}; available: {', '.join(names)}{why}")
    return name


def overrides_from_args(args, vehicle=None) -> dict:
    """``args.overrides`` (``--set NAME=VALUE[unit]`` items) as ``{name: value}`` in the preset's
    units: names checked, a unit after the value converted (:func:`unit_factor`), and a value
    that looks like the other unit system's (``--set r0=457.2`` on a ft preset) warned of.

    The parameters are those of the wheelset preset ``args.preset`` or, with ``vehicle``, the
    vehicle's (SI, units from :data:`dfhunt.vehicle.COOPERRIDER_UNITS`)."""
    if vehicle is None:
        from ..wheelset.parameters import WheelsetParameters, get_preset

        params = get_preset(args.preset)
        dims = WheelsetParameters.DIMENSIONS
        values = {k: getattr(params, k, None) for k in dims}
        unknown = "unknown parameter {name!r}"
    else:
        from ._profiles import vehicle_dimensions

        params, values, dims = vehicle, dict(vehicle.parameters), vehicle_dimensions(vehicle)
        unknown = f"vehicle {vehicle.name!r} has no parameter {{name!r}}"
    return {name: value for name, value in (_override(item, dims, values, params, unknown)
                                            for item in args.overrides)}


def _override(item: str, dims, values, params, unknown: str) -> tuple:
    """``(name, value)`` of one ``--set NAME=VALUE[unit]``, in ``params``' units."""
    from .._names import did_you_mean

    name, v, unit, _ = parse_assignment(item)
    if name not in dims:
        raise ValueError(f"--set: {unknown.format(name=name)}{did_you_mean(name, list(dims))}; "
                         f"available: {', '.join(dims)}")
    if unit:
        return name, v * unit_factor(unit, f"--set {name}", dims[name], params)
    hint = other_unit_hint(name, v, values.get(name), dims[name], params.units)
    if hint:
        import warnings

        warnings.warn(hint, UserWarning, stacklevel=2)
    return name, v


#: A ``--set`` value is said to look like another unit system's when it is at least this factor
#: away from the preset's value and within :data:`OTHER_UNIT_MATCH` of a conversion factor.
OTHER_UNIT_AWAY = 2.0
OTHER_UNIT_MATCH = 1.25


def other_unit_hint(name: str, value: float, current, dimension, units) -> str:
    """A sentence when ``value`` (given in ``units``) is about a unit conversion away from the
    preset's ``current`` value, e.g. ``r0 = 457.2`` on a ft preset whose ``r0`` is 1.5 ft
    (457.2 mm); ``''`` otherwise.  A warning, never a refusal: an unusual value may be meant."""
    import math

    from ..units import UNIT_SYSTEMS

    if not dimension or not isinstance(current, (int, float)) or not current or not value \
            or not (math.isfinite(value) and math.isfinite(current)):
        return ""
    ratio = abs(value / current)
    if 1 / OTHER_UNIT_AWAY < ratio < OTHER_UNIT_AWAY:
        return ""
    for other in UNIT_SYSTEMS.values():
        g = units.factor_to_si(dimension) / other.factor_to_si(dimension)  # ours * g = other's
        if abs(math.log(g)) > math.log(OTHER_UNIT_AWAY) and abs(math.log(ratio / g)) < math.log(OTHER_UNIT_MATCH):
            there, here = other.unit(dimension), units.unit(dimension)
            return (f"--set {name}={value:g} is {ratio:.4g} times the preset's {current:g} {here}, "
                    f"about the factor from {here} to {there} ({g:.4g}); if it is in {there}, write "
                    f"--set '{name}={value:g}{there}' (= {value / g:.6g} {here})")
    return ""


def params_from_args(args) -> WheelsetParameters:
    """The preset of ``args.preset`` with ``args.overrides`` applied (validated)."""
    from ..wheelset.parameters import get_preset

    params = get_preset(args.preset)
    changes = overrides_from_args(args)
    return params.replace(**changes) if changes else params


def print_json(data, stream=None) -> None:
    """Print ``data`` as indented JSON (NaN/inf as null)."""
    from ..results import to_jsonable

    stream = stream or sys.stdout
    stream.write(json.dumps(to_jsonable(data), indent=2, allow_nan=False) + "\n")


def print_table(columns: dict, units: dict, stream=None, *, floatfmt: str = "{:.6g}") -> None:
    """Print columns as an aligned text table with a units row
    (:func:`dfhunt.studies.formatting.table_text`)."""
    from ..studies.formatting import table_text

    (stream or sys.stdout).write(table_text(columns, units, floatfmt=floatfmt))


def add_flange_option(parser) -> None:
    """``--flange CLEARANCE:STIFFNESS[:SERIES]`` (preset units): the flange deadband spring."""
    parser.add_argument("--flange", default=None, metavar="CLEARANCE:STIFFNESS",
                        help="flange contact as a deadband spring: clearance (length) and flange/rail "
                             "lateral stiffness (force/length) in the preset's units, optionally "
                             ":SERIES for a track stiffness in series, e.g. --flange 0.03:2e5")


def flange_values(args, units, profile=None) -> tuple:
    """``--flange CLEARANCE:STIFFNESS[:SERIES]`` read and checked: the numbers (empty tuple without
    the option), in ``units`` (the preset's or the vehicle's unit system: its ``length`` and
    ``force`` name the units in the messages).

    Every number must be finite and > 0, and a clearance at or beyond the profile's validity
    limit is refused: the flange could never touch, which is certainly not what was meant.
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
    length, stiffness = units.length, f"{units.force}/{units.length}"
    for name, unit, v in zip(("clearance", "stiffness", "series stiffness"),
                             (length, stiffness, stiffness), values):
        if not (math.isfinite(v) and v > 0):
            raise ValueError(f"--flange {text}: the {name} must be a finite number > 0 ({unit}); got {v:g}")
    if profile is not None and values[0] >= profile.max_amplitude:
        raise ValueError(
            f"--flange: clearance {values[0]:g} {length} is not inside the profile's "
            f"validity interval |y| <= {profile.max_amplitude:g} {length}, so the flange "
            "could never touch; use a smaller clearance or a profile valid further out"
        )
    return tuple(values)


def flange_from_args(args, params, profile=None) -> tuple:
    """The lateral blocks named by ``--flange`` (empty tuple without the option), read by
    :func:`flange_values` in the preset's units."""
    values = flange_values(args, params.units, profile)
    if not values:
        return ()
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
    from .._files import check_output_file

    check_output_file(out, overwrite=True, option="--output")  # never a device, FIFO or link
    if Path(out).exists() and not getattr(args, "force", False):
        raise FileExistsError(f"--output {out!r} exists; refusing to overwrite it (use --force to replace "
                              "it, or choose another file)")


def emit_result(result, args, note: str, table_columns, table_hook=None, json_extra=None) -> None:
    """Write ``result`` as csv/json/table (``args.format``) to stdout or ``args.output``.

    The CSV keeps the result's ``# units:`` line first and adds ``# note`` after it;
    JSON carries the note as ``"note"``; the table prints it as a comment line.
    An existing ``--output`` file is replaced only with ``--force``.  ``table_hook``, when
    given, maps the table's ``(columns, units)`` to the ones printed (the table only: CSV and
    JSON keep the result's own fields); ``json_extra`` are fields added to the JSON (e.g.
    ``"converted"``, the units converted from the command line).
    """
    from ..results import atomic_write

    check_output_option(args)
    if args.format == "csv":
        text = result.to_csv()
        cut = text.index("\n") + 1
        # the note goes after the units line; written piecewise (a large table is not copied twice)
        pieces = (lambda: (text[:cut], f"# {note}\n", text[cut:]))
    elif args.format == "json":
        buf = io.StringIO()
        data = result.to_dict()
        data["note"] = note
        data.update(json_extra or {})
        print_json(data, buf)
        text = buf.getvalue()
        pieces = (lambda: (text,))
    else:
        buf = io.StringIO()
        buf.write(f"# {note}\n")
        cols = result.columns()
        cols, units = {k: cols[k] for k in table_columns}, dict(result.units)
        if table_hook is not None:
            cols, units = table_hook(cols, units)
        print_table(cols, units, buf)
        text = buf.getvalue()
        pieces = (lambda: (text,))

    def write(fh):
        for piece in pieces():
            fh.write(piece)

    if args.output is not None:
        atomic_write(args.output, write, overwrite=args.force, option="--output")
        print(f"wrote {args.output}", file=sys.stderr)
    else:
        write(sys.stdout)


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
             "a law without MU uses mu = 0.3 and says so; a law's own parameters (Polach's k_A, "
             "k_S) are set in Python (dfhunt.wheelset.creep.Polach)")


def check_creep_option(args) -> None:
    """Refuse a malformed ``--creep LAW[:MU]`` before any model layer is imported."""
    text = getattr(args, "creep", None)
    if text is None:
        return
    name, sep, mu = text.partition(":")
    if not name.strip():
        raise ValueError(f"--creep: {text!r} names no creep law; use LAW[:MU], e.g. she:0.3")
    if sep and ":" in mu:
        raise ValueError(creep_parameters_message(text, name.strip()))
    if sep:
        value = parse_float(mu, "--creep MU")
        if not value > 0:
            raise ValueError(f"--creep: the friction coefficient must be > 0; got {mu!r}")


def creep_parameters_message(text: str, law: str) -> str:
    """Why ``--creep LAW:MU:...`` is refused: the CLI takes one friction coefficient, a law's
    own parameters (Polach's ``k_A``, ``k_S``) are given in Python."""
    how = ("Polach's reduction factors are set in Python: creep_model(Polach(k_A=..., k_S=...), "
           "mu=...) with Polach and creep_model from dfhunt.wheelset.creep (0 < k_S <= k_A <= 1)"
           if law == "polach" else
           "a law's own parameters are set in Python, e.g. creep_model(Polach(k_A=..., k_S=...), "
           "mu=...) (dfhunt.wheelset.creep)")
    mu = text.partition(":")[2].partition(":")[0].strip() or "0.3"
    return (f"--creep: {text!r}: the command line takes LAW:MU only (a law and one friction "
            f"coefficient, e.g. {law or 'she'}:{mu}), with the law's default parameters; {how}")


def creep_from_args(args):
    """The :class:`~dfhunt.wheelset.creep.CreepModel` named by ``--creep`` (linear without it)."""
    check_creep_option(args)
    from ..wheelset.creep import creep_model

    from ..wheelset.plausibility import warn_if_implausible

    text = getattr(args, "creep", None)
    try:
        model = creep_model(text)
    except ValueError as exc:
        raise ValueError(f"--creep: {exc}") from None
    if not model.is_linear:  # far outside the wheel-rail range: a warning line, not a refusal
        warn_if_implausible(mu=model.mu)
    return model

"""``--profile``: the options naming a profile source, read by :func:`dfhunt.geometry.profile_source`.

Every wheelset command takes ``--profile`` (with ``--max-amplitude`` and ``--profile-unit``)
and gets from :func:`._pair_creep.source_from_args` the vehicle, the profile and the sentences to print:
the profile source's reading and what it implies (a wheel-rail pair's ``r0`` and ``l``) live
in :mod:`dfhunt.geometry.sources`, so every command and Python give the same numbers.  Like
:mod:`._common` this module imports nothing heavy at module level.
"""

from __future__ import annotations

from typing import TYPE_CHECKING

if TYPE_CHECKING:  # annotations only; never imported at run time
    from ..wheelset.parameters import WheelsetParameters

__all__ = [
    "DEFAULT_PROFILE", "PAIR_Y_GRID_MM", "PROFILE_HELP", "PAIR_SETUP_HELP",
    "add_profile_options", "add_profile_unit_option", "cli_names", "given_from_args",
    "load_checked_profile", "read_source_from_args", "finer_pair_profiles", "length_text",
    "max_amplitude_from_args", "set_units_said",
]

DEFAULT_PROFILE = "garg-conical-new"

#: Lateral grid (mm) of the rigid contact of a ``--profile wheel=W,rail=R`` pair (the value of
#: :data:`dfhunt.geometry.sources.PAIR_Y_GRID_MM`; kept here so the parser imports no geometry).
PAIR_Y_GRID_MM = (-12.0, 12.0, 0.1)

PROFILE_HELP = (
    "the wheel-rail profile, one of: a built-in name (garg-conical-new); cone:ALPHA; "
    "poly:a0,a1,a2,... (coefficients in the preset's length unit); a JSON file "
    "{'coefficients': [...], 'validity': [lo, hi], 'length_unit': 'ft'}; a contact table written by "
    "'dfhunt contact --format csv' (or json); a two-column Delta_r table 'y, delta_r' (mm); or a "
    "wheel-rail pair wheel=W,rail=R[,left-wheel=W][,left-rail=R][,normalize-wheel], W and R files or "
    "built-in names (wheels s1002, worn-high-mileage, en15302-r-uic519-a, en15302-r-uic519-b; rails "
    "uic60, uic60-upright, en15302-s-uic519-a), whose rigid contact (EN 15302 set-up, y = -12..12 mm) "
    "is tabulated. Tables and pairs are in mm (--profile-unit m for metres) and are converted to the "
    "preset's length unit (1 ft = 304.8 mm)"
)

#: The end of the ``--profile`` help: ``r0`` and ``l`` of a pair's contact set-up.
PAIR_SETUP_HELP = (
    "; for a wheel-rail pair r0 is the wheel radius on the measuring circle of the contact set-up "
    "(460 mm) and l half the distance between the measuring circles (750 mm) unless --set r0=... / "
    "--set l=... give them; a contact or Delta_r table keeps the preset's r0 and l"
)


def add_profile_unit_option(parser) -> None:
    """``--profile-unit mm|m``: the unit of profile and table files, everywhere one."""
    if "--profile-unit" in parser._option_string_actions:
        return
    parser.add_argument("--profile-unit", choices=("mm", "m"), default="mm",
                        help="unit of two-column text files: wheel and rail profiles (--wheel, "
                             "--rail, --profile wheel=...,rail=...) and Delta_r tables (default mm)")


def add_profile_options(parser, *, default: str | None = DEFAULT_PROFILE) -> None:
    """``--profile PROF``, ``--max-amplitude`` (validity of poly:/cone: profiles), ``--profile-unit``."""
    parser.add_argument("--profile", default=default, required=default is None,
                        help=PROFILE_HELP + PAIR_SETUP_HELP + (f" (default {default})" if default else ""))
    parser.add_argument("--max-amplitude", type=length_text, default=None, metavar="YMAX",
                        help="validity limit |y| <= YMAX of a cone:/poly: profile (preset's length "
                             "unit, or give one: 5mm); "
                             "default: unlimited, which the output states")
    add_profile_unit_option(parser)


def length_text(text: str) -> str:
    """Parse-time check of a length option's value (a number, optionally followed by a unit,
    e.g. ``5mm``); the text is kept, converted once the preset's units are known
    (:func:`max_amplitude_from_args`)."""
    import argparse

    from ._numbers import parse_float, split_unit

    number, _ = split_unit(text)
    try:
        parse_float(number, "value")
    except ValueError as exc:
        raise argparse.ArgumentTypeError(str(exc)) from None
    return text


def max_amplitude_from_args(args, units) -> tuple:
    """``(YMAX, said)``: ``--max-amplitude`` in ``units``' length unit (None when not given)
    and, when a unit was given, the sentence stating the conversion (for the output)."""
    text = getattr(args, "max_amplitude", None)
    if text is None:
        return None, []
    if not isinstance(text, str):  # a float set in Python
        return float(text), []
    from ..units import quantity_factor
    from ._numbers import parse_float, split_unit

    number, unit = split_unit(text)
    value = parse_float(number, "--max-amplitude")
    if not unit:
        return value, []
    try:
        f = quantity_factor(unit, {"length": 1}, units)
    except ValueError as exc:
        raise ValueError(f"--max-amplitude: {exc}") from None
    return value * f, [f"units: --max-amplitude {text} = {value * f:.6g} {units.length} (given in {unit}, "
                       f"x {f:.6g})"]


def set_units_said(args, units) -> list:
    """One sentence per ``--set NAME=VALUE`` given with a unit (``k_y=5e4N/m``), stating the
    value it became in ``units`` (for the output; the conversion itself is
    :func:`._common.overrides_from_args`')."""
    from ..units import quantity_factor
    from ..wheelset.parameters import WheelsetParameters
    from ._numbers import split_unit

    said = []
    for item in getattr(args, "overrides", ()) or ():
        name, _, value = (t.strip() for t in item.partition("="))
        number, unit = split_unit(value)
        if not unit or name not in WheelsetParameters.DIMENSIONS:
            continue
        dim = WheelsetParameters.DIMENSIONS[name]
        try:
            f = quantity_factor(unit, dim, units)
            v = float(number) * f
        except ValueError:  # refused, with its message, where the value is read
            continue
        said.append(f"units: --set {name}={value} = {v:.6g} {units.unit(dim)} (given in {unit}, x {f:.6g})")
    return said


def cli_names():
    """The :class:`~dfhunt.geometry.sources.SourceNames` of the command line: its options."""
    from ..geometry.sources import SourceNames

    return SourceNames(source="--profile", max_amplitude="--max-amplitude", unit="give --profile-unit {}",
                       normalize="pass --normalize-wheel to move it into the frame", set_value="--set",
                       set_how="--set r0=... --set l=... to change them")


def given_from_args(args) -> set:
    """The parameter names ``--set`` gives explicitly (their values win over a source's)."""
    return {item.split("=", 1)[0].strip() for item in getattr(args, "overrides", ())}


def read_source_from_args(args, params: WheelsetParameters):
    """The :class:`~dfhunt.geometry.ProfileSource` of ``--profile`` in the parameters' length unit."""
    from ..geometry.sources import profile_source

    return profile_source(args.profile, params.units.length, max_amplitude=max_amplitude_from_args(args, params.units)[0],
                          unit=getattr(args, "profile_unit", "mm"), names=cli_names())


def load_checked_profile(source, kind: str, option: str, normalize: bool = False, *,
                         how_to_fix: str = "pass --normalize-wheel to move it into the frame",
                         unit: str = "mm", duplicates: str = "raise"):
    """:func:`dfhunt.geometry.sources.load_checked_profile` with the advice in CLI words."""
    from ..geometry.sources import load_checked_profile as load

    return load(source, kind, option, normalize, how_to_fix=how_to_fix, unit=unit,
                duplicates=duplicates, names=cli_names())


def finer_pair_profiles(args, params: WheelsetParameters, factors=None):
    """The ``--profile`` wheel-rail pair's rigid contact recomputed on grids ``factors`` times
    finer than :data:`PAIR_Y_GRID_MM` (default
    :data:`dfhunt.geometry.fold_resolution.REFINEMENTS`), in the parameters' length unit, or
    None when ``--profile`` is not a pair: the tables that test which folds the pair's table
    resolves (:func:`dfhunt.wheelset.fold_check.check_fold_resolution`)."""
    import numpy as np

    from ..geometry.fold_resolution import REFINEMENTS
    from ..geometry.sources import PAIR_FLAG, pair_source, profile_source

    text = args.profile
    unit = getattr(args, "profile_unit", "mm")
    if profile_source(text, params.units.length, unit=unit).kind != "pair":
        return None
    items = [t.strip() for t in text.split(",") if t.strip()]  # checked by the base table's reading
    normalize = PAIR_FLAG in items
    spec = {k.strip().replace("_", "-"): v.strip() for k, v in (t.split("=", 1) for t in items if "=" in t)}
    got = {k: load_checked_profile(spec[k], "wheel", f"--profile {k}=", normalize, unit=unit)
           for k in ("wheel", "left-wheel") if k in spec}
    got.update({k: load_checked_profile(spec[k], "rail", f"--profile {k}=", unit=unit)
                for k in ("rail", "left-rail") if k in spec})
    lo, hi, step = PAIR_Y_GRID_MM
    out = []
    for f in (REFINEMENTS if factors is None else factors):
        h = step / f
        y = np.round(lo + h * np.arange(int(round((hi - lo) / h)) + 1), 10)
        out.append(pair_source(got["wheel"], got["rail"], left_wheel=got.get("left-wheel"),
                               left_rail=got.get("left-rail"), y=y, length_unit=params.units.length,
                               text=text).profile)
    return out

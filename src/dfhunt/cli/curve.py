"""``dfhunt curve``: the report's V_cr(Y1) scheme, one row per amplitude."""

from __future__ import annotations

from ._choices import APPENDIX_C_AMPLITUDES
from ._common import (
    check_output_option,
    add_conicity_df_option,
    add_flange_option,
    add_output_options,
    emit_result,
    add_model_options,
    flange_from_args,
    add_profile_options,
    params_from_args,
    parse_amplitudes,
    source_from_args,
    LENGTH,
    split_unit,
    unit_factor,
    units_note,
    SPEED,
)
from ._pair_creep import add_creep_coefficients_option

#: Columns of the ``curve`` table (CSV, JSON, table output), in order.
CURVE_COLUMNS = ("Y1", "alpha_e", "beta_e", "K_a", "K_g", "omega_k", "frequency", "V_cr", "psi", "F_g",
                 "valid", "reason")


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "curve", help="critical speed against limit-cycle amplitude (report Section 4)",
        description="The report's describing-function scheme: for every amplitude Y1 the describing "
                    "functions alpha_e*, K_g*, K_a* and the closed-form critical speed V_cr. A row "
                    "outside the model's validity (valid = no, with its reason) prints '-' for its "
                    "numbers in the table; the CSV and JSON keep them, flagged by valid. A run with "
                    "no valid row is refused.")
    add_model_options(p)
    add_profile_options(p)
    add_creep_coefficients_option(p)
    add_flange_option(p)
    p.add_argument("--amplitudes", default=APPENDIX_C_AMPLITUDES, metavar="START:STOP:STEP",
                   help="amplitude grid in the preset's length unit (or with a unit: 1:10:0.5mm), "
                        "STOP included when on the grid, "
                        f"or a comma list (default {APPENDIX_C_AMPLITUDES}, the Appendix C grid)")
    add_conicity_df_option(p)
    add_output_options(p)
    p.set_defaults(func=run)


def profile_note(profile) -> str:
    """A sentence stating the profile's validity interval (or that it has none)."""
    from ..studies.formatting import profile_validity_note

    return profile_validity_note(profile)


def run(args) -> int:
    check_output_option(args)
    # option values first: a malformed number is refused before the model layers are imported
    amp_text, amp_unit = split_unit(args.amplitudes)
    amps = parse_amplitudes(amp_text)
    from ..studies.checks import linear_routes_check
    from ..wheelset.closed_form import critical_speed_curve

    params = params_from_args(args)
    converted = {}  # the units given on the command line, stated in the output
    amps = amps * unit_factor(amp_unit, "--amplitudes", LENGTH, params, converted)
    params, profile, said = source_from_args(args, params)  # a pair's r0 and l, said
    flange = flange_from_args(args, params, profile)
    linear_routes_check(params, profile, flange)  # no V_cr of a model whose linear routes disagree
    curve = critical_speed_curve(params, profile, amps, conicity_df=args.conicity_df,
                                 lateral_blocks=flange)
    check_some_row_valid(curve, args.amplitudes, profile, params)
    note = (f"{profile_note(profile)}; conicity DF: {args.conicity_df}; preset: {params.name}"
            + "".join(f"; {s}" for s in said))
    if converted:
        note += f"; {units_note(converted)}"
    kmh = params.units.factor_to_si(SPEED) * 3.6
    emit_result(curve, args, note, CURVE_COLUMNS, lambda cols, units: curve_table(cols, units, kmh),
                {"converted": converted} if converted else None)
    return 0


def curve_table(cols: dict, units: dict, kmh: float) -> tuple:
    """The text table of ``curve``: ``V_cr`` also in km/h (``kmh`` km/h per unit of speed), and
    every number of an invalid row but its amplitude printed as ``-`` (its reason is kept): the
    numbers of a row outside the model's validity mean nothing.  The CSV keeps them as NaN."""
    import numpy as np

    out, units = {}, dict(units)
    for k, v in cols.items():
        out[k] = v
        if k == "V_cr":
            out["V_cr_km_h"], units["V_cr_km_h"] = np.asarray(v, dtype=float) * kmh, "km/h"
    valid = np.asarray(cols["valid"], dtype=bool)
    for k in out:
        if k not in ("Y1", "valid", "reason"):
            out[k] = [x if ok else "-" for x, ok in zip(out[k], valid)]
    return out, units


def check_some_row_valid(curve, amplitudes: str, profile, params) -> None:
    """A run with no valid row is an error naming the validity (and, when the amplitudes
    look like millimetres given to a preset in feet or metres, saying so)."""
    import math

    import numpy as np

    from ..units import length_factor

    valid = np.asarray(curve.valid, dtype=bool)
    if valid.any():
        return
    L = params.units.length
    ymax = float(profile.max_amplitude)
    Y = np.asarray(curve.Y1, dtype=float)
    text = (f"--amplitudes {amplitudes}: no valid row ({np.asarray(curve.reason)[0]}); the "
            f"amplitudes are in the preset's length unit, {L}")
    if L != "mm" and math.isfinite(ymax) and np.nanmin(Y) > max(ymax, 1.0):  # mm-like numbers
        f = length_factor("mm", L)
        if np.nanmax(Y) * f <= ymax * 1.5:
            text += (f"; as millimetres they would be {np.nanmin(Y) * f:.4g} .. {np.nanmax(Y) * f:.4g} "
                     f"{L}, inside |y| <= {ymax:g} {L}: give the unit, --amplitudes {amplitudes}mm")
    raise ValueError(text)

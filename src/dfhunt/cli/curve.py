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
)

#: Columns of the ``curve`` table (CSV, JSON, table output), in order.
CURVE_COLUMNS = ("Y1", "alpha_e", "beta_e", "K_a", "K_g", "omega_k", "frequency", "V_cr", "psi", "F_g",
                 "valid", "reason")


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "curve", help="critical speed against limit-cycle amplitude (report Section 4)",
        description="The report's describing-function scheme: for every amplitude Y1 the describing "
                    "functions alpha_e*, K_g*, K_a* and the closed-form critical speed V_cr.")
    add_model_options(p)
    add_profile_options(p)
    add_flange_option(p)
    p.add_argument("--amplitudes", default=APPENDIX_C_AMPLITUDES, metavar="START:STOP:STEP",
                   help="amplitude grid in the preset's length unit, STOP included when on the grid, "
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
    amps = parse_amplitudes(args.amplitudes)
    from ..studies.checks import linear_routes_check
    from ..wheelset.closed_form import critical_speed_curve

    params = params_from_args(args)
    params, profile, said = source_from_args(args, params)  # a pair's r0 and l, said
    flange = flange_from_args(args, params, profile)
    linear_routes_check(params, profile, flange)  # no V_cr of a model whose linear routes disagree
    curve = critical_speed_curve(params, profile, amps, conicity_df=args.conicity_df,
                                 lateral_blocks=flange)
    note = (f"{profile_note(profile)}; conicity DF: {args.conicity_df}; preset: {params.name}"
            + "".join(f"; {s}" for s in said))
    emit_result(curve, args, note, CURVE_COLUMNS)
    return 0

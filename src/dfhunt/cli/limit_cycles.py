"""``dfhunt limit-cycles``: every hunting limit cycle of the wheelset at one speed."""

from __future__ import annotations

import sys

from ._choices import HUNTING_METHODS, VEHICLE_PRESETS
from ._common import (
    add_conicity_df_option,
    add_creep_option,
    add_flange_option,
    add_model_options,
    add_profile_options,
    check_creep_option,
    creep_from_args,
    flange_from_args,
    params_from_args,
    parse_amplitudes,
    parse_float,
    print_json,
    print_table,
    LENGTH,
    SPEED,
    speed_text,
    split_unit,
    unit_factor,
    units_note,
)
from ._pair_creep import add_creep_coefficients_option, vehicle_from_args

#: Columns of the ``limit-cycles`` table (one row per cycle), in order.
LIMIT_CYCLE_COLUMNS = ("amplitude", "frequency", "stable", "yaw_amplitude", "wavelength",
                       "effective_conicity", "residual")


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "limit-cycles", help="hunting limit cycles at one speed (amplitude, frequency, stability)",
        description="All describing-function limit cycles of the wheelset at speed V whose amplitude "
                    "lies in the profile's validity interval, by one of three routes that agree to "
                    "rounding: the report's closed-form V_cr(Y) inverted, the multi-block harmonic "
                    "balance det(jwI - A(Y, V)) = 0, or the Nyquist intersection of the conicity "
                    "loop with -1/alpha_e*(Y).")
    add_model_options(p, vehicles=True)
    add_profile_options(p)
    add_creep_coefficients_option(p)
    add_flange_option(p)
    p.add_argument("--speed", required=True, metavar="V",
                   help="forward speed in the preset's units (length/time)")
    p.add_argument("--method", choices=tuple(HUNTING_METHODS), default=None,
                   help="route (default closed-form; harmonic-balance with --creep, the only route "
                        "that includes creep saturation)")
    add_conicity_df_option(p)
    add_creep_option(p)
    p.add_argument("--amplitudes", default=None, metavar="START:STOP:STEP",
                   help="bracketing grid (length unit); default 2001 points over the profile's "
                        "validity interval")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.preset in VEHICLE_PRESETS:  # the vehicle's harmonic balance
        from ._vehicle_df import run_limit_cycles

        return run_limit_cycles(args)
    # option values first: a malformed number is refused before the model layers are imported
    speed_number, speed_unit = split_unit(args.speed)
    speed = parse_float(speed_number, "--speed")
    amp_text, amp_unit = split_unit(args.amplitudes or "")
    amps = parse_amplitudes(amp_text) if args.amplitudes else None
    check_creep_option(args)
    from ..studies.checks import linear_routes_check
    from ..wheelset.hunting import hunting_limit_cycles

    params = params_from_args(args)
    converted = {}  # the units given on the command line, stated in the output
    speed *= unit_factor(speed_unit, "--speed", SPEED, params, converted)
    if amps is not None:
        amps = amps * unit_factor(amp_unit, "--amplitudes", LENGTH, params, converted)
    creep = creep_from_args(args)
    params, profile, creep, said = vehicle_from_args(args, None, params, creep)  # a pair's r0, l, creep
    said = said + ([units_note(converted)] if converted else [])
    blocks = flange_from_args(args, params, profile)
    # the centre's linear critical speed is stated below: refused when the linear routes disagree
    linear_routes_check(params, profile, blocks)
    result = hunting_limit_cycles(params, profile, speed, method=args.method,
                                  conicity_df=args.conicity_df,
                                  lateral_blocks=blocks, amplitudes=amps,
                                  creep=creep)
    if args.json:
        data = result.to_dict()
        data["note"] = creep.note
        if said:
            data["assumptions"] = said
        if converted:
            data["converted"] = converted
        print_json(data)
        return 0
    L, T = params.units.length, params.units.time
    lo, hi = result.amplitude_range
    sys.stdout.write(f"# {len(result.cycles)} limit cycle(s) at V = {speed_text(speed, params)} "
                     f"({result.method}, {args.conicity_df} conicity DF), amplitudes searched "
                     f"{lo:g}..{hi:g} {L}; {creep.note}\n")
    centre = "stable" if result.centre_stable else "unstable"
    vc = result.centre_critical_speed
    crit = (f"linear critical speed {vc:.3f} {L}/{T}" if vc == vc
            else "no linear critical speed: centred conicity <= 0")
    sys.stdout.write(f"# centred wheelset: linearly {centre} at V = {speed_text(speed, params)} ({crit}; "
                     "the profile linearised at y = 0 with its own K_g, K_a)\n")
    sys.stdout.write(f"# verdict: {result.verdict}\n")
    for sentence in said:
        sys.stdout.write(f"# {sentence}\n")
    if result.cycles:
        print_table({k: result.columns()[k] for k in LIMIT_CYCLE_COLUMNS}, result.units)
    return 0

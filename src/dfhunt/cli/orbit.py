"""``dfhunt orbit``: exact periodic orbits (hunting limit cycles) of the nonlinear equations."""

from __future__ import annotations

import sys

from ._choices import VEHICLE_PRESETS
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
    parse_range,
    print_json,
    quantity_option,
    split_unit,
    unit_factor,
    SPEED,
)
from ._pair_creep import add_creep_coefficients_option, vehicle_from_args

#: Largest number of speeds one call accepts (each costs a few shootings).
MAX_ORBIT_SPEEDS = 500


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "orbit", help="exact periodic orbits with Floquet stability (ground truth for the DF)",
        description="Exact periodic orbits of the nonlinear wheelset equations (report Section 2) "
                    "at speed V, by shooting with Floquet multipliers, started from the "
                    "describing-function limit cycles. The time-domain model has no series track "
                    "spring: k_track is taken as inf.")
    add_model_options(p, vehicles=True)
    add_profile_options(p)
    add_creep_coefficients_option(p)
    add_flange_option(p)
    p.add_argument("--speed", required=True, metavar="V",
                   help="forward speed (preset's length/time, or give a unit: 200km/h, 55m/s), or START:STOP:STEP / a comma list for a sweep "
                        "(progress on stderr)")
    add_conicity_df_option(p, default="both", allow_both=True,
                           purpose="the variant whose limit cycles start the shooting")
    add_creep_option(p)
    p.add_argument("--branch", default=None, metavar="VMIN:VMAX",
                   help="continue the orbit family in speed (pseudo-arclength, through the fold) "
                        "from the smallest orbit at --speed, within VMIN..VMAX (preset's speed unit, or give "
                        "one: 160:210km/h); progress on stderr")
    p.add_argument("--json", action="store_true", help="print JSON instead of a table")
    p.set_defaults(func=run)


def _branch_range(args, params, converted) -> tuple:
    """``--branch VMIN:VMAX`` (a unit after it, or the preset's speed unit), checked."""
    if "," in args.speed or ":" in args.speed:
        raise ValueError("--branch needs a single --speed (the starting speed of the continuation)")
    L, T = params.units.length, params.units.time
    text, unit = split_unit(args.branch)  # VMIN:VMAX, with a unit after it (150:250km/h) or not
    parts = text.split(":")
    if len(parts) != 2:
        raise ValueError(f"--branch expects VMIN:VMAX ({L}/{T}); got {args.branch!r}")
    f = unit_factor(unit, "--branch", SPEED, params, converted)
    lo, hi = (parse_range(x, "--branch")[0] * f for x in parts)
    if not 0 < lo < hi:
        raise ValueError(f"--branch: need 0 < VMIN < VMAX; got {lo:g}:{hi:g}")
    return lo, hi


def _progress(L, T):
    """The progress lines on stderr: one per continuation point, or per speed of a sweep."""
    def progress(stage, info):
        if stage == "branch":
            count, orbit = info
            print(f"dfhunt orbit: continuation point {count}: V = {orbit.parameter:.6g} {L}/{T}, "
                  f"amplitude {orbit.max_abs(0):.5g} {L}", file=sys.stderr, flush=True)
        else:
            i, n, V, found = info
            print(f"dfhunt orbit: V = {V:g} {L}/{T} ({i + 1}/{n}): {found} orbit(s)",
                  file=sys.stderr, flush=True)
    return progress


def run(args) -> int:
    if args.preset in VEHICLE_PRESETS:  # the vehicle's exact orbits from its DF cycles
        from ._vehicle_df import run_orbit

        return run_orbit(args)
    # option values first: a malformed number is refused before the model layers are imported
    speeds, speed_unit = quantity_option(args.speed, "--speed", parse_range)
    if speeds.size > MAX_ORBIT_SPEEDS:
        raise ValueError(f"--speed: {speeds.size} speeds requested; at most {MAX_ORBIT_SPEEDS} per call")
    check_creep_option(args)
    from ..studies.formatting import orbit_text
    from ..studies.orbits import orbit_analysis
    from ..wheelset.model import HuntingModel

    params = params_from_args(args)
    converted = {}  # the units given on the command line, stated in the output
    speeds = speeds * unit_factor(speed_unit, "--speed", SPEED, params, converted)
    creep = creep_from_args(args)
    params, profile, creep, said = vehicle_from_args(args, None, params, creep)  # a pair's r0, l, creep
    blocks = flange_from_args(args, params, profile)
    branch = _branch_range(args, params, converted) if args.branch else None
    a = orbit_analysis(HuntingModel(params, profile, blocks, creep), speeds,
                       conicity_df=args.conicity_df, branch=branch, assumptions=said,
                       converted=converted, progress=_progress(params.units.length, params.units.time))
    if args.json:
        print_json(a.to_dict())
        return 0
    sys.stdout.write(orbit_text(a))
    return 0

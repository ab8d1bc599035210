"""``dfhunt orbit``: exact periodic orbits (hunting limit cycles) of the nonlinear equations."""

from __future__ import annotations

import math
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
    print_table,
    quantity_option,
    speed_text,
    split_unit,
    unit_factor,
    units_note,
    SPEED,
)
from ._pair_creep import add_creep_coefficients_option, vehicle_from_args

#: Columns of the ``orbit`` table (one row per orbit), in order.
ORBIT_COLUMNS = ("speed", "amplitude", "yaw_amplitude", "frequency", "stable",
                 "max_nontrivial_modulus", "trivial_multiplier_error", "guess")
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


def _branch(args, params, profile, blocks, L, T, V0, creep=None, converted=None):
    from ..wheelset import orbit_branch

    if "," in args.speed or ":" in args.speed:
        raise ValueError("--branch needs a single --speed (the starting speed of the continuation)")
    text, unit = split_unit(args.branch)  # VMIN:VMAX, with a unit after it (150:250km/h) or not
    parts = text.split(":")
    if len(parts) != 2:
        raise ValueError(f"--branch expects VMIN:VMAX ({L}/{T}); got {args.branch!r}")
    f = unit_factor(unit, "--branch", SPEED, params, converted)
    lo, hi = (parse_range(x, "--branch")[0] * f for x in parts)
    if not 0 < lo < hi:
        raise ValueError(f"--branch: need 0 < VMIN < VMAX; got {lo:g}:{hi:g}")

    def progress(count, orbit):
        print(f"dfhunt orbit: continuation point {count}: V = {orbit.parameter:.6g} {L}/{T}, "
              f"amplitude {orbit.max_abs(0):.5g} {L}", file=sys.stderr, flush=True)

    variant = "sidf" if args.conicity_df == "both" else args.conicity_df
    return orbit_branch(params, profile, (lo, hi), start_speed=V0, conicity_df=variant,
                        lateral_blocks=blocks, progress=progress, creep=creep)


def _branch_verdict(params, profile, blocks, br) -> dict:
    """The centre's linear stability at every speed of a branch, and a sentence saying what it means."""
    from ..wheelset.orbits import rigid_track
    from ..wheelset.verdict import centre_stability

    L, T = params.units.length, params.units.time
    c = centre_stability(rigid_track(params), profile, br.speed, lateral_blocks=blocks)
    vc = c.critical_speed
    if vc == vc:
        where = f"is linearly stable below {vc:.3f} {L}/{T} and unstable above"
    else:
        where = (f"is linearly {'stable' if bool(c.stable.ravel()[0]) else 'unstable'} at every "
                 "speed (centred conicity <= 0)")
    return {
        "centre_stable": [bool(x) for x in c.stable], "centre_critical_speed": vc,
        "verdict": (f"the centred wheelset (rigid track) {where}: a stable orbit where the centre "
                    "is unstable is hunting, an "
                    "unstable orbit where the centre is stable bounds its basin (larger disturbances "
                    "grow); `dfhunt orbit --speed V` gives the verdict at one speed"),
    }


def run(args) -> int:
    if args.preset in VEHICLE_PRESETS:  # the vehicle's exact orbits from its DF cycles
        from ._vehicle_df import run_orbit

        return run_orbit(args)
    # option values first: a malformed number is refused before the model layers are imported
    speeds, speed_unit = quantity_option(args.speed, "--speed", parse_range)
    if speeds.size > MAX_ORBIT_SPEEDS:
        raise ValueError(f"--speed: {speeds.size} speeds requested; at most {MAX_ORBIT_SPEEDS} per call")
    check_creep_option(args)
    from ..wheelset import periodic_orbits

    params = params_from_args(args)
    converted = {}  # the units given on the command line, stated in the output
    speeds = speeds * unit_factor(speed_unit, "--speed", SPEED, params, converted)
    creep = creep_from_args(args)
    params, profile, creep, said = vehicle_from_args(args, None, params, creep)  # a pair's r0, l, creep
    blocks = flange_from_args(args, params, profile)
    L, T = params.units.length, params.units.time
    orbits, failures, extra, verdicts = [], [], {}, []
    if args.branch:
        br = _branch(args, params, profile, blocks, L, T, float(speeds[0]), creep, converted)
        orbits = list(br.orbits)
        speeds = br.speed
        extra = {"stop_reasons": list(br.stop_reasons), **_branch_verdict(params, profile, blocks, br)}
    for i, V in enumerate(speeds if not args.branch else ()):
        res = periodic_orbits(params, profile, float(V), conicity_df=args.conicity_df,
                              lateral_blocks=blocks, creep=creep)
        orbits += list(res.orbits)
        failures += [f"V={V:g}: {f}" for f in res.failures]
        verdicts.append({"speed": float(V), "centre_stable": res.centre_stable,
                         "centre_critical_speed": res.centre_critical_speed,
                         "regime": res.regime, "verdict": res.verdict})
        if speeds.size > 1:
            print(f"dfhunt orbit: V = {V:g} {L}/{T} ({i + 1}/{speeds.size}): "
                  f"{len(res.orbits)} orbit(s)", file=sys.stderr, flush=True)
    note = f"time-domain model: no series track spring (k_track = inf); {creep.note}"
    if not math.isinf(params.k_track):
        note += f"; the preset's k_track = {params.k_track:g} {params.unit_of('k_track')} is ignored"
    note += "".join(f"; {s}" for s in said)
    if converted:
        note += f"; {units_note(converted)}"
    if args.json:
        units = {"speed": f"{L}/{T}", "amplitude": L, "yaw_amplitude": "rad",
                 "frequency": f"rad/{T}", "period": T, "floquet_multipliers": "1",
                 "max_nontrivial_modulus": "1", "trivial_multiplier_error": "1",
                 "initial_state": {"y": L, "y_dot": f"{L}/{T}", "psi": "rad", "psi_dot": f"rad/{T}"}}
        units["centre_critical_speed"] = f"{L}/{T}"
        single = verdicts[0] if len(verdicts) == 1 else {}
        print_json({"orbits": [o.summary() for o in orbits], "speeds": speeds,
                    "conicity_df": args.conicity_df, "failures": failures, "note": note, **extra,
                    "creep": creep.to_dict(), **({"converted": converted} if converted else {}),
                    **{k: v for k, v in single.items() if k != "speed"},
                    **({"verdicts": verdicts} if verdicts else {}),
                    "params": params.to_dict(), "profile": profile.to_dict(), "units": units})
        return 0
    source = ("both describing functions" if args.conicity_df == "both"
              else f"the '{args.conicity_df}' describing function")
    sys.stdout.write(f"# {len(orbits)} periodic orbit(s); {note}; started from {source}\n")
    if orbits:
        cols = {k: [getattr(o, k) for o in orbits] for k in ORBIT_COLUMNS}
        units = dict(orbits[0].units)
        kmh = params.units.factor_to_si(SPEED) * 3.6  # the speed in km/h too (the text table only)
        cols = {**{k: cols[k] for k in ("speed",)}, "speed_km_h": [v * kmh for v in cols["speed"]],
                **{k: v for k, v in cols.items() if k != "speed"}}
        units["speed_km_h"] = "km/h"
        print_table(cols, units)
    for v in verdicts:
        centre = "stable" if v["centre_stable"] else "unstable"
        vc = v["centre_critical_speed"]
        crit = (f"linear critical speed {vc:.3f} {L}/{T}" if vc == vc
                else "no linear critical speed: centred conicity <= 0")
        sys.stdout.write(f"# V = {speed_text(v['speed'], params)}: centred wheelset linearly {centre} ({crit}, "
                         f"rigid track); verdict: {v['verdict']}\n")
    if "verdict" in extra:
        sys.stdout.write(f"# {extra['verdict']}\n")
    for f in failures:
        sys.stdout.write(f"# not converged: {f}\n")
    for r in extra.get("stop_reasons", ()):
        sys.stdout.write(f"# continuation ended: {r}\n")
    return 0

"""``dfhunt linear``: linear critical speed of the centred wheelset, on a cone or a linearised profile."""

from __future__ import annotations

from ._choices import LINEAR_METHODS
from ._common import (
    PROFILE_HELP,
    add_model_options,
    add_profile_unit_option,
    params_from_args,
    parse_float,
    print_json,
)
from ._profiles import PAIR_SETUP_HELP

DEFAULT_CONICITY = 0.05


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "linear", help="linear critical speed on a cone (report Section 3) or a linearised profile",
        description="Critical speed, oscillation frequency at the stability boundary and kinematic "
                    "frequency V/beta of the centred wheelset. Two models: --conicity ALPHA is the "
                    "report's Section 3 cone without gravitational stiffness (184.160 ft/s for "
                    "garg-base, 0.05); --profile PROF linearises the profile at y = 0 with its own "
                    "gravitational stiffnesses K_g (in series with k_track) and K_a, the limit "
                    "Y1 -> 0 of the `curve` scheme (184.258 ft/s for cone:0.05, the report's text "
                    "value 184.26). All three routes "
                    f"({', '.join(LINEAR_METHODS)}) are computed and cross-checked.")
    add_model_options(p)
    model = p.add_mutually_exclusive_group()
    model.add_argument("--conicity", default=None, metavar="ALPHA",
                       help=f"cone conicity, Section 3 model with K_g = K_a = 0 (dimensionless; "
                            f"default {DEFAULT_CONICITY}, the report's 1 in 20)")
    model.add_argument("--profile", default=None,
                       help="linearise this profile at y = 0 with its own K_g, K_a: " + PROFILE_HELP
                       + PAIR_SETUP_HELP)
    p.add_argument("--max-amplitude", type=float, default=None, metavar="YMAX",
                   help="validity limit of a cone:/poly: --profile (length unit; not used by the "
                        "linearisation)")
    add_profile_unit_option(p)
    p.add_argument("--method", choices=list(LINEAR_METHODS), default="eigenvalues",
                   help="route whose numbers are reported (default eigenvalues)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(func=run)


def run(args) -> int:
    # option values first: a malformed number is refused before the model layers are imported
    alpha = None
    if args.profile is None:
        alpha = parse_float(args.conicity if args.conicity is not None else str(DEFAULT_CONICITY),
                            "--conicity")
    from ..wheelset.linear import linear_cross_check
    from ._common import source_from_args

    params = params_from_args(args)
    # every route, refused when they disagree: a number the cross-check contradicts is never printed
    if args.profile is not None:
        params, profile, said = source_from_args(args, params)  # a pair's r0 and l, said
        results, _ = linear_cross_check(params, profile=profile)
    else:
        results, _ = linear_cross_check(params, alpha)
        said = []
    r = results[args.method]
    if args.json:
        data = r.to_dict()
        data["preset"] = params.name
        data["parameters"] = params.to_dict()
        data["cross_check"] = {m: x.critical_speed for m, x in results.items()}
        if said:
            data["assumptions"] = said
        print_json(data)
        return 0
    u = r.units
    surface = (f"cone conicity {alpha:g}" if args.profile is None else f"profile {r.profile}")
    print(f"wheelset: {params.name or 'custom'} ({params.units.name} units), {surface}")
    for sentence in said:
        print(f"assumes: {sentence}")
    print(f"model: {r.model} — {r.model_description}")
    if r.stable_at_all_speeds:
        print("stable at every speed: no linear critical speed")
        return 0
    spread = max(abs(x.critical_speed - r.critical_speed) for x in results.values())
    print(f"linear critical speed     {r.critical_speed:.3f} {u['critical_speed']}")
    print(f"oscillation frequency     {r.oscillation_frequency:.3f} {u['oscillation_frequency']}  (imaginary eigenvalue at the boundary)")
    print(f"kinematic frequency V/beta {r.kinematic_frequency:.3f} {u['kinematic_frequency']}")
    print(f"routes agree to           {spread / r.critical_speed:.1e} (relative; {', '.join(results)})")
    if args.profile is None:
        print("(the other linear model: `dfhunt linear --profile cone:ALPHA` adds the cone's own "
              "gravitational stiffnesses K_g, K_a)")
    return 0

"""``dfhunt linear``: linear critical speed of the wheelset on a cone."""

from __future__ import annotations

from ._choices import LINEAR_METHODS
from ._common import add_model_options, params_from_args, parse_float, print_json

DEFAULT_CONICITY = 0.05


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "linear", help="linear critical speed on a cone (report Section 3)",
        description="Critical speed, oscillation frequency at the stability boundary and kinematic "
                    "frequency V/beta of the wheelset on a straight cone. All three routes "
                    f"({', '.join(LINEAR_METHODS)}) are computed and cross-checked.")
    add_model_options(p)
    p.add_argument("--conicity", default=str(DEFAULT_CONICITY), metavar="ALPHA",
                   help=f"cone conicity (dimensionless; default {DEFAULT_CONICITY}, the report's 1 in 20)")
    p.add_argument("--method", choices=list(LINEAR_METHODS), default="eigenvalues",
                   help="route whose numbers are reported (default eigenvalues)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(func=run)


def run(args) -> int:
    # option values first: a malformed number is refused before the model layers are imported
    alpha = parse_float(args.conicity, "--conicity")
    from ..wheelset.linear import LINEAR_METHODS, linear_stability

    params = params_from_args(args)
    results = {m: linear_stability(params, alpha, method=m) for m in LINEAR_METHODS}
    r = results[args.method]
    spread = max(abs(x.critical_speed - r.critical_speed) for x in results.values())
    if args.json:
        data = r.to_dict()
        data["preset"] = params.name
        data["parameters"] = params.to_dict()
        data["cross_check"] = {m: x.critical_speed for m, x in results.items()}
        print_json(data)
        return 0
    u = r.units
    print(f"wheelset: {params.name or 'custom'} ({params.units.name} units), cone conicity {alpha:g}")
    if r.stable_at_all_speeds:
        print("stable at every speed: no linear critical speed")
        return 0
    print(f"linear critical speed     {r.critical_speed:.3f} {u['critical_speed']}")
    print(f"oscillation frequency     {r.oscillation_frequency:.3f} {u['oscillation_frequency']}  (imaginary eigenvalue at the boundary)")
    print(f"kinematic frequency V/beta {r.kinematic_frequency:.3f} {u['kinematic_frequency']}")
    print(f"routes agree to           {spread / r.critical_speed:.1e} (relative; {', '.join(LINEAR_METHODS)})")
    return 0

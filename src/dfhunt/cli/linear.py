"""``dfhunt linear``: linear critical speed of the centred wheelset, on a cone or a linearised profile."""

from __future__ import annotations

from ._choices import LINEAR_METHODS, VEHICLE_PRESETS
from ._common import (
    PROFILE_HELP,
    add_model_options,
    add_profile_unit_option,
    params_from_args,
    parse_float,
    print_json,
)
from ._pair_creep import add_creep_coefficients_option
from ._profiles import PAIR_SETUP_HELP, length_text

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
                    f"({', '.join(LINEAR_METHODS)}) are computed and cross-checked. A vehicle preset "
                    f"({', '.join(VEHICLE_PRESETS)}) puts the cone or the profile on every wheelset; "
                    "its routes are the eigenvalues and Routh-Hurwitz of its characteristic "
                    "polynomial (the closed form is the single wheelset's quartic).")
    add_model_options(p, vehicles=True)
    model = p.add_mutually_exclusive_group()
    model.add_argument("--conicity", default=None, metavar="ALPHA",
                       help=f"cone conicity, Section 3 model with K_g = K_a = 0 (dimensionless; "
                            f"default {DEFAULT_CONICITY}, the report's 1 in 20)")
    model.add_argument("--profile", default=None,
                       help="linearise this profile at y = 0 with its own K_g, K_a: " + PROFILE_HELP
                       + PAIR_SETUP_HELP)
    p.add_argument("--max-amplitude", type=length_text, default=None, metavar="YMAX",
                   help="validity limit of a cone:/poly: --profile (preset's length unit, or give one: "
                        "5mm; not used by the "
                        "linearisation)")
    add_profile_unit_option(p)
    add_creep_coefficients_option(p)
    p.add_argument("--method", choices=list(LINEAR_METHODS), default="eigenvalues",
                   help="route whose numbers are reported (default eigenvalues)")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.set_defaults(func=run)


def run(args) -> int:
    if args.preset in VEHICLE_PRESETS:
        return _run_vehicle(args)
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
    print(f"linear critical speed     {r.critical_speed:.3f} {u['critical_speed']} "
          f"({r.critical_speed * _kmh(params):.2f} km/h)")
    print(f"oscillation frequency     {r.oscillation_frequency:.3f} {u['oscillation_frequency']}  (imaginary eigenvalue at the boundary)")
    print(f"kinematic frequency V/beta {r.kinematic_frequency:.3f} {u['kinematic_frequency']}")
    print(f"routes agree to           {spread / r.critical_speed:.1e} (relative; {', '.join(results)})")
    if args.profile is None:
        print("(the other linear model: `dfhunt linear --profile cone:ALPHA` adds the cone's own "
              "gravitational stiffnesses K_g, K_a)")
    return 0


def _run_vehicle(args) -> int:
    """``dfhunt linear --preset VEHICLE``: the cone or the profile on every wheelset."""
    if args.method == "closed-form":
        raise ValueError("--method closed-form is the single wheelset's quartic (report Section 3); "
                         f"a vehicle ({args.preset}) has --method eigenvalues or routh-hurwitz")
    alpha = None
    if args.profile is None:
        alpha = parse_float(args.conicity if args.conicity is not None else str(DEFAULT_CONICITY),
                            "--conicity")
    from ..vehicle import get_vehicle, vehicle_linear_cross_check
    from ._vehicle_df import vehicle_overrides, vehicle_source

    vehicle = get_vehicle(args.preset)
    changes = vehicle_overrides(args, vehicle)
    vehicle = vehicle.replace(**changes) if changes else vehicle
    said = []
    if args.profile is not None:
        vehicle, profile, said = vehicle_source(args, vehicle)
        results = vehicle_linear_cross_check(vehicle, profile=profile)
    else:
        results = vehicle_linear_cross_check(vehicle, alpha)
    r = results[args.method]
    if args.json:
        data = r.to_dict()
        data["preset"] = vehicle.name
        data["profile"] = args.profile
        data["critical_speed_km_h"] = r.critical_speed * _kmh(vehicle)
        data["parameters"] = dict(vehicle.parameters)
        data["parameter_units"] = _parameter_units(vehicle)
        data["cross_check"] = {m: results[m].critical_speed for m in ("eigenvalues", "routh-hurwitz")}
        data["relative_spread"] = results["spread"]
        if said:
            data["assumptions"] = said
        print_json(data)
        return 0
    _print_vehicle(vehicle, r, results["spread"], alpha, said)
    return 0


def _kmh(vehicle) -> float:
    """Factor from the vehicle's speed unit to km/h."""
    return vehicle.units.factor_to_si({"length": 1, "time": -1}) * 3.6


def _parameter_units(vehicle) -> dict:
    from ..vehicle import COOPERRIDER_UNITS

    return {k: COOPERRIDER_UNITS.get(k, "") for k in vehicle.parameters}


def _print_vehicle(vehicle, r, spread, alpha, said) -> None:
    import cmath
    import math

    u = r.units
    surface = (f"cone conicity {alpha:g} on every wheelset" if alpha is not None
               else f"profile linearised at y = 0 on every wheelset (K_g {r.lateral_stiffness[0]:.6g} "
                    f"{u['lateral_stiffness']}, K_a {r.yaw_stiffness[0]:.6g} {u['yaw_stiffness']})")
    print(f"vehicle: {vehicle.name} ({vehicle.units.name} units, {r.order} states, "
          f"{vehicle.n_wheelsets} wheelsets), {surface}")
    for sentence in said:
        print(f"assumes: {sentence}")
    if r.kind not in ("hopf", "divergence"):
        print(f"no linear critical speed: {r.kind} ({u['critical_speed']})")
        return
    V = r.critical_speed
    print(f"linear critical speed     {V:.3f} {u['critical_speed']} ({V * _kmh(vehicle):.2f} km/h), {r.kind}")
    print(f"oscillation frequency     {r.oscillation_frequency:.3f} {u['oscillation_frequency']}")
    if alpha is not None:
        print(f"kinematic frequency       {r.kinematic_frequency:.3f} {u['kinematic_frequency']} "
              f"(wheelset), {r.rigid_bogie_frequency:.3f} (rigid bogie)")
    print(f"routes agree to           {spread:.1e} (relative; eigenvalues, routh-hurwitz)")
    if r.mode_shape:
        shape = ", ".join(f"{q} {abs(z):.3g}/{math.degrees(cmath.phase(z)):+.0f}deg"
                          for q, z in r.mode_shape.items())
        print(f"mode shape (per y_1)      {shape}")

"""``dfhunt contact``: rigid contact geometry of a wheelset on two rails, one row per lateral displacement."""

from __future__ import annotations

import math
import re

from ._choices import CONTACT_SETUP_DEFAULTS, LATERAL_REFERENCES
from ._common import (
    add_output_options,
    add_profile_unit_option,
    check_output_option,
    emit_result,
    load_checked_profile,
    parse_float,
    parse_range,
)

DEFAULT_Y = "-8:8:0.1"
#: Most lateral displacements of ``--y``: the rigid contact scans the whole wheel profile for
#: each (about 1.7 ms per displacement here, so 100,000 take about 3 minutes).
MAX_CONTACT_POINTS = 100_000
CONTACT_COLUMNS = ("y", "delta_r", "r_right", "r_left", "contact_angle_right", "contact_angle_left",
                 "y_wheel_right", "y_wheel_left", "valid", "reason")
#: Columns ``--load`` adds (each ``_right`` and ``_left``; dfhunt.geometry.ContactPatches): on a
#: two-point contact ``f11``, ``f22`` are the wheel's (both patches'), ``second_*`` the competing point's.
LOAD_QUANTITIES = ("normal_load", "a", "b", "p0", "f11", "f22", "f23", "second_normal_load", "second_a",
                   "second_b", "second_p0", "second_f23")
LOAD_COLUMNS = tuple(f"{q}_{s}" for q in LOAD_QUANTITIES for s in ("right", "left")) + (
    "patch_valid", "patch_reason")
#: Young's modulus (Pa) and Poisson's ratio of steel, the defaults of --youngs-modulus and
#: --poisson (dfhunt.contact_mechanics.STEEL_YOUNGS_MODULUS / STEEL_POISSON; kept in step by
#: tests/cli/test_cli_contact_load.py, so that building the parser imports no compute code).
STEEL_DEFAULTS = (2.1e11, 0.28)


def parse_inclination(text: str) -> float:
    """Rail inclination: ``1:40`` (ratio), ``0`` or an angle in rad."""
    t = text.strip()
    if ":" in t:
        a, b = t.split(":", 1)
        num, den = parse_float(a, "--rail-inclination"), parse_float(b, "--rail-inclination")
        if den == 0:
            raise ValueError("--rail-inclination: the ratio's denominator must not be 0 (e.g. 1:40)")
        return math.atan(num / den)
    return parse_float(t, "--rail-inclination")


#: Built-in profile names, for the help texts (dfhunt.geometry.builtin.PROFILE_DATA; kept in step
#: by tests/cli/test_cli_geometry.py, so that building the parser imports no geometry code).
BUILTIN_WHEELS = ("s1002", "worn-high-mileage", "en15302-r-uic519-a", "en15302-r-uic519-b")
BUILTIN_RAILS = ("uic60", "uic60-upright", "en15302-s-uic519-a")


def add_geometry_options(p, *, wheel_required: bool = True) -> None:
    """Profile files and the contact set-up (shared with ``dfhunt conicity``)."""
    p.add_argument("--wheel", required=wheel_required, metavar="FILE|NAME",
                   help="right (and left) wheel profile: SIMPACK .prw or two-column y z text (mm), or "
                        f"a built-in name ({', '.join(BUILTIN_WHEELS)}); an existing file wins over "
                        "a name")
    p.add_argument("--left-wheel", metavar="FILE|NAME", help="left wheel profile if different")
    p.add_argument("--rail", required=wheel_required, metavar="FILE|NAME",
                   help="rail profile (both rails): SIMPACK .prr or two-column y z text (mm), or a "
                        f"built-in name ({', '.join(BUILTIN_RAILS)})")
    p.add_argument("--left-rail", metavar="FILE|NAME", help="left rail profile if different")
    add_profile_unit_option(p)
    p.add_argument("--normalize-wheel", action="store_true",
                   help="move the wheel profile(s) into the standard frame: flange inboard, origin "
                        "70 mm from the flange back, z(0) = 0 (e.g. for measured wheels); a wheel "
                        "file found in another frame is refused without it")
    p.add_argument("--drop-duplicates", action="store_true", help="drop repeated profile points")
    g = p.add_argument_group("contact set-up (defaults: EN 15302 reference set-up)")
    g.add_argument("--gauge", type=float, default=CONTACT_SETUP_DEFAULTS["gauge"], help="track gauge [mm] (default %(default)s)")
    g.add_argument("--gauge-depth", type=float, default=CONTACT_SETUP_DEFAULTS["gauge_depth"],
                   help="depth of the gauge points below the top of rail [mm] (default %(default)s)")
    g.add_argument("--flange-back-spacing", type=float, default=CONTACT_SETUP_DEFAULTS["flange_back_spacing"],
                   help="distance between the flange backs [mm] (default %(default)s)")
    g.add_argument("--wheel-radius", type=float, default=CONTACT_SETUP_DEFAULTS["radius_right"],
                   help="wheel radius on the measuring circle, both wheels [mm] (default %(default)s)")
    g.add_argument("--left-wheel-radius", type=float, default=None,
                   help="left wheel radius if different [mm]")
    g.add_argument("--rail-inclination", default="0",
                   help="cant added to the rail data: 1:40 or an angle in rad; 0 takes the data as "
                        "installed (default 0)")
    g.add_argument("--roll", action="store_true", help="solve the wheelset roll angle")
    g.add_argument("--lateral-reference", choices=sorted(LATERAL_REFERENCES), default="axle",
                   help="with --roll: y is the axle centre's displacement or that at rail level "
                        "(default axle)")
    g.add_argument("--knife-edge", action="store_true", help="knife-edge rails (the report's assumption)")


def pair_from_args(args) -> dict:
    """The wheels, rails and contact set-up named in ``args``: keyword arguments of
    :func:`~dfhunt.geometry.contact_geometry` and :func:`~dfhunt.geometry.pair_source`
    (``wheel``, ``rail``, ``left_wheel``, ``left_rail``, ``setup``).

    A wheel found in another frame than dfhunt's (mirrored, origin not on the measuring circle;
    :func:`dfhunt.geometry.frame.check_frame`) is refused naming ``--normalize-wheel``; with it,
    the normalisation is recorded in the profile's ``notes``.
    """
    from ..geometry import ContactSetup

    kw = {"unit": args.profile_unit, "duplicates": "drop" if args.drop_duplicates else "raise"}

    def wheel(source, option):
        return load_checked_profile(source, "wheel", option, args.normalize_wheel, **kw)

    def rail_of(source, option):
        if args.knife_edge:  # the rail is not used
            from ..geometry.builtin import load_profile

            return load_profile(source, kind="rail", **kw)
        return load_checked_profile(source, "rail", option, **kw)

    setup = ContactSetup(
        gauge=args.gauge, gauge_depth=args.gauge_depth, flange_back_spacing=args.flange_back_spacing,
        radius_right=args.wheel_radius,
        radius_left=args.wheel_radius if args.left_wheel_radius is None else args.left_wheel_radius,
        rail_inclination=parse_inclination(args.rail_inclination), roll=args.roll,
        knife_edge=args.knife_edge, lateral_reference=args.lateral_reference,
    )
    return {"wheel": wheel(args.wheel, "--wheel"),
            "left_wheel": wheel(args.left_wheel, "--left-wheel") if args.left_wheel else None,
            "rail": rail_of(args.rail, "--rail"),
            "left_rail": rail_of(args.left_rail, "--left-rail") if args.left_rail else None,
            "setup": setup}


def contact_from_args(args, y=None):
    """The ContactGeometry of the files (or built-in names) and set-up named in ``args``
    (:func:`pair_from_args`) on ``y`` (mm; default that of :func:`~dfhunt.geometry.contact_geometry`)."""
    from ..geometry.contact import DEFAULT_Y_GRID, contact_geometry

    pair = pair_from_args(args)
    return contact_geometry(pair.pop("wheel"), pair.pop("rail"), DEFAULT_Y_GRID if y is None else y, **pair)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "contact", help="rigid wheel-rail contact geometry: Delta_r(y), rolling radii, contact angles",
        description="Rigid contact geometry of a wheelset on two rails for every lateral displacement "
                    "y (mm): rolling radii, Delta_r = r_right - r_left, contact angles, contact "
                    "points and their jumps. Defaults reproduce the EN 15302 reference set-up.")
    add_geometry_options(p)
    # let "--y -8:8:0.1" through: values starting with "-<digit>" are values, not options
    # (argparse's own matcher accepts only plain negative numbers; no option here looks like one)
    p._negative_number_matcher = re.compile(r"^-\d|^-\.\d")
    p.add_argument("--y", default=DEFAULT_Y, metavar="START:STOP:STEP",
                   help=f"lateral displacements [mm], STOP included, or a comma list (default {DEFAULT_Y})")
    add_load_options(p)
    add_output_options(p)
    p.set_defaults(func=run)


def add_load_options(p) -> None:
    """``--load`` (axle load, N) and the material of wheel and rail."""
    g = p.add_argument_group("contact patches (Hertz, Kalker's creep coefficients)")
    g.add_argument("--load", metavar="W", default=None,
                   help="axle load [N]: adds each wheel's normal load, Hertz's semi-axes a (rolling "
                        "direction) and b, maximum pressure p0 and Kalker's creep coefficients f11, "
                        "f22, f23 to the table")
    g.add_argument("--youngs-modulus", metavar="E", default=None,
                   help=f"with --load: Young's modulus of wheel and rail [Pa] (default steel, "
                        f"{STEEL_DEFAULTS[0]:g})")
    g.add_argument("--poisson", metavar="NU", default=None,
                   help=f"with --load: Poisson's ratio of wheel and rail, 0 .. 0.5 (default steel, "
                        f"{STEEL_DEFAULTS[1]:g})")


def _load_args(args):
    """``(W, E, nu)`` from ``--load``, ``--youngs-modulus``, ``--poisson``, each checked (one line)."""
    if args.load is None:
        if args.youngs_modulus is not None or args.poisson is not None:
            raise ValueError("--youngs-modulus and --poisson need --load W (the axle load, N)")
        return None
    W = parse_float(args.load, "--load")
    if not (math.isfinite(W) and W > 0):
        raise ValueError(f"--load must be a finite axle load > 0 in N (e.g. 160e3); got {args.load}")
    E = STEEL_DEFAULTS[0] if args.youngs_modulus is None else parse_float(args.youngs_modulus,
                                                                          "--youngs-modulus")
    nu = STEEL_DEFAULTS[1] if args.poisson is None else parse_float(args.poisson, "--poisson")
    from ..contact_mechanics import check_material

    try:
        check_material(E, nu)
    except ValueError as exc:
        raise ValueError(str(exc).replace("`youngs_modulus`", "--youngs-modulus")
                         .replace("`poisson`", "--poisson")) from None
    return W, E, nu


def run(args) -> int:
    check_output_option(args)
    y = parse_range(args.y, "--y", max_points=MAX_CONTACT_POINTS)
    load = _load_args(args)
    g = contact_from_args(args, y)
    jumps = ", ".join(f"{j['side']} {j['y_from']:g}->{j['y_to']:g} mm" for j in g.jumps) or "none"
    note = (f"wheel {g.wheel_right}/{g.wheel_left} on rail {g.rail_right}; gauge {g.setup.gauge:g} mm; "
            f"roll {'on' if g.setup.roll else 'off'}; knife edge {'on' if g.setup.knife_edge else 'off'}; "
            f"contact-point jumps: {jumps}" + "".join(f"; {n}" for n in g.notes))
    if load is None:
        emit_result(g, args, note, CONTACT_COLUMNS)
        return 0
    from ..geometry import contact_patches
    from ..results import TabularResult

    W, E, nu = load
    patches = contact_patches(g, W, E, nu)
    bad = int((~patches.patch_valid).sum())
    note += (f"; axle load {W:g} N, Young's modulus {E:g} Pa, Poisson's ratio {nu:g} (wheel and rail); "
             + "; ".join(patches.assumptions) + f"; {bad} row(s) without a Hertz patch (patch_reason)")
    cols = {**g.columns(), **{k: patches.columns()[k] for k in LOAD_COLUMNS}}
    units = {**g.units, **{k: patches.units[k] for k in LOAD_COLUMNS}}

    class ContactWithPatches(TabularResult):  # the contact table and its patches, side by side
        def columns(self):
            return cols

        def to_dict(self):
            data = g.to_dict()
            data["columns"] = {**data["columns"], **patches.to_dict()["columns"]}
            data["columns"] = {k: data["columns"][k] for k in cols}
            data["units"] = units
            data.update(axle_load=W, youngs_modulus=E, poisson=nu,
                        assumptions=list(patches.assumptions))
            return data

    table = ContactWithPatches()
    table.units = units
    emit_result(table, args, note, CONTACT_COLUMNS + LOAD_COLUMNS[:-1])
    return 0

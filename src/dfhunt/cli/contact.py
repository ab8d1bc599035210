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
    add_output_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    check_output_option(args)
    y = parse_range(args.y, "--y", max_points=MAX_CONTACT_POINTS)
    g = contact_from_args(args, y)
    jumps = ", ".join(f"{j['side']} {j['y_from']:g}->{j['y_to']:g} mm" for j in g.jumps) or "none"
    note = (f"wheel {g.wheel_right}/{g.wheel_left} on rail {g.rail_right}; gauge {g.setup.gauge:g} mm; "
            f"roll {'on' if g.setup.roll else 'off'}; knife edge {'on' if g.setup.knife_edge else 'off'}; "
            f"contact-point jumps: {jumps}" + "".join(f"; {n}" for n in g.notes))
    emit_result(g, args, note, CONTACT_COLUMNS)
    return 0

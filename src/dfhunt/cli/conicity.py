"""``dfhunt conicity``: equivalent conicity against amplitude (EN 15302 integration or harmonic)."""

from __future__ import annotations

import dataclasses
import re

from ._choices import CONICITY_METHODS
from ._common import (LENGTH, add_output_options, check_output_option, emit_result, parse_amplitudes,
                      quantity_option, units_note)
from .contact import add_geometry_options, contact_from_args, geometry_factor, lateral_grid
from . import CLIError

DEFAULT_AMPLITUDES = "1:7.5:0.1"
CONICITY_COLUMNS = ("amplitude", "conicity", "valid", "reason", "wavelength")
#: Lateral grid (mm) of the contact computation when conicity starts from profiles:
#: -12 to 12 mm in steps of 0.1 mm (the same grid as ``--y -12:12:0.1``).
CONTACT_Y = "-12:12:0.1"


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "conicity", help="equivalent conicity tan(gamma_e) against amplitude (EN 15302)",
        description="Equivalent conicity from a Delta_r table (--delta-r FILE: columns y, delta_r in "
                    "mm) or from wheel and rail profiles (--wheel ... --rail ...). Amplitudes whose "
                    "cycle needs Delta_r outside the table are reported invalid, never extrapolated.")
    p.add_argument("--delta-r", metavar="FILE",
                   help="two-column y, delta_r file (mm); a wheel or rail profile given here is "
                        "refused (use --wheel/--rail)")
    add_geometry_options(p, wheel_required=False)
    p._negative_number_matcher = re.compile(r"^-\d|^-\.\d")  # "--y -12:12:0.1" is a value
    p.add_argument("--y", default=None, metavar="START:STOP:STEP",
                   help="lateral grid [mm] of the contact computation when starting from profiles "
                        "(default -12:12:0.1)")
    p.add_argument("--amplitudes", default=DEFAULT_AMPLITUDES, metavar="START:STOP:STEP",
                   help=f"amplitudes [mm, or give a unit: 1:10:0.5mm, 0.001:0.01:0.001m], STOP included, or a comma list (default {DEFAULT_AMPLITUDES})")
    p.add_argument("--method", choices=sorted(CONICITY_METHODS), default="en15302",
                   help="en15302: the standard's integration method (Klingel); harmonic: describing "
                        "function of Delta_r/2 with bias (default en15302)")
    add_output_options(p)
    p.set_defaults(func=run)


def run(args) -> int:
    check_output_option(args)
    import numpy as np

    amps, amp_unit = quantity_option(args.amplitudes, "--amplitudes", parse_amplitudes)
    converted = {}  # the units given on the command line, converted to mm and stated in the output
    # the EN 15302 amplitudes are in mm whatever the preset: convert to the mm system
    amps = amps * geometry_factor(amp_unit, "--amplitudes", LENGTH, converted)
    if args.y is not None and args.delta_r:
        raise CLIError("--y applies to --wheel/--rail input; a --delta-r table brings its own grid")
    if args.delta_r and (args.wheel or args.rail):
        raise CLIError("give either --delta-r FILE or --wheel/--rail profiles, not both")
    from ..geometry import equivalent_conicity, read_delta_r_table

    contact_notes = ()
    if args.delta_r:
        from ._profiles import cli_names

        try:  # refuses a wheel/rail profile, saying so, and a table in metres read as mm
            table = read_delta_r_table(args.delta_r, unit=args.profile_unit)
        except ValueError as exc:
            raise CLIError(cli_names().in_caller_words(str(exc))) from None
        source = f"Delta_r table {args.delta_r}"
        kw = {}
    elif args.wheel and args.rail:
        g = contact_from_args(args, lateral_grid(CONTACT_Y if args.y is None else args.y, "--y", converted),
                              converted)
        table = g.delta_r_table()
        source = f"contact of {g.wheel_right} on {g.rail_right} (gauge {g.setup.gauge:g} mm)"
        kw = {"r0": 0.5 * (g.setup.radius_right + g.setup.radius_left),
              "e": 0.5 * g.setup.measuring_circle_spacing}
        contact_notes = g.notes
    else:
        raise CLIError("give --delta-r FILE, or both --wheel FILE and --rail FILE")
    res = equivalent_conicity(table, amps, args.method, **kw)
    if contact_notes:
        res = dataclasses.replace(res, notes=tuple(contact_notes) + res.notes)
    lo, hi = table.y_range
    note = (f"{source}; method {args.method}; table y in [{lo:g}, {hi:g}] mm; "
            f"{int(np.sum(~res.valid))} of {res.valid.size} amplitudes out of range"
            + "".join(f"; {n}" for n in res.notes)
            + (f"; {units_note(converted)}" if converted else ""))
    emit_result(res, args, note, CONICITY_COLUMNS)
    return 0

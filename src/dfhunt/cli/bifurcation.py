"""``dfhunt bifurcation``: the hunting bifurcation diagram (PNG) and its branches (CSV)."""

from __future__ import annotations

import json
import sys

from ._choices import SPEED_METHODS, VEHICLE_PRESETS
from ._common import (
    OutputDirectory,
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
    parse_range,
    quantity_option,
    unit_factor,
    LENGTH,
    SPEED,
)
from ._pair_creep import add_creep_coefficients_option, vehicle_from_args
from ._profiles import finer_pair_profiles


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "bifurcation", help="bifurcation diagram: limit-cycle amplitude against speed (PNG + CSV)",
        description="Continuation in speed of the hunting limit cycles: stable and unstable branches, "
                    "the linear critical speed (Hopf), the folds and the lowest speed with a limit "
                    "cycle inside the profile's validity interval. Writes bifurcation.png, "
                    "branches_<variant>.csv and summary.json into --out DIR.")
    add_model_options(p, vehicles=True)
    add_profile_options(p)
    add_creep_coefficients_option(p)
    add_flange_option(p)
    p.add_argument("--method", choices=tuple(SPEED_METHODS), default=None,
                   help="route for the speed at each amplitude (default closed-form; harmonic-balance "
                        "with --creep, the only route that includes creep saturation)")
    add_conicity_df_option(p, default="both", allow_both=True, purpose="the variants drawn")
    add_creep_option(p)
    p.add_argument("--amplitudes", default=None, metavar="START:STOP:STEP",
                   help="amplitude grid from 0 (preset's length unit, or give one: 0:10:0.5mm); default 2001 points over the "
                        "validity interval")
    p.add_argument("--speeds", default=None, metavar="START:STOP:STEP",
                   help="speeds (preset units, or give one: 150:250:10km/h) at which the cycles are tabulated in summary.json "
                        "(START:STOP:STEP or a comma list); their range is the plot's speed window")
    p.add_argument("--out", required=True, metavar="DIR", help="output directory (created if absent)")
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty DIR, replacing files of the same names")
    p.set_defaults(func=run)


#: Most speeds of ``--speeds`` (the cycles at each are tabulated in summary.json);
#: = dfhunt.wheelset.bifurcation.MAX_TABLE_SPEEDS (kept in step by a test).
MAX_SPEEDS = 10_000


def run(args) -> int:
    if args.preset in VEHICLE_PRESETS:  # the vehicle's harmonic balance
        from ._vehicle_df import run_bifurcation

        return run_bifurcation(args)
    # option values first: a malformed number is refused before the model layers are imported
    amps, amp_unit = quantity_option(args.amplitudes or None, "--amplitudes", parse_amplitudes)
    speeds, speed_unit = quantity_option(args.speeds or None, "--speeds",
                                         lambda t, o: parse_range(t, o, max_points=MAX_SPEEDS))
    check_creep_option(args)
    out_dir = OutputDirectory(args.out, args.force)  # checked now, created when the files are complete
    import numpy as np

    if speeds is not None and np.any(speeds <= 0):
        raise ValueError(f"--speeds: speeds must be > 0; got {args.speeds!r}")
    from ..results import write_text_safely
    from ..studies.bifurcation import bifurcation_analysis
    from ..studies.formatting import bifurcation_text
    from ..wheelset.model import HuntingModel
    from ..wheelset.report_df import CONICITY_DF_VARIANTS

    params = params_from_args(args)
    converted = {}  # the units given on the command line, stated in the output
    if speeds is not None:
        speeds = speeds * unit_factor(speed_unit, "--speeds", SPEED, params, converted)
    if amps is not None:
        amps = amps * unit_factor(amp_unit, "--amplitudes", LENGTH, params, converted)
    creep = creep_from_args(args)
    params, profile, creep, said = vehicle_from_args(args, None, params, creep)  # a pair's r0, l, creep
    variants = CONICITY_DF_VARIANTS if args.conicity_df == "both" else (args.conicity_df,)
    blocks = flange_from_args(args, params, profile)
    if speeds is not None:
        params.check_scales(speed=speeds, speed_name="--speeds")
    model = HuntingModel(params, profile, blocks, creep)  # resolved and checked once, passed down
    # the grid is checked before the progress lines start (the diagram checks it again)
    grid = model.with_conicity_df(variants[0]).quasilinear().amplitude_grid(amps)
    if grid[0] != 0.0:
        raise ValueError(f"--amplitudes must start at 0 ({params.units.length}) so that the diagram "
                         f"contains the Hopf point; got {grid[0]:g}")

    def progress(stage, variant):
        if stage == "diagram":
            print(f"dfhunt bifurcation: {variant} conicity DF ({args.method or 'default route'}; "
                  f"{creep.note}) ...", file=sys.stderr)
        else:
            print("dfhunt bifurcation: testing the folds and the Hopf point on the pair's contact "
                  "tables 2x and 4x finer ...", file=sys.stderr)

    a = bifurcation_analysis(model, args.conicity_df, method=args.method, amplitudes=amps,
                             speeds=speeds, finer_profiles=finer_pair_profiles(args, params),
                             assumptions=said, converted=converted, progress=progress)
    summary_text = json.dumps(a.to_dict(), indent=2, allow_nan=False) + "\n"
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # every file goes into a staging directory, moved into --out only when all are complete
    with out_dir.writing() as stage:
        for d in a.diagrams:
            write_text_safely(stage / f"branches_{d.conicity_df}.csv", a.branches_csv(d.conicity_df))
        write_text_safely(stage / "summary.json", summary_text)
        h = a.plot()
        try:
            h.savefig(stage / "bifurcation.png")
        finally:
            plt.close(h.figure)
    print(bifurcation_text(a))
    for p in out_dir.written:
        print(f"wrote {p}", file=sys.stderr)
    return 0

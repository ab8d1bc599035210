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
    units_note,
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


def _summary_text(diagrams, checks, blocks: list, creep, said: list, converted: dict) -> str:
    """summary.json: each diagram (without its columns) with its Hopf check, the lateral blocks,
    the creep model, the assumptions and the units converted from the command line."""
    from ..results import to_jsonable

    summary = {d.conicity_df: {k: v for k, v in d.to_dict().items() if k != "columns"} for d in diagrams}
    for d in diagrams:
        summary[d.conicity_df]["checks"] = checks[d.conicity_df]
    summary["lateral_blocks"] = blocks
    summary["creep"] = creep.to_dict()
    if said:
        summary["assumptions"] = said
    if converted:
        summary["converted"] = converted
    return json.dumps(to_jsonable(summary), indent=2, allow_nan=False) + "\n"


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
    from ..results import describe_blocks, write_text_safely
    from ..studies.formatting import diagram_text
    from ..studies.checks import hopf_check, linear_routes_check
    from ..wheelset import bifurcation_diagram
    from ..wheelset.quasilinear import QuasiLinearWheelset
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
    # the grid is checked before the progress lines start (the diagram checks it again)
    grid = QuasiLinearWheelset(params, profile, variants[0], blocks).amplitude_grid(amps)
    if grid[0] != 0.0:
        raise ValueError(f"--amplitudes must start at 0 ({params.units.length}) so that the diagram "
                         f"contains the Hopf point; got {grid[0]:g}")
    # no diagram of a model whose linear routes disagree (refused before the progress lines)
    linear = linear_routes_check(params, profile, blocks)
    diagrams = []
    for v in variants:
        print(f"dfhunt bifurcation: {v} conicity DF ({args.method or 'default route'}; {creep.note}) ...",
              file=sys.stderr)
        diagrams.append(bifurcation_diagram(params, profile, conicity_df=v, method=args.method,
                                            amplitudes=amps, speeds=speeds, lateral_blocks=blocks,
                                            creep=creep))
    finer = finer_pair_profiles(args, params) if any(d.folds for d in diagrams) else None
    if finer is not None:
        # a fold of the pair's table is a finding only if finer tables of the pair keep it
        from ..wheelset.fold_check import check_fold_resolution

        print("dfhunt bifurcation: testing the folds on the pair's contact tables 2x and 4x finer ...",
              file=sys.stderr)
        diagrams = [check_fold_resolution(d, finer) if d.folds else d for d in diagrams]
    # each diagram's Hopf speed V(0) against the eigenvalue route's critical speed
    checks = {d.conicity_df: hopf_check(linear, d.hopf_speed, params) for d in diagrams}
    summary_text = _summary_text(diagrams, checks, describe_blocks(blocks), creep, said, converted)

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # every file goes into a staging directory, moved into --out only when all are complete
    with out_dir.writing() as stage:
        for d in diagrams:
            # saturated creep: the law under the units line, as in the study CSVs (linear creep,
            # the report's model, keeps the files as they were)
            text = d.to_csv()
            if not creep.is_linear:
                cut = text.index("\n") + 1
                text = text[:cut] + f"# creep: {creep.note}\n" + text[cut:]
            write_text_safely(stage / f"branches_{d.conicity_df}.csv", text)
        write_text_safely(stage / "summary.json", summary_text)
        fig, ax = plt.subplots(figsize=(7, 5))
        try:
            for d in diagrams:
                h = d.plot(ax=ax)
            if not creep.is_linear:
                ax.set_title(f"{ax.get_title()} ({creep.note})".strip(), fontsize=9)
            h.savefig(stage / "bifurcation.png")
        finally:
            plt.close(fig)
    for sentence in said:
        print(f"assumes: {sentence}")
    if converted:
        print(units_note(converted))
    for d in diagrams:
        print(diagram_text(d, params, creep.note))
    for p in out_dir.written:
        print(f"wrote {p}", file=sys.stderr)
    return 0

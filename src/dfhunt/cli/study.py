"""``dfhunt study``: a parameter study, the report's Figures 6-4 to 6-7 for any parameters.

The compute layers (numpy, dfhunt.studies, matplotlib) are imported inside :func:`run`.
"""

from __future__ import annotations

import sys
import time

from ._choices import SPEED_METHODS, VEHICLE_PRESETS
from ._pair_creep import add_creep_coefficients_option, vehicle_from_args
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
    parse_float,
    print_json,
    quantity_option,
    unit_factor,
    units_note,
    LENGTH,
)



def register(subparsers) -> None:
    p = subparsers.add_parser(
        "study", help="parameter study: V_cr(Y1) curves and their speeds against parameters",
        description="Vary wheelset parameters (--vary NAME=V1,V2,... or START:STOP:STEP in the "
                    "preset's units; several --vary of equal length are zipped, one curve per "
                    "index, --grid takes their product) and report for every value the linear "
                    "critical speed (hopf_speed, Y1 -> 0), the peak of V_cr(Y1) (fold_speed and "
                    "fold_amplitude: the refined fold, the highest speed with a limit cycle) and "
                    "the lowest speed with a limit cycle inside the profile's validity. --out DIR "
                    "writes the family plot, the peak plot and CSVs (report Figures 6-4 to 6-7).")
    add_model_options(p, vehicles=True)
    add_profile_options(p)
    add_flange_option(p)
    add_conicity_df_option(p, default="report")
    p.add_argument("--vary", action="append", default=[], required=True, metavar="NAME=VALUES",
                   help="a parameter and its values, e.g. --vary k_y=2000,5000,1e4 or "
                        "--vary k_psi=5e4:5e5:5e4 (repeatable)")
    p.add_argument("--grid", action="store_true",
                   help="the product of the --vary values instead of zipping them")
    p.add_argument("--method", default=None, choices=SPEED_METHODS,
                   help="route of the bifurcation diagrams (the closed form computes all values at "
                        "once; the others loop; default closed-form, harmonic-balance with --creep, "
                        "the only route that includes creep saturation)")
    add_creep_option(p)
    add_creep_coefficients_option(p)
    p.add_argument("--amplitudes", default=None, metavar="START:STOP:STEP",
                   help="amplitude grid from 0 (length unit); default 2001 points over the "
                        "validity interval")
    p.add_argument("--json", action="store_true", help="print the rows as JSON")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="write family.png, peaks.png, study.csv, curves.csv and study.json into DIR")
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty DIR, replacing files of the same names")
    p.set_defaults(func=run_any)


def parse_vary(items, params) -> dict:
    """``{name: values}`` from ``NAME=V1,V2,...`` / ``NAME=START:STOP:STEP`` items (``inf`` allowed)."""
    import math

    import numpy as np

    from ._common import parse_range

    out = {}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--vary expects NAME=VALUES; got {item!r}")
        name, text = (s.strip() for s in item.split("=", 1))
        if name not in params.DIMENSIONS:
            raise ValueError(
                f"--vary: unknown parameter {name!r}; available: {', '.join(params.DIMENSIONS)}")
        if name in out:
            raise ValueError(f"--vary: {name!r} given twice; give all its values in one --vary")
        if ":" in text:
            values = parse_range(text, f"--vary {name}")
        else:
            values = np.array([parse_float(v.strip(), f"--vary {name}") for v in text.split(",")
                               if v.strip()])
            if values.size == 0:
                raise ValueError(f"--vary {name}: no values in {text!r}")
        bad = [v for v in values if not (v > 0 and (math.isfinite(v) or name == "k_track"))]
        if bad:
            raise ValueError(
                f"--vary {name}: values must be finite and > 0 ({params.unit_of(name)})"
                + (" (inf allowed for k_track)" if name == "k_track" else "") + f"; got {bad[0]:g}")
        out[name] = values
    return out


def run_any(args) -> int:
    """``dfhunt study``: a vehicle preset's harmonic balance member by member, else :func:`run`."""
    if args.preset in VEHICLE_PRESETS:
        from ._vehicle_df import run_study

        return run_study(args)
    return run(args)


def run(args) -> int:
    check_creep_option(args)  # a malformed --creep is refused before the model layers load
    import numpy as np

    from ..studies.parameter_studies import parameter_study
    from ..wheelset.creep._balance import creep_method
    from ._common import parse_amplitudes
    from ._outdir import OutputDirectory

    creep = creep_from_args(args)
    method, creep = creep_method(args.method, creep, "closed-form")
    params = params_from_args(args)
    # a wheel-rail pair's r0 and l are its contact set-up's, as in every command
    params, profile, creep, said = vehicle_from_args(args, None, params, creep,
                                                     [v.split("=", 1)[0].strip() for v in args.vary])
    vary = parse_vary(args.vary, params)
    lengths = {k: v.size for k, v in vary.items()}
    if not args.grid and len(set(lengths.values())) > 1:
        raise ValueError(f"--vary lists are zipped, so they need equal lengths; got {lengths} "
                         "(use --grid for their product)")
    size = int(np.prod(list(lengths.values()))) if args.grid else next(iter(lengths.values()))
    converted = {}  # the units given on the command line, stated in the output
    amps, amp_unit = quantity_option(args.amplitudes or None, "--amplitudes", parse_amplitudes)
    from ..wheelset.quasilinear import DEFAULT_AMPLITUDE_POINTS, check_diagram_size

    # the one size limit of the curves a study keeps (MAX_DIAGRAM_POINTS), in the options' words;
    # a closed-form table of speeds has none (computed in chunks), but --out writes every curve
    looped = method != "closed-form" or not creep.is_linear
    try:
        check_diagram_size(size, DEFAULT_AMPLITUDE_POINTS if amps is None else np.size(amps), cli=True,
                           curves=bool(args.out) or looped)
    except ValueError as exc:
        if args.out and not looped and "rows" in str(exc):
            raise ValueError(f"--out writes every curve: {exc} Without --out the table of speeds "
                             "has no such limit.") from None
        raise
    if amps is not None:
        amps = amps * unit_factor(amp_unit, "--amplitudes", LENGTH, params, converted)
        said = said + ([units_note(converted)] if converted else [])
    blocks = flange_from_args(args, params, profile)
    out_dir = OutputDirectory(args.out, args.force) if args.out else None  # checked now, written at the end
    progress = started = None
    if looped and size > 1:
        clock = {}

        def started(total):  # after the checks: a refusal is one line, before any progress line
            print(f"dfhunt study: {total} bifurcation diagrams by {method} ({creep.note}) ...",
                  file=sys.stderr, flush=True)
            clock["start"] = time.monotonic()

        def progress(done, total):
            print(f"dfhunt study: member {done}/{total} done "
                  f"({time.monotonic() - clock['start']:.1f} s elapsed)", file=sys.stderr, flush=True)

    study = parameter_study(params, profile, vary, grid=args.grid, conicity_df=args.conicity_df,
                            method=method, amplitudes=amps, lateral_blocks=blocks, creep=creep,
                            progress=progress, started=started, assumptions=said, converted=converted)
    data = study.to_dict()
    if out_dir is not None:
        _write(study, data, out_dir)
    if args.json:
        print_json(data)
        return 0
    from ..studies.formatting import study_text

    sys.stdout.write(study_text(study))
    return 0


def _write(study, data, out_dir) -> None:
    """study.csv, curves.csv (with saturated creep the law under the units line), study.json,
    family.png and peaks.png into ``--out``, all or none."""
    import json

    import matplotlib

    from ..results import to_jsonable, write_text_safely
    from ..studies.formatting import with_creep_line

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    creep = study.creep
    # every file goes into a staging directory, moved into --out only when all are complete
    with out_dir.writing() as stage:
        if not creep.law.saturates:
            study.to_csv(stage / "study.csv")
            study.curves_to_csv(stage / "curves.csv")
        else:  # the creep model goes under the units line
            write_text_safely(stage / "study.csv", with_creep_line(study.to_csv(), creep.note))
            write_text_safely(stage / "curves.csv", with_creep_line(study.curves_to_csv(), creep.note))
        write_text_safely(stage / "study.json",
                          json.dumps(to_jsonable(data), indent=2, allow_nan=False) + "\n")
        for name, draw in (("family.png", study.plot), ("peaks.png", study.plot_peaks)):
            fig, ax = plt.subplots(figsize=(7.5, 5))
            try:
                draw(ax=ax).savefig(stage / name)
            finally:
                plt.close(fig)
    for path in out_dir.written:
        print(f"wrote {path}", file=sys.stderr)

"""``dfhunt report``: reproduce the report's analysis (Sections 3, 4 and Appendix C).

A thin layer over :func:`dfhunt.studies.reproduction.reproduce_report`.  On the built-in
default (``garg-base`` wheelset, ``garg-conical-new`` profile) it prints the linear critical speed and a summary of the ``V_cr(Y1)`` curve for
both conicity describing functions, and writes PNG figures and CSV tables into
``--out`` (default ``./dfhunt-report``), refusing a non-empty directory unless
``--force``.
"""

from __future__ import annotations

import json
import os

from ._choices import APPENDIX_C_AMPLITUDES
from ._common import (
    OutputDirectory,
    add_flange_option,
    add_model_options,
    add_profile_options,
    flange_from_args,
    params_from_args,
    parse_amplitudes,
    parse_float,
    source_from_args,
    quantity_option,
    unit_factor,
    units_note,
    LENGTH,
)
from ._pair_creep import add_creep_coefficients_option

DEFAULT_OUT = "dfhunt-report"


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "report", help="reproduce the report's analysis and write figures and tables",
        description="Linear critical speed and the describing-function V_cr(Y1) curve for both "
                    "conicity describing functions (the report's and the true first-harmonic one), "
                    "with figures (PNG) and tables (CSV).")
    add_model_options(p)
    add_profile_options(p)
    add_creep_coefficients_option(p)
    add_flange_option(p)
    p.add_argument("--amplitudes", default=APPENDIX_C_AMPLITUDES, metavar="START:STOP:STEP",
                   help=f"amplitude grid of the tables (default {APPENDIX_C_AMPLITUDES}, Appendix C's)")
    p.add_argument("--conicity", default="0.05", metavar="ALPHA",
                   help="cone conicity of the linear analysis (default 0.05)")
    p.add_argument("--out", default=DEFAULT_OUT, metavar="DIR",
                   help=f"output directory (default ./{DEFAULT_OUT})")
    p.add_argument("--force", action="store_true", help="write into a non-empty DIR, replacing dfhunt's files")
    p.set_defaults(func=run)


def run(args) -> int:
    # option values first: a malformed number is refused before the model layers are imported
    amps, amp_unit = quantity_option(args.amplitudes, "--amplitudes", parse_amplitudes)
    alpha = parse_float(args.conicity, "--conicity")
    out_dir = OutputDirectory(args.out, args.force)  # checked now, created when the files are complete
    from ..results import to_jsonable, write_text_safely
    from ..studies.formatting import report_text
    from ..studies.reproduction import REPORT_FIGURES, reproduce_report

    params = params_from_args(args)
    converted = {}  # the units given on the command line, stated in the output
    amps = amps * unit_factor(amp_unit, "--amplitudes", LENGTH, params, converted)
    params, profile, said = source_from_args(args, params)  # a pair's r0 and l, said
    said = said + ([units_note(converted)] if converted else [])
    flange = flange_from_args(args, params, profile)
    result = reproduce_report(params, profile, amps, conicity=alpha, lateral_blocks=flange)
    summary = result.to_dict()
    if said:
        summary["assumptions"] = said
    if converted:
        summary["converted"] = converted
    summary_text = json.dumps(to_jsonable(summary), indent=2, allow_nan=False) + "\n"
    import matplotlib

    if os.environ.get("MPLBACKEND") is None:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    # every file goes into a staging directory, moved into --out only when all are complete
    with out_dir.writing() as stage:
        for v, c in result.curves.items():
            c.to_csv(stage / f"curve_{v}.csv")
        write_text_safely(stage / "summary.json", summary_text)
        for q in REPORT_FIGURES:
            fig, ax = plt.subplots(figsize=(7, 4.5))
            try:
                result.plot(q, ax=ax).savefig(stage / f"{q}.png")
            finally:
                plt.close(fig)
    order = [f"curve_{v}.csv" for v in result.curves] + ["summary.json"] + [f"{q}.png" for q in REPORT_FIGURES]
    # printed once every file is written: a closed pipe loses no file
    print(report_text(result, said) + f"\n\nwrote {len(out_dir.written)} files to {out_dir.path}/: "
          + ", ".join(order))
    return 0

"""``dfhunt report``: reproduce the report's analysis (Sections 3, 4 and Appendix C).

On the built-in default (``garg-base`` wheelset, ``garg-conical-new`` profile)
it prints the linear critical speed and a summary of the ``V_cr(Y1)`` curve for
both conicity describing functions, and writes PNG figures and CSV tables into
``--out`` (default ``./dfhunt-report``), refusing a non-empty directory unless
``--force``.
"""

from __future__ import annotations

import json
import os

from ._choices import APPENDIX_C_AMPLITUDES
from ._common import (
    DEFAULT_PRESET,
    OutputDirectory,
    add_flange_option,
    flange_from_args,
    DEFAULT_PROFILE,
    add_model_options,
    add_profile_options,
    params_from_args,
    parse_amplitudes,
    parse_float,
    profile_from_args,
)
from .curve import profile_note

DEFAULT_OUT = "dfhunt-report"
#: Points of the fine amplitude grid used for the figures.
FIGURE_POINTS = 400
FIGURES = ("V_cr", "alpha_e", "K_g", "K_a", "psi")


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "report", help="reproduce the report's analysis and write figures and tables",
        description="Linear critical speed and the describing-function V_cr(Y1) curve for both "
                    "conicity describing functions (the report's and the true first-harmonic one), "
                    "with figures (PNG) and tables (CSV).")
    add_model_options(p)
    add_profile_options(p)
    add_flange_option(p)
    p.add_argument("--amplitudes", default=APPENDIX_C_AMPLITUDES, metavar="START:STOP:STEP",
                   help=f"amplitude grid of the tables (default {APPENDIX_C_AMPLITUDES}, Appendix C's)")
    p.add_argument("--conicity", default="0.05", metavar="ALPHA",
                   help="cone conicity of the linear analysis (default 0.05)")
    p.add_argument("--out", default=DEFAULT_OUT, metavar="DIR",
                   help=f"output directory (default ./{DEFAULT_OUT})")
    p.add_argument("--force", action="store_true", help="write into a non-empty DIR, replacing dfhunt's files")
    p.set_defaults(func=run)


def _is_report_default(args) -> bool:
    return (args.preset == DEFAULT_PRESET and not args.overrides and args.profile == DEFAULT_PROFILE
            and not args.flange)


def run(args) -> int:
    # option values first: a malformed number is refused before the model layers are imported
    amps = parse_amplitudes(args.amplitudes)
    alpha = parse_float(args.conicity, "--conicity")
    out_dir = OutputDirectory(args.out, args.force)  # checked now, created when the files are complete
    import numpy as np

    from ..results import describe_blocks, to_jsonable, write_text_safely
    from ..wheelset.appendix_c import APPENDIX_C
    from ..wheelset.closed_form import critical_speed_curve
    from ..wheelset.linear import linear_cross_check, linear_stability
    from ..wheelset.profile import PolynomialProfile
    from ..wheelset.report_df import CONICITY_DF_VARIANTS

    params = params_from_args(args)
    profile = profile_from_args(args, params)

    L, T = params.units.length, params.units.time
    summary_lines: list[str] = []  # printed once every file is written: a closed pipe loses no file

    def say(text: str = "") -> None:
        summary_lines.append(text)

    lin, spread = linear_cross_check(params, alpha)  # refused when the routes disagree
    lin0 = lin["eigenvalues"]
    cone_lin = linear_stability(params, profile=PolynomialProfile.cone(alpha, length_unit=L))
    flange = flange_from_args(args, params, profile)
    curves = {v: critical_speed_curve(params, profile, amps, conicity_df=v, lateral_blocks=flange)
              for v in CONICITY_DF_VARIANTS}

    say(f"dfhunt report — wheelset {params.name or 'custom'} ({params.units.name}: "
          f"{L}, {params.units.force}, {params.units.mass}, {T}); {profile_note(profile)}")
    for blk in flange:
        say(f"flange contact: clearance {blk.clearance:g} {L}, stiffness {blk.stiffness:g} "
              f"{params.unit_of('k_y')}, series track stiffness {blk.series_stiffness:g} {params.unit_of('k_y')}")
    say()
    say(f"Linear analysis, cone conicity {alpha:g} — report Section 3 model (no gravitational "
        "stiffness, K_g = K_a = 0):")
    if lin0.stable_at_all_speeds:
        say("  stable at every speed")
    else:
        say(f"  critical speed        {lin0.critical_speed:10.3f} {L}/{T}")
        say(f"  oscillation frequency {lin0.oscillation_frequency:10.3f} rad/{T}   (imaginary eigenvalue)")
        say(f"  kinematic frequency   {lin0.kinematic_frequency:10.3f} rad/{T}   (V_cr / beta)")
        say(f"  eigenvalues, Routh-Hurwitz and the closed form agree to {spread:.1e} (relative)")
    if not cone_lin.stable_at_all_speeds:
        say(f"  the same cone with its own gravitational stiffnesses (K_g = 2 W alpha / l = "
            f"{2 * params.W * alpha / params.l:.2f} {params.unit_of('k_y')}"
            + ("" if np.isinf(params.k_track) else
               f" in series with k_track = {params.k_track:g} {params.unit_of('k_track')}")
            + f", K_a = W l alpha = {params.W * params.l * alpha:.2f} {params.unit_of('k_psi')}; "
            f"`linear --profile cone:{alpha:g}`): {cone_lin.critical_speed:.3f} {L}/{T}, "
            f"omega_k = {cone_lin.kinematic_frequency:.3f} rad/{T}"
            + (" — the report's text value \"184.26 ft/sec\" is this model, not a misprint"
               if params.name == DEFAULT_PRESET and alpha == 0.05 else ""))
    hopf = critical_speed_curve(params, profile, [0.0], lateral_blocks=flange)
    if hopf.valid[0]:
        say(f"  the profile itself at vanishing amplitude (Hopf point, with its gravitational stiffness "
              f"and series track): {hopf.V_cr[0]:.3f} {L}/{T} at {hopf.frequency[0]:.3f} rad/{T}")
    say()
    say(f"Describing-function critical speed V_cr(Y1), {amps.size} amplitudes "
          f"{amps.min():g} .. {amps.max():g} {L}:")
    say(f"  {'conicity DF':<12} {'peak V_cr':>14} {'at Y1':>8} {'lowest V_cr':>14} {'at Y1':>8}  invalid rows")
    # the figures' grid: the table's rows may be too few (a pair keeps the Appendix C grid)
    top = min(float(amps.max()), profile.max_amplitude) if np.isfinite(profile.max_amplitude) else float(amps.max())
    fine = np.linspace(top / FIGURE_POINTS, top, FIGURE_POINTS)
    fine_curves = [critical_speed_curve(params, profile, fine, conicity_df=v, lateral_blocks=flange)
                   for v in CONICITY_DF_VARIANTS]
    invalid, figure_rows = {}, False
    for (v, c), fc in zip(curves.items(), fine_curves):
        for grid, cc in ((v, c), ("  fig. grid", fc)):
            if cc is fc and not (np.count_nonzero(c.valid) < c.valid.size and np.any(cc.valid)):
                continue  # the figures' grid is shown when rows of the table are invalid
            try:
                (yp, vp), (ym, vm) = cc.peak, cc.minimum
                peak = f"{vp:10.3f} {L}/{T}"
                low = f"{vm:10.3f} {L}/{T}"
            except ValueError:
                yp = ym = float("nan")
                peak = low = "—"
            n_bad = f"{np.count_nonzero(~cc.valid)} of {cc.valid.size}"
            say(f"  {grid:<12} {peak:>14} {yp:8.4g} {low:>14} {ym:8.4g}  {n_bad}")
            figure_rows = figure_rows or cc is fc
        for y, r in zip(c.Y1[~c.valid], c.reason[~c.valid]):
            invalid.setdefault(str(r), {}).setdefault(v, []).append(f"{y:g}")
    if figure_rows:
        say(f"  fig. grid: the DF above on the figures' {FIGURE_POINTS} amplitudes inside the validity")
    for r, by_df in invalid.items():  # each reason once, with the DFs and rows it applies to
        rows = {", ".join(ys) for ys in by_df.values()}
        dfs = "every conicity DF" if len(by_df) == len(curves) and len(rows) == 1 else ", ".join(by_df)
        for v, ys in (by_df.items() if len(rows) > 1 else [(dfs, next(iter(by_df.values())))]):
            say(f"      invalid ({v}), Y1 = {', '.join(ys)} {L}: {r}")
    reference = None
    if _is_report_default(args):
        ref_y, ref_v = APPENDIX_C["Y"], APPENDIX_C["VCR"]
        c = curves["report"]
        on_grid = np.isin(np.round(ref_y, 10), np.round(c.Y1, 10)) & (ref_y <= profile.max_amplitude)
        if np.any(on_grid):
            idx = np.searchsorted(c.Y1, ref_y[on_grid])
            rel = np.abs(c.V_cr[idx] / ref_v[on_grid] - 1.0)
            say()
            say(f"Against the report's Appendix C output (conicity DF 'report', A4 corrected per errata 8): "
                  f"max |dV_cr|/V_cr = {rel.max():.1e} over {on_grid.sum()} printed rows with Y1 <= "
                  f"{profile.max_amplitude:g} {L}")
        reference = (ref_y, ref_v)

    summary = {
        "parameters": params.to_dict(),
        "profile": profile.to_dict(),
        "lateral_blocks": describe_blocks(flange),
        "linear": {m: r.to_dict() for m, r in lin.items()},
        "linear_cone_with_gravitational_stiffness": cone_lin.to_dict(),
        "curves": {v: {"peak": c.peak if np.any(c.valid) else None,
                       "minimum": c.minimum if np.any(c.valid) else None,
                       "invalid": [{"Y1": y, "reason": r} for y, r in zip(c.Y1[~c.valid], c.reason[~c.valid])]}
                   for v, c in curves.items()},
        "units": {"speed": f"{L}/{T}", "amplitude": L, "frequency": f"rad/{T}"},
    }
    summary_text = json.dumps(to_jsonable(summary), indent=2, allow_nan=False) + "\n"

    # Figures on the fine grid inside the validity interval (fine_curves, above).
    import matplotlib

    if os.environ.get("MPLBACKEND") is None:
        matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plotting.curves import critical_speed_plot

    ref_cols = {"V_cr": "VCR", "alpha_e": "ALPHA_E", "K_g": "KG_STAR", "K_a": "KA_STAR", "psi": "SI"}
    # the V_cr figure says why the cone's line lies above the curve's Y1 -> 0 limit: the cone
    # model of Section 3 has no gravitational stiffness, the profile's Hopf point has it
    levels, marks = (), ()
    if not lin0.stable_at_all_speeds and not hasattr(profile, "y_grid"):
        # (a tabulated wheel-rail pair is not the Section 3 cone: its line would mean nothing)
        levels = ((lin0.critical_speed, f"Section 3 cone model (conicity {alpha:g}), no gravitational "
                                        f"stiffness: {lin0.critical_speed:.3f} {L}/{T}"),)
    if hopf.valid[0]:
        marks = ((0.0, float(hopf.V_cr[0]), f"curve at Y1 → 0 = the profile's Hopf speed (with its "
                                            f"gravitational stiffness): {hopf.V_cr[0]:.3f} {L}/{T}"),)
    # every file goes into a staging directory, moved into --out only when all are complete
    with out_dir.writing() as stage:
        for v, c in curves.items():
            c.to_csv(stage / f"curve_{v}.csv")
        write_text_safely(stage / "summary.json", summary_text)
        for q in FIGURES:
            fig, ax = plt.subplots(figsize=(7, 4.5))
            ref = None
            if reference is not None:
                ok = APPENDIX_C["Y"] <= profile.max_amplitude
                ref = (APPENDIX_C["Y"][ok], APPENDIX_C[ref_cols[q]][ok])
            extra = {"levels": levels, "marks": marks} if q == "V_cr" else {}
            try:
                h = critical_speed_plot(fine_curves, q, ax=ax, reference=ref,
                                        reference_label="report Appendix C (printed)", show_invalid=False,
                                        **extra)
                h.savefig(stage / f"{q}.png")
            finally:
                plt.close(fig)
    order = [f"curve_{v}.csv" for v in curves] + ["summary.json"] + [f"{q}.png" for q in FIGURES]
    say()
    say(f"wrote {len(out_dir.written)} files to {out_dir.path}/: " + ", ".join(order))
    print("\n".join(summary_lines))
    return 0

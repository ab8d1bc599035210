"""``dfhunt assess``: the stability assessment of a wheelset on a profile, in a few numbers.

The compute layers (numpy, dfhunt.studies, dfhunt.geometry, matplotlib) are imported
inside :func:`run`.
"""

from __future__ import annotations

import argparse
import math
import re
import sys

from ._pair_creep import add_creep_coefficients_option, vehicle_from_args
from ._choices import VEHICLE_PRESETS
from ._common import (
    PAIR_Y_GRID_MM,
    add_conicity_df_option,
    add_creep_option,
    add_flange_option,
    add_model_options,
    add_profile_options,
    check_creep_option,
    creep_from_args,
    flange_from_args,
    params_from_args,
    print_json,
)
from .contact import add_geometry_options

#: Lateral displacements (mm) of the contact computation for ``--wheel/--rail``: the grid of a
#: ``--profile wheel=W,rail=R`` pair, so that both spellings give the same answer.
ASSESS_Y_GRID = "{:g}:{:g}:{:g}".format(*PAIR_Y_GRID_MM)


def register(subparsers) -> None:
    p = subparsers.add_parser(
        "assess", help="stability assessment: linear and nonlinear critical speeds with their meaning",
        description="The numbers a rail engineer reports about hunting, for any profile source "
                    "(--profile as everywhere, or a wheel-rail pair --wheel W --rail R): the "
                    "linear critical speed of the profile itself (Hopf, Y1 -> 0) and whether the "
                    "bifurcation is sub- or supercritical; for each conicity describing function "
                    "the fold speed (highest speed with a limit cycle) and the lowest speed with a "
                    "limit cycle inside the profile's validity (the nonlinear critical speed), "
                    "with their amplitudes; for real geometry the EN 15302 equivalent conicity at "
                    "3 mm and the rolling radius and half gauge used. --exact adds the same speeds "
                    "from exact periodic orbits (tens of seconds; progress on stderr).")
    add_model_options(p, vehicles=True)
    add_profile_options(p)
    add_flange_option(p)
    add_conicity_df_option(p, default="both", allow_both=True, purpose="the variants reported")
    add_geometry_options(p, wheel_required=False)
    p._negative_number_matcher = re.compile(r"^-\d|^-\.\d")
    p.add_argument("--y", default=ASSESS_Y_GRID, metavar="START:STOP:STEP",
                   help=f"with --wheel/--rail: lateral displacements of the contact computation [mm] "
                        f"(default {ASSESS_Y_GRID})")
    p.add_argument("--exact", action="store_true",
                   help="also compute the speeds from exact periodic orbits (k_track = inf)")
    add_creep_option(p)
    add_creep_coefficients_option(p)
    p.add_argument("--check-folds", action=argparse.BooleanOptionalAction, default=None,
                   help="on a wheel-rail pair (the default there): test which folds its contact table "
                        "resolves by recomputing the contact 2x and 4x finer (well under a second "
                        "more); the speeds at folds it does not resolve are flagged")
    p.add_argument("--json", action="store_true", help="print JSON instead of text")
    p.add_argument("--out", metavar="DIR", default=None,
                   help="write assessment.png and assessment.json into DIR")
    p.add_argument("--force", action="store_true",
                   help="write into a non-empty DIR, replacing files of the same names")
    p.set_defaults(func=run)


def _geometry(args, params, creep):
    """``(params, profile, creep, assumptions)`` of a ``--wheel/--rail`` pair
    (:func:`~dfhunt.geometry.pair_source`; its creep coefficients: :mod:`._pair_creep`)."""
    from ..geometry.sources import pair_source
    from ._common import MAX_RANGE_POINTS, units_note
    from .contact import lateral_grid, pair_from_args

    if not (args.wheel and args.rail):
        raise ValueError("--wheel and --rail go together (a wheel profile on a rail profile)")
    converted = {}  # units given after --y or the set-up's lengths, converted to mm and stated
    y = lateral_grid(args.y, "--y", converted, max_points=MAX_RANGE_POINTS)
    src = pair_source(**pair_from_args(args, converted), y=y, length_unit=params.units.length)
    params, profile, creep, setup_said = vehicle_from_args(args, src, params, creep)
    return params, profile, creep, (["geometry: " + src.assumptions[0]] + setup_said
                                    + ([units_note(converted)] if converted else []))


def run(args) -> int:
    if args.preset in VEHICLE_PRESETS:  # the vehicle's harmonic balance
        from ._vehicle_df import run_assess

        return run_assess(args)
    check_creep_option(args)  # a malformed --creep is refused before the model layers load
    import time

    from ..studies.assessment import assess
    from ..studies.formatting import assessment_text
    from ..wheelset.model import HuntingModel
    from ..wheelset.report_df import CONICITY_DF_VARIANTS
    from ._common import DEFAULT_PROFILE, OutputDirectory

    creep = creep_from_args(args)
    params = params_from_args(args)
    said = []
    if args.wheel or args.rail:
        if args.profile != DEFAULT_PROFILE:
            raise ValueError("give either --profile or --wheel/--rail, not both")
        params, profile, creep, said = _geometry(args, params, creep)
    else:  # a wheel-rail pair's r0 and l are its contact set-up's, as in every command
        params, profile, creep, said = vehicle_from_args(args, None, params, creep)
    if not math.isfinite(profile.max_amplitude):
        raise ValueError(
            f"--profile {args.profile}: the assessment needs the profile's validity limit (the "
            "lowest speed with a cycle is defined inside it); add --max-amplitude YMAX")
    blocks = flange_from_args(args, params, profile)
    model = HuntingModel(params, profile, blocks, creep)  # resolved and checked once, passed down
    variants = CONICITY_DF_VARIANTS if args.conicity_df == "both" else (args.conicity_df,)
    out_dir = OutputDirectory(args.out, args.force) if args.out else None  # checked before computing
    L, T = params.units.length, params.units.time
    clock = {}

    def started():  # after the checks: a refusal is one line, before any progress line
        if not creep.is_linear:
            print(f"dfhunt assess: {len(variants)} harmonic-balance diagram(s) ({creep.note}); seconds "
                  "to minutes each (minutes on a contact table) ...", file=sys.stderr, flush=True)
        if args.exact:
            print("dfhunt assess: following the exact orbit branch (k_track = inf) ...",
                  file=sys.stderr, flush=True)
        clock["start"] = time.monotonic()

    def progress_df(name, seconds):
        base, _, tail = name.partition(" (")  # "sidf" or "sidf (rigid track)"
        what = f"the {base} DF diagram" + (f" ({tail}" if tail else "")
        state = "started" if seconds is None else f"done in {seconds:.1f} s"
        print(f"dfhunt assess: {what} {state} ({time.monotonic() - clock['start']:.1f} s elapsed)",
              file=sys.stderr, flush=True)

    progress = _orbit_progress(float(profile.max_amplitude), L, T) if args.exact else None
    a = assess(model, conicity_df=variants, exact=args.exact, assumptions=said, progress=progress,
               progress_df=None if creep.is_linear else progress_df,
               finer_profiles=_finer_tables(args, params), started=started)
    data = a.to_dict()
    if out_dir is not None:
        _write(a, data, out_dir)
    if args.json:
        print_json(data)
    else:
        print(assessment_text(a))
    return 0


def _write(a, data, out_dir) -> None:
    """assessment.json and assessment.png into ``--out``: both, or neither."""
    import json

    import matplotlib

    from ..results import to_jsonable, write_text_safely

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    with out_dir.writing() as stage:  # both files appear in --out together, or neither
        write_text_safely(stage / "assessment.json",
                          json.dumps(to_jsonable(data), indent=2, allow_nan=False) + "\n")
        h = a.plot()
        try:
            h.savefig(stage / "assessment.png")
        finally:
            plt.close(h.figure)
    for p in out_dir.written:
        print(f"wrote {p}", file=sys.stderr)


def _finer_tables(args, params):
    """The pair's contact tables 2x and 4x finer for ``--check-folds`` (default on for a pair),
    or None (``--no-check-folds``, or no pair: then the assessment says its folds are unchecked)."""
    from ..geometry.fold_resolution import REFINEMENTS
    from ._profiles import finer_pair_profiles

    if args.check_folds is False:
        return None
    if args.wheel:
        import numpy as np

        from ..geometry.sources import pair_source
        from ._common import MAX_RANGE_POINTS
        from .contact import lateral_grid, pair_from_args

        y = lateral_grid(args.y, "--y", max_points=MAX_RANGE_POINTS)  # conversions said once
        kw = pair_from_args(args)
        return [pair_source(**kw, y=np.linspace(y[0], y[-1], (y.size - 1) * f + 1),
                            length_unit=params.units.length).profile for f in REFINEMENTS]
    finer = finer_pair_profiles(args, params)
    if finer is None and args.check_folds:
        raise ValueError(f"--check-folds recomputes a wheel-rail pair's contact on finer grids; "
                         f"--profile {args.profile} is no pair (give --profile wheel=W,rail=R or "
                         "--wheel/--rail, or drop --check-folds)")
    return finer


def _orbit_progress(ymax: float, L: str, T: str):
    """Progress of the exact branch, one line per orbit, with an estimate of what remains.

    The branch is followed from its start amplitude down to the Hopf point (amplitude 0) and
    up to the validity ``ymax``; the fraction of ``[0, ymax]`` its orbits span so far, with the
    elapsed time, gives the estimate (``elapsed * (1 - f) / f``) — rough: orbits near a fold
    or at large amplitude cost more, and a branch that ends early finishes sooner.
    """
    import time

    start = time.monotonic()
    seen = {"lo": math.inf, "hi": -math.inf}

    def progress(count, orbit):
        y = float(orbit.max_abs(0))
        seen["lo"], seen["hi"] = min(seen["lo"], y), max(seen["hi"], y)
        frac = min(1.0, max(0.0, (seen["hi"] - seen["lo"]) / ymax)) if ymax > 0 else 0.0
        elapsed = time.monotonic() - start
        left = (f", about {elapsed * (1 - frac) / frac:.0f} s left" if frac >= 0.05
                else ", time left not known yet")
        print(f"dfhunt assess: exact orbit {count}: V = {orbit.parameter:.6g} {L}/{T}, amplitude "
              f"{y:.5g} {L}; {frac:.0%} of 0..{ymax:g} {L} covered in {elapsed:.0f} s{left}",
              file=sys.stderr, flush=True)

    return progress

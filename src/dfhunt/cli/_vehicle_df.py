"""The describing-function commands on a vehicle preset: ``limit-cycles``, ``bifurcation``, ``assess``.

``--profile`` and ``--flange`` apply to every wheelset (Python gives each its own); ``--set``
names the vehicle's parameters (SI).  Outputs name the vehicle and report the amplitude of every
wheelset and of the frame in the preset's units; ``--creep LAW:MU`` saturates every wheelset's
creep forces (each at its own amplitude).  What a vehicle does not have yet is refused in
one line: the Nyquist and closed-form routes, a wheel-rail pair's
``--wheel/--rail`` (``--profile wheel=W,rail=R`` works).  ``assess --check-folds`` (the default
on a pair) tests the folds on the pair's contact tables 2x and 4x finer.  ``assess
--exact`` adds the exact speeds of :func:`~dfhunt.vehicle.vehicle_exact_speeds` (minutes).

Each command parses its options into a :class:`~dfhunt.vehicle.VehicleHuntingModel`, calls one
public function of :mod:`dfhunt.studies` (:func:`~dfhunt.studies.vehicle_analysis`,
:func:`~dfhunt.studies.vehicle_limit_cycles`, :func:`~dfhunt.studies.vehicle_orbit_analysis`,
:func:`~dfhunt.studies.vehicle_parameter_study`) and prints its text
(:mod:`dfhunt.studies.formatting`) or writes its files.
"""

from __future__ import annotations

import sys

from ._common import flange_values, overrides_from_args, parse_float, print_json

__all__ = ["vehicle_overrides", "vehicle_source", "vehicle_model_from_args", "run_limit_cycles", "run_bifurcation", "run_assess", "run_study",
           "run_orbit", "refuse_unsupported"]


def refuse_unsupported(args, command: str) -> None:
    """``ValueError`` (one line) for the options a vehicle does not take yet (module docstring)."""
    method = getattr(args, "method", None)
    if method not in (None, "harmonic-balance"):
        why = ("the Nyquist / -1/N route needs a SISO loop and a vehicle's loop is MIMO (every "
               "wheelset has its own blocks)" if method == "nyquist"
               else "the closed form is the single wheelset's quartic")
        raise ValueError(f"--method {method}: {why}; a vehicle ({args.preset}) has --method "
                         "harmonic-balance")
    if getattr(args, "wheel", None) or getattr(args, "rail", None):
        raise ValueError(f"--wheel/--rail: give a vehicle ({args.preset}) its profile with --profile "
                         "(e.g. --profile wheel=W,rail=R)")


def vehicle_overrides(args, vehicle) -> dict:
    """``--set NAME=VALUE[unit]`` on a vehicle preset: names among its parameters, in SI or with
    a unit converted (the wheelset's parser, :func:`._common.overrides_from_args`)."""
    return overrides_from_args(args, vehicle)


def vehicle_source(args, vehicle):
    """``(vehicle, profile, said)``: ``--profile`` read in the vehicle's length unit; a pair's
    ``r0``, ``l`` and (``--creep-coefficients pair``) ``f11``, ``f22`` replace every wheelset's
    (unless ``--set`` gives them)."""
    from ..geometry.sources import profile_source
    from ._profiles import cli_names, max_amplitude_from_args

    ymax, ymax_said = max_amplitude_from_args(args, vehicle.units)
    src = profile_source(args.profile, vehicle.units.length, max_amplitude=ymax,
                         unit=getattr(args, "profile_unit", "mm"), names=cli_names())
    from ._pair_creep import vehicle_pair_creep

    given = {item.split("=", 1)[0].strip() for item in args.overrides}
    implied = {k: getattr(src, k) for k in ("r0", "l") if getattr(src, k) is not None and k not in given}
    creep, creep_said = vehicle_pair_creep(args, src, vehicle)
    said = list(src.assumptions) + [f"{k} = {v:.6g} {vehicle.units.length} on every wheelset, from the contact set-up of "
            f"{src.text}" for k, v in implied.items()] + creep_said + ymax_said
    implied.update(creep)
    if src.kind == "builtin":
        from ..wheelset.profile import BUILTIN_PROFILES

        native = BUILTIN_PROFILES[src.text].length_unit
        if native != vehicle.units.length:
            said.append(f"profile {src.text} converted from {native} to {vehicle.units.length} "
                        f"(the vehicle's unit)")
    return (vehicle.replace(**implied) if implied else vehicle), src.profile, said


def _flange(args, vehicle, profile) -> tuple:
    """``--flange CLEARANCE:STIFFNESS[:SERIES]`` in the vehicle's units, for every wheelset."""
    L = vehicle.units.length
    values = flange_values(args, vehicle.units, profile)
    if not values:
        return ()
    from ..nonlinearities import deadband_spring

    return (deadband_spring(*values, units={"input": L, "output": vehicle.units.force}),)


def vehicle_model_from_args(args):
    """``(model, said)``: the vehicle preset with ``--set``, ``--profile`` (``--max-amplitude``)
    and ``--flange`` on every wheelset, and the sentences of what was assumed."""
    from ..vehicle import VehicleHuntingModel, get_vehicle
    vehicle = get_vehicle(args.preset)
    changes = vehicle_overrides(args, vehicle)
    vehicle = vehicle.replace(**changes) if changes else vehicle
    vehicle, profile, said = vehicle_source(args, vehicle)
    import math

    if not math.isfinite(profile.max_amplitude):
        raise ValueError(f"--profile {args.profile}: the vehicle's diagram needs the profile's validity "
                         "limit (its amplitude grid and the lowest speed are defined inside it); add "
                         "--max-amplitude YMAX")
    blocks = _flange(args, vehicle, profile)
    from ._common import creep_from_args

    creep = creep_from_args(args)
    if not creep.is_linear:
        said = said + [f"{creep.note}: every wheelset's creep forces saturate at its own mu W/2, "
                       "each at its own amplitude in the harmonic balance"]
    return VehicleHuntingModel(vehicle, profile, blocks, creep), said


def _grid(args, model):
    """``--amplitudes`` (the leading wheelset's, vehicle length unit), or None for the default."""
    text = getattr(args, "amplitudes", None)
    if not text:
        return None
    from ._common import LENGTH, parse_amplitudes, quantity_option, unit_factor

    amps, unit = quantity_option(text, "--amplitudes", parse_amplitudes)
    amps = amps * unit_factor(unit, "--amplitudes", LENGTH, model)
    L, ymax = model.units.length, model.max_amplitude
    if amps.min() != 0.0:  # checked here, before any progress line
        raise ValueError(f"--amplitudes must start at 0 ({L}) so that the diagram contains the Hopf "
                         f"point; got {amps.min():g}")
    if amps.max() > ymax:
        raise ValueError(f"--amplitudes: {amps.max():g} {L} is beyond the profile's validity "
                         f"|Y| <= {ymax:g} {L} (the fit is not the wheel there); restrict the grid")
    return amps


def _speeds(args, model):
    """``--speeds`` (vehicle speed unit), or None: checked before any diagram."""
    text = getattr(args, "speeds", None)
    if not text:
        return None
    from ._common import SPEED, parse_range, quantity_option, unit_factor

    speeds, unit = quantity_option(text, "--speeds", lambda t, o: parse_range(t, o, max_points=10_000))
    speeds = speeds * unit_factor(unit, "--speeds", SPEED, model)
    if not (speeds > 0).all():
        raise ValueError(f"--speeds: speeds must be > 0; got {text!r}")
    return speeds


def _conicity_df(args) -> str:
    return getattr(args, "conicity_df", None) or "report"


def _variants(args) -> tuple:
    from ..wheelset.report_df import CONICITY_DF_VARIANTS

    v = _conicity_df(args)
    return CONICITY_DF_VARIANTS if v == "both" else (v,)


def _no_pair(args) -> ValueError:
    return ValueError(f"--check-folds recomputes a wheel-rail pair's contact on finer grids; "
                      f"--profile {args.profile} is no pair (give --profile wheel=W,rail=R, or drop "
                      "--check-folds)")


def _finer_tables(args, model):
    """The pair's contact tables 2x and 4x finer for ``--check-folds`` (default on for a pair), or
    None (``--no-check-folds``, or no pair); ``--check-folds`` on anything but a pair is refused."""
    from ._profiles import finer_pair_profiles

    if getattr(args, "check_folds", None) is False:
        return None
    finer = finer_pair_profiles(args, model.vehicle)
    if finer is None and getattr(args, "check_folds", None):
        raise _no_pair(args)
    return finer


def _fold_tables(args, model, said) -> tuple:
    """``(finer, said)``: on a contact table the finer tables (or the sentence that its folds are
    not checked); elsewhere ``--check-folds`` is refused, before any diagram."""
    if not hasattr(model.profiles[0], "y_grid"):
        if getattr(args, "check_folds", None):
            raise _no_pair(args)
        return None, said
    finer = _finer_tables(args, model)
    if finer is None:
        said = said + ["the folds of the contact table are not checked against finer tables "
                       "(--no-check-folds): a fold at a tiny amplitude may be the table's grid"]
    return finer, said


def _exact_progress(model):
    """The progress lines of ``--exact`` on stderr: the branch announced, then one per orbit."""
    import time

    L, T = model.units.length, model.units.time
    start = []

    def progress(stage, info):
        if stage == "exact":
            print(f"dfhunt assess: following the exact orbit branch of {model.vehicle.name} (k_track = inf; "
                  "minutes: each orbit integrates the monodromy matrix) ...", file=sys.stderr, flush=True)
            start.append(time.monotonic())
            return
        count, orbit = info
        y = orbit.amplitudes.get(orbit.lead, float("nan"))
        print(f"dfhunt assess: exact orbit {count}: V = {orbit.speed:.6g} {L}/{T}, {orbit.lead} "
              f"{y:.5g} {L} ({time.monotonic() - start[0]:.0f} s)", file=sys.stderr, flush=True)
    return progress


def run_assess(args) -> int:
    """``dfhunt assess --preset VEHICLE``: Hopf speed and kind, fold and lowest speeds (DF)."""
    refuse_unsupported(args, "assess")
    from ..studies.formatting import vehicle_analysis_text, vehicle_exact_text
    from ..studies.vehicle_analyses import vehicle_analysis

    model, said = vehicle_model_from_args(args)
    finer, said = _fold_tables(args, model, said)
    a = vehicle_analysis(model, _conicity_df(args), amplitudes=_grid(args, model), finer_profiles=finer,
                         exact=getattr(args, "exact", False), assumptions=said,
                         progress=_exact_progress(model))
    if getattr(args, "out", None):
        _write(args, "assessment", a, a.to_dict())
    if args.json:
        print_json(a.to_dict())
    else:
        print(vehicle_analysis_text(a))
        if a.exact is not None:
            print(vehicle_exact_text(a))
    return 0


def run_bifurcation(args) -> int:
    """``dfhunt bifurcation --preset VEHICLE``: the diagram (PNG), its rows (CSV) and summary.json."""
    refuse_unsupported(args, "bifurcation")
    from ..studies.formatting import vehicle_analysis_text
    from ..studies.vehicle_analyses import vehicle_analysis
    from ._common import OutputDirectory

    out_dir = OutputDirectory(args.out, args.force)
    model, said = vehicle_model_from_args(args)
    amplitudes = _grid(args, model)  # a bad grid is refused before the progress line
    print(f"dfhunt bifurcation: {model.vehicle.name}, {' and '.join(_variants(args))} conicity DF "
          "(harmonic balance) ...", file=sys.stderr)
    speeds = _speeds(args, model)
    a = vehicle_analysis(model, _conicity_df(args), amplitudes=amplitudes, assumptions=said)
    _write(args, "bifurcation", a, a.diagram_summary(speeds), out_dir=out_dir)
    print(vehicle_analysis_text(a))
    return 0


def _write(args, stem, analysis, data, out_dir=None):
    """``<stem>.png``, ``branches_<variant>.csv`` and ``<stem>.json`` (bifurcation: summary.json)
    into ``--out``, all or none."""
    import json

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..results import to_jsonable, write_text_safely
    from ._common import OutputDirectory

    out_dir = out_dir or OutputDirectory(args.out, args.force)
    with out_dir.writing() as stage:
        for d in analysis.diagrams:
            write_text_safely(stage / f"branches_{d.conicity_df}.csv", analysis.branches_csv(d.conicity_df))
        name = "summary.json" if stem == "bifurcation" else f"{stem}.json"
        write_text_safely(stage / name, json.dumps(to_jsonable(data), indent=2, allow_nan=False) + "\n")
        fig = analysis.plot().figure
        try:
            fig.savefig(stage / f"{stem}.png")
        finally:
            plt.close(fig)
    for p in out_dir.written:
        print(f"wrote {p}", file=sys.stderr)


def _model_and_speed(args):
    """``(model, said, speed)``: the vehicle model of the options and ``--speed`` (a unit allowed)
    in its units, > 0."""
    from ._common import SPEED, split_unit, unit_factor

    number, unit = split_unit(args.speed)
    speed = parse_float(number, "--speed")  # a malformed number is refused before the model
    model, said = vehicle_model_from_args(args)
    speed *= unit_factor(unit, "--speed", SPEED, model)
    if not speed > 0:
        raise ValueError(f"--speed must be > 0; got {args.speed!r}")
    return model, said, speed


def run_limit_cycles(args) -> int:
    """``dfhunt limit-cycles --preset VEHICLE --speed V``: every cycle of the diagram at ``V``."""
    refuse_unsupported(args, "limit-cycles")
    from ..studies.formatting import vehicle_cycles_text
    from ..studies.vehicle_analyses import vehicle_limit_cycles

    model, said, speed = _model_and_speed(args)
    r = vehicle_limit_cycles(model, speed, conicity_df=_conicity_df(args), amplitudes=_grid(args, model),
                             assumptions=said)
    if args.json:
        print_json(r.to_dict())
        return 0
    sys.stdout.write(vehicle_cycles_text(r))
    return 0


def _parse_vary(items, vehicle) -> dict:
    """``{name: values}`` of ``--vary NAME=V1,V2,...`` / ``NAME=START:STOP:STEP`` on a vehicle."""
    import numpy as np

    from ._common import parse_range

    out = {}
    for item in items:
        if "=" not in item:
            raise ValueError(f"--vary expects NAME=VALUES; got {item!r}")
        name, text = (s.strip() for s in item.split("=", 1))
        if name not in vehicle.parameters:
            raise ValueError(f"--vary: vehicle {vehicle.name!r} has no parameter {name!r}; available: "
                             f"{', '.join(vehicle.parameters)}")
        if name in out:
            raise ValueError(f"--vary: {name!r} given twice; give all its values in one --vary")
        values = (parse_range(text, f"--vary {name}") if ":" in text else
                  np.array([parse_float(v.strip(), f"--vary {name}") for v in text.split(",") if v.strip()]))
        if values.size == 0:
            raise ValueError(f"--vary {name}: no values in {text!r}")
        out[name] = values
    return out


def run_study(args) -> int:
    """``dfhunt study --preset VEHICLE --vary NAME=...``: the DF speeds for every value."""
    refuse_unsupported(args, "study")
    import time

    from ..studies.vehicle_study import vehicle_parameter_study

    model, said = vehicle_model_from_args(args)
    vary = _parse_vary(args.vary, model.vehicle)
    for name, values in vary.items():  # every value checked by the vehicle's builder first
        for v in values:
            try:
                model.vehicle.replace(**{name: float(v)})
            except ValueError as exc:
                raise ValueError(f"--vary {name}: {exc}") from None
    out_dir = None
    if args.out:
        from ._outdir import OutputDirectory

        out_dir = OutputDirectory(args.out, args.force)
    start = time.monotonic()

    def progress(done, total):
        print(f"dfhunt study: {model.vehicle.name} diagram {done}/{total} done "
              f"({time.monotonic() - start:.1f} s elapsed)", file=sys.stderr, flush=True)

    model = model.replace(conicity_df=args.conicity_df) if args.conicity_df not in (None, "both") else model
    study = vehicle_parameter_study(model, vary, grid=args.grid, amplitudes=_grid(args, model),
                                    progress=progress)
    data = study.to_dict()
    data["assumptions"] = said
    if out_dir is not None:
        _write_study(study, data, out_dir)
    if args.json:
        print_json(data)
        return 0
    from ..studies.formatting import vehicle_study_text

    sys.stdout.write(vehicle_study_text(study, model, said))
    return 0


def _write_study(study, data, out_dir) -> None:
    import json

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..results import to_jsonable, write_text_safely

    with out_dir.writing() as stage:
        study.to_csv(stage / "study.csv")
        write_text_safely(stage / "study.json", json.dumps(to_jsonable(data), indent=2, allow_nan=False) + "\n")
        fig, ax = plt.subplots(figsize=(7, 5))
        try:
            study.plot(ax=ax).savefig(stage / "peaks.png")
        finally:
            plt.close(fig)
    for p in out_dir.written:
        print(f"wrote {p}", file=sys.stderr)


def run_orbit(args) -> int:
    """``dfhunt orbit --preset VEHICLE --speed V``: the exact periodic orbits of the vehicle at ``V``,
    shot from every cycle of its describing-function diagram (``sidf`` unless ``--conicity-df``
    names one), with their Floquet stability and every wheelset's and the frame's amplitude."""
    refuse_unsupported(args, "orbit")
    if getattr(args, "branch", None):
        raise ValueError(f"--branch: a vehicle's exact branch ({args.preset}) is followed from its Hopf "
                         "point by `dfhunt assess --exact`; leave --branch out")
    from ..studies.formatting import vehicle_orbits_text
    from ..studies.vehicle_analyses import vehicle_orbit_analysis

    model, said, speed = _model_and_speed(args)
    variant = "sidf" if args.conicity_df in (None, "both") else args.conicity_df
    r = vehicle_orbit_analysis(model, speed, conicity_df=variant, assumptions=said)
    if args.json:
        print_json(r.to_dict())
        return 0
    sys.stdout.write(vehicle_orbits_text(r))
    return 0

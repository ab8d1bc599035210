"""The describing-function commands on a vehicle preset: ``limit-cycles``, ``bifurcation``, ``assess``.

``--profile`` and ``--flange`` apply to every wheelset (Python gives each its own); ``--set``
names the vehicle's parameters (SI).  Outputs name the vehicle and report the amplitude of every
wheelset and of the frame in the preset's units; ``--creep LAW:MU`` saturates every wheelset's
creep forces (each at its own amplitude).  What a vehicle does not have yet is refused in
one line: the Nyquist and closed-form routes, a wheel-rail pair's
``--wheel/--rail`` (``--profile wheel=W,rail=R`` works).  ``assess --check-folds`` (the default
on a pair) tests the folds on the pair's contact tables 2x and 4x finer.  ``assess
--exact`` adds the exact speeds of :func:`~dfhunt.vehicle.vehicle_exact_speeds` (minutes).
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


def _variants(args) -> tuple:
    from ..wheelset.report_df import CONICITY_DF_VARIANTS

    v = getattr(args, "conicity_df", None) or "report"
    return CONICITY_DF_VARIANTS if v == "both" else (v,)


def _diagrams(args, model):
    from ..vehicle import vehicle_bifurcation_diagram

    amps = _grid(args, model)
    return [vehicle_bifurcation_diagram(model.replace(conicity_df=v), amplitudes=amps)
            for v in _variants(args)]


def _point(diagram, key: str) -> dict:
    """A speed of the diagram with every coordinate's amplitude there (``modes_at``) and, at a fold,
    whether the contact table resolves it (None: not checked)."""
    sp = diagram.speeds
    at = {"fold": (sp.fold_speed, sp.fold_amplitude, sp.fold_at),
          "lowest": (sp.lowest_speed, sp.lowest_speed_amplitude, sp.lowest_speed_at)}[key]
    mode = diagram.modes_at.get(key, {})
    fold = _fold_of(diagram, at[0], at[1]) if at[2] == "fold" else None
    return {"speed": at[0], "amplitude_y_1": at[1], "at": at[2],
            "amplitudes": {q: a for q, (a, _) in mode.items()},
            "phases_deg": {q: p for q, (_, p) in mode.items()},
            "resolved": None if fold is None else fold.resolved,
            "resolution": "" if fold is None else fold.resolution}


def _fold_of(diagram, speed, amplitude):
    """The diagram's fold at ``speed`` and ``amplitude`` (the nearest), or None without folds."""
    if not diagram.folds:
        return None
    return min(diagram.folds, key=lambda f: (abs(f.speed - speed), abs(f.amplitude - amplitude)))


def _finer_tables(args, model):
    """The pair's contact tables 2x and 4x finer for ``--check-folds`` (default on for a pair), or
    None (``--no-check-folds``, or no pair); ``--check-folds`` on anything but a pair is refused."""
    from ._profiles import finer_pair_profiles

    if getattr(args, "check_folds", None) is False:
        return None
    finer = finer_pair_profiles(args, model.vehicle)
    if finer is None and getattr(args, "check_folds", None):
        raise ValueError(f"--check-folds recomputes a wheel-rail pair's contact on finer grids; "
                         f"--profile {args.profile} is no pair (give --profile wheel=W,rail=R, or drop "
                         "--check-folds)")
    return finer


def _checked(args, model, diagrams, said):
    """``(diagrams, said)``: on a contact table, the folds checked on finer tables (or said not to be)."""
    if not hasattr(model.profiles[0], "y_grid"):
        return diagrams, said
    finer = _finer_tables(args, model)
    if finer is None:
        return diagrams, said + ["the folds of the contact table are not checked against finer tables "
                                 "(--no-check-folds): a fold at a tiny amplitude may be the table's grid"]
    from ..geometry.fold_resolution import table_grid_step
    from ..vehicle import vehicle_fold_check

    amps = _grid(args, model)
    checked = [vehicle_fold_check(d, finer, amplitudes=amps) for d in diagrams]
    steps = ", ".join(f"{table_grid_step(p):.3g}" for p in (model.profiles[0], *finer))
    return checked, said + [f"folds checked: each followed through the contact tables of grid steps {steps} "
                            f"{model.units.length} on every wheelset (a fold the grid does not resolve is "
                            "flagged resolved = false, with the reason)"]


def _speeds_record(d) -> dict:
    T = d.model.units
    return {"conicity_df": d.conicity_df, "hopf_speed": d.hopf_speed,
            "hopf_frequency": d.hopf_frequency, "hopf_kind": d.hopf_kind,
            "hopf_mode": {q: {"ratio": a, "phase_deg": p} for q, (a, p) in d.modes_at.get("hopf", {}).items()},
            "hopf_resolved": d.hopf_resolved, "hopf_resolution": d.hopf_resolution,
            "fold": _point(d, "fold"), "lowest": _point(d, "lowest"),
            "folds": [f.to_dict() for f in d.folds],
            "units": {"speed": f"{T.length}/{T.time}", "frequency": f"rad/{T.time}",
                      "amplitude": T.length, "yaw and roll amplitudes": "rad", "phase": "deg"}}


def _kmh(model) -> float:
    return model.units.factor_to_si({"length": 1, "time": -1}) * 3.6


def _speed_line(name, v, at, model, hopf_speed=None) -> str:
    u = f"{model.units.length}/{model.units.time}"
    if at == "hopf" and hopf_speed is not None and v == v and v != hopf_speed:
        at = "other Hopf point, where the branch returns to zero amplitude"
    if v != v:
        return f"  {name:<14} none ({at}: the harmonic balance ends inside the validity before a " \
               "maximum; the branch was followed through its turning points in the leading wheelset's " \
               "amplitude)"
    return f"  {name:<14} {v:.3f} {u} ({v * _kmh(model):.2f} km/h, at the {at})"


def _modes_text(mode: dict, model) -> str:
    L = model.units.length
    return ", ".join(f"{q} {a:.4g} {L if q.startswith('y_') else 'rad'}" for q, (a, _) in mode.items()
                     if q.startswith("y_"))


def _unresolved(diagram, key) -> str:
    """`` -- NOT resolved by the contact table: why`` for a speed at a fold the table does not resolve."""
    p = _point(diagram, key)
    return f" -- NOT resolved by the contact table: {p['resolution']}" if p["resolved"] is False else ""


def _summary(model, diagrams, said) -> str:
    u = f"{model.units.length}/{model.units.time}"
    v = model.vehicle
    shown = diagrams[0].model if len(diagrams) == 1 else model
    lines = [f"vehicle: {v.name} ({v.units.name} units, {v.order} states, {v.n_wheelsets} wheelsets), "
             f"{repr(shown)}"]
    lines += [f"assumes: {s}" for s in said]
    for d in diagrams:
        sp = d.speeds
        lines.append(f"{d.conicity_df} conicity DF (harmonic balance, each wheelset at its own amplitude):")
        lines.append(f"  Hopf speed     {d.hopf_speed:.3f} {u} ({d.hopf_speed * _kmh(model):.2f} km/h), "
                     f"{d.hopf_kind}, {d.hopf_frequency:.4g} rad/{model.units.time}")
        lines.append(_speed_line("fold speed", sp.fold_speed, sp.fold_at, model, d.hopf_speed)
                     + _unresolved(d, "fold"))
        if "fold" in d.modes_at:
            lines.append(f"    amplitudes there: {_modes_text(d.modes_at['fold'], model)}")
        lines.append(_speed_line("lowest speed", sp.lowest_speed, sp.lowest_speed_at, model, d.hopf_speed)
                     + _unresolved(d, "lowest"))
        if "lowest" in d.modes_at:
            lines.append(f"    amplitudes there: {_modes_text(d.modes_at['lowest'], model)}")
    return "\n".join(lines)


def run_assess(args) -> int:
    """``dfhunt assess --preset VEHICLE``: Hopf speed and kind, fold and lowest speeds (DF)."""
    refuse_unsupported(args, "assess")
    model, said = vehicle_model_from_args(args)
    if hasattr(model.profiles[0], "y_grid"):
        _finer_tables(args, model)  # a refused --check-folds before any diagram
    elif getattr(args, "check_folds", None):
        raise ValueError(f"--check-folds recomputes a wheel-rail pair's contact on finer grids; "
                         f"--profile {args.profile} is no pair (give --profile wheel=W,rail=R, or drop "
                         "--check-folds)")
    diagrams, said = _checked(args, model, _diagrams(args, model), said)
    exact = _exact(model) if getattr(args, "exact", False) else None
    data = {"vehicle": model.vehicle.name, "order": model.order, "wheelsets": model.wheelsets,
            "profile": model.profiles[0].to_dict(), "lateral_blocks": diagrams[0].to_dict()["lateral_blocks"][0],
            "describing_function": [_speeds_record(d) for d in diagrams],
            "exact": None if exact is None else exact.to_dict(), "assumptions": said}
    if getattr(args, "out", None):
        _write(args, "assessment", diagrams, data)
    if args.json:
        print_json(data)
    else:
        print(_summary(model, diagrams, said))
        if exact is not None:
            print(_exact_text(exact, model))
    return 0


def _exact(model):
    """The exact speeds of the vehicle (:func:`~dfhunt.vehicle.vehicle_exact_speeds`: the exact orbit
    branch from the Hopf point, rigid track), one progress line per orbit on stderr."""
    import time

    from ..vehicle import vehicle_exact_speeds

    L, T = model.units.length, model.units.time
    print(f"dfhunt assess: following the exact orbit branch of {model.vehicle.name} (k_track = inf; "
          "minutes: each orbit integrates the monodromy matrix) ...", file=sys.stderr, flush=True)
    start = time.monotonic()

    def progress(count, orbit):
        y = orbit.amplitudes.get(orbit.lead, float("nan"))
        print(f"dfhunt assess: exact orbit {count}: V = {orbit.speed:.6g} {L}/{T}, {orbit.lead} "
              f"{y:.5g} {L} ({time.monotonic() - start:.0f} s)", file=sys.stderr, flush=True)

    return vehicle_exact_speeds(model.vehicle, list(model.profiles), lateral_blocks=model.lateral_blocks,
                                creep=model.creep, progress=progress)


def _exact_text(exact, model) -> str:
    u = f"{model.units.length}/{model.units.time}"
    return "\n".join([
        "exact periodic orbits (rigid track, no describing function):",
        f"  Hopf speed     {exact.hopf_speed:.3f} {u}, {exact.hopf_kind}",
        f"  fold speed     {exact.fold_speed:.3f} {u} (at the {exact.fold_at}, y_1 "
        f"{exact.fold_amplitude:.4g} {model.units.length})",
        f"  lowest speed   {exact.lowest_speed:.3f} {u} (at the {exact.lowest_speed_at}, y_1 "
        f"{exact.lowest_speed_amplitude:.4g} {model.units.length})"])


def run_bifurcation(args) -> int:
    """``dfhunt bifurcation --preset VEHICLE``: the diagram (PNG), its rows (CSV) and summary.json."""
    refuse_unsupported(args, "bifurcation")
    from ._common import OutputDirectory

    out_dir = OutputDirectory(args.out, args.force)
    model, said = vehicle_model_from_args(args)
    _grid(args, model)  # a bad grid is refused before the progress line
    print(f"dfhunt bifurcation: {model.vehicle.name}, {' and '.join(_variants(args))} conicity DF "
          "(harmonic balance) ...", file=sys.stderr)
    speeds = _speeds(args, model)
    diagrams = _diagrams(args, model)
    data = {"vehicle": model.vehicle.name, "assumptions": said,
            **{d.conicity_df: {k: v for k, v in d.to_dict().items() if k != "columns"} for d in diagrams}}
    if speeds is not None:  # every cycle at each requested speed, with each body's amplitude
        for d in diagrams:
            data[d.conicity_df]["speed_table"] = [
                {"speed": r["speed"], "cycles": [dict(c, mode={q: {"amplitude": a, "phase_deg": p}
                                                                for q, (a, p) in c["mode"].items()})
                                                  for c in r["cycles"]]} for r in d.speed_table(speeds)]
    _write(args, "bifurcation", diagrams, data, out_dir=out_dir)
    print(_summary(model, diagrams, said))
    return 0


def _write(args, stem, diagrams, data, out_dir=None):
    """``<stem>.png``, ``branches_<variant>.csv`` and ``<stem>.json`` (bifurcation: summary.json)
    into ``--out``, all or none."""
    import json

    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    from ..plotting.labels import refresh_labels
    from ..results import to_jsonable, write_text_safely
    from ._common import OutputDirectory

    out_dir = out_dir or OutputDirectory(args.out, args.force)
    with out_dir.writing() as stage:
        for d in diagrams:
            write_text_safely(stage / f"branches_{d.conicity_df}.csv", d.to_csv())
        name = "summary.json" if stem == "bifurcation" else f"{stem}.json"
        write_text_safely(stage / name, json.dumps(to_jsonable(data), indent=2, allow_nan=False) + "\n")
        fig, axes = plt.subplots(1, len(diagrams), figsize=(6.5 * len(diagrams), 5.5), squeeze=False)
        try:
            for d, ax in zip(diagrams, axes[0]):
                d.plot(ax=ax)
                ax.set_title(f"{ax.get_title()}\n({d.conicity_df} conicity DF)", fontsize=9)
            fig.tight_layout()
            refresh_labels(fig)  # the layout moved the lines under the labels placed before it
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

    model, said, speed = _model_and_speed(args)
    (d,) = _diagrams(args, model)
    cycles = d.cycles_at(speed)
    L, T = model.units.length, model.units.time
    import numpy as np

    # the centred vehicle's own eigenvalues at this speed (profile linearised on every wheelset)
    centre_stable = bool(np.max(np.linalg.eigvals(model.state_matrix(speed)).real) < 0)
    centre = "stable" if centre_stable else "unstable"
    if args.json:
        print_json({"vehicle": model.vehicle.name, "speed": speed, "conicity_df": d.conicity_df,
                    "centre_stable": centre_stable, "hopf_speed": d.hopf_speed,
                    "cycles": list(cycles), "assumptions": said,
                    "units": {"speed": f"{L}/{T}", "amplitude": L, "frequency": f"rad/{T}",
                              "mode": f"{L} (y_*) or rad (psi_*, phi_*); phase in deg"}})
        return 0
    print(f"# {len(cycles)} limit cycle(s) of {model.vehicle.name} at V = {speed:g} {L}/{T} "
          f"({speed * _kmh(model):.1f} km/h), harmonic balance, {d.conicity_df} conicity DF")
    print(f"# centred vehicle: linearly {centre} (linear critical speed = Hopf speed "
          f"{d.hopf_speed:.3f} {L}/{T}, the profile linearised at y = 0 on every wheelset)")
    for s in said:
        print(f"# {s}")
    for c in cycles:
        print(f"Y_1 = {c['amplitude']:.6g} {L}, {c['frequency']:.5g} rad/{T}, "
              f"{'stable' if c['stable'] else 'unstable'}; {_modes_text(c['mode'], model)}")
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
    from ._common import print_table

    u = f"{model.units.length}/{model.units.time}"
    print(f"# {len(study)} diagram(s) of {model.vehicle.name} on {model.profiles[0].name}, "
          f"{model.conicity_df.name} conicity DF, harmonic balance; speeds in {u}, amplitudes "
          f"(leading wheelset) in {model.units.length}")
    for s in said:
        print(f"# {s}")
    print_table(study.columns(), study.units)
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
    from ..vehicle import vehicle_periodic_orbit

    model, said, speed = _model_and_speed(args)
    variant = "sidf" if args.conicity_df in (None, "both") else args.conicity_df
    from ..vehicle import vehicle_bifurcation_diagram

    d = vehicle_bifurcation_diagram(model, conicity_df=variant)
    orbits, failures = [], []
    for c in d.cycles_at(speed):
        try:
            orbits.append(vehicle_periodic_orbit(model.vehicle, list(model.profiles), speed,
                                                 guess=c["amplitude"], lateral_blocks=model.lateral_blocks,
                                                 creep=model.creep))
        except ValueError as exc:
            failures.append(str(exc))
    return _print_orbits(args, model, speed, variant, orbits, failures, said)


def _print_orbits(args, model, speed, variant, orbits, failures, said) -> int:
    L, T = model.units.length, model.units.time
    if args.json:
        print_json({"vehicle": model.vehicle.name, "speed": speed, "guesses_from": variant,
                    "orbits": [o.to_dict() for o in orbits], "failures": failures,
                    "assumptions": said})
        return 0
    print(f"# {len(orbits)} exact orbit(s) of {model.vehicle.name} at V = {speed:g} {L}/{T} "
          f"({speed * _kmh(model):.1f} km/h), shot from the {variant} describing-function cycles "
          "(rigid track)")
    for s in said:
        print(f"# {s}")
    if not orbits and not failures:
        print("# the describing function predicts no cycle at this speed: no guess to shoot from")
    for o in orbits:
        amps = ", ".join(f"{q} {1e3 * a:.4g} mm" if L == "m" else f"{q} {a:.4g} {L}"
                         for q, a in o.amplitudes.items() if q.startswith("y_"))
        print(f"{'stable' if o.stable else 'unstable'} orbit, {o.frequency:.5g} rad/{T} "
              f"(max |mu| {o.max_multiplier:.4g}, trivial multiplier error "
              f"{o.trivial_multiplier_error:.1e}): {amps}")
    for f in failures:
        print(f"# no orbit: {f}")
    return 0

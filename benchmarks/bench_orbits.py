"""Benchmark: the describing-function bifurcation diagram against the exact orbit continuation.

Same model (garg-base with k_track = inf, garg-conical-new), same speed window, one run:

1. cost — wall time of the describing-function bifurcation diagram
   (:func:`dfhunt.wheelset.bifurcation_diagram`, both conicity variants) and of
   the exact orbit continuation in speed (:func:`dfhunt.orbit_branch`, shooting with
   Floquet multipliers, pseudo-arclength through the fold); and of a per-speed sweep:
   ``hunting_limit_cycles`` at every speed of a grid against
   :func:`dfhunt.describing_function_accuracy` (exact orbits at the same speeds);
2. accuracy — at every exact orbit of the branch, the relative amplitude error of each
   variant's cycle of the same stability at that speed, and the speed error
   ``V_DF(Y) - V_exact`` at the exact amplitude; the fold and Hopf speeds of each.

Run:  python benchmarks/bench_orbits.py [--out PATH | --update]
(JSON into a temporary directory by default; ``--update`` rewrites benchmarks/results/orbits.json)
"""

from __future__ import annotations

import json
import math
import platform
import sys
import time

import numpy as np
from _timing import output_parser, parse_args, write_results

import dfhunt
from dfhunt.wheelset import critical_speed_curve, get_preset, get_profile
from dfhunt.wheelset import bifurcation_diagram, hunting_limit_cycles

SPEED_WINDOW = (90.0, 190.0)
SWEEP_SPEEDS = np.r_[np.arange(90.0, 180.0, 10.0), np.arange(180.0, 185.51, 0.5)]
VARIANTS = ("report", "sidf")


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def matched_error(V, Y, stable, variant, params, profile):
    """Relative amplitude error of the variant's same-stability cycle nearest to (V, Y)."""
    cyc = [c for c in hunting_limit_cycles(params, profile, V, conicity_df=variant).cycles
           if bool(c.stable) == bool(stable)]
    if not cyc:
        return math.nan
    c = min(cyc, key=lambda c: abs(c.amplitude - Y))
    return (c.amplitude - Y) / Y


def fold_estimate(speed, amp):
    """Vertex of the parabola V(Y) through the three fastest branch points."""
    i = int(np.clip(np.argmax(speed), 1, len(speed) - 2))
    c = np.polyfit(amp[i - 1:i + 2], speed[i - 1:i + 2], 2)
    Yf = -c[1] / (2 * c[0])
    return float(Yf), float(np.polyval(c, Yf))


def main(argv=None):
    args = parse_args(output_parser("orbits", __doc__), argv)
    params = get_preset("garg-base").replace(k_track=math.inf)
    profile = get_profile("garg-conical-new")
    out = {"python": sys.version.split()[0], "platform": platform.platform(),
           "dfhunt": dfhunt.__version__, "speed_window": list(SPEED_WINDOW),
           "units": {"speed": "ft/s", "amplitude": "ft", "time": "s", "errors": "1 (relative)"}}

    # -- 1. bifurcation diagram vs continuation -------------------------------------------
    df_times, diagrams = {}, {}
    for v in VARIANTS:
        bifurcation_diagram(params, profile, conicity_df=v)  # warm-up
        df_times[v], diagrams[v] = timed(lambda v=v: bifurcation_diagram(params, profile, conicity_df=v))
    print("DF bifurcation diagrams:", {k: f"{t * 1e3:.1f} ms" for k, t in df_times.items()}, flush=True)
    count = [0]

    def progress(i, orbit):
        count[0] += 1

    t_branch, branch = timed(lambda: dfhunt.orbit_branch(params, profile, SPEED_WINDOW,
                                                         start_speed=182.0, step=0.02,
                                                         conicity_df="sidf", progress=progress))
    print(f"orbit continuation: {len(branch)} orbits in {t_branch:.2f} s", flush=True)
    errors = {v: np.array([matched_error(V, Y, s, v, params, profile)
                           for V, Y, s in zip(branch.speed, branch.amplitude, branch.stable)])
              for v in VARIANTS}
    speed_err = {v: critical_speed_curve(params, profile, branch.amplitude, conicity_df=v).V_cr
                 - branch.speed for v in VARIANTS}
    Yf, Vf = fold_estimate(branch.speed, branch.amplitude)
    # the fold to more digits: a fine continuation across it, and fold_orbit's maximization
    fine = dfhunt.orbit_branch(params, profile, (185.0, 190.0), start_speed=185.05, step=0.003,
                               max_step=0.003, conicity_df="sidf")
    Yf_fine, Vf_fine = fold_estimate(fine.speed, fine.amplitude)
    t_fold, fold = timed(lambda: dfhunt.fold_orbit(params, profile, branch))
    hopf_exact = float(critical_speed_curve(params, profile, [0.0]).V_cr[0])  # linear: DF at Y=0
    comparison = {}
    for v in VARIANTS:
        e = errors[v]
        m = np.isfinite(e)
        folds = [f for f in diagrams[v].folds if f.kind == "maximum"]
        comparison[v] = {
            "bifurcation_diagram_time_s": df_times[v],
            "cost_ratio_continuation_over_df": t_branch / df_times[v],
            "amplitude_error_rms": float(np.sqrt(np.mean(e[m] ** 2))),
            "amplitude_error_max_abs": float(np.max(np.abs(e[m]))),
            "orbits_without_a_df_cycle": int((~m).sum()),
            "speed_error_at_exact_amplitude_max_abs_ft_s": float(np.nanmax(np.abs(speed_err[v]))),
            "fold_speed_ft_s": float(folds[0].speed) if folds else None,
            "fold_amplitude_ft": float(folds[0].amplitude) if folds else None,
            "hopf_speed_ft_s": float(diagrams[v].hopf_speed),
        }
    out["continuation"] = {
        "time_s": t_branch, "orbits": len(branch), "stop_reasons": list(branch.stop_reasons),
        "fold_speed_ft_s (parabola through the 3 fastest branch orbits)": Vf,
        "fold_amplitude_ft (same)": Yf,
        "fold_speed_ft_s (fine continuation, step 0.003)": Vf_fine,
        "fold_amplitude_ft (fine continuation)": Yf_fine,
        "fold_speed_ft_s (fold_orbit)": fold.speed, "fold_amplitude_ft (fold_orbit)": fold.amplitude,
        "fold_orbit_time_s": t_fold,
        "fold_multipliers_minus_1": [abs(complex(m) - 1) for m in fold.floquet_multipliers],
        "hopf_speed_ft_s (linear, exact)": hopf_exact,
        "speed_range_ft_s": [float(branch.speed.min()), float(branch.speed.max())],
        "amplitude_range_ft": [float(branch.amplitude.min()), float(branch.amplitude.max())],
        "max_trivial_multiplier_error": float(branch.trivial_multiplier_error.max()),
    }
    out["bifurcation_vs_continuation"] = comparison
    out["branch"] = {"speed": branch.speed.tolist(), "amplitude": branch.amplitude.tolist(),
                     "stable": branch.stable.tolist(),
                     **{f"amplitude_error_{v}": [None if not np.isfinite(x) else float(x)
                                                 for x in errors[v]] for v in VARIANTS}}

    # -- 2. per-speed sweep: DF cycles vs exact orbits at the same speeds ---------------------
    t_df_sweep = {}
    for v in VARIANTS:
        t_df_sweep[v], _ = timed(lambda v=v: [hunting_limit_cycles(params, profile, V, conicity_df=v)
                                              for V in SWEEP_SPEEDS])
    t_exact_sweep, table = timed(lambda: dfhunt.describing_function_accuracy(params, profile, SWEEP_SPEEDS))
    print(f"sweep over {SWEEP_SPEEDS.size} speeds: exact {t_exact_sweep:.2f} s, "
          f"DF {', '.join(f'{v} {t:.3f} s' for v, t in t_df_sweep.items())}", flush=True)
    out["speed_sweep"] = {
        "speeds": SWEEP_SPEEDS.tolist(), "exact_time_s": t_exact_sweep,
        "df_time_s": t_df_sweep,
        "cost_ratio_exact_over_df": {v: t_exact_sweep / t for v, t in t_df_sweep.items()},
        "summary": table.summary(), "verdict": table.verdict(),
        "spurious_df_cycles": [list(s) for s in table.spurious],
    }
    print(json.dumps({k: out[k] for k in ("continuation", "bifurcation_vs_continuation")}, indent=2))
    print(table.verdict())
    write_results(args, json.dumps(out, indent=2, allow_nan=False, default=float) + "\n")


if __name__ == "__main__":
    main()

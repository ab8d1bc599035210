"""Benchmark: limit cycles and bifurcation diagrams, every route side by side.

1. The wheelset bifurcation diagram (garg-base + garg-conical-new, >= 2000 amplitudes)
   by each route (closed form, harmonic balance, Nyquist), both conicity variants:
   wall time and the largest relative speed difference from the closed form.
2. ``hunting_limit_cycles`` at one speed by each route.
3. The generic SISO solver ``dfhunt.find_limit_cycles`` against python-control's
   ``describing_function_response`` on the same loops: cycles found, amplitude,
   frequency, the residual |1 + G N| of each answer, wall time.

Run:  python benchmarks/bench_limit_cycles.py [--out PATH | --update]
(JSON into a temporary directory by default; ``--update`` rewrites benchmarks/results/limit_cycles.json)
"""

from __future__ import annotations

import json
import platform
import sys
import warnings

import control
import numpy as np
from _timing import best_time, output_parser, parse_args, write_results

import dfhunt
from dfhunt.wheelset import get_preset, get_profile
from dfhunt.wheelset import HUNTING_METHODS, SPEED_METHODS, bifurcation_diagram, hunting_limit_cycles

REPEATS = 3




def bench_bifurcation():
    params, profile = get_preset("garg-base"), get_profile("garg-conical-new")
    rows = []
    for n in (2001, 10001):
        Y = np.linspace(0.0, profile.max_amplitude, n)
        for variant in ("report", "sidf"):
            ref = None
            for m in SPEED_METHODS:
                t, d = best_time(lambda: bifurcation_diagram(params, profile, conicity_df=variant,
                                                             method=m, amplitudes=Y), REPEATS)
                if m == "closed-form":
                    ref = d
                rows.append({
                    "amplitudes": n, "conicity_df": variant, "method": m, "seconds": t,
                    "max_rel_speed_diff_vs_closed_form": float(np.nanmax(np.abs(d.speed / ref.speed - 1))),
                    "hopf_speed": d.hopf_speed,
                    "folds": [(f.speed, f.amplitude, f.kind) for f in d.folds],
                    "lowest_speed": d.lowest_speed, "lowest_speed_at": d.lowest_speed_at,
                })
                print(f"bifurcation n={n} {variant:6s} {m:17s} {t*1e3:9.1f} ms  "
                      f"max|dV/V|={rows[-1]['max_rel_speed_diff_vs_closed_form']:.1e}", file=sys.stderr)
    return rows


def bench_hunting():
    params, profile = get_preset("garg-base"), get_profile("garg-conical-new")
    rows = []
    for V in (150.0, 182.0):
        for m in HUNTING_METHODS:
            t, r = best_time(lambda: hunting_limit_cycles(params, profile, V, method=m), REPEATS)
            rows.append({"speed": V, "method": m, "seconds": t,
                         "cycles": [(c.amplitude, c.frequency, c.stable, c.residual) for c in r.cycles]})
            print(f"hunting V={V} {m:17s} {t*1e3:8.1f} ms {len(r.cycles)} cycle(s)", file=sys.stderr)
    return rows


def _residual(G, N, A, w):
    return float(abs(1 + complex(G(1j * w)) * complex(N(A))))


def bench_siso():
    from dfhunt.nonlinearities import backlash
    from dfhunt.nonlinearities import dead_zone
    from dfhunt.nonlinearities import relay
    from dfhunt.nonlinearities import saturation

    cases = [
        ("saturation, 8/(s^3+2s^2+2s+1)", control.tf(8, [1, 2, 2, 1]), saturation(1.0),
         control.saturation_nonlinearity(1.0), np.geomspace(1.001, 1e3, 300)),
        ("relay with dead zone 0.2, 4/(s(s+1)(s+2))", control.tf(4, [1, 3, 2, 0]),
         relay(1.0, dead_zone=0.2), relay(1.0, dead_zone=0.2), np.geomspace(0.201, 50, 300)),
        ("relay with hysteresis 0.1, 1/(s(s+1)(s+2))", control.tf(1, [1, 3, 2, 0]),
         relay(1.0, hysteresis=0.1), control.relay_hysteresis_nonlinearity(1.0, 0.1),
         np.geomspace(0.101, 50, 300)),
        ("backlash 0.4, 8/(s^3+2s^2+2s+1)", control.tf(8, [1, 2, 2, 1]), backlash(0.4),
         control.friction_backlash_nonlinearity(0.4), np.geomspace(0.201, 100, 300)),
        ("dead zone 0.5, 8/(s^3+2s^2+2s+1)", control.tf(8, [1, 2, 2, 1]), dead_zone(0.5),
         dead_zone(0.5), np.geomspace(0.5, 500, 300)),
    ]
    # the wheelset's conicity loop at 150 ft/s with K_g*, K_a* frozen at the cycle's amplitude
    from dfhunt.nonlinearities.profile_terms import conicity_block
    from dfhunt.wheelset import Wheelset
    from dfhunt.wheelset.report_df import series_stiffness

    params, profile = get_preset("garg-base"), get_profile("garg-conical-new")
    Y0 = hunting_limit_cycles(params, profile, 150.0).cycles[0].amplitude
    kg = float(series_stiffness(profile.gravitational_stiffness_df(Y0, params.W, params.l), params.k_track))
    ka = float(profile.yaw_gravitational_stiffness_df(Y0, params.W, params.l))
    loop = Wheelset(params).conicity_loop(150.0, kg, ka)
    cb = conicity_block(profile, "report")
    cases.append((f"wheelset conicity loop, V=150 ft/s, K frozen at Y={Y0:.6f} ft", loop, cb, cb,
                  np.linspace(0.001, 0.185, 300)))
    rows = []
    for name, G, blk, pc_blk, A in cases:
        grid = A if name.startswith("wheelset") else None  # the profile block needs its validity grid
        t_df, res = best_time(lambda: dfhunt.find_limit_cycles(G, blk, grid), REPEATS)
        N = lambda a: complex(np.asarray(blk.describing_function(a)))
        ours = [{"amplitude": c.amplitude, "frequency": c.frequency, "stable": c.stable,
                 "residual": _residual(G, N, c.amplitude, c.frequency)} for c in res.cycles]
        try:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")
                t_pc, pc = best_time(lambda: control.describing_function_response(G, pc_blk, A), REPEATS)
            theirs = [{"amplitude": float(a), "frequency": float(w), "residual": _residual(G, N, a, w)}
                      for a, w in pc.intersections]
            pc_error = None
        except Exception as exc:  # python-control's failures are part of the comparison
            t_pc, theirs, pc_error = None, None, f"{type(exc).__name__}: {exc}"
        rows.append({"loop": name, "dfhunt": {"seconds": t_df, "cycles": ours},
                     "python_control": {"seconds": t_pc, "intersections": theirs, "error": pc_error}})
        print(f"SISO {name:45s} dfhunt {t_df*1e3:7.1f} ms {len(ours)} cycle(s) | python-control "
              + (f"{t_pc*1e3:7.1f} ms {len(theirs)}" if theirs is not None else f"failed: {pc_error[:60]}"),
              file=sys.stderr)
    return rows


def main(argv=None):
    args = parse_args(output_parser("limit_cycles", __doc__), argv)
    data = {
        "python": platform.python_version(), "numpy": np.__version__, "control": control.__version__,
        "machine": platform.machine(), "repeats": REPEATS,
        "bifurcation": bench_bifurcation(), "hunting_limit_cycles": bench_hunting(), "siso": bench_siso(),
    }
    write_results(args, json.dumps(dfhunt.results.to_jsonable(data), indent=2, allow_nan=False) + "\n")


if __name__ == "__main__":
    main()

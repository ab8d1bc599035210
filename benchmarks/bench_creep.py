"""Benchmark: creep saturation — the vector harmonic balance against exact orbits and brute force.

Same model throughout: garg-base with ``k_track = inf`` on the new conical wheel, the true
first-harmonic conicity describing function, the Shen-Hedrick-Elkins creep law.

1. first harmonic of the creep saturation (:class:`dfhunt.engine.vector_maps.RadialMap`) on
   1000 random ellipses: wall time, and the error against a 2^14-point trapezoidal rule
   (spectrally accurate for Polach's analytic law);
2. bifurcation diagrams for linear creep and mu = 0.5, 0.3, 0.15, 0.05: wall time, Hopf
   speed, folds, the lowest speed with a limit cycle (the nonlinear critical speed) and the
   largest amplitude any cycle reaches;
3. exact orbits (shooting, Floquet) from every harmonic-balance cycle at 179.5, 183 and
   186 ft/s for mu = 0.3, and at 150 ft/s for linear creep and mu = 3, 0.5, 0.48: amplitude
   and frequency errors of the balance, stability of both, wall time per orbit;
4. the exact fold at mu = 0.3 (:func:`dfhunt.wheelset.fold_orbit` on an orbit branch) against
   the balance's.

Run:  python benchmarks/bench_creep.py   (writes benchmarks/results/creep.json)
"""

from __future__ import annotations

import json
import math
import platform
import sys
import time
from pathlib import Path

import numpy as np

from dfhunt.engine.vector_maps import RadialMap
from dfhunt.wheelset import (
    bifurcation_diagram,
    fold_orbit,
    get_creep_law,
    get_preset,
    get_profile,
    hunting_limit_cycles,
    orbit_branch,
    periodic_orbit,
)

OUT = Path(__file__).resolve().parent / "results" / "creep.json"
AMPS = np.linspace(0.0, 0.185, 371)
MUS = ("linear", "she:0.5", "she:0.3", "she:0.15", "she:0.05")


def timed(fn):
    t = time.perf_counter()
    out = fn()
    return time.perf_counter() - t, out


def first_harmonic_accuracy():
    rng = np.random.default_rng(0)
    V = (rng.normal(size=(1000, 2)) + 1j * rng.normal(size=(1000, 2))) * rng.uniform(0.01, 30, (1000, 1))
    out = {}
    for name in ("she", "polach"):
        law = get_creep_law(name)
        m = RadialMap(law.force, ratio=law.ratio, slope=law.slope, breakpoints=law.breakpoints)
        t_phi, phi = timed(lambda: m.first_harmonic(V))
        t_jac, _ = timed(lambda: m.first_harmonic(V, jacobian=True))
        n = 2 ** 14
        th = np.arange(n) * 2 * np.pi / n
        ref = np.empty_like(phi)
        for i in range(0, V.shape[0], 50):  # chunks of the brute-force reference (memory)
            v = V[i:i + 50].real[:, None, :] * np.cos(th)[:, None] - V[i:i + 50].imag[:, None, :] * np.sin(th)[:, None]
            r = np.linalg.norm(v, axis=-1)
            ref[i:i + 50] = (v * law.ratio(r)[..., None] * np.exp(-1j * th)[:, None]).sum(1) * (2 / n)
        err = np.max(np.abs(phi - ref), axis=1) / np.max(np.abs(ref), axis=1)
        out[name] = {"ellipses": V.shape[0], "time_s": t_phi, "time_with_jacobian_s": t_jac,
                     "max_rel_error_vs_trapezoid_2^14": float(err.max())}
        print(f"first harmonic ({name}): {V.shape[0]} ellipses in {1e3 * t_phi:.1f} ms "
              f"({1e3 * t_jac:.1f} ms with the Jacobian); max relative difference from the "
              f"2^14-point trapezoid {err.max():.1e}", flush=True)
    return out


def diagrams(params, profile):
    out = {}
    for c in MUS:
        t, d = timed(lambda: bifurcation_diagram(params, profile, conicity_df="sidf", creep=c, amplitudes=AMPS))
        ymax = float(d.amplitude[d.valid].max())
        out[c] = {"time_s": t, "hopf_speed": d.hopf_speed, "hopf_kind": d.hopf_kind,
                  "folds": [f.to_dict() for f in d.folds], "lowest_speed": d.lowest_speed,
                  "lowest_speed_at": d.lowest_speed_at, "largest_amplitude": ymax}
        folds = "; ".join(f"{f.kind} {f.speed:.2f} ft/s at Y = {f.amplitude:.4f} ft" for f in d.folds)
        print(f"{c:9s} ({t:5.1f} s, {AMPS.size} amplitudes): Hopf {d.hopf_speed:.3f} ft/s; folds "
              f"{folds or 'none'}; lowest speed with a cycle {d.lowest_speed:.2f} ft/s ({d.lowest_speed_at}); "
              f"largest cycle amplitude {ymax:.4f} ft", flush=True)
    return out


def exact_checks(params, profile):
    rows = []
    cases = [("she:0.3", 179.5), ("she:0.3", 183.0), ("she:0.3", 186.0), ("linear", 150.0),
             ("she:3", 150.0), ("she:0.5", 150.0), ("she:0.48", 150.0)]
    for c, V in cases:
        hb = hunting_limit_cycles(params, profile, V, conicity_df="sidf", creep=c, method="harmonic-balance",
                                  amplitudes=AMPS)
        for cyc in hb.cycles:
            try:
                t, o = timed(lambda: periodic_orbit(params, profile, V, guess=cyc, creep=c))
            except ValueError as exc:
                rows.append({"creep": c, "speed": V, "hb_amplitude": cyc.amplitude, "hb_stable": cyc.stable,
                             "exact": None, "reason": str(exc)[:120]})
                print(f"{c:8s} {V:6.1f}: HB {cyc.amplitude:.4f} ({'stable' if cyc.stable else 'unstable'}) "
                      f"-> no orbit", flush=True)
                continue
            row = {"creep": c, "speed": V, "hb_amplitude": cyc.amplitude, "hb_stable": cyc.stable,
                   "exact_amplitude": o.amplitude, "exact_stable": o.stable,
                   "max_nontrivial_modulus": o.max_nontrivial_modulus,
                   "amplitude_error": cyc.amplitude / o.amplitude - 1,
                   "frequency_error": cyc.frequency / o.frequency - 1, "time_s": t}
            rows.append(row)
            print(f"{c:8s} {V:6.1f}: HB {cyc.amplitude:.4f} ({'stable' if cyc.stable else 'unstable'}) -> exact "
                  f"{o.amplitude:.4f} ({'stable' if o.stable else 'unstable'}, |mu|max {o.max_nontrivial_modulus:.3f}); "
                  f"amplitude error {100 * row['amplitude_error']:+.2f} %, frequency {100 * row['frequency_error']:+.2f} % "
                  f"({t:.1f} s)", flush=True)
    return rows


def exact_fold(params, profile):
    t, br = timed(lambda: orbit_branch(params, profile, (176.0, 195.0), start_speed=183.0, conicity_df="sidf",
                                       creep="she:0.3"))
    out = {"branch_time_s": t, "branch_orbits": len(br), "stop_reasons": list(br.stop_reasons)}
    try:
        t2, f = timed(lambda: fold_orbit(params, profile, br))
        out.update({"fold_speed": f.speed, "fold_amplitude": f.amplitude, "fold_time_s": t2})
        print(f"exact fold at mu = 0.3: {f.speed:.3f} ft/s at Y = {f.amplitude:.4f} ft "
              f"(branch of {len(br)} orbits in {t:.0f} s, fold in {t2:.0f} s)", flush=True)
    except ValueError as exc:
        out["fold_error"] = str(exc)
        print(f"exact fold at mu = 0.3: {exc}", flush=True)
    return out


def main():
    params = get_preset("garg-base").replace(k_track=math.inf)
    profile = get_profile("garg-conical-new")
    res = {"python": sys.version.split()[0], "machine": platform.machine(),
           "first_harmonic": first_harmonic_accuracy(), "diagrams": diagrams(params, profile),
           "exact_checks": exact_checks(params, profile), "exact_fold_mu_0.3": exact_fold(params, profile)}
    OUT.write_text(json.dumps(res, indent=2, default=float) + "\n")
    print(f"wrote {OUT}")


if __name__ == "__main__":
    main()

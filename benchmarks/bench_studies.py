"""Benchmark: parameter families against loops, and the Hurwitz brackets against eigenvalues.

1. ``critical_speed_curve`` for 1000 values of ``k_psi`` x 100 amplitudes: a loop over
   ``params.replace(k_psi=k)`` against the family ``params.sweep(k_psi=...)`` computed at
   once — wall times side by side, and every column compared (they must be identical).
2. The closed-form bifurcation diagram of 100 members (2001 amplitudes each): a loop over
   ``bifurcation_diagram(params.replace(...))`` against ``bifurcation_diagram(family)``.
3. ``linear_stability`` of 1000 members by each route: loop against family.
4. The speed brackets of the harmonic-balance and Nyquist routes (2001 amplitudes x 41
   speeds): the spectral abscissa of the 4x4 state matrices (the previous implementation,
   re-typed here) against the Hurwitz sign test — time, identical flags, and the share of
   the route's time the eigenvalue bracketing took.

Run:  python benchmarks/bench_studies.py [--out FILE] [--update]
      (JSON to FILE, default a temporary file; --update also records benchmarks/results/studies.json)
"""

from __future__ import annotations

import argparse
import json
import math
import os
import platform
import sys
import tempfile
from pathlib import Path

import numpy as np
from _timing import best_time

import dfhunt
from dfhunt.engine.roots import bracketed_roots
from dfhunt.wheelset import (
    LINEAR_METHODS,
    SPEED_METHODS,
    QuasiLinearWheelset,
    bifurcation_diagram,
    critical_speed_curve,
    default_amplitude_grid,
    get_preset,
    get_profile,
    linear_stability,
)
from dfhunt.wheelset.linear import hurwitz_margin
from dfhunt.wheelset.speed_at_amplitude import (
    SPEED_BRACKET_FACTORS,
    SPEED_START_XTOL_REL,
    _speed_brackets,  # the function measured: the routes' bracketing step
)

RECORDED = Path(__file__).resolve().parent / "results" / "studies.json"
PARAMS, PROFILE = get_preset("garg-base"), get_profile("garg-conical-new")


def _identical(a, b) -> bool:
    a, b = np.asarray(a), np.asarray(b)
    return a.shape == b.shape and (np.array_equal(a, b, equal_nan=True) if a.dtype.kind == "f"
                                   else np.array_equal(a, b))


def bench_curve_family(n_values=1000, n_amplitudes=100, repeats=3):
    ks = np.geomspace(5e4, 5e5, n_values)
    Y = np.linspace(0.005, 0.185, n_amplitudes)
    t_loop, loop = best_time(lambda: [critical_speed_curve(PARAMS.replace(k_psi=k), PROFILE, Y) for k in ks],
                             repeats)
    t_fam, fam = best_time(lambda: critical_speed_curve(PARAMS.sweep(k_psi=ks), PROFILE, Y), 5 * repeats)
    same = all(_identical(getattr(fam, c), np.stack([np.asarray(getattr(x, c)) for x in loop]))
               for c in fam._columns)
    row = {"values": n_values, "amplitudes": n_amplitudes, "loop_seconds": t_loop,
           "family_seconds": t_fam, "speedup": t_loop / t_fam, "identical": same}
    print(f"critical_speed_curve {n_values} k_psi x {n_amplitudes} Y1: loop {t_loop * 1e3:8.1f} ms, "
          f"family {t_fam * 1e3:6.2f} ms, x{row['speedup']:.0f}, identical: {same}", file=sys.stderr)
    return row


def bench_bifurcation_family(n_values=100, repeats=2):
    ks = np.linspace(2e3, 1e5, n_values)
    t_loop, loop = best_time(lambda: [bifurcation_diagram(PARAMS.replace(k_y=k), PROFILE) for k in ks], repeats)
    t_fam, fam = best_time(lambda: bifurcation_diagram(PARAMS.sweep(k_y=ks), PROFILE), repeats)
    same = True
    for i, d in enumerate(loop):
        m = fam.member(i)
        same &= all(_identical(getattr(m, c), getattr(d, c)) for c in d._columns)
        same &= m.folds == d.folds and m.hopf_speed == d.hopf_speed and m.lowest_speed == d.lowest_speed
    row = {"values": n_values, "amplitudes": int(fam.amplitude.size), "loop_seconds": t_loop,
           "family_seconds": t_fam, "speedup": t_loop / t_fam, "identical": bool(same),
           "folds": int(sum(len(f) for f in fam.folds))}
    print(f"bifurcation_diagram {n_values} k_y x {fam.amplitude.size} Y1: loop {t_loop * 1e3:8.1f} ms, "
          f"family {t_fam * 1e3:6.1f} ms, x{row['speedup']:.0f}, identical: {same}", file=sys.stderr)
    return row


def bench_linear_family(n_values=1000, repeats=2):
    ks = np.geomspace(5e4, 5e5, n_values)
    rows = []
    for m in LINEAR_METHODS:
        t_loop, loop = best_time(lambda: [linear_stability(PARAMS.replace(k_psi=k), 0.05, method=m) for k in ks],
                                 repeats)
        t_fam, fam = best_time(lambda: linear_stability(PARAMS.sweep(k_psi=ks), 0.05, method=m), repeats)
        same = (_identical(fam.critical_speed, [r.critical_speed for r in loop])
                and _identical(fam.oscillation_frequency, [r.oscillation_frequency for r in loop]))
        rows.append({"method": m, "values": n_values, "loop_seconds": t_loop, "family_seconds": t_fam,
                     "speedup": t_loop / t_fam, "identical": bool(same)})
        print(f"linear_stability {m:14s} {n_values} k_psi: loop {t_loop * 1e3:8.1f} ms, family "
              f"{t_fam * 1e3:7.2f} ms, x{t_loop / t_fam:.0f}, identical: {same}", file=sys.stderr)
    return rows


def _eigenvalue_brackets(problem, Y):
    """The previous implementation of the speed brackets: spectral abscissa on the grid."""
    p = problem.params
    alpha = problem.conicity(Y)
    with np.errstate(invalid="ignore", divide="ignore"):
        scale = np.sqrt(p.r0 * p.l / alpha) * math.sqrt(p.k_psi / p.C)
    ok = np.isfinite(scale) & (alpha > 0)
    scale = np.where(ok, scale, 1.0)
    Vg = scale[:, None] * SPEED_BRACKET_FACTORS[None, :]

    def critical(y, v):
        ev = np.linalg.eigvals(problem.state_matrix(y, v))
        k = np.argmax(ev.real, axis=-1)
        lam = np.take_along_axis(ev, k[..., None], axis=-1)[..., 0]
        return lam.real, np.abs(lam.imag)

    sig, _ = critical(Y[:, None], Vg)
    cross = (sig[:, :-1] < 0) & (sig[:, 1:] >= 0)
    has = ok & cross.any(axis=1)
    j = np.argmax(cross, axis=1)
    rows = np.nonzero(has)[0]
    V = np.full(Y.shape, np.nan)
    W = np.full(Y.shape, np.nan)
    if rows.size:
        jr, yr = j[rows], Y[rows]
        v = bracketed_roots(lambda vv: critical(yr, vv)[0], Vg[rows, jr], Vg[rows, jr + 1],
                            sig[rows, jr], sig[rows, jr + 1], xtol_rel=SPEED_START_XTOL_REL)
        V[rows] = v
        W[rows] = critical(yr, v)[1]
    return V, W, sig < 0


def bench_brackets(repeats=3):
    rows = []
    Y = default_amplitude_grid(PROFILE)
    for variant in ("report", "sidf"):
        prob = QuasiLinearWheelset(PARAMS, PROFILE, variant, ())
        t_eig, (Ve, We, flags_eig) = best_time(lambda: _eigenvalue_brackets(prob, Y), repeats)
        t_hur, (Vh, Wh) = best_time(lambda: _speed_brackets(prob, Y), 5 * repeats)
        p = PARAMS
        alpha, kg, ka = prob.conicity(Y), prob.lateral_stiffness(Y), prob.yaw_stiffness(Y)
        scale = np.sqrt(p.r0 * p.l / alpha) * math.sqrt(p.k_psi / p.C)
        Vg = scale[:, None] * SPEED_BRACKET_FACTORS[None, :]
        t_sign, flags_h = best_time(lambda: hurwitz_margin(p, Vg, alpha[:, None], kg[:, None], ka[:, None]) > 0,
                                    5 * repeats)
        t_eig_sign, _ = best_time(lambda: np.max(np.linalg.eigvals(prob.state_matrix(Y[:, None], Vg)).real,
                                                 axis=-1) < 0, repeats)
        row = {"conicity_df": variant, "amplitudes": int(Y.size), "speeds": int(SPEED_BRACKET_FACTORS.size),
               "eigenvalue_bracket_seconds": t_eig, "hurwitz_bracket_seconds": t_hur,
               "bracket_speedup": t_eig / t_hur, "eigenvalue_sign_seconds": t_eig_sign,
               "hurwitz_sign_seconds": t_sign, "sign_test_speedup": t_eig_sign / t_sign,
               "identical_flags": bool(np.array_equal(flags_eig, flags_h)),
               "max_rel_start_speed_difference": float(np.nanmax(np.abs(Vh / Ve - 1)))}
        for m in ("harmonic-balance", "nyquist"):
            t_route, _ = best_time(lambda: SPEED_METHODS[m](prob, Y), repeats)
            before = t_route - t_hur + t_eig  # the same route with the eigenvalue brackets
            row[f"{m}_seconds"] = t_route
            row[f"{m}_seconds_with_eigenvalue_brackets"] = before
            row[f"{m}_eigenvalue_bracket_share"] = t_eig / before
        rows.append(row)
        print(f"brackets {variant:6s}: eigenvalues {t_eig * 1e3:7.1f} ms, Hurwitz {t_hur * 1e3:6.2f} ms "
              f"(x{row['bracket_speedup']:.0f}; sign test alone x{row['sign_test_speedup']:.0f}), identical "
              f"flags: {row['identical_flags']}; eigenvalue brackets were "
              f"{row['harmonic-balance_eigenvalue_bracket_share']:.0%} / "
              f"{row['nyquist_eigenvalue_bracket_share']:.0%} of harmonic balance / Nyquist", file=sys.stderr)
    return rows


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--out", default=None, help="JSON output file (default: a temporary file)")
    ap.add_argument("--update", action="store_true", help=f"also record the results in {RECORDED}")
    args = ap.parse_args(argv)
    result = {
        "curve_family": bench_curve_family(),
        "bifurcation_family": bench_bifurcation_family(),
        "linear_family": bench_linear_family(),
        "brackets": bench_brackets(),
        "environment": {"python": platform.python_version(), "numpy": np.__version__,
                        "dfhunt": dfhunt.__version__, "machine": platform.machine(),
                        "cpus": os.cpu_count(), "load_average_1min": os.getloadavg()[0]},
    }
    text = json.dumps(result, indent=2) + "\n"
    out = Path(args.out) if args.out else Path(tempfile.mkstemp(prefix="bench_studies_", suffix=".json")[1])
    out.write_text(text)
    print(f"wrote {out}", file=sys.stderr)
    if args.update:
        RECORDED.write_text(text)
        print(f"wrote {RECORDED}", file=sys.stderr)
    ok = (result["curve_family"]["identical"] and result["curve_family"]["speedup"] >= 50
          and result["bifurcation_family"]["identical"]
          and all(r["identical"] for r in result["linear_family"])
          and all(r["identical_flags"] for r in result["brackets"]))
    return 0 if ok else 1


if __name__ == "__main__":
    sys.exit(main())

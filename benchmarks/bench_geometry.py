"""Benchmark: real wheel-rail geometry, measured side by side in one run.

1. Contact geometry of the EN 15302 cases E1/E2 on the reference grid (137 y values):
   wall time, agreement with the reference Delta_r (max |error| on |y| <= 6.2 mm) and of the
   EN 15302 conicity from our own Delta_r (worst |error| / tolerance).
2. EN 15302 and harmonic equivalent conicity from the reference tables at 66 amplitudes: wall
   time and worst |error| against the published reference.
3. Describing functions of a tabulated pair (S1002/UIC60 if ../shared is present, else a cubic
   table): the 'midpoint' quadrature beside the default 'engine' one (breakpoint-exact
   integration of the interpolated table) — wall time and largest relative difference.

Run:  python benchmarks/bench_geometry.py   (writes benchmarks/results/geometry.json)
"""

from __future__ import annotations

import dataclasses
import json
import platform
import sys
from pathlib import Path

import numpy as np
from _timing import best_time

from dfhunt.engine.describing import describing_function
from dfhunt.geometry import (
    contact_geometry, en15302_tolerance, equivalent_conicity, read_delta_r_table, read_profile,
    TabulatedProfile,
)

REPEATS = 5
ROOT = Path(__file__).resolve().parents[1]
SHARED = ROOT.parent / "shared"
OUT = ROOT / "benchmarks" / "results" / "geometry.json"




def main() -> int:
    results = {"python": sys.version.split()[0], "machine": platform.machine(), "cases": {}}
    en = SHARED / "en15302"
    if en.is_dir():
        rail = read_profile(en / "SUIC519A.dat", kind="rail")
        for case, wheel in (("E1", "RUIC519A"), ("E2", "RUIC519B")):
            w = read_profile(en / f"{wheel}.dat", kind="wheel")
            ref = read_delta_r_table(en / f"en15302_{case}_delta_r.csv")
            con = np.loadtxt(en / f"en15302_{case}_conicity.csv", delimiter=",", skiprows=2)
            t, g = best_time(lambda: contact_geometry(w, rail, ref.y), REPEATS)
            tread = np.abs(ref.y) <= 6.2
            r = g.equivalent_conicity(con[:, 0])
            ok = r.valid
            entry = {
                "contact_time_s": t,
                "delta_r_max_error_mm_tread": float(np.abs(g.delta_r - ref.delta_r)[tread].max()),
                "delta_r_rms_error_mm_tread": float(np.sqrt(np.mean((g.delta_r - ref.delta_r)[tread] ** 2))),
                "conicity_from_own_delta_r_worst_error_over_tolerance": float(
                    np.max(np.abs(r.conicity[ok] - con[ok, 1]) / en15302_tolerance(con[ok, 1]))),
            }
            for method in ("en15302", "harmonic"):
                tm, rr = best_time(lambda: equivalent_conicity(ref, con[:, 0], method), REPEATS)
                v = rr.valid
                entry[f"{method}_time_s"] = tm
                entry[f"{method}_worst_error_vs_reference"] = float(np.max(np.abs(rr.conicity[v] - con[v, 1])))
                entry[f"{method}_max_amplitude_mm"] = rr.max_valid_amplitude
            results["cases"][case] = entry
    if (SHARED / "profiles").is_dir():
        d = SHARED / "profiles"
        prof = contact_geometry(read_profile(d / "MBench_S1002_v3.prw"), read_profile(d / "MBench_UIC60_v3.prr"),
                                np.round(np.arange(-100, 101) * 0.1, 10)).to_profile()
        label = "S1002/UIC60"
    else:
        y = np.linspace(-10, 10, 201)
        prof = TabulatedProfile(y, 2 * (0.1 * y + 1e-3 * y**3))
        label = "cubic table"
    Y = np.linspace(0.2, 9.8, 49)
    engine_prof = prof
    prof = dataclasses.replace(prof, quadrature="midpoint")
    nodes = np.unique(np.abs(prof.y_grid))
    t_loc, a = best_time(lambda: prof.conicity_df(Y, "sidf"), REPEATS)
    t_eng, b = best_time(lambda: engine_prof.conicity_df(Y, "sidf"), REPEATS)
    t_dir, b2 = best_time(lambda: describing_function(
        lambda x: 0.5 * np.interp(x, prof.y_grid, prof.delta_r_grid), Y, breakpoints=nodes).real, REPEATS)
    W, l = 1.0e5, 750.0
    t_kl, c = best_time(lambda: prof.gravitational_stiffness_df(Y, W, l), REPEATS)
    t_ke, e = best_time(lambda: engine_prof.gravitational_stiffness_df(Y, W, l), REPEATS)
    results["tabulated_Kg_df"] = {
        "local_time_s": t_kl, "engine_time_s": t_ke, "speedup_local_vs_engine": t_ke / t_kl,
        "max_difference_over_scale": float(np.max(np.abs(c - e)) / np.max(np.abs(e))),
    }
    results["tabulated_df"] = {
        "pair": label, "amplitudes": int(Y.size), "local_time_s": t_loc, "engine_time_s": t_eng,
        "speedup_local_vs_engine": t_eng / t_loc,
        "max_relative_difference": float(np.max(np.abs(a / b - 1))),
        "engine_direct_call_time_s": t_dir,
        "engine_profile_vs_direct_max_difference": float(np.max(np.abs(b - b2))),
    }
    OUT.parent.mkdir(parents=True, exist_ok=True)
    OUT.write_text(json.dumps(results, indent=2) + "\n")
    print(json.dumps(results, indent=2))
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Benchmark: real wheel-rail geometry, measured side by side in one run.

1. The pipeline of one pair, S1002 wheel on the canted UIC60 rail (Manchester benchmark v3):
   read both profiles, contact geometry on the default grid (y = -8 .. 8 mm, 161 values), EN 15302
   and harmonic equivalent conicity at 66 amplitudes (1.0 .. 7.5 mm).  The baseline is the contact
   search as it was before the sparse search (a copy below, ``baseline_contact_geometry``: every
   wheel sample for every y); both run in the same process, alternating, ``PIPELINE_REPEATS``
   times: median (and best) wall time per stage and in total.  Then every result column of both
   on five pairs (S1002/UIC60, worn/UIC60, EN 15302 E1 and E2, S1002 on the upright UIC60 canted
   1:40), on the default grid and on a fine one (2401 y), and with the roll solved on two: the
   largest deviation per column, whether the flags and reasons are identical, and the cost on
   the fine grid and with roll.
2. Contact geometry of the EN 15302 cases E1/E2 on the reference grid (137 y values):
   wall time, agreement with the reference Delta_r (max |error| on |y| <= 6.2 mm) and of the
   EN 15302 conicity from our own Delta_r (worst |error| / tolerance).
3. EN 15302 and harmonic equivalent conicity from the reference tables at 66 amplitudes: wall
   time and worst |error| against the published reference.
4. Describing functions of a tabulated pair (S1002/UIC60 if the reference data are present, else
   a cubic table): the 'midpoint' quadrature beside the 'engine' one (breakpoint-exact
   integration of the interpolated table; the default, the exact closed forms, is measured
   against the engine in bench_throughput.py) — wall time and largest relative difference.

The profiles (``profiles/``, ``en15302/``) are read from ``--data DIR`` (default: the package
data shipped in ``src/dfhunt/data``); the EN 15302 reference Delta_r and conicity tables from
``tests/data/en15302``.

Run:  python benchmarks/bench_geometry.py [--data DIR] [--out PATH | --update]
(JSON into a temporary directory by default; ``--update`` rewrites benchmarks/results/geometry.json)
"""

from __future__ import annotations

import dataclasses
import json
import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np
import scipy
from _timing import best_time, output_parser, parse_args, write_results

from dfhunt._validation import check_kwargs
from dfhunt.engine.describing import describing_function
from dfhunt.geometry import (
    contact_geometry, en15302_tolerance, equivalent_conicity, read_delta_r_table, read_profile,
    TabulatedProfile,
)
from dfhunt.geometry.contact import (
    DEFAULT_Y_GRID, EN15302_SETUP, LATERAL_REFERENCES, ROLL_ITERATIONS, ROLL_STEP, ROLL_TOLERANCE,
    ContactGeometry, ContactSetup, gauge_point,
)
from dfhunt.geometry.profiles import ProfileData

REPEATS = 5
PIPELINE_REPEATS = 21
#: The EN 15302 reference amplitudes (mm).
AMPLITUDES = np.round(np.arange(10, 76) * 0.1, 10)
FINE_GRID = np.round(np.arange(-1200, 1201) * 0.01, 10)  # -12 .. 12 mm every 0.01 mm
TARGET_S = 0.030
ROOT = Path(__file__).resolve().parents[1]
STAGES = ("read", "contact", "conicity_en15302", "conicity_harmonic")


# -- baseline: the contact search before the sparse one (dfhunt 53571d4, the contact module of that commit) -----
#: Elements per vectorized block of the contact search (y values x wheel samples).
BLOCK_ELEMENTS = 2_000_000


class _BaselineSide:
    """One wheel on one rail, in the rail's local frame (baseline: every sample, every y)."""

    def __init__(self, wheel: ProfileData, rail: ProfileData, setup: ContactSetup, radius: float):
        if wheel.kind != "wheel":
            raise ValueError(f"profile {wheel.name!r} is a {wheel.kind} profile; a wheel is needed.")
        if rail is None and not setup.knife_edge:
            raise ValueError("`rail` is None: a rail profile is needed unless knife_edge=True.")
        if rail is not None and rail.kind != "rail" and not setup.knife_edge:
            raise ValueError(f"profile {rail.name!r} is a {rail.kind} profile; a rail is needed.")
        if setup.rail_inclination and not setup.knife_edge:
            rail = rail.rotated(setup.rail_inclination)
        self.wheel, self.rail = wheel, rail
        self.zw = wheel.spline()
        self.dzw = self.zw.derivative()
        yw, _ = wheel.graph()
        n = int(math.floor((yw[-1] - yw[0]) / setup.resolution)) + 1
        self.yw = yw[0] + setup.resolution * np.arange(n)
        self.zeta = self.zw(self.yw) - radius  # wheel surface below the axle (wheelset frame)
        self.radius = radius
        self.h = setup.resolution
        self.jump_threshold = setup.jump_threshold
        d = 0.5 * setup.measuring_circle_spacing  # wheel origin from the track centre
        if setup.knife_edge:
            self.knife = True
            self.dw = 0.0
            self.y_knife = setup.knife_edge_position
            self.zr = None
        else:
            self.knife = False
            self.zr = rail.spline()
            yr, _ = rail.graph()
            self.yr_lo, self.yr_hi = float(yr[0]), float(yr[-1])
            y_gp, _ = gauge_point(rail, setup.gauge_depth)
            c = 0.5 * setup.gauge - y_gp  # rail origin from the track centre
            self.dw = d - c  # wheel origin in rail coordinates, centred wheelset
        self.d = d

    def solve(self, u, phi, side_sign):
        """Contact for outward displacements ``u`` (mm) and roll ``phi`` (rad, + raises the right)."""
        if self.knife:
            yc = self.y_knife - u
            ok = (yc >= self.yw[0]) & (yc <= self.yw[-1])
            ycc = np.clip(yc, self.yw[0], self.yw[-1])
            gap = np.zeros_like(u)
            reason = np.where(ok, "", "knife edge outside the wheel profile data")
            return ycc, ycc + u, gap, reason, np.full(u.shape, np.nan), np.full(u.shape, np.nan)
        n_u = u.size
        out_y = np.empty(n_u)
        out_gap = np.empty(n_u)
        out_yr = np.empty(n_u)
        out_sep = np.empty(n_u)
        out_y2 = np.empty(n_u)
        edge = np.zeros(n_u, dtype=bool)
        M = self.yw.size
        step = max(1, BLOCK_ELEMENTS // M)
        for b0 in range(0, n_u, step):
            sl = slice(b0, min(n_u, b0 + step))
            uu = u[sl][:, None]
            ph = phi[sl][:, None] * side_sign
            cs, sn = np.cos(ph), np.sin(ph)
            # wheel point (eta = d + yw outward, zeta) rotated by the roll, in rail coordinates
            eta = self.d + self.yw[None, :]
            yr = cs * eta - sn * self.zeta[None, :] - self.d + self.dw + uu
            zwt = sn * eta + cs * self.zeta[None, :]
            inside = (yr >= self.yr_lo) & (yr <= self.yr_hi)
            g = np.where(inside, zwt - self.zr(np.clip(yr, self.yr_lo, self.yr_hi)), np.inf)
            k = np.argmin(g, axis=1)
            rows = np.arange(k.size)
            km = np.clip(k, 1, M - 2)
            g0, g1, g2 = g[rows, km - 1], g[rows, km], g[rows, km + 1]
            den = g0 - 2.0 * g1 + g2
            with np.errstate(invalid="ignore", divide="ignore"):
                off = np.where(np.isfinite(den) & (den > 0), 0.5 * (g0 - g2) / den, 0.0)
            off = np.clip(off, -0.5, 0.5)
            out_y[sl] = self.yw[km] + off * self.h
            yr_k, yr_n = yr[rows, km], yr[rows, np.where(off >= 0, km + 1, km - 1)]
            out_yr[sl] = yr_k + np.abs(off) * (yr_n - yr_k)
            out_gap[sl] = np.where(np.isfinite(den) & (den > 0), g1 - 0.125 * (g0 - g2) * off * 2, g1)
            edge[sl] = (k == 0) | (k == M - 1) | ~np.isfinite(g0) | ~np.isfinite(g2)
            # competing contact: the lowest gap farther than jump_threshold from the contact point
            far = np.abs(self.yw[None, :] - self.yw[k][:, None]) > self.jump_threshold
            local_min = np.zeros(g.shape, dtype=bool)
            local_min[:, 1:-1] = (g[:, 1:-1] < g[:, :-2]) & (g[:, 1:-1] <= g[:, 2:])
            g_far = np.where(far & local_min, g, np.inf)
            k2 = np.argmin(g_far, axis=1)
            sep = g_far[rows, k2] - g[rows, k]
            out_sep[sl] = np.where(np.isfinite(sep), sep, np.nan)
            out_y2[sl] = np.where(np.isfinite(sep), self.yw[k2], np.nan)
        y_rail = out_yr
        reason = np.where(edge, "contact at the end of the wheel or rail profile data "
                                "(flange climbing or profile data too short)", "")
        return out_y, y_rail, out_gap, reason, out_sep, out_y2


def baseline_contact_geometry(wheel: ProfileData, rail: ProfileData, y=None, *,
                              left_wheel: ProfileData | None = None,
                              left_rail: ProfileData | None = None,
                              setup: ContactSetup | None = None, **kwargs) -> ContactGeometry:
    """``contact_geometry`` as it was: every wheel sample evaluated for every ``y``."""
    setup = EN15302_SETUP if setup is None else setup
    if not isinstance(setup, ContactSetup):
        raise ValueError(f"`setup` must be a ContactSetup; got {type(setup).__name__}.")
    if kwargs:
        fields = {f.name for f in dataclasses.fields(ContactSetup)}
        unknown = {k: v for k, v in kwargs.items() if k not in fields}
        check_kwargs(unknown, "contact_geometry")
        setup = setup.replace(**kwargs)
    yq = DEFAULT_Y_GRID if y is None else np.asarray(y, dtype=float)
    if yq.ndim != 1 or yq.size < 1:
        raise ValueError("`y` must be a non-empty 1-D array of lateral displacements (mm).")
    if not np.all(np.isfinite(yq)):
        raise ValueError("`y` must be finite (mm).")
    if yq.size > 1 and np.any(np.diff(yq) <= 0):
        raise ValueError("`y` must be strictly increasing (mm); sort it and drop duplicates.")
    right = _BaselineSide(wheel, rail, setup, setup.radius_right)
    left = _BaselineSide(left_wheel if left_wheel is not None else wheel,
                 left_rail if left_rail is not None else rail, setup, setup.radius_left)
    phi = np.zeros_like(yq)
    r_mean = 0.5 * (setup.radius_right + setup.radius_left)
    to_axle = LATERAL_REFERENCES[setup.lateral_reference]
    if setup.roll and not setup.knife_edge:
        def gap_difference(ph):
            ya = to_axle(yq, ph, r_mean)
            return right.solve(ya, ph, 1.0)[2] - left.solve(-ya, ph, -1.0)[2]

        for _ in range(ROLL_ITERATIONS):
            f = gap_difference(phi)
            df = (gap_difference(phi + ROLL_STEP) - f) / ROLL_STEP
            dphi = np.where(df != 0, -f / np.where(df != 0, df, 1.0), 0.0)
            phi = phi + dphi
            if np.max(np.abs(dphi)) < ROLL_TOLERANCE:
                break
    y_axle = to_axle(yq, phi, r_mean)
    ywR, yrR, _, reasonR, sepR, y2R = right.solve(y_axle, phi, 1.0)
    ywL, yrL, _, reasonL, sepL, y2L = left.solve(-y_axle, phi, -1.0)
    rR = setup.radius_right - right.zw(ywR)
    rL = setup.radius_left - left.zw(ywL)
    # contact angle in the track frame: slope of the wheel at the contact point (positive on the
    # flange side), turned by the roll (which raises the right wheel's outer side)
    aR = np.arctan(right.dzw(ywR)) + phi
    aL = np.arctan(left.dzw(ywL)) - phi
    jR = np.r_[False, np.abs(np.diff(ywR)) > setup.jump_threshold]
    jL = np.r_[False, np.abs(np.diff(ywL)) > setup.jump_threshold]
    reason = np.array([("right: " + a if a else "") + ("; " if a and b else "") + ("left: " + b if b else "")
                       for a, b in zip(reasonR, reasonL)], dtype=object)
    valid = reason == ""
    ang = "rad"
    units = {"y": "mm", "delta_r": "mm", "r_right": "mm", "r_left": "mm",
             "contact_angle_right": ang, "contact_angle_left": ang, "y_wheel_right": "mm",
             "y_wheel_left": "mm", "y_rail_right": "mm", "y_rail_left": "mm", "roll": ang,
             "jump_right": "", "jump_left": "", "second_gap_right": "mm", "second_gap_left": "mm",
             "y_wheel2_right": "mm", "y_wheel2_left": "mm", "valid": "", "reason": ""}
    return ContactGeometry(
        y=yq, delta_r=rR - rL, r_right=rR, r_left=rL, contact_angle_right=aR,
        contact_angle_left=aL, y_wheel_right=ywR, y_wheel_left=ywL, y_rail_right=yrR,
        y_rail_left=yrL, roll=phi, jump_right=jR, jump_left=jL, second_gap_right=sepR,
        second_gap_left=sepL, y_wheel2_right=y2R, y_wheel2_left=y2L, valid=valid,
        reason=reason.astype(str), setup=setup, wheel_right=right.wheel.name,
        wheel_left=left.wheel.name,
        rail_right="knife edge" if setup.knife_edge else right.rail.name,
        rail_left="knife edge" if setup.knife_edge else left.rail.name,
        units=units,
    )


# -- 1. the pipeline of one pair, baseline beside the sparse search ------------------------------
def pipeline_once(contact, wheel_file, rail_file):
    """Read, contact, both conicities: ``(results, wall seconds per stage, CPU seconds per stage)``."""
    clocks = [(time.perf_counter(), time.process_time())]
    wheel, rail = read_profile(wheel_file), read_profile(rail_file)
    clocks.append((time.perf_counter(), time.process_time()))
    g = contact(wheel, rail)
    clocks.append((time.perf_counter(), time.process_time()))
    a = g.equivalent_conicity(AMPLITUDES, "en15302")
    clocks.append((time.perf_counter(), time.process_time()))
    b = g.equivalent_conicity(AMPLITUDES, "harmonic")
    clocks.append((time.perf_counter(), time.process_time()))
    d = np.diff(np.array(clocks), axis=0)
    return (g, a, b), d[:, 0], d[:, 1]


def summary(wall, cpu):
    """Medians over the repeats: wall time per stage and in total, and the same in CPU time
    (less sensitive to other processes on a shared machine)."""
    t, c = np.asarray(wall), np.asarray(cpu)
    total = t.sum(axis=1)
    return {"median_total_s": float(np.median(total)), "min_total_s": float(total.min()),
            "median_stage_s": dict(zip(STAGES, map(float, np.median(t, axis=0)))),
            "contact_share_of_median_total": float(np.median(t[:, 1]) / np.median(total)),
            "median_total_cpu_s": float(np.median(c.sum(axis=1))),
            "median_stage_cpu_s": dict(zip(STAGES, map(float, np.median(c, axis=0))))}


def column_deviations(old, new):
    """Largest |new - old| per numeric column (inf if the NaN patterns differ); flags identical?"""
    dev, flags = {}, {}
    for col in ContactGeometry._columns:
        a, b = np.asarray(getattr(old, col)), np.asarray(getattr(new, col))
        if col == "reason" or a.dtype == bool:
            flags[col] = bool(np.array_equal(a, b))
        elif not np.array_equal(np.isnan(a), np.isnan(b)):
            dev[col] = math.inf
        else:
            m = ~np.isnan(a)
            dev[col] = float(np.max(np.abs(a[m] - b[m]), initial=0.0))
    return dev, flags


def bench_pipeline(data: Path):
    p, e = data / "profiles", data / "en15302"
    wheel_file, rail_file = p / "MBench_S1002_v3.prw", p / "MBench_UIC60_v3.prr"
    impls = {"baseline": baseline_contact_geometry, "sparse": contact_geometry}
    wall, cpu = {k: [] for k in impls}, {k: [] for k in impls}
    outs = {}
    for k, fn in impls.items():  # warm-up (imports, caches)
        outs[k], _, _ = pipeline_once(fn, wheel_file, rail_file)
    for i in range(PIPELINE_REPEATS):  # alternate the order so that neither always runs second
        for k in (("baseline", "sparse") if i % 2 == 0 else ("sparse", "baseline")):
            outs[k], t, c = pipeline_once(impls[k], wheel_file, rail_file)
            wall[k].append(t)
            cpu[k].append(c)
    base, new = summary(wall["baseline"], cpu["baseline"]), summary(wall["sparse"], cpu["sparse"])
    conicity_dev = {m: float(np.max(np.abs(outs["sparse"][j].conicity - outs["baseline"][j].conicity)))
                    for j, m in ((1, "en15302"), (2, "harmonic"))}
    pipeline = {
        "pair": "MBench_S1002_v3.prw on MBench_UIC60_v3.prr (EN 15302 set-up, no roll)",
        "y_grid_mm": "-8 .. 8 step 0.1 (161)", "amplitudes_mm": "1.0 .. 7.5 step 0.1 (66)",
        "repeats": PIPELINE_REPEATS, "baseline": base, "sparse": new,
        "speedup_median_total": base["median_total_s"] / new["median_total_s"],
        "speedup_median_contact": base["median_stage_s"]["contact"] / new["median_stage_s"]["contact"],
        "speedup_median_total_cpu": base["median_total_cpu_s"] / new["median_total_cpu_s"],
        "target_total_s": TARGET_S, "target_met": bool(new["median_total_s"] < TARGET_S),
        "target_met_in_cpu_time": bool(new["median_total_cpu_s"] < TARGET_S),
        "conicity_max_abs_deviation": conicity_dev,
    }
    print(f"pipeline S1002/UIC60, median of {PIPELINE_REPEATS}: baseline "
          f"{base['median_total_s'] * 1e3:.1f} ms, sparse {new['median_total_s'] * 1e3:.1f} ms "
          f"({pipeline['speedup_median_total']:.1f}x; CPU {base['median_total_cpu_s'] * 1e3:.1f} -> "
          f"{new['median_total_cpu_s'] * 1e3:.1f} ms); by stage (ms) "
          + ", ".join(f"{s} {base['median_stage_s'][s] * 1e3:.1f} -> {new['median_stage_s'][s] * 1e3:.1f}"
                      for s in STAGES))

    # every column on five pairs, default and fine grid
    uic60 = read_profile(rail_file)
    s1002 = read_profile(wheel_file)
    en_rail = read_profile(e / "SUIC519A.dat", kind="rail")
    pairs = {
        "S1002/UIC60": (s1002, uic60, {}),
        "worn/UIC60": (read_profile(p / "worn_high_mileage.prw").normalized_wheel(), uic60, {}),
        "E1": (read_profile(e / "RUIC519A.dat", kind="wheel"), en_rail, {}),
        "E2": (read_profile(e / "RUIC519B.dat", kind="wheel"), en_rail, {}),
        "S1002/upright UIC60 canted 1:40": (s1002, read_profile(p / "uic60_true.prr"),
                                            {"rail_inclination": math.atan(1 / 40)}),
    }
    worst = {}
    identical = True
    per_pair = {}
    costly = {}
    runs = [(name, grid_name, y, w, r, kw) for name, (w, r, kw) in pairs.items()
            for grid_name, y in (("default", None), ("fine", FINE_GRID))]
    runs += [("S1002/UIC60 with roll", "default", None, s1002, uic60, {"roll": True}),
             ("E1 with roll, y at rail level", "default", None, *pairs["E1"][:2],
              {"roll": True, "lateral_reference": "rail"})]
    for name, grid_name, y, w, r, kw in runs:
        quick = y is None and not kw.get("roll")
        t_old, a = best_time(lambda: baseline_contact_geometry(w, r, y, **kw), 3 if quick else 1)
        t_new, b = best_time(lambda: contact_geometry(w, r, y, **kw), 3)
        dev, flags = column_deviations(a, b)
        for col, v in dev.items():
            worst[col] = max(worst.get(col, 0.0), v)
        identical &= all(flags.values())
        per_pair[f"{name}, {grid_name} grid"] = {"max_abs_deviation": max(dev.values()),
                                                 "flags_identical": all(flags.values()),
                                                 "valid_rows": int(b.valid.sum()), "rows": int(b.y.size),
                                                 "baseline_s": t_old, "sparse_s": t_new}
        if not quick:
            costly[f"{name}, {grid_name} grid"] = {"baseline_s": t_old, "sparse_s": t_new,
                                                   "speedup": t_old / t_new}
    print(f"equivalence on {len(per_pair)} pair/grid cases: max deviation per column "
          f"{max(worst.values()):.3g} mm/rad, flags and reasons identical: {identical}")
    print("fine grid (2401 y) and roll: " + ", ".join(
        f"{k} {v['baseline_s']:.2f} s -> {v['sparse_s'] * 1e3:.0f} ms" for k, v in costly.items()))
    equivalence = {"max_abs_deviation_per_column": worst, "flags_and_reasons_identical": bool(identical),
                   "units": "mm, rad (angles, roll)", "cases": per_pair}
    return pipeline, equivalence, {"fine grid": "y = -12 .. 12 mm step 0.01 (2401)", "cases": costly}


# -- 2.-4. ----------------------------------------------------------------------------------------
#: The EN 15302 reference Delta_r and conicity tables (test data of the repository).
REFERENCE_TABLES = ROOT / "tests" / "data" / "en15302"


def bench_en15302(en: Path, tables: Path = REFERENCE_TABLES):
    cases = {}
    rail = read_profile(en / "SUIC519A.dat", kind="rail")
    for case, wheel in (("E1", "RUIC519A"), ("E2", "RUIC519B")):
        w = read_profile(en / f"{wheel}.dat", kind="wheel")
        ref = read_delta_r_table(tables / f"en15302_{case}_delta_r.csv")
        con = np.loadtxt(tables / f"en15302_{case}_conicity.csv", delimiter=",", skiprows=2)
        t, g = best_time(lambda: contact_geometry(w, rail, ref.y), REPEATS)
        t_base, _ = best_time(lambda: baseline_contact_geometry(w, rail, ref.y), REPEATS)
        tread = np.abs(ref.y) <= 6.2
        r = g.equivalent_conicity(con[:, 0])
        ok = r.valid
        entry = {
            "contact_time_s": t,
            "baseline_contact_time_s": t_base,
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
        cases[case] = entry
    return cases


def bench_tabulated(data: Path):
    d = data / "profiles"
    if d.is_dir():
        prof = contact_geometry(read_profile(d / "MBench_S1002_v3.prw"), read_profile(d / "MBench_UIC60_v3.prr"),
                                np.round(np.arange(-100, 101) * 0.1, 10)).to_profile()
        label = "S1002/UIC60"
    else:
        y = np.linspace(-10, 10, 201)
        prof = TabulatedProfile(y, 2 * (0.1 * y + 1e-3 * y**3))
        label = "cubic table"
    Y = np.linspace(0.2, 9.8, 49)
    engine_prof = dataclasses.replace(prof, quadrature="engine")  # the default is now 'exact'
    prof = dataclasses.replace(prof, quadrature="midpoint")
    nodes = np.unique(np.abs(prof.y_grid))
    t_loc, a = best_time(lambda: prof.conicity_df(Y, "sidf"), REPEATS)
    t_eng, b = best_time(lambda: engine_prof.conicity_df(Y, "sidf"), REPEATS)
    t_dir, b2 = best_time(lambda: describing_function(
        lambda x: 0.5 * np.interp(x, prof.y_grid, prof.delta_r_grid), Y, breakpoints=nodes).real, REPEATS)
    W, l = 1.0e5, 750.0
    t_kl, c = best_time(lambda: prof.gravitational_stiffness_df(Y, W, l), REPEATS)
    t_ke, e = best_time(lambda: engine_prof.gravitational_stiffness_df(Y, W, l), REPEATS)
    kg = {
        "local_time_s": t_kl, "engine_time_s": t_ke, "speedup_local_vs_engine": t_ke / t_kl,
        "max_difference_over_scale": float(np.max(np.abs(c - e)) / np.max(np.abs(e))),
    }
    df = {
        "pair": label, "amplitudes": int(Y.size), "local_time_s": t_loc, "engine_time_s": t_eng,
        "speedup_local_vs_engine": t_eng / t_loc,
        "max_relative_difference": float(np.max(np.abs(a / b - 1))),
        "engine_direct_call_time_s": t_dir,
        "engine_profile_vs_direct_max_difference": float(np.max(np.abs(b - b2))),
    }
    return kg, df


def main(argv=None) -> int:
    parser = output_parser("geometry", __doc__)
    parser.add_argument("--data", type=Path, metavar="DIR",
                        default=ROOT / "src" / "dfhunt" / "data",
                        help="reference data directory holding profiles/ and en15302/ (default: %(default)s)")
    args = parse_args(parser, argv)
    results = {"python": sys.version.split()[0], "numpy": np.__version__, "scipy": scipy.__version__,
               "machine": platform.machine(), "cpus": os.cpu_count(),
               "load_average_1min_at_start": os.getloadavg()[0]}
    data = args.data
    if (data / "profiles").is_dir() and (data / "en15302").is_dir():
        results["pipeline"], results["equivalence"], results["fine_grid_and_roll"] = bench_pipeline(data)
        results["cases"] = bench_en15302(data / "en15302")
    else:
        note = f"skipped: no profiles/ and en15302/ in {data} (give --data DIR)"
        print(f"pipeline, equivalence and EN 15302 cases {note}", file=sys.stderr)
        results["pipeline"] = results["equivalence"] = results["cases"] = note
    results["tabulated_Kg_df"], results["tabulated_df"] = bench_tabulated(data)
    results["load_average_1min_at_end"] = os.getloadavg()[0]
    write_results(args, json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

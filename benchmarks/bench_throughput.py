"""Benchmark: one measured profile end to end, exact against numerical describing functions, in one run.

1. end to end — one fleet row (:func:`dfhunt.studies.fleet._profile.assess_profile`: read a worn
   S1002 wheel, contact on UIC60 at -12 .. 12 mm, EN 15302 at 3 mm, the describing-function
   assessment at the default 2001 amplitudes with the fold refinement and the lowest speed),
   and each stage, with the tabulated profile's describing functions by their exact closed
   forms (``quadrature='exact'``, the default) and by the engine's quadrature
   (``quadrature='engine'``, the default before): the two alternate ``--repeats`` times;
   median wall and CPU time per stage;
2. agreement — the rows of ``--count`` synthetic worn wheels by both routes: the largest
   relative difference per numeric column, and whether the text columns are identical;
3. pieces — the three describing functions at 2001 amplitudes (exact vs engine), and one
   evaluation of the fold refinement (``closed_form_speed``, what the refinement evaluates)
   against the full column set (``closed_form_columns``) at two amplitudes, new ones each call.

The machine is shared: the load average is recorded at start and end, CPU time beside wall time.

Run:  python benchmarks/bench_throughput.py [--repeats N] [--count N] [--out PATH | --update]
"""

from __future__ import annotations

import contextlib
import dataclasses
import math
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _timing import output_parser, parse_args, print_and_write

import dfhunt
from dfhunt.geometry import TabulatedProfile, contact_geometry, get_profile_data, read_profile
from dfhunt.studies import assess, synthetic_fleet, worn_s1002
from dfhunt.studies.fleet._profile import CONTACT_Y_MM, STRING_COLUMNS, assess_profile, fleet_settings
from dfhunt.studies.fleet._synth import write_simpack_profile
from dfhunt.wheelset.closed_form import closed_form_columns, closed_form_speed
from dfhunt.wheelset.report_df import get_conicity_df

RAIL = "uic60"
ROUTES = ("exact", "engine")


@contextlib.contextmanager
def route(quadrature: str):
    """Contact tables become profiles with this ``quadrature`` (the benchmark's only patch)."""
    original = TabulatedProfile.__dict__["from_contact"]

    def from_contact(cls, contact, *, name=None):
        return dataclasses.replace(original.__func__(cls, contact, name=name), quadrature=quadrature)

    TabulatedProfile.from_contact = classmethod(from_contact)
    try:
        yield
    finally:
        TabulatedProfile.from_contact = original


def timed(fn):
    """``(wall s, cpu s, result)`` of one call."""
    w, c = time.perf_counter(), time.process_time()
    out = fn()
    return time.perf_counter() - w, time.process_time() - c, out


def stages(path, rail, settings):
    """Wall and CPU time of each stage of one row (the steps of ``assess_profile``)."""
    lo, hi, step = CONTACT_Y_MM
    y = np.round(lo + step * np.arange(int(round((hi - lo) / step)) + 1), 10)
    out = {}
    w, c, wheel = timed(lambda: read_profile(path, kind="wheel"))
    out["read"] = (w, c)
    w, c, g = timed(lambda: contact_geometry(wheel, rail, y, setup=settings.setup))
    out["contact"] = (w, c)
    params = settings.model()
    w, c, _ = timed(lambda: g.equivalent_conicity([3.0]))
    out["en15302_3mm"] = (w, c)
    prof = g.to_profile().to_length_unit(params.units.length)
    w, c, _ = timed(lambda: assess(params, prof, conicity_df=settings.conicity_df))
    out["assess_describing_function"] = (w, c)
    w, c, _ = timed(lambda: assess_profile(path, rail, settings))
    out["end_to_end"] = (w, c)
    return out


def end_to_end(repeats: int) -> dict:
    rail, settings = get_profile_data(RAIL), fleet_settings(RAIL)
    with tempfile.TemporaryDirectory() as d:
        path = str(write_simpack_profile(worn_s1002(), Path(d) / "s1002.prw"))
        for r in ROUTES:  # warm up: imports, caches
            with route(r):
                assess_profile(path, rail, settings)
        runs = {r: [] for r in ROUTES}
        for _ in range(repeats):
            for r in ROUTES:
                with route(r):
                    runs[r].append(stages(path, rail, settings))
    out = {}
    for r, rs in runs.items():
        out[r] = {k: {"wall_ms_median": 1e3 * float(np.median([x[k][0] for x in rs])),
                      "cpu_ms_median": 1e3 * float(np.median([x[k][1] for x in rs])),
                      "wall_ms_best": 1e3 * float(min(x[k][0] for x in rs))} for k in rs[0]}
    out["end_to_end_speedup_wall"] = (out["engine"]["end_to_end"]["wall_ms_median"]
                                      / out["exact"]["end_to_end"]["wall_ms_median"])
    return out


def agreement(count: int) -> dict:
    rail = get_profile_data(RAIL)
    worst, same_text = {}, True
    with tempfile.TemporaryDirectory() as d:
        wheels = synthetic_fleet(count, 5, Path(d) / "w")
        for cdf in ("sidf", "report"):
            settings = fleet_settings(RAIL, conicity_df=cdf)
            for w in wheels:
                rows = {}
                for r in ROUTES:
                    with route(r):
                        rows[r] = assess_profile(w, rail, settings)
                a, b = rows["exact"], rows["engine"]
                for k in a:
                    if k in STRING_COLUMNS:
                        same_text &= a[k] == b[k]
                    elif math.isfinite(b[k]) or math.isfinite(a[k]):
                        rel = abs(a[k] - b[k]) / abs(b[k]) if b[k] else abs(a[k])
                        worst[k] = max(worst.get(k, 0.0), rel)
    return {"profiles": count, "conicity_dfs": ["sidf", "report"],
            "max_relative_difference": worst, "text_columns_identical": bool(same_text)}


def median_ms(fn, n):
    ts = []
    for _ in range(n):
        t = time.perf_counter()
        fn()
        ts.append(time.perf_counter() - t)
    return 1e3 * float(np.median(ts))


def pieces() -> dict:
    rail, settings = get_profile_data(RAIL), fleet_settings(RAIL)
    g = contact_geometry(get_profile_data("s1002"), rail, np.round(np.arange(-120, 121) * 0.1, 10))
    p = settings.model()
    base = g.to_profile().to_length_unit(p.units.length)
    Y = np.linspace(0.0, base.max_amplitude, 2001)
    out = {}
    for r in ROUTES:
        def three(r=r):
            q = dataclasses.replace(base, quadrature=r)  # fresh: nothing kept from a previous call
            return (q.conicity_df(Y, "sidf"), q.gravitational_stiffness_df(Y, p.W, p.l),
                    q.yaw_gravitational_stiffness_df(Y, p.W, p.l))
        out[f"three_dfs_2001_amplitudes_{r}_ms"] = median_ms(three, 5 if r == "engine" else 21)
    df = get_conicity_df("sidf")
    # new amplitudes at every call, as in the refinement (the profile keeps the segment basis of
    # the last amplitudes it was asked for, which a repeated pair would measure instead)
    pairs = iter(np.array([0.01, 0.02]) * (1.0 + 1e-7 * k) for k in range(1, 10_000))
    out["refinement_evaluation_lean_ms"] = median_ms(
        lambda: closed_form_speed(p, base, next(pairs), df, ()), 201)
    out["refinement_evaluation_full_columns_ms"] = median_ms(
        lambda: closed_form_columns(p, base, next(pairs), df, ()), 201)
    return out


def main(argv=None) -> int:
    parser = output_parser("throughput", __doc__)
    parser.add_argument("--repeats", type=int, default=7)
    parser.add_argument("--count", type=int, default=6)
    args = parse_args(parser, argv)
    out = {"python": sys.version.split()[0], "machine": platform.machine(), "cpus": os.cpu_count(),
           "dfhunt": dfhunt.__version__, "load_average_at_start": os.getloadavg()[0],
           "repeats": args.repeats}
    out["one_profile"] = end_to_end(args.repeats)
    out["agreement"] = agreement(args.count)
    out["pieces"] = pieces()
    print_and_write(args, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Benchmark: the describing-function assessment against a time-domain bisection of the speed.

What a user would otherwise do, as multibody practice does: bisect the speed between a stable
one and the Hopf speed, simulating from a large lateral disturbance at each trial speed and
calling the speed stable when the motion has decayed to :data:`DECAYED` of the disturbance
within the horizon (else — growing, settled on a limit cycle, too slow to tell, or off the
profile — unstable).  On the report's wheelset (``garg-base`` on ``garg-conical-new``),
in one run:

1. the describing-function assessment (:func:`dfhunt.studies.assess`, both conicity DFs):
   wall time (median of ``--repeats``) and its lowest speeds;
2. the exact nonlinear critical speed, the lowest speed with a periodic orbit of the
   nonlinear equations (``assess(..., exact=True)``, computed once): the reference;
3. the bisection for every combination of the disturbance ``y0`` (ft), the simulated horizon
   (s) and the speed tolerance (ft/s): its answer against the reference (relative), the
   number of simulations and its wall time against the assessment's.

Run:  python benchmarks/bench_bisection.py [--repeats N] [--out PATH | --update]
"""

from __future__ import annotations

import itertools
import os
import platform
import sys
import time

import numpy as np
from _timing import output_parser, parse_args, print_and_write

import dfhunt
from dfhunt.studies import assess
from dfhunt.wheelset import get_preset, get_profile, simulate

DISTURBANCES_FT = (0.05, 0.1, 0.15)
HORIZONS_S = (3.0, 10.0)
TOLERANCES_FT_S = (1.0, 0.1)
#: Lower end of the bisection (ft/s): stable from any disturbance on this wheelset.
V_LOW = 20.0
#: Fraction of the disturbance below which the last cycle's amplitude counts as decayed.
DECAYED = 0.1


def unstable(params, profile, speed, y0, horizon) -> bool:
    """The motion from ``y = y0`` has not decayed to ``DECAYED * y0`` within ``horizon``."""
    s = simulate(params, profile, speed, {"y": y0}, horizon)
    return s.termination == "left-profile" or not s.final_amplitude < DECAYED * y0


def bisect(params, profile, hi, y0, horizon, tol):
    """Lowest speed judged unstable, by bisection on ``[V_LOW, hi]``; and the simulations run."""
    lo, n = V_LOW, 0
    while hi - lo > tol:
        mid = 0.5 * (lo + hi)
        n += 1
        if unstable(params, profile, mid, y0, horizon):
            hi = mid
        else:
            lo = mid
    return 0.5 * (lo + hi), n


def main(argv=None) -> int:
    parser = output_parser("bisection", __doc__)
    parser.add_argument("--repeats", type=int, default=5)
    args = parse_args(parser, argv)
    params, profile = get_preset("garg-base"), get_profile("garg-conical-new")
    out = {"python": sys.version.split()[0], "machine": platform.machine(), "cpus": os.cpu_count(),
           "dfhunt": dfhunt.__version__, "load_average_at_start": os.getloadavg()[0],
           "wheelset": "garg-base on garg-conical-new (ft, s)"}
    times = []
    for _ in range(args.repeats):
        t = time.perf_counter()
        a = assess(params, profile)
        times.append(time.perf_counter() - t)
    t_df = float(np.median(times))
    ex = assess(params, profile, exact=True).exact
    v_exact = float(ex["lowest_speed"])
    out["describing_function"] = {
        "wall_s_median": t_df,
        "lowest_speed": {v: a.describing_function[v]["lowest_speed"] for v in ("report", "sidf")},
        "hopf_speed": a.hopf_speed}
    out["exact_lowest_speed"] = v_exact
    runs = []
    for y0, horizon, tol in itertools.product(DISTURBANCES_FT, HORIZONS_S, TOLERANCES_FT_S):
        t = time.perf_counter()
        v, n = bisect(params, profile, a.hopf_speed, y0, horizon, tol)
        w = time.perf_counter() - t
        runs.append({"disturbance_ft": y0, "horizon_s": horizon, "tolerance_ft_s": tol,
                     "speed": v, "relative_to_exact": v / v_exact - 1.0, "simulations": n,
                     "wall_s": w, "cost_vs_describing_function": w / t_df})
    rel = [r["relative_to_exact"] for r in runs]
    cost = [r["cost_vs_describing_function"] for r in runs]
    out["bisection"] = runs
    out["bisection_summary"] = {"relative_to_exact_min": min(rel), "relative_to_exact_max": max(rel),
                                "cost_vs_describing_function_min": min(cost),
                                "cost_vs_describing_function_max": max(cost)}
    out["describing_function_relative_to_exact"] = {
        v: out["describing_function"]["lowest_speed"][v] / v_exact - 1.0 for v in ("report", "sidf")}
    print_and_write(args, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

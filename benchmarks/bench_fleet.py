"""Benchmark: a synthetic fleet assessed serially and on a local Dask cluster, in one run.

1. stages — for the unworn S1002 on UIC60: wall time (best of 3) of reading the profile,
   the contact geometry (the grid of a fleet row), the EN 15302 conicity at 3 mm and the
   describing-function assessment (:func:`dfhunt.studies.assess`, one conicity DF);
2. serial — ``assess_fleet(..., workers=1)`` on ``--count`` synthetic worn S1002 wheels
   (default 200): profiles per second;
3. cluster — the same fleet on a ``LocalCluster`` with 2 single-threaded worker processes:
   the cluster's start-up (workers up, dfhunt imported on each), profiles per second
   excluding it, the ratio to serial, the resident memory of each worker after the run;
   the rows are checked identical to the serial ones;
4. extrapolation — the time for 10,000 profiles at each measured rate (plus the start-up).

Serial and cluster runs alternate over :data:`CHUNKS` slices of the fleet, so that on a
shared machine both see the same load; the load average is recorded at start and end.

Run:  python benchmarks/bench_fleet.py [--count N] [--amplitudes N] [--update]
(prints the JSON; ``--update`` also writes benchmarks/results/fleet.json).
"""

from __future__ import annotations

import argparse
import json
import logging
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _timing import best_time

import dfhunt
from dfhunt.geometry import contact_geometry, get_profile_data, read_profile
from dfhunt.studies import assess, assess_fleet, synthetic_fleet, worn_s1002
from dfhunt.studies.fleet._profile import CONTACT_Y_MM, fleet_settings
from dfhunt.studies.fleet._synth import write_simpack_profile

OUT = Path(__file__).resolve().parent / "results" / "fleet.json"
RAIL = "uic60"                                   # built-in: UIC60 as installed (1:40)
EXTRAPOLATE_TO = 10_000
WORKERS = 2
SEED = 1
#: Slices of the fleet over which the serial and the cluster runs alternate.
CHUNKS = 4


def stages(amplitudes) -> dict:
    """Wall time of each stage of one profile's assessment (s, best of 3)."""
    rail = get_profile_data(RAIL)
    settings = fleet_settings(RAIL, amplitudes=amplitudes)
    with tempfile.TemporaryDirectory() as d:
        path = write_simpack_profile(worn_s1002(), Path(d) / "s1002.prw")
        t_read, wheel = best_time(lambda: read_profile(path), 3)
    lo, hi, step = CONTACT_Y_MM
    y = np.round(lo + step * np.arange(int(round((hi - lo) / step)) + 1), 10)
    t_contact, g = best_time(lambda: contact_geometry(wheel, rail, y), 3)
    t_con, _ = best_time(lambda: g.equivalent_conicity([3.0]), 3)
    params = settings.model()
    prof = g.to_profile().to_length_unit(params.units.length)
    t_df, _ = best_time(lambda: assess(params, prof, conicity_df="sidf",
                                       amplitudes=settings.amplitude_grid(prof)), 3)
    return {"read": t_read, "contact_geometry": t_contact, "conicity_3mm": t_con,
            "assess_describing_function": t_df, "total": t_read + t_contact + t_con + t_df}


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=200)
    ap.add_argument("--amplitudes", type=int, default=None,
                    help="amplitude points of the bifurcation diagram (default: its own, 2001)")
    ap.add_argument("--update", action="store_true", help=f"write {OUT}")
    args = ap.parse_args(argv)

    from dask.distributed import Client, LocalCluster

    out = {"python": sys.version.split()[0], "machine": platform.machine(),
           "cpus": os.cpu_count(), "dfhunt": dfhunt.__version__, "count": args.count,
           "amplitudes": args.amplitudes or "default", "workers": WORKERS,
           "load_average_at_start": os.getloadavg()[0]}
    out["stages_s"] = stages(args.amplitudes)
    with tempfile.TemporaryDirectory() as d:
        wheels = synthetic_fleet(args.count, SEED, Path(d) / "w")
        t = time.perf_counter()
        cluster = LocalCluster(n_workers=WORKERS, threads_per_worker=1, processes=True,
                               dashboard_address=None, silence_logs=logging.ERROR,
                               scheduler_kwargs={"dashboard_address": ":0"})
        client = Client(cluster)
        client.run(lambda: __import__("dfhunt.studies.fleet") and None)
        t_start = time.perf_counter() - t
        serial_rows, par_rows, t_serial, t_par = [], [], 0.0, 0.0
        try:
            for k in range(CHUNKS):
                part = wheels[k::CHUNKS]
                t = time.perf_counter()
                serial_rows += assess_fleet(part, RAIL, amplitudes=args.amplitudes, workers=1).rows()
                t_serial += time.perf_counter() - t
                t = time.perf_counter()
                par_rows += assess_fleet(part, RAIL, amplitudes=args.amplitudes, client=client).rows()
                t_par += time.perf_counter() - t
            rss = client.run(lambda: __import__("psutil").Process().memory_info().rss)
        finally:
            client.close()
            cluster.close()
    failed = sum(r["status"] != "ok" for r in serial_rows)
    same = json.dumps(serial_rows, sort_keys=True) == json.dumps(par_rows, sort_keys=True)
    n = args.count
    rate_s, rate_p = n / t_serial, n / t_par
    out.update({
        "serial": {"seconds": t_serial, "profiles_per_s": rate_s,
                   "failed": failed},
        "cluster": {"startup_s": t_start, "seconds": t_par, "profiles_per_s": rate_p,
                    "speedup_vs_serial": rate_p / rate_s,
                    "worker_rss_MiB": sorted(v / 2 ** 20 for v in rss.values())},
        "rows_identical": same,
        f"extrapolated_{EXTRAPOLATE_TO}_profiles_min": {
            "serial": EXTRAPOLATE_TO / rate_s / 60,
            "cluster": (t_start + EXTRAPOLATE_TO / rate_p) / 60},
        "load_average_at_end": os.getloadavg()[0],
    })
    text = json.dumps(out, indent=2)
    print(text)
    if args.update:
        OUT.parent.mkdir(parents=True, exist_ok=True)
        OUT.write_text(text + "\n")
        print(f"wrote {OUT}", file=sys.stderr)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())

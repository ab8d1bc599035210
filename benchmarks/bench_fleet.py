"""Benchmark: a synthetic fleet on a local Dask cluster, and serially, in one run.

1. stages — for a worn S1002 on UIC60: wall time (best of 3) of reading the profile, the
   contact geometry (the grid of a fleet row), the EN 15302 conicity at 3 mm and the
   describing-function assessment (:func:`dfhunt.studies.assess`, one conicity DF), and of the
   whole fleet row (best of 5; with the pair's own creep coefficients);
2. cluster — ``assess_fleet(..., client=client)`` on ``--count`` synthetic worn S1002 wheels
   (default 1000) on the ``LocalCluster`` ``assess_fleet`` embeds, 2 single-threaded worker
   processes (:func:`dfhunt.studies.fleet._run.embedded_cluster`; the tasks are
   batches of profiles, :data:`dfhunt.studies.fleet.TASK_BATCH`): the cluster's start-up
   (workers up, dfhunt imported on each), the wall time of the fleet and profiles per second
   excluding the start-up, the resident memory of each worker after the run;
3. serial — ``assess_fleet(..., workers=1)`` on the first ``--serial-count`` of them (default
   200): profiles per second; their rows are checked identical to the cluster's;
4. extrapolation — the time for 10,000 profiles at each measured rate (the cluster's plus its
   start-up), beside the measured seconds of ``--count`` profiles.

The cluster and the serial runs alternate over :data:`CHUNKS` slices of the fleet, so that on
a shared machine both see the same load; the load average, the CPU time of the workers (per
profile) and of this process during the cluster's slices (the client and the LocalCluster's
scheduler, threads of this process sharing the two cores with the workers: submitting tasks,
collecting rows) are recorded, with the 10,000-profile time they imply on two idle cores,
``start-up + 10,000 (worker CPU + client CPU per profile) / 2``.  Exit status 1 if the rows
differ.

Run:  python benchmarks/bench_fleet.py [--count N] [--serial-count N] [--out PATH | --update]
      (the issue's target, 10,000 profiles: --count 10000)
"""

from __future__ import annotations

import json
import logging
import os
import platform
import sys
import tempfile
import time
from pathlib import Path

import numpy as np
from _timing import best_time, output_parser, parse_args, print_and_write

import dfhunt
from dfhunt.geometry import contact_geometry, get_profile_data, read_profile
from dfhunt.studies import assess, assess_fleet, synthetic_fleet, worn_s1002
from dfhunt.studies.fleet import TASK_BATCH
from dfhunt.studies.fleet._profile import CONTACT_Y_MM, assess_profile, fleet_settings
from dfhunt.studies.fleet._run import embedded_cluster
from dfhunt.studies.fleet._synth import write_simpack_profile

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
        assess_profile(str(path), rail, fleet_settings(RAIL))  # warm up
        t_row, _ = best_time(lambda: assess_profile(str(path), rail, fleet_settings(RAIL)), 5)
    lo, hi, step = CONTACT_Y_MM
    y = np.round(lo + step * np.arange(int(round((hi - lo) / step)) + 1), 10)
    t_contact, g = best_time(lambda: contact_geometry(wheel, rail, y), 3)
    t_con, _ = best_time(lambda: g.equivalent_conicity([3.0]), 3)
    params = settings.model()
    prof = g.to_profile().to_length_unit(params.units.length)
    t_df, _ = best_time(lambda: assess(params, prof, conicity_df="sidf",
                                       amplitudes=settings.amplitude_grid(prof)), 3)
    return {"read": t_read, "contact_geometry": t_contact, "conicity_3mm": t_con,
            "assess_describing_function": t_df, "total": t_read + t_contact + t_con + t_df,
            "fleet_row_end_to_end_best_of_5": t_row}


def run(wheels, n_serial, client):
    """Cluster rows of ``wheels`` and serial rows of the first ``n_serial``, alternating slices."""
    serial_rows, par_rows, t_serial, t_par, cpu_par = [], [], 0.0, 0.0, 0.0
    for k in range(CHUNKS):
        part = wheels[k * len(wheels) // CHUNKS:(k + 1) * len(wheels) // CHUNKS]
        t, c = time.perf_counter(), time.process_time()
        par_rows += assess_fleet(part, RAIL, client=client).rows()
        t_par += time.perf_counter() - t
        cpu_par += time.process_time() - c  # the client and the scheduler (threads of this process)
        sp = wheels[k * n_serial // CHUNKS:(k + 1) * n_serial // CHUNKS]
        t = time.perf_counter()
        serial_rows += assess_fleet(sp, RAIL, workers=1).rows()
        t_serial += time.perf_counter() - t
    return serial_rows, par_rows, t_serial, t_par, cpu_par


def main(argv=None) -> int:
    ap = output_parser("fleet", __doc__.splitlines()[0])
    ap.add_argument("--count", type=int, default=1000,
                    help="profiles on the cluster (default 1000; the issue's target: 10000)")
    ap.add_argument("--serial-count", type=int, default=200,
                    help="of them, assessed serially too (default 200)")
    args = parse_args(ap, argv)
    if not 1 <= args.serial_count <= args.count:
        ap.error("--serial-count must be between 1 and --count")

    from dask.distributed import Client

    out = {"python": sys.version.split()[0], "machine": platform.machine(),
           "cpus": os.cpu_count(), "dfhunt": dfhunt.__version__, "count": args.count,
           "serial_count": args.serial_count, "workers": WORKERS, "task_batch": TASK_BATCH,
           "load_average_at_start": os.getloadavg()[0]}
    out["stages_s"] = stages(None)
    cpu0 = time.process_time()
    with tempfile.TemporaryDirectory() as d:
        t = time.perf_counter()
        wheels = synthetic_fleet(args.count, SEED, Path(d) / "w")
        out["fleet_written_s"] = time.perf_counter() - t
        t = time.perf_counter()
        cluster = embedded_cluster(WORKERS, logging.ERROR)  # assess_fleet's own cluster
        client = Client(cluster)
        client.run(lambda: __import__("dfhunt.studies.fleet") and None)
        t_start = time.perf_counter() - t
        try:
            cpu_w0 = client.run(time.process_time)
            serial_rows, par_rows, t_serial, t_par, cpu_client = run(wheels, args.serial_count, client)
            cpu_w = sum(v - cpu_w0[k] for k, v in client.run(time.process_time).items())
            rss = client.run(lambda: __import__("psutil").Process().memory_info().rss)
        finally:
            client.close()
            cluster.close()
    by_path = {r["profile"]: r for r in par_rows}
    same = json.dumps(serial_rows, sort_keys=True) == json.dumps(
        [by_path[r["profile"]] for r in serial_rows], sort_keys=True)
    rate_s, rate_p = args.serial_count / t_serial, args.count / t_par
    out.update({
        "cluster": {"startup_s": t_start, "seconds": t_par, "profiles_per_s": rate_p,
                    "worker_cpu_s": cpu_w, "worker_cpu_ms_per_profile": 1e3 * cpu_w / args.count,
                    "client_cpu_s": cpu_client, "client_cpu_ms_per_profile": 1e3 * cpu_client / args.count,
                    "failed": sum(r["status"] != "ok" for r in par_rows),
                    "worker_rss_MiB": sorted(v / 2 ** 20 for v in rss.values())},
        "serial": {"seconds": t_serial, "profiles_per_s": rate_s},
        "cluster_speedup_vs_serial": rate_p / rate_s,
        "rows_identical": same,
        "client_cpu_s": time.process_time() - cpu0,
        f"extrapolated_{EXTRAPOLATE_TO}_profiles_min": {
            "serial": EXTRAPOLATE_TO / rate_s / 60,
            "cluster": (t_start + EXTRAPOLATE_TO / rate_p) / 60,
            # the workers' CPU time per profile on two idle cores, plus the measured start-up
            "cluster_from_worker_cpu": (t_start + EXTRAPOLATE_TO * cpu_w / args.count / WORKERS) / 60,
            # the same with the client's and the scheduler's CPU, which share the two cores
            "cluster_from_all_cpu": (t_start + EXTRAPOLATE_TO * (cpu_w + cpu_client) / args.count
                                     / WORKERS) / 60},
    })
    print_and_write(args, out)
    return 0 if same else 1


if __name__ == "__main__":
    sys.exit(main())

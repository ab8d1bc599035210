"""Benchmark: the bifurcation diagram with saturated creep at the default 2001 amplitudes.

garg-base on the new conical wheel, Shen-Hedrick-Elkins creep with mu = 0.3 (what
``dfhunt bifurcation --creep she:0.3`` computes, once per conicity describing function), and
Polach's law with mu = 0.15.  Side by side in one run, best of ``--repeats``:

* **continued** — the route as shipped: one amplitude in ``CONTINUATION_STRIDE`` from the
  linearized loop (homotopy), the others continued from their neighbours, the fold refinement
  started from the grid's solution;
* **fresh** — every call of the route solves every amplitude from the linearized loop (the
  route before issue 22: ``start`` dropped, no coarse stage); the same Newton columns;
* **closed form** — the linear-creep diagram on the same grid, the yardstick of issue 22.

Recorded with the times: the largest relative difference of the speeds, frequencies, fold
speeds and fold amplitudes between continued and fresh, and whether valid/reason agree row by
row (target: unchanged to 1e-8).  Target (issue 22): <= 1 s per diagram on this machine.

Run:  python benchmarks/bench_saturated_diagram.py [--repeats N] [--out FILE [--force] | --update]
"""

from __future__ import annotations

import json
import os
import platform
import sys
from contextlib import contextmanager
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import best_time, output_parser, parse_args, write_results  # noqa: E402

from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile  # noqa: E402
from dfhunt.wheelset.creep import _balance as creep_balance  # noqa: E402

CASES = (("she:0.3", "sidf"), ("she:0.3", "report"), ("polach:0.15", "sidf"))
REPEATS = 2


@contextmanager
def fresh_homotopies():
    """The route without continuation: no coarse stage, ``start`` dropped on every call."""
    real, stride = creep_balance.balance_at_amplitudes, creep_balance.CONTINUATION_STRIDE
    creep_balance.balance_at_amplitudes = lambda loop, Y, grid, start=None: real(loop, Y, grid)
    creep_balance.CONTINUATION_STRIDE = sys.maxsize // 4
    try:
        yield
    finally:
        creep_balance.balance_at_amplitudes, creep_balance.CONTINUATION_STRIDE = real, stride


def _rel(a, b):
    a, b = np.asarray(a, float), np.asarray(b, float)
    ok = np.isfinite(a) & np.isfinite(b)
    return float(np.max(np.abs(a[ok] - b[ok]) / np.abs(b[ok]), initial=0.0))


def agreement(new, old) -> dict:
    same_folds = len(new.folds) == len(old.folds)
    return {
        "valid_identical": bool(np.array_equal(new.valid, old.valid)),
        "reason_identical": bool(np.array_equal(new.reason, old.reason)),
        "stable_identical": bool(np.array_equal(new.stable, old.stable)),
        "speed_max_rel": _rel(new.speed, old.speed), "frequency_max_rel": _rel(new.frequency, old.frequency),
        "folds": [len(new.folds), len(old.folds)],
        "fold_speed_max_rel": _rel([f.speed for f in new.folds], [f.speed for f in old.folds]) if same_folds else None,
        "fold_amplitude_max_rel": (_rel([f.amplitude for f in new.folds], [f.amplitude for f in old.folds])
                                   if same_folds else None),
        "lowest_speed_rel": _rel(new.lowest_speed, old.lowest_speed),
    }


def main(argv=None) -> int:
    parser = output_parser("saturated_diagram", __doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=REPEATS, help=f"runs per case (default {REPEATS})")
    args = parse_args(parser, argv)
    params, profile = get_preset("garg-base"), get_profile("garg-conical-new")
    load = os.getloadavg()[0]
    out = {"python": sys.version.split()[0], "machine": platform.machine(), "cpus": os.cpu_count(),
           "amplitudes": 2001, "continuation_stride": creep_balance.CONTINUATION_STRIDE, "cases": {}}
    t_cf, _ = best_time(lambda: bifurcation_diagram(params, profile, conicity_df="sidf"), args.repeats)
    for creep, cdf in CASES:
        run = lambda: bifurcation_diagram(params, profile, conicity_df=cdf, creep=creep)  # noqa: E731
        t_new, new = best_time(run, args.repeats)
        with fresh_homotopies():
            t_old, old = best_time(run, args.repeats)
        row = {"continued_s": t_new, "fresh_s": t_old, "closed_form_linear_creep_s": t_cf,
               "speed_up": t_old / t_new, "over_closed_form": t_new / t_cf, **agreement(new, old)}
        out["cases"][f"{creep} {cdf}"] = row
        print(f"{creep:12s} {cdf:6s}: continued {t_new:6.2f} s, fresh {t_old:6.2f} s (x{t_old / t_new:.1f}); "
              f"closed form {1e3 * t_cf:.0f} ms; speeds within {row['speed_max_rel']:.1e}, folds "
              f"{row['fold_speed_max_rel']}/{row['fold_amplitude_max_rel']}, valid same {row['valid_identical']}, "
              f"reason same {row['reason_identical']}", flush=True)
    out["load_average_1min"] = {"before": load, "after": os.getloadavg()[0]}
    write_results(args, json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

"""Benchmark: the vehicle's describing-function bifurcation diagram at the default 2001 amplitudes.

The Cooperrider bogie (``cooperrider-dytsi``, 14 states) on ``poly:0,0.1,0,2000`` (m, validity
12 mm), what ``dfhunt bifurcation --preset cooperrider-dytsi`` computes once per conicity DF,
side by side in one run, best of ``--repeats``:

* **bogie + flange** -- with the flange deadband ``0.0091:1.4656e7`` on both wheelsets (the branch
  turns back in ``Y_1`` against the flange and is followed in pseudo-arclength to its end);
* **bogie + flange, she:0.3** -- the same with Shen-Hedrick-Elkins creep saturation on every
  wheelset (each at its own amplitude; a quadrature of the creep law per row and wheelset);
* **bogie** -- without the flange; **roll-locked** -- the 6-coordinate bogie, no flange;
* **one-wheelset vehicle** -- ``wheelset_vehicle(garg-base)`` on garg-conical-new through the
  vehicle's balance, against **wheelset closed form** (the report's quartic on the same grid),
  the yardstick; their largest relative speed difference is recorded (target: 1e-9).

Target (issue 20): the bogie's diagram in under 2 s on this 2-core machine (linear creep; the
saturated case is recorded beside it).

Run:  python benchmarks/bench_vehicle_diagram.py [--repeats N] [--out FILE [--force] | --update]
"""

from __future__ import annotations

import json
import os
import platform
import sys
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import best_time, output_parser, parse_args, write_results  # noqa: E402

from dfhunt.nonlinearities import deadband_spring  # noqa: E402
from dfhunt.vehicle import get_vehicle, vehicle_bifurcation_diagram, wheelset_vehicle  # noqa: E402
from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile  # noqa: E402
from dfhunt.wheelset.profile import PolynomialProfile  # noqa: E402

REPEATS = 3
TARGET_S = 2.0


def _record(d) -> dict:
    sp = d.speeds.row()
    return {"hopf_speed": sp["hopf_speed"], "hopf_kind": sp["hopf_kind"], "fold_speed": sp["fold_speed"],
            "fold_at": sp["fold_at"], "lowest_speed": sp["lowest_speed"], "lowest_speed_at": sp["lowest_speed_at"],
            "valid_rows": int(np.count_nonzero(d.valid)), "rows": int(d.valid.size)}


def main(argv=None) -> int:
    parser = output_parser("vehicle_diagram", __doc__)
    parser.add_argument("--repeats", type=int, default=REPEATS)
    args = parse_args(parser, argv)
    poly = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m", "poly:0,0.1,0,2000")
    flange = deadband_spring(0.0091, 1.4656e7, units={"input": "m", "output": "N"})
    bogie, locked = get_vehicle("cooperrider-dytsi"), get_vehicle("cooperrider-dytsi-roll-locked")
    cases = {
        "bogie + flange": lambda: vehicle_bifurcation_diagram(bogie, poly, lateral_blocks=(flange,)),
        "bogie + flange, she:0.3": lambda: vehicle_bifurcation_diagram(bogie, poly, lateral_blocks=(flange,),
                                                                      creep="she:0.3"),
        "bogie": lambda: vehicle_bifurcation_diagram(bogie, poly),
        "roll-locked": lambda: vehicle_bifurcation_diagram(locked, poly),
    }
    out = {"python": platform.python_version(), "machine": platform.machine(), "cpus": os.cpu_count(),
           "amplitudes": 2001, "target_s": TARGET_S,
           # the machine is shared: its load when the run started says how much the times are inflated
           "load_average_1min": os.getloadavg()[0], "cases": {}}
    for name, fn in cases.items():
        t, d = best_time(fn, args.repeats)
        out["cases"][name] = {"seconds": t, "within_target": t < TARGET_S, **_record(d)}
        print(f"{name:>24}: {t:.3f} s  Hopf {d.hopf_speed:.4f} m/s, lowest {d.lowest_speed:.4f} m/s")
    p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
    one = wheelset_vehicle(p)
    t_v, dv = best_time(lambda: vehicle_bifurcation_diagram(one, prof), args.repeats)
    t_w, dw = best_time(lambda: bifurcation_diagram(p, prof), args.repeats)
    ok = dw.valid & dv.valid
    rel = float(np.max(np.abs(dv.speed[ok] / dw.speed[ok] - 1.0)))
    out["one_wheelset"] = {"vehicle_balance_s": t_v, "wheelset_closed_form_s": t_w,
                           "speed_max_rel": rel, "valid_identical": bool(np.array_equal(dv.valid, dw.valid))}
    print(f"one-wheelset vehicle {t_v:.3f} s, wheelset closed form {t_w:.3f} s; speeds agree to {rel:.2g}")
    write_results(args, json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Benchmark: the bogie's describing-function diagram and its exact-orbit continuation, side by side.

The Cooperrider bogie (``cooperrider-dytsi``, 14 states) on ``poly:0,0.1,0,2000`` (m, validity
12 mm) with the flange deadband ``0.0091:1.4656e7`` on both wheelsets -- what ``dfhunt assess
--preset cooperrider-dytsi ... --exact`` computes -- in one run (issue 20, item 6):

* **describing-function diagram** -- :func:`dfhunt.vehicle.vehicle_bifurcation_diagram` (sidf,
  2001 amplitudes), best of ``--repeats``;
* **exact branch** -- :func:`dfhunt.vehicle.vehicle_exact_speeds`: the orbits from the Hopf point
  with their Floquet multipliers, followed in speed, and the speeds read off them; the wall time,
  the number of orbits and the time per orbit;
* **per orbit, before and after** -- ``--orbits`` orbits continued from the same orbit of that
  branch, once before the flange (y_1 ~ 4 mm) and once in flange contact (y_1 ~ 10.5 mm), by the
  engine's plain route (the monodromy from the separate right-hand side and Jacobian calls, every
  step across the flange's kinks shrunk, a confirming Newton iteration, the tangent integrated
  again) and by the vehicle's route (``_fast``: the variational equations in one vectorized call,
  the kinks located and restarted on, Newton ended on its contraction estimate, the tangent from
  the orbit's own integration); the largest relative difference of their speeds is recorded
  (the same orbits within the Newton tolerance).

The machine is shared: the 1-minute load average when the run started is recorded with it.

Run:  python benchmarks/bench_vehicle_exact.py [--repeats N] [--orbits N] [--out FILE [--force] | --update]
"""

from __future__ import annotations

import json
import math
import os
import platform
import sys
import time
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import best_time, output_parser, parse_args, write_results  # noqa: E402

from dfhunt.engine.periodic import continue_periodic_orbits  # noqa: E402
from dfhunt.nonlinearities import deadband_spring  # noqa: E402
from dfhunt.vehicle import (VehicleEquations, get_vehicle, rigid_track_vehicle,  # noqa: E402
                            vehicle_bifurcation_diagram, vehicle_exact_speeds)
from dfhunt.vehicle._orbits import VEHICLE_BRANCH_MAX_STEP, _fast  # noqa: E402
from dfhunt.wheelset.profile import PolynomialProfile  # noqa: E402

REPEATS = 3
ORBITS = 6
#: Leading-wheelset amplitudes (m) of the branch orbits the per-orbit comparison starts from.
START_AMPLITUDES = {"before the flange": 0.004, "in flange contact": 0.0105}


def _speeds(e) -> dict:
    return {k: e.to_dict()[k] for k in ("hopf_speed", "hopf_kind", "fold_speed", "fold_at", "lowest_speed",
                                        "lowest_speed_at", "complete", "end")}


def _continue(eq, start, n, economies: bool):
    """``n`` orbits continued from ``start`` (a VehicleOrbit) by one route; wall time and speeds."""
    o = start.orbit
    scales = np.concatenate([np.maximum(np.max(np.abs(o.states), axis=1), 1e-12),
                             [o.period, o.parameter]])
    direction = np.zeros(o.initial_state.size + 2)
    direction[o.phase_index] = math.copysign(1.0, o.initial_state[o.phase_index])
    extra = dict(**_fast(eq), tangent_from_orbit=True) if economies else {}
    t = time.perf_counter()
    branch = continue_periodic_orbits(eq.rhs, o, o.parameter, step=VEHICLE_BRANCH_MAX_STEP,
                                      jac=eq.jacobian, parameter_derivative=eq.speed_derivative,
                                      scales=scales,
                                      direction=direction, max_points=n + 1,
                                      max_step=VEHICLE_BRANCH_MAX_STEP, **extra)
    return time.perf_counter() - t, branch.parameters[1:]


def main(argv=None) -> int:
    parser = output_parser("vehicle_exact", __doc__)
    parser.add_argument("--repeats", type=int, default=REPEATS)
    parser.add_argument("--orbits", type=int, default=ORBITS)
    args = parse_args(parser, argv)
    poly = PolynomialProfile((0.0, 0.1, 0.0, 2000.0), (-0.012, 0.012), "m", "poly:0,0.1,0,2000")
    flange = deadband_spring(0.0091, 1.4656e7, units={"input": "m", "output": "N"})
    bogie = get_vehicle("cooperrider-dytsi")
    out = {"python": platform.python_version(), "machine": platform.machine(), "cpus": os.cpu_count(),
           "load_average_1min": os.getloadavg()[0], "profile": poly.name, "flange": "0.0091:1.4656e7"}
    t_df, d = best_time(lambda: vehicle_bifurcation_diagram(bogie, poly, lateral_blocks=(flange,)),
                        args.repeats)
    sp = d.speeds.row()
    keys = ("hopf_speed", "hopf_kind", "fold_speed", "fold_at", "lowest_speed", "lowest_speed_at")
    out["describing_function"] = {"seconds": t_df, "amplitudes": int(d.valid.size),
                                  **{k: sp[k] for k in keys}}
    print(f"describing-function diagram: {t_df:.3f} s")
    t0, c0 = time.perf_counter(), time.process_time()
    e = vehicle_exact_speeds(bogie, poly, lateral_blocks=(flange,))
    t_ex, cpu = time.perf_counter() - t0, time.process_time() - c0
    n = len(e.branch)
    out["exact_branch"] = {"seconds": t_ex, "cpu_seconds": cpu, "orbits": n, "seconds_per_orbit": t_ex / n,
                           **_speeds(e)}
    print(f"exact branch: {t_ex:.1f} s wall ({cpu:.1f} s CPU), {n} orbits, {t_ex / n:.2f} s per orbit")
    eq = VehicleEquations(rigid_track_vehicle(bogie), poly, (flange,))
    out["per_orbit"] = {}
    for where, y1 in START_AMPLITUDES.items():
        start = min(e.branch.orbits[:len(e.branch) // 2], key=lambda o: abs(o.amplitude - y1))
        t_plain, v_plain = _continue(eq, start, args.orbits, economies=False)
        t_fast, v_fast = _continue(eq, start, args.orbits, economies=True)
        k = min(v_plain.size, v_fast.size)
        rel = float(np.max(np.abs(v_fast[:k] / v_plain[:k] - 1.0))) if k else math.nan
        out["per_orbit"][where] = {"start_amplitude_y_1": start.amplitude, "start_speed": start.speed,
                                   "orbits": k, "plain_seconds_per_orbit": t_plain / max(v_plain.size, 1),
                                   "fast_seconds_per_orbit": t_fast / max(v_fast.size, 1),
                                   "speed_max_rel_difference": rel}
        print(f"{where}: {t_plain / max(v_plain.size, 1):.2f} s per orbit before, "
              f"{t_fast / max(v_fast.size, 1):.2f} s after; speeds agree to {rel:.1g}")
    write_results(args, json.dumps(out, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

"""Benchmark: describing functions, dfhunt's engine beside python-control's, in one run.

1. A plain numpy saturation callable ``np.clip(x, -1, 1)`` at 1,000 amplitudes in
   ``logspace(-1, 2)`` through ``dfhunt.describing_function`` (kinks located
   automatically) and through ``control.describing_function`` (its numerical
   path: 100 scalar calls per amplitude): wall time, max error against the
   exact formula, speed-up.  Target: >= 100x faster at <= 1e-6 error.
2. The same callable with declared breakpoints; the saturation block's closed
   form and its numeric (breakpoint) path.
3. Memory blocks (backlash, relay with hysteresis): closed form, dfhunt's
   steady-state numeric path (with declared switching angles, and with the engine
   locating them), and python-control's numerical path on its own stateful
   nonlinearities (``try_method=False``), each against the analytic value.
4. A profile-term block (18th-degree Appendix C profile): closed form vs numeric.

Run:  python benchmarks/bench_describing_function.py [--out PATH | --update]
(JSON into a temporary directory by default; ``--update`` rewrites
benchmarks/results/describing_function.json)
"""

from __future__ import annotations

import json
import platform
import sys

import control
import numpy as np
from _timing import best_time, output_parser, parse_args, write_results

import dfhunt
from dfhunt.nonlinearities import backlash
from dfhunt.nonlinearities.profile_terms import conicity_block, gravitational_force_block
from dfhunt.nonlinearities import relay
from dfhunt.nonlinearities import saturation
from dfhunt.wheelset import get_profile

REPEATS = 7
AMPLITUDES = np.logspace(-1, 2, 1000)




def sat_exact(A):
    """Gelb & Vander Velde's unit saturation, written out independently of dfhunt."""
    r = np.minimum(1.0 / A, 1.0)
    return 2 / np.pi * (np.arcsin(r) + r * np.sqrt(1 - r * r))


def row(label, seconds, N, exact, **extra):
    err = float(np.max(np.abs(np.asarray(N) - exact)))
    out = {"case": label, "seconds": seconds, "per_amplitude_us": 1e6 * seconds / np.size(exact),
           "max_abs_error": err}
    out.update(extra)
    print(f"  {label:<58s} {seconds * 1e3:9.3f} ms   max error {err:.2e}")
    return out


def bench_plain_callable():
    A = AMPLITUDES
    exact = sat_exact(A)
    f = lambda x: np.clip(x, -1, 1)  # noqa: E731 - the plain callable a user would write
    print(f"1. plain callable np.clip(x, -1, 1), {A.size} amplitudes in logspace(-1, 2)")
    t_df, N_df = best_time(lambda: dfhunt.describing_function(f, A), REPEATS)
    t_pc, N_pc = best_time(lambda: control.describing_function(f, A), repeats=3)
    rows = [
        row("dfhunt.describing_function (automatic kink location)", t_df, N_df, exact),
        row("control.describing_function (numerical path, 100 points)", t_pc, N_pc, exact),
    ]
    speedup = t_pc / t_df
    print(f"  speed-up {speedup:.0f}x")
    t_bp, N_bp = best_time(lambda: dfhunt.describing_function(f, A, breakpoints=[1.0]), REPEATS)
    rows.append(row("dfhunt.describing_function (declared breakpoint)", t_bp, N_bp, exact))
    return rows, speedup


def bench_block_paths():
    A = AMPLITUDES
    exact = sat_exact(A)
    sat = saturation(1.0)
    print("2. saturation block")
    t_c, N_c = best_time(lambda: sat.describing_function(A), REPEATS)
    t_n, N_n = best_time(lambda: sat.describing_function(A, method="numeric"), REPEATS)
    t_pcm, N_pcm = best_time(lambda: control.describing_function(control.saturation_nonlinearity(1), A),
                             repeats=3)
    return [
        row("closed form", t_c, N_c, exact),
        row("numeric, breakpoint-aware", t_n, N_n, exact),
        row("python-control saturation_nonlinearity (analytic, per amplitude)", t_pcm, N_pcm, exact),
    ]


def _without_switching_angles(blk):
    """The same block with its declared switching angles hidden from the engine."""
    cls = type(blk)
    hidden = type(f"Undeclared{cls.__name__}", (cls,), {"_cycle_breakpoints": lambda self, A, omega: None})
    out = cls.__new__(hidden)
    out.__dict__.update(blk.__dict__)
    return out


def bench_memory_blocks():
    rows = []
    for label, blk, pc in [
        ("backlash(1.0)", backlash(1.0), control.friction_backlash_nonlinearity(1.0)),
        ("relay(1.0, hysteresis=0.5)", relay(1.0, hysteresis=0.5), control.relay_hysteresis_nonlinearity(1.0, 0.5)),
    ]:
        A = np.logspace(np.log10(0.51 if "backlash" in label else 0.501), 2, 1000)
        exact = np.array([pc.describing_function(a) for a in A])  # python-control's analytic formula
        print(f"3. memory block {label}, {A.size} amplitudes")
        t_c, N_c = best_time(lambda: blk.describing_function(A), REPEATS)
        t_n, N_n = best_time(lambda: blk.describing_function(A, method="numeric"), repeats=3)
        t_pc, N_pc = best_time(lambda: control.describing_function(pc, A, try_method=False), repeats=1)
        undeclared = _without_switching_angles(blk)
        t_u, N_u = best_time(lambda: undeclared.describing_function(A, method="numeric"), repeats=1)
        rows += [
            row(f"{label}: dfhunt closed form", t_c, N_c, exact),
            row(f"{label}: dfhunt numeric (steady-state cycle)", t_n, N_n, exact),
            row(f"{label}: dfhunt numeric, switching instants located by the engine", t_u, N_u, exact),
            row(f"{label}: python-control numerical path", t_pc, N_pc, exact),
        ]
    return rows


def bench_profile_terms():
    p = get_profile("garg-conical-new")
    Y = np.linspace(0.0, p.max_amplitude, 1000)
    rows = []
    for label, blk in [("conicity (SIDF), garg-conical-new", conicity_block(p)),
                       ("gravitational force K_g*, garg-conical-new", gravitational_force_block(p, 2898.0, 2.5))]:
        print(f"4. {label}, {Y.size} amplitudes")
        t_c, N_c = best_time(lambda: blk.describing_function(Y), REPEATS)
        t_n, N_n = best_time(lambda: blk.describing_function(Y, method="numeric"), REPEATS)
        scale = float(np.max(np.abs(N_c)))
        rows += [row(f"{label}: closed form (exact factors)", t_c, N_c, N_c),
                 row(f"{label}: numeric", t_n, N_n, N_c, relative_error=float(np.max(np.abs(N_n - N_c))) / scale)]
    return rows


def main(argv=None):
    args = parse_args(output_parser("describing_function", __doc__), argv)
    rows1, speedup = bench_plain_callable()
    rows = rows1 + bench_block_paths() + bench_memory_blocks() + bench_profile_terms()
    err_df = rows1[0]["max_abs_error"]
    result = {
        "benchmark": "describing_function",
        "target": "plain callable: >= 100x faster than control.describing_function at <= 1e-6 error",
        "speedup_plain_callable": speedup,
        "target_met": bool(speedup >= 100 and err_df <= 1e-6),
        "rows": rows,
        "units": {"seconds": "s", "per_amplitude_us": "us", "max_abs_error": "1 (describing function)"},
        "environment": {"python": sys.version.split()[0], "numpy": np.__version__,
                        "control": control.__version__, "dfhunt": dfhunt.__version__,
                        "machine": platform.machine()},
    }
    print(f"speed-up {speedup:.0f}x, target met: {result['target_met']}")
    write_results(args, json.dumps(result, indent=2) + "\n")


if __name__ == "__main__":
    main()

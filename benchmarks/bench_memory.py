"""Benchmark: peak memory and time of the large evaluations, chunked beside unchunked, in one run.

Each case runs in a fresh process, which reports its own peak resident set size
(``resource.getrusage(RUSAGE_SELF).ru_maxrss``) after the computation and, to show
what the computation itself adds, the peak after the imports alone:

1. ``describing_function(np.tanh, linspace(0, 10, N))`` — a smooth plain callable;
2. ``describing_function(interp1d(13 knots of tanh), ...)`` — a tabulated map, as a plain
   callable (scipy's ``interp1d``, the numeric engine locates its 13 kinks);
3. ``describing_function(lambda x: np.clip(x, -1, 1), ...)`` — a saturation callable;
4. ``find_limit_cycles(8/(s^3 + 2 s^2 + 2 s + 1), saturation(1), 1e5 amplitudes)``;
5. ``bifurcation_diagram(garg-base, garg-conical-new, speeds=10,000 speeds)``.

"chunked" is dfhunt as shipped; "unchunked" is the same code with the chunk sizes
(:data:`dfhunt.engine.quadrature.CHUNK_SAMPLES`, :data:`dfhunt.engine.numeric.AMPLITUDE_CHUNK`,
:data:`dfhunt.engine.limit_cycles.GRID_CHUNK_ELEMENTS`) set beyond any array, i.e. the
previous single-array evaluation.  The unchunked describing functions run at
``--unchunked-amplitudes`` (default 1e5: at 1e6 the previous code needed 8.6 GB for tanh),
and the chunked ones at both sizes, so time per amplitude compares side by side.
The target: 1e6 amplitudes under 300 MB (peak RSS, imports included), no slower per
amplitude than unchunked.

Run:  python benchmarks/bench_memory.py [--amplitudes N] [--unchunked-amplitudes N]
                                        [--out FILE] [--update]
      (writes FILE, default a file in the temporary directory; --update writes
      benchmarks/results/memory.json instead)
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import resource
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results" / "memory.json"
DEFAULT_OUT = Path(tempfile.gettempdir()) / "dfhunt-bench-memory.json"
#: Peak resident set size allowed for 1e6 amplitudes (MB), imports included.
BUDGET_MB = 300.0
DF_CASES = ("tanh", "interp1d-13-knots", "clip")


def _peak_mb() -> float:
    """Peak RSS of this process so far (MB); ru_maxrss is kB on Linux, bytes on macOS."""
    r = resource.getrusage(resource.RUSAGE_SELF).ru_maxrss
    return r / (1024.0 * 1024.0) if sys.platform == "darwin" else r / 1024.0


def _unchunk() -> None:
    import dfhunt.engine.limit_cycles as lc
    import dfhunt.engine.numeric as nu
    import dfhunt.engine.quadrature as qu

    qu.CHUNK_SAMPLES = 1 << 62
    nu.AMPLITUDE_CHUNK = 1 << 62
    lc.GRID_CHUNK_ELEMENTS = 1 << 62


def child(case: str, n: int, mode: str) -> dict:
    """Run one case in this (fresh) process; return its time and peak memory."""
    import numpy as np

    import dfhunt

    if mode == "unchunked":
        _unchunk()
    if case in DF_CASES:
        from scipy.interpolate import interp1d

        knots = np.linspace(-12.0, 12.0, 13)
        f = {"tanh": np.tanh, "interp1d-13-knots": interp1d(knots, np.tanh(knots)),
             "clip": lambda x: np.clip(x, -1.0, 1.0)}[case]
        A = np.linspace(0.0, 10.0, n)
        dfhunt.describing_function(f, A[:3])  # warm-up: imports and caches
        base = _peak_mb()
        t = time.perf_counter()
        N = dfhunt.describing_function(f, A)
        seconds = time.perf_counter() - t
        check = [float(N[-1].real), float(N[-1].imag)]
    elif case == "find_limit_cycles":
        import control

        from dfhunt.nonlinearities import saturation

        G, blk = control.tf(8, [1, 2, 2, 1]), saturation(1.0)
        A = np.geomspace(1.01, 100.0, n)
        base = _peak_mb()
        t = time.perf_counter()
        res = dfhunt.find_limit_cycles(G, blk, A)
        seconds = time.perf_counter() - t
        check = [round(c.amplitude, 9) for c in res.cycles]
    elif case == "bifurcation_speeds":
        from dfhunt.wheelset import bifurcation_diagram, get_preset, get_profile

        p, prof = get_preset("garg-base"), get_profile("garg-conical-new")
        S = np.linspace(100.0, 200.0, n)
        base = _peak_mb()
        t = time.perf_counter()
        d = bifurcation_diagram(p, prof, speeds=S)
        seconds = time.perf_counter() - t
        check = sum(len(r["amplitude"]) for r in d.speed_table)
    else:  # pragma: no cover - the parent only asks for known cases
        raise SystemExit(f"unknown case {case!r}")
    return {"case": case, "n": n, "mode": mode, "seconds": seconds, "per_item_us": 1e6 * seconds / n,
            "peak_rss_mb": _peak_mb(), "peak_rss_after_imports_mb": base, "check": check}


def run_child(case: str, n: int, mode: str) -> dict:
    cmd = [sys.executable, __file__, "--child", case, str(n), mode]
    proc = subprocess.run(cmd, capture_output=True, text=True, check=False)
    if proc.returncode != 0:
        return {"case": case, "n": n, "mode": mode, "error": proc.stderr.strip().splitlines()[-1:]}
    return json.loads(proc.stdout.strip().splitlines()[-1])


def main(argv=None) -> int:
    ap = argparse.ArgumentParser(description=__doc__.split("\n", 1)[0])
    ap.add_argument("--amplitudes", type=float, default=1e6, help="amplitudes of the chunked runs")
    ap.add_argument("--unchunked-amplitudes", type=float, default=1e5,
                    help="amplitudes of the unchunked (previous) runs; 1e6 needs ~9 GB for tanh")
    ap.add_argument("--out", type=Path, default=None, help=f"output JSON (default {DEFAULT_OUT})")
    ap.add_argument("--update", action="store_true", help=f"write {RESULTS.relative_to(ROOT)}")
    ap.add_argument("--child", nargs=3, metavar=("CASE", "N", "MODE"), help=argparse.SUPPRESS)
    args = ap.parse_args(argv)
    if args.child:
        case, n, mode = args.child
        print(json.dumps(child(case, int(float(n)), mode)))
        return 0
    n_big, n_small = int(args.amplitudes), int(args.unchunked_amplitudes)
    plan = []
    for case in DF_CASES:
        plan += [(case, n_small, "unchunked"), (case, n_small, "chunked"), (case, n_big, "chunked")]
    plan += [("find_limit_cycles", 100_000, "unchunked"), ("find_limit_cycles", 100_000, "chunked"),
             ("bifurcation_speeds", 10_000, "chunked")]
    rows = []
    for case, n, mode in plan:
        r = run_child(case, n, mode)
        rows.append(r)
        if "error" in r:
            print(f"  {case:<20s} {n:>9,d} {mode:<9s}  failed: {r['error']}")
            continue
        print(f"  {case:<20s} {n:>9,d} {mode:<9s} {r['seconds']:8.2f} s  {r['per_item_us']:8.2f} us/item  "
              f"peak {r['peak_rss_mb']:7.1f} MB (imports {r['peak_rss_after_imports_mb']:.1f} MB)")
    big = [r for r in rows if r.get("n") == n_big and r.get("case") in DF_CASES and "error" not in r]
    out = {
        "benchmark": "memory",
        "budget_mb": BUDGET_MB,
        "within_budget": all(r["peak_rss_mb"] < BUDGET_MB for r in big),
        "rows": rows,
        "machine": {"python": platform.python_version(), "platform": platform.platform(),
                    "cpus": os.cpu_count(), "load_average": list(os.getloadavg())},
    }
    path = RESULTS if args.update else (args.out or DEFAULT_OUT)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(json.dumps(out, indent=2) + "\n")
    print(f"wrote {path}")
    return 0


if __name__ == "__main__":
    sys.exit(main())

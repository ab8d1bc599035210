"""Benchmark: one fleet row's CPU time by this checkout and by another source tree, alternating.

The row of :mod:`bench_throughput` (a worn S1002 on UIC60, contact, EN 15302 at 3 mm, the
describing-function assessment at the default 2001 amplitudes with the fold refinement and the
lowest speed), ``--rows`` times per round in a fresh process after one warm-up row, by this
checkout and by ``--base`` (a source tree holding ``src/dfhunt`` and ``nonlinearities``, e.g. an
earlier commit: ``git archive COMMIT src nonlinearities | tar -x -C DIR``), the two alternating
over ``--rounds`` rounds so that on a shared machine both see the same load.  Per tree: the
minimum, quartile and median CPU time of a row over all rounds, the minimum and median wall
time, and the ratios of the medians; the load average at start and end; ``--label`` (what the
base is, e.g. its commit); and the agreement of the two trees' rows of ``--agree`` synthetic
wheels for both conicity describing functions (largest relative difference per column).

Run:  python benchmarks/bench_before_after.py --base DIR [--label TEXT] [--rounds N] [--rows N]
      [--agree N] [--out PATH | --update]
"""

from __future__ import annotations

import json
import os
import subprocess
import sys
from pathlib import Path

import numpy as np
from _timing import output_parser, parse_args, print_and_write

#: The child's code: one row ``rows`` times, its ``[CPU, wall]`` times (s) as JSON on stdout.
CHILD = r"""
import json, sys, tempfile, time
from pathlib import Path
from dfhunt.geometry import get_profile_data
from dfhunt.studies import worn_s1002
try:
    from dfhunt.studies.fleet._profile import assess_profile, fleet_settings
    from dfhunt.studies.fleet._synth import write_simpack_profile
except ImportError:  # before the fleet modules became a package (names built, so that
    import importlib  # a rewrite of the import paths leaves this branch alone)
    old = {m: importlib.import_module("dfhunt.studies." + m) for m in ("fleet" + "_profile", "syn" + "th")}
    assess_profile, fleet_settings = old["fleet_profile"].assess_profile, old["fleet_profile"].fleet_settings
    write_simpack_profile = old["synth"].write_simpack_profile
rail, settings = get_profile_data("uic60"), fleet_settings("uic60")
with tempfile.TemporaryDirectory() as d:
    path = str(write_simpack_profile(worn_s1002(), Path(d) / "s1002.prw"))
    assess_profile(path, rail, settings)
    out = []
    for _ in range(int(sys.argv[1])):
        c, w = time.process_time(), time.perf_counter()
        assess_profile(path, rail, settings)
        out.append([time.process_time() - c, time.perf_counter() - w])
print(json.dumps(out))
"""


#: The agreement child: the rows of ``argv[1]`` synthetic wheels (seed 5) for both conicity
#: describing functions, as JSON on stdout (their file names for the paths).
AGREE_CHILD = r"""
import json, sys, tempfile
from pathlib import Path
from dfhunt.geometry import get_profile_data
from dfhunt.studies import synthetic_fleet
from dfhunt.studies.fleet._profile import assess_profile, fleet_settings
rail, out = get_profile_data("uic60"), []
with tempfile.TemporaryDirectory() as d:
    wheels = synthetic_fleet(int(sys.argv[1]), 5, Path(d) / "w")
    for cdf in ("sidf", "report"):
        settings = fleet_settings("uic60", conicity_df=cdf)
        out += [dict(assess_profile(w, rail, settings), profile=Path(w).name) for w in wheels]
print(json.dumps(out))
"""


def _child(code: str, tree: Path | None, arg: int):
    """The JSON a child prints last, run in a fresh process importing dfhunt from ``tree``."""
    env = dict(os.environ, MPLBACKEND="Agg", PYTHONWARNINGS="ignore")
    if tree is not None:
        env["PYTHONPATH"] = os.pathsep.join([str(tree / "src"), str(tree)])
    proc = subprocess.run([sys.executable, "-c", code, str(arg)], capture_output=True, text=True,
                          env=env, cwd=tree or Path(__file__).resolve().parent)
    if proc.returncode:
        raise SystemExit(f"bench_before_after: the row failed in {tree or 'this checkout'}: "
                         f"{proc.stderr.strip()[-300:]}")
    return json.loads(proc.stdout.strip().splitlines()[-1])


def rows(tree: Path | None, n: int) -> list:
    """``[CPU, wall]`` times (s) of ``n`` rows in a fresh process importing dfhunt from ``tree`` (None: this one)."""
    return _child(CHILD, tree, n)


def agreement(base: Path, n: int) -> dict:
    """Per numeric column the largest relative difference between the two trees' rows of ``n``
    synthetic wheels (both conicity DFs), and whether the text columns are identical."""
    a, b = _child(AGREE_CHILD, None, n), _child(AGREE_CHILD, base, n)
    worst, same_text = {}, True
    for x, y in zip(a, b):
        for k, v in x.items():
            if isinstance(v, str) or v is None or isinstance(v, bool):
                same_text &= v == y.get(k)
            elif np.isfinite(v) or np.isfinite(y[k]):
                worst[k] = max(worst.get(k, 0.0), abs(v - y[k]) / abs(y[k]) if y[k] else abs(v))
    return {"wheels": n, "rows": len(a), "same_rows": len(a) == len(b),
            "max_relative_difference": worst, "text_columns_identical": bool(same_text)}


def summary(ts) -> dict:
    ms = 1e3 * np.asarray(ts)
    cpu, wall = ms[:, 0], ms[:, 1]
    return {"rows": int(cpu.size), "cpu_ms_min": float(cpu.min()),
            "cpu_ms_p25": float(np.percentile(cpu, 25)), "cpu_ms_median": float(np.median(cpu)),
            "wall_ms_min": float(wall.min()), "wall_ms_median": float(np.median(wall))}


def main(argv=None) -> int:
    parser = output_parser("before_after", __doc__.split("\n\n")[0])
    parser.add_argument("--base", type=Path, required=True, help="source tree to compare with")
    parser.add_argument("--rounds", type=int, default=3)
    parser.add_argument("--rows", type=int, default=40, help="rows per round and tree (default 40)")
    parser.add_argument("--label", default="", help="what --base is (e.g. its commit), recorded")
    parser.add_argument("--agree", type=int, default=6,
                        help="synthetic wheels whose rows both trees compute (default 6; 0: none)")
    args = parse_args(parser, argv)
    if not (args.base / "src" / "dfhunt").is_dir():
        parser.error(f"--base {args.base} holds no src/dfhunt; extract a commit's src and nonlinearities there")
    if args.rounds < 1 or args.rows < 1:
        parser.error("--rounds and --rows must be >= 1")
    out = {"base": str(args.base), "base_label": args.label, "load_average_at_start": os.getloadavg()[0]}
    times = {"base": [], "this": []}
    for _ in range(args.rounds):
        times["base"] += rows(args.base.resolve(), args.rows)
        times["this"] += rows(None, args.rows)
    out.update({k: summary(v) for k, v in times.items()})
    out["median_ratio_this_over_base"] = out["this"]["cpu_ms_median"] / out["base"]["cpu_ms_median"]
    out["wall_median_ratio_this_over_base"] = out["this"]["wall_ms_median"] / out["base"]["wall_ms_median"]
    if args.agree > 0:
        out["agreement"] = agreement(args.base.resolve(), args.agree)
    print_and_write(args, out)
    return 0


if __name__ == "__main__":
    sys.exit(main())

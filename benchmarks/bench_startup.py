"""Benchmark: how fast a computing ``dfhunt`` command answers, and where its start-up goes.

Measured side by side in one run, each case as a fresh process, with bytecode caches as in
an installed package (``PYTHONDONTWRITEBYTECODE`` is removed from the cases' environment and a
warm-up run writes the caches):

* wall time (best and median of ``--repeats`` runs) of ``python -c pass`` (the floor),
  ``python -c 'import numpy'``, ``python -c 'import control'`` (python-control, which the
  computing commands no longer import), ``dfhunt --help``, ``dfhunt linear``,
  ``dfhunt linear --profile cone:0.05`` and ``dfhunt assess``;
* ``python -X importtime`` of each dfhunt command (one run): the total import time (sum of the
  modules' own times) and the import time of the modules of each package (python-control, scipy, matplotlib, numpy,
  dfhunt: the sum of their own times, ``null`` when the package is not imported).

Targets (issue 22): ``dfhunt linear`` and ``dfhunt assess`` answer in <= 1 s on an idle
machine; ``dfhunt --help`` stays as fast as before (no numpy, scipy, python-control).  The
machine's load average is recorded with the numbers (they are wall times).

Run:  python benchmarks/bench_startup.py [--repeats N] [--out FILE [--force] | --update]
      (--update writes benchmarks/results/startup.json)
"""

from __future__ import annotations

import json
import os
import platform
import statistics
import subprocess
import sys
import time
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parent))
from _timing import output_parser, parse_args, write_results  # noqa: E402

REPEATS = 5
#: Budget of a computing command on an idle machine (s).
BUDGET_S = 1.0
#: Packages whose cumulative import time is reported.
PACKAGES = ("control", "scipy", "matplotlib", "numpy", "dfhunt")
DFHUNT_CASES = {
    "dfhunt --help": ["--help"],
    "dfhunt linear": ["linear"],
    "dfhunt linear --profile cone:0.05": ["linear", "--profile", "cone:0.05"],
    "dfhunt assess": ["assess"],
}


def dfhunt_command() -> list:
    script = Path(sys.executable).parent / "dfhunt"
    return [str(script)] if script.exists() else [sys.executable, "-m", "dfhunt.cli"]


def _env() -> dict:
    """The environment of every case: Agg backend, and bytecode cached as in an installed package."""
    env = dict(os.environ, MPLBACKEND="Agg")
    env.pop("PYTHONDONTWRITEBYTECODE", None)  # else every run recompiles dfhunt's modules (~0.3 s idle)
    return env


def wall_times(argv: list, repeats: int) -> list:
    """Wall time (s) of each of ``repeats`` runs of ``argv`` after one warm-up run; each must succeed."""
    env = _env()
    times = []
    for k in range(repeats + 1):
        t = time.perf_counter()
        proc = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, env=env)
        if k:  # run 0 writes the bytecode caches and warms the file cache
            times.append(time.perf_counter() - t)
        if proc.returncode != 0:
            raise SystemExit(f"bench_startup: {' '.join(argv)} exited {proc.returncode}: "
                             f"{proc.stderr.decode(errors='replace').strip()[-300:]}")
    return times


def import_profile(args: list) -> dict:
    """``python -X importtime -m dfhunt.cli ARGS``: total and per-package cumulative times (s)."""
    env = _env()
    proc = subprocess.run([sys.executable, "-X", "importtime", "-m", "dfhunt.cli", *args],
                          stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True, env=env)
    total, own_by_package = 0, {}
    for line in proc.stderr.splitlines():
        if not line.startswith("import time:") or "self [us]" in line:
            continue
        own, _, name = line[len("import time:"):].split("|")
        total += int(own)
        root = name.strip().split(".")[0]
        own_by_package[root] = own_by_package.get(root, 0) + int(own)
    # each module's own time goes to its top-level package: no double counting of nested imports
    return {"total_import_s": total * 1e-6,
            "own_import_s_by_package": {p: own_by_package[p] * 1e-6 if p in own_by_package else None
                                        for p in PACKAGES}}


def main(argv=None) -> int:
    parser = output_parser("startup", __doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=REPEATS, help=f"runs per case (default {REPEATS})")
    args = parse_args(parser, argv)
    if args.repeats < 1:
        parser.error("--repeats must be >= 1")
    py, cli = [sys.executable], dfhunt_command()
    cases = {"python -c pass": py + ["-c", "pass"], "python -c 'import numpy'": py + ["-c", "import numpy"],
             "python -c 'import control'": py + ["-c", "import control"]}
    cases.update({name: cli + a for name, a in DFHUNT_CASES.items()})
    load_before = os.getloadavg()[0]
    timed = {name: wall_times(cmd, args.repeats) for name, cmd in cases.items()}
    profiles = {name: import_profile(a) for name, a in DFHUNT_CASES.items()}
    results = {
        "python": sys.version.split()[0], "machine": platform.machine(), "cpus": os.cpu_count(),
        "load_average_1min": {"before": load_before, "after": os.getloadavg()[0]},
        "repeats": args.repeats, "budget_s": BUDGET_S, "dfhunt": " ".join(cli),
        "cases": {name: {"best_s": min(t), "median_s": statistics.median(t), **profiles.get(name, {})}
                  for name, t in timed.items()},
    }
    results["computing_commands_within_budget"] = all(
        v["median_s"] <= BUDGET_S for k, v in results["cases"].items() if k.startswith("dfhunt ") and "--help" not in k)
    width = max(map(len, results["cases"]))
    for name, v in results["cases"].items():
        heavy = ""
        if "own_import_s_by_package" in v:
            pk = v["own_import_s_by_package"]
            heavy = f"  imports {v['total_import_s']:.2f} s: " + ", ".join(f"{p} {pk[p]:.2f} s" if pk[p] is not None else f"no {p}"
                                              for p in PACKAGES)
        print(f"{name:<{width}}  best {v['best_s']:6.3f} s  median {v['median_s']:6.3f} s{heavy}")
    print(f"load average {load_before:.2f} -> {results['load_average_1min']['after']:.2f}")
    write_results(args, json.dumps(results, indent=2) + "\n")
    return 0


if __name__ == "__main__":
    sys.exit(main())

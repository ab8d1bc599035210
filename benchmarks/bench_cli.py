"""Benchmark: how fast the ``dfhunt`` command answers when it computes nothing.

Measured side by side in one run, each as a fresh process (wall time, best and median of
``--repeats`` runs):

1. ``python -c pass`` — the interpreter's own start-up, the floor;
2. ``python -c "import numpy"`` — the yardstick the CLI issue was stated in;
3. ``dfhunt --help``;
4. ``dfhunt curve --help``;
5. ``dfhunt curve --conicity-df kb`` — a usage error (exit status 2, one line);
6. ``dfhunt curve --amplitudes x:y`` — a malformed value, refused before the model loads.

The budget is "well under half a second" for 3-6.  ``dfhunt`` is the console script beside
this interpreter when there is one, else ``python -m dfhunt.cli``; the machine's load
average is recorded with the numbers (the timings are wall times).

Run:  python benchmarks/bench_cli.py [--repeats N] [--out FILE] [--update]
      (writes FILE, default a file in the temporary directory; --update writes
      benchmarks/results/cli.json instead)
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path

ROOT = Path(__file__).resolve().parents[1]
RESULTS = ROOT / "benchmarks" / "results" / "cli.json"
DEFAULT_OUT = Path(tempfile.gettempdir()) / "dfhunt-bench-cli.json"
REPEATS = 7
#: "Well under half a second" for help and argument errors (s).
BUDGET_S = 0.5


def dfhunt_command() -> list:
    script = Path(sys.executable).parent / "dfhunt"
    return [str(script)] if script.exists() else [sys.executable, "-m", "dfhunt.cli"]


def cases() -> dict:
    py, cli = [sys.executable], dfhunt_command()
    return {
        "python -c pass": (py + ["-c", "pass"], 0),
        "python -c 'import numpy'": (py + ["-c", "import numpy"], 0),
        "dfhunt --help": (cli + ["--help"], 0),
        "dfhunt curve --help": (cli + ["curve", "--help"], 0),
        "dfhunt curve --conicity-df kb (usage error)": (cli + ["curve", "--conicity-df", "kb"], 2),
        "dfhunt curve --amplitudes x:y (malformed value)": (cli + ["curve", "--amplitudes", "x:y"], 2),
    }


def wall_times(argv: list, status: int, repeats: int) -> list:
    """Wall time (s) of each of ``repeats`` runs of ``argv``; each must exit with ``status``."""
    times = []
    for _ in range(repeats):
        t = time.perf_counter()
        proc = subprocess.run(argv, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE)
        times.append(time.perf_counter() - t)
        if proc.returncode != status:
            raise SystemExit(f"bench_cli: {' '.join(argv)} exited {proc.returncode}, expected {status}: "
                             f"{proc.stderr.decode(errors='replace').strip()}")
    return times


def main(argv=None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--repeats", type=int, default=REPEATS, help=f"runs per case (default {REPEATS})")
    parser.add_argument("--out", type=Path, default=None, help=f"JSON file to write (default {DEFAULT_OUT})")
    parser.add_argument("--update", action="store_true", help=f"write {RESULTS.relative_to(ROOT)}")
    args = parser.parse_args(argv)
    if args.repeats < 1:
        parser.error("--repeats must be >= 1")
    if args.update and args.out:
        parser.error("give --out or --update, not both")
    out = RESULTS if args.update else (args.out or DEFAULT_OUT)

    load_before = os.getloadavg()[0]
    timed = {name: wall_times(cmd, status, args.repeats) for name, (cmd, status) in cases().items()}
    numpy_best = min(timed["python -c 'import numpy'"])
    results = {
        "python": sys.version.split()[0],
        "machine": platform.machine(),
        "cpus": os.cpu_count(),
        "load_average_1min": {"before": load_before, "after": os.getloadavg()[0]},
        "repeats": args.repeats,
        "budget_s": BUDGET_S,
        "dfhunt": " ".join(dfhunt_command()),
        "cases": {
            name: {
                "best_s": min(t),
                "median_s": statistics.median(t),
                "best_over_import_numpy": min(t) / numpy_best,
            }
            for name, t in timed.items()
        },
    }
    results["dfhunt_within_budget"] = all(
        v["median_s"] < BUDGET_S for k, v in results["cases"].items() if k.startswith("dfhunt"))
    out.parent.mkdir(parents=True, exist_ok=True)
    out.write_text(json.dumps(results, indent=2) + "\n")
    width = max(map(len, results["cases"]))
    for name, v in results["cases"].items():
        print(f"{name:<{width}}  best {v['best_s'] * 1e3:7.1f} ms  median {v['median_s'] * 1e3:7.1f} ms  "
              f"({v['best_over_import_numpy']:.2f} x import numpy)")
    if not results["dfhunt_within_budget"]:
        print(f"bench_cli: a dfhunt case took over {BUDGET_S} s (median); see the load average in {out}")
    print(f"wrote {out}", file=sys.stderr)
    return 0


if __name__ == "__main__":
    sys.exit(main())

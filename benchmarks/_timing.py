"""Timing and output shared by the benchmark scripts (run them as ``python benchmarks/bench_*.py``).

Where results go (every script, :func:`parse_args` and :func:`write_results`):

* by default into a new temporary directory — running a benchmark never changes a tracked file;
* ``--out PATH``: that file (an existing one is refused unless ``--force``; checked before the
  benchmark runs);
* ``--update``: the recorded ``benchmarks/results/<name>.json``, the only way it changes.

The path written is printed last.
"""

from __future__ import annotations

import argparse
import json
import os
import sys
import tempfile
import time
from pathlib import Path

import numpy as np

from dfhunt.results import write_text_safely

#: Directory of the recorded results (tracked; rewritten only with ``--update``).
RESULTS_DIR = Path(__file__).resolve().parent / "results"


def best_time(fn, repeats: int):
    """Best wall time of ``repeats`` runs of ``fn()`` (s), and the last result."""
    best, out = np.inf, None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out


class _Parser(argparse.ArgumentParser):
    """Errors as one line on stderr and exit status 2, like the dfhunt CLI."""

    def error(self, message):
        print(f"{self.prog}: error: {message}", file=sys.stderr)
        raise SystemExit(2)


def output_parser(name: str, description: str | None = None) -> argparse.ArgumentParser:
    """Argument parser with the output options (``--out``, ``--force``, ``--update``).

    ``name`` is the results file's stem (``benchmarks/results/<name>.json``); scripts add
    their own options to the parser before :func:`parse_args`.
    """
    p = _Parser(description=description, formatter_class=argparse.RawDescriptionHelpFormatter)
    where = p.add_mutually_exclusive_group()
    where.add_argument("--out", type=Path, metavar="PATH",
                       help="write the JSON results to PATH (default: a new temporary directory)")
    where.add_argument("--update", action="store_true",
                       help=f"rewrite the recorded benchmarks/results/{name}.json")
    p.add_argument("--force", action="store_true", help="with --out: replace an existing file")
    p.set_defaults(results_name=name)
    return p


def parse_args(parser: argparse.ArgumentParser, argv=None) -> argparse.Namespace:
    """Parse and check the output options before any benchmark runs.

    A bad combination or an existing ``--out`` file without ``--force`` exits with
    status 2 and one line on stderr.
    """
    args = parser.parse_args(argv)
    problem = None
    if args.force and args.out is None:
        problem = "--force only applies with --out PATH"
    elif args.out is not None and args.out.is_dir():
        problem = f"--out {args.out} is a directory; give a file path"
    elif args.out is not None and args.out.exists() and not args.force:
        problem = f"{args.out} exists; refusing to overwrite it (add --force, or choose another --out)"
    if problem:
        parser.error(problem)
    return args


def write_results(args: argparse.Namespace, text: str) -> Path:
    """Write the results ``text`` where the options say (see the module docstring); print the path."""
    name = args.results_name
    if args.update:
        path, overwrite = RESULTS_DIR / f"{name}.json", True
    elif args.out is not None:
        path, overwrite = args.out, args.force
    else:
        path = Path(tempfile.mkdtemp(prefix=f"dfhunt-bench-{name}-")) / f"{name}.json"
        overwrite = False
    path.parent.mkdir(parents=True, exist_ok=True)
    write_text_safely(path, text, overwrite=overwrite)
    note = "" if args.update else f" (recorded benchmarks/results/{name}.json unchanged; --update rewrites it)"
    print(f"wrote {path}{note}")
    return path


def print_and_write(args: argparse.Namespace, out: dict) -> Path:
    """Record the load average at the end in ``out``, print it as JSON and :func:`write_results` it."""
    out["load_average_at_end"] = os.getloadavg()[0]
    text = json.dumps(out, indent=2)
    print(text)
    return write_results(args, text + "\n")

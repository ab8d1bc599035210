"""Timing shared by the benchmark scripts (run them as ``python benchmarks/bench_*.py``)."""

import time

import numpy as np


def best_time(fn, repeats: int):
    """Best wall time of ``repeats`` runs of ``fn()`` (s), and the last result."""
    best, out = np.inf, None
    for _ in range(repeats):
        t = time.perf_counter()
        out = fn()
        best = min(best, time.perf_counter() - t)
    return best, out

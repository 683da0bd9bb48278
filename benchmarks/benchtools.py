"""Timing helpers shared by the benchmark scripts of this folder (run as ``python benchmarks/bench_x.py``,
which puts this folder on ``sys.path``)."""

from __future__ import annotations

import statistics
import time

__all__ = ["median_run", "median_time"]


def median_run(function, repeat: int):
    """Median wall time of ``repeat`` calls of ``function()`` [s], and the last call's result."""
    times, out = [], None
    for _ in range(repeat):
        t0 = time.perf_counter()
        out = function()
        times.append(time.perf_counter() - t0)
    return statistics.median(times), out


def median_time(function, repeat: int) -> float:
    """Median wall time of ``repeat`` calls of ``function()``. [s]"""
    return median_run(function, repeat)[0]

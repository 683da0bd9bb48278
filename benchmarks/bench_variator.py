"""Benchmarks of the variator core (issue: variator physics core). Prints each figure.

1. Contact evaluations per second of the elliptical traction kernel at the default
   quadrature over a batch of 10,000 operating points (compiled and numpy kernels), and
   scipy.integrate.dblquad on a few of the same points in the same run, for the ratio.
2. Wall time of the optimal-efficiency curves of the three variators at 31 ratios each
   (first call, which loads the compiled kernel from numba's cache, and warm).

Run:  python benchmarks/bench_variator.py [--dblquad-points 3]
"""

from __future__ import annotations

import argparse
import os
import time
import warnings

import numpy as np

from toroidal.contact.quadrature import DEFAULT_DISC_ORDER, disc_quadrature
from toroidal.contact.reference import dblquad_ellipse_integrals
from toroidal.contact.traction import ellipse_integrals
from toroidal.rheology.fluids import TABLE1_FLUID
from toroidal.variator.curves import optimal_efficiency
from toroidal.variator.presets import VARIATORS


def _batch(n, seed=0):
    rng = np.random.default_rng(seed)
    return (
        rng.uniform(0.9e-3, 1.8e-3, n), rng.uniform(1.7e-3, 3.6e-3, n), rng.uniform(2.2e9, 3.3e9, n),
        rng.uniform(0.22e-6, 0.34e-6, n), -rng.uniform(0.0, 0.05, n) * 11.0, rng.uniform(-200.0, 200.0, n),
    )


def best_of(fn, repeat):
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        fn()
        times.append(time.perf_counter() - t)
    return min(times)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dblquad-points", type=int, default=3)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    q = disc_quadrature()
    print(f"machine: {os.cpu_count()} cores; default quadrature {DEFAULT_DISC_ORDER} = {q.size} nodes per contact")

    n = 10_000
    batch = _batch(n)
    t0 = time.perf_counter()
    ellipse_integrals(*(x[:4] for x in batch), TABLE1_FLUID, backend="numba")
    print(f"compiled kernel first call (load from numba cache or compile): {time.perf_counter() - t0:.2f} s")
    rates = {}
    for backend in ("numba", "numpy"):
        dt = best_of(lambda backend=backend: ellipse_integrals(*batch, TABLE1_FLUID, backend=backend), args.repeat)
        rates[backend] = n / dt
        print(f"traction kernel [{backend}]: {n / dt:,.0f} contact evaluations/s "
              f"({n * q.size / dt / 1e6:,.0f} M quadrature-node evaluations/s), batch of {n}")
    m = args.dblquad_points
    t = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i in range(m):
            dblquad_ellipse_integrals(*(x[i] for x in batch), TABLE1_FLUID, epsrel=1e-6)
    dt = time.perf_counter() - t
    rate_dbl = m / dt
    print(f"scipy dblquad (4 integrals per contact, epsrel 1e-6): {rate_dbl:.3f} contact evaluations/s on {m} points")
    print(f"ratio compiled / dblquad: {rates['numba'] / rate_dbl:,.0f}x; numpy / dblquad: {rates['numpy'] / rate_dbl:,.0f}x; "
          f"compiled / numpy: {rates['numba'] / rates['numpy']:.2f}x")
    print("target: >= 1,000,000 contact evaluations/s -> "
          + ("met" if rates["numba"] >= 1e6 else f"NOT met ({rates['numba'] / 1e6:.2f} M/s at {q.size} nodes per contact)"))

    ratios = np.linspace(0.5, 2.0, 31)
    for label in ("first", "warm"):
        t = time.perf_counter()
        for v in VARIATORS.values():
            optimal_efficiency(v, ratios)
        print(f"optimal-efficiency curves, 3 variators x 31 ratios ({label} call): {time.perf_counter() - t:.3f} s (target < 1 s)")
    dt = best_of(lambda: [optimal_efficiency(v, ratios) for v in VARIATORS.values()], max(1, args.repeat // 2))
    print(f"optimal-efficiency curves, best of {max(1, args.repeat // 2)}: {dt:.3f} s")


if __name__ == "__main__":
    main()

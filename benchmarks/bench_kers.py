"""Timings of the KERS side; prints each figure (no assertions).

    python benchmarks/bench_kers.py

1. one FTP-75 KERS simulation (1874 steps per period, periodic steady state) at a given final
   multiplier ratio, per step-kernel backend; also one bare period and the set-up cost;
2. the final-multiplier optimisation for 3 variators x 2 cycles, efficiency curves cached;
   the first call of a process also pays for loading the compiled kernel (reported apart).
"""

from __future__ import annotations

import time

from benchtools import median_time

from toroidal.cycles import get_cycle
from toroidal.driveline import CITY_CAR, KersUnit, variator_efficiency
from toroidal.kers import KersProblem
from toroidal.kers.final_multiplier import optimise_final_multiplier
from toroidal.kers.stepper import numba_available


def main() -> None:
    t0 = time.perf_counter()
    ftp75, mixed = get_cycle("ftp75"), get_cycle("ftp_mixed")
    print(
        f"load 2 shipped cycles (first use):            {1e3 * (time.perf_counter() - t0):9.2f} ms"
    )

    t0 = time.perf_counter()
    curves = {name: variator_efficiency(name) for name in ("dftv", "shtv", "sftv")}
    print(
        f"optimal-efficiency curves, 3 variators x 2:   {time.perf_counter() - t0:9.2f} s   (once per process, cached)"
    )

    kers = KersUnit(curves["dftv"])
    backends = ["python"] + (["numba"] if numba_available() else [])
    cold = {}
    for backend in backends:
        t0 = time.perf_counter()
        problem = KersProblem(CITY_CAR, kers, ftp75, backend=backend)
        problem.run(21.0)
        cold[backend] = time.perf_counter() - t0
        result = problem.run(21.0)
        repeat = 20 if backend == "python" else 500
        run = median_time(lambda p=problem: p.run(21.0), repeat)
        boost_only = median_time(lambda p=problem: p.kers_boost(21.0), repeat)
        one_period = median_time(
            lambda p=problem: p._period(kers.flywheel.min_energy, 21.0, p._outputs()), repeat
        )
        setup = median_time(
            lambda b=backend: KersProblem(CITY_CAR, kers, ftp75, backend=b), repeat
        )
        print(
            f"[{backend:6s}] FTP-75 simulation, tau_FM = 21 ({result.periods} periods, full result): {1e3 * run:8.3f} ms"
        )
        print(
            f"[{backend:6s}]   boost only (no result object):                     {1e3 * boost_only:8.3f} ms"
        )
        print(
            f"[{backend:6s}]   one period of 1874 steps:                           {1e3 * one_period:8.3f} ms"
            f"  ({1e9 * one_period / 1874:.0f} ns/step)"
        )
        print(
            f"[{backend:6s}]   set-up (vectorised road load, kernel inputs):       {1e3 * setup:8.3f} ms"
        )
        print(
            f"[{backend:6s}]   first call in this process:                         {1e3 * cold[backend]:8.3f} ms"
        )

    def optimise_all():
        out = {}
        for cycle in (ftp75, mixed):
            for name, curve in curves.items():
                out[cycle.name, name] = optimise_final_multiplier(
                    KersProblem(CITY_CAR, KersUnit(curve), cycle)
                )
        return out

    t0 = time.perf_counter()
    optima = optimise_all()
    first = time.perf_counter() - t0
    warm = median_time(optimise_all, 5)
    n_eval = sum(o.n_evaluations for o in optima.values())
    print(
        f"final-multiplier optimisation, 3 variators x 2 cycles ({n_eval} periodic simulations): "
        f"{1e3 * warm:8.1f} ms  (first in process: {1e3 * first:.1f} ms)"
    )
    for (cycle, name), o in optima.items():
        r = o.result
        print(
            f"    {cycle:9s} {name}: tau_FM = {o.ratio:6.2f}  boost = {100 * r.kers_boost:6.2f} %  "
            f"round trip = {100 * r.round_trip_efficiency:6.2f} %  audit = {r.energy_audit_relative_error:.1e}"
        )


if __name__ == "__main__":
    main()

"""Study throughput in-process and on LocalClusters of 1 and 2 workers; prints figures, no assertions.

    python benchmarks/bench_studies.py [--repeat 3]

The study: 10 DFTV cone angles x 20 flywheel inertias = 200 KERS cases on FTP-75, the
optimal-efficiency curves at 31 ratio nodes (10 pairs of curves; the other 190 cases reuse
them), final-multiplier optimisation per case. Every run starts with empty variator caches
(in this process and on the workers) and writes its records to a fresh directory, so each
run does the full work, persistence included. Cluster start-up (and the workers' loading of
the compiled kernels) is timed apart, not in the throughput. The machine is shared: the
median of ``--repeat`` runs is reported.
"""

from __future__ import annotations

import argparse
import statistics
import tempfile
import time

from toroidal.studies import run_study, study_client, study_from_dict
from toroidal.studies.engine import warm_up
from toroidal.studies.metrics import clear_caches

DOC = {
    "study": {"name": "bench", "cycles": ["ftp75"], "metrics": ["optimal_efficiency", "kers"]},
    "variator": {"base": "dftv"},
    "parameter": [
        {"path": "variator.cone_angle_deg", "range": {"start": 38.0, "stop": 47.0, "num": 10}},
        {"path": "flywheel.inertia_kg_m2", "range": {"start": 0.03, "stop": 0.09, "num": 20}},
    ],
}


def _runs(study, repeat, client=None):
    times = []
    for _ in range(repeat):
        clear_caches()
        if client is not None:
            client.run(clear_caches)
        with tempfile.TemporaryDirectory() as d:
            t0 = time.perf_counter()
            run = run_study(study, d, client=client)
            times.append(time.perf_counter() - t0)
        assert (run.table.status == "ok").all()
    return times, run


def main() -> None:
    parser = argparse.ArgumentParser()
    parser.add_argument("--repeat", type=int, default=3)
    args = parser.parse_args()
    import numba

    study = study_from_dict(DOC)
    n = 200
    warm_up()
    results = {}
    default_threads = numba.get_num_threads()
    numba.set_num_threads(1)
    results["in-process, numba 1 thread"] = _runs(study, args.repeat)
    numba.set_num_threads(default_threads)
    results[f"in-process, numba {default_threads} threads"] = _runs(study, args.repeat)
    numba.set_num_threads(default_threads)
    for workers in (1, 2):
        t0 = time.perf_counter()
        with study_client(workers=workers) as client:
            print(f"LocalCluster({workers}) start + warm-up: {time.perf_counter() - t0:6.2f} s")
            times, run = _runs(study, args.repeat, client)
            results[f"LocalCluster {workers} worker{'s' if workers > 1 else ''}"] = (times, run)
            print(f"  tasks per run: {run.tasks}")
    print(f"\n{n} KERS cases (10 variators x 20 flywheels), median of {args.repeat} runs")
    med = {}
    for name, (times, run) in results.items():
        med[name] = statistics.median(times)
        print(f"  {name:32s} {med[name]:7.2f} s  {n / med[name]:7.1f} cases/s   runs: " + ", ".join(f"{t:.2f}" for t in times))
    inproc1 = med["in-process, numba 1 thread"]
    one, two = med["LocalCluster 1 worker"], med["LocalCluster 2 workers"]
    print(f"\n  speed-up 2 workers / 1 worker:          {one / two:5.2f} x   (target >= 1.6)")
    print(f"  Dask overhead, 1 worker vs in-process (1 thread): {100 * (one - inproc1) / inproc1:+5.1f} %   (target < 5 %)")


if __name__ == "__main__":
    main()

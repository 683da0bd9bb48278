"""Wall time of ``toroidal paper``, cold (a fresh process each time); prints the figures, no assertions.

    python benchmarks/bench_paper.py [--repeat N] [--quick]

Each run is ``python -m toroidal.cli.main paper --quiet --out <tmp>`` in a new interpreter, so it
includes the imports, the loading of the cached numba kernels and the writing of every file.
Target on 2 cores: under 20 s for the full run, at most 60 s. The stage timings (computation
only) come from the run's ``results.json``.
"""

from __future__ import annotations

import argparse
import json
import os
import statistics
import subprocess
import sys
import tempfile
import time
from pathlib import Path


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeat", type=int, default=3)
    parser.add_argument("--quick", action="store_true")
    args = parser.parse_args()
    times, stages = [], None
    with tempfile.TemporaryDirectory() as tmp:
        for i in range(args.repeat):
            out = Path(tmp) / f"run{i}"
            cmd = [sys.executable, "-m", "toroidal.cli.main", "paper", "--quiet", "--out", str(out)]
            if args.quick:
                cmd.append("--quick")
            t0 = time.perf_counter()
            subprocess.run(cmd, check=True)
            times.append(time.perf_counter() - t0)
            stages = json.loads((out / "results.json").read_text())["timings_s"]
    mode = "quick" if args.quick else "full"
    print(f"toroidal paper ({mode}), cold, {os.cpu_count()} CPUs, {args.repeat} runs:")
    print(f"  wall time  median {statistics.median(times):6.2f} s   min {min(times):6.2f} s   max {max(times):6.2f} s")
    print("  computation stages of the last run (s): " + ", ".join(f"{k} {v:.2f}" for k, v in stages.items()))


if __name__ == "__main__":
    main()

"""Benchmarks of the variator core (issue 12: speed that holds on a busy machine). Prints each figure.

1. The elliptical traction kernel at the default rule (spin-pole adapted, docs/quadrature.md)
   over a batch of 10,000 contact states: the compiled kernel of prepared contacts (serial, the
   default; and with numba's threads, the opt-in), its numpy twin, a bare arithmetic loop over
   the centred 48 x 32 nodes (the floor: the same velocity, square root and accumulations
   without the rheology), the previous default (centred 48 x 32, fixed split), the one before
   (48 x 48 split at the spin pole, fields at every state) and scipy dblquad, all in this run.
2. Fig. 6 (optimal-efficiency curves, 3 variators x 31 ratios): quiet, then with one and two
   competing CPU-bound processes (a busy loop started here), serial kernel (default) and
   parallel opt-in. Medians of repeats, interleaved so that drifts of the machine's load hit
   every variant alike.
3. ``toroidal optimal-efficiency`` for one variator at 31 ratios: a cold process (imports, the
   numba cache) against the same computation warm in this process.

The machine may be shared with other work: every figure is a median and the loaded/quiet
ratios are measured within seconds of each other.

Run:  python benchmarks/bench_variator.py [--repeat 7] [--dblquad-points 2]
"""

from __future__ import annotations

import argparse
import multiprocessing as mp
import os
import subprocess
import sys
import tempfile
import time
import warnings

import numpy as np
from benchtools import median_time
from numba import njit

from toroidal.contact import traction
from toroidal.contact.quadrature import DEFAULT_DISC_ORDER, disc_quadrature
from toroidal.contact.reference import dblquad_ellipse_integrals
from toroidal.contact.traction import ellipse_integrals, prepare_ellipse, set_parallel_kernel
from toroidal.rheology.fluids import TABLE1_FLUID
from toroidal.variator.curves import optimal_efficiency
from toroidal.variator.presets import VARIATORS

RATIOS = np.linspace(0.5, 2.0, 31)


def _batch(n, seed=0):
    rng = np.random.default_rng(seed)
    return (
        rng.uniform(0.9e-3, 1.8e-3, n), rng.uniform(1.7e-3, 3.6e-3, n), rng.uniform(2.2e9, 3.3e9, n),
        rng.uniform(0.22e-6, 0.34e-6, n), -rng.uniform(0.0, 0.05, n) * 11.0, rng.uniform(-200.0, 200.0, n),
    )


@njit(cache=True, fastmath=True)
def _bare_loop(a, b, s0, w, rho, cphi, sphi, wr):  # pragma: no cover - compiled
    """The kernel's loop without the rheology: velocity, |dv|, one division, accumulations."""
    total = 0.0
    for i in range(a.shape[0]):
        acc = 0.0
        for m in range(cphi.shape[0]):
            ac = a[i] * cphi[m]
            bs = b[i] * sphi[m]
            for j in range(rho.shape[0]):
                vx = s0[i] - w[i] * bs * rho[j]
                vy = w[i] * ac * rho[j]
                sp = np.sqrt(vx * vx + vy * vy)
                acc += (vx + vy) / max(sp, 1e-300) * wr[j]
        total += acc
    return total


def _spin(stop):  # the competing CPU-bound process
    x = 0
    while not stop.is_set():
        for _ in range(100_000):
            x += 1


def adapted_nodes(q, batch):
    """Mean number of nodes the adapted rule evaluates per contact state of ``batch`` (both
    rules inside a blending band), and the shares of states by their first rule."""
    pr = q.pole
    with np.errstate(divide="ignore"):
        pole = np.abs(batch[4] / (batch[5] * batch[1]))
    inner = (q.n_angular // 2) * (q.n_radial // 2) + pr.ray_cos.size * pr.inner_t.size
    edge = pr.grid_rho.shape[1] * pr.edge_cos.size
    far = q.n_radial * pr.far_cos.size
    rule_a, rule_b, lam = pr.blend(pole)
    k = pr.split_grid.size

    def nodes(rule):
        return np.where(rule < 0, inner, np.where(rule < k, edge, far))

    counts = nodes(rule_a) + np.where(lam > 0.0, nodes(rule_b), 0)
    return float(counts.mean()), {"inner": float(np.mean(rule_a < 0)), "edge": float(np.mean((rule_a >= 0) & (rule_a < k))),
                                  "blended": float(np.mean(lam > 0.0))}


def _serial_rate(conn, repeat):  # one process of the 2-process measurement (spawned)
    q = disc_quadrature(*DEFAULT_DISC_ORDER)
    batch = _batch(10_000, seed=1)
    prepared = prepare_ellipse(*batch[:4], TABLE1_FLUID, q, backend="numba")
    prepared.integrals(batch[4], batch[5])  # load from the numba cache
    conn.send("ready")
    conn.recv()  # start together
    conn.send(batch[0].size / median_time(lambda: prepared.integrals(batch[4], batch[5]), repeat))


def two_process_rate(repeat):
    """Contact evaluations/s of two single-threaded processes at once (the default threading:
    parallelism by processes or Dask workers of one thread each), summed."""
    ctx = mp.get_context("spawn")
    pipes = [ctx.Pipe() for _ in range(2)]
    procs = [ctx.Process(target=_serial_rate, args=(child, repeat)) for _, child in pipes]
    for p in procs:
        p.start()
    for parent, _ in pipes:
        parent.recv()
    for parent, _ in pipes:
        parent.send("go")
    rates = [parent.recv() for parent, _ in pipes]
    for p in procs:
        p.join()
    return rates


def kernel_section(args):
    q = disc_quadrature(*DEFAULT_DISC_ORDER)
    n = 10_000
    batch = _batch(n)
    nodes, share = adapted_nodes(q, batch)
    prepared = prepare_ellipse(*batch[:4], TABLE1_FLUID, q, backend="numba")
    prepared_np = prepare_ellipse(*batch[:4], TABLE1_FLUID, q, backend="numpy")
    prev = disc_quadrature(*DEFAULT_DISC_ORDER[:4])  # the previous default: centred 48 x 32
    prev_half = prev.size // 2
    prepared_prev = prepare_ellipse(*batch[:4], TABLE1_FLUID, prev, backend="numba")
    t0 = time.perf_counter()
    prepared.integrals(batch[4][:10], batch[5][:10], np.arange(10))
    print(f"compiled kernel first call (load from numba cache or compile): {time.perf_counter() - t0:.2f} s")
    t0 = time.perf_counter()
    prepare_ellipse(*batch[:4], TABLE1_FLUID, q, backend="numba")
    t_prep = time.perf_counter() - t0
    t0 = time.perf_counter()
    prepare_ellipse(*batch[:4], TABLE1_FLUID, prev, backend="numba")
    t_prep_prev = time.perf_counter() - t0
    _, rho, wr = prev.fixed_radial_rule()
    sel = prev.cos_angle > 0
    cphi, sphi = np.ascontiguousarray(prev.cos_angle[sel]), np.ascontiguousarray(prev.sin_angle[sel])
    _bare_loop(batch[0][:10], batch[1][:10], batch[4][:10], batch[5][:10], rho, cphi, sphi, wr)
    prepared_prev.integrals(batch[4][:10], batch[5][:10], np.arange(10))
    old = disc_quadrature(48, 48, None)
    ellipse_integrals(*(x[:10] for x in batch), TABLE1_FLUID, old, backend="numba")
    parallel_before = set_parallel_kernel(True)
    prepared.integrals(batch[4], batch[5])  # compile/load the parallel variant
    set_parallel_kernel(parallel_before)

    def parallel():
        before = set_parallel_kernel(True)
        prepared.integrals(batch[4], batch[5])
        set_parallel_kernel(before)

    timings = {
        "compiled, serial (default)": (lambda: prepared.integrals(batch[4], batch[5]), nodes),
        "compiled, numba threads (opt-in)": (parallel, nodes),
        "numpy twin": (lambda: prepared_np.integrals(batch[4], batch[5]), 2 * nodes),
        "bare arithmetic loop (48 x 32 nodes)": (lambda: _bare_loop(batch[0], batch[1], batch[4], batch[5], rho, cphi, sphi, wr),
                                                 prev_half),
        "previous default 48 x 32 centred (compiled, serial)": (lambda: prepared_prev.integrals(batch[4], batch[5]), prev_half),
        "48 x 48 split at the pole (compiled, serial)":
            (lambda: ellipse_integrals(*batch, TABLE1_FLUID, old, backend="numba"), old.size // 2),
    }
    rates = {}
    print(f"default rule {DEFAULT_DISC_ORDER}: {nodes:.0f} nodes evaluated per state on average "
          f"({share['inner']:.0%} pole inside, {share['edge']:.0%} near the edge, the rest outside; {share['blended']:.0%} in a blending band)")
    for label, (fn, nn) in timings.items():
        dt = median_time(fn, args.repeat)
        rates[label] = n / dt
        print(f"  {label:58s} {n / dt / 1e6:6.3f} M contacts/s  {dt / (n * nn) * 1e9:5.2f} ns/node")
    base = rates["compiled, serial (default)"]
    m = args.dblquad_points
    t = time.perf_counter()
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        for i in range(m):
            dblquad_ellipse_integrals(*(x[i] for x in batch), TABLE1_FLUID, epsrel=1e-6)
    rate_dbl = m / (time.perf_counter() - t)
    ns_node = 1e9 / (base * nodes)
    ns_bare = 1e9 / (rates["bare arithmetic loop (48 x 32 nodes)"] * prev_half)
    print(f"ratios (same run): compiled/numpy {base / rates['numpy twin']:.1f}x; "
          f"ns per node compiled/bare loop {ns_node / ns_bare:.2f}x; "
          f"compiled/previous default 48 x 32 {base / rates['previous default 48 x 32 centred (compiled, serial)']:.2f}x; "
          f"compiled/48 x 48 pole split {base / rates['48 x 48 split at the pole (compiled, serial)']:.1f}x; "
          f"compiled/dblquad {base / rate_dbl:,.0f}x; threads/serial {rates['compiled, numba threads (opt-in)'] / base:.2f}x")
    pair = two_process_rate(args.repeat)
    print(f"two serial processes at once (one thread each, the default): {pair[0] / 1e6:.3f} + {pair[1] / 1e6:.3f} = "
          f"{sum(pair) / 1e6:.3f} M contacts/s on 2 cores ({sum(pair) / base:.2f}x one process)")
    print(f"prepare_ellipse per geometry: {t_prep / n * 1e6:.1f} us (previous default {t_prep_prev / n * 1e6:.1f} us)")
    best = max(sum(pair), rates["compiled, numba threads (opt-in)"])
    print(f"target >= 1 M contact evaluations/s on 2 cores: one core {base / 1e6:.2f} M/s, 2 cores {best / 1e6:.2f} M/s "
          f"(two processes {sum(pair) / 1e6:.2f}, threads {rates['compiled, numba threads (opt-in)'] / 1e6:.2f}) -> "
          f"{'met' if best >= 1e6 else 'NOT met'}")


def fig6(parallel):
    before = set_parallel_kernel(parallel)
    threshold = traction.PARALLEL_MIN_BATCH
    if parallel:  # the opt-in as the previous default ran it: threads on every batch
        traction.PARALLEL_MIN_BATCH = 0
    try:
        for v in VARIATORS.values():
            optimal_efficiency(v, RATIOS)
    finally:
        traction.PARALLEL_MIN_BATCH = threshold
        set_parallel_kernel(before)


def load_section(args):
    fig6(False)
    fig6(True)
    variants = {"serial kernel (default)": False, "numba threads on every batch": True}
    results = {}
    for load in (0, 1, 2, 0):
        stop = mp.Event()
        procs = [mp.Process(target=_spin, args=(stop,), daemon=True) for _ in range(load)]
        for p in procs:
            p.start()
        time.sleep(0.3)
        try:
            for label, par in variants.items():
                results.setdefault((label, load), []).append(median_time(lambda par=par: fig6(par), args.repeat))
        finally:
            stop.set()
            for p in procs:
                p.join()
    print(f"Fig. 6 curves, 3 variators x {RATIOS.size} ratios, median of {args.repeat} (quiet measured before and after):")
    for label in variants:
        quiet = float(np.median(results[label, 0]))
        ratios = "  ".join(f"{k} busy {np.median(results[label, k]) / quiet:4.2f}x" for k in (1, 2))
        print(f"  {label:30s} quiet {quiet:6.3f} s  {ratios}  (target <= 2.5x with 1 busy; fair share 2x)")


def cli_section(args):
    ratios = ",".join(f"{r:g}" for r in RATIOS)
    cmd = [sys.executable, "-m", "toroidal.cli.main", "optimal-efficiency", "--variator", "dftv", "--ratios", ratios]
    env = dict(os.environ)
    colds = []
    for _ in range(max(3, args.repeat // 2)):
        env["TOROIDAL_CACHE_DIR"] = tempfile.mkdtemp(prefix="bench-cache-")  # nothing cached on disk
        t = time.perf_counter()
        subprocess.run(cmd, env=env, check=True, capture_output=True)
        colds.append(time.perf_counter() - t)
    optimal_efficiency(VARIATORS["dftv"], RATIOS)
    warm = median_time(lambda: optimal_efficiency(VARIATORS["dftv"], RATIOS), args.repeat)
    cold = float(np.median(colds))
    print(f"toroidal optimal-efficiency --variator dftv, {RATIOS.size} ratios: cold process {cold:.2f} s (median of "
          f"{len(colds)}; target < 1.5 s), warm in-process {warm:.3f} s, cold/warm {cold / warm:.0f}x")


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--dblquad-points", type=int, default=2)
    parser.add_argument("--repeat", type=int, default=7)
    args = parser.parse_args()
    print(f"machine: {os.cpu_count()} cores, load average {os.getloadavg()[0]:.1f} at the start")
    kernel_section(args)
    load_section(args)
    cli_section(args)
    print(f"load average at the end: {os.getloadavg()[0]:.1f}")


if __name__ == "__main__":
    main()

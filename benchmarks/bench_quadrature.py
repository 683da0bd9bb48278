"""The quadrature study of docs/quadrature.md: accuracy and cost of candidate contact rules.

For each rule, against the converged reference of the covering set
(``tests/reference_data/covering_set_ref.csv``, 168 operating points, 336 contact states;
``tests/generators/make_reference.py`` regenerates it): the largest error of F_x, M_n and
the dissipation over their capacity scales, of the efficiency nu and of t_out at the
reference's t_in, and the speed of the compiled serial kernel on 10,000 contact states
(median of repeats, in this run) and its ratio to the previous default (centred 48 x 32,
fixed split) measured alongside. Ends with the fastest rule that meets |d nu| <= 1e-4 and,
separately, the one that also meets F and M_n <= 1e-4 of their capacities. The spin-pole
adapted rule (the default, ``"pole"``) is evaluated with its default parameters
(``toroidal.contact.quadrature.POLE_RULE``); the prototypes of its parts are in docs/quadrature.md.

Run:  python benchmarks/bench_quadrature.py [--repeat 5]
"""

from __future__ import annotations

import argparse
import os
import sys
import time
from pathlib import Path

import numpy as np

ROOT = Path(__file__).resolve().parents[1]
sys.path.insert(0, str(ROOT / "tests" / "generators"))

from quadrature_study import contact_errors, load_covering_set, operating_point_errors

from toroidal.contact.quadrature import DEFAULT_DISC_ORDER, disc_quadrature
from toroidal.contact.traction import ellipse_integrals, prepare_ellipse
from toroidal.rheology.fluids import TABLE1_FLUID

#: (radial, angular over the circle, split radius or None = at the spin pole, angular rule[, "pole"])
CANDIDATES = [
    (48, 32, 0.8, "uniform", "pole"),
    (32, 24, 0.8, "uniform"),
    (32, 24, 0.8, "gauss"),
    (48, 24, 0.7, "uniform"),
    (40, 32, 0.8, "uniform"),
    (48, 28, 0.8, "uniform"),
    (48, 32, 0.8, "uniform"),
    (48, 16, 0.8, "uniform"),
    (48, 32, 0.7, "gauss"),
    (64, 32, 0.7, "gauss"),
    (48, 48, 0.8, "uniform"),
    (48, 48, None, "uniform"),
    (64, 48, None, "gauss"),
    (96, 64, None, "gauss"),
    (128, 64, None, "gauss"),
]


def speed(order, repeat):
    rng = np.random.default_rng(0)
    n = 10_000
    a, b = rng.uniform(0.9e-3, 1.8e-3, n), rng.uniform(1.7e-3, 3.6e-3, n)
    p, h = rng.uniform(2.2e9, 3.3e9, n), rng.uniform(0.22e-6, 0.34e-6, n)
    s0, w = -rng.uniform(0.0, 0.05, n) * 11.0, rng.uniform(-200.0, 200.0, n)
    q = disc_quadrature(*order)
    if q.split_radius is None:  # nodes move with the state: the fields are part of every call

        def call():
            ellipse_integrals(a, b, p, h, s0, w, TABLE1_FLUID, q, backend="numba")
    else:  # fields once per geometry, as in the creep iterations of a solve
        prepared = prepare_ellipse(a, b, p, h, TABLE1_FLUID, q, backend="numba")

        def call():
            prepared.integrals(s0, w)
    call()
    times = []
    for _ in range(repeat):
        t = time.perf_counter()
        call()
        times.append(time.perf_counter() - t)
    return n / float(np.median(times))


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    parser.add_argument("--repeat", type=int, default=5)
    args = parser.parse_args()
    rows = load_covering_set()
    print(f"covering set: {len(rows)} operating points, {2 * len(rows)} contact states; "
          f"load average {os.getloadavg()[0]:.1f} (speeds are medians on a possibly shared machine)")
    print(f"{'rule (radial, angular, split, angular rule)':52s} {'nodes':>5s} {'F/cap':>8s} {'M/cap':>8s} {'D/cap v':>8s} "
          f"{'|dnu|':>8s} {'|dt_out|':>8s} {'M/s':>6s} {'vs 48x32':>8s}")
    table = []
    previous = (48, 32, 0.8, "uniform")
    for order in CANDIDATES:
        ce = contact_errors(rows, order)
        oe = operating_point_errors(rows, order)
        rate = speed(order, args.repeat)
        rate_prev = speed(previous, args.repeat)  # alongside, so that load drifts cancel in the ratio
        q = disc_quadrature(*order)
        nodes = "adapt" if q.pole is not None else str(q.size // 2)
        row = (order, nodes, ce["force"].max(), ce["moment"].max(), ce["dissipation"].max(),
               oe["efficiency"].max(), oe["output_torque"].max(), rate, bool(oe["valid"].all()), rate / rate_prev)
        table.append(row)
        mark = " (default)" if order == DEFAULT_DISC_ORDER else ""
        print(f"{str(order) + mark:52s} {row[1]:>5s} {row[2]:8.1e} {row[3]:8.1e} {row[4]:8.1e} {row[5]:8.1e} {row[6]:8.1e} "
              f"{rate / 1e6:6.3f} {row[9]:5.2f}x" + ("" if row[8] else "  some points fail"), flush=True)
    nu_ok = [r for r in table if r[5] <= 1e-4 and r[8]]
    both = [r for r in nu_ok if r[2] <= 1e-4 and r[3] <= 1e-4]
    if nu_ok:
        r = max(nu_ok, key=lambda r: r[7])
        print(f"fastest rule with |dnu| <= 1e-4: {r[0]} ({r[7] / 1e6:.2f} M contacts/s serial, F error {r[2]:.1e} of capacity)")
    if both:
        r = max(both, key=lambda r: r[7])
        print(f"fastest rule with |dnu| <= 1e-4 and F, M <= 1e-4 of capacity: {r[0]} ({r[7] / 1e6:.3f} M contacts/s serial, "
              f"{r[9]:.2f}x the previous default)")
    else:
        print("no candidate meets F, M <= 1e-4 of capacity")


if __name__ == "__main__":
    main()

"""Generate the high-precision references of the quadrature tests (STYLE.md P11, tier 4).

Run from the repository root:  python tests/generators/make_reference.py
Writes
  tests/reference_data/traction_dblquad.csv      contact integrals by adaptive dblquad
  tests/reference_data/operating_points_ref.csv  operating points with a (256, 96) fixed rule

The contact states span the regimes of the variators: creep-dominated, spin-dominated
(spin pole inside the ellipse), mixed, a nearly circular SFTV contact, and pure creep.
The operating points cover the three variators at ratios 0.5-2 and t_in 0.03-0.085.
Takes about three minutes (dblquad is slow: ~30 s per state).
"""

from __future__ import annotations

import csv
import warnings
from pathlib import Path

import numpy as np

from toroidal.contact.reference import dblquad_ellipse_integrals
from toroidal.rheology.fluids import TABLE1_FLUID
from toroidal.variator.performance import ModelOptions, solve_operating_point
from toroidal.variator.presets import VARIATORS

OUT = Path(__file__).resolve().parents[1] / "reference_data"
W1 = 2000 * 2 * np.pi / 60

#: name, a [m], b [m], p_max [Pa], h [m], sliding speed [m/s], spin speed [rad/s]
STATES = [
    ("shtv_in_mixed", 1.2508e-3, 3.36829e-3, 2.2666e9, 0.3295e-6, -0.00419 * 11.488, -0.1789 * W1),
    ("shtv_in_spin_dominated", 1.2508e-3, 3.36829e-3, 2.2666e9, 0.3295e-6, -0.0005 * 11.488, -0.1789 * W1),
    ("shtv_in_creep_dominated", 1.2508e-3, 3.36829e-3, 2.2666e9, 0.3295e-6, -0.03 * 11.488, -0.1789 * W1),
    ("sftv_in_circularish", 1.64382e-3, 1.77182e-3, 3.27867e9, 0.231528e-6, -0.018 * 9.308, -0.9903 * W1),
    ("dftv_out_mixed", 0.925155e-3, 3.58514e-3, 2.87906e9, 0.27382e-6, 0.0031 * 11.97, -0.0981 * 274.0),
    ("dftv_pure_creep", 0.98e-3, 3.54e-3, 2.74e9, 0.286e-6, -1e-4 * 10.77, 0.0),
]

POINTS = [(v, s, t) for v in VARIATORS for s in (0.5, 0.8, 1.0, 1.25, 2.0) for t in (0.03, 0.06, 0.085)]
REFERENCE_ORDER = (256, 96)


def main() -> None:
    OUT.mkdir(exist_ok=True)
    with open(OUT / "traction_dblquad.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["name", "a_m", "b_m", "p_max_pa", "h_m", "sliding_speed_mps", "spin_speed_rad_s",
                    "force_x_n", "force_y_n", "spin_moment_nm", "dissipation_w"])
        for name, *state in STATES:
            with warnings.catch_warnings():
                warnings.simplefilter("ignore")  # dblquad's roundoff notices at the 1e-7 request
                res = dblquad_ellipse_integrals(*state, TABLE1_FLUID, epsrel=1e-8)
            w.writerow([name, *state, *res])
            print(name, res, flush=True)
    with open(OUT / "operating_points_ref.csv", "w", newline="") as fh:
        w = csv.writer(fh)
        w.writerow(["variator", "geometric_ratio", "input_torque_coefficient", "creep_in", "creep_out",
                    "output_torque_coefficient", "efficiency", "traction_in", "spin_moment_in"])
        opts = ModelOptions(disc_order=REFERENCE_ORDER)
        for v, s, t in POINTS:
            op = solve_operating_point(VARIATORS[v], s, t, options=opts)
            w.writerow([v, s, t, *(float(x) for x in (op.creep_in, op.creep_out, op.output_torque_coefficient,
                       op.efficiency, op.input_contact.traction_coefficient, op.input_contact.spin_moment_coefficient))])
    print("written to", OUT)


if __name__ == "__main__":
    main()

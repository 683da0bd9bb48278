"""Accuracy of the contact quadrature as users see it (tier 4, docs/quadrature.md).

References (``tests/generators/make_reference.py`` regenerates both):

* ``traction_dblquad.csv``: contact integrals of six states by adaptive ``scipy.integrate.dblquad``;
* ``covering_set_ref.csv``: 168 operating points (3 variators x 7 ratios 0.5-2 x input torques
  at 5-99 % of saturation) solved with the converged rule ``REFERENCE_ORDER`` (split at the
  spin pole, 256 x 128), and the input and output contact states of each.

Errors are measured on the scales users see: forces relative to the traction capacity
:math:`\\mu_{max} F_N`, moments to the moment capacity, dissipation to the capacity times the
largest sliding speed, and the efficiency nu and t_out at the reference's t_in.
"""

import csv
import sys
from pathlib import Path

import numpy as np
import pytest

from toroidal.contact.quadrature import DEFAULT_DISC_ORDER, disc_quadrature
from toroidal.contact.reference import moment_capacity, traction_capacity
from toroidal.contact.traction import ellipse_integrals
from toroidal.rheology.fluids import TABLE1_FLUID

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "generators"))
from make_reference import REFERENCE_ORDER
from quadrature_study import contact_errors, load_covering_set, operating_point_errors

REFERENCE_DIR = Path(__file__).resolve().parents[1] / "reference_data"
ROWS = load_covering_set()
KEYS = ("a_m", "b_m", "p_max_pa", "h_m", "sliding_speed_mps", "spin_speed_rad_s")

#: The issue's accuracy targets, met by the default rule on the covering set (measured
#: 5.0e-5 for nu): |delta nu| <= 1e-4; t_out in the same units (measured 1.9e-7).
NU_TOL = 1e-4
T_OUT_TOL = 1e-6
#: The issue's force target, met by the default rule on the covering set: F and M_n within
#: 1e-4 of their capacities (measured 7.1e-5 and 5.4e-5, docs/quadrature.md); the dissipation
#: (measured 2.5e-5 of capacity x largest sliding speed) to the same 1e-4.
FORCE_TOL = MOMENT_TOL = DISSIPATION_TOL = 1e-4


def _pole_distance(rows):
    """|q| = |dv0 / (omega_s b)| of the covering set's contact states (input, then output side)."""
    return np.concatenate([np.abs([r[f"{s}_sliding_speed_mps"] / (r[f"{s}_spin_speed_rad_s"] * r[f"{s}_b_m"])
                                   if r[f"{s}_spin_speed_rad_s"] else np.inf for r in rows]) for s in ("in", "out")])


def _states():
    with open(REFERENCE_DIR / "traction_dblquad.csv") as fh:
        return list(csv.DictReader(fh))


STATES = _states()


@pytest.mark.parametrize("row", STATES, ids=[r["name"] for r in STATES])
@pytest.mark.parametrize("order", [DEFAULT_DISC_ORDER, REFERENCE_ORDER], ids=["default", "reference"])
def test_contact_integrals_against_dblquad(row, order):
    args = [float(row[k]) for k in KEYS]
    res = ellipse_integrals(*args, TABLE1_FLUID, disc_quadrature(*order))
    cap = traction_capacity(*args[:3], TABLE1_FLUID)
    mcap = moment_capacity(*args[:3], TABLE1_FLUID)
    # dblquad (requested 1e-8) agrees with the reference rule to 1.1e-6 of the capacity: the
    # reference rule is checked to 5e-6, the default rule to its covering-set accuracy.
    ftol, mtol, dtol = (5e-6, 5e-6, 1e-6) if order == REFERENCE_ORDER else (FORCE_TOL, MOMENT_TOL, DISSIPATION_TOL)
    assert abs(res.force_x[0] - float(row["force_x_n"])) < ftol * cap
    assert abs(res.spin_moment[0] - float(row["spin_moment_nm"])) < mtol * mcap
    # the dissipation is a sum of positive terms: relative to itself
    assert res.dissipation[0] == pytest.approx(float(row["dissipation_w"]), rel=dtol)
    assert abs(res.force_y[0]) < 1e-12 * cap


def test_covering_set_contact_errors_at_the_default_rule():
    err = contact_errors(ROWS, DEFAULT_DISC_ORDER)
    assert err["force"].max() < FORCE_TOL
    assert err["moment"].max() < MOMENT_TOL
    assert err["dissipation"].max() < DISSIPATION_TOL
    # the covering set exercises each of the three rules (pole inside, near the edge, outside)
    pole = _pole_distance(ROWS)
    pr = disc_quadrature(*DEFAULT_DISC_ORDER).pole
    assert min(np.sum(pole < pr.max_pole), np.sum((pole >= pr.max_pole) & (pole < pr.edge_max)),
               np.sum(pole >= pr.edge_max)) > 30


def test_pole_adapted_rule_beats_the_centred_rule_where_the_pole_is_inside_or_near():
    # the same centred nodes without the adaptation: 1.4e-3 of the capacity at |q| < 1.25
    pole = _pole_distance(ROWS) < 1.25
    centred = contact_errors(ROWS, DEFAULT_DISC_ORDER[:4])["force"][pole].max()
    assert centred > 10 * contact_errors(ROWS, DEFAULT_DISC_ORDER)["force"][pole].max()


def test_covering_set_efficiency_and_output_torque_at_the_default_rule():
    err = operating_point_errors(ROWS, DEFAULT_DISC_ORDER)
    assert err["valid"].all(), "every reference point (up to 99 % of saturation) still solves"
    assert err["efficiency"].max() < NU_TOL
    assert err["output_torque"].max() < T_OUT_TOL


def test_reference_rule_is_converged():
    # the reference rule against one 2.25x finer, on the contact states where the default rule
    # errs most in force and in moment: its own error is below 2e-5 of the capacities
    # (measured 1.0e-5 force, 1.2e-5 moment), a fifth of the default rule's, so the default
    # rule's error against the true integrals stays below 1e-4 (7.1e-5 + 1.0e-5, 5.4e-5 + 1.2e-5)
    err = contact_errors(ROWS, DEFAULT_DISC_ORDER)
    n = len(ROWS)
    worst = sorted({int(i) % n for key in ("force", "moment") for i in np.argsort(err[key])[::-1][:6]})
    sub = [ROWS[i] for i in worst]
    fine = contact_errors(sub, (384, 192, None))
    assert fine["force"].max() < 2e-5
    assert fine["moment"].max() < 2e-5


def test_error_decreases_with_order():
    orders = [(24, 16, 0.8), (48, 32, 0.8), (96, 64, 0.8)]  # the centred rule alone
    errors = [contact_errors(ROWS, o)["force"].max() for o in orders]
    assert errors[0] > 2 * errors[1] > 4 * errors[2]

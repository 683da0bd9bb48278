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

from toroidal.contact.quadrature import DEFAULT_DISC_ORDER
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
#: 5.6e-5 for nu): |delta nu| <= 1e-4; t_out in the same units (measured 3.7e-7).
NU_TOL = 1e-4
T_OUT_TOL = 1e-6
#: The default rule's measured contact errors on the covering set, with ~20 % margin
#: (docs/quadrature.md, table 1): force 3.8e-4 of the capacity, moment 7.0e-4 of the moment
#: capacity, dissipation 3.8e-5. The largest errors sit at states whose spin pole lies near
#: the contact edge (0.65 < |q| < 1.1), where neither the pole rule nor the centred rule is
#: used at its best; the issue's target of 1e-4 of capacity is met everywhere else (below).
FORCE_TOL, MOMENT_TOL, DISSIPATION_TOL = 4.6e-4, 8.4e-4, 5e-5
#: The issue's force target (1e-4 of the capacity), met by the default rule where the spin
#: pole is well inside the contact (|q| < 0.65, the pole rule: measured 7.1e-5 force, 5.4e-5
#: moment) and well outside it (|q| > 1.1: 2.7e-5, 4.2e-5).
TARGET = 1e-4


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
    from toroidal.contact.quadrature import disc_quadrature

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
    pole = _pole_distance(ROWS)
    for band in (pole < 0.65, pole > 1.1):  # the pole rule; the centred rule far from the pole
        assert err["force"][band].max() < TARGET
        assert err["moment"][band].max() < TARGET


def test_pole_rule_beats_the_centred_rule_where_the_pole_is_inside():
    # the same centred nodes without the pole rule: 1.4e-3 of the capacity at |q| < 0.65
    pole = _pole_distance(ROWS) < 0.65
    centred = contact_errors(ROWS, DEFAULT_DISC_ORDER[:4])["force"][pole].max()
    assert centred > 10 * contact_errors(ROWS, DEFAULT_DISC_ORDER)["force"][pole].max()


def test_covering_set_efficiency_and_output_torque_at_the_default_rule():
    err = operating_point_errors(ROWS, DEFAULT_DISC_ORDER)
    assert err["valid"].all(), "every reference point (up to 99 % of saturation) still solves"
    assert err["efficiency"].max() < NU_TOL
    assert err["output_torque"].max() < T_OUT_TOL


def test_reference_rule_is_converged():
    # the reference rule against one 2.25x finer, on the 12 contact states where the default
    # rule errs most: its own error is below 2e-5 of the capacity (measured 1.0e-5), 1/70 of
    # the default rule's error, so the measured errors above are the default rule's.
    err = contact_errors(ROWS, DEFAULT_DISC_ORDER)["force"]
    n = len(ROWS)
    worst = sorted({int(i) % n for i in np.argsort(err)[::-1][:12]})
    sub = [ROWS[i] for i in worst]
    fine = contact_errors(sub, (384, 192, None))
    assert fine["force"].max() < 2e-5
    assert fine["moment"].max() < 2e-5


def test_error_decreases_with_order():
    orders = [(24, 16, 0.8), (48, 32, 0.8), (96, 64, 0.8)]  # the centred rule alone
    errors = [contact_errors(ROWS, o)["force"].max() for o in orders]
    assert errors[0] > 2 * errors[1] > 4 * errors[2]

"""Property tests over user-defined geometries: the identities hold everywhere, not only at Table 2."""

import math

import numpy as np
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from toroidal.errors import InputError
from toroidal.variator.components import Variator
from toroidal.variator.performance import solve_operating_point
from toroidal.variator.presets import DFTV, SHTV


@st.composite
def variators(draw):
    double = draw(st.booleans())
    k = draw(st.floats(0.2, 0.8))
    cr = draw(st.floats(0.5, 0.9))
    r0 = draw(st.floats(0.03, 0.06))
    if double:
        alpha = draw(st.floats(math.radians(30), math.radians(60)))
        return Variator("prop_double", r0, k, cr, math.pi / 2, rollers_per_set=2, cone_angle=alpha,
                        bearings=DFTV.bearings, ratio_range=(0.6, 1.6))
    theta = draw(st.floats(math.radians(50), math.radians(90)))
    return Variator("prop_single", r0, k, cr, theta, bearings=SHTV.bearings, ratio_range=(0.6, 1.6))


@settings(max_examples=25, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(v=variators(), ratio=st.floats(0.6, 1.6), fraction=st.floats(0.2, 0.8), reverse=st.booleans())
def test_power_balance_and_bounds_for_any_geometry(v, ratio, fraction, reverse):
    # a torque well inside the traction limit (the saturation coefficient is ~0.09 for this fluid)
    op = solve_operating_point(v, ratio, 0.09 * fraction, reverse=reverse)
    assert bool(op.converged) and not bool(op.gross_slip)
    # the identity of the issue, 1e-4 absolute
    assert abs(float(op.power_balance_error)) < 1e-4
    # a passive drive: 0 < efficiency < 1, total creep in (0, 1), speed ratio below the geometric one
    assert 0.0 < float(op.efficiency) < 1.0
    assert 0.0 < float(op.creep_total) < 1.0
    geometric = 1.0 / ratio if reverse else ratio
    assert float(op.speed_ratio) < geometric
    # F_N is shared: the peak pressure is positive and finite at both contacts
    assert np.isfinite(op.input_contact.max_pressure) and op.output_contact.max_pressure > 0


@settings(max_examples=30, deadline=None)
@given(k=st.floats(-1.0, 3.0), cr=st.floats(-0.5, 1.5), theta=st.floats(-1.0, 2.5))
def test_construction_validates_or_builds(k, cr, theta):
    try:
        v = Variator("x", 0.04, k, cr, theta, ratio_range=(0.8, 1.25))
    except InputError as exc:
        assert exc.field in {"aspect_ratio", "conformity_ratio", "half_cone_angle", "ratio_range"}
        return
    assert 0 < v.conformity_ratio < 1 and v.aspect_ratio > 0 and 0 < v.half_cone_angle <= math.pi / 2

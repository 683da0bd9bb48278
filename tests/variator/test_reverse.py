"""Reverse power flow: nu_reverse(s) = nu_forward(1/s) for these symmetric variators."""

import numpy as np
import numpy.testing as npt

from toroidal.variator.curves import optimal_efficiency
from toroidal.variator.performance import solve_operating_point

RATIOS = np.array([0.5, 0.8, 1.0, 1.6, 2.0])


def test_reverse_operating_point_is_forward_at_inverse_ratio(variator):
    rev = solve_operating_point(variator, RATIOS, 0.06, reverse=True)
    fwd = solve_operating_point(variator, 1.0 / RATIOS, 0.06)
    # the reverse solve uses the tilt of s with the contacts' roles exchanged; the forward
    # solve finds the tilt of 1/s independently (closed-form inverse): equal to the root
    # solver's tolerance (1e-10 relative in creep)
    npt.assert_allclose(rev.efficiency, fwd.efficiency, rtol=1e-9)
    npt.assert_allclose(rev.creep_total, fwd.creep_total, rtol=1e-7)
    npt.assert_allclose(rev.speed_ratio, fwd.speed_ratio, rtol=1e-9)
    npt.assert_allclose(rev.tilt_angle, -fwd.tilt_angle, atol=1e-14)


def test_reverse_optimal_efficiency_curve(variator):
    rev = optimal_efficiency(variator, RATIOS, reverse=True)
    fwd = optimal_efficiency(variator, 1.0 / RATIOS)
    # the two optimisations run on different paths; both locate the flat optimum to 1e-6
    npt.assert_allclose(rev.efficiency, fwd.efficiency, atol=1e-6)
    assert rev.reverse and not fwd.reverse

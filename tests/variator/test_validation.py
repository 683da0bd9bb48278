"""Bad input gets an InputError naming the field, the value and what is allowed."""

import dataclasses
import math

import numpy as np
import pytest

from toroidal.errors import InputError
from toroidal.variator.components import Variator
from toroidal.variator.curves import optimal_efficiency, traction_curve
from toroidal.variator.performance import ModelOptions, solve_operating_point
from toroidal.variator.presets import DFTV, SHTV, get_variator


@pytest.mark.parametrize(
    "kwargs, field",
    [
        ({"normal_load": 0.0}, "normal_load"),
        ({"normal_load": -5.0}, "normal_load"),
        ({"input_speed": -1.0}, "input_speed"),
        ({"normal_load": math.nan}, "normal_load"),
        ({"input_speed": math.inf}, "input_speed"),
    ],
)
def test_bad_load_and_speed(kwargs, field):
    with pytest.raises(InputError, match=field) as info:
        solve_operating_point(DFTV, 1.0, 0.05, **kwargs)
    assert "allowed" in str(info.value)


@pytest.mark.parametrize("ratio", [0.3, 2.5, math.nan, math.inf, -1.0])
def test_ratio_outside_the_geometric_limits(ratio):
    with pytest.raises(InputError, match="geometric_ratio") as info:
        solve_operating_point(SHTV, ratio, 0.05)
    assert info.value.field == "geometric_ratio"


@pytest.mark.parametrize("torque", [math.nan, -0.01, [0.02, math.inf]])
def test_bad_torque(torque):
    with pytest.raises(InputError, match="input_torque_coefficient"):
        solve_operating_point(SHTV, 1.0, torque)


@pytest.mark.parametrize(
    "change, field",
    [
        ({"cavity_radius": 0.0}, "cavity_radius"),
        ({"cavity_radius": -0.04}, "cavity_radius"),
        ({"conformity_ratio": 1.0}, "conformity_ratio"),
        ({"conformity_ratio": 1.2}, "conformity_ratio"),
        ({"aspect_ratio": math.nan}, "aspect_ratio"),
        ({"half_cone_angle": 2.0}, "half_cone_angle"),
        ({"rollers_per_set": 3}, "rollers_per_set"),
        ({"cavities": 0}, "cavities"),
        ({"cone_angle": None}, "cone_angle"),
        ({"cone_angle": 4.0}, "cone_angle"),
        ({"roller_contact_length": 0.0}, "roller_contact_length"),
        ({"ratio_range": (2.0, 0.5)}, "ratio_range"),
        ({"ratio_range": (0.1, 10.0)}, "ratio_range"),
    ],
)
def test_bad_geometry(change, field):
    with pytest.raises(InputError, match=field):
        dataclasses.replace(DFTV, **change)


def test_single_roller_rejects_a_cone_angle():
    with pytest.raises(InputError, match="cone_angle"):
        dataclasses.replace(SHTV, cone_angle=0.7)


def test_user_geometry_works():
    v = Variator("mine", 0.035, 0.5, 0.7, math.radians(65), ratio_range=(0.6, 1.7))
    op = solve_operating_point(v, [0.6, 1.0, 1.7], 0.05)
    assert op.converged.all() and np.all(np.abs(op.power_balance_error) < 1e-4)


def test_unknown_variator_and_options():
    with pytest.raises(InputError, match="variator"):
        get_variator("cvt")
    with pytest.raises(InputError, match="spin_projection"):
        ModelOptions(spin_projection="tan")


def test_torque_above_the_traction_limit_is_gross_slip_not_a_crash():
    op = solve_operating_point(DFTV, [0.5, 1.0], [0.05, 0.5])
    assert op.gross_slip.tolist() == [False, True]
    assert op.converged.tolist() == [True, False]
    assert math.isnan(op.efficiency[1]) and op.input_torque_coefficient[1] == 0.5


def test_curve_arguments():
    with pytest.raises(InputError, match="points"):
        traction_curve(DFTV, 1.0, points=1)
    with pytest.raises(InputError, match="geometric_ratio"):
        optimal_efficiency(DFTV, [0.5, 3.0])


def test_a_failed_solve_is_visible(monkeypatch):
    """Non-convergence gives converged=False, NaN results and a RuntimeWarning."""
    import toroidal.variator.performance as perf
    from toroidal.solvers.roots import RootResult

    real = perf.find_roots
    calls = []

    def flaky(*args, **kwargs):
        res = real(*args, **kwargs)
        calls.append(1)
        if len(calls) == 1:  # the input-creep solve: fail its first element
            conv = res.converged.copy()
            conv[0] = False
            return RootResult(res.x, conv, res.iterations, res.function_evaluations)
        return res

    monkeypatch.setattr(perf, "find_roots", flaky)
    with pytest.warns(RuntimeWarning, match="did not converge"):
        op = solve_operating_point(SHTV, [0.8, 1.2], 0.05)
    assert op.converged.tolist() == [False, True]
    assert op.gross_slip.tolist() == [False, False]
    assert math.isnan(op.efficiency[0]) and math.isnan(op.creep_out[0]) and np.isfinite(op.efficiency[1])


def test_results_convert_to_dataframes():
    op = solve_operating_point(DFTV, np.array([0.6, 1.4])[:, None], [0.03, 0.06, 0.09])
    df = op.to_dataframe()
    assert len(df) == 6 and {"efficiency", "input_max_pressure_pa", "roller_traction_coefficient"} <= set(df.columns)
    np.testing.assert_array_equal(df["efficiency"].to_numpy(), op.efficiency.ravel())
    curve = traction_curve(DFTV, 1.0, points=5).to_dataframe()
    assert len(curve) == 5 and curve["geometric_ratio"].eq(1.0).all()
    fig6 = optimal_efficiency(SHTV, [0.5, 1.0, 2.0]).to_dataframe()
    assert list(fig6["geometric_ratio"]) == [0.5, 1.0, 2.0] and fig6["efficiency"].between(0.9, 1).all()

"""KERS simulation with synthetic variator curves: audit, backends, constraints, periodicity."""

import dataclasses
import math

import numpy as np
import pytest

from toroidal.cycles import get_cycle
from toroidal.driveline import (
    CITY_CAR,
    Clutch,
    FinalMultiplier,
    Flywheel,
    KersUnit,
    VariatorEfficiency,
)
from toroidal.errors import InputError
from toroidal.kers import (
    GreedyChargeSustaining,
    KersCommand,
    KersProblem,
    PeriodicConvergenceWarning,
    simulate_kers,
)
from toroidal.kers.stepper import BOOST, IDLE, RECOVER, numba_available

# The audit closes to rounding by construction: ~1e-16 per step, a few thousand steps.
AUDIT_TOL = 1e-9

BACKENDS = [
    "python",
    pytest.param(
        "numba", marks=pytest.mark.skipif(not numba_available(), reason="numba not installed")
    ),
]


@pytest.fixture(scope="module")
def kers():
    return KersUnit(VariatorEfficiency.synthetic(skew=0.01))


@pytest.fixture(scope="module")
def ftp75_result(kers):
    return simulate_kers(CITY_CAR, kers, get_cycle("ftp75"))


@pytest.mark.parametrize(
    "cycle", ["ftp75", "ftp_mixed", "us06", "artemis_urban", "ftp75_with_soak"]
)
@pytest.mark.parametrize("loss_w", [0.0, 150.0])
def test_energy_audit_closes(kers, cycle, loss_w):
    unit = dataclasses.replace(kers, flywheel=Flywheel(spin_loss_at_max_speed=loss_w))
    result = simulate_kers(CITY_CAR, unit, get_cycle(cycle))
    assert result.energy_audit_relative_error < AUDIT_TOL
    assert result.converged
    e = result.energies
    assert e.kers_recovered > 0 and e.kers_delivered > 0
    assert (e.flywheel_loss > 0) == (loss_w > 0)


def test_energies_by_destination_add_up(ftp75_result):
    e = ftp75_result.energies
    # bookkeeping identities (exact up to rounding of sums of ~1e6 J: 1e-9 relative)
    assert e.kers_delivered + e.engine_supplied == pytest.approx(e.traction_demand, rel=1e-12)
    assert e.kers_recovered + e.friction_brakes == pytest.approx(e.braking_demand, rel=1e-12)
    for name, value in e.as_dict().items():
        if name != "flywheel_energy_change":
            assert value >= 0, name
    assert ftp75_result.kers_boost == pytest.approx(e.kers_delivered / e.traction_demand, rel=1e-15)
    assert ftp75_result.round_trip_efficiency == pytest.approx(
        e.kers_delivered / e.kers_recovered, rel=1e-15
    )


def test_denominator_of_boost_is_positive_propshaft_energy(kers, ftp75_result):
    problem = KersProblem(CITY_CAR, kers, get_cycle("ftp75"))
    assert ftp75_result.energies.traction_demand == pytest.approx(
        problem.road_load.positive_propshaft_energy, rel=1e-12
    )
    assert ftp75_result.energies.braking_demand == pytest.approx(
        -problem.road_load.negative_propshaft_energy, rel=1e-12
    )


def test_history_is_consistent_with_energies(kers, ftp75_result):
    """Recompute the energies from the recorded history (independent of the kernel's sums)."""
    h = ftp75_result.history
    tfm = ftp75_result.final_multiplier_ratio
    dt = 1.0
    boost, recover = h.mode == BOOST, h.mode == RECOVER
    assert np.all(h.kers_torque[boost] > 0) and np.all(h.kers_torque[recover] < 0)
    assert np.all(h.kers_torque[h.mode == IDLE] == 0)
    p2 = h.kers_torque * h.propshaft_speed * dt
    e = ftp75_result.energies
    assert p2[boost].sum() == pytest.approx(e.kers_delivered, rel=1e-12)
    assert -p2[recover].sum() == pytest.approx(e.kers_recovered, rel=1e-12)
    active = boost | recover
    clutch_speed = h.flywheel_speed[active] / (tfm * h.variator_ratio[active])
    slip = np.abs(h.kers_torque[active]) * np.abs(clutch_speed - h.propshaft_speed[active]) * dt
    # slip recomputed from rounded speeds: agreement to ~1e-9 relative
    assert slip.sum() == pytest.approx(e.clutch_slip_loss, rel=1e-9)
    # the clutch passes torque only from its faster half to its slower one
    w2 = h.propshaft_speed[active]
    faster_side_ok = np.where(
        h.kers_torque[active] > 0,
        clutch_speed >= w2 * (1 - 1e-12),
        clutch_speed <= w2 * (1 + 1e-12),
    )
    assert faster_side_ok.all()
    # never more than the demand, same sign
    assert np.all(np.abs(h.kers_torque) <= np.abs(h.demand_torque) * (1 + 1e-12))
    assert np.all(h.kers_torque * h.demand_torque >= 0)


def test_state_stays_in_the_window(kers, ftp75_result):
    h = ftp75_result.history
    fw = kers.flywheel
    assert h.flywheel_speed.min() >= fw.min_speed * (1 - 1e-12)
    assert h.flywheel_speed.max() <= fw.max_speed * (1 + 1e-12)
    ratio = h.variator_ratio[h.mode != IDLE]
    assert ratio.min() >= 0.5 and ratio.max() <= 2.0


def test_periodic_steady_state(ftp75_result):
    assert ftp75_result.periods >= 2  # the first period starts empty, so it cannot be periodic
    assert abs(ftp75_result.final_flywheel_speed - ftp75_result.initial_flywheel_speed) < 1e-3


def test_non_convergence_warns(kers):
    with pytest.warns(PeriodicConvergenceWarning):
        result = simulate_kers(CITY_CAR, kers, get_cycle("udds"), max_periods=1)
    assert not result.converged and result.periods == 1


@pytest.mark.parametrize("backend", BACKENDS)
@pytest.mark.parametrize("loss_w", [0.0, 120.0])
def test_greedy_kernel_equals_strategy_reference_loop(kers, backend, loss_w):
    """The compiled/CPython greedy kernel and the generic strategy loop give the same run."""
    unit = dataclasses.replace(
        kers, flywheel=Flywheel(spin_loss_at_max_speed=loss_w), clutch=Clutch(torque_capacity=90.0)
    )
    strategy = GreedyChargeSustaining(recovery_fraction=0.8, boost_fraction=0.9)
    fast = simulate_kers(CITY_CAR, unit, get_cycle("ftp75"), strategy=strategy, backend=backend)
    ref = simulate_kers(CITY_CAR, unit, get_cycle("ftp75"), strategy=strategy, backend="reference")
    assert fast.backend == backend and ref.backend == "reference"
    # identical operation order: equal to rounding
    np.testing.assert_allclose(
        fast.history.kers_torque, ref.history.kers_torque, rtol=1e-12, atol=1e-12
    )
    np.testing.assert_array_equal(fast.history.mode, ref.history.mode)
    for name, value in ref.energies.as_dict().items():
        assert getattr(fast.energies, name) == pytest.approx(value, rel=1e-12, abs=1e-6), name


def test_torque_capacity_limits_exchange(kers):
    unit = dataclasses.replace(kers, clutch=Clutch(torque_capacity=40.0))
    result = simulate_kers(CITY_CAR, unit, get_cycle("ftp75"))
    assert np.abs(result.history.kers_torque).max() <= 40.0 * (1 + 1e-12)
    assert result.kers_boost < simulate_kers(CITY_CAR, kers, get_cycle("ftp75")).kers_boost


def test_disabled_strategy_uses_no_kers(kers):
    result = simulate_kers(
        CITY_CAR, kers, get_cycle("ftp75"), strategy=GreedyChargeSustaining(0.0, 0.0)
    )
    assert result.kers_boost == 0.0 and result.energies.kers_recovered == 0.0
    assert math.isnan(result.round_trip_efficiency)
    assert result.summary()["round_trip_efficiency"] is None
    assert np.all(result.history.mode == IDLE)


def test_lossless_chain_loses_only_clutch_slip(kers):
    ideal = VariatorEfficiency("ideal", [0.5, 2.0], [1.0, 1.0], [1.0, 1.0])
    unit = KersUnit(ideal, final_multiplier=FinalMultiplier(efficiency=1.0))
    result = simulate_kers(CITY_CAR, unit, get_cycle("ftp75"))
    e = result.energies
    assert e.variator_loss == 0.0 and e.final_multiplier_loss == 0.0
    assert e.kers_recovered - e.kers_delivered - e.flywheel_energy_change == pytest.approx(
        e.clutch_slip_loss, rel=1e-9
    )


def test_better_variator_gives_more_boost():
    good = KersUnit(VariatorEfficiency.synthetic(peak=0.97))
    poor = KersUnit(VariatorEfficiency.synthetic(peak=0.90))
    cycle = get_cycle("ftp75")
    assert (
        simulate_kers(CITY_CAR, good, cycle).kers_boost
        > simulate_kers(CITY_CAR, poor, cycle).kers_boost
    )


class AlwaysAskTooMuch:
    """A custom strategy: asks three times the demand at a fixed ratio (the simulator must clip)."""

    def command(self, demand_torque, propshaft_speed, flywheel_speed, limits):
        return KersCommand(3.0 * demand_torque, 1.0)


def test_custom_strategy_through_the_protocol(kers):
    result = simulate_kers(CITY_CAR, kers, get_cycle("udds"), strategy=AlwaysAskTooMuch())
    assert result.backend == "reference"
    h = result.history
    assert np.all(np.abs(h.kers_torque) <= np.abs(h.demand_torque) * (1 + 1e-12))
    assert np.all(h.variator_ratio[h.mode != IDLE] == 1.0)
    assert result.energy_audit_relative_error < AUDIT_TOL


def test_dataframe(ftp75_result):
    df = ftp75_result.to_dataframe()
    assert len(df) == 1874
    assert {
        "time_s",
        "speed_mps",
        "demand_torque_nm",
        "kers_torque_nm",
        "flywheel_speed_rad_s",
        "variator_ratio",
        "mode",
    } <= set(df.columns)
    assert set(df["mode"].cat.categories) == {"idle", "recover", "boost"}


@pytest.mark.parametrize(
    "kwargs,field",
    [
        ({"strategy": object()}, "strategy"),
        ({"backend": "fortran"}, "backend"),
        ({"final_multiplier_ratio": -3.0}, "final_multiplier_ratio"),
        ({"speed_tolerance": 0.0}, "speed_tolerance"),
    ],
)
def test_bad_simulation_arguments(kers, kwargs, field):
    with pytest.raises(InputError, match=field):
        simulate_kers(CITY_CAR, kers, get_cycle("udds"), **kwargs)


def test_bad_strategy_fractions():
    with pytest.raises(InputError, match="boost_fraction"):
        GreedyChargeSustaining(boost_fraction=1.5)

"""Property test: for random vehicles, KERS hardware and strategies the audit closes and the indices are bounded."""

import math

import numpy as np
import pytest
from hypothesis import HealthCheck, given, settings
from hypothesis import strategies as st

from toroidal.cycles import DriveCycle, get_cycle
from toroidal.driveline import (
    Clutch,
    FinalMultiplier,
    Flywheel,
    KersUnit,
    VariatorEfficiency,
    Vehicle,
)
from toroidal.kers import GreedyChargeSustaining, KersCommand, simulate_kers

# UDDS: a full urban cycle, short enough (1369 steps) for many examples.
CYCLE = get_cycle("udds")
AUDIT_TOL = 1e-9  # rounding of ~1e3 steps of ~1e4 J: ~1e-13; the brief asks 1e-9


class RandomRatio:
    """A strategy that takes random shares of the demand at random ratios (seeded)."""

    def __init__(self, seed):
        self.rng = np.random.default_rng(seed)

    def command(self, demand_torque, propshaft_speed, flywheel_speed, limits):
        share = self.rng.uniform(0.0, 1.2)
        ratio = self.rng.uniform(0.3, 2.5)  # partly outside the range: the simulator clips
        return KersCommand(share * demand_torque, ratio)

    def __repr__(self):
        return "RandomRatio()"


vehicles = st.builds(
    Vehicle,
    name=st.just("random"),
    mass=st.floats(500, 3000),
    drag_area=st.floats(0.3, 1.2),
    rolling_coefficient=st.floats(0.0, 0.03),
    wheel_radius=st.floats(0.2, 0.45),
    final_drive_ratio=st.floats(2.5, 6.0),
    final_drive_efficiency=st.floats(0.8, 1.0),
)


@st.composite
def kers_units(draw):
    # |ln s| <= 1.21 on [0.3, 3]: with these bounds nu stays in [0.45, 0.99]
    curve = VariatorEfficiency.synthetic(
        peak=draw(st.floats(0.80, 0.93)),
        curvature=draw(st.floats(0.0, 0.2)),
        skew=draw(st.floats(-0.05, 0.05)),
        ratio_range=(draw(st.floats(0.3, 0.8)), draw(st.floats(1.5, 3.0))),
    )
    w_min = draw(st.floats(500, 1500))
    flywheel = Flywheel(
        inertia=draw(st.floats(0.02, 0.2)),
        min_speed=w_min,
        max_speed=w_min * draw(st.floats(1.2, 3.0)),
        spin_loss_at_max_speed=draw(st.sampled_from([0.0, 50.0, 300.0])),
    )
    return KersUnit(
        variator=curve,
        flywheel=flywheel,
        final_multiplier=FinalMultiplier(
            ratio=draw(st.floats(5.0, 50.0)), efficiency=draw(st.floats(0.85, 1.0))
        ),
        clutch=Clutch(torque_capacity=draw(st.sampled_from([math.inf, 60.0, 200.0]))),
    )


strategies = st.one_of(
    st.builds(
        GreedyChargeSustaining,
        recovery_fraction=st.floats(0.0, 1.0),
        boost_fraction=st.floats(0.0, 1.0),
    ),
    st.builds(RandomRatio, seed=st.integers(0, 2**32 - 1)),
)


@pytest.mark.filterwarnings(
    "ignore::toroidal.kers.PeriodicConvergenceWarning"
)  # random lossy cases may need > 10 periods
@settings(max_examples=40, deadline=None, suppress_health_check=[HealthCheck.too_slow])
@given(
    vehicle=vehicles, kers=kers_units(), strategy=strategies, cut=st.integers(200, CYCLE.n_samples)
)
def test_audit_closes_and_indices_bounded(vehicle, kers, strategy, cut):
    cycle = DriveCycle("udds_part", CYCLE.time[:cut], CYCLE.speed[:cut])
    result = simulate_kers(vehicle, kers, cycle, strategy=strategy, max_periods=10)
    e = result.energies
    assert result.energy_audit_relative_error < AUDIT_TOL
    assert 0.0 <= result.kers_boost <= 1.0
    if e.kers_recovered > 0:
        # delivered = recovered - losses - change of stored energy; over a (nearly) periodic
        # period the change is what is left of the periodicity tolerance (or of non-convergence)
        allowance = max(-e.flywheel_energy_change, 0.0) / e.kers_recovered
        assert result.round_trip_efficiency <= 1.0 + allowance + 1e-12
    for name in (
        "variator_loss",
        "final_multiplier_loss",
        "clutch_slip_loss",
        "flywheel_loss",
        "friction_brakes",
        "engine_supplied",
    ):
        assert getattr(e, name) >= -1e-9 * max(e.traction_demand, 1.0), name

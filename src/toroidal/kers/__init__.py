"""KERS simulation: control strategies, periodic steady state, results, final-multiplier optimisation."""

from toroidal.kers.results import EnergyAudit, KersEnergies, KersHistory, KersResult
from toroidal.kers.simulate import KersProblem, PeriodicConvergenceWarning, simulate_kers
from toroidal.kers.strategy import ControlStrategy, GreedyChargeSustaining, KersCommand, StepLimits

__all__ = [
    "ControlStrategy",
    "EnergyAudit",
    "GreedyChargeSustaining",
    "KersCommand",
    "KersEnergies",
    "KersHistory",
    "KersProblem",
    "KersResult",
    "PeriodicConvergenceWarning",
    "StepLimits",
    "simulate_kers",
]

"""Driving cycles: the :class:`DriveCycle` component, CSV reading and the shipped standard cycles."""

from toroidal.cycles.csv_format import SPEED_COLUMNS, parse_cycle_csv, read_cycle_csv
from toroidal.cycles.cycle import CycleStatistics, DriveCycle
from toroidal.cycles.registry import CYCLE_NAMES, CYCLES, CycleSpec, get_cycle, load_cycle

__all__ = [
    "DriveCycle",
    "CycleStatistics",
    "read_cycle_csv",
    "parse_cycle_csv",
    "SPEED_COLUMNS",
    "CycleSpec",
    "CYCLES",
    "CYCLE_NAMES",
    "get_cycle",
    "load_cycle",
]

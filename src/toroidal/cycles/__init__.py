"""Driving cycles: the :class:`DriveCycle` component, CSV reading and the shipped standard cycles."""

from toroidal.cycles.csv_format import SPEED_COLUMNS, parse_cycle_csv, read_cycle_csv
from toroidal.cycles.cycle import CycleStatistics, DriveCycle
from toroidal.cycles.registry import CYCLE_NAMES, CYCLES, CycleSpec, get_cycle, load_cycle

__all__ = [
    "CYCLES",
    "CYCLE_NAMES",
    "SPEED_COLUMNS",
    "CycleSpec",
    "CycleStatistics",
    "DriveCycle",
    "get_cycle",
    "load_cycle",
    "parse_cycle_csv",
    "read_cycle_csv",
]

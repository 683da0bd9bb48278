"""Vehicle and KERS driveline components: road load, flywheel, final multiplier, clutch, variator efficiency."""

from toroidal.driveline.clutch import Clutch, slip_power
from toroidal.driveline.cvt import VariatorEfficiency, variator_efficiency
from toroidal.driveline.flywheel import ARTICLE_FLYWHEEL, RAD_S_PER_RPM, Flywheel
from toroidal.driveline.gears import FinalMultiplier
from toroidal.driveline.kers_unit import KersUnit
from toroidal.driveline.vehicle import (
    CITY_CAR,
    VEHICLES,
    RoadLoad,
    Vehicle,
    compute_road_load,
    get_vehicle,
)

__all__ = [
    "ARTICLE_FLYWHEEL",
    "CITY_CAR",
    "RAD_S_PER_RPM",
    "VEHICLES",
    "Clutch",
    "FinalMultiplier",
    "Flywheel",
    "KersUnit",
    "RoadLoad",
    "VariatorEfficiency",
    "Vehicle",
    "compute_road_load",
    "get_vehicle",
    "slip_power",
    "variator_efficiency",
]

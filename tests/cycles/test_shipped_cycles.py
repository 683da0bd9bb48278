"""Shipped cycles: integrity against the provenance file and statistics against published values."""

import hashlib
import re
import subprocess
import sys
from importlib import resources

import numpy as np
import pytest

from toroidal.cycles import CYCLE_NAMES, CYCLES, get_cycle
from toroidal.errors import InputError

KM = 1000.0
KPH = 1 / 3.6

REQUIRED_NAMES = {
    "ftp75",
    "ftp75_with_soak",
    "udds",
    "hwfet",
    "us06",
    "nedc",
    "wltc_class3a",
    "wltc_class3b",
    "artemis_urban",
    "artemis_rural",
    "artemis_motorway130",
    "artemis_motorway150",
    "artemis_cadc_full",
    "ftp_mixed",
}


def _data(name):
    return resources.files("toroidal").joinpath(f"data/cycles/{name}")


def test_registry_has_the_required_names():
    assert REQUIRED_NAMES <= set(CYCLE_NAMES)


@pytest.mark.parametrize("name", CYCLE_NAMES)
def test_shipped_file_matches_provenance_sha256(name):
    provenance = _data("PROVENANCE.md").read_text(encoding="utf-8")
    filename = CYCLES[name].filename
    listed = re.search(rf"^([0-9a-f]{{64}})  {re.escape(filename)}$", provenance, re.MULTILINE)
    assert listed, f"{filename} has no SHA-256 line in PROVENANCE.md"
    assert hashlib.sha256(_data(filename).read_bytes()).hexdigest() == listed.group(1)
    assert f"`{filename}` —" in provenance, f"{filename} has no 'where it comes from' entry"


# Published values: EPA (FTP-75, UDDS, HWFET, US06), UN R83 (NEDC), UN GTR 15 (WLTC 3b),
# Andre 2004 (Artemis), as collected in PROVENANCE.md. Tolerances are the printed precision
# of each published figure (half a unit of its last digit) unless stated.
PUBLISHED = [
    # name, duration s, distance km, distance tol km, max speed km/h, max tol km/h
    (
        "ftp75",
        1874,
        17.77,
        0.005,
        91.2,
        0.1,
    ),  # file max 91.25 km/h vs 91.2 printed: 0.1 allows the rounding
    ("udds", 1369, 11.99, 0.005, 91.2, 0.1),
    ("hwfet", 765, 16.48, 0.03, 96.4, 0.05),  # EPA figures range 16.45-16.51 km (10.26 mi)
    (
        "us06",
        600,
        12.85,
        0.05,
        129.2,
        0.05,
    ),  # published 12.8-12.9 km; file is 600 s incl. idle tail
    (
        "nedc",
        1180,
        11.007,
        0.007,
        120.0,
        0.05,
    ),  # 11.007 km theoretical; 1 Hz trapezoid gives 11.013
    ("wltc_class3b", 1800, 23.27, 0.005, 131.3, 0.05),
    (
        "artemis_urban",
        993,
        4.87,
        0.005,
        57.3,
        0.5,
    ),  # file peak 57.7 vs 57.3 published (PROVENANCE note)
    ("artemis_rural", 1082, 17.27, 0.005, 111.5, 0.05),
    ("artemis_motorway130", 1068, 28.74, 0.005, 131.4, 0.5),  # file 131.8 vs 131.4 published
    ("artemis_motorway150", 1068, 29.55, 0.005, 150.4, 0.05),
]


@pytest.mark.parametrize("name,duration,distance,dist_tol,vmax,vmax_tol", PUBLISHED)
def test_statistics_match_published(name, duration, distance, dist_tol, vmax, vmax_tol):
    stats = get_cycle(name).statistics()
    # Artemis durations are quoted as sample counts (1082 s for 1082 samples): 1 s tolerance.
    assert abs(stats.duration - duration) <= 1.0
    assert abs(stats.distance / KM - distance) <= dist_tol
    assert abs(stats.max_speed / KPH - vmax) <= vmax_tol


@pytest.mark.parametrize("name,mean_kph", [("ftp75", 34.1), ("udds", 31.5), ("hwfet", 77.7)])
def test_mean_speed_matches_published(name, mean_kph):
    # EPA prints the average speed to 0.1 km/h.
    assert abs(get_cycle(name).mean_speed / KPH - mean_kph) <= 0.05


def test_ftp75_is_udds_plus_its_first_505_seconds():
    udds, ftp = get_cycle("udds"), get_cycle("ftp75")
    np.testing.assert_array_equal(ftp.speed, np.concatenate([udds.speed, udds.speed[1:506]]))
    np.testing.assert_array_equal(ftp.time, np.arange(1875.0))


def test_ftp_mixed_is_ftp75_followed_by_hwfet():
    built = get_cycle("ftp75").followed_by(get_cycle("hwfet"))
    mixed = get_cycle("ftp_mixed")
    np.testing.assert_array_equal(built.time, mixed.time)
    np.testing.assert_array_equal(built.speed, mixed.speed)
    assert mixed.distance == pytest.approx(
        get_cycle("ftp75").distance + get_cycle("hwfet").distance, rel=1e-12
    )


def test_cached_cycle_is_read_only():
    cycle = get_cycle("udds")
    assert get_cycle("udds") is cycle
    with pytest.raises(ValueError):
        cycle.speed[0] = 1.0


def test_unknown_cycle_name_is_an_input_error():
    with pytest.raises(InputError, match="cycle = 'ftp76'.*ftp75"):
        get_cycle("ftp76")


def test_nothing_is_loaded_at_import():
    code = (
        "import toroidal.cycles.registry as r, toroidal.cli.main as m, toroidal.kers, toroidal.driveline;"
        "m.build_parser(); print(r.get_cycle.cache_info().currsize)"
    )
    out = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, check=True)
    assert out.stdout.strip() == "0"

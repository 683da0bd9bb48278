"""Engine forms: analytic limits, the shipped map, and a clear InputError for every bad engine."""

import math
import sys
from pathlib import Path

import numpy as np
import pytest

from toroidal.errors import InputError
from toroidal.fuel.engine import (
    RAD_S_PER_RPM,
    BsfcMapEngine,
    FullLoadCurve,
    PowerFractionEngine,
    WillansEngine,
)
from toroidal.fuel.engine_file import (
    default_engine,
    engine_from_dict,
    load_engine,
    parse_engine_csv,
)
from toroidal.fuel.fuels import DIESEL, GASOLINE

ROOT = Path(__file__).resolve().parents[2]
FULL = FullLoadCurve(np.array([800, 3000, 6000]) * RAD_S_PER_RPM, np.array([70.0, 100.0, 85.0]))


def _map(**kw):
    args = {"name": "m", "speed": np.array([800, 3000, 6000]) * RAD_S_PER_RPM, "torque": np.array([0.0, 50.0, 100.0]),
            "fuel_rate": np.array([[0.1, 0.5, 0.9], [0.3, 1.0, 1.8], [0.8, 2.0, 3.5]]) * 1e-3,
            "full_load": FULL, "idle_speed": 800 * RAD_S_PER_RPM, "idle_fuel_rate": 0.1e-3}
    args.update(kw)
    return BsfcMapEngine(**args)


# -- analytic limits ----------------------------------------------------------------------
def test_fuels_follow_their_source():
    # JEC WTW v4a: 73.38 g/MJ x 43.2 MJ/kg x 0.745 kg/L = 2.362 kg/L; diesel 73.25 x 43.1 x 0.832 = 2.627
    assert GASOLINE.co2_per_litre == pytest.approx(2.3617, rel=1e-4)  # 4 digits of the product
    assert DIESEL.co2_per_litre == pytest.approx(2.6267, rel=1e-4)


def test_flat_power_fraction_engine_is_output_over_efficiency():
    e = PowerFractionEngine("flat", 50e3, [0.0, 1.0], [0.3, 0.3])
    p = np.linspace(0.0, 50e3, 11)
    np.testing.assert_array_equal(e.fuel_power(np.nan, p), p / 0.3)
    np.testing.assert_array_equal(e.efficiency(np.nan, p[1:]), 0.3)


def test_power_fraction_idle_floor():
    e = PowerFractionEngine("pf", 50e3, idle_fuel_power=2000.0)
    assert e.fuel_power(np.nan, 0.0) == 2000.0
    assert e.fuel_power(np.nan, 25e3) == pytest.approx(25e3 / np.interp(0.5, e.power_fraction, e.efficiency_curve))


def test_willans_is_affine_in_power_with_heywood_losses():
    w = WillansEngine("w", 1.2e-3, 0.4, FULL, 800 * RAD_S_PER_RPM)
    speed = 3000 * RAD_S_PER_RPM
    fmep = 0.97e5 + 0.15e5 * 3 + 0.05e5 * 9  # Heywood's correlation at 3000 rpm
    loss = fmep * 1.2e-3 * speed / (4 * math.pi)
    for p in (1e3, 10e3, 30e3):
        assert w.fuel_power(speed, p) == pytest.approx((p + loss) / 0.4, rel=1e-13)  # algebra only
        assert w.fuel_power(speed, p) * w.efficiency(speed, p) == pytest.approx(p, rel=1e-13)


def test_map_efficiency_is_the_inverse_bsfc():
    e = _map()
    speed, power = 3000 * RAD_S_PER_RPM, 50.0 * 3000 * RAD_S_PER_RPM
    assert e.mass_rate(speed, power) == pytest.approx(1.0e-3, rel=1e-13)  # a grid node
    assert e.efficiency(speed, power) == pytest.approx(power / (1e-3 * GASOLINE.lower_heating_value), rel=1e-13)


def test_shipped_map_is_what_the_generator_writes():
    sys.path.insert(0, str(ROOT / "tests" / "generators"))
    import make_engine_map

    shipped = (ROOT / "src" / "toroidal" / "data" / "engines" / "si_1l2_synthetic.csv").read_text()
    assert shipped == make_engine_map.text()


def test_default_engine_is_plausible_for_a_small_petrol_engine():
    e = default_engine()
    speed = e.full_load.speed
    power = e.full_load(speed) * speed
    assert power.max() == pytest.approx(55e3, rel=1e-3)  # the Mirage 1.2 rating, 55 kW at 6000 rpm
    s, t = np.meshgrid(np.linspace(1500, 4000, 11) * RAD_S_PER_RPM, np.linspace(10, 95, 18), indexing="ij")
    ok = t <= e.full_load(s)
    bsfc = e.mass_rate(s, s * t) / (s * t) * 3.6e9  # g/kWh
    # published best BSFC of small port-injected SI engines: about 240-270 g/kWh (ADVISOR Geo 1.0 L: 247.9)
    assert 235 < bsfc[ok].min() < 275


def test_every_example_engine_loads():
    for path in sorted((ROOT / "examples").glob("engine_*.toml")):
        e = load_engine(path)
        assert e.idle_fuel_power > 0, path


# -- bad parameters ------------------------------------------------------------------------
@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"fuel_rate": np.array([[0.1, 0.5, 0.9], [0.3, -1.0, 1.8], [0.8, 2.0, 3.5]]) * 1e-3}, "fuel_rate[1][1]"),
        ({"fuel_rate": np.array([[0.1, 0.5, 0.4], [0.3, 1.0, 1.8], [0.8, 2.0, 3.5]]) * 1e-3}, "fuel_rate[0][2]"),
        ({"speed": np.array([800, 6000, 3000]) * RAD_S_PER_RPM}, "map speed[2]"),
        ({"torque": np.array([0.0, 100.0, 50.0])}, "map torque[2]"),
        ({"torque": np.array([-10.0, 50.0, 100.0])}, "map torque[0]"),
        ({"idle_speed": 500 * RAD_S_PER_RPM}, "full_load speed"),
        ({"idle_fuel_rate": -1e-4}, "idle_fuel_rate"),
        ({"fuel_rate": np.ones((2, 3)) * 1e-3}, "fuel_rate"),
        ({"full_load": FullLoadCurve(np.array([300, 600]) * RAD_S_PER_RPM, np.array([50.0, 60.0]))}, "full_load speed"),
        ({"torque": np.array([0.0, 40.0, 80.0])}, "map torque"),
    ],
)
def test_bad_map_engine_raises(kw, field):
    with pytest.raises(InputError) as err:
        _map(**kw)
    assert err.value.field == field


@pytest.mark.parametrize(
    ("kw", "field"),
    [
        ({"power_fraction": [0.0, 0.5, 0.4, 1.0], "efficiency_curve": [0.2, 0.3, 0.3, 0.3]}, "power_fraction[2]"),
        ({"power_fraction": [0.1, 1.0], "efficiency_curve": [0.2, 0.3]}, "power_fraction"),
        ({"power_fraction": [0.0, 1.0], "efficiency_curve": [0.0, 0.3]}, "efficiency_curve"),
        ({"power_fraction": [0.0, 1.0], "efficiency_curve": [0.3]}, "efficiency_curve"),
        ({"idle_fuel_power": -5.0}, "idle_fuel_power"),
        ({"rated_power": 0.0}, "rated_power"),
    ],
)
def test_bad_power_fraction_engine_raises(kw, field):
    args = {"name": "pf", "rated_power": 50e3, **kw}
    with pytest.raises(InputError) as err:
        PowerFractionEngine(**args)
    assert err.value.field == field


def test_bad_full_load_and_willans_raise():
    with pytest.raises(InputError, match="full_load torque"):
        FullLoadCurve(np.array([800, 3000]) * RAD_S_PER_RPM, np.array([70.0, -1.0]))
    with pytest.raises(InputError, match="full_load speed"):
        FullLoadCurve(np.array([3000, 800]) * RAD_S_PER_RPM, np.array([70.0, 80.0]))
    with pytest.raises(InputError, match="willans_efficiency"):
        WillansEngine("w", 1.2e-3, 1.5, FULL, 800 * RAD_S_PER_RPM)
    with pytest.raises(InputError, match="friction_mep"):
        WillansEngine("w", 1.2e-3, 0.4, FULL, 800 * RAD_S_PER_RPM, friction_mep=(1e5, -1.0, 0.0))
    with pytest.raises(InputError, match="full_load speed"):  # the whole full-load curve below idle
        WillansEngine("w", 1.2e-3, 0.4, FULL, 7000 * RAD_S_PER_RPM)


# -- bad files -----------------------------------------------------------------------------
CSV_OK = """# idle_speed_rpm = 800
# idle_fuel_rate_g_per_s = 0.1
# full_load_speed_rpm = 800 3000 6000
# full_load_torque_nm = 70 100 85
speed_rpm,torque_nm,fuel_rate_g_per_s
800,0,0.1
800,100,0.9
6000,0,0.8
6000,100,3.5
"""


def test_csv_engine_round_trip():
    e = parse_engine_csv(CSV_OK)
    assert e.fuel_rate.shape == (2, 2)
    assert e.idle_fuel_rate == pytest.approx(1e-4)


@pytest.mark.parametrize(
    ("text", "match"),
    [
        (CSV_OK.replace("6000,100,3.5", "6000,100,-3.5"), "fuel_rate"),
        (CSV_OK.replace("# idle_speed_rpm = 800\n", ""), "idle_speed_rpm"),
        (CSV_OK.replace("6000,100,3.5\n", ""), "rows"),
        (CSV_OK.replace("torque_nm,fuel_rate_g_per_s", "torque_nm,fuel_g"), "header"),
        (CSV_OK.replace("800,100,0.9", "800,100,abc"), "row 3"),
        (CSV_OK.replace("# idle_speed_rpm", "# idle_rpm"), "idle_rpm"),
        (CSV_OK.replace("70 100 85", "70 100 x"), "full_load_torque_nm"),
        (CSV_OK.replace("800 3000 6000", "1000 3000 6000"), "full_load speed"),
    ],
)
def test_bad_csv_engine_raises(text, match):
    with pytest.raises(InputError, match=match):
        parse_engine_csv(text)


@pytest.mark.parametrize(
    ("change", "match"),
    [
        ({"form": "rotary"}, "form"),
        ({"colour": "red"}, "colour"),
        ({"rated_power_kw": "fast"}, "rated_power_kw"),
        ({"fuel": "kerosene"}, "fuel"),
    ],
)
def test_bad_toml_engine_raises(change, match):
    data = {"form": "power_fraction", "rated_power_kw": 50.0, **change}
    with pytest.raises(InputError, match=match):
        engine_from_dict(data)


def test_bsfc_table_in_toml_needs_positive_torques(tmp_path):
    path = tmp_path / "e.toml"
    path.write_text("""[engine]
form = "bsfc_map"
idle_speed_rpm = 800
idle_fuel_rate_g_per_s = 0.1
[engine.full_load]
speed_rpm = [800, 6000]
torque_nm = [70, 85]
[engine.map]
speed_rpm = [800, 6000]
torque_nm = [0, 100]
bsfc_g_per_kwh = [[400, 300], [450, 320]]
""")
    with pytest.raises(InputError, match="torque_nm"):
        load_engine(path)
    path.write_text(path.read_text().replace("torque_nm = [0, 100]", "torque_nm = [10, 100]"))
    e = load_engine(path)
    # 300 g/kWh at 800 rpm and 100 N m: 300 * 8.378 kW / 3600 = 0.698 g/s
    assert e.fuel_rate[0, 1] == pytest.approx(300 * 800 * RAD_S_PER_RPM * 100 / 1e3 / 3.6e6, rel=1e-12)
    with pytest.raises(InputError, match="engine file"):
        load_engine(tmp_path / "engine.json")


def test_implausible_inputs_warn():
    import dataclasses

    from toroidal.errors import ValidityWarning
    from toroidal.fuel import default_fuel_setup

    with pytest.warns(ValidityWarning, match="willans_efficiency"):
        WillansEngine("w", 1.2e-3, 0.8, FULL, 800 * RAD_S_PER_RPM)
    with pytest.warns(ValidityWarning, match="kers_mass"):
        dataclasses.replace(default_fuel_setup(), kers_mass=300.0)

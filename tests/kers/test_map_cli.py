"""`toroidal map` and `toroidal kers --law/--map`, the vehicle file's [clamping] and [flywheel_loss]."""

import json
import math

import numpy as np
import pytest

from toroidal.cli.main import main
from toroidal.driveline.flywheel_loss import FlywheelLoss
from toroidal.driveline.vehicle_file import city_car_table, driveline_from_dict
from toroidal.errors import InputError
from toroidal.variator.clamping import CamClamping, ProportionalClamping

SMALL = ["--ratios", "0.5,1,2", "--torques-nm", "10,60,300", "--speeds-rpm", "1000,3000"]


def _json(capsys, argv):
    assert main(argv) == 0
    return json.loads(capsys.readouterr().out)


def test_map_json_keys_and_nesting(capsys, tmp_path):
    out = tmp_path / "m.npz"
    data = _json(capsys, ["map", "--variator", "dftv", "--law", "cam", *SMALL, "--out", str(out), "--json"])
    for key in ("variator", "law", "ratio", "input_torque_nm", "input_speed_rpm", "efficiency_forward",
                "efficiency_reverse", "normal_load_n", "max_pressure_pa", "valid"):
        assert key in data
    assert data["law"] == "cam" and data["input_speed_rpm"] == pytest.approx([1000.0, 3000.0])
    eff = np.array(data["efficiency_forward"], dtype=float)  # None -> nan
    # the torque axis holds the given nodes and those the refinement inserted
    torques = data["input_torque_nm"]
    assert {10.0, 60.0, 300.0} <= set(torques) and eff.shape == (3, len(torques), 2)
    assert np.array(data["cell_trusted"]["reverse"]).shape == eff.shape
    valid = np.array(data["valid"]["forward"])
    assert np.array_equal(np.isfinite(eff), valid)
    assert out.is_file()


def test_map_table(capsys):
    assert main(["map", "--variator", "shtv", "--law", "proportional", *SMALL]) == 0
    text = capsys.readouterr().out
    assert "proportional clamping law" in text and "forward" in text and "reverse" in text


@pytest.mark.parametrize("argv, flag", [
    (["map", "--variator", "dftv", "--ratios", "0.5,3"], "--ratios"),
    (["map", "--variator", "dftv", "--torques-nm", "10,-5"], "--torques-nm"),
    (["map", "--variator", "dftv", "--speeds-rpm", "abc"], "--speeds-rpm"),
    (["map", "--variator", "dftv", "--out", "m.csv"], "--out"),
    (["kers", "--variator", "dftv", "--cycle", "ftp75", "--law", "cam", "--map", "m.txt"], "--map"),
    (["kers", "--variator", "dftv", "--cycle", "ftp75", "--map", "m.npz"], "--map"),
])
def test_bad_input_exits_2_naming_the_flag(capsys, argv, flag):
    assert main(argv) == 2
    err = capsys.readouterr().err
    assert flag in err and "Traceback" not in err and len(err.strip().splitlines()) == 1


def test_kers_with_a_law_on_a_map_file(capsys, tmp_path):
    path = tmp_path / "dftv.npz"
    args = ["kers", "--variator", "dftv", "--cycle", "ftp75", "--law", "proportional", "--map", str(path),
            "--final-multiplier-ratio", "12", "--json"]
    first = _json(capsys, args)
    assert path.is_file()
    again = _json(capsys, args)  # read back from the file: the same numbers
    assert first["law"] == "proportional" and again == first
    energies = first["energies_j"]
    assert energies["flywheel_loss"] > 0  # the drag model is on with a law
    assert "capacity_limited" in energies
    assert first["energy_audit_relative_error"] < 1e-9


def test_kers_without_law_is_the_article(capsys):
    data = _json(capsys, ["kers", "--variator", "dftv", "--cycle", "ftp75", "--final-multiplier-ratio", "12", "--json"])
    assert data["law"] == "article" and data["energies_j"]["flywheel_loss"] == 0.0


def test_vehicle_file_clamping_and_flywheel_loss_tables():
    doc = {"vehicle": city_car_table(), "clamping": {"law": "cam", "preload_n": 1500.0, "gain_n_per_nm": 90.0,
                                                     "max_pressure_pa": 2.5e9},
           "flywheel_loss": {"housing_pressure_pa": 500.0, "bearing_bore_m": 0.012}}
    setup = driveline_from_dict(doc)
    assert setup.clamping_law == CamClamping(preload=1500.0, gain=90.0, max_pressure=2.5e9)
    assert setup.flywheel.loss == FlywheelLoss(housing_pressure=500.0, bearing_bore=0.012)
    assert setup.flywheel_loss_model == "drag"
    off = driveline_from_dict({"vehicle": city_car_table(), "clamping": {"law": "proportional"},
                               "flywheel_loss": {"model": "none"}})
    assert off.clamping_law == ProportionalClamping()
    assert off.with_law(off.clamping_law).flywheel.loss is None


@pytest.mark.parametrize("table, key", [
    ({"clamping": {"preload_n": 1.0}}, "law"),
    ({"clamping": {"law": "hydraulic"}}, "law"),
    ({"clamping": {"law": "optimal", "gain_n_per_nm": 5.0}}, "gain_n_per_nm"),
    ({"clamping": {"law": "cam", "preload_n": -3.0}}, "preload"),
    ({"flywheel_loss": {"model": "magic"}}, "model"),
    ({"flywheel_loss": {"rotor_radius": 0.1}}, "rotor_radius"),
])
def test_vehicle_file_bad_keys_raise_naming_them(table, key):
    with pytest.raises(InputError, match=key):
        driveline_from_dict({"vehicle": city_car_table(), **table})


def test_flywheel_loss_model_follows_its_formulas():
    f = FlywheelLoss()
    w = 2000.0
    parts = f.parts(w)
    # SKF constant-mu moment of the rotor weight, Palmgren's viscous moment, free-disc drag
    assert parts["bearing_load"] == pytest.approx(0.5 * 0.0015 * f.rotor_mass * 9.80665 * 0.010 * w, rel=1e-12)
    n_rpm = w * 60 / (2 * math.pi)
    m0 = 2 * 1e-7 * 1.0 * (10.0 * n_rpm) ** (2 / 3) * 18.0**3 * 1e-3  # two bearings, N mm -> N m
    assert parts["bearing_viscous"] == pytest.approx(m0 * w, rel=1e-12)
    rho = 1000.0 / (287.05 * 293.15)
    re = w * 0.125**2 / (1.81e-5 / rho)
    c_m = max(3.87 / math.sqrt(re), 0.146 * re**-0.2)
    assert parts["aerodynamic"] == pytest.approx(0.5 * c_m * rho * w**2 * 0.125**5 * w, rel=1e-12)
    assert float(f.power(w)) == pytest.approx(sum(float(p) for p in parts.values()), rel=1e-14)
    # no gas, no windage; the loss grows with the speed
    assert FlywheelLoss(housing_pressure=0.0).parts(w)["aerodynamic"] == 0.0
    assert np.all(np.diff(f.power(np.linspace(1000, 2600, 9))) > 0)
    # defaults: tens of watts over the article's 12-24 krpm window
    assert 5.0 < float(f.power(1256.6)) < float(f.power(2513.3)) < 200.0


def test_kers_accepts_a_variator_file(capsys):
    from pathlib import Path

    example = Path(__file__).resolve().parents[2] / "examples" / "variator_dftv_custom.toml"
    data = _json(capsys, ["kers", "--variator", str(example), "--cycle", "ftp75", "--final-multiplier-ratio", "12",
                          "--json"])
    assert data["law"] == "article" and 0.0 < data["kers_boost"] < 0.5


def test_example_vehicle_file_with_a_law():
    from pathlib import Path

    from toroidal.driveline.vehicle_file import load_driveline_toml

    setup = load_driveline_toml(Path(__file__).resolve().parents[2] / "examples" / "city_car_map.toml")
    assert setup.clamping_law == ProportionalClamping()
    assert setup.flywheel.loss == FlywheelLoss()  # the file restates the defaults
    assert setup.with_law(setup.clamping_law).flywheel.loss == FlywheelLoss()

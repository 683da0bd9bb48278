"""The optimiser on a tiny problem, and the sweep / plot-study commands end to end."""

from __future__ import annotations

import json
import math

import pandas as pd
from study_docs import cheap_document

from toroidal.cli.main import main
from toroidal.studies import study_from_dict
from toroidal.studies.optimise import PENALTY, optimise_study


def _optimise_doc():
    doc = cheap_document()
    del doc["parameter"]
    doc["study"]["metrics"] = ["optimal_efficiency", "peak_hertz_pressure_pa", "geometry", "kers"]
    doc["optimise"] = {
        "metric": "kers_boost.ftp75",
        "popsize": 3,
        "maxiter": 1,
        "seed": 2,
        "variable": [{"path": "variator.cone_angle_deg", "low": 35.0, "high": 55.0}],
        # a limit that some of the population breaks (the pressure falls with the cone angle)
        "constraint": [{"metric": "peak_hertz_pressure_pa", "upper": 3.0e9}],
    }
    return doc


def test_optimiser_respects_the_constraint_and_reports_gain_and_history(tmp_path):
    study = study_from_dict(_optimise_doc())
    result = optimise_study(study, tmp_path / "opt")
    assert result.feasible and result.constraints["peak_hertz_pressure_pa"] <= 3.0e9
    assert 35.0 <= result.optimum["variator.cone_angle_deg"] <= 55.0
    table = result.table
    feasible = table[(table.objective < PENALTY) & table["variator.cone_angle_deg"].notna()]
    assert result.optimum_metric == feasible["kers_boost.ftp75"].max(), "the best feasible design seen is reported"
    assert (table[table.objective >= PENALTY]["peak_hertz_pressure_pa"] > 3.0e9).all()
    assert math.isclose(result.gain, result.optimum_metric - result.baseline_metric, rel_tol=0, abs_tol=1e-15)
    assert len(result.history) >= 1 and result.history[-1].evaluations == result.evaluations
    summary = json.loads((tmp_path / "opt" / "optimum.json").read_text())
    assert summary["optimum"] == result.optimum
    assert len(pd.read_csv(tmp_path / "opt" / "history.csv")) == len(result.history)
    # deterministic with the seed: a rerun on the same directory recomputes nothing
    again = optimise_study(study, tmp_path / "opt", resume=True)
    assert again.computed == 0 and again.optimum == result.optimum


def test_sweep_and_plot_study_commands(tmp_path, capsys):
    path = tmp_path / "s.toml"
    path.write_text(
        '[study]\nname = "cli"\ncycles = ["ftp75"]\nmetrics = ["optimal_efficiency", "kers"]\n'
        '[options]\nratio_nodes = 3\nquadrature = [12, 12]\nfinal_multiplier_grid_step = 4.0\n'
        '[variator]\nbase = "shtv"\n'
        '[[parameter]]\npath = "variator.ratio_spread"\nvalues = [4.0, 5.0, 12.0]\n'
    )
    out = tmp_path / "out"
    assert main(["sweep", str(path), "--out", str(out), "--workers", "0", "--quiet"]) == 0
    text = capsys.readouterr().out
    assert "2 ok" in text and "1 invalid" in text, text
    table = pd.read_csv(out / "results.csv")
    assert list(table.status) == ["ok", "ok", "invalid"] and "tilt limit" in table.error[2]
    assert main(["sweep", str(path), "--out", str(out), "--workers", "0", "--quiet"]) == 2, "used directory needs --resume"
    assert main(["sweep", str(path), "--out", str(out), "--workers", "0", "--quiet", "--resume"]) == 0
    assert "computed 0, reused 2" in capsys.readouterr().out
    assert main(["plot-study", str(out)]) == 0
    assert (out / "cli.png").stat().st_size > 10_000

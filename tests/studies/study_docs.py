"""Cheap studies for the engine tests: few ratio nodes, a coarse quadrature, a coarse tau_FM grid.

A helper module, not a conftest.py: the top-level tests import ``conftest`` by name.

These tests are about scheduling, persistence and validation, not the physics, so the
numerical settings are as coarse as the core accepts (the physics is tested elsewhere).
"""

from __future__ import annotations

CHEAP_OPTIONS = {"ratio_nodes": 3, "quadrature": [12, 12], "final_multiplier_grid_step": 4.0}


def cheap_document(cone_angles=(40.0, 46.0), inertias=(0.05, 0.06, 0.07), metrics=("optimal_efficiency", "geometry", "kers")):
    """2 variator geometries x 3 flywheels on FTP-75: 6 KERS cases, 2 pairs of curves."""
    return {
        "study": {"name": "cheap", "cycles": ["ftp75"], "metrics": list(metrics)},
        "options": dict(CHEAP_OPTIONS),
        "variator": {"base": "dftv"},
        "parameter": [
            {"path": "variator.cone_angle_deg", "values": list(cone_angles)},
            {"path": "flywheel.inertia_kg_m2", "values": list(inertias)},
        ],
    }

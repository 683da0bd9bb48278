"""Shared fixtures and helpers of the test suite."""

from __future__ import annotations

from pathlib import Path

import pytest

from toroidal.variator.performance import ModelOptions
from toroidal.variator.presets import DFTV, SFTV, SHTV

REFERENCE_DIR = Path(__file__).parent / "reference_data"
REPO_ROOT = Path(__file__).resolve().parents[1]

NO_BEARINGS = ModelOptions(bearing_losses=False)


@pytest.fixture(params=[SHTV, SFTV, DFTV], ids=lambda v: v.name)
def variator(request):
    return request.param

"""Shared fixtures and helpers of the test suite."""

from __future__ import annotations

import pytest

from toroidal.variator.performance import ModelOptions
from toroidal.variator.presets import DFTV, SFTV, SHTV

NO_BEARINGS = ModelOptions(bearing_losses=False)


@pytest.fixture(params=[SHTV, SFTV, DFTV], ids=lambda v: v.name)
def variator(request):
    return request.param

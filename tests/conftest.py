"""Shared fixtures: the embedded booster and its pieces."""

from __future__ import annotations

import pytest

from flexdyn.app.vehicle import Vehicle, load_vehicle


@pytest.fixture(scope="session")
def booster() -> Vehicle:
    """The embedded booster of NASA TN D-3109 (Table I modes, Table III loop)."""
    return load_vehicle()

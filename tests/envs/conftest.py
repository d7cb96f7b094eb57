"""Options shared by the tests that hold the batched env to the scalar env."""

from __future__ import annotations

from typing import Any

import pytest


@pytest.fixture
def short_lived_field() -> dict[str, Any]:
    """Short-lived thermals on a small square (several generations per episode) drifting
    in mountain mode, with memory and a noisy climb sensor: the batch's field rows and
    nearest-thermal centres must equal the scalar env's under them. Tests add their
    episode length and what else they vary."""
    return dict(
        thermals="field",
        field_size_m=1000.0,
        field_density_per_km2=8.0,
        field_min_spacing_m=150.0,
        field_growth_s=5.0,
        field_mature_s=(3.0, 10.0),
        field_decay_s=4.0,
        start_distance_m=(0.0, 60.0),
        memory=2,
        sensor_noise_std={"climb": 0.2},
        thermal_drift="mountain",
    )

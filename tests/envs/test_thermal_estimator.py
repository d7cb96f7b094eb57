"""The thermal EKF: it finds a synthetic thermal's centre from the climb along a circle,
with the drift taken out by the wind estimate."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.thermal_estimator import EKFParams, ThermalEKF

W_MPS, R_M = 2.5, 60.0
WIND = np.array([3.0, -1.0])


def circle_and_measure(
    ekf: ThermalEKF, circles: float, seed: int, wind_known: bool = True, radius_m: float = 30.0, speed_mps: float = 13.0
) -> tuple[float, float]:
    """Circle (in the air) about a point 25 m from a Gaussian thermal that drifts with the
    wind, sampling netto once a second (noise 0.1 m/s); the filter starts 15 m ahead of
    the aircraft. Returns the centre error at the start and at the end, m."""
    rng = np.random.default_rng(seed)
    circle_centre = np.array([20.0, -15.0])
    phase = rng.uniform(0.0, 2.0 * math.pi)

    def air(t: float) -> np.ndarray:  # position in the air mass (where the thermal sits at 0, 0)
        a = phase + speed_mps * t / radius_m
        return circle_centre + radius_m * np.array([math.cos(a), math.sin(a)])

    def gps(t: float) -> np.ndarray:
        return air(t) + WIND * t

    course = phase + math.pi / 2.0
    ekf.reset(1.0, (15.0 * math.cos(course), 15.0 * math.sin(course)))
    error0 = float(np.hypot(*(air(0.0) + ekf.centre_ne_m)))
    t, end = 0.0, circles * 2.0 * math.pi * radius_m / speed_mps
    wind = WIND if wind_known else np.zeros(2)
    while t < end:
        moved = gps(t + 1.0) - gps(t) - wind
        ekf.predict(moved / 2.0, 0.5)
        netto = W_MPS * math.exp(-float(np.sum(air(t + 0.5) ** 2)) / R_M**2) + rng.normal(0.0, 0.1)
        ekf.update(netto)
        ekf.predict(moved / 2.0, 0.5)
        t += 1.0
    return error0, float(np.hypot(*(air(t) + ekf.centre_ne_m)))


@pytest.mark.parametrize("seed", range(4))
def test_converges_to_the_centre_within_10_m_in_two_circles(seed: int) -> None:
    ekf = ThermalEKF()
    error0, error = circle_and_measure(ekf, circles=2.0, seed=seed)
    assert error0 > 10.0
    assert error < min(10.0, error0 / 2.0), (error0, error)
    assert ekf.strength_mps == pytest.approx(W_MPS, abs=0.6)


def test_without_the_wind_estimate_the_drift_carries_the_estimate_away() -> None:
    # the same flight, but the aircraft's displacement not corrected for the wind: the
    # thermal seems to move at 3 m/s and the estimate lags it
    errors = [circle_and_measure(ThermalEKF(), circles=2.0, seed=s, wind_known=False)[1] for s in range(4)]
    assert max(errors) > 10.0


def test_no_samples_no_convergence() -> None:
    ekf = ThermalEKF()
    ekf.reset(1.0, (15.0, 0.0))
    for _ in range(30):
        ekf.predict((0.0, 0.0), 1.0)
    assert ekf.centre_ne_m == (15.0, 0.0)
    assert ekf.P[2, 2] > EKFParams().initial_std[2] ** 2  # only the uncertainty grew


def test_bad_parameters_name_the_field() -> None:
    with pytest.raises(ConfigError, match="measurement_std_mps"):
        EKFParams(measurement_std_mps=0.0)
    with pytest.raises(ConfigError, match="process_std"):
        EKFParams(process_std=(1.0, 2.0))

import math

import numpy as np
import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import ObservationBuilder, SensorSample, theta_rad


def sample(**kw):
    base = dict(
        airspeed_mps=15.0,
        climb_mps=1.0,
        bank_rad=math.radians(25.0),
        alpha_rad=math.radians(9.0),
        heading_rad=0.0,
        wind_north_mps=3.0,
        wind_east_mps=0.0,
    )
    base.update(kw)
    return SensorSample(**base)


def test_theta_is_zero_into_the_wind_and_grows_while_circling():
    # wind blows towards north: heading south is a headwind
    assert theta_rad(math.pi, 3.0, 0.0, 0.3) == pytest.approx(0.0)
    assert abs(theta_rad(0.0, 3.0, 0.0, 0.3)) == pytest.approx(math.pi)
    right = [theta_rad(math.pi + d, 3.0, 0.0, +0.3) for d in (0.1, 0.5, 1.0)]  # right turn: heading grows
    left = [theta_rad(math.pi - d, 3.0, 0.0, -0.3) for d in (0.1, 0.5, 1.0)]  # left turn: heading shrinks
    assert np.all(np.diff(right) > 0) and np.all(np.diff(left) > 0)
    assert right == pytest.approx(left)


def test_scaling_and_clipping():
    ob = ObservationBuilder(memory=0)
    obs = ob.reset(sample())
    assert obs.dtype == np.float32
    assert obs[0] == pytest.approx(0.0)
    assert obs[1] == pytest.approx(0.2)
    assert obs[2] == pytest.approx(0.5)
    assert obs[3] == pytest.approx(0.3)
    assert obs[5] == pytest.approx(-0.4)
    assert ob.push(sample(climb_mps=40.0))[1] == 1.0


def test_non_finite_sensors_are_reported_by_name():
    ob = ObservationBuilder()
    with pytest.raises(ValueError, match="airspeed"):
        ob.reset(sample(airspeed_mps=float("nan")))


def test_noise_uses_the_given_generator():
    ob = ObservationBuilder(memory=0, noise_std={"climb": 0.5})
    a = ob.reset(sample(), np.random.default_rng(1))
    b = ob.reset(sample(), np.random.default_rng(1))
    c = ob.reset(sample(), np.random.default_rng(2))
    assert a[1] == b[1] != c[1]
    assert a[0] == c[0]  # only the noisy variable changes
    with pytest.raises(ValueError, match="random generator"):
        ob.reset(sample())


def test_bad_builder_options():
    with pytest.raises(ConfigError, match="memory"):
        ObservationBuilder(memory=-1)
    with pytest.raises(ConfigError, match="sensor_noise_std"):
        ObservationBuilder(noise_std={"climb": -1.0})

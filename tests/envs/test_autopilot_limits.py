"""The env flies its commands within an autopilot's attitude limits, as ArduPlane does."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs.attitude import euler_from_air_path, pitch_for_alpha
from thermalsoar.envs.autopilot_limits import AttitudeLimits, euler_roll, fly_within
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.learn.sb3_vec_env import PointMassVecEnv

D = math.radians
STOCK = AttitudeLimits()  # 45, 20, -25 deg


def test_commands_within_the_limits_are_flown_unchanged():
    assert fly_within(STOCK, D(30), D(8), D(-5), "body", D(30), D(3)) == (D(30), D(8), False)
    assert fly_within(STOCK, D(30), D(8), D(-5), "wind", D(30), D(3)) == (D(30), D(8), False)


def test_a_pitch_limit_caps_the_aoa_at_the_pitch_maximum():
    gamma, roll_now = D(10.0), D(20.0)
    bank, alpha, clipped = fly_within(STOCK, D(20), D(25), gamma, "body", roll_now, D(25))
    assert clipped and bank == D(20)
    assert alpha < D(25)
    assert pitch_for_alpha(roll_now, alpha, gamma) == pytest.approx(STOCK.pitch_max_rad, abs=1e-9)


def test_a_pitch_minimum_in_a_dive_never_asks_for_more_aoa_than_the_wing_may_fly():
    _, alpha, clipped = fly_within(STOCK, 0.0, D(5), D(-70), "body", 0.0, D(-60), alpha_limit_rad=D(20))
    assert clipped and alpha == pytest.approx(D(20))


def test_the_roll_limit_is_scaled_by_the_pitch_flown_now():
    bank, alpha, clipped = fly_within(STOCK, D(50), D(5), D(-5), "body", D(44), D(10))
    assert clipped and alpha == D(5)
    assert bank == pytest.approx(D(45) * math.cos(D(10)))


def test_a_wind_axis_bank_is_clipped_to_the_euler_roll_limit():
    gamma, alpha = D(-5), D(20)
    bank, _, clipped = fly_within(STOCK, D(50), alpha, gamma, "wind", D(40), D(5))
    assert clipped
    roll = euler_from_air_path(0.0, gamma, bank, alpha)[0]
    assert roll == pytest.approx(D(45) * math.cos(D(5)), abs=D(0.3))
    assert euler_roll(D(50), alpha, gamma, "wind") > D(45)  # the wanted roll was beyond it


def hold_full_aoa(limits_deg):
    """A wings-level glider pulled to the AoA limit: the largest Euler pitch each second."""
    env = ThermalSoaringEnv(dynamics="air", autopilot_limits_deg=limits_deg, start_distance_m=(2000.0, 2000.0))
    env.reset(seed=3, options={"wind_mps": 0.0})
    pitches = []
    for _ in range(25):
        *_, terminated, truncated, _info = env.step(np.array([0.0, 1.0]))
        pitches.append(math.degrees(env._state.pitch_rad))
        if terminated or truncated:
            break
    return np.array(pitches), env.clipped_decisions


def test_the_env_holds_the_pitch_limit_where_the_policy_asks_for_more():
    free, free_clipped = hold_full_aoa(None)
    held, held_clipped = hold_full_aoa([45.0, 20.0, -25.0])
    assert free.max() > 25.0 and free_clipped == 0  # 30 deg of AoA zooms the nose up
    assert held.max() < 21.0 and held_clipped > 0


def test_autopilot_limits_are_validated_and_named():
    assert EnvConfig(autopilot_limits_deg=[45, 20, -25]).autopilot_limits() == STOCK
    assert EnvConfig().autopilot_limits() is None
    with pytest.raises(ConfigError, match="autopilot_limits_deg"):
        EnvConfig(autopilot_limits_deg=[45, 20])
    with pytest.raises(ConfigError, match=r"autopilot_limits_deg\[1\]"):
        EnvConfig(autopilot_limits_deg=[45, 120, -25])
    with pytest.raises(ConfigError, match="autopilot_limits_deg must be None for PointMassVecEnv"):
        PointMassVecEnv(2, autopilot_limits_deg=[45, 20, -25])

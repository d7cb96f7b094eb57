"""The ArduSoar-style controller: its variometer, that it flies on sensors only, that it
climbs from 20-80 m on both plants, and that it is a registered controller."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs.aero import nominal_glider, vulture_glider
from thermalsoar.envs.ardusoar import THERMAL, ArduSoarController, ArduSoarParams, still_air_sink_mps
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.metrics import steady_turn
from thermalsoar.envs.soaring_env import SENSOR_INFO_KEYS, ThermalSoaringEnv
from thermalsoar.training.policies.policy import CONTROLLERS, controller_policy, load_policy


def fly(env: ThermalSoaringEnv, policy, seed: int, wind_mps: float, sensors_only: bool = False):
    obs, info = env.reset(seed=seed, options={"wind_mps": wind_mps})
    actions = []
    while True:
        seen = {k: info[k] for k in SENSOR_INFO_KEYS} if sensors_only else info
        actions.append(policy(obs, seen))
        obs, _, terminated, truncated, info = env.step(actions[-1])
        if terminated or truncated:
            return info, np.array(actions)


@pytest.mark.parametrize("glider", [nominal_glider(), vulture_glider()], ids=lambda g: g.name)
def test_the_polar_sink_is_the_steady_state_sink(glider) -> None:
    for bank_deg, alpha_deg in ((0.0, 6.0), (30.0, 12.0), (45.0, 9.0)):
        v, _, vz, _ = steady_turn(glider, math.radians(bank_deg), math.radians(alpha_deg))
        assert still_air_sink_mps(glider, float(v), math.radians(bank_deg)) == pytest.approx(-float(vz), rel=0.01)


@pytest.mark.parametrize("dynamics", ["paper", "air"])
def test_netto_reads_still_air_as_still_and_never_triggers_there(dynamics: str) -> None:
    # far from the thermal, with the search pattern's turns and the start's phugoid
    env = ThermalSoaringEnv(dynamics=dynamics, start_distance_m=(2500.0, 2500.0), episode_s=150.0)
    controller = controller_policy("ardusoar", env.config)
    fly(env, controller, seed=1, wind_mps=2.0)
    netto = np.array([row[2] for row in controller.log[10:]])
    assert np.mean(np.abs(netto)) < 0.1 and np.max(np.abs(netto)) < 0.5
    assert all(row[1] != THERMAL for row in controller.log)


def test_it_flies_on_sensor_entries_only() -> None:
    env = ThermalSoaringEnv(start_distance_m=(20.0, 80.0), episode_s=60.0)
    full = fly(env, controller_policy("ardusoar", env.config), seed=5, wind_mps=3.0)[1]
    sensors = fly(env, controller_policy("ardusoar", env.config), seed=5, wind_mps=3.0, sensors_only=True)[1]
    np.testing.assert_array_equal(full, sensors)


def test_a_new_episode_starts_it_afresh() -> None:
    env = ThermalSoaringEnv(start_distance_m=(20.0, 80.0), episode_s=40.0)
    reused = controller_policy("ardusoar", env.config)
    fly(env, reused, seed=1, wind_mps=2.0)
    again = fly(env, reused, seed=2, wind_mps=2.0)[1]
    fresh = fly(env, controller_policy("ardusoar", env.config), seed=2, wind_mps=2.0)[1]
    np.testing.assert_array_equal(again, fresh)


def climbs(plant: str, name: str, episodes: int, episode_s: float) -> np.ndarray:
    env = ThermalSoaringEnv(plant=plant, start_distance_m=(20.0, 80.0), episode_s=episode_s)
    policy = controller_policy(name, env.config)
    out = [
        fly(env, policy, seed=100 + i, wind_mps=3.0)[0]["episode_summary"]["mean_climb_mps"] for i in range(episodes)
    ]
    env.close()
    return np.array(out)


def test_it_climbs_from_20_to_80_m_at_u3_on_the_point_mass_plant() -> None:
    # the paper's formulation: a start in the core into the wind can zoom into a loop
    # before any controller acts, so the median and the share of climbing episodes count
    ardusoar = climbs("pointmass", "ardusoar", 12, 120.0)
    circling = climbs("pointmass", "circling", 12, 120.0)
    assert np.median(ardusoar) > 0.15 and np.sum(ardusoar > 0.0) >= 9, ardusoar
    assert np.median(circling) < -0.5  # the constant circle does not stay in the drifting thermal


def test_it_climbs_from_20_to_80_m_at_u3_on_jsbsim() -> None:
    ardusoar = climbs("jsbsim", "ardusoar", 3, 100.0)
    assert np.all(ardusoar > 0.1), ardusoar


def test_it_is_a_registered_controller() -> None:
    assert "ardusoar" in CONTROLLERS
    env = ThermalSoaringEnv(plant="pointmass", glider="vulture")
    policy = load_policy("ardusoar", env.config)
    assert isinstance(policy, ArduSoarController) and policy.glider.name == "vulture"
    assert policy.limits == env.config.action_limits()


def test_bad_settings_name_the_field() -> None:
    with pytest.raises(ConfigError, match="thermal_vspeed_mps"):
        ArduSoarParams(thermal_vspeed_mps=math.inf)
    with pytest.raises(ConfigError, match="trigger_samples"):
        ArduSoarParams(trigger_samples=0)
    with pytest.raises(ConfigError, match="search_max_radius_m"):
        ArduSoarParams(search_start_radius_m=500.0, search_max_radius_m=100.0)

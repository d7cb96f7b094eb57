"""The soaring env on the JSBSim plant: same task, 6-DOF aircraft."""

import math

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from thermalsoar.envs.controllers import circling_controller
from thermalsoar.envs.soaring_env import ThermalSoaringEnv

pytestmark = pytest.mark.slow


def test_env_checkers_pass_on_jsbsim():
    env = ThermalSoaringEnv(plant="jsbsim", episode_s=20.0)
    assert env.glider.name == "vulture"
    check_env(env, skip_render_check=True)
    sb3_check_env(ThermalSoaringEnv(plant="jsbsim", episode_s=20.0), warn=True)


@pytest.mark.parametrize("wind", [0.0, 3.0])
def test_circling_controller_climbs_on_jsbsim(wind):
    env = ThermalSoaringEnv(plant="jsbsim", episode_s=120.0)
    controller = circling_controller(30.0, 12.0)
    obs, info = env.reset(seed=0, options={"wind_mps": wind,
                                           "start": {"north_m": 25.0, "east_m": 0.0, "heading_rad": math.pi / 2}})
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(controller(obs, info))
        assert reward == pytest.approx(sum(info["reward_terms"].values()))
        assert np.all(np.isfinite(obs))
        done = terminated or truncated
    summary = info["episode_summary"]
    assert summary["termination"] == "time_limit"
    assert summary["mean_climb_mps"] > 0.2
    assert summary["time_in_thermal_frac"] > 0.8


def test_jsbsim_env_is_reproducible_and_observes_its_own_state():
    def run():
        env = ThermalSoaringEnv(plant="jsbsim", episode_s=15.0)
        obs, info = env.reset(seed=5, options={"wind_mps": 2.0})
        out = [obs]
        for a in np.linspace(1.0, -0.5, 10):
            obs, _, _, _, info = env.step(np.array([a, 0.2 * a]))
            out.append(obs)
        return np.array(out), info

    a, info = run()
    b, _ = run()
    np.testing.assert_allclose(a, b)
    # the bank frame is the aircraft's own bank (lags the command through the inner loop)
    assert a[-1][2] == pytest.approx(info["bank_rad"] / math.radians(50.0), abs=1e-5)
    assert info["bank_rad"] != pytest.approx(info["commands_rad"][0], abs=1e-6)

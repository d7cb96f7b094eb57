"""The soaring env on the JSBSim plant: same task, 6-DOF aircraft."""

import math

import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from thermalsoar.envs.atmosphere import Atmosphere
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
    obs, info = env.reset(
        seed=0, options={"wind_mps": wind, "start": {"north_m": 25.0, "east_m": 0.0, "heading_rad": math.pi / 2}}
    )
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


def test_jsbsim_env_flies_in_the_configured_thermal_drift_and_wind_profile():
    # The env's thermal options reach the JSBSim plant's XML thermal: along a flight the
    # wind JSBSim applies is the env's Atmosphere's at the aircraft (mountain thermal,
    # leaning 1.3 m per m at u = 3 m/s, a log wind profile and gusts).
    env = ThermalSoaringEnv(
        plant="jsbsim",
        episode_s=40.0,
        thermal_drift="mountain",
        wind_profile="log",
        wind_ref_height_m=100.0,
        roughness_length_m=0.5,
        gust_std_mps=1.0,
        gust_period_s=5.0,
    )
    centre_north_m, _ = Atmosphere(env.config.thermal(), 3.0).centre_ne_m(env.config.start_height_m, 0.0)
    assert centre_north_m > 600.0
    controller = circling_controller(30.0, 12.0)
    obs, info = env.reset(
        seed=1,
        options={
            "wind_mps": 3.0,
            "start": {"north_m": centre_north_m + 25.0, "east_m": 0.0, "heading_rad": math.pi / 2},
        },
    )
    worst = updraft = 0.0
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(controller(obs, info))
        done = terminated or truncated
        if info["time_s"] % 5.0 < 3.5 / 120.0:
            continue  # a new gust reaches JSBSim up to 3 FDM steps late
        north, east, down = info["position_ned_m"]
        ref = env.atmosphere.wind_ned_mps(north, east, -down, info["time_s"])
        err = float(np.max(np.abs(np.array(info["wind_ned_mps"]) - ref)))
        worst = max(worst, err)
        assert err < 0.02, (info["time_s"], info["wind_ned_mps"], ref)
        updraft = max(updraft, -float(ref[2]))
    assert info["episode_summary"]["termination"] == "time_limit"
    assert updraft > 1.0
    print(f"mountain + log + gusts through the env: max wind error {worst:.4f} m/s")


def test_circling_leaves_an_anchored_thermal_in_wind_on_jsbsim():
    env = ThermalSoaringEnv(plant="jsbsim", episode_s=120.0, thermal_drift="anchored")
    controller = circling_controller(30.0, 10.0)
    final = {}
    for wind in (0.0, 4.0):
        obs, info = env.reset(
            seed=0, options={"wind_mps": wind, "start": {"north_m": 30.0, "east_m": 0.0, "heading_rad": math.pi / 2}}
        )
        done = False
        while not done:
            obs, _, terminated, truncated, info = env.step(controller(obs, info))
            done = terminated or truncated
        final[wind] = (
            info["distance_to_centre_m"],
            float(env.atmosphere.thermal_radius_m(info["height_m"])),
            info["episode_summary"],
        )
    d0, r0, summary0 = final[0.0]
    d4, r4, summary4 = final[4.0]
    assert d0 < r0 and summary0["mean_climb_mps"] > 0.2
    assert d4 > r4 and summary4["mean_climb_mps"] < 0.0

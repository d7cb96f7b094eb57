import math

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from stable_baselines3.common.env_checker import check_env as sb3_check_env

from thermalsoar.envs import ENV_ID
from thermalsoar.envs.config import PAPER_TOLERANCE, EnvConfig
from thermalsoar.envs.controllers import circling_controller
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv


def fly(env, controller, **reset_kwargs):
    obs, info = env.reset(**reset_kwargs)
    infos = [info]
    done = False
    while not done:
        obs, reward, terminated, truncated, info = env.step(controller(obs, info))
        infos.append(info)
        done = terminated or truncated
    return infos


def test_registered_with_the_nominal_configuration():
    env = gym.make(ENV_ID)
    base = env.unwrapped
    assert isinstance(base, ThermalSoaringEnv)
    assert base.config == EnvConfig()
    assert env.observation_space.shape == (6 * 9,)
    assert env.action_space.shape == (2,)
    assert base.glider.name == "nominal"


@pytest.mark.parametrize("dynamics", ["paper", "air"])
def test_gymnasium_and_sb3_checkers_pass(dynamics):
    check_env(ThermalSoaringEnv(dynamics=dynamics), skip_render_check=True)
    sb3_check_env(ThermalSoaringEnv(dynamics=dynamics), warn=True)


@pytest.mark.parametrize(("dynamics", "wind"), [("air", 0.0), ("air", 3.0), ("paper", 0.0)])
def test_circling_controller_climbs(dynamics, wind):
    env = ThermalSoaringEnv(dynamics=dynamics)
    climbs = []
    for seed, north in enumerate((10.0, 20.0, 30.0)):
        infos = fly(
            env,
            circling_controller(30.0, 12.0),
            seed=seed,
            options={"wind_mps": wind, "start": {"north_m": north, "east_m": 0.0, "heading_rad": math.pi / 2}},
        )
        summary = infos[-1]["episode_summary"]
        assert summary["termination"] == "time_limit"
        assert summary["duration_s"] == pytest.approx(200.0)
        climbs.append(summary["mean_climb_mps"])
    assert np.mean(climbs) > 0.3
    assert infos[-1]["episode_summary"]["time_in_thermal_frac"] > 0.9


def test_paper_formulation_circle_at_constant_commands_leaves_a_drifting_thermal():
    """In the paper's formulation a constant-command circle is a circle over the ground,
    so in a 3 m/s wind it falls out of the thermal that drifts with the air; in the air
    formulation the same circle stays (test above): the wind matters only in "paper"."""
    env = ThermalSoaringEnv(dynamics="paper")
    infos = fly(
        env,
        circling_controller(30.0, 12.0),
        seed=0,
        options={"wind_mps": 3.0, "start": {"north_m": 20.0, "east_m": 0.0, "heading_rad": math.pi / 2}},
    )
    summary = infos[-1]["episode_summary"]
    assert summary["time_in_thermal_frac"] < 0.5
    assert summary["mean_climb_mps"] < -0.5


def test_reward_terms_sum_to_the_reward():
    env = ThermalSoaringEnv()
    env.reset(seed=4)
    rng = np.random.default_rng(0)
    done = False
    while not done:
        _, reward, terminated, truncated, info = env.step(rng.uniform(-1, 1, 2))
        assert set(info["reward_terms"]) == {"climb", "center", "stability", "crash"}
        assert reward == pytest.approx(sum(info["reward_terms"].values()))
        assert info["reward_terms"]["center"] == pytest.approx(-info["distance_to_centre_m"] / 50.0)
        done = terminated or truncated


def test_climb_rewards_add_up_to_the_height_gained():
    env = ThermalSoaringEnv(reward_terms=("climb",))
    infos = fly(env, circling_controller(), seed=1, options={"wind_mps": 2.0})
    total = sum(i["reward_terms"]["climb"] for i in infos[1:])
    assert total == pytest.approx(infos[-1]["height_m"] - infos[0]["height_m"], rel=1e-9)
    assert all(i["reward_terms"]["center"] == 0.0 for i in infos[1:])


def test_crash_and_instability_end_the_episode_with_their_penalties():
    env = ThermalSoaringEnv(start_height_m=20.0, start_alpha_deg=0.0)
    env.reset(seed=0)
    for _ in range(200):
        _, reward, terminated, truncated, info = env.step(np.array([0.0, -1.0]))
        if terminated:
            break
    assert terminated and not truncated and info["termination"] == "crash"
    assert info["reward_terms"]["crash"] == -1000.0

    for dynamics in ("air", "paper"):
        env = ThermalSoaringEnv(start_airspeed_mps=30.0, start_flight_path_deg=0.0, dynamics=dynamics)
        env.reset(seed=0, options={"wind_mps": 0.0})
        for _ in range(20):
            _, reward, terminated, truncated, info = env.step(np.array([0.0, 1.0]))
            if terminated:
                break
        assert info["termination"] == "instability"
        assert info["reward_terms"]["stability"] == pytest.approx(-(200.0 - info["time_s"]))
        with pytest.raises(RuntimeError, match="reset"):
            env.step(np.zeros(2))


def test_seeding_makes_episodes_reproducible():
    def run(seed):
        env = ThermalSoaringEnv(gust_std_mps=1.0, sensor_noise_std={"climb": 0.2})
        obs, info = env.reset(seed=seed)
        rng = np.random.default_rng(1)
        out = [obs]
        for _ in range(30):
            obs, _, terminated, truncated, _ = env.step(rng.uniform(-1, 1, 2))
            out.append(obs)
            if terminated or truncated:  # random commands may loop: go on with a new episode
                obs, _ = env.reset()
        return np.array(out), info["wind_mps"]

    a, wind_a = run(11)
    b, wind_b = run(11)
    c, _ = run(12)
    assert wind_a == wind_b
    np.testing.assert_array_equal(a, b)
    assert not np.array_equal(a, c)


def test_actions_are_clipped_and_non_finite_actions_rejected():
    env = ThermalSoaringEnv()
    env.reset(seed=0)
    _, _, _, _, info = env.step(np.array([7.0, -3.0]))
    bank, alpha, _ = info["commands_rad"]
    assert bank == pytest.approx(math.radians(15.0))
    assert alpha == pytest.approx(math.radians(6.0 - 10.0))
    for _ in range(5):
        _, _, _, _, info = env.step(np.array([1.0, 0.0]))
    assert info["commands_rad"][0] == pytest.approx(math.radians(50.0))
    with pytest.raises(ValueError, match="finite"):
        env.step(np.array([np.nan, 0.0]))
    obs, *_ = env.step(np.array([0.0, 0.0]))  # the env is still usable
    assert np.all(np.isfinite(obs))


def test_fixed_wind_and_info_ground_truth():
    env = ThermalSoaringEnv()
    _, info = env.reset(seed=3, options={"wind_mps": 4.0})
    assert info["wind_mps"] == 4.0
    assert 80.0 <= info["distance_to_centre_m"] <= 150.0
    for _ in range(10):
        _, _, _, _, info = env.step(np.zeros(2))
    dn, de = info["relative_position_ne_m"]
    n, e, _ = info["position_ned_m"]
    assert dn == pytest.approx(n - 4.0 * info["time_s"])
    assert math.hypot(dn, de) == pytest.approx(info["distance_to_centre_m"])
    assert info["wind_ned_mps"][0] == 4.0


def test_wind_range_is_drawn_per_episode_and_curriculum_hook_changes_it():
    env = ThermalSoaringEnv(wind_range_mps=(0.0, 2.0))
    winds = [env.reset(seed=s)[1]["wind_mps"] for s in range(30)]
    assert min(winds) >= 0.0 and max(winds) <= 2.0 and np.std(winds) > 0.3
    env.set_wind_range(4.0, 6.0)
    assert all(4.0 <= env.reset(seed=s)[1]["wind_mps"] <= 6.0 for s in range(10))
    with pytest.raises(ConfigError, match="wind_range_mps"):
        env.set_wind_range(5.0, 1.0)


@pytest.mark.parametrize(
    ("options", "match"),
    [
        ({"memory": 61}, "memory"),
        ({"observation": ("airspeed", "altitude")}, "observation"),
        ({"actions": ("alpha",)}, "actions"),
        ({"bank_limit_deg": -5}, "bank_limit_deg"),
        ({"wind_range_mps": (0.0, 50.0)}, r"wind_range_mps\[1\]"),
        ({"reward_terms": ("climb", "fun")}, "reward_terms"),
        ({"episode_s": 0.0}, "episode_s"),
        ({"plant": "xplane"}, "plant"),
        ({"w_star_mps": -2.0}, "w_star_mps"),
        ({"sensor_noise_std": {"distance": 1.0}}, "sensor_noise_std"),
        ({"no_such_option": 1}, "unknown env option"),
    ],
)
def test_bad_options_name_the_option(options, match):
    with pytest.raises(ConfigError, match=match):
        ThermalSoaringEnv(**options)


def test_optional_observations_actions_and_memory():
    env = ThermalSoaringEnv(
        observation=("airspeed", "climb", "distance", "wing_updraft_diff"),
        memory=0,
        actions=("bank", "alpha", "sideslip"),
    )
    obs, _ = env.reset(seed=0, options={"start": {"north_m": 40.0, "east_m": 0.0}})
    assert obs.shape == (4,) and env.action_space.shape == (3,)
    assert obs[2] == pytest.approx((40.0 - 100.0) / 100.0, abs=1e-6)
    _, _, _, _, info = env.step(np.array([0.0, 0.0, 1.0]))
    assert info["commands_rad"][2] == pytest.approx(math.radians(5.0))
    bank_only = ThermalSoaringEnv(actions=("bank",))
    bank_only.reset(seed=0)
    _, _, _, _, info = bank_only.step(np.array([1.0]))
    assert info["commands_rad"][1] == pytest.approx(math.radians(6.0))


def test_memory_stacks_frames_newest_first():
    env = ThermalSoaringEnv(memory=2)
    obs0, _ = env.reset(seed=0)
    assert np.array_equal(obs0[:6], obs0[6:12])
    obs1, *_ = env.step(np.array([1.0, 0.0]))
    obs2, *_ = env.step(np.array([1.0, 0.0]))
    np.testing.assert_array_equal(obs2[6:12], obs1[:6])
    np.testing.assert_array_equal(obs2[12:18], obs0[:6])
    assert obs2[2] == pytest.approx(30.0 / 50.0, abs=1e-6)  # bank frame, scaled by 50 deg


def test_render_draws_the_trajectory():
    env = ThermalSoaringEnv(render_mode="rgb_array")
    env.reset(seed=0)
    for _ in range(5):
        env.step(np.zeros(2))
    image = env.render()
    assert image.ndim == 3 and image.shape[2] == 3 and image.dtype == np.uint8
    assert image.std() > 5  # not a blank canvas


def test_restating_the_plant_keeps_the_glider_and_formulation():
    """``replace(plant=...)`` with the current plant changes nothing; switching plant keeps
    what the new plant can fly (the vulture glider, the air-relative physics of JSBSim)."""
    from thermalsoar.envs.config import EnvConfig

    cfg = EnvConfig(glider="vulture", dynamics="air")
    assert cfg.replace(plant="pointmass") == cfg
    assert cfg.replace(dynamics="air") == cfg
    on_jsbsim = cfg.replace(plant="jsbsim")
    assert on_jsbsim.glider == "vulture" and on_jsbsim.dynamics is None
    back = on_jsbsim.replace(plant="pointmass")
    assert back.glider == "vulture" and back.dynamics == "air"
    nominal = EnvConfig()
    assert nominal.replace(plant="jsbsim").glider == "vulture"  # the only JSBSim glider
    assert cfg.replace(dynamics="paper").observed_velocity == "ground"
    assert cfg.differences(nominal) == {
        "glider": ("nominal", "vulture"),
        "dynamics": ("paper", "air"),
        "observed_velocity": ("ground", "air"),
        "pointmass_tolerance": (PAPER_TOLERANCE, None),
    }


def test_a_reset_wind_beyond_what_the_gliders_fly_is_refused():
    """issue 23 item 7: ``reset(options={"wind_mps": 30})`` was accepted silently."""
    from thermalsoar.envs.starts import MAX_WIND_MPS

    env = ThermalSoaringEnv()
    for wind in (30.0, -15.5):
        with pytest.raises(ConfigError, match=r"'wind_mps' must be in \[-15, 15\] m/s"):
            env.reset(seed=0, options={"wind_mps": wind})
    env.reset(seed=0, options={"wind_mps": MAX_WIND_MPS})  # the edge itself is flown
    env.close()


def test_the_info_has_exactly_the_typed_keys():
    """envs.step_info.SoaringInfo is the info's record: a reset's info has its keys but the
    reward terms, a step's adds them, the last step adds the episode summary; nothing else."""
    from thermalsoar.envs.step_info import SoaringInfo

    keys = set(SoaringInfo.__annotations__)
    env = ThermalSoaringEnv(config=EnvConfig(episode_s=3.0))
    _, info = env.reset(seed=0)
    assert set(info) == keys - {"reward_terms", "episode_summary"}
    _, _, _, _, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
    assert set(info) == keys - {"episode_summary"}
    done = False
    while not done:
        _, _, term, trunc, info = env.step(np.zeros(env.action_space.shape, dtype=np.float32))
        done = term or trunc
    assert set(info) == keys

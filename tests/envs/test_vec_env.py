"""PointMassVecEnv: env i flies exactly as ThermalSoaringEnv seeded s + i, and keeps SB3's
VecEnv contract (SB3's check_env takes single envs only, so the contract is tested here)."""

import copy
import json
import math
import pickle

import numpy as np
import pytest
from stable_baselines3.common.vec_env import VecMonitor, VecNormalize

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import theta_rad
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.step_info import StepInfo
from thermalsoar.training.learn.sb3_vec_env import PointMassVecEnv

# memory, sensor noise (its draws interleave with the gusts' and the starts' in each
# env's generator), gusts, a low start so that episodes end in every way within the test
HARD = dict(
    memory=3,
    sensor_noise_std={"climb": 0.2, "theta": 0.05},
    gust_std_mps=1.0,
    gust_period_s=7.0,
    episode_s=20.0,
    start_height_m=50.0,
    wind_range_mps=(0.0, 4.0),
)


def assert_same(a, b, path="info"):
    """Equal: floats to 1e-9 (the batch rounds differently in the last digits), the rest exactly."""
    if isinstance(a, dict):
        assert set(a) == set(b), f"{path}: keys {sorted(set(a) ^ set(b))}"
        for k in a:
            assert_same(a[k], b[k], f"{path}[{k!r}]")
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{path}[{i}]")
    elif isinstance(a, np.ndarray):
        np.testing.assert_allclose(b, a, rtol=0, atol=1e-9, err_msg=path)
    elif isinstance(a, float) and not isinstance(a, bool):
        assert b == pytest.approx(a, rel=1e-9, abs=1e-9, nan_ok=True), path
    else:
        assert a == b, path


def fly_both(options, n=3, seed=11, steps=100):
    """The vec env and n scalar envs (auto-reset like SB3's DummyVecEnv) on one random action
    sequence (beyond [-1, 1] too, to check the clipping); yields per-step pairs."""
    vec = PointMassVecEnv(n, seed=seed, **options)
    scalars = [ThermalSoaringEnv(**options) for _ in range(n)]
    obs = vec.reset()
    firsts = [env.reset(seed=seed + i) for i, env in enumerate(scalars)]
    np.testing.assert_allclose(obs, np.stack([o for o, _ in firsts]), rtol=0, atol=1e-9)
    for i, (_, info) in enumerate(firsts):
        assert_same(info, dict(vec.reset_infos[i]), f"reset_info[{i}]")
    rng = np.random.default_rng(0)
    for _ in range(steps):
        actions = rng.uniform(-1.3, 1.3, size=(n, len(vec.config.actions))).astype(np.float32)
        v_obs, v_rew, v_done, v_infos = vec.step(actions)
        expected = []
        for i, env in enumerate(scalars):
            o, r, terminated, truncated, info = env.step(actions[i])
            info = {**info, "TimeLimit.truncated": truncated and not terminated}
            if terminated or truncated:
                info["terminal_observation"] = o
                o, _ = env.reset()
            expected.append((o, r, terminated or truncated, info))
        yield (v_obs, v_rew, v_done, v_infos), expected


@pytest.mark.parametrize("dynamics", ["paper", "air"])
def test_each_env_flies_as_the_scalar_env_through_auto_resets(dynamics):
    seen = set()
    for (v_obs, v_rew, v_done, v_infos), expected in fly_both({**HARD, "dynamics": dynamics}):
        for i, (o, r, done, info) in enumerate(expected):
            np.testing.assert_allclose(v_obs[i], o, rtol=0, atol=1e-9)
            assert v_done[i] == done
            assert v_rew[i] == pytest.approx(np.float32(r), rel=1e-6, abs=1e-6)
            assert sum(v_infos[i]["reward_terms"].values()) == pytest.approx(r, rel=1e-12, abs=1e-12)
            assert_same(info, dict(v_infos[i]), f"step info[{i}]")
            if done:
                seen.add(info["termination"])
    # every way an episode ends was flown (and auto-reset) in the comparison: "paper" flies on
    # where "air" diverges (low speed) and ends on the published simulator's movement error
    last = "movement_error" if dynamics == "paper" else "diverged"
    assert seen == {"time_limit", "crash", "instability", last}, seen


@pytest.mark.parametrize("dynamics", ["paper", "air"])
def test_a_field_of_thermals_flies_as_in_the_scalar_env(dynamics, short_lived_field):
    # the shared short-lived field, with gusts: the batch's field rows and nearest-thermal
    # centres are the scalar env's
    options = dict(short_lived_field, episode_s=40.0, gust_std_mps=1.0, gust_period_s=7.0, dynamics=dynamics)
    centres = set()
    for (v_obs, _, _, v_infos), expected in fly_both(options, steps=90):
        for i, (o, _, _, info) in enumerate(expected):
            np.testing.assert_allclose(v_obs[i], o, rtol=0, atol=1e-9)
            assert_same(info, dict(v_infos[i]), f"step info[{i}]")
            centres.add(round(info["relative_position_ne_m"][0] - info["position_ned_m"][0]))
    assert len(centres) > 20  # the centre moved from thermal to thermal


def test_privileged_observations_and_air_velocity_match():
    options = dict(
        observed_velocity="air",
        memory=1,
        episode_s=12.0,
        dynamics="paper",
        observation=("airspeed", "climb", "bank", "alpha", "theta", "wind", "distance", "wing_updraft_diff"),
    )
    for (v_obs, _, _, _), expected in fly_both(options, n=2, steps=30):
        np.testing.assert_allclose(v_obs, np.stack([e[0] for e in expected]), rtol=0, atol=1e-9)


@pytest.mark.parametrize("actions", [("bank",), ("bank", "alpha", "sideslip")])
def test_other_action_sets_match(actions):
    for (v_obs, _, _, v_infos), expected in fly_both({"actions": actions, "episode_s": 15.0}, n=2, steps=20):
        np.testing.assert_allclose(v_obs, np.stack([e[0] for e in expected]), rtol=0, atol=1e-9)
        for info, (_, _, _, scalar) in zip(v_infos, expected):
            assert_same(scalar["commands_rad"], info["commands_rad"])


def test_a_diverged_flight_ends_and_resets_as_in_the_scalar_env():
    """A start at 1 m/s climbing steeply stalls out of the "air" flight model's domain at once
    (the "paper" formulation flies on, as the published simulator does)."""
    start = {"airspeed_mps": 1.0, "flight_path_rad": 1.4, "east_m": 30.0, "north_m": 0.0}
    vec = PointMassVecEnv(2, seed=3, episode_s=20.0, dynamics="air")
    vec.set_options([{"start": start}, {}])
    obs0 = vec.reset()
    env = ThermalSoaringEnv(episode_s=20.0, dynamics="air")
    first, _ = env.reset(seed=3, options={"start": start})
    _, rew, done, infos = vec.step(np.zeros((2, 2)))
    o, r, terminated, _, info = env.step(np.zeros(2))
    assert terminated and info["termination"] == "diverged"
    assert done[0] and not done[1] and infos[0]["termination"] == "diverged"
    assert rew[0] == pytest.approx(np.float32(r))
    np.testing.assert_array_equal(infos[0]["terminal_observation"], obs0[0])  # no new frame after divergence
    assert_same(info["episode_summary"], infos[0]["episode_summary"])
    # options were for the first reset only: the auto-reset starts normally
    assert vec.get_attr("atmosphere", 0)[0] is not None and vec.batch.state.airspeed_mps[0] != 1.0


def test_seed_method_gives_the_constructor_seed_semantics():
    a = PointMassVecEnv(3, seed=5)
    b = PointMassVecEnv(3)
    assert b.seed(5) == [5, 6, 7]
    first_a, first_b = a.reset(), b.reset()
    np.testing.assert_array_equal(first_a, first_b)
    np.testing.assert_array_equal(first_b[1], ThermalSoaringEnv().reset(seed=6)[0])
    second = b.reset()
    assert not np.array_equal(second, first_b)  # seeds are used once, then the generators go on
    c = PointMassVecEnv(3, seed=5)
    c.reset()
    np.testing.assert_array_equal(c.reset(), second)


def test_vec_env_contract():
    n = 4
    env = PointMassVecEnv(n, seed=0)
    assert env.num_envs == n and env.observation_space.shape == (54,) and env.action_space.shape == (2,)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros((n, 2)))
    obs = env.reset()
    assert obs.shape == (n, 54) and obs.dtype == np.float32 and env.observation_space.contains(obs[0])
    env.step_async(np.zeros((n, 2)))
    obs, rew, done, infos = env.step_wait()
    assert obs.shape == (n, 54) and rew.shape == (n,) and rew.dtype == np.float32
    assert done.dtype == bool and len(infos) == n and all(isinstance(i, dict) for i in infos)
    with pytest.raises(RuntimeError, match="step_async"):
        env.step_wait()
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros((n, 3)))
    bad = np.zeros((n, 2))
    bad[2, 1] = np.nan
    with pytest.raises(ValueError, match=r"finite.*\[2\]"):
        env.step(bad)
    # curriculum hooks, attributes
    env.env_method("set_wind_range", 5.0, 5.0)
    env.env_method("set_start_distance", 10.0, 20.0, indices=[0, 1])
    assert env.get_attr("wind_range_mps") == [(5.0, 5.0)] * n
    assert env.get_attr("start_distance_m", indices=[1, 2]) == [(10.0, 20.0), env.config.start_distance_m]
    env.reset()
    assert env.get_attr("wind_mps") == [5.0] * n
    assert all(10.0 <= i["distance_to_centre_m"] <= 20.0 for i in env.reset_infos[:2])
    with pytest.raises(ConfigError, match="wind_range_mps"):
        env.env_method("set_wind_range", 4.0, 1.0)
    env.set_attr("note", "x", indices=1)
    assert env.get_attr("note", indices=[1]) == ["x"] and not env.has_attr("note")
    with pytest.raises(AttributeError):
        env.get_attr("no_such_attribute")
    assert env.env_is_wrapped(VecMonitor) == [False] * n
    env.set_options({"wind_mps": 2.0})
    env.reset()
    assert env.get_attr("wind_mps") == [2.0] * n
    with pytest.warns(UserWarning, match="render_mode"):
        assert env.render() is None  # render_mode None, as ThermalSoaringEnv's default
    env.close()


def test_sb3_wrappers_see_episodes():
    env = VecNormalize(VecMonitor(PointMassVecEnv(2, seed=1, episode_s=5.0)), norm_obs=False)
    env.reset()
    for _ in range(5):
        _, rew, done, infos = env.step(np.zeros((2, 2)))
    assert done.all()
    for info in infos:
        assert info["episode"]["l"] == 5 and info["episode_summary"]["duration_s"] == pytest.approx(5.0)
        assert info["TimeLimit.truncated"] and info["terminal_observation"].shape == (54,)


def test_step_infos_are_filled_on_first_use_and_behave_as_dicts():
    env = PointMassVecEnv(2, seed=2)
    env.reset()
    _, _, _, infos = env.step(np.zeros((2, 2)))
    info = infos[0]
    assert isinstance(info, StepInfo) and info._frame is not None
    assert info.get("episode") is None and "episode_summary" not in info and info._frame is not None
    assert info["termination"] is None and info._frame is None  # now filled
    _, _, _, again = env.step(np.zeros((2, 2)))
    assert again[0] != again[1] and again[0] == dict(again[0]) and again[1] == again[1]
    plain = dict(infos[1])
    assert plain == infos[1] and {**infos[1]} == plain and len(plain) == 18
    assert json.loads(json.dumps(plain))["height_m"] == pytest.approx(plain["height_m"])
    for clone in (pickle.loads(pickle.dumps(infos[1])), copy.deepcopy(infos[1]), copy.copy(infos[1])):
        assert type(clone) is dict and clone == plain
    late = env.step(np.zeros((2, 2)))[3][0]
    env.reset()  # an unread info keeps its own step's values
    assert late["time_s"] == pytest.approx(3.0)


def test_theta_array_matches_the_scalar_theta():
    rng = np.random.default_rng(4)
    heading, bank = rng.uniform(-7, 7, 200), rng.uniform(-1, 1, 200)
    wind_n = np.where(rng.random(200) < 0.2, 0.0, rng.uniform(-5, 5, 200))
    expected = [theta_rad(h, w, 0.0, b) for h, w, b in zip(heading, wind_n, bank)]
    np.testing.assert_allclose(theta_rad(heading, wind_n, np.zeros(200), bank), expected, atol=1e-12)


def test_bad_options_name_the_option():
    with pytest.raises(ConfigError, match="n_envs"):
        PointMassVecEnv(0)
    with pytest.raises(ConfigError, match="plant"):
        PointMassVecEnv(2, plant="jsbsim")
    with pytest.raises(ConfigError, match="plant_options"):
        PointMassVecEnv(2, plant_options={"step_s": 0.05})
    with pytest.raises(ConfigError, match="unknown env option"):
        PointMassVecEnv(2, wind_speed=3.0)
    assert math.isnan(PointMassVecEnv(1).get_attr("wind_mps")[0])  # before the first reset


def test_every_env_diverging_in_one_step_ends_them_all_cleanly():
    """With one env (as the off-policy learners run) or all envs diverging at once, the
    step records nothing and ends every episode as diverged."""
    start = {"airspeed_mps": 1.0, "flight_path_rad": 1.4, "east_m": 30.0, "north_m": 0.0}
    for n in (1, 2):
        vec = PointMassVecEnv(n, seed=3, episode_s=20.0, dynamics="air")
        vec.set_options([{"start": start}] * n)
        vec.reset()
        _, _, done, infos = vec.step(np.zeros((n, 2)))
        assert done.all() and all(i["termination"] == "diverged" for i in infos)

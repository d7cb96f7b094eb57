"""ThermalSoaringVectorEnv, the env id's vector entry point: make_vec returns it, env i
flies as ThermalSoaringEnv seeded s + i, and its outputs (infos included, in gymnasium's
dict form) equal those of gymnasium's own SyncVectorEnv of scalar envs in SAME_STEP
autoreset mode. Gymnasium 1.4 has no checker for vector envs, so env_checker's checks
(reset and step determinism, data not reused, spaces) are done here by hand."""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
import pytest
from gymnasium.utils.env_checker import data_equivalence
from gymnasium.vector import AutoresetMode, SyncVectorEnv

from thermalsoar.envs import ENV_ID
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.vector_env import ThermalSoaringVectorEnv

# as tests/envs/test_vec_env.py: memory, sensor noise, gusts and a low start, so that
# episodes end in every way (crash, instability, time limit...) within the test
HARD = dict(
    memory=3,
    sensor_noise_std={"climb": 0.2, "theta": 0.05},
    gust_std_mps=1.0,
    gust_period_s=7.0,
    episode_s=20.0,
    start_height_m=50.0,
    wind_range_mps=(0.0, 4.0),
)


def make(n: int, **options: Any) -> ThermalSoaringVectorEnv:
    env = gym.make_vec(ENV_ID, num_envs=n, vectorization_mode="vector_entry_point", **options)
    assert isinstance(env, ThermalSoaringVectorEnv)
    return env


def assert_same(a: Any, b: Any, path: str = "infos") -> None:
    """Equal: the same keys, masks, dtypes and shapes; floats to 1e-9 (the batch rounds
    differently in the last digits), the rest exactly."""
    if isinstance(a, dict):
        assert set(a) == set(b), f"{path}: keys {sorted(set(a) ^ set(b))}"
        for k in a:
            assert_same(a[k], b[k], f"{path}[{k!r}]")
    elif isinstance(a, np.ndarray):
        assert isinstance(b, np.ndarray) and a.shape == b.shape and a.dtype == b.dtype, path
        if a.dtype == object:
            for i, (x, y) in enumerate(zip(a, b)):
                assert_same(x, y, f"{path}[{i}]")
        elif a.dtype.kind == "f":
            np.testing.assert_allclose(b, a, rtol=0, atol=1e-9, err_msg=path)
        else:
            np.testing.assert_array_equal(b, a, err_msg=path)
    elif isinstance(a, (tuple, list)):
        assert len(a) == len(b), path
        for i, (x, y) in enumerate(zip(a, b)):
            assert_same(x, y, f"{path}[{i}]")
    elif isinstance(a, float):
        assert b == pytest.approx(a, rel=1e-9, abs=1e-9, nan_ok=True), path
    else:
        assert a == b, path


def fly_both(options: dict[str, Any], n: int = 3, seed: int = 11, steps: int = 100):
    """The vector env and gymnasium's SyncVectorEnv of n scalar envs (same-step autoreset)
    on one random action sequence (beyond [-1, 1] too); yields the two step results."""
    vec = make(n, **options)
    sync = SyncVectorEnv(
        [lambda: ThermalSoaringEnv(**options) for _ in range(n)], autoreset_mode=AutoresetMode.SAME_STEP
    )
    (v_obs, v_infos), (s_obs, s_infos) = vec.reset(seed=seed), sync.reset(seed=seed)
    np.testing.assert_allclose(v_obs, s_obs, rtol=0, atol=1e-9)
    assert v_obs.dtype == s_obs.dtype == np.float32
    assert_same(s_infos, v_infos, "reset infos")
    rng = np.random.default_rng(0)
    for _ in range(steps):
        actions = rng.uniform(-1.3, 1.3, size=(n, len(vec.config.actions))).astype(np.float32)
        yield vec.step(actions), sync.step(actions)


@pytest.mark.parametrize("dynamics", ["paper", "air"])
def test_each_env_flies_as_the_scalar_env_seeded_s_plus_i(dynamics: str) -> None:
    seen: set[str] = set()
    for (v_obs, v_rew, v_term, v_trunc, v_infos), (s_obs, s_rew, s_term, s_trunc, s_infos) in fly_both(
        {**HARD, "dynamics": dynamics}
    ):
        np.testing.assert_allclose(v_obs, s_obs, rtol=0, atol=1e-9)
        np.testing.assert_allclose(v_rew, s_rew, rtol=1e-12, atol=1e-12)
        assert v_rew.dtype == np.float64 and v_term.dtype == v_trunc.dtype == np.bool_
        np.testing.assert_array_equal(v_term, s_term)
        np.testing.assert_array_equal(v_trunc, s_trunc)
        # the final observations and infos of the ended episodes, the new episodes' reset infos
        assert_same(s_infos, v_infos, "step infos")
        ended = np.flatnonzero(v_term | v_trunc)
        assert (ended.size > 0) == ("final_obs" in v_infos)
        for i in ended.tolist():
            assert v_infos["_final_obs"][i] and v_infos["_final_info"][i]
            seen.add(v_infos["final_info"]["termination"][i])
            assert v_trunc[i] == (v_infos["final_info"]["termination"][i] == "time_limit")
            if "reward_terms" in v_infos:  # the top level is the new episode's reset info
                assert not v_infos["_reward_terms"][i]
    last = "movement_error" if dynamics == "paper" else "diverged"
    assert seen == {"time_limit", "crash", "instability", last}, seen


def test_a_field_of_thermals_and_privileged_observations_match(short_lived_field: dict) -> None:
    field = dict(
        short_lived_field,
        episode_s=30.0,
        actions=("bank", "alpha", "sideslip"),
        observation=("airspeed", "climb", "bank", "alpha", "theta", "wind", "distance", "wing_updraft_diff"),
    )
    ended = 0
    for (v_obs, _, v_term, v_trunc, v_infos), (s_obs, *_, s_infos) in fly_both(field, n=2, steps=40):
        np.testing.assert_allclose(v_obs, s_obs, rtol=0, atol=1e-9)
        assert_same(s_infos, v_infos, "step infos")
        ended += int((v_term | v_trunc).sum())
    assert ended > 0


def test_every_env_ending_in_one_step_is_reported_as_sync_vector_env_does() -> None:
    """All episodes hit the time limit together: no env has reward terms at the top level."""
    ends = 0
    for (_, _, term, trunc, v_infos), (*_, s_infos) in fly_both({"episode_s": 5.0}, n=2, steps=11):
        assert_same(s_infos, v_infos, "step infos")
        if trunc.all():
            ends += 1
            assert "reward_terms" not in v_infos and not term.any()
    assert ends == 2


def test_reward_terms_sum_to_the_reward() -> None:
    n, checked = 3, 0
    for (_, rew, term, trunc, infos), _ in fly_both(HARD, n=n, steps=40):
        for i in range(n):
            ended = term[i] or trunc[i]
            where = infos["final_info"] if ended else infos
            terms = where["reward_terms"]
            assert where["_reward_terms"][i]
            assert sum(terms[k][i] for k in terms if not k.startswith("_")) == pytest.approx(rew[i], abs=1e-12)
            checked += 1
    assert checked == 40 * n


def test_make_vec_gives_the_vector_env_and_sync_still_the_scalar_envs() -> None:
    env = make(4, episode_s=5.0)
    scalar = ThermalSoaringEnv(episode_s=5.0)
    assert env.num_envs == 4 and env.metadata["autoreset_mode"] == AutoresetMode.SAME_STEP
    assert env.single_observation_space == scalar.observation_space
    assert env.single_action_space == scalar.action_space
    assert env.observation_space.shape == (4, 54) and env.action_space.shape == (4, 2)
    assert env.spec is not None and env.spec.id == ENV_ID and env.config.episode_s == 5.0
    assert isinstance(gym.make_vec(ENV_ID, num_envs=2), ThermalSoaringVectorEnv)  # the default mode
    sync = gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="sync")
    assert isinstance(sync, SyncVectorEnv)
    env.close()
    sync.close()
    assert env.closed


@pytest.mark.parametrize(
    "options, reason",
    [
        ({"plant": "jsbsim"}, "plant must be 'pointmass'"),
        ({"autopilot_limits_deg": [45, 20, -25]}, "autopilot_limits_deg must be None"),
    ],
)
def test_a_config_the_batch_refuses_names_the_reason(options: dict[str, Any], reason: str) -> None:
    with pytest.raises(ConfigError, match=reason) as caught:
        gym.make_vec(ENV_ID, num_envs=2, vectorization_mode="vector_entry_point", **options)
    assert "vectorization_mode='sync'" in str(caught.value)


def test_bad_arguments_name_the_argument() -> None:
    with pytest.raises(ConfigError, match="num_envs"):
        make(0)
    with pytest.raises(ConfigError, match="render_mode"):
        make(2, render_mode="rgb_array")
    with pytest.raises(ConfigError, match="unknown env option"):
        make(2, wind_speed=3.0)
    env = make(2)
    with pytest.raises(RuntimeError, match="reset"):
        env.step(np.zeros((2, 2)))
    env.reset(seed=0)
    with pytest.raises(ValueError, match="shape"):
        env.step(np.zeros((2, 3)))
    with pytest.raises(ConfigError, match="unknown reset option"):
        env.reset(options={"reset_mask": np.ones(2, dtype=bool)})


def test_reset_and_step_are_deterministic_and_return_fresh_data() -> None:
    """env_checker's check_reset_seed_determinism, check_step_determinism and
    check_returned_data_not_reused, for a vector env."""
    a, b = make(3, **HARD), make(3, **HARD)
    first_a, first_b = a.reset(seed=123), b.reset(seed=123)
    assert data_equivalence(first_a, first_b, exact=True)
    assert a.observation_space.contains(first_a[0])
    again = a.reset(seed=123)
    assert data_equivalence(first_a, again, exact=True) and again[0] is not first_a[0]
    assert not data_equivalence(a.reset()[0], first_a[0])  # no seed: the generators go on
    b.reset(seed=123)
    a.reset(seed=123)
    a.action_space.seed(1)
    actions = [a.action_space.sample() for _ in range(25)]
    previous = None
    for act in actions:
        step_a, step_b = a.step(act), b.step(act)
        assert data_equivalence(step_a, step_b, exact=True)
        assert a.observation_space.contains(step_a[0])
        assert previous is None or step_a[0] is not previous
        previous = step_a[0]
    # a list of seeds: env i seeded with seeds[i], as the scalar env
    obs, _ = a.reset(seed=[7, 3, 9])
    np.testing.assert_array_equal(obs[1], ThermalSoaringEnv(**HARD).reset(seed=3)[0])


def test_options_curriculum_hooks_and_gymnasium_wrappers() -> None:
    env = make(3, episode_s=5.0)
    env.reset(seed=0, options={"wind_mps": 2.0})
    assert env.get_attr("wind_mps") == [2.0] * 3
    assert env.call("set_wind_range", 5.0, 5.0) == (None,) * 3
    assert env.call("wind_range_mps") == ((5.0, 5.0),) * 3
    env.reset()
    assert env.call("wind_mps") == (5.0,) * 3
    stats = gym.wrappers.vector.RecordEpisodeStatistics(make(2, episode_s=5.0))
    stats.reset(seed=1)
    for _ in range(5):
        _, _, _, trunc, infos = stats.step(np.zeros((2, 2)))
    assert trunc.all() and list(infos["episode"]["l"]) == [5, 5]
    np.testing.assert_allclose(infos["final_info"]["episode_summary"]["duration_s"], 5.0)

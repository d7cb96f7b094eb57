"""Residual agents: a learned correction on top of the ArduSoar-style controller."""

from __future__ import annotations

import numpy as np
import pytest

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.config import from_dict
from thermalsoar.training.episodes import run_episode
from thermalsoar.training.policies.policy import controller_policy
from thermalsoar.training.policies.residual import (
    N_STATE_FEATURES,
    BaseFeatures,
    ResidualPolicy,
    n_features,
    residual_action,
)

OPTIONS = {
    "glider": "vulture",
    "dynamics": "air",
    "alpha_limit_deg": 20.0,
    "episode_s": 60.0,
    "start_distance_m": (80.0, 150.0),
    "wind_range_mps": (3.0, 3.0),
}
RESIDUAL_RUN = {
    "name": "tiny_residual",
    "seed": 4,
    "n_envs": 4,
    "vec_env": "batched",
    "checkpoint_every": 512,
    "residual": {"base": "ardusoar", "scale": 1.0, "action_std": 0.2},
    "algorithm": {"name": "ppo", "actor": [16, 16], "critic": [16, 16], "n_steps": 64, "batch_size": 64, "n_epochs": 1},
    "env": {k: list(v) if isinstance(v, tuple) else v for k, v in OPTIONS.items()},
    "curriculum": [{"u_min": 0, "u_max": 6, "steps": 512}],
    "monitor": {"every": 256, "episodes": 1, "wind_mps": 3.0},
}


def _zero(observation, info):
    return np.zeros(2, dtype=np.float32)


def test_residual_action_adds_the_scaled_correction_within_the_limits():
    base = np.array([0.5, -0.9], dtype=np.float32)
    np.testing.assert_allclose(residual_action(base, np.array([0.2, 0.2]), 0.5), [0.6, -0.8], atol=1e-6)
    np.testing.assert_allclose(residual_action(base, np.array([3.0, -1.0]), 1.0), [1.0, -1.0])  # clipped


def test_an_untrained_residual_agent_flies_exactly_as_its_base():
    env = ThermalSoaringEnv(**OPTIONS)
    residual = ResidualPolicy(_zero, "ardusoar", 1.0, env.config)
    base = controller_policy("ardusoar", env.config)
    a, traj_a = run_episode(env, residual, seed=7)
    b, traj_b = run_episode(env, base, seed=7)
    assert a["mean_climb_mps"] == b["mean_climb_mps"]
    np.testing.assert_array_equal(np.asarray(traj_a["height_m"]), np.asarray(traj_b["height_m"]))


def test_the_network_sees_the_observation_then_the_base_features():
    env = ThermalSoaringEnv(**OPTIONS)
    seen = []

    def network(observation, info):
        seen.append(np.array(observation))
        return np.array([1.0, 0.0], dtype=np.float32)  # always bank further right

    run_episode(env, ResidualPolicy(network, "ardusoar", 0.5, env.config), seed=3)
    n_obs = env.observation_space.shape[0]
    assert all(s.shape == (n_obs + n_features(env.config),) for s in seen)
    modes = np.array([s[n_obs + 2 : n_obs + 5] for s in seen])
    assert np.all(modes.sum(axis=1) == 1.0)  # one mode at a time
    assert N_STATE_FEATURES == 6


def test_the_thermal_estimate_is_given_in_the_aircraft_frame():
    """Flying north with the centre 50 m east: right of the aircraft, not ahead."""
    config = EnvConfig(**OPTIONS)
    features = BaseFeatures("ardusoar", config)
    c = features.controller
    c.mode = "thermal"
    c.ekf.reset(2.0, (0.0, 50.0))
    c.decide = lambda info: (0.0, 0.1)  # the step's decision is not what is tested
    info = {"commands_rad": (0.0, 0.1, 0.0), "heading_rad": 0.0}
    _, f = features(np.zeros(54), info)
    state = f[2:]
    assert state[1] == 1.0  # thermal mode
    assert state[3] == pytest.approx(0.0, abs=1e-6) and state[4] == pytest.approx(0.5)
    info["heading_rad"] = np.pi / 2  # flying east: the centre is ahead
    _, f = features(np.zeros(54), info)
    assert f[2 + 3] == pytest.approx(0.5) and f[2 + 4] == pytest.approx(0.0, abs=1e-6)
    assert f[2 + 5] == pytest.approx(c.ekf.strength_mps / 5.0)


def test_residual_vec_env_augments_observations_and_terminal_observations():
    from thermalsoar.training.learn.residual_vec_env import ResidualVecEnv
    from thermalsoar.training.learn.sb3_vec_env import PointMassVecEnv

    options = dict(OPTIONS, episode_s=12.0)
    raw = PointMassVecEnv(2, seed=5, **options)
    env = ResidualVecEnv(raw, "ardusoar", 1.0, raw.config)
    n = raw.observation_space.shape[0] + n_features(raw.config)
    obs = env.reset()
    assert obs.shape == (2, n) and env.observation_space.shape == (n,)
    ended = False
    for _ in range(13):
        obs, _, dones, infos = env.step(np.zeros((2, 2), dtype=np.float32))
        assert obs.shape == (2, n)
        for i in np.flatnonzero(dones):
            ended = True
            assert infos[i]["terminal_observation"].shape == (n,)
            assert env.bases[i].controller.log[-1][0] == 0.0  # the base restarted on the new episode
    assert ended


def test_residual_vec_env_with_zero_corrections_flies_as_the_base():
    from thermalsoar.training.learn.residual_vec_env import ResidualVecEnv
    from thermalsoar.training.learn.sb3_vec_env import PointMassVecEnv

    raw = PointMassVecEnv(1, seed=9, **OPTIONS)
    env = ResidualVecEnv(raw, "ardusoar", 1.0, raw.config)
    env.reset()
    twin = PointMassVecEnv(1, seed=9, **OPTIONS)
    base = controller_policy("ardusoar", twin.config)
    twin_obs = twin.reset()
    info = twin.reset_infos[0]
    for _ in range(30):
        obs, *_ = env.step(np.zeros((1, 2), dtype=np.float32))
        twin_obs, _, _, infos = twin.step(base(twin_obs[0], info)[None, :])
        info = infos[0]
        np.testing.assert_array_equal(obs[0, : twin_obs.shape[1]], twin_obs[0])


@pytest.mark.parametrize(
    ("change", "field"),
    [
        ({"residual": {"scale": 0.0}}, "residual.scale"),
        ({"residual": {"base": "circling"}}, "residual.base"),
        ({"residual": {"action_std": -1}}, "residual.action_std"),
        ({"residual": {"bias": 1}}, "bias"),
        ({"algorithm": {"name": "ddpg"}}, "PPO"),
    ],
)
def test_residual_config_errors_name_the_field(change, field):
    data = {**RESIDUAL_RUN, **change}
    with pytest.raises(ConfigError, match=field):
        from_dict(data)


def _trained_run(tmp_path):
    """The tiny residual run, trained in ``tmp_path / "run"``: (its config, its folder)."""
    from thermalsoar.training.config import save_config
    from thermalsoar.training.learn.train import train

    cfg = from_dict(RESIDUAL_RUN)
    run = tmp_path / "run"
    run.mkdir()
    save_config(cfg, run / "config.yaml")
    train(cfg, run, progress=False)
    return cfg, run


@pytest.mark.slow
def test_a_trained_residual_agent_is_loaded_flown_and_exported(tmp_path):
    from thermalsoar.training.policies.export import export_onnx
    from thermalsoar.training.policies.onnx_policy import OnnxPolicy
    from thermalsoar.training.policies.policy import load_policy

    cfg, run = _trained_run(tmp_path)
    env = ThermalSoaringEnv(**cfg.env_options())
    # the monitor's first row, before any update, is the base's own climb on its episode
    import csv

    first = next(csv.DictReader((run / "learning_curve.csv").open()))
    base_row, _ = run_episode(
        env, controller_policy("ardusoar", env.config), seed=cfg.monitor.seed, options={"wind_mps": 3.0}
    )
    assert float(first["climb_mean_mps"]) == pytest.approx(base_row["mean_climb_mps"])

    policy = load_policy(str(run / "model.zip"), env.config)
    assert isinstance(policy, ResidualPolicy)
    onnx = tmp_path / "residual.onnx"
    meta = export_onnx(run / "model.zip", onnx)
    assert meta["residual"] == {"base": "ardusoar", "scale": 1.0}
    assert OnnxPolicy(onnx).residual == meta["residual"]
    exported = load_policy(str(onnx), env.config)
    assert isinstance(exported, ResidualPolicy)
    from thermalsoar.hil.policy import load_agent as bridge_policy

    flown, _, description = bridge_policy(str(onnx))  # what the MAVLink bridge flies
    assert isinstance(flown, ResidualPolicy) and "residual agent on the ardusoar controller" in description
    a, _ = run_episode(env, policy, seed=11)
    b, _ = run_episode(env, exported, seed=11)
    assert a["mean_climb_mps"] == pytest.approx(b["mean_climb_mps"], abs=1e-3)


@pytest.mark.slow
def test_a_residual_run_resumes(tmp_path):
    import json

    from thermalsoar.training import cli

    cfg, run = _trained_run(tmp_path)
    assert cli.main(["train", "--resume", str(run), "--total-steps", "1024", "--no-progress"]) == 0
    state = json.loads((run / "checkpoints" / "state.json").read_text())
    assert state["num_timesteps"] == 1024
    from stable_baselines3 import PPO

    model = PPO.load(run / "model.zip", device="cpu")
    assert model.observation_space.shape == (54 + n_features(cfg.env_config()),)


def test_the_shipped_residual_agent_senses_only_what_an_aircraft_measures():
    """search_residual flies over MAVLink from its ONNX file as from its zip, sees no
    privileged channel, and its search results are paired with its own base."""
    import json
    from pathlib import Path

    from thermalsoar.envs.observation import NOMINAL_VARIABLES
    from thermalsoar.training.config import load_config
    from thermalsoar.training.policies.policy import load_policy

    agent = Path(__file__).resolve().parents[3] / "training" / "agents" / "search_residual"
    cfg = load_config(agent / "config.yaml")
    assert cfg.residual is not None and cfg.residual.base == "ardusoar"
    assert set(cfg.env_config().observation) <= set(NOMINAL_VARIABLES)
    env = ThermalSoaringEnv(**{**cfg.env_options(), "episode_s": 30.0})
    a, _ = run_episode(env, load_policy(str(agent / "model.zip"), env.config), seed=2)
    b, _ = run_episode(env, load_policy(str(agent / "policy.onnx"), env.config), seed=2)
    assert a["mean_climb_mps"] == pytest.approx(b["mean_climb_mps"], abs=1e-3)
    for folder in ("search_task", "search_task_jsbsim", "field_jsbsim"):
        saved = json.loads((agent / folder / "search_eval.json").read_text())
        assert {p["reference"] for p in saved["paired"]} == {"ardusoar"}
        assert "search_residual" in {p["source"] for p in saved["paired"]}

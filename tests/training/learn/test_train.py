from __future__ import annotations

import contextlib
import csv
import json
import pickle
from pathlib import Path

import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training import cli
from thermalsoar.training.config import from_dict, load_config


@pytest.mark.slow
def test_tiny_run_writes_everything(tiny_run):
    for name in (
        "config.yaml",
        "model.zip",
        "summary.json",
        "learning_curve.csv",
        "learning_curve.png",
        "checkpoints/state.json",
    ):
        assert (tiny_run / name).is_file(), name
    assert any((tiny_run / "tb").rglob("events.out.tfevents*"))
    state = json.loads((tiny_run / "checkpoints" / "state.json").read_text())
    assert state["num_timesteps"] == 1200
    assert (tiny_run / "checkpoints" / state["model"]).is_file()
    assert (tiny_run / "checkpoints" / state["replay_buffer"]).is_file()
    assert state["curriculum"]["index"] == 1  # the second stage started at 600 steps
    summary = json.loads((tiny_run / "summary.json").read_text())
    assert summary["simulated_s"] == 1200
    assert not list((tiny_run / "checkpoints").glob(".*tmp"))  # temp files renamed away


@pytest.mark.slow
def test_best_model_is_the_best_monitored_policy(tiny_run):
    from stable_baselines3 import DDPG

    rows = list(csv.DictReader((tiny_run / "learning_curve.csv").open()))
    best = json.loads((tiny_run / "best_model.json").read_text())
    assert best["climb_mean_mps"] == pytest.approx(max(float(r["climb_mean_mps"]) for r in rows))
    assert int(best["step"]) in [int(r["step"]) for r in rows]
    DDPG.load(tiny_run / "best_model.zip", device="cpu")  # a loadable policy


@pytest.mark.slow
def test_resume_continues_the_counters(tiny_run, tmp_path):
    import shutil

    run = tmp_path / "resumed"
    shutil.copytree(tiny_run, run)
    rows_before = len(list(csv.DictReader((run / "learning_curve.csv").open())))
    assert cli.main(["train", "--resume", str(run), "--total-steps", "1700", "--no-progress"]) == 0
    state = json.loads((run / "checkpoints" / "state.json").read_text())
    assert state["num_timesteps"] == 1700
    assert state["episodes"] > 0
    assert state["curriculum"]["index"] == 1 and state["curriculum"]["stage_start_step"] == 600
    rows = list(csv.DictReader((run / "learning_curve.csv").open()))
    assert len(rows) > rows_before and int(rows[-1]["step"]) == 1700
    assert load_config(run / "config.yaml").total_steps == 1700
    from stable_baselines3 import DDPG

    assert DDPG.load(run / "model.zip").num_timesteps == 1700


def test_cli_requires_config_or_resume(capsys):
    assert cli.main(["train"]) == 2
    assert "CONFIG" in capsys.readouterr().err


def test_cli_reports_config_errors(tmp_path, capsys):
    (tmp_path / "bad.yaml").write_text("algorithm: {name: a2c}\n")
    assert cli.main(["train", str(tmp_path / "bad.yaml"), "--out", str(tmp_path)]) == 2
    assert "algorithm.name" in capsys.readouterr().err


def test_resume_without_checkpoint_is_a_clear_error(tmp_path, tiny_dict):
    from thermalsoar.training.config import save_config
    from thermalsoar.training.learn.train import train

    save_config(from_dict(tiny_dict), tmp_path / "config.yaml")
    with pytest.raises(ConfigError, match=r"state\.json"):
        train(from_dict(tiny_dict), tmp_path, resume=True, progress=False)


@pytest.mark.slow
@pytest.mark.parametrize("algo", ["sac", "td3", "ppo"])
def test_other_algorithms_train(tmp_path, tiny_dict, algo):
    from thermalsoar.training.learn.train import train

    tiny_dict["algorithm"] = {**tiny_dict["algorithm"], "name": algo, "n_steps": 64, "batch_size": 32}
    tiny_dict["curriculum"] = [{"u_min": 0, "u_max": 2, "steps": 300}]
    tiny_dict["monitor"] = None
    tiny_dict["n_envs"] = 2 if algo == "ppo" else 1
    tiny_dict["vec_env"] = "subproc"  # the inter-process path (auto picks batched for the point-mass plant)
    summary = train(from_dict(tiny_dict), tmp_path, progress=False)
    assert summary["num_timesteps"] >= 300
    assert (tmp_path / "model.zip").is_file()
    has_buffer = json.loads((tmp_path / "checkpoints" / "state.json").read_text())["replay_buffer"] is not None
    assert has_buffer == (algo != "ppo")


@pytest.mark.slow
def test_ppo_with_linear_lr_and_reward_normalization_resumes(tmp_path, tiny_dict):
    from stable_baselines3 import PPO

    from thermalsoar.training.config import LinearSchedule
    from thermalsoar.training.learn.train import train

    tiny_dict["algorithm"] = {
        "name": "ppo",
        "actor": [16, 16],
        "critic": [16, 16],
        "n_steps": 64,
        "batch_size": 32,
        "n_epochs": 2,
        "learning_rate": 1e-3,
        "lr_schedule": "linear",
        "normalize_reward": True,
    }
    tiny_dict.update(n_envs=2, checkpoint_every=256, monitor=None, curriculum=[{"u_min": 0, "u_max": 2, "steps": 512}])
    cfg = from_dict(tiny_dict)
    train(cfg, tmp_path, progress=False)
    state = json.loads((tmp_path / "checkpoints" / "state.json").read_text())
    assert state["vec_normalize"] and (tmp_path / "checkpoints" / state["vec_normalize"]).is_file()
    model = PPO.load(tmp_path / "model.zip", device="cpu")
    assert model.lr_schedule(1.0) == pytest.approx(1e-3) and model.lr_schedule(0.25) == pytest.approx(2.5e-4)
    assert LinearSchedule(1e-3)(-0.1) == 0.0

    def return_count(state: dict) -> float:
        with (tmp_path / "checkpoints" / state["vec_normalize"]).open("rb") as fh:
            return float(pickle.load(fh).ret_rms.count)

    first = return_count(state)
    summary = train(cfg.replace(total_steps=1024), tmp_path, resume=True, progress=False)
    assert summary["num_timesteps"] >= 1024
    # the resumed run continued the reward statistics (a fresh normaliser would hold only
    # the second half's returns)
    resumed = json.loads((tmp_path / "checkpoints" / "state.json").read_text())
    assert return_count(resumed) > 1.5 * first
    with pytest.raises(ConfigError, match="lr_schedule"):
        from_dict({**tiny_dict, "algorithm": {"lr_schedule": "cosine"}})
    with pytest.raises(ConfigError, match="normalize_reward"):
        from_dict({**tiny_dict, "algorithm": {"normalize_reward": "yes"}})
    with pytest.raises(ConfigError, match="ent_coef"):
        from_dict({**tiny_dict, "algorithm": {"name": "ppo", "ent_coef": "auto_0.1"}})


def test_vec_env_choice(tiny_dict):
    from thermalsoar.training.learn.build import build_vec_env

    tiny_dict["n_envs"] = 2
    for kind, expected in (
        ("auto", "PointMassVecEnv"),
        ("batched", "PointMassVecEnv"),
        ("dummy", "DummyVecEnv"),
        ("subproc", "SubprocVecEnv"),
    ):
        env = build_vec_env(from_dict({**tiny_dict, "vec_env": kind}), seed=0)
        try:
            assert type(env.unwrapped).__name__ == expected and env.num_envs == 2
        finally:
            env.close()
    with pytest.raises(ConfigError, match="vec_env"):
        from_dict({**tiny_dict, "vec_env": "threads"})
    with pytest.raises(ConfigError, match="batched"):
        from_dict({**tiny_dict, "vec_env": "batched", "plant": "jsbsim"})
    # an autopilot between policy and plant re-plans within the decision: the scalar envs fly it
    limited = {**tiny_dict, "env": {**tiny_dict.get("env", {}), "autopilot_limits_deg": [45, 20, -25]}}
    from thermalsoar.training.learn.build import vec_env_kind

    assert vec_env_kind(from_dict(limited)) == "subproc"
    with pytest.raises(ConfigError, match="autopilot_limits_deg"):
        from_dict({**limited, "vec_env": "batched"})


def test_batched_env_is_seeded_like_make_vec_env(tiny_dict):
    """Env i of the batched training env starts as the scalar env seeded seed + i."""
    from thermalsoar.envs.soaring_env import ThermalSoaringEnv
    from thermalsoar.training.learn.build import build_vec_env

    cfg = from_dict({**tiny_dict, "n_envs": 3, "vec_env": "batched"})
    env = build_vec_env(cfg, seed=40)
    obs = env.reset()
    env.close()
    assert obs[2].tolist() == ThermalSoaringEnv(**cfg.env_options()).reset(seed=42)[0].tolist()


def test_wall_clock_limit_stops_training_and_still_saves(tmp_path, tiny_dict):
    from thermalsoar.training.learn.train import train

    tiny_dict.update(
        n_envs=4,
        vec_env="batched",
        monitor=None,
        algorithm={"name": "ppo", "actor": [8], "critic": [8], "n_steps": 16, "batch_size": 32},
    )
    summary = train(from_dict(tiny_dict), tmp_path, progress=False, max_wall_s=0.0)
    assert summary["num_timesteps"] == 4  # stopped after the first vector step, not at the 1200-step budget
    assert (tmp_path / "model.zip").is_file()


@pytest.mark.slow
def test_batched_ppo_checkpoints_and_resumes(tmp_path, tiny_dict):
    from stable_baselines3 import PPO

    from thermalsoar.training.learn.train import train

    tiny_dict.update(
        n_envs=16,
        vec_env="batched",
        checkpoint_every=512,
        env={"episode_s": 20.0},
        algorithm={
            "name": "ppo",
            "actor": [16, 16],
            "critic": [16, 16],
            "n_steps": 32,
            "batch_size": 128,
            "n_epochs": 2,
            "normalize_reward": True,
        },
        curriculum=[{"u_min": 0, "u_max": 2, "steps": 512}, {"u_min": 3, "u_max": 4, "steps": 512}],
        monitor={"every": 512, "episodes": 1, "wind_mps": 3.0},
    )
    cfg = from_dict(tiny_dict)
    train(cfg, tmp_path, progress=False)
    state = json.loads((tmp_path / "checkpoints" / "state.json").read_text())
    assert state["num_timesteps"] == 1024 and state["curriculum"]["index"] == 1
    assert state["episodes"] >= 16 * 3  # 64 s of flight per env in episodes of at most 20 s
    assert (tmp_path / "checkpoints" / state["vec_normalize"]).is_file()
    with (tmp_path / "checkpoints" / state["vec_normalize"]).open("rb") as fh:
        count = float(pickle.load(fh).ret_rms.count)
    summary = train(cfg.replace(total_steps=1536), tmp_path, resume=True, progress=False)
    assert summary["num_timesteps"] == 1536
    resumed = json.loads((tmp_path / "checkpoints" / "state.json").read_text())
    assert resumed["episodes"] > state["episodes"] and resumed["curriculum"]["index"] == 1
    with (tmp_path / "checkpoints" / resumed["vec_normalize"]).open("rb") as fh:
        assert float(pickle.load(fh).ret_rms.count) > 1.4 * count  # reward statistics carried over
    rows = list(csv.DictReader((tmp_path / "learning_curve.csv").open()))
    assert [int(r["step"]) for r in rows] == [16, 512, 1024, 1536]
    assert PPO.load(tmp_path / "model.zip", device="cpu").num_timesteps == 1536


def test_stage_steps_override(tmp_path, tiny_dict):
    import argparse

    from thermalsoar.training.cli.train import _apply_overrides

    args = argparse.Namespace(total_steps=None, n_envs=2, seed=9, stage_steps=50)
    cfg = _apply_overrides(from_dict(tiny_dict), args)
    assert [s.steps for s in cfg.curriculum] == [50, 50] and cfg.n_envs == 2 and cfg.seed == 9
    assert cfg.budget == 100


@pytest.mark.slow
def test_init_from_starts_a_new_run_from_a_trained_policy(tiny_run, tiny_dict, tmp_path):
    import numpy as np
    from stable_baselines3 import DDPG

    from thermalsoar.training.learn.build import build_model, build_vec_env, load_initial_weights

    source = DDPG.load(tiny_run / "model.zip", device="cpu")
    cfg = from_dict({**tiny_dict, "init_from": str(tiny_run / "model.zip")})
    env = build_vec_env(cfg, seed=0)
    try:
        fresh = build_model(cfg, env, None)
        obs = np.random.default_rng(0).uniform(-1, 1, (5, *env.observation_space.shape)).astype(np.float32)
        assert not np.allclose(fresh.predict(obs, deterministic=True)[0], source.predict(obs, deterministic=True)[0])
        load_initial_weights(fresh, cfg)
        np.testing.assert_allclose(
            fresh.predict(obs, deterministic=True)[0], source.predict(obs, deterministic=True)[0], atol=1e-6
        )
        other = from_dict(
            {
                **tiny_dict,
                "init_from": str(tiny_run / "model.zip"),
                "algorithm": {**tiny_dict["algorithm"], "actor": [8, 8], "critic": [8, 8]},
            }
        )
        with pytest.raises(ConfigError, match="another network"):
            load_initial_weights(build_model(other, env, None), other)
        env_options = tiny_dict.get("env", {})
        wider = from_dict(
            {
                **tiny_dict,
                "init_from": str(tiny_run / "model.zip"),
                "env": {**env_options, "memory": env_options.get("memory", 8) + 4},
            }
        )
        wider_env = build_vec_env(wider, seed=0)
        try:  # an off-policy critic takes observation and action in one layer: not widened
            with pytest.raises(ConfigError, match="PPO only"):
                load_initial_weights(build_model(wider, wider_env, None), wider)
        finally:
            wider_env.close()
        missing = from_dict({**tiny_dict, "init_from": str(tmp_path / "none.zip")})
        with pytest.raises(ConfigError, match="does not exist"):
            load_initial_weights(fresh, missing)
    finally:
        env.close()
    with pytest.raises(ConfigError, match="init_from"):
        from_dict({**tiny_dict, "init_from": 3})


AIR_AGENT = Path(__file__).resolve().parents[3] / "training" / "agents" / "pointmass_air"


def _fine_tuning(**changes):
    """The shipped pointmass_air agent's config, two envs in one process, fine-tuning it."""
    import yaml

    data = yaml.safe_load((AIR_AGENT / "config.yaml").read_text())
    data.update(n_envs=2, vec_env="dummy", init_from=str(AIR_AGENT / "model.zip"), **changes)
    return data


@contextlib.contextmanager
def _fine_tuned(data):
    """(env, the new model with the source's weights loaded, the source model)."""
    from stable_baselines3 import PPO

    from thermalsoar.training.learn.build import build_model, build_vec_env, load_initial_weights
    from thermalsoar.training.policies.policy import saved_objects

    cfg = from_dict(data)
    env = build_vec_env(cfg, seed=0)
    try:
        model = build_model(cfg, env, None)
        load_initial_weights(model, cfg)
        saved = AIR_AGENT / "model.zip"
        yield env, model, PPO.load(saved, device="cpu", custom_objects=saved_objects(saved))
    finally:
        env.close()


def test_init_action_std_re_injects_exploration_after_init_from(tiny_dict):
    """A fine-tuning run may reset a converged PPO policy's action noise: the mean actions
    stay the source's, the noise becomes init_action_std."""
    import numpy as np

    data = _fine_tuning(init_action_std=0.2)
    with _fine_tuned(data) as (env, model, source):
        obs = np.random.default_rng(1).uniform(-1, 1, (5, *env.observation_space.shape)).astype(np.float32)
        np.testing.assert_allclose(
            model.predict(obs, deterministic=True)[0], source.predict(obs, deterministic=True)[0], atol=1e-6
        )
        np.testing.assert_allclose(model.policy.log_std.exp().detach().numpy(), 0.2, rtol=1e-6)
        assert float(source.policy.log_std.detach().exp().max()) < 0.1  # the source's noise had shrunk
    with pytest.raises(ConfigError, match="init_action_std"):
        from_dict({**tiny_dict, "init_action_std": 0.2})  # no init_from
    with pytest.raises(ConfigError, match="init_action_std"):
        from_dict({**data, "init_action_std": 5.0})  # out of range


def test_init_from_widens_the_memory_with_zero_weights(tiny_dict):
    """A longer memory of the same variables: the older frames enter with zero weights, so
    the widened policy acts as its source on the frames they share, whatever the rest."""
    import numpy as np

    from thermalsoar.training.learn.build import build_model, build_vec_env, load_initial_weights

    data = _fine_tuning()
    memory = data.get("env", {}).get("memory", 8)
    data["env"] = {**data.get("env", {}), "memory": memory + 12}
    with _fine_tuned(data) as (env, model, source):
        n = source.observation_space.shape[0]
        assert env.observation_space.shape[0] == n + 12 * (n // (memory + 1))
        obs = np.random.default_rng(2).uniform(-1, 1, (6, *env.observation_space.shape)).astype(np.float32)
        np.testing.assert_allclose(
            model.predict(obs, deterministic=True)[0], source.predict(obs[:, :n], deterministic=True)[0], atol=1e-6
        )
        values = model.policy.predict_values(model.policy.obs_to_tensor(obs)[0]).detach().numpy()
        theirs = source.policy.predict_values(source.policy.obs_to_tensor(obs[:, :n])[0]).detach().numpy()
        np.testing.assert_allclose(values, theirs, rtol=1e-5, atol=1e-5)
        shorter = from_dict({**data, "env": {**data["env"], "memory": 2}})
        with pytest.raises(ConfigError, match="only a longer memory"):
            load_initial_weights(build_model(shorter, build_vec_env(shorter, seed=0), None), shorter)


def test_sigint_saves_the_model_and_a_resumable_checkpoint(tmp_path, tiny_dict):
    """Ctrl-C in the middle of a run (here raised by the process itself at step 40) ends
    learning at the next step; model, checkpoint and summary are written and the run resumes."""
    import os
    import signal

    from stable_baselines3.common.callbacks import BaseCallback

    from thermalsoar.training.learn.train import train

    class Interrupt(BaseCallback):
        def _on_step(self) -> bool:
            if self.num_timesteps == 40:
                os.kill(os.getpid(), signal.SIGINT)
            return True

    tiny_dict.update(monitor=None, checkpoint_every=100_000)  # no regular checkpoint before the end
    cfg = from_dict(tiny_dict)
    handler = signal.getsignal(signal.SIGINT)
    summary = train(cfg, tmp_path, progress=False, extra_callbacks=[Interrupt()])
    assert summary["stopped_by"] == "SIGINT" and 40 <= summary["num_timesteps"] < cfg.budget
    assert (tmp_path / "model.zip").is_file()
    state = json.loads((tmp_path / "checkpoints" / "state.json").read_text())
    assert state["num_timesteps"] == summary["num_timesteps"]
    assert signal.getsignal(signal.SIGINT) is handler  # put back after training
    resumed = train(cfg, tmp_path, resume=True, progress=False)
    assert resumed["num_timesteps"] >= cfg.budget and resumed["stopped_by"] is None


def test_the_first_checkpoint_comes_at_one_percent_of_the_run(tmp_path, tiny_dict):
    from thermalsoar.training.learn.callbacks import CheckpointCallback

    tiny_dict.update(monitor=None, checkpoint_every=100_000, total_steps=1200)
    seen = []
    original = CheckpointCallback.save

    def spy(self):
        seen.append(int(self.num_timesteps))
        return original(self)

    with pytest.MonkeyPatch.context() as mp:
        mp.setattr(CheckpointCallback, "save", spy)
        from thermalsoar.training.learn.train import train

        train(from_dict(tiny_dict), tmp_path, progress=False)
    assert seen[0] == 12 and seen[-1] == 1200  # 1 % of 1200 steps, then the end


@pytest.mark.slow
def test_ctrl_c_on_the_train_command_exits_130_with_the_model_saved(tmp_path, tiny_dict):
    import signal
    import subprocess
    import sys
    import time

    import yaml

    tiny_dict.update(monitor=None, total_steps=10_000_000, checkpoint_every=1_000)
    config = tmp_path / "tiny.yaml"
    config.write_text(yaml.safe_dump(tiny_dict))
    proc = subprocess.Popen(
        [
            sys.executable,
            "-m",
            "thermalsoar.training.cli",
            "train",
            str(config),
            "--out",
            str(tmp_path / "runs"),
            "--no-progress",
        ],
        stdout=subprocess.PIPE,
        stderr=subprocess.STDOUT,
        text=True,
    )
    deadline = time.monotonic() + 120
    runs = tmp_path / "runs"
    while time.monotonic() < deadline and not list(runs.glob("*/checkpoints/state.json")):
        time.sleep(0.5)  # learning has started once the first checkpoint is there
    proc.send_signal(signal.SIGINT)
    out, _ = proc.communicate(timeout=120)
    assert proc.returncode == 130, out
    run = next(runs.iterdir())
    assert (run / "model.zip").is_file() and "thermalsoar train --resume" in out
    assert json.loads((run / "summary.json").read_text())["stopped_by"] == "SIGINT"


def test_a_run_folder_in_use_is_refused_and_a_resumed_run_keeps_its_seed(tiny_run, tmp_path, capsys):
    """Two processes training one run would interleave its learning curve and overwrite
    each other's checkpoints: a folder locked by a live process is refused; and
    `--resume --seed` would rewrite the run's config with another seed: refused."""
    import shutil

    from thermalsoar.training.learn.run_lock import LOCK_NAME
    from thermalsoar.training.learn.train import train

    run = tmp_path / "run"
    shutil.copytree(tiny_run, run)
    before = (run / "config.yaml").read_text()
    assert cli.main(["train", "--resume", str(run), "--seed", "99"]) == 2
    assert "keeps it" in capsys.readouterr().err and (run / "config.yaml").read_text() == before
    (run / LOCK_NAME).write_text(json.dumps({"pid": 1, "host": __import__("socket").gethostname()}))
    with pytest.raises(ConfigError, match="in use: process 1"):
        train(load_config(run / "config.yaml"), run, resume=True, progress=False)
    assert cli.main(["train", "--resume", str(run)]) == 2
    assert "in use" in capsys.readouterr().err


def test_ppo_starts_with_the_configured_action_spread(tiny_dict):
    """log_std_init sets PPO's initial action spread (the fast recipe's -2: std 0.14)."""
    import numpy as np

    from thermalsoar.training.learn.build import build_model, build_vec_env

    algorithm = {**tiny_dict["algorithm"], "name": "ppo", "n_steps": 8, "batch_size": 8}
    for value in (0.0, -2.0):
        cfg = from_dict({**tiny_dict, "algorithm": {**algorithm, "log_std_init": value}})
        env = build_vec_env(cfg, seed=0)
        try:
            log_std = build_model(cfg, env, None).policy.log_std.detach().numpy()
        finally:
            env.close()
        assert np.allclose(log_std, value)
    with pytest.raises(ConfigError, match="log_std_init"):
        from_dict({**tiny_dict, "algorithm": {**algorithm, "log_std_init": 5.0}})


def test_training_leaves_nothing_frozen_from_the_garbage_collector(tiny_run):
    """train() freezes the heap while it learns (speed) and unfreezes it after, so a process
    that trains job after job can free each finished job."""
    import gc

    assert tiny_run.is_dir() and gc.get_freeze_count() == 0

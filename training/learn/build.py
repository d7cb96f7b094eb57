"""What a training run is built from: its env (one, subprocess or the batched point-mass
gliders, :func:`build_vec_env`), its SB3 model (:func:`build_model`) and the weights it
starts from (``init_from``: :func:`load_initial_weights`, widening a smaller memory's
first layer where asked). :mod:`thermalsoar.training.learn.train` runs it.
"""

from __future__ import annotations

from pathlib import Path
from typing import Any

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.vec_env import batch_refusal
from thermalsoar.training.config import SB3_CLASSES, LinearSchedule, TrainConfig
from thermalsoar.training.policies.policy import check_finite_weights, env_options_for, saved_objects


def make_soaring_env(**options: Any):
    """Env factory for (subprocess) vec envs; imports inside so workers need no registry."""
    return ThermalSoaringEnv(**options)


def vec_env_kind(cfg: TrainConfig) -> str:
    """How the config's envs run: "auto" is "batched" where the batched env flies them (the
    point-mass plant: N gliders as arrays, no per-env Python; envs/vec_env.batch_refusal)
    and "subproc" otherwise (JSBSim: the FDM is the cost, use every core)."""
    if cfg.vec_env != "auto":
        return cfg.vec_env
    return "batched" if batch_refusal(cfg.env_config()) is None else "subproc"


def build_vec_env(cfg: TrainConfig, seed: int, normalizer: Path | None = None):
    """The training envs, env i seeded ``seed + i`` (VecMonitor/Monitor add SB3's episode
    statistics); with ``normalize_reward`` wrapped in a reward-only VecNormalize, whose
    running statistics are reloaded from ``normalizer`` when resuming."""
    from stable_baselines3.common.env_util import make_vec_env
    from stable_baselines3.common.vec_env import DummyVecEnv, SubprocVecEnv, VecMonitor, VecNormalize

    kind = vec_env_kind(cfg)
    if kind == "batched":
        # lazy: loads Stable-Baselines3, which importing this module does not need
        from thermalsoar.training.learn.sb3_vec_env import PointMassVecEnv

        env = PointMassVecEnv(cfg.n_envs, seed=seed, **cfg.env_options())
    else:  # each env in a Monitor
        vec_cls = SubprocVecEnv if cfg.n_envs > 1 and kind == "subproc" else DummyVecEnv
        env = make_vec_env(
            make_soaring_env, n_envs=cfg.n_envs, seed=seed, vec_env_cls=vec_cls, env_kwargs=cfg.env_options()
        )
    if cfg.residual is not None:  # on the raw envs, whose reset infos the base needs
        # lazy: loads Stable-Baselines3, which importing this module does not need
        from thermalsoar.training.learn.residual_vec_env import ResidualVecEnv

        env = ResidualVecEnv(env, cfg.residual.base, cfg.residual.scale, cfg.env_config())
    if kind == "batched":
        env = VecMonitor(env)
    if not cfg.algorithm.normalize_reward:
        return env
    if normalizer is not None and normalizer.is_file():
        return VecNormalize.load(str(normalizer), env)
    return VecNormalize(env, norm_obs=False, norm_reward=True, gamma=cfg.algorithm.gamma)


def algorithm_class(name: str):
    import stable_baselines3

    return getattr(stable_baselines3, SB3_CLASSES[name])


def build_model(cfg: TrainConfig, env, tensorboard_log: str | None):
    """The SB3 model the config describes (DDPG, TD3, SAC or PPO)."""
    import numpy as np
    from stable_baselines3.common.noise import NormalActionNoise, OrnsteinUhlenbeckActionNoise

    a = cfg.algorithm
    lr = LinearSchedule(a.learning_rate) if a.lr_schedule == "linear" else a.learning_rate
    common = dict(
        learning_rate=lr, gamma=a.gamma, seed=cfg.seed, device=a.device, tensorboard_log=tensorboard_log, verbose=0
    )
    if a.name == "ppo":
        ent_coef = 0.0 if a.ent_coef == "auto" else a.ent_coef  # the default "auto" is SAC's; PPO's is 0
        return algorithm_class("ppo")(
            "MlpPolicy",
            env,
            n_steps=a.n_steps,
            batch_size=a.batch_size,
            n_epochs=a.n_epochs,
            gae_lambda=a.gae_lambda,
            clip_range=a.clip_range,
            ent_coef=ent_coef,
            policy_kwargs={"net_arch": {"pi": list(a.actor), "vf": list(a.critic)}, "log_std_init": a.log_std_init},
            **common,
        )
    off = dict(
        batch_size=a.batch_size,
        buffer_size=a.buffer_size,
        tau=a.tau,
        train_freq=(a.train_freq, "step"),
        gradient_steps=a.gradient_steps,
        learning_starts=a.learning_starts,
        policy_kwargs={"net_arch": {"pi": list(a.actor), "qf": list(a.critic)}},
        **common,
    )
    if a.name == "sac":
        return algorithm_class("sac")("MlpPolicy", env, ent_coef=a.ent_coef, **off)
    n = env.action_space.shape[0]
    noise = None
    if a.action_noise == "normal":
        noise = NormalActionNoise(np.zeros(n), a.noise_sigma * np.ones(n))
    elif a.action_noise == "ou":
        noise = OrnsteinUhlenbeckActionNoise(np.zeros(n), a.noise_sigma * np.ones(n))
    if a.name == "td3":
        return algorithm_class("td3")("MlpPolicy", env, action_noise=noise, policy_delay=a.policy_delay, **off)
    return algorithm_class("ddpg")("MlpPolicy", env, action_noise=noise, **off)


def load_initial_weights(model: Any, cfg: TrainConfig) -> None:
    """Copy the policy weights of ``cfg.init_from`` into a new model (fine-tuning)."""
    path = Path(cfg.init_from)
    if not path.is_file():
        raise ConfigError(f"init_from: {str(path)!r} does not exist")
    try:
        source = algorithm_class(cfg.algorithm.name).load(
            path, device=cfg.algorithm.device, custom_objects=saved_objects(path)
        )
    except Exception as exc:  # SB3 raises many kinds on a foreign or broken zip
        raise ConfigError(f"init_from: {path} is not a {cfg.algorithm.name} model ({exc})") from None
    if source.action_space.shape != model.action_space.shape:
        raise ConfigError(
            f"init_from: {path} has action_space {source.action_space.shape}, the run's env has "
            f"{model.action_space.shape}"
        )
    check_finite_weights(source, path)  # a diverged policy would start the run from NaN
    theirs = dict(source.policy.state_dict())
    n_source, n_mine = source.observation_space.shape[0], model.observation_space.shape[0]
    if n_source != n_mine:
        theirs = widened_memory(theirs, path, n_source, cfg)
    mine = model.policy.state_dict()
    bad = sorted(k for k in mine if k not in theirs or theirs[k].shape != mine[k].shape)
    if bad:
        raise ConfigError(f"init_from: {path} has another network (differs in {bad[:3]}); use the same actor/critic")
    model.policy.load_state_dict(theirs)
    if cfg.init_action_std is not None:
        import math

        import torch

        with torch.no_grad():
            model.policy.log_std.fill_(math.log(cfg.init_action_std))


def widened_memory(weights: dict[str, Any], path: Path, n_source: int, cfg: TrainConfig) -> dict[str, Any]:
    """A PPO policy's weights for a longer observation memory: the new, older frames enter
    the first layers of the actor and the critic with zero weights, so the widened policy
    acts exactly as its source until training finds a use for them (frames are stacked
    newest first, so the source's observation is the start of the new one). Only the
    memory may differ: the same variables per frame, more frames; anything else raises
    ConfigError. (The off-policy critics take observation and action in one layer, so they
    would need the zeros between the two; widening them is not offered.)"""
    if cfg.algorithm.name != "ppo":
        raise ConfigError(
            f"init_from: {path} observes another memory; widening a memory is offered for PPO only, "
            f"the run is {cfg.algorithm.name}"
        )
    theirs, mine = EnvConfig().replace(**env_options_for(path)), cfg.env_config()
    n_vars = len(mine.observation)
    same_frames = theirs.observation == mine.observation and n_source == (theirs.memory + 1) * n_vars
    if not same_frames or theirs.memory > mine.memory:
        raise ConfigError(
            f"init_from: {path} observes {list(theirs.observation)} over {theirs.memory + 1} frames ({n_source} "
            f"values); the run observes {list(mine.observation)} over {mine.memory + 1}: only a longer memory of "
            "the same variables can be widened"
        )
    out = dict(weights)
    for key in ("mlp_extractor.policy_net.0.weight", "mlp_extractor.value_net.0.weight"):
        if key in weights and weights[key].shape[1] == n_source:
            wide = weights[key].new_zeros((weights[key].shape[0], (mine.memory + 1) * n_vars))
            wide[:, :n_source] = weights[key]
            out[key] = wide
    return out

"""``thermalsoar export MODEL.zip --onnx POLICY.onnx``: a trained agent as a torch-free file.

The deterministic actor of an SB3 model (PPO, SAC, TD3 or DDPG) is traced into one ONNX
graph together with what ``model.predict(obs, deterministic=True)`` does around the
network, so that onnxruntime gives the same action:

* the observation cast to float32 (SB3's ``preprocess_obs`` of a Box);
* optionally a VecNormalize observation normaliser (``--vec-normalize``). Training here
  never needs one: observations are scaled to [-1, 1] by fixed ranges, and the run's
  VecNormalize (``normalize_reward``) scales rewards only, so a shipped agent is
  exported without;
* the distribution's mode: the Gaussian mean for PPO (tanh of it with squashed gSDE), tanh
  of the mean for SAC, the tanh actor itself for TD3 and DDPG;
* SB3's post-processing: squashed outputs mapped from [-1, 1] to the action space's
  bounds, unsquashed ones clipped to them.

The env options (the run config beside the model, or ``--env-config``) and the resolved
observation and action specification go into the file's metadata; see
:mod:`thermalsoar.training.policies.onnx_policy`, which loads it. Before returning, the export
checks the ONNX actions against the model's on random observations.
"""

from __future__ import annotations

import hashlib
import importlib.metadata
import os
import warnings
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError, SoaringError
from thermalsoar.training.config import from_dict
from thermalsoar.training.policies.agent_world import training_wind_range
from thermalsoar.training.policies.onnx_policy import (
    FORMAT,
    FORMAT_VERSION,
    INPUT_NAME,
    OUTPUT_NAME,
    OnnxPolicy,
    encode_metadata,
    observation_scales,
    policy_spec,
)
from thermalsoar.training.policies.policy import env_config_from_file, env_options_for, load_model, residual_of
from thermalsoar.training.policies.residual import network_input_size

OPSET = 17
#: largest |ONNX - torch| action difference accepted by the export's own check
TOLERANCE = 1e-5


def sha256_of(path: str | Path) -> str:
    digest = hashlib.sha256()
    with open(path, "rb") as fh:
        for block in iter(lambda: fh.read(1 << 20), b""):
            digest.update(block)
    return digest.hexdigest()


def project_version() -> str:
    try:
        return importlib.metadata.version("thermalsoar")
    except importlib.metadata.PackageNotFoundError:
        return "unknown"


def load_obs_normalizer(path: str | Path) -> dict[str, Any] | None:
    """Observation statistics of a saved VecNormalize (None when it normalises rewards only)."""
    import pickle

    file = Path(path)
    try:
        with open(file, "rb") as fh:
            normalizer = pickle.load(fh)
    except (OSError, pickle.UnpicklingError, EOFError, AttributeError, ImportError) as exc:
        raise ConfigError(f"--vec-normalize: cannot read {str(file)!r}: {exc}") from None
    if not hasattr(normalizer, "norm_obs") or not hasattr(normalizer, "obs_rms"):
        raise ConfigError(f"--vec-normalize: {str(file)!r} is not a saved VecNormalize")
    if not normalizer.norm_obs:
        return None
    rms = normalizer.obs_rms
    if not hasattr(rms, "mean"):
        raise ConfigError(f"--vec-normalize: {str(file)!r} normalises dict observations; the env's is one Box")
    return {
        "mean": np.asarray(rms.mean, dtype=np.float64).reshape(-1).tolist(),
        "var": np.asarray(rms.var, dtype=np.float64).reshape(-1).tolist(),
        "epsilon": float(normalizer.epsilon),
        "clip_obs": float(normalizer.clip_obs),
    }


def deterministic_actor(policy: Any, obs_normalizer: dict[str, Any] | None = None):
    """A torch module computing ``policy.predict(obs, deterministic=True)`` for a batch.

    Raises ConfigError for a policy it does not know how to reduce to its mode (discrete
    actions, other algorithms' policies).
    """
    import torch
    from gymnasium import spaces
    from stable_baselines3.common.distributions import DiagGaussianDistribution, StateDependentNoiseDistribution
    from stable_baselines3.common.policies import ActorCriticPolicy, BasePolicy
    from stable_baselines3.sac.policies import SACPolicy
    from stable_baselines3.td3.policies import TD3Policy

    if not isinstance(policy.action_space, spaces.Box) or not isinstance(policy.observation_space, spaces.Box):
        raise ConfigError("only Box observation and action spaces can be exported (the soaring env's are)")
    if isinstance(policy, ActorCriticPolicy):
        dist = policy.action_dist
        if isinstance(dist, StateDependentNoiseDistribution):
            tanh = dist.bijector is not None
        elif isinstance(dist, DiagGaussianDistribution):
            tanh = False
        else:
            raise ConfigError(f"cannot export an actor-critic policy with a {type(dist).__name__}")
        kind = "actor_critic"
    elif isinstance(policy, SACPolicy):
        kind, tanh = "sac", True
    elif isinstance(policy, TD3Policy):
        kind, tanh = "td3", False  # the actor ends in tanh itself
    else:
        raise ConfigError(f"cannot export a {type(policy).__name__}: supported are PPO, SAC, TD3 and DDPG policies")

    class DeterministicActor(torch.nn.Module):
        def __init__(self) -> None:
            super().__init__()
            self.policy = policy
            low = np.asarray(policy.action_space.low, dtype=np.float32).reshape(1, -1)
            high = np.asarray(policy.action_space.high, dtype=np.float32).reshape(1, -1)
            self.register_buffer("low", torch.as_tensor(low))
            self.register_buffer("high", torch.as_tensor(high))
            self.squash = bool(policy.squash_output)
            self.normalize = obs_normalizer is not None
            if obs_normalizer is not None:
                mean = np.asarray(obs_normalizer["mean"], dtype=np.float32).reshape(1, -1)
                # as VecNormalize: (obs - mean) / sqrt(var + epsilon), in float32 like its obs
                std = np.sqrt(np.asarray(obs_normalizer["var"]) + obs_normalizer["epsilon"]).astype(np.float32)
                self.register_buffer("obs_mean", torch.as_tensor(mean))
                self.register_buffer("obs_std", torch.as_tensor(std.reshape(1, -1)))
                self.clip_obs = float(obs_normalizer["clip_obs"])

        def forward(self, observation: torch.Tensor) -> torch.Tensor:
            obs = observation.float()
            if self.normalize:
                obs = torch.clamp((obs - self.obs_mean) / self.obs_std, -self.clip_obs, self.clip_obs)
            p = self.policy
            if kind == "actor_critic":
                features = BasePolicy.extract_features(p, obs, p.pi_features_extractor)
                action = p.action_net(p.mlp_extractor.forward_actor(features))
            elif kind == "sac":
                actor = p.actor
                features = actor.extract_features(obs, actor.features_extractor)
                action = actor.mu(actor.latent_pi(features))
            else:
                action = p.actor(obs)
            if tanh:
                action = torch.tanh(action)
            if self.squash:
                return self.low + 0.5 * (action + 1.0) * (self.high - self.low)
            return torch.maximum(torch.minimum(action, self.high), self.low)

    module = DeterministicActor()
    module.eval()
    return module


def actor_to_onnx(module: Any, n_obs: int, metadata: dict[str, Any]) -> bytes:
    """Trace ``module`` (batch of n_obs floats -> actions) into ONNX bytes with ``metadata``.

    The TorchScript exporter (``dynamo=False``) needs only the ``onnx`` package, where the
    newer one also pulls onnxscript; for a feed-forward actor both give the same graph.
    """
    import io

    import onnx
    import torch

    buffer = io.BytesIO()
    with warnings.catch_warnings(), torch.no_grad():
        warnings.simplefilter("ignore", DeprecationWarning)  # the TorchScript exporter announces its successor
        torch.onnx.export(
            module,
            (torch.zeros(1, n_obs),),
            buffer,
            dynamo=False,
            opset_version=OPSET,
            input_names=[INPUT_NAME],
            output_names=[OUTPUT_NAME],
            dynamic_axes={INPUT_NAME: {0: "batch"}, OUTPUT_NAME: {0: "batch"}},
        )
    model = onnx.load_from_string(buffer.getvalue())
    model.producer_name = "thermalsoar"
    model.producer_version = str(metadata.get("thermalsoar_version", ""))
    model.doc_string = "Deterministic soaring policy: scaled observation in, action (within the action space) out."
    onnx.helper.set_model_props(model, encode_metadata(metadata))
    onnx.checker.check_model(model)
    return model.SerializeToString()


def max_action_difference(
    model: Any, policy: OnnxPolicy, observations: np.ndarray, obs_normalizer: dict[str, Any] | None = None
) -> float:
    """Largest |ONNX - model.predict| over ``observations`` (n, n_obs), the model fed them
    through ``obs_normalizer`` as VecNormalize would (the ONNX graph normalises itself)."""
    fed = np.asarray(observations, dtype=np.float32)
    if obs_normalizer is not None:
        mean, var = np.asarray(obs_normalizer["mean"]), np.asarray(obs_normalizer["var"])
        clip = obs_normalizer["clip_obs"]
        fed = np.clip((fed - mean) / np.sqrt(var + obs_normalizer["epsilon"]), -clip, clip).astype(np.float32)
    want, _ = model.predict(fed, deterministic=True)
    return float(np.max(np.abs(np.asarray(want, dtype=np.float64) - policy.predict_batch(observations))))


def export_onnx(
    model_path: str | Path,
    onnx_path: str | Path,
    *,
    env_options: dict[str, Any] | None = None,
    algorithm: str | None = None,
    vec_normalize: str | Path | None = None,
    check_samples: int = 512,
    seed: int = 0,
    training_wind_range_mps: tuple[float, float] | None = None,
) -> dict[str, Any]:
    """Export ``model_path`` to ``onnx_path``; returns the metadata and the check's result.

    ``env_options``: the options the model was trained with (default: its run config).
    ``training_wind_range_mps``: the winds it was trained in, recorded so that a command
    flying the file can warn outside them (default: its run config's curriculum).
    Raises ConfigError if the model does not fit them, SoaringError if the exported actions
    differ from the model's by more than :data:`TOLERANCE` on ``check_samples`` random
    observations.
    """
    source = Path(model_path)
    if not source.is_file():
        raise ConfigError(f"model {str(source)!r} does not exist")
    target = Path(onnx_path)
    if target.suffix.lower() != ".onnx":
        raise ConfigError(f"--onnx must name a .onnx file, got {str(target)!r}")
    model = load_model(source, algorithm)
    options = dict(env_options_for(source) if env_options is None else env_options)
    config = EnvConfig().replace(**{k: tuple(v) if isinstance(v, list) else v for k, v in options.items()})
    residual = residual_of(source)
    n_obs = network_input_size(config, residual is not None)  # a residual net also sees its base
    obs_shape, act_shape = tuple(model.observation_space.shape), tuple(model.action_space.shape)
    if obs_shape != (n_obs,) or act_shape != (len(config.actions),):
        raise ConfigError(
            f"model {str(source)!r} takes observations {obs_shape} and gives actions {act_shape}; its env options "
            f"give {(n_obs,)} and {(len(config.actions),)}: pass the options it was trained with (--env-config)"
        )
    normalizer = load_obs_normalizer(vec_normalize) if vec_normalize is not None else None
    if normalizer is not None and len(normalizer["mean"]) != n_obs:
        n_stats = len(normalizer["mean"])
        raise ConfigError(f"--vec-normalize has statistics of {n_stats} values, the model takes {n_obs}")
    squash = bool(model.policy.squash_output)
    trained = training_wind_range_mps
    if trained is None and env_options is None:
        trained = training_wind_range(str(source))
    metadata = {
        "format": FORMAT,
        "format_version": FORMAT_VERSION,
        "algorithm": algorithm.upper() if algorithm else type(model).__name__,  # DDPG loads as TD3 unless named
        "source_model": source.name,
        "source_sha256": sha256_of(source),
        "thermalsoar_version": project_version(),
        "env_options": {k: list(v) if isinstance(v, tuple) else v for k, v in options.items()},
        **policy_spec(config),
        "observation_scales": observation_scales(config.observation),
        "observation_shape": [n_obs],
        "action_shape": [len(config.actions)],
        **({} if residual is None else {"residual": residual}),
        **({} if trained is None else {"training_wind_range_mps": [float(trained[0]), float(trained[1])]}),
        "observation_normalization": "none" if normalizer is None else {"kind": "vec_normalize", **normalizer},
        "action_output": {
            "kind": "unscale" if squash else "clip",
            "low": np.asarray(model.action_space.low, dtype=float).tolist(),
            "high": np.asarray(model.action_space.high, dtype=float).tolist(),
        },
    }
    data = actor_to_onnx(deterministic_actor(model.policy, normalizer), n_obs, metadata)
    target.parent.mkdir(parents=True, exist_ok=True)
    partial = target.with_name(target.name + ".partial")
    partial.write_bytes(data)
    try:
        space = model.observation_space
        rng = np.random.default_rng(seed)
        observations = rng.uniform(space.low, space.high, size=(check_samples, n_obs)).astype(np.float32)
        difference = max_action_difference(model, OnnxPolicy(partial), observations, normalizer)
        if not difference <= TOLERANCE:
            raise SoaringError(
                f"the exported policy's actions differ from the model's by {difference:.3g} "
                f"(> {TOLERANCE:g}); not written"
            )
        os.replace(partial, target)
    finally:
        partial.unlink(missing_ok=True)
    return {**metadata, "check_samples": check_samples, "max_action_difference": difference}


def env_config_options(path: str | Path) -> tuple[dict[str, Any], tuple[float, float] | None]:
    """The env options of ``--env-config`` and the winds trained in: a whole run config
    (its plant, env section and curriculum) when the file is one, else an env mapping."""
    config = env_config_from_file(path)  # unreadable files and bad env options fail here, by name
    import yaml

    data = yaml.safe_load(Path(path).read_text(encoding="utf-8"))
    if isinstance(data, dict) and "env" in data:  # a run config: validated as one
        try:
            run = from_dict(data)
        except ConfigError as exc:
            raise ConfigError(f"--env-config {Path(path).name}: {exc}") from None
        span = (min(s.u_min for s in run.curriculum), max(s.u_max for s in run.curriculum))
        return run.env_options(), span
    return config.to_dict(), None

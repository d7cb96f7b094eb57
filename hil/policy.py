"""What the bridge flies: a trained SB3 agent or a scripted controller.

Loading goes through :mod:`thermalsoar.training.policies.policy`, the same code the env-side
commands use, so the bridge builds exactly the observation the agent was trained on
(its run config's env options). What is particular to flying over MAVLink lives here:
refusing observations an aircraft cannot measure, and replaying a flight log through
the policy offline.
"""

from __future__ import annotations

from pathlib import Path

import numpy as np

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import NOMINAL_VARIABLES
from thermalsoar.training.policies.policy import CONTROLLERS, Policy, env_config_for, find_run_config, is_onnx
from thermalsoar.training.policies.policy import load_policy as load_env_policy

__all__ = ["MEASURABLE", "Policy", "check_measurable", "load_agent", "replay_actions"]

#: observation variables a real aircraft can measure (the others are simulation-only)
MEASURABLE = frozenset(NOMINAL_VARIABLES)


def check_measurable(config: EnvConfig) -> None:
    """Refuse an observation that needs simulation-only variables."""
    bad = [v for v in config.observation if v not in MEASURABLE]
    if bad:
        raise ConfigError(f"the agent observes {bad}, which an aircraft cannot measure over MAVLink")


def load_agent(agent: str, env_config: EnvConfig | None = None) -> tuple[Policy, EnvConfig, str]:
    """Policy, env configuration and a one-line description for ``--agent``.

    ``agent`` is a controller name ("circling", "straight"), the path of an SB3 model
    zip or of an exported ``.onnx`` policy (run by onnxruntime on one thread, without
    torch); ``env_config`` overrides the run config found beside the model (or the
    options in the ONNX file's metadata).

    A model runs torch on one intra-op thread: the bridge decides once a second and idles
    in between, and torch's default pool, asleep by then, took about 10 ms to wake for each
    decision (the bridge's command latency); one thread answers in under 1 ms, and a
    200-200 policy gains nothing from more.
    """
    if agent not in CONTROLLERS and not Path(agent).is_file():
        raise ConfigError(
            f"--agent must be one of {sorted(CONTROLLERS)}, an SB3 model zip or an exported .onnx, got {agent!r}"
        )
    config = env_config or env_config_for(agent)
    if agent in CONTROLLERS and env_config is None:
        # a scripted controller has no training env: observe as an aircraft does, through
        # its pitot and compass (what the air-relative formulation and JSBSim observe)
        config = config.replace(dynamics="air")
    check_measurable(config)
    if agent in CONTROLLERS:
        return load_env_policy(agent, config), config, f"scripted {agent} controller"
    if is_onnx(agent):
        policy = load_env_policy(agent, config)
        source = "given env config" if env_config is not None else "its metadata"
        return policy, config, f"{policy.description} ({source})"
    import torch

    torch.set_num_threads(1)
    policy = load_env_policy(agent, config)
    found = find_run_config(agent)
    if env_config is not None:
        source = "given env config"
    elif found is not None:
        source = f"run config {found}"
    else:
        source = "default env config"
    kind = policy.description if hasattr(policy, "description") else f"{type(policy.model).__name__} model"
    return policy, config, f"{kind} {Path(agent).name} ({source})"


def replay_actions(policy: Policy, observations: np.ndarray, prev_commands: np.ndarray) -> np.ndarray:
    """The policy's actions on logged observations, offline (for checking a flight log)."""
    return np.array(
        [
            np.asarray(policy(obs, {"commands_rad": tuple(prev)}), dtype=float).reshape(-1)
            for obs, prev in zip(observations, prev_commands)
        ]
    )

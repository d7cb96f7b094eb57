"""What the bridge flies: a trained SB3 agent or the scripted circling controller.

Both are wrapped as ``policy(observation, info) -> action``, the calling convention of
:mod:`thermalsoar.envs.controllers`, with ``info["commands_rad"]`` holding the commands
before the decision. The env configuration (observation variables, memory, action set
and limits) comes from the agent's run config when one lies beside the model, so the
bridge builds exactly the observation the agent was trained on.
"""

from __future__ import annotations

import dataclasses
import json
import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.controllers import circling_controller
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import NOMINAL_VARIABLES, ObservationBuilder

Policy = Callable[[np.ndarray, dict[str, Any]], np.ndarray]

#: file names searched beside model.zip for the run's env configuration
RUN_CONFIG_NAMES = ("env_config.json", "run_config.json", "config.json", "config.yaml", "run.yaml")
_ALGORITHMS = ("DDPG", "TD3", "SAC", "PPO", "A2C")
#: observation variables a real aircraft can measure (the others are simulation-only)
MEASURABLE = frozenset(NOMINAL_VARIABLES)


def read_mapping(path: Path) -> dict[str, Any]:
    """A JSON or YAML mapping from a file (ConfigError if the top level is not one)."""
    text = path.read_text()
    if path.suffix in (".yaml", ".yml"):
        import yaml

        data = yaml.safe_load(text)
    else:
        data = json.loads(text)
    if not isinstance(data, dict):
        raise ConfigError(f"{path.name}: expected a mapping at the top level")
    return data


def env_config_from_mapping(data: dict[str, Any]) -> EnvConfig:
    """EnvConfig from a run config: its "env" section if there is one, else the top level.

    Keys that are not EnvConfig options (algorithm, seeds, ...) are ignored.
    """
    section = data.get("env", data)
    if not isinstance(section, dict):
        raise ConfigError("run config 'env' section must be a mapping")
    known = {f.name for f in dataclasses.fields(EnvConfig)}
    options = {k: (tuple(v) if isinstance(v, list) else v) for k, v in section.items() if k in known}
    return EnvConfig(**options)


def find_run_config(model_path: Path) -> tuple[Path | None, dict[str, Any]]:
    for name in RUN_CONFIG_NAMES:
        candidate = model_path.parent / name
        if candidate.is_file():
            return candidate, read_mapping(candidate)
    return None, {}


def check_measurable(config: EnvConfig) -> None:
    """Refuse an observation that needs simulation-only variables."""
    bad = [v for v in config.observation if v not in MEASURABLE]
    if bad:
        raise ConfigError(f"the agent observes {bad}, which an aircraft cannot measure over MAVLink")


def _algorithm_name(model_path: Path, run: dict[str, Any]) -> str | None:
    for key in ("algorithm", "algo"):
        if isinstance(run.get(key), str):
            return run[key].upper()
    try:
        with zipfile.ZipFile(model_path) as z:
            data = json.loads(z.read("data"))
        module = str(data.get("policy_class", {}).get("__module__", ""))
    except (OSError, KeyError, ValueError, zipfile.BadZipFile):
        return None
    for name in _ALGORITHMS:
        if f".{name.lower()}." in module:
            return name
    return None


def load_sb3(model_path: Path, run: dict[str, Any]) -> Any:
    import stable_baselines3 as sb3

    name = _algorithm_name(model_path, run)
    order = [name] if name else list(_ALGORITHMS)
    errors = []
    for algo in order:
        try:
            return getattr(sb3, algo).load(str(model_path), device="cpu")
        except Exception as exc:
            errors.append(f"{algo}: {exc}")
    raise ConfigError(f"could not load {model_path} as an SB3 model ({'; '.join(errors)})")


def load_policy(agent: str, env_config: EnvConfig | None = None) -> tuple[Policy, EnvConfig, str]:
    """Policy, env configuration and a one-line description for ``--agent``.

    ``agent`` is "circling" (the scripted constant-bank controller) or the path of an
    SB3 model zip. ``env_config`` overrides whatever the run config says.
    """
    if agent == "circling":
        config = env_config or EnvConfig()
        controller = circling_controller(n_actions=len(config.actions))
        controller.limits = config.action_limits()
        return controller, config, "scripted circling controller"
    path = Path(agent)
    if not path.is_file():
        raise ConfigError(f"--agent must be 'circling' or an SB3 model zip, got {agent!r} (no such file)")
    found, run = find_run_config(path)
    config = env_config or (env_config_from_mapping(run) if found else EnvConfig())
    check_measurable(config)
    model = load_sb3(path, run)
    expected = ObservationBuilder(config.observation, config.memory).observation_space.shape
    if tuple(model.observation_space.shape) != tuple(expected):
        raise ConfigError(
            f"model expects observations of shape {model.observation_space.shape}, but the env config "
            f"({'from ' + found.name if found else 'defaults'}) gives {expected}; pass the run config"
        )

    def policy(observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        action, _ = model.predict(observation, deterministic=True)
        return np.asarray(action, dtype=np.float32).reshape(-1)

    source = f"run config {found.name}" if found else "default env config"
    return policy, config, f"{type(model).__name__} model {path.name} ({source})"


def replay_actions(policy: Policy, observations: np.ndarray, prev_commands: np.ndarray) -> np.ndarray:
    """The policy's actions on logged observations, offline (for checking a flight log)."""
    return np.array([
        np.asarray(policy(obs, {"commands_rad": tuple(prev)}), dtype=float).reshape(-1)
        for obs, prev in zip(observations, prev_commands)
    ])

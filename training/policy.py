"""Policies as the env sees them: ``action = policy(observation, info)``.

A policy is a scripted controller ("circling", "straight") or a trained
Stable-Baselines3 model (a ``.zip``), flown deterministically. Loading a model also
finds the env options it was trained with (``config.yaml`` beside the model or in its
run folder), so it is flown on the observation and action it knows.
"""

from __future__ import annotations

import zipfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from thermalsoar.envs.controllers import circling_controller, straight_controller
from thermalsoar.envs.errors import ConfigError

Policy = Callable[[np.ndarray, dict[str, Any]], np.ndarray]
CONTROLLERS = {"circling": circling_controller, "straight": straight_controller}
ALGORITHMS = ("DDPG", "TD3", "SAC", "PPO")


class ModelPolicy:
    """A trained SB3 model as a deterministic policy."""

    def __init__(self, model: Any) -> None:
        self.model = model

    def __call__(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        action, _ = self.model.predict(observation, deterministic=True)
        return action


def _algorithm_of(path: Path) -> str | None:
    """The SB3 algorithm a model zip was saved by, from its stored policy class."""
    try:
        with zipfile.ZipFile(path) as archive:
            data = archive.read("data").decode("utf-8", errors="replace")
    except (OSError, KeyError, zipfile.BadZipFile):
        return None
    for name in ALGORITHMS:
        if f"stable_baselines3.{name.lower()}." in data:
            return name
    if "stable_baselines3.common.policies.ActorCriticPolicy" in data:
        return "PPO"
    return None


def env_options_for(model_path: str | Path) -> dict[str, Any]:
    """Env options a model was trained with ({} when no config is found)."""
    path = Path(model_path)
    for folder in (path.parent, path.parent.parent):
        cfg = folder / "config.yaml"
        if cfg.is_file():
            data = yaml.safe_load(cfg.read_text()) or {}
            return dict(data.get("env", {}) or {})
    return {}


def load_policy(spec: str, n_actions: int = 2) -> Policy:
    """A policy from a controller name or a model path."""
    if spec in CONTROLLERS:
        return CONTROLLERS[spec](n_actions=n_actions)
    path = Path(spec)
    if not path.is_file():
        raise ConfigError(f"agent must be one of {sorted(CONTROLLERS)} or a model .zip file, got {spec!r}")
    import stable_baselines3

    algo = _algorithm_of(path)
    candidates = [algo] if algo else list(ALGORITHMS)
    errors = []
    for name in candidates:
        try:
            model = getattr(stable_baselines3, name).load(str(path), device="cpu")
            return ModelPolicy(model)
        except Exception as exc:
            errors.append(f"{name}: {exc}")
    raise ConfigError(f"could not load {spec!r} as an SB3 model ({'; '.join(errors)})")

"""Policies as the env sees them: ``action = policy(observation, info)``.

A policy is a scripted controller ("circling", "straight") or a trained
Stable-Baselines3 model (a ``.zip``), flown deterministically. This module is the one
place that finds a model's run config (``config.yaml`` beside the model, as in a shipped
agent folder, or one level up, as in a run folder), knows which SB3 algorithm saved it,
and loads it; ``fly``, ``evaluate``, ``compare`` and the MAVLink bridge all go through it,
so a policy is always flown on the observation and action it was trained with.
"""

from __future__ import annotations

import json
import zipfile
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.config import SB3_CLASSES, LinearSchedule, load_config
from thermalsoar.training.episodes import Policy
from thermalsoar.training.policies.onnx_policy import OnnxPolicy
from thermalsoar.training.policies.residual import ResidualPolicy, network_input_size
from thermalsoar.training.policies.scripted import CONTROLLERS, controller_policy

ALGORITHMS = tuple(SB3_CLASSES.values())  # SB3 class names, from the one registry
RUN_CONFIG_NAME = "config.yaml"


#: the fewest rows a policy's forward pass runs on. torch's CPU matrix kernels give a
#: row the same bits in any batch of 4 rows or more, but other bits in a batch of 1-3
#: (measured 6e-8 apart, one thread), and a circling flight grows that into metres over
#: a 30-minute field flight; so one observation and a small batch are padded to this many
#: rows, and the batched evaluation flies exactly the scalar env's episodes.
MIN_ROWS = 8


def predict_rows(model: Any, observations: np.ndarray) -> np.ndarray:
    """An SB3 model's deterministic actions for observations (n, d), shape (n, m); run on
    at least :data:`MIN_ROWS` rows (the last repeated), so that a row's action does not
    depend on how many others were asked with it."""
    obs = np.asarray(observations, dtype=np.float32)
    n = obs.shape[0]
    if n < MIN_ROWS:
        obs = np.concatenate([obs, np.repeat(obs[-1:], MIN_ROWS - n, axis=0)])
    action, _ = model.predict(obs, deterministic=True)
    return np.asarray(action, dtype=np.float32).reshape(obs.shape[0], -1)[:n]


class ModelPolicy:
    """A trained SB3 model as a deterministic policy."""

    def __init__(self, model: Any) -> None:
        self.model = model

    def __call__(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        return predict_rows(self.model, np.asarray(observation, dtype=np.float32).reshape(1, -1))[0]


def is_onnx(spec: str | Path) -> bool:
    """Whether an agent spec names an exported ONNX policy (by its suffix)."""
    return Path(str(spec)).suffix.lower() == ".onnx"


def find_run_config(model_path: str | Path) -> Path | None:
    """The run config stored beside a model (agent folder) or one level up (run folder)."""
    path = Path(model_path)
    for folder in (path.parent, path.parent.parent):
        if (folder / RUN_CONFIG_NAME).is_file():
            return folder / RUN_CONFIG_NAME
    return None


def env_options_for(model_path: str | Path) -> dict[str, Any]:
    """Env options a model was trained with ({} for a controller or without run config)."""
    if str(model_path) in CONTROLLERS:
        return {}
    if is_onnx(model_path):  # an exported policy carries its options in its metadata
        return dict(OnnxPolicy(model_path).env_options)
    cfg_path = find_run_config(model_path)
    if cfg_path is None:
        return {}
    return load_config(cfg_path).env_options()


def algorithm_of(model_path: str | Path) -> str | None:
    """The SB3 algorithm that saved a model: from its run config, else from the zip."""
    cfg_path = find_run_config(model_path)
    if cfg_path is not None:
        return load_config(cfg_path).algorithm.name.upper()
    try:
        with zipfile.ZipFile(model_path) as archive:
            data = json.loads(archive.read("data"))
        policy_class = data.get("policy_class", {}) if isinstance(data, dict) else None
        module = str(policy_class.get("__module__", "")) if isinstance(policy_class, dict) else ""
    except (OSError, KeyError, ValueError, zipfile.BadZipFile):  # not an SB3 archive: the loader says so
        return None
    if not module:  # foreign "data" (another program's zip): no algorithm to name
        return None
    if "clip_range" in data and "PPO" in ALGORITHMS:  # PPO saves the shared ActorCriticPolicy class
        return "PPO"
    for name in ALGORITHMS:
        if f".{name.lower()}." in module:
            # SB3's DDPG is TD3 with TD3's two additions switched off (its policy class is
            # TD3's): no delayed actor update, target-policy noise clipped to nothing
            if name == "TD3" and data.get("policy_delay") == 1 and data.get("target_noise_clip") == 0.0:
                return "DDPG"
            return name
    return None


def load_model(model_path: str | Path, algorithm: str | None = None) -> Any:
    """Load an SB3 model on the CPU (the algorithm is found when not given)."""
    path = Path(model_path)
    if not path.is_file():
        raise ConfigError(f"model {str(path)!r} does not exist")
    import stable_baselines3

    name = (algorithm or algorithm_of(path) or "").upper()
    if name and name not in ALGORITHMS:
        raise ConfigError(f"algorithm must be one of {[a.lower() for a in ALGORITHMS]}, got {algorithm!r}")
    saved_by = algorithm_of(path) if algorithm else None
    if saved_by is not None and saved_by != name and {saved_by, name} != {"TD3", "DDPG"}:
        raise ConfigError(
            f"model {str(path)!r} was saved by {saved_by}, not {name} (--algorithm "
            f"{name.lower()}): give --algorithm {saved_by.lower()} or none"
        )
    errors = []
    for candidate in [name] if name else list(ALGORITHMS):
        try:
            model = getattr(stable_baselines3, candidate).load(
                str(path), device="cpu", custom_objects=saved_objects(path)
            )
        except Exception as exc:  # SB3 raises many kinds; report them all
            errors.append(f"{candidate}: {' '.join(str(exc).split())[:300]}")
            continue
        check_finite_weights(model, path)
        return model
    raise ConfigError(f"could not load {str(path)!r} as an SB3 model ({'; '.join(errors)})")


#: classes that model zips name by a module path they have since left. SB3 pickles the
#: learning-rate schedule by reference, and the models saved before 0.2.5 (the shipped
#: agents trained with ``lr_schedule: linear`` among them) name it by its old module
MOVED_CLASSES = {"thermalsoar.training.train.LinearSchedule": LinearSchedule}


def saved_objects(path: str | Path) -> dict[str, Any]:
    """SB3 ``custom_objects`` for a model zip whose learning-rate schedule is a moved class
    (:data:`MOVED_CLASSES`): the schedule rebuilt from the start rate SB3 keeps beside its
    pickle, so the model loads with the schedule it was saved with (``lr_schedule`` only
    skips its pickle: SB3 derives it from ``learning_rate`` on load). Empty otherwise."""
    try:
        with zipfile.ZipFile(path) as archive:
            data = json.loads(archive.read("data"))
    except (OSError, KeyError, ValueError, zipfile.BadZipFile):
        return {}  # SB3's own load says what is wrong with the file
    item = data.get("learning_rate") if isinstance(data, dict) else None
    if not isinstance(item, dict) or "start" not in item:
        return {}
    for name, cls in MOVED_CLASSES.items():
        if item.get(":type:") == f"<class '{name}'>":
            schedule = cls(float(item["start"]))
            return {"learning_rate": schedule, "lr_schedule": schedule}
    return {}


def check_finite_weights(model: Any, path: str | Path) -> None:
    """Refuse a model whose policy holds NaN or infinite weights (a diverged training
    run): it would fly NaN commands, which the env ends as a diverged flight at once."""
    import torch

    for key, value in model.policy.state_dict().items():
        if torch.is_tensor(value) and value.is_floating_point() and not bool(torch.isfinite(value).all()):
            raise ConfigError(
                f"model {str(path)!r} has non-finite (NaN or infinite) weights in {key}: "
                "its training diverged; it cannot be flown or exported"
            )


def load_policy(spec: str, config: EnvConfig | None = None) -> Policy:
    """A policy from a controller name or a model path, for an env with ``config``.

    A model whose observation shape does not match the config's is refused with the
    two shapes named, rather than failing inside the network.
    """
    if spec in CONTROLLERS:
        return controller_policy(spec, config)
    if not Path(spec).is_file():
        raise ConfigError(
            f"agent must be one of {sorted(CONTROLLERS)}, a model .zip or an exported .onnx file, got {spec!r}"
        )
    if is_onnx(spec):  # exported with `thermalsoar export`: onnxruntime, no torch
        policy: Any = OnnxPolicy(spec)
        shape = policy.observation_shape
        residual = policy.residual
    else:
        policy = ModelPolicy(load_model(spec))
        shape = tuple(policy.model.observation_space.shape)
        residual = residual_of(spec)
    if config is not None:
        expected = (network_input_size(config, residual is not None),)  # a residual net also sees its base
        if shape != expected:
            raise ConfigError(
                f"model {spec!r} expects observations of shape {shape}, "
                f"the env config gives {expected}; fly it with the options it was trained with"
            )
    if residual is not None:
        flown = config or (policy.env_config if is_onnx(spec) else env_config_for(spec))
        policy = ResidualPolicy(policy, residual["base"], residual["scale"], flown)
    return policy


def residual_of(model_path: str | Path) -> dict[str, Any] | None:
    """A residual agent's base and scale, from its run config (None for a network that
    flies alone, or a model without run config)."""
    cfg_path = find_run_config(model_path)
    if cfg_path is None:
        return None
    residual = load_config(cfg_path).residual
    return None if residual is None else {"base": residual.base, "scale": residual.scale}


def env_config_from_file(path: str | Path) -> EnvConfig:
    """EnvConfig from a YAML or JSON file: a run config's ``env`` section with its
    ``plant`` (a field of the run, not of the section), or, when there is no ``env``
    section, the whole mapping. Unknown options raise ConfigError naming them."""
    import json

    import yaml

    file = Path(path)
    try:  # JSON by its own parser: YAML 1.1 reads JSON's 1e-05 as a string
        text = file.read_text()
        data = json.loads(text) if file.suffix.lower() == ".json" else yaml.safe_load(text)
    except (OSError, ValueError, yaml.YAMLError) as exc:
        raise ConfigError(f"cannot read env config {str(file)!r}: {exc}") from exc
    if not isinstance(data, dict):
        raise ConfigError(f"{file.name}: expected a mapping at the top level")
    section = data.get("env", data)
    if not isinstance(section, dict):
        raise ConfigError(f"{file.name}: the 'env' section must be a mapping")
    section = dict(section)
    if "env" in data and "plant" in data:  # a run config: its plant is a top-level field (TrainConfig.plant)
        section["plant"] = data["plant"]
    options = {k: tuple(v) if isinstance(v, list) else v for k, v in section.items()}
    try:
        return EnvConfig().replace(**options)
    except ConfigError as exc:
        raise ConfigError(f"{file.name}: {exc}") from None


def env_config_for(spec: str) -> EnvConfig:
    """The EnvConfig a controller (defaults) or a model (its run config) flies with."""
    return EnvConfig().replace(**env_options_for(spec))

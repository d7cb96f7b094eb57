"""Residual agents: a learned correction on top of a rule-based controller.

The rule-based ArduSoar-style controller (:mod:`thermalsoar.envs.ardusoar`) finds a
thermal from afar and climbs in it, which the searching agents trained from sensor
variables alone did not learn in the time given. A residual agent keeps what the rules
know and learns what they miss (Johannink et al., "Residual reinforcement learning for
robot control", 2019; Silver et al., "Residual policy learning", 2018): its action is

    action = clip(base + scale * a, -1, 1),

where ``base`` is the controller's action for this step and ``a`` the network's, both
in the env's [-1, 1] action units. The network's last layer starts at zero, so an
untrained residual agent flies exactly as its base, and training moves it only where
that pays.

The network sees the env's observation followed by what the base knows (all derived
from the aircraft's own sensors, never the distance to the thermal):

======  ==========================================================  =========
index   feature                                                     scale
======  ==========================================================  =========
0..k-1  the base's action (k = the env's actions)                   as is
k..k+2  the base's mode, one-hot: search, thermal, leave            0 / 1
k+3     the filter's thermal centre ahead of the aircraft           / 100 m
k+4     the filter's thermal centre to the right of the aircraft    / 100 m
k+5     the filter's thermal strength W                             / 5 m/s
======  ==========================================================  =========

(the last three are 0 outside the thermal mode; all clipped to [-1, 1]).

:class:`ResidualPolicy` flies it, through the same policy interface as every agent,
so ``fly``, ``evaluate``, the experiments and the MAVLink bridge fly it unchanged, from
an SB3 model or an exported ONNX file (whose metadata names the base and the scale);
:class:`~thermalsoar.training.learn.residual_vec_env.ResidualVecEnv` trains it. Both run one
base controller per aircraft, fed each step's sensor entries of ``info``. This module
needs neither torch nor Stable-Baselines3, so an ONNX residual agent flies without them.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from thermalsoar.envs.ardusoar import LEAVE, SEARCH, THERMAL
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.episodes import Policy
from thermalsoar.training.policies.scripted import controller_policy

MODES = (SEARCH, THERMAL, LEAVE)
#: features the base adds after its action: mode one-hot, centre ahead / right, strength
N_STATE_FEATURES = len(MODES) + 3
CENTRE_SCALE_M = 100.0
STRENGTH_SCALE_MPS = 5.0


def n_features(config: EnvConfig) -> int:
    """How many values the base adds to the env's observation."""
    return len(config.actions) + N_STATE_FEATURES


def network_input_size(config: EnvConfig, residual: bool) -> int:
    """How many values a policy network flying ``config`` takes: the env's observation,
    then, for a residual agent, its base's features."""
    return (config.memory + 1) * len(config.observation) + (n_features(config) if residual else 0)


def residual_action(base: np.ndarray, correction: np.ndarray, scale: float) -> np.ndarray:
    """The action flown: the base's plus the scaled correction, within [-1, 1]."""
    return np.clip(
        np.asarray(base, dtype=np.float32) + np.float32(scale) * np.clip(correction, -1.0, 1.0), -1.0, 1.0
    ).astype(np.float32)


class BaseFeatures:
    """One aircraft's base controller and the features it adds to the observation.

    Args:
        base: the controller's name (see ``training.policies.policy.CONTROLLERS``; one with a
            thermal filter, like "ardusoar").
        config: the env config the aircraft flies (actions, limits, glider).
    """

    def __init__(self, base: str, config: EnvConfig) -> None:
        self.controller = controller_policy(base, config)
        if not hasattr(self.controller, "ekf") or not hasattr(self.controller, "mode"):
            raise ConfigError(f"residual.base must be a controller with a thermal filter (ardusoar), got {base!r}")
        self.n_actions = len(config.actions)

    def __call__(self, observation: np.ndarray, info: dict[str, Any]) -> tuple[np.ndarray, np.ndarray]:
        """(the base's action, the features) for one step's observation and info."""
        c = self.controller
        base = np.asarray(c(observation, info), dtype=np.float32)
        state = np.zeros(N_STATE_FEATURES, dtype=np.float32)
        state[MODES.index(c.mode)] = 1.0
        if c.mode == THERMAL:
            north, east = c.ekf.centre_ne_m
            heading = float(info.get("heading_rad", 0.0))
            ch, sh = math.cos(heading), math.sin(heading)
            state[3] = (north * ch + east * sh) / CENTRE_SCALE_M
            state[4] = (-north * sh + east * ch) / CENTRE_SCALE_M
            state[5] = c.ekf.strength_mps / STRENGTH_SCALE_MPS
        return base, np.clip(np.concatenate([base, state]), -1.0, 1.0).astype(np.float32)


class ResidualPolicy:
    """A residual agent as a policy: ``action = policy(observation, info)``.

    Args:
        network: the learned part, ``network(augmented observation, info) -> correction``
            (a deterministic SB3 model or an exported ONNX policy).
        base: the base controller's name.
        scale: the correction's scale.
        config: the env config flown.
    """

    def __init__(self, network: Policy, base: str, scale: float, config: EnvConfig) -> None:
        self.network = network
        self.features = BaseFeatures(base, config)
        self.scale = float(scale)
        self.base_name = base

    @property
    def model(self) -> Any:
        """The network's SB3 model (None for an exported network)."""
        return getattr(self.network, "model", None)

    @property
    def description(self) -> str:
        """One line for logs: the network and its base."""
        inner = getattr(self.network, "description", None) or type(self.model).__name__
        return f"residual agent on the {self.base_name} controller (scale {self.scale:g}): {inner}"

    def reset(self) -> None:
        """Forget the flight (the base also notices a new episode by its clock)."""
        self.features.controller.reset()

    def __call__(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        base, features = self.features(observation, info)
        augmented = np.concatenate([np.asarray(observation, dtype=np.float32), features])
        return residual_action(base, self.network(augmented, info), self.scale)


def zero_last_layer(model: Any, action_std: float) -> None:
    """Start a PPO residual agent as its base: the action mean's layer at zero and the
    exploration noise at ``action_std`` (in [-1, 1] action units)."""
    import torch

    with torch.no_grad():
        model.policy.action_net.weight.zero_()
        model.policy.action_net.bias.zero_()
        model.policy.log_std.fill_(math.log(action_std))

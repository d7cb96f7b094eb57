"""Training envs for a residual agent (:mod:`thermalsoar.training.policies.residual`).

SB3 sees the network's action (a correction) and the observation the network flies with
(the env's, then the base's features); the envs below see the action flown.
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from stable_baselines3.common.vec_env import VecEnv, VecEnvWrapper
from stable_baselines3.common.vec_env.base_vec_env import VecEnvStepReturn

from thermalsoar.envs.config import EnvConfig
from thermalsoar.training.policies.residual import BaseFeatures, n_features, residual_action


class ResidualVecEnv(VecEnvWrapper):
    """Training envs for a residual agent: the learner's actions are corrections.

    Wraps the raw vec env (below VecMonitor and VecNormalize, whose own ``reset_infos``
    are empty): after an automatic reset the base is fed the new episode's first info
    (``venv.reset_infos``), and a finished episode's ``terminal_observation`` gets the
    features of its last step.
    """

    def __init__(self, venv: VecEnv, base: str, scale: float, config: EnvConfig) -> None:
        n = int(venv.observation_space.shape[0]) + n_features(config)
        super().__init__(venv, observation_space=spaces.Box(-1.0, 1.0, shape=(n,), dtype=np.float32))
        self.scale = float(scale)
        self.bases = [BaseFeatures(base, config) for _ in range(venv.num_envs)]
        self._base_actions = np.zeros((venv.num_envs, len(config.actions)), dtype=np.float32)

    def _augment(self, i: int, obs: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        base, features = self.bases[i](obs, info)
        self._base_actions[i] = base
        return np.concatenate([obs, features]).astype(np.float32)

    def reset(self) -> np.ndarray:
        obs = self.venv.reset()
        infos = self.venv.reset_infos
        for b in self.bases:
            b.controller.reset()
        return np.stack([self._augment(i, obs[i], infos[i]) for i in range(self.num_envs)])

    def step_async(self, actions: np.ndarray) -> None:
        self.venv.step_async(residual_action(self._base_actions, actions, self.scale))

    def step_wait(self) -> VecEnvStepReturn:
        obs, rewards, dones, infos = self.venv.step_wait()
        out = []
        for i in range(self.num_envs):
            if dones[i]:
                last = infos[i].get("terminal_observation")
                if last is not None:  # the features of the last step, for the value's bootstrap
                    infos[i]["terminal_observation"] = self._augment(i, last, infos[i])
                out.append(self._augment(i, obs[i], self.venv.reset_infos[i]))
            else:
                out.append(self._augment(i, obs[i], infos[i]))
        return np.stack(out), rewards, dones, infos

"""The batched point-mass env as a Stable-Baselines3 ``VecEnv``: what training steps.

The batched task (:class:`~thermalsoar.envs.vec_env.BatchedSoaringTask`) flies N gliders
as arrays and knows no learning library; SB3's learners want its ``VecEnv`` API instead
of gymnasium's: ``reset()`` returning observations only, ``step_async`` / ``step_wait``
returning ``(obs, rewards, dones, infos)`` with one info dict per env, and an ended
episode's last observation and time limit under SB3's keys (``terminal_observation``,
``TimeLimit.truncated``). This module is that view, and the only place the batched
env meets SB3, so that envs/ imports no learning library (gymnasium's own vector API:
:class:`~thermalsoar.envs.vector_env.ThermalSoaringVectorEnv`).

Seeded with s (``PointMassVecEnv(n, seed=s)`` or SB3's ``seed(s)``), env i flies as the
scalar ``ThermalSoaringEnv`` reset with seed s + i, through SB3's auto-resets.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any

import numpy as np
from stable_baselines3.common.vec_env.base_vec_env import VecEnv, VecEnvIndices, VecEnvObs, VecEnvStepReturn

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.vec_env import BatchedSoaringTask


class PointMassVecEnv(BatchedSoaringTask, VecEnv):
    """N ThermalSoaring-v0 envs on the point-mass plant, stepped as arrays (SB3 ``VecEnv``).

    Args:
        n_envs: number of envs (gliders).
        seed: seed of env 0 (env i gets ``seed + i``) at the first :meth:`reset`, as
            SB3's ``seed()``; None draws fresh entropy per env.
        config: a base :class:`EnvConfig` (as the scalar env's ``config=``).
        **env_options: fields of :class:`EnvConfig`; the plant must be "pointmass".
    """

    # a step's info says it was not cut by the time limit unless its episode ended so
    _step_info_extra = {"TimeLimit.truncated": False}

    def __init__(
        self, n_envs: int = 1, seed: int | None = None, config: EnvConfig | None = None, **env_options: Any
    ) -> None:
        BatchedSoaringTask.__init__(self, n_envs, None, config, **env_options)
        VecEnv.__init__(self, self.num_envs, self.single_observation_space, self.single_action_space)
        self._actions: np.ndarray | None = None
        if seed is not None:
            self.seed(seed)

    def reset(self) -> VecEnvObs:
        return self.reset_all()

    def step_async(self, actions: np.ndarray) -> None:
        """Check the actions (ValueError if malformed or not finite; nothing changes then)."""
        self._actions = self.commands.check_batch(actions)

    def step_wait(self) -> VecEnvStepReturn:
        self._require_started()
        if self._actions is None:
            raise RuntimeError("call step_async() before step_wait()")
        a, self._actions = self._actions, None
        out = self.step_batch(a)
        for j, i in enumerate(out.ended.tolist()):
            info = out.infos[i]
            dict.__setitem__(info, "terminal_observation", out.final_obs[j])  # final_obs is already a private copy
            dict.__setitem__(info, "TimeLimit.truncated", bool(out.truncated[i]))
        return out.obs, out.reward.astype(np.float32), out.terminated | out.truncated, out.infos

    def get_images(self) -> Sequence[np.ndarray | None]:
        return [None] * self.num_envs

    def env_is_wrapped(self, wrapper_class: type, indices: VecEnvIndices = None) -> list[bool]:
        return [False for _ in self._indices(indices)]

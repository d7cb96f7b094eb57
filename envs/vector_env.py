"""The batched point-mass env as a gymnasium ``VectorEnv``: the env id's vector entry point.

Why: users of gymnasium's own vector API (CleanRL-style training loops, gymnasium's
vector wrappers) get the fast batched env, N gliders stepped as arrays
(:class:`~thermalsoar.envs.vec_env.BatchedSoaringTask`), without Stable-Baselines3::

    envs = gymnasium.make_vec("thermalsoar/ThermalSoaring-v0", num_envs=64,
                              vectorization_mode="vector_entry_point", episode_s=300.0)
    obs, infos = envs.reset(seed=0)  # env i as ThermalSoaringEnv reset with seed 0 + i

Observations, actions, rewards and infos are the scalar env's
(:class:`~thermalsoar.envs.soaring_env.ThermalSoaringEnv`; its module docstring has the
observation and action tables), batched: ``observation_space`` / ``action_space`` are
``single_observation_space`` / ``single_action_space`` (the scalar env's Boxes) with a
leading axis of ``num_envs``; observations float32, rewards float64.

Autoreset is :attr:`~gymnasium.vector.AutoresetMode.SAME_STEP`, as the batch resets ended
envs within the step: an ended env's row of the step's observations is its new episode's
first, its last observation is ``infos["final_obs"][i]`` and its last step's info
(``termination``, ``episode_summary``, ``reward_terms``...) ``infos["final_info"]``, with
the masks ``_final_obs`` / ``_final_info``, and its top-level info is the new episode's
reset info, as gymnasium's ``SyncVectorEnv`` fills them in that mode. Infos are
gymnasium's dict of arrays with ``_key`` masks, equal to ``VectorEnv._add_info``'s, but
built from the step's arrays (:meth:`~thermalsoar.envs.step_info.Frame.columns`) rather
than from N dicts. A config the batch cannot fly (``batch_refusal``: the JSBSim plant,
autopilot limits, plant options) is a :class:`~thermalsoar.envs.errors.ConfigError`
naming why; ``vectorization_mode="sync"`` flies it with N scalar envs.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence
from typing import Any

import numpy as np
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.vec_env import BatchedSoaringTask


class ThermalSoaringVectorEnv(BatchedSoaringTask, VectorEnv[np.ndarray, np.ndarray, np.ndarray]):
    """N ThermalSoaring-v0 envs on the point-mass plant, stepped as arrays (gymnasium ``VectorEnv``).

    Args:
        num_envs: number of envs (gliders).
        config: a base :class:`EnvConfig` (as the scalar env's ``config=``).
        render_mode: must be None (the batch draws nothing).
        **env_options: fields of :class:`EnvConfig` (the scalar env's options); the plant
            must be "pointmass".

    Besides gymnasium's API it has the batch's: ``call`` / ``get_attr`` / ``set_attr``
    reach each env's curriculum hooks and state (``call("set_wind_range", 0.0, 4.0)``).
    """

    metadata = {"autoreset_mode": AutoresetMode.SAME_STEP, "render_modes": []}
    _count_name = "num_envs"

    def __init__(
        self, num_envs: int = 1, config: EnvConfig | None = None, render_mode: str | None = None, **env_options: Any
    ) -> None:
        if render_mode is not None:
            raise ConfigError(f"render_mode must be None for the batched env, got {render_mode!r}")
        BatchedSoaringTask.__init__(self, num_envs, None, config, **env_options)
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)

    def _refusal_message(self, refusal: str) -> str:
        return (
            f"the batched env (the vector_entry_point of thermalsoar/ThermalSoaring-v0) cannot fly this config: "
            f"{refusal}; make_vec(..., vectorization_mode='sync') flies it with one scalar env each"
        )

    def reset(
        self, *, seed: int | Sequence[int | None] | None = None, options: dict[str, Any] | None = None
    ) -> tuple[np.ndarray, dict[str, Any]]:
        """New episodes for every env: ``seed`` s seeds env i with s + i (a list: one seed
        per env; None: each env's generator goes on), ``options`` (the scalar env's reset
        options) go to every env."""
        if isinstance(seed, (int, np.integer)):
            self.seed(int(seed))
        elif seed is not None:
            self.seed_each(list(seed))
        if options is not None:
            self.set_options(options)
        obs = self.reset_all()
        return obs, stack_infos([dict(info) for info in self.reset_infos], range(self.num_envs), self.num_envs)

    def step(self, actions: np.ndarray) -> tuple[np.ndarray, np.ndarray, np.ndarray, np.ndarray, dict[str, Any]]:
        """One decision of every env; ended envs are reset within the step (module docstring)."""
        out = self.step_batch(self.commands.check_batch(actions))
        infos = out.frame.columns()
        if out.reset_frame is not None:
            n, ended = self.num_envs, out.ended
            final_obs = np.full(n, None, dtype=object)
            for j, i in enumerate(ended.tolist()):
                final_obs[i] = out.final_obs[j]
            final_info = stack_infos([dict(out.infos[i]) for i in ended.tolist()], ended.tolist(), n)
            _overwrite(infos, out.reset_frame.columns(), ended, n)  # as SyncVectorEnv: the new episodes' reset infos
            mask = np.zeros(n, dtype=np.bool_)
            mask[ended] = True
            infos.update(final_obs=final_obs, _final_obs=mask, final_info=final_info, _final_info=mask.copy())
        return out.obs, out.reward, out.terminated, out.truncated, infos

    def call(self, name: str, *args: Any, **kwargs: Any) -> tuple[Any, ...]:
        """Each env's ``name``: called with the arguments if a method, else its value (as
        ``SyncVectorEnv.call``)."""
        values = self.get_attr(name)
        return tuple(v(*args, **kwargs) if callable(v) else v for v in values)

    def close(self, **kwargs: Any) -> None:
        VectorEnv.close(self, **kwargs)

    def close_extras(self, **kwargs: Any) -> None:
        BatchedSoaringTask.close(self)


def stack_infos(infos: Sequence[dict[str, Any]], indices: Iterable[int], n: int) -> dict[str, Any]:
    """Gymnasium's vector form of the info ``infos[j]`` of env ``indices[j]`` (indices
    ascending), equal to ``VectorEnv._add_info`` called for each in turn, but with one
    array and mask per key rather than one per key and env."""
    pairs: dict[str, tuple[list[int], list[Any]]] = {}
    for i, info in zip(indices, infos):
        for key, value in info.items():
            rows, values = pairs.setdefault(key, ([], []))
            rows.append(i)
            values.append(value)
    out: dict[str, Any] = {}
    for key, (rows, values) in pairs.items():
        first = values[0]
        if isinstance(first, dict):
            out[key] = stack_infos(values, rows, n)
        else:
            array = _empty(first, n)
            for i, value in zip(rows, values):
                array[i] = value
            out[key] = array
        mask = np.zeros(n, dtype=np.bool_)
        mask[rows] = True
        out[f"_{key}"] = mask
    return out


def _empty(value: Any, n: int) -> np.ndarray:
    """The array ``_add_info`` makes for a key whose first value is ``value``."""
    if type(value) in (int, float, bool) or isinstance(value, np.number):
        return np.zeros(n, dtype=type(value))
    if isinstance(value, np.ndarray):
        return np.zeros((n, *value.shape), dtype=value.dtype)
    return np.full(n, None, dtype=object)


def _overwrite(infos: dict[str, Any], columns: dict[str, Any], rows: np.ndarray, n: int) -> None:
    """Envs ``rows`` of ``infos`` get the info ``columns`` (one entry per row); a key
    ``columns`` lacks is dropped for them, and where no env is left with it, altogether."""
    for key in [k for k in infos if not k.startswith("_")]:
        if key not in columns:
            _drop(infos, key, rows)
            if not infos[f"_{key}"].any():
                del infos[key], infos[f"_{key}"]
    for key, value in columns.items():
        if key.startswith("_"):
            continue
        if isinstance(value, dict):
            _overwrite(infos.setdefault(key, {}), value, rows, n)
        else:
            if key not in infos:
                infos[key] = _empty(value[0], n)
            infos[key][rows] = value
        infos.setdefault(f"_{key}", np.zeros(n, dtype=np.bool_))[rows] = True


def _drop(infos: dict[str, Any], key: str, rows: np.ndarray) -> None:
    """Envs ``rows`` have no ``key`` (as if ``_add_info`` never saw it there): default value, mask off."""
    value = infos[key]
    if isinstance(value, dict):
        for inner in [k for k in value if not k.startswith("_")]:
            _drop(value, inner, rows)
    else:
        value[rows] = None if value.dtype == object else 0
    infos[f"_{key}"][rows] = False

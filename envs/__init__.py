"""Gymnasium environments, atmosphere and plants of thermalsoar.

Importing this package registers ``thermalsoar/ThermalSoaring-v0``: ``gymnasium.make``
builds the scalar env (:class:`~thermalsoar.envs.soaring_env.ThermalSoaringEnv`) and
``gymnasium.make_vec(ENV_ID, num_envs=N, vectorization_mode="vector_entry_point", **options)``
the batched point-mass env, N gliders stepped as arrays
(:class:`~thermalsoar.envs.vector_env.ThermalSoaringVectorEnv`, a gymnasium ``VectorEnv``).
Both are imported on first use, so importing the package stays cheap. Stable-Baselines3's
view of the batched env is ``thermalsoar.training.learn.sb3_vec_env.PointMassVecEnv``: envs/
imports no learning library.
"""

from __future__ import annotations

from typing import Any

import gymnasium

ENV_ID = "thermalsoar/ThermalSoaring-v0"


def register_envs() -> None:
    """Register the env ids with gymnasium (idempotent)."""
    if ENV_ID not in gymnasium.registry:
        gymnasium.register(
            id=ENV_ID,
            entry_point="thermalsoar.envs.soaring_env:ThermalSoaringEnv",
            vector_entry_point="thermalsoar.envs.vector_env:ThermalSoaringVectorEnv",
            max_episode_steps=None,
        )


register_envs()

__all__ = ["ENV_ID", "ThermalSoaringVectorEnv", "register_envs"]


def __getattr__(name: str) -> Any:
    if name == "ThermalSoaringVectorEnv":
        # lazy: loads numba, which importing this module does not need
        from thermalsoar.envs.vector_env import ThermalSoaringVectorEnv

        return ThermalSoaringVectorEnv
    if name == "PointMassVecEnv":  # its old home: say where it went
        raise AttributeError(
            "thermalsoar.envs.PointMassVecEnv moved: the SB3 VecEnv is "
            "thermalsoar.training.learn.sb3_vec_env.PointMassVecEnv, gymnasium's vector env "
            "thermalsoar.envs.ThermalSoaringVectorEnv"
        )
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

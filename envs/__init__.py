"""Gymnasium environments, atmosphere and plants of thermalsoar.

Importing this package registers ``thermalsoar/ThermalSoaring-v0``.
:class:`PointMassVecEnv` (N point-mass envs stepped as arrays, an SB3 VecEnv) is
imported on first use, so importing the package does not import Stable-Baselines3.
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
            max_episode_steps=None,
        )


register_envs()

__all__ = ["ENV_ID", "PointMassVecEnv", "register_envs"]


def __getattr__(name: str) -> Any:
    if name == "PointMassVecEnv":
        from thermalsoar.envs.vec_env import PointMassVecEnv

        return PointMassVecEnv
    raise AttributeError(f"module {__name__!r} has no attribute {name!r}")

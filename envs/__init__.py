"""Gymnasium environments, atmosphere and plants of thermalsoar.

Importing this package registers ``thermalsoar/ThermalSoaring-v0``.
"""

from __future__ import annotations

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

__all__ = ["ENV_ID", "register_envs"]

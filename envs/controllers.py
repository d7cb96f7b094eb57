"""Hand-written controllers that fly the env through its action space.

They are baselines and test pilots: a constant-bank circler (the classic "bank and
hope" thermalling) and a straight glider at best-glide AoA. They act like a policy:
``action = controller(observation, info)``, using the held commands reported in
``info["commands_rad"]`` to step towards their targets within the per-step limits.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

from thermalsoar.envs.actions import ActionLimits


class AttitudeController:
    """Steers the held commands towards a fixed bank and AoA (and zero sideslip)."""

    def __init__(
        self,
        bank_deg: float,
        alpha_deg: float,
        n_actions: int = 2,
        limits: ActionLimits | None = None,
    ) -> None:
        self.bank_rad = math.radians(bank_deg)
        self.alpha_rad = math.radians(alpha_deg)
        self.n_actions = n_actions
        self.limits = limits if limits is not None else ActionLimits()

    def __call__(self, observation: np.ndarray, info: dict[str, Any]) -> np.ndarray:
        bank, alpha, beta = info["commands_rad"]
        lim = self.limits
        action = [
            (self.bank_rad - bank) / lim.bank_step_rad,
            (self.alpha_rad - alpha) / lim.alpha_step_rad,
            -beta / lim.sideslip_step_rad,
        ][: self.n_actions]
        return np.clip(np.array(action, dtype=np.float32), -1.0, 1.0)


def circling_controller(bank_deg: float = 30.0, alpha_deg: float = 12.0, n_actions: int = 2) -> AttitudeController:
    """Constant-bank circling, near the best steady circle of the vulture glider."""
    return AttitudeController(bank_deg, alpha_deg, n_actions)


def straight_controller(alpha_deg: float = 6.0, n_actions: int = 2) -> AttitudeController:
    """Wings level at about the best-glide AoA."""
    return AttitudeController(0.0, alpha_deg, n_actions)

"""The agent's action: scaled changes of bank, angle of attack and (optionally) sideslip.

Each decision step the policy outputs values in [-1, 1]; they are scaled to per-step
changes (nominal +-15 deg of bank, +-10 deg of AoA) and added to the held commands,
which are clipped to their limits (nominal +-50 deg, +-30 deg). The same integrator is
used by the env and by the MAVLink bridge so both command the same attitudes.

Out-of-range action values are clipped to [-1, 1]; non-finite values are rejected with
ValueError, so a broken policy never turns into a NaN state.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.validation import check_number

ACTION_SETS = (("bank",), ("bank", "alpha"), ("bank", "alpha", "sideslip"))


@dataclass(frozen=True)
class ActionLimits:
    """Per-step change and absolute limit of each commanded angle, radians."""

    bank_step_rad: float = math.radians(15.0)
    alpha_step_rad: float = math.radians(10.0)
    sideslip_step_rad: float = math.radians(5.0)
    bank_limit_rad: float = math.radians(50.0)
    alpha_limit_rad: float = math.radians(30.0)
    sideslip_limit_rad: float = math.radians(10.0)

    def __post_init__(self) -> None:
        for name in self.__dataclass_fields__:
            check_number(name, getattr(self, name), 0.0, math.radians(89.0), low_open=True)


class CommandIntegrator:
    """Holds the commanded attitude and applies scaled action changes to it."""

    def __init__(self, actions: tuple[str, ...] = ("bank", "alpha"), limits: ActionLimits | None = None) -> None:
        actions = tuple(actions)
        if actions not in ACTION_SETS:
            raise ConfigError(f"actions must be one of {[list(a) for a in ACTION_SETS]}, got {list(actions)}")
        self.actions = actions
        self.limits = limits if limits is not None else ActionLimits()
        lim = self.limits
        steps = {"bank": lim.bank_step_rad, "alpha": lim.alpha_step_rad, "sideslip": lim.sideslip_step_rad}
        self._steps = np.array([steps[a] for a in actions])
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(actions),), dtype=np.float32)
        self.bank_rad = 0.0
        self.alpha_rad = 0.0
        self.sideslip_rad = 0.0

    def reset(self, bank_rad: float, alpha_rad: float, sideslip_rad: float = 0.0) -> None:
        lim = self.limits
        self.bank_rad = float(np.clip(bank_rad, -lim.bank_limit_rad, lim.bank_limit_rad))
        self.alpha_rad = float(np.clip(alpha_rad, -lim.alpha_limit_rad, lim.alpha_limit_rad))
        self.sideslip_rad = float(np.clip(sideslip_rad, -lim.sideslip_limit_rad, lim.sideslip_limit_rad))

    def apply(self, action: np.ndarray | list[float]) -> tuple[float, float, float]:
        """Add one action to the commands; returns (bank, alpha, sideslip) in rad."""
        a = np.asarray(action, dtype=float).reshape(-1)
        if a.shape != (len(self.actions),):
            raise ValueError(f"action must have shape ({len(self.actions)},) for {list(self.actions)}, got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action must be finite, got {a.tolist()}")
        delta = np.clip(a, -1.0, 1.0) * self._steps
        lim = self.limits
        b = self.bank_rad + delta[0]
        self.bank_rad = -lim.bank_limit_rad if b < -lim.bank_limit_rad else min(b, lim.bank_limit_rad)
        if len(delta) > 1:
            al = self.alpha_rad + delta[1]
            self.alpha_rad = -lim.alpha_limit_rad if al < -lim.alpha_limit_rad else min(al, lim.alpha_limit_rad)
        if len(delta) > 2:
            be = self.sideslip_rad + delta[2]
            self.sideslip_rad = (
                -lim.sideslip_limit_rad if be < -lim.sideslip_limit_rad else min(be, lim.sideslip_limit_rad)
            )
        return self.bank_rad, self.alpha_rad, self.sideslip_rad

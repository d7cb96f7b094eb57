"""The agent's action: scaled changes of bank, angle of attack and (optionally) sideslip.

Each decision step the policy outputs values in [-1, 1]; they are scaled to per-step
changes (nominal +-15 deg of bank, +-10 deg of AoA) and added to the held commands,
which are clipped to their limits (nominal +-50 deg, +-30 deg). The same integrator is
used by the scalar env, the batched env (N gliders at once) and the MAVLink bridge, so
all command the same attitudes.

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
    """Holds the commanded attitude of ``n_envs`` gliders and applies scaled action changes.

    Written once on arrays (``rad``: bank, AoA and sideslip rows, one column per glider)
    for the batched env; the scalar env and the MAVLink bridge use ``n_envs=1`` through
    :meth:`apply` and the ``bank_rad`` / ``alpha_rad`` / ``sideslip_rad`` floats.
    """

    def __init__(
        self, actions: tuple[str, ...] = ("bank", "alpha"), limits: ActionLimits | None = None, n_envs: int = 1
    ) -> None:
        actions = tuple(actions)
        if actions not in ACTION_SETS:
            raise ConfigError(f"actions must be one of {[list(a) for a in ACTION_SETS]}, got {list(actions)}")
        if isinstance(n_envs, bool) or not isinstance(n_envs, (int, np.integer)) or n_envs < 1:
            raise ConfigError(f"n_envs must be an integer >= 1, got {n_envs!r}")
        self.actions = actions
        self.limits = limits if limits is not None else ActionLimits()
        lim = self.limits
        steps = {"bank": lim.bank_step_rad, "alpha": lim.alpha_step_rad, "sideslip": lim.sideslip_step_rad}
        self._steps = np.array([steps[a] for a in actions])
        self._limits = np.array([lim.bank_limit_rad, lim.alpha_limit_rad, lim.sideslip_limit_rad])
        self._acted_limits = self._limits[: len(actions), None]  # the rows actions change, as a column
        self.action_space = spaces.Box(-1.0, 1.0, shape=(len(actions),), dtype=np.float32)
        self.n_envs = int(n_envs)
        #: the held commands, rad: rows bank, AoA, sideslip; one column per glider
        self.rad = np.zeros((3, self.n_envs))

    def reset(
        self,
        bank_rad: float | np.ndarray,
        alpha_rad: float | np.ndarray,
        sideslip_rad: float | np.ndarray = 0.0,
        rows: np.ndarray | None = None,
    ) -> None:
        """Start the commands of gliders ``rows`` (default all) at an attitude, clipped to the limits."""
        sel = slice(None) if rows is None else rows
        for j, value in enumerate((bank_rad, alpha_rad, sideslip_rad)):
            self.rad[j, sel] = np.clip(value, -self._limits[j], self._limits[j])

    def apply_batch(self, actions: np.ndarray) -> np.ndarray:
        """Add one action per glider (shape (n_envs, len(actions)); (n_envs,) for one action)
        to the commands; returns ``rad``. Malformed or non-finite actions raise ValueError
        naming the gliders, and change nothing."""
        return self._add(self.check_batch(actions))

    def _add(self, a: np.ndarray) -> np.ndarray:
        """Checked actions (n_envs, len(actions)) scaled and added, each row clipped to its limit."""
        m, lim = a.shape[1], self._acted_limits
        delta = np.minimum(np.maximum(a, -1.0), 1.0) * self._steps
        self.rad[:m] = np.minimum(np.maximum(self.rad[:m] + delta.T, -lim), lim)
        return self.rad

    def check_batch(self, actions: np.ndarray) -> np.ndarray:
        """``actions`` as an (n_envs, len(actions)) float array, or ValueError."""
        a = np.asarray(actions, dtype=float)
        n, m = self.n_envs, len(self.actions)
        if m == 1 and a.shape == (n,):
            a = a.reshape(n, 1)
        if a.shape != (n, m):
            raise ValueError(f"actions must have shape ({n}, {m}) for {list(self.actions)}, got {a.shape}")
        finite = np.isfinite(a).all(axis=1)
        if not finite.all():
            raise ValueError(f"actions must be finite; env(s) {np.flatnonzero(~finite)[:10].tolist()} are not")
        return a

    def apply(self, action: np.ndarray | list[float]) -> tuple[float, float, float]:
        """One glider's action (``n_envs=1``) added to its commands; returns (bank, alpha, sideslip) in rad."""
        a = np.asarray(action, dtype=float).reshape(-1)
        if a.shape != (len(self.actions),):
            raise ValueError(f"action must have shape ({len(self.actions)},) for {list(self.actions)}, got {a.shape}")
        if not np.all(np.isfinite(a)):
            raise ValueError(f"action must be finite, got {a.tolist()}")
        if self.n_envs != 1:
            raise ValueError(f"apply() takes one glider's action; {self.n_envs} gliders: use apply_batch()")
        bank, alpha, sideslip = self._add(a.reshape(1, -1))[:, 0].tolist()
        return bank, alpha, sideslip

    def _one(self, j: int) -> float:
        if self.n_envs != 1:
            raise ValueError(f"the commands of {self.n_envs} gliders are arrays: read rad[{j}]")
        return float(self.rad[j, 0])

    @property
    def bank_rad(self) -> float:
        return self._one(0)

    @property
    def alpha_rad(self) -> float:
        return self._one(1)

    @property
    def sideslip_rad(self) -> float:
        return self._one(2)

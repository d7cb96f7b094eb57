"""Checks of option values, shared by every config of the project.

Each raises :class:`~thermalsoar.envs.errors.ConfigError` naming the option and the
range it accepts, so a bad value fails where it is given, not deep inside a run.
"""

from __future__ import annotations

import math
from typing import Any

from thermalsoar.envs.errors import ConfigError


def check_number(name: str, value: Any, low: float, high: float, *, low_open: bool = False) -> float:
    """``value`` as a float, if it is a finite number in [low, high] (or (low, high])."""
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{name} must be a number, got {type(value).__name__} {value!r}")
    ok = (low < value if low_open else low <= value) and value <= high
    if not math.isfinite(value) or not ok:
        raise ConfigError(f"{name} must be finite and in {'(' if low_open else '['}{low}, {high}], got {value}")
    return float(value)


def check_int(name: str, value: Any, low: int, high: int) -> int:
    """``value`` as an int, if it is an integer in [low, high]."""
    if isinstance(value, bool) or not isinstance(value, int) or not low <= value <= high:
        raise ConfigError(f"{name} must be an integer in [{low}, {high}], got {value!r}")
    return int(value)


def check_pair(name: str, value: Any, low: float, high: float) -> tuple[float, float]:
    """A (low, high) pair within [low, high]; a single number means (value, value)."""
    if isinstance(value, (int, float)) and not isinstance(value, bool):
        value = (value, value)
    if not isinstance(value, (tuple, list)) or len(value) != 2:
        raise ConfigError(f"{name} must be a number or a (low, high) pair, got {value!r}")
    lo = check_number(f"{name}[0]", value[0], low, high)
    hi = check_number(f"{name}[1]", value[1], low, high)
    if lo > hi:
        raise ConfigError(f"{name} must have low <= high, got {value!r}")
    return lo, hi

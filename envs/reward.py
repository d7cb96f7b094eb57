"""Reward of the soaring task, term by term (paper "Reward").

    climb      v_z, the mean climb rate over the decision step, m/s
    center     P_center = -d / center_scale_m, d the horizontal distance to the moving
               thermal centre (never observed by the agent)
    stability  P_stab = -stability_penalty_per_s * seconds left, once, when the glider
               goes unstable (a loop in pitch, or the flight model diverging)
    crash      -crash_penalty, once, when the glider reaches the ground

The terms are returned separately so they can be logged; the reward is their sum.
Disabled terms are reported as 0.0 so every step's dict has the same keys.
:func:`reward_term_arrays` is the same for N envs at once (the batched env); element i
of each array is what :func:`reward_terms` gives for env i.
"""

from __future__ import annotations

from typing import cast

import numpy as np

from thermalsoar.envs.config import REWARD_TERMS, EnvConfig


def reward_terms(
    config: EnvConfig,
    climb_mps: float,
    distance_m: float,
    unstable: bool,
    crashed: bool,
    seconds_left: float,
) -> dict[str, float]:
    """The enabled reward terms of one step, keyed by name."""
    enabled = config.reward_terms
    terms = dict.fromkeys(REWARD_TERMS, 0.0)
    if "climb" in enabled:
        terms["climb"] = climb_mps
    if "center" in enabled:
        terms["center"] = -distance_m / config.center_scale_m
    if unstable and "stability" in enabled:
        terms["stability"] = -config.stability_penalty_per_s * max(seconds_left, 0.0)
    if crashed and "crash" in enabled:
        terms["crash"] = -config.crash_penalty
    return terms


def reward_term_arrays(
    config: EnvConfig,
    climb_mps: np.ndarray,
    distance_m: np.ndarray,
    unstable: np.ndarray,
    crashed: np.ndarray,
    seconds_left: np.ndarray,
) -> dict[str, np.ndarray]:
    """:func:`reward_terms` of n envs: arrays of shape (n,) in, one array per term out."""
    enabled = config.reward_terms
    zero = np.zeros(np.shape(climb_mps))
    terms = dict.fromkeys(REWARD_TERMS, zero)
    if "climb" in enabled:
        terms["climb"] = np.asarray(climb_mps, dtype=float)
    if "center" in enabled:
        terms["center"] = -np.asarray(distance_m, dtype=float) / config.center_scale_m
    if "stability" in enabled:
        left = np.maximum(seconds_left, 0.0)
        terms["stability"] = np.where(unstable, -config.stability_penalty_per_s * left, 0.0)
    if "crash" in enabled:
        terms["crash"] = np.where(crashed, -config.crash_penalty, 0.0)
    return terms


def total_reward(terms: dict[str, np.ndarray]) -> np.ndarray:
    """The reward: the terms summed in :data:`REWARD_TERMS` order, as the scalar env's
    ``sum(terms.values())`` adds them (floating-point sums depend on the order)."""
    total: float | np.ndarray = 0.0
    for name in REWARD_TERMS:
        total = total + terms[name]
    return cast(np.ndarray, total)  # REWARD_TERMS is not empty: an array was added

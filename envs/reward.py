"""Reward of the soaring task, term by term (paper "Reward").

    climb      v_z, the mean climb rate over the decision step, m/s
    center     P_center = -d / center_scale_m, d the horizontal distance to the moving
               thermal centre (never observed by the agent)
    stability  P_stab = -stability_penalty_per_s * seconds left, once, when the glider
               goes unstable (a loop in pitch, or the flight model diverging)
    crash      -crash_penalty, once, when the glider reaches the ground

The terms are returned separately so they can be logged; the reward is their sum.
Disabled terms are reported as 0.0 so every step's dict has the same keys. Written once
for N envs (:func:`reward_term_arrays`): the batched env's arrays, and the scalar env's
terms as N = 1.
"""

from __future__ import annotations

from typing import cast

import numpy as np

from thermalsoar.envs.config import REWARD_TERMS, EnvConfig


def reward_term_arrays(
    config: EnvConfig,
    climb_mps: np.ndarray,
    distance_m: np.ndarray,
    unstable: np.ndarray,
    crashed: np.ndarray,
    seconds_left: np.ndarray,
) -> dict[str, np.ndarray]:
    """The enabled reward terms of n envs' step, keyed by name: arrays of shape (n,) in,
    one array per term out (the disabled ones zeros)."""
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
    """The reward: the terms summed in :data:`REWARD_TERMS` order (floating-point sums
    depend on the order, so every env adds them so)."""
    total: float | np.ndarray = 0.0
    for name in REWARD_TERMS:
        total = total + terms[name]
    return cast(np.ndarray, total)  # REWARD_TERMS is not empty: an array was added

"""Reward of the soaring task, term by term (paper "Reward").

    climb      v_z, the mean climb rate over the decision step, m/s
    center     P_center = -d / center_scale_m, d the horizontal distance to the moving
               thermal centre (never observed by the agent)
    stability  P_stab = -stability_penalty_per_s * seconds left, once, when the glider
               goes unstable (a loop in pitch, or the flight model diverging)
    crash      -crash_penalty, once, when the glider reaches the ground

The terms are returned separately so they can be logged; the reward is their sum.
Disabled terms are reported as 0.0 so every step's dict has the same keys. Written once
(:func:`reward_terms`), on the batched env's arrays and the scalar env's floats alike.
"""

from __future__ import annotations

import numpy as np

from thermalsoar.envs.config import REWARD_TERMS, EnvConfig
from thermalsoar.envs.task import Numeric


def reward_terms(
    config: EnvConfig,
    climb_mps: Numeric,
    distance_m: Numeric,
    unstable: Numeric,
    crashed: Numeric,
    seconds_left: Numeric,
) -> dict[str, Numeric]:
    """The enabled reward terms of a step, keyed by name (the disabled ones zero): for n
    envs, arrays of shape (n,) in and one array per term out; for one env, floats (and
    bools) in and floats out. The one-off penalties are written as a bool times a number
    so that the same expression serves both."""
    enabled = config.reward_terms
    zero = np.zeros(climb_mps.shape) if isinstance(climb_mps, np.ndarray) else 0.0  # not climb * 0: NaN * 0 is NaN
    terms: dict[str, Numeric] = dict.fromkeys(REWARD_TERMS, zero)
    if "climb" in enabled:
        terms["climb"] = climb_mps
    if "center" in enabled:
        terms["center"] = -distance_m / config.center_scale_m
    if "stability" in enabled:
        left = seconds_left * (seconds_left > 0.0)
        terms["stability"] = -config.stability_penalty_per_s * left * unstable + 0.0  # + 0.0: no "-0.0" in logs
    if "crash" in enabled:
        terms["crash"] = -config.crash_penalty * crashed + 0.0
    return terms


def total_reward(terms: dict[str, Numeric]) -> Numeric:
    """The reward: the terms summed in :data:`REWARD_TERMS` order (floating-point sums
    depend on the order, so every env adds them so)."""
    total: Numeric = 0.0
    for name in REWARD_TERMS:
        total = total + terms[name]
    return total

"""Reward of the soaring task, term by term (paper "Reward").

    climb      v_z, the mean climb rate over the decision step, m/s
    center     P_center = -d / center_scale_m, d the horizontal distance to the moving
               thermal centre (never observed by the agent)
    stability  P_stab = -stability_penalty_per_s * seconds left, once, when the glider
               goes unstable (a loop in pitch, or the flight model diverging)
    crash      -crash_penalty, once, when the glider reaches the ground

The terms are returned separately so they can be logged; the reward is their sum.
Disabled terms are reported as 0.0 so every step's dict has the same keys.
"""

from __future__ import annotations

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

"""The soaring task's rules, written once on arrays: what the observation reads of a state
and how an episode ends.

The scalar env (:class:`~thermalsoar.envs.soaring_env.ThermalSoaringEnv`) and the batched
env (:class:`~thermalsoar.envs.vec_env.PointMassVecEnv`) fly the same task; so that they
cannot drift apart, each rule here takes arrays of shape (n,) and the scalar env calls it
with n = 1 (as it does :class:`~thermalsoar.envs.actions.CommandIntegrator` for the
commands and :func:`~thermalsoar.envs.reward.reward_term_arrays` for the reward).

Endings, by priority (one per env and step; ``time_limit`` is the env's, after these):

| code | name             | when                                                              |
|------|------------------|-------------------------------------------------------------------|
| 3    | "diverged"       | the flight model's state left its domain (non-finite)             |
| 1    | "crash"          | ground contact, or height <= 0                                    |
| 2    | "instability"    | a completed 360 deg loop in pitch                                 |
| 5    | "movement_error" | "paper" formulation only: ground speed below the wind speed       |
"""

from __future__ import annotations

from typing import Any

import numpy as np

#: info["termination"] by code (0: the episode goes on)
TERMINATIONS = (None, "crash", "instability", "diverged", "time_limit", "movement_error")
CRASH, INSTABILITY, DIVERGED, TIME_LIMIT, MOVEMENT_ERROR = 1, 2, 3, 4, 5
#: the endings the stability penalty applies to (the paper's P_stab: the flight went out of control)
UNSTABLE_ENDINGS = ("instability", "movement_error", "diverged")
#: their codes
UNSTABLE_CODES = (INSTABILITY, MOVEMENT_ERROR, DIVERGED)


def observed_speed_and_course(state: Any, observed_velocity: str) -> tuple[Any, Any]:
    """The speed and course the observation uses, for a PlantState or a BatchState.

    "ground": the paper's V, the ground speed with the climb included, and the course over
    the ground; "air": the airspeed and the air-relative course (a pitot and a compass).
    """
    if observed_velocity == "ground":
        return np.hypot(state.ground_speed_mps, state.climb_mps), state.ground_course_rad
    return state.airspeed_mps, state.heading_rad


def movement_error(dynamics: str | None, speed_mps: Any, wind_mps: Any) -> Any:
    """The published simulator's "movement error": in the "paper" formulation an episode
    ends when the ground speed (the state's V, climb included) falls below the wind speed,
    where that code's equations stop making sense. Works on floats and on arrays."""
    return (dynamics == "paper") & (np.asarray(speed_mps) < np.abs(wind_mps))


def ending_codes(
    dynamics: str | None,
    diverged: np.ndarray,
    ground_contact: np.ndarray,
    height_m: np.ndarray,
    pitch_loop: np.ndarray,
    ground_speed_mps: np.ndarray,
    climb_mps: np.ndarray,
    wind_mps: np.ndarray,
) -> np.ndarray:
    """Each env's ending this step (a code of :data:`TERMINATIONS`, 0: none), by the
    priority of the module's table. A diverged env's other inputs are not looked at (its
    state is the one from before the step)."""
    diverged = np.asarray(diverged, dtype=bool)
    crash = ~diverged & (np.asarray(ground_contact, dtype=bool) | (np.asarray(height_m) <= 0.0))
    instability = ~diverged & ~crash & np.asarray(pitch_loop, dtype=bool)
    stalled = ~diverged & ~crash & ~instability & movement_error(
        dynamics, np.hypot(ground_speed_mps, climb_mps), wind_mps)
    return np.select([diverged, crash, instability, stalled], [DIVERGED, CRASH, INSTABILITY, MOVEMENT_ERROR], 0)

"""The soaring task's rules, written once on arrays: what the observation reads of a state
and how an episode ends.

The scalar env (:class:`~thermalsoar.envs.soaring_env.ThermalSoaringEnv`) and the batched
env (:class:`~thermalsoar.envs.vec_env.BatchedSoaringTask`) fly the same task; so that they
cannot drift apart, each rule here is one expression that takes either arrays of shape
(n,) (the batched env) or one glider's floats (the scalar env, which would otherwise pay
numpy's per-call overhead many times a step), as do
:class:`~thermalsoar.envs.actions.CommandIntegrator` for the commands and
:func:`~thermalsoar.envs.reward.reward_terms` for the reward.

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

#: one glider's float, or an array of shape (n,) for n gliders: what the rules here take
Numeric = float | np.ndarray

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
    return (dynamics == "paper") & (speed_mps < abs(wind_mps))


#: the endings of :func:`ending_codes`, highest priority first
_PRIORITY = (DIVERGED, CRASH, INSTABILITY, MOVEMENT_ERROR)


def ending_codes(
    dynamics: str | None,
    diverged: Any,
    ground_contact: Any,
    height_m: Any,
    pitch_loop: Any,
    ground_speed_mps: Any,
    climb_mps: Any,
    wind_mps: Any,
) -> Any:
    """Each env's ending this step (a code of :data:`TERMINATIONS`, 0: none), by the
    priority of the module's table: arrays of shape (n,) in, an int array out, or one
    glider's floats and bools in, an int out. A diverged env's other inputs do not
    matter (its state is the one from before the step)."""
    hits = (
        diverged,
        ground_contact | (height_m <= 0.0),
        pitch_loop,
        movement_error(dynamics, np.hypot(ground_speed_mps, climb_mps), wind_mps),
    )
    if isinstance(diverged, np.ndarray):
        return np.select([np.asarray(h, dtype=bool) for h in hits], _PRIORITY, 0)
    return next((code for code, hit in zip(_PRIORITY, hits) if hit), 0)

"""ThermalSoaring-v0: find and climb in a thermal that drifts with the wind.

The paper's learning problem (Flato et al. 2024) on either plant: the point-mass glider
of its Eq. 2 ("pointmass", default) or the JSBSim vulture-like glider with its inner
attitude loop ("jsbsim"). The env owns observation, action and reward; the plant only
flies. Each step is one decision (1 s of flight by default).

## Observation (nominal: 6 variables x (1 + 8 memory frames) = 54 values in [-1, 1])

| variable            | meaning                                              | scaled range   |
|---------------------|------------------------------------------------------|----------------|
| airspeed            | speed V: ground speed, climb included ("paper"), else true airspeed | 0..30 m/s |
| climb               | climb rate v_z (ground-referenced, up positive)      | -5..5 m/s      |
| bank                | bank angle sigma                                     | +-50 deg       |
| alpha               | angle of attack                                      | +-30 deg       |
| theta               | heading against the wind, 0 = headwind, mirrored     | +-180 deg      |
| wind                | horizontal wind speed u                              | 0..10 m/s      |
| distance (opt.)     | distance to the thermal centre (privileged)          | 0..200 m       |
| wing_updraft_diff   | right minus left wing-tip updraft (privileged)       | +-0.5 m/s      |

Frames are stacked newest first; at reset the memory holds copies of the first frame.

## Action (nominal: Box(-1, 1, (2,)))

| index | meaning                  | scale per step | limit     |
|-------|--------------------------|----------------|-----------|
| 0     | change of bank           | 15 deg         | +-50 deg  |
| 1     | change of AoA            | 10 deg         | +-30 deg  |
| 2     | change of sideslip (opt) | 5 deg          | +-10 deg  |

Values outside [-1, 1] are clipped; non-finite values raise ValueError.

## Reward
``info["reward_terms"]`` holds climb, center, stability and crash (see
:mod:`thermalsoar.envs.reward`); the reward is their sum.

## Info
Ground truth for rewards and analysis: ``relative_position_ne_m`` and
``distance_to_centre_m`` (to the thermal's centre line; in a field, ``thermals="field"``,
to the nearest living thermal's), ``wind_ned_mps`` (its down part is the updraft),
``reward_terms``. What an aircraft's own sensors give, and all a controller that is to
fly a real aircraft may use (:data:`SENSOR_INFO_KEYS`): ``time_s``, ``position_ned_m``
and ``ground_velocity_ned_mps`` (GPS, in the thermal frame), ``height_m``,
``airspeed_mps`` (pitot), ``climb_mps`` (variometer), ``bank_rad``, ``alpha_rad`` and
``heading_rad`` (attitude, AoA vane; the heading is the course of the air-relative
velocity, the compass heading at zero sideslip), ``wind_estimate_ne_mps`` (the
autopilot's horizontal wind estimate; here the true horizontal wind at the aircraft)
and ``commands_rad`` (the held bank, AoA and sideslip commands).

## Episode end
``terminated`` on reaching the ground ("crash"), a loop in pitch ("instability"), in the
"paper" formulation a ground speed below the wind speed ("movement_error", the published
simulator's own ending) or a diverged flight model ("diverged", the plant is reset
cleanly at the next reset); every one but the crash costs the stability penalty;
``truncated`` when ``episode_s`` has been flown ("time_limit"). ``info["termination"]``
names the cause and the last step's ``info["episode_summary"]`` has the paper's figures.

## Reset options
``wind_mps`` fixes u for the episode; ``start`` (a mapping with any of north_m, east_m,
height_m, heading_rad, airspeed_mps, flight_path_rad) fixes the start, relative to the
thermal frame's origin. Everything else random comes from ``self.np_random``.
"""

from __future__ import annotations

import dataclasses
import math
from typing import Any

import gymnasium as gym
import numpy as np

from thermalsoar.envs.actions import CommandIntegrator
from thermalsoar.envs.aero import glider_preset
from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.autopilot_limits import fly_state_within
from thermalsoar.envs.config import PLANT_REGISTRY, EnvConfig
from thermalsoar.envs.errors import ConfigError, PlantDivergedError
from thermalsoar.envs.metrics import efficiency_bounds, summarize_episode
from thermalsoar.envs.observation import ObservationBuilder, SensorSample
from thermalsoar.envs.plant import Plant, PlantState
from thermalsoar.envs.reward import reward_terms, total_reward
from thermalsoar.envs.starts import sample_start
from thermalsoar.envs.step_info import SoaringInfo, step_info
from thermalsoar.envs.task import (
    CRASH,
    TERMINATIONS,
    UNSTABLE_CODES,
    ending_codes,
    observed_speed_and_course,
)

#: info entries an aircraft measures itself (see "Info" above); the rest is simulation truth
SENSOR_INFO_KEYS = (
    "time_s",
    "position_ned_m",
    "ground_velocity_ned_mps",
    "height_m",
    "airspeed_mps",
    "climb_mps",
    "bank_rad",
    "alpha_rad",
    "heading_rad",
    "wind_estimate_ne_mps",
    "commands_rad",
)
#: how often a field's thermals are recorded in the trajectory (for the plots), s
FIELD_RECORD_EVERY_S = 10.0


def make_plant(config: EnvConfig) -> Plant:
    """The plant an env config asks for (JSBSim is imported only when used)."""
    entry = PLANT_REGISTRY[config.plant]
    return entry.plant_class()(**entry.env_kwargs(config), **config.plant_options)


#: how often, in simulated seconds, an env with autopilot limits re-plans the target it
#: flies (the bridge's default command rate, 10 Hz)
AUTOPILOT_PLAN_S = 0.1


class ThermalSoaringEnv(gym.Env):
    """The soaring task; options are the fields of :class:`EnvConfig` (or ``config=``)."""

    metadata = {"render_modes": ["rgb_array"], "render_fps": 4}

    def __init__(self, render_mode: str | None = None, config: EnvConfig | None = None, **options: Any) -> None:
        if render_mode not in (None, "rgb_array"):
            raise ConfigError(f"render_mode must be None or 'rgb_array', got {render_mode!r}")
        self.render_mode = render_mode
        self.config = (config or EnvConfig()).replace(**options) if options else (config or EnvConfig())
        cfg = self.config
        self.glider = glider_preset(cfg.glider)
        limits = cfg.action_limits()
        self.bounds = efficiency_bounds(
            self.glider, cfg.thermal(), cfg.start_height_m, limits.bank_limit_rad, limits.alpha_limit_rad
        )
        self.observer = ObservationBuilder(cfg.observation, cfg.memory, cfg.sensor_noise_std)
        self.commands = CommandIntegrator(cfg.actions, limits)
        self._autopilot = cfg.autopilot_limits()
        #: decisions of this episode whose commands the autopilot's limits changed
        self.clipped_decisions = 0
        self.observation_space = self.observer.observation_space
        self.action_space = self.commands.action_space
        self.plant = make_plant(cfg)
        self._wind_range = cfg.wind_range_mps
        self._start_distance = cfg.start_distance_m
        self.atmosphere: Atmosphere | None = None
        self._state: PlantState | None = None
        self._obs: np.ndarray | None = None
        self._return = 0.0
        self._done = True
        self._field_recorded_s = -math.inf
        self.trajectory: dict[str, list[Any]] = {}

    # -- curriculum hook -----------------------------------------------------------------
    def set_wind_range(self, low_mps: float, high_mps: float) -> None:
        """Change the range u is drawn from at the next reset (for curricula)."""
        self.config.replace(wind_range_mps=(low_mps, high_mps))  # validates
        self._wind_range = (float(low_mps), float(high_mps))

    def set_start_distance(self, low_m: float, high_m: float) -> None:
        """Change how far from the thermal's centre the next episodes start (curricula)."""
        self.config.replace(start_distance_m=(low_m, high_m))  # validates
        self._start_distance = (float(low_m), float(high_m))

    @property
    def wind_range_mps(self) -> tuple[float, float]:
        return self._wind_range

    # -- gymnasium API ---------------------------------------------------------------------
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        self.atmosphere, ic = sample_start(self.config, self.np_random, self._wind_range, self._start_distance, options)
        self.commands.reset(ic.bank_rad, ic.alpha_rad, 0.0)
        self._state = self.plant.reset(ic, self.atmosphere)
        self.clipped_decisions = 0
        self._return = 0.0
        self._done = False
        self.trajectory = {
            k: []
            for k in (
                "time_s",
                "north_m",
                "east_m",
                "height_m",
                "distance_m",
                "climb_mps",
                "bank_rad",
                "alpha_rad",
                "centre_north_m",
                "centre_east_m",
                "thermal_id",
            )
        }
        if self.atmosphere.field is not None:
            self.trajectory["field"] = []  # rows (time, id, north, east, core updraft) every FIELD_RECORD_EVERY_S
        distance = self._record(self._state)
        self._obs = self.observer.reset(self._sample(self._state, distance), self.np_random)
        return self._obs, self._info(self._state, distance, None, None)

    def step(self, action):
        if self._done or self._state is None:
            raise RuntimeError("call reset() before step() (the episode has ended)")
        cfg = self.config
        bank, alpha, beta = self.commands.apply(action)
        before = self._state
        diverged = False
        try:
            if self._autopilot is None:
                self.plant.set_commands(bank, alpha, beta)
                state = self.plant.advance(cfg.decision_s)
            else:
                state = self._advance_within_autopilot(before, bank, alpha, beta)
        except PlantDivergedError:
            state, diverged = before, True
        dt = state.time_s - before.time_s
        climb = (state.height_m - before.height_m) / dt if dt > 0 else 0.0
        # the task's rules, as the batched env applies them to arrays (envs/task.py, reward.py)
        code = ending_codes(
            cfg.dynamics,
            diverged,
            state.ground_contact,
            state.height_m,
            state.pitch_loop,
            state.ground_speed_mps,
            state.climb_mps,
            self.wind_mps,
        )
        termination = TERMINATIONS[code]
        distance = self._record(state) if not diverged else self.trajectory["distance_m"][-1]
        terms = reward_terms(cfg, climb, distance, code in UNSTABLE_CODES, code == CRASH, cfg.episode_s - state.time_s)
        terms = {k: float(v) for k, v in terms.items()}
        reward = float(total_reward(terms))
        self._return += reward
        terminated = termination is not None
        truncated = not terminated and state.time_s >= cfg.episode_s - 1e-6
        if truncated:
            termination = "time_limit"
        if termination != "diverged":
            self._obs = self.observer.push(self._sample(state, distance), self.np_random)
        self._state = state
        self._done = terminated or truncated
        info = self._info(state, distance, terms, termination)
        return self._obs, float(reward), terminated, truncated, info

    def render(self):
        if self.render_mode != "rgb_array":
            return None
        # lazy: loads matplotlib, which importing this module does not need
        from thermalsoar.envs.rendering import trajectory_image

        return trajectory_image(self.trajectory, title=f"u = {self.wind_mps:.1f} m/s, plant {self.config.plant}")

    def close(self) -> None:
        self.plant.close()

    # -- helpers ---------------------------------------------------------------------------
    @property
    def wind_mps(self) -> float:
        return self.atmosphere.mean_wind_mps if self.atmosphere is not None else math.nan

    def _record(self, s: PlantState) -> float:
        atmosphere = self.atmosphere
        if atmosphere is None:  # set by reset()
            raise RuntimeError("call reset() before step()")
        cn, ce, distance, thermal_id = atmosphere.nearest_centre(s.north_m, s.east_m, s.height_m, s.time_s)
        tr = self.trajectory
        if "field" in tr and (not tr["time_s"] or s.time_s >= self._field_recorded_s + FIELD_RECORD_EVERY_S - 1e-6):
            snap = atmosphere.field_snapshot(s.time_s, s.height_m, (s.north_m, s.east_m))
            tr["field"].extend([float(s.time_s), *map(float, row)] for row in snap)
            self._field_recorded_s = s.time_s
        tr["time_s"].append(s.time_s)
        tr["north_m"].append(s.north_m)
        tr["east_m"].append(s.east_m)
        tr["height_m"].append(s.height_m)
        tr["distance_m"].append(distance)
        tr["climb_mps"].append(s.climb_mps)
        tr["bank_rad"].append(s.bank_rad)
        tr["alpha_rad"].append(s.alpha_rad)
        tr["centre_north_m"].append(cn)
        tr["centre_east_m"].append(ce)
        tr["thermal_id"].append(thermal_id)
        return distance

    def _advance_within_autopilot(self, state: PlantState, bank: float, alpha: float, beta: float) -> PlantState:
        """One decision flown as an autopilot with the config's limits flies the held
        commands: re-planned every AUTOPILOT_PLAN_S at the attitude reached, as the MAVLink
        bridge re-sends its target (10 Hz), so a pitch limit holds through a pull-up
        instead of being set once for the state the decision started from."""
        lim, axis, alpha_limit = self._autopilot, self.config.bank_axis, self.commands.limits.alpha_limit_rad
        n = max(1, round(self.config.decision_s / AUTOPILOT_PLAN_S))
        clipped_any = False
        for _ in range(n):
            b, a, clipped = fly_state_within(
                lim,
                axis,
                bank,
                alpha,
                state.bank_rad,
                state.alpha_rad,
                state.flight_path_rad,
                state.pitch_rad,
                alpha_limit,
            )
            clipped_any |= clipped
            self.plant.set_commands(b, a, beta)
            state = self.plant.advance(self.config.decision_s / n)
            if state.ground_contact or state.pitch_loop or state.height_m <= 0.0:
                break  # the decision's ending is the step's to judge
        self.clipped_decisions += clipped_any
        return state

    def _sample(self, s: PlantState, distance: float) -> SensorSample:
        diff = math.nan
        if "wing_updraft_diff" in self.config.observation:
            half = 0.5 * self.glider.span_m * math.cos(s.bank_rad)
            rn, re = -math.sin(s.heading_rad) * half, math.cos(s.heading_rad) * half  # right wing
            atmosphere = self.atmosphere
            if atmosphere is None:  # set by reset()
                raise RuntimeError("call reset() before step()")
            w = atmosphere.wind_ned_mps(
                np.array([s.north_m + rn, s.north_m - rn]),
                np.array([s.east_m + re, s.east_m - re]),
                s.height_m,
                s.time_s,
            )
            diff = float(w[1, 2] - w[0, 2])  # down-wind components: right updraft - left updraft
        speed, course = observed_speed_and_course(s, self.config.observed_velocity)
        return SensorSample(
            airspeed_mps=speed,
            climb_mps=s.climb_mps,
            bank_rad=s.bank_rad,
            alpha_rad=s.alpha_rad,
            heading_rad=course,
            wind_north_mps=s.wind_north_mps,
            wind_east_mps=s.wind_east_mps,
            distance_m=distance,
            wing_updraft_diff_mps=diff,
        )

    def _info(
        self, s: PlantState, distance: float, terms: dict[str, float] | None, termination: str | None
    ) -> SoaringInfo:
        tr = self.trajectory
        centre = (tr["centre_north_m"][-1], tr["centre_east_m"][-1])
        info = step_info(
            s.time_s,
            (s.north_m, s.east_m, s.height_m),
            centre,
            distance,
            s.climb_mps,
            s.airspeed_mps,
            s.bank_rad,
            s.alpha_rad,
            (self.commands.bank_rad, self.commands.alpha_rad, self.commands.sideslip_rad),
            (s.wind_north_mps, s.wind_east_mps, s.wind_down_mps),
            self.wind_mps,
            (s.vel_north_mps, s.vel_east_mps),
            s.heading_rad,
            terms,
            termination,
        )
        if termination is not None:
            info["episode_summary"] = summarize_episode(
                tr["height_m"],
                tr["distance_m"],
                tr["time_s"],
                self.bounds,
                self.wind_mps,
                termination,
                self._return,
                self.config.in_thermal_m,
                self.config.episode_s,
                tr["thermal_id"],
            ).as_dict()
        return info

    def config_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self.config)

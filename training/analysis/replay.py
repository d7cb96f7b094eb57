"""``thermalsoar replay``: any flight as a Tacview ACMI replay and as an IGC file.

Simulated and real flights then go through the same tools: Tacview (or any ACMI viewer)
for a look, ``thermalsoar track`` for the thermalling figures; a viewer page ``view.html``
(``thermalsoar view``) goes beside the files written (``--no-view``: none). Sources, told apart by
their columns:

* an env episode: the env's ``trajectory`` dict, saved as .npz or .csv by
  :func:`save_trajectory` (columns time_s, north_m, east_m, height_m; bank_rad and
  alpha_rad used when present), or flown on the spot with ``--agent``;
* a SITL run log (``thermalsoar sitl --log``, hil/sitl.py): positions, heading, pitch,
  bank, AoA and airspeed;
* a bridge decision log (hil/flightlog.py): it has no positions, so north/east are
  dead-reckoned from airspeed, heading, flight-path angle and the reported wind (or from
  the ground speed and course for a policy that observed ground velocity,
  ``--bridge-velocity ground``); the error grows with time, the .tlog beside it has GPS.

Local north/east/height (height = -down) become latitude, longitude and altitude through
:func:`thermalsoar.envs.units.ne_to_latlon` around ``--origin LAT,LON[,ALT]`` (default
the project's one origin, ``envs.units.DEFAULT_ORIGIN``, which the plants and the SITL use
too). The IGC file has 1 Hz fixes at whole seconds (fixes at the source's own times when it is sparser), validity A, and
the pressure altitude equal to the GNSS one (the simulations fly a standard atmosphere).
The ACMI file (Tacview's text format 2.1) has the glider with
``T=lon|lat|alt|roll|pitch|yaw`` at every source sample: roll is the bank, yaw the
heading (the course over the ground when the source has none), pitch the source's or
gamma + alpha cos(bank); its airspeed, AoA and climb rate; and, for an episode flown with
``--agent``, the wind and the thermals as objects (their core at the glider's height,
radius and updraft; a field's appear and decay; :mod:`~thermalsoar.training.analysis.replay_output`).
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from typing import Any

import numpy as np

from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.analysis.flight_file import Flight, flight_from_trajectory, read_flight, save_trajectory
from thermalsoar.training.analysis.replay_output import (  # the geodetic output, kept importable from here
    DEFAULT_START,
    acmi_text,
    attitude_deg,
    geodetic,
    parse_origin,
    parse_start,
    write_acmi,
    write_igc,
)
from thermalsoar.training.episodes import episode_seed, run_episode
from thermalsoar.training.policies.agent_world import agent_name, world_options
from thermalsoar.training.policies.policy import load_policy

__all__ = [
    "DEFAULT_START",
    "Flight",
    "acmi_text",
    "attitude_deg",
    "flight_from_trajectory",
    "fly_agent",
    "fly_flight",
    "geodetic",
    "parse_origin",
    "parse_start",
    "read_flight",
    "save_trajectory",
    "write_acmi",
    "write_igc",
]


def thermal_rows(atmosphere: Any, trajectory: Mapping[str, Any]) -> np.ndarray:
    """The thermals along an env episode (rows of ``THERMAL_COLUMNS``): the single
    thermal's core at the glider's height at every sample, or a field's living thermals
    at the times the env recorded them (``trajectory["field"]``, every
    ``soaring_env.FIELD_RECORD_EVERY_S``)."""
    t = np.asarray(trajectory["time_s"], float)
    h = np.asarray(trajectory["height_m"], float)
    if "field" in trajectory:
        field = np.asarray(trajectory["field"], float).reshape(-1, 5)  # time, id, north, east, core updraft
        at = np.interp(field[:, 0], t, h)
        return np.column_stack([field[:, :4], at, field[:, 4], atmosphere.thermal_radius_m(at)])
    centre = np.array([atmosphere.centre_ne_m(hi, ti) for hi, ti in zip(h.tolist(), t.tolist())]).reshape(-1, 2)
    return np.column_stack(
        [t, np.zeros_like(t), centre, h, atmosphere.core_updraft_mps(h), atmosphere.thermal_radius_m(h)]
    )


def fly_flight(
    agent: str = "circling",
    wind_mps: float = 0.0,
    episode_s: float = 120.0,
    plant: str | None = None,
    seed: int = 0,
    env_options: Mapping[str, Any] | None = None,
) -> tuple[Flight, dict[str, list[float]]]:
    """One env episode of ``agent`` (a controller name or a model .zip), as a Flight and
    the env's trajectory dict (see :func:`fly_agent`)."""
    flight, trajectory, _, _ = fly_agent(agent, wind_mps, episode_s, plant, seed, env_options)
    return flight, trajectory


def fly_agent(
    agent: str,
    wind_mps: float,
    episode_s: float,
    plant: str | None = None,
    seed: int = 0,
    env_options: Mapping[str, Any] | None = None,
) -> tuple[Flight, dict[str, list[float]], dict[str, Any], dict[str, Any]]:
    """One env episode of ``agent`` in its own world (:func:`~thermalsoar.training.policies.agent_world.world_options`:
    ``plant`` None is its own plant, ``env_options`` are reported overrides): the Flight,
    the env's trajectory, the episode's summary (how it ended) and the options flown."""
    episode_seed(seed, wind_mps, 0)  # a negative seed or a non-finite wind fails here, by name
    options = world_options(agent, plant=plant, overrides=env_options, protocol={"episode_s": episode_s})
    env = ThermalSoaringEnv(**options)
    try:
        policy = load_policy(agent, env.config)
        row, trajectory = run_episode(env, policy, seed, {"wind_mps": wind_mps})
        thermals = thermal_rows(env.atmosphere, trajectory)
    finally:
        env.close()
    name = f"{agent_name(agent)}_{env.config.plant}_u{wind_mps:g}"
    flight = dataclasses.replace(flight_from_trajectory(trajectory, name), wind_mps=float(wind_mps), thermals=thermals)
    return flight, trajectory, row, options

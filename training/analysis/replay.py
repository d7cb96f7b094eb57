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

import argparse
import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.config import PLANTS
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.units import DEFAULT_ORIGIN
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
from thermalsoar.training.analysis.view_sources import flight_file_source
from thermalsoar.training.episodes import episode_seed, run_episode
from thermalsoar.training.policies.agent_world import agent_name, check_winds, world_options
from thermalsoar.training.policies.policy import load_policy
from thermalsoar.training.view_data import recorded_source
from thermalsoar.training.view_page import write_page

__all__ = [
    "DEFAULT_START",
    "Flight",
    "acmi_text",
    "add_parser",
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


# -- command line ---------------------------------------------------------------------------
def _run(args: argparse.Namespace) -> int:
    if isinstance(args.seed, bool) or not isinstance(args.seed, int) or args.seed < 0:  # before any other check
        raise ConfigError(f"--seed must be an integer >= 0, got {args.seed!r}")
    if not (args.igc or args.acmi or args.save_trajectory):
        raise ConfigError("nothing to write: give --igc, --acmi and/or --save-trajectory")
    if (args.source is None) == (args.agent is None):
        raise ConfigError("give either a SOURCE file or --agent (a controller name or a model .zip), not both")
    origin = parse_origin(args.origin) if args.origin else DEFAULT_ORIGIN
    start = parse_start(args.start)
    options: dict[str, Any] = {}
    if args.agent is not None:
        (wind,) = check_winds([args.wind_mps], args.agent, "--wind-mps")
        flight, trajectory, row, options = fly_agent(args.agent, wind, args.episode_s, args.plant, args.seed)
        if row["termination"] != "time_limit":
            print(
                f"the episode ended early, after {row['duration_s']:.0f} s of {args.episode_s:g}: {row['termination']}"
            )
        if args.save_trajectory:
            print(f"trajectory written to {save_trajectory(trajectory, args.save_trajectory)}")
    else:
        if args.save_trajectory:
            raise ConfigError("--save-trajectory is for flights flown with --agent")
        flight = read_flight(args.source, args.bridge_velocity)
    duration = flight.time_s[-1] - flight.time_s[0]
    print(
        f"{flight.name} ({flight.source}): {len(flight.time_s)} samples over {duration:.0f} s, "
        f"origin {origin[0]:.6f}, {origin[1]:.6f}, {origin[2]:.0f} m"
    )
    if args.igc:
        print(f"IGC written to {write_igc(flight, args.igc, origin, start)}")
    if args.acmi:
        print(f"ACMI written to {write_acmi(flight, args.acmi, origin, start)}")
    if not args.no_view:
        print(f"viewer page written to {_view_page(args, flight, trajectory if args.agent else None, options)}")
    return 0


def _view_page(
    args: argparse.Namespace, flight: Flight, trajectory: Mapping[str, Any] | None, options: Mapping[str, Any]
) -> Path:
    """view.html beside the first file written: the episode (with its thermal, flown with
    ``options``) or the log."""
    if trajectory is not None:
        source = recorded_source(trajectory, flight.name, dict(options), args.wind_mps)
    else:
        source = flight_file_source(Path(args.source), args.bridge_velocity)
    folder = Path(next(p for p in (args.igc, args.acmi, args.save_trajectory) if p)).parent
    return write_page([source], folder / "view.html", f"replay: {flight.name}")


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser("replay", help="export a flight (env episode, SITL or bridge log) as IGC and ACMI")
    p.add_argument(
        "source",
        nargs="?",
        default=None,
        help="trajectory .npz/.csv, SITL log (sitl --log) or bridge decision log (.csv)",
    )
    p.add_argument("--agent", default=None, help="fly one env episode instead: 'circling', 'straight' or a model .zip")
    p.add_argument("--wind-mps", type=float, default=0.0, help="with --agent: wind speed (m/s)")
    p.add_argument("--episode-s", type=float, default=120.0, help="with --agent: episode length (s)")
    p.add_argument("--plant", default=None, choices=list(PLANTS), help="with --agent (default: the agent's own)")
    p.add_argument("--seed", type=int, default=0, help="with --agent")
    p.add_argument("--save-trajectory", default=None, help="with --agent: also save the trajectory (.npz or .csv)")
    p.add_argument(
        "--bridge-velocity",
        default="air",
        choices=["air", "ground"],
        help="bridge logs: the velocity the policy observed (env option observed_velocity)",
    )
    p.add_argument("--igc", default=None, help="IGC file to write")
    p.add_argument("--acmi", default=None, help="Tacview ACMI text file to write")
    p.add_argument(
        "--origin",
        default=None,
        help="LAT,LON[,ALT] of the local origin (default: the project's, envs.units.DEFAULT_ORIGIN, as the SITL's)",
    )
    p.add_argument("--no-view", action="store_true", help="no viewer page (view.html) beside the files written")
    p.add_argument("--start", default=DEFAULT_START, help="UTC time of t = 0 (ISO 8601, default %(default)s)")
    p.set_defaults(func=_run)

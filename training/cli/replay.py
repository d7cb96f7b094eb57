"""``thermalsoar replay``: any flight as a Tacview ACMI replay and as an IGC file.

The command line of :mod:`thermalsoar.training.analysis.replay`: a flight file read, or one
env episode flown with ``--agent``, written as IGC, ACMI, a trajectory and a viewer page.
"""

from __future__ import annotations

import argparse
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from thermalsoar.envs.config import PLANTS
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.units import DEFAULT_ORIGIN
from thermalsoar.training.analysis.flight_file import Flight, read_flight, save_trajectory
from thermalsoar.training.analysis.replay import fly_agent
from thermalsoar.training.analysis.replay_output import DEFAULT_START, parse_origin, parse_start, write_acmi, write_igc
from thermalsoar.training.analysis.view_sources import flight_file_source
from thermalsoar.training.policies.agent_world import check_winds
from thermalsoar.training.view_data import recorded_source
from thermalsoar.training.view_page import write_page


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

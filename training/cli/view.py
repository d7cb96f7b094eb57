"""``thermalsoar view``: see flights in the browser, turned in 3-D and scrubbed through time.

The command line of :mod:`thermalsoar.training.analysis.view`, which says what goes on the
page and serves it.
"""

from __future__ import annotations

import argparse
import threading
from pathlib import Path
from typing import Any

from thermalsoar.envs.config import PLANTS
from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.analysis.view import path_sources, serve, unique_labels
from thermalsoar.training.analysis.view_sources import agent_sources
from thermalsoar.training.outputs import RUNS
from thermalsoar.training.policies.agent_world import check_winds, parse_env_overrides
from thermalsoar.training.view_data import MAX_POINTS, ViewSource, check_max_points
from thermalsoar.training.view_page import write_page


def _run(args: argparse.Namespace) -> int:
    if not args.sources and not args.agent:
        raise ConfigError(
            "nothing to view: give a SOURCE (IGC, log, trajectory, evaluation or experiment folder) or --agent"
        )
    if args.wind_mps:  # finite, within what the gliders fly, distinct
        args.wind_mps = check_winds(args.wind_mps, None, "--wind-mps")
    if args.seed < 0 or args.episode < 0:
        raise ConfigError(f"--seed and --episode must be >= 0, got {args.seed} and {args.episode}")
    check_max_points(args.max_points)  # before any flying
    if not 0 <= args.port <= 65535:
        raise ConfigError(f"--port must be in [0, 65535], got {args.port}")
    env_options = {"episode_s": args.episode_s, **parse_env_overrides(args.env)}
    sources: list[ViewSource] = []
    for name in args.sources:
        sources += path_sources(Path(name), args.wind_mps, args.episode, args.bridge_velocity)
    for agent in args.agent or ():
        sources += agent_sources(agent, args.wind_mps or [3.0], args.seed, env_options, args.plant)
    path = write_page(unique_labels(sources), args.out, args.title, args.max_points)
    print(f"{len(sources)} flight(s) on {path} ({path.stat().st_size / 1e6:.1f} MB)")
    if args.serve:
        server = serve(path, args.port)
        print(f"serving it on http://127.0.0.1:{server.server_address[1]}/ (Ctrl-C stops)", flush=True)
        try:
            threading.Event().wait()
        except KeyboardInterrupt:
            pass
        finally:
            server.shutdown()
    return 0


def add_parser(subparsers: Any) -> None:
    p = subparsers.add_parser(
        "view",
        help="see flights in the browser: 3-D path, thermal, wind and time plots",
        description=__doc__.splitlines()[0],
    )
    p.add_argument(
        "sources",
        nargs="*",
        metavar="SOURCE",
        help="IGC file, trajectory .npz/.csv, SITL or bridge log, evaluation or task folder, or a training "
        "experiment's folder (each variant's first policy on one episode)",
    )
    p.add_argument(
        "--agent",
        action="append",
        metavar="MODEL",
        help="fly an env episode: 'circling', 'ardusoar', ..., a model .zip or .onnx (repeatable)",
    )
    p.add_argument(
        "--wind-mps",
        type=float,
        nargs="+",
        default=None,
        help="wind speeds of --agent's episodes (default 3) or of a folder's (default: its 1, 3, 5; an "
        "experiment's: 3)",
    )
    p.add_argument("--seed", type=int, default=0, help="with --agent: base seed, as fly's and evaluate's")
    p.add_argument("--episode", type=int, default=0, help="with a folder: which of its episodes per wind")
    p.add_argument("--plant", choices=PLANTS, default=None, help="with --agent: fly on this plant")
    p.add_argument("--episode-s", type=float, default=200.0, help="with --agent: episode length (s)")
    p.add_argument("--env", action="append", metavar="KEY=VALUE", help="with --agent: an env option (repeatable)")
    p.add_argument(
        "--bridge-velocity",
        choices=["air", "ground"],
        default="air",
        help="bridge logs: the velocity the policy observed (as replay's)",
    )
    p.add_argument("--out", default=str(RUNS / "view" / "view.html"), help="page to write (default %(default)s)")
    p.add_argument("--title", default="thermalsoar flight viewer")
    p.add_argument(
        "--max-points",
        type=int,
        default=MAX_POINTS,
        help="most samples kept per flight (default %(default)s; longer flights are thinned)",
    )
    p.add_argument("--serve", action="store_true", help="also serve the page on 127.0.0.1 until Ctrl-C")
    p.add_argument("--port", type=int, default=8000, help="with --serve (0: any free port)")
    p.set_defaults(func=_run)

"""``thermalsoar view``: see flights in the browser, turned in 3-D and scrubbed through time.

Any mix of sources goes on one page (:mod:`thermalsoar.training.view_page`), overlaid with
their times counted from each one's start:

* ``--agent MODEL`` (a controller name, a model .zip or an exported .onnx): one env
  episode per ``--wind-mps``, flown through the episode runner from the start episode 0
  of ``fly`` and ``evaluate`` gets with the same ``--seed``;
* an evaluation folder (``evaluation.json``, what ``thermalsoar evaluate`` writes): its
  episode ``--episode`` (default 0) flown again at a few of its winds, from the seed,
  options and policy it records (a task folder, ``search_eval.json``: every source
  of it on one such episode, on the page together);
* a trajectory (.npz/.csv from ``replay --save-trajectory``), a SITL log (``sitl --log``)
  or a bridge decision log (positions dead-reckoned, as ``replay`` does);
* an IGC file, with the thermals ``thermalsoar track`` finds in it marked.

The page is written to ``--out``; ``--serve`` also serves it on 127.0.0.1 until Ctrl-C.
"""

from __future__ import annotations

import argparse
import threading
from collections.abc import Sequence
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError, TrackError
from thermalsoar.training.analysis.view_sources import agent_sources, flight_file_source, folder_sources, igc_source
from thermalsoar.training.outputs import RUNS
from thermalsoar.training.view_data import MAX_POINTS, ViewSource, check_max_points
from thermalsoar.training.view_page import write_page


def path_sources(
    path: Path, winds_mps: Sequence[float] | None, episode: int, bridge_velocity: str = "air"
) -> list[ViewSource]:
    """The sources one SOURCE argument names, by what it is."""
    if path.is_dir():
        return folder_sources(path, winds_mps, episode)
    if not path.is_file():
        raise TrackError(f"{path}: no such file or folder")
    if path.suffix.lower() == ".igc":
        return [igc_source(path)]
    if path.suffix.lower() in (".npz", ".csv"):
        return [flight_file_source(path, bridge_velocity)]
    raise TrackError(f"{path}: not a source the viewer reads (an .igc, .npz or .csv file, or an evaluation folder)")


def unique_labels(sources: list[ViewSource]) -> list[ViewSource]:
    """Sources with distinct labels (the page groups a flight's traces by its label)."""
    seen: dict[str, int] = {}
    for s in sources:
        seen[s.label] = seen.get(s.label, 0) + 1
        if seen[s.label] > 1:
            s.label = f"{s.label} ({seen[s.label]})"
    return sources


def serve(path: Path, port: int = 0) -> ThreadingHTTPServer:
    """A server on 127.0.0.1 that answers every GET with the page (port 0: any free one);
    it runs in a daemon thread until ``shutdown()``."""
    body = Path(path).read_bytes()

    class Page(BaseHTTPRequestHandler):
        def do_GET(self) -> None:  # the name http.server calls
            self.send_response(200)
            self.send_header("Content-Type", "text/html; charset=utf-8")
            self.send_header("Content-Length", str(len(body)))
            self.end_headers()
            self.wfile.write(body)

        def log_message(self, format: str, *args: Any) -> None:  # quiet: no line per request
            pass

    server = ThreadingHTTPServer(("127.0.0.1", port), Page)
    threading.Thread(target=server.serve_forever, daemon=True).start()
    return server


def _run(args: argparse.Namespace) -> int:
    if not args.sources and not args.agent:
        raise ConfigError(
            "nothing to view: give a SOURCE (IGC, log, trajectory, evaluation or experiment folder) or --agent"
        )
    if args.wind_mps:  # finite, within what the gliders fly, distinct
        # lazy: loads numba, which importing this module does not need
        from thermalsoar.training.policies.agent_world import check_winds

        args.wind_mps = check_winds(args.wind_mps, None, "--wind-mps")
    if args.seed < 0 or args.episode < 0:
        raise ConfigError(f"--seed and --episode must be >= 0, got {args.seed} and {args.episode}")
    check_max_points(args.max_points)  # before any flying
    if not 0 <= args.port <= 65535:
        raise ConfigError(f"--port must be in [0, 65535], got {args.port}")
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.training.policies.agent_world import parse_env_overrides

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
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.envs.config import PLANTS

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

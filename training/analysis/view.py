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

import threading
from collections.abc import Sequence
from http.server import BaseHTTPRequestHandler, ThreadingHTTPServer
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import TrackError
from thermalsoar.training.analysis.view_sources import flight_file_source, folder_sources, igc_source
from thermalsoar.training.view_data import ViewSource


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

"""The flight viewer's page: one self-contained HTML file, no network when it is opened.

A page holds three things: the flights as JSON (:func:`thermalsoar.training.view_data.source_json`,
in ``<script id="view-data">``), plotly's offline JavaScript bundle, gzipped and
base64-encoded (``<script id="plotly-gz">``; the browser unpacks it with its own
DecompressionStream), and the viewer's script (``view_page.js`` beside this module), which
draws the 3-D scene, the time plots and the slider from the JSON. Nothing is fetched: the
page works from a laptop in the field as from a mail attachment.
"""

from __future__ import annotations

import base64
import functools
import gzip
import html
import json
import re
import sys
from collections.abc import Sequence
from pathlib import Path

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.view_data import MAX_POINTS, ViewSource, decimate, source_json

PAGE_SCRIPT = Path(__file__).with_name("view_page.js")
#: a page as a whole may not be bigger than this (the bundle is 0.74 or 1.96 MB of it)
MAX_PAGE_BYTES = 8_000_000

_STYLE = """
body { font-family: system-ui, sans-serif; margin: 0; color: #222; background: #fff; }
header { display: flex; align-items: baseline; gap: 1.5em; padding: 0.4em 1em; border-bottom: 1px solid #ddd; }
header h1 { font-size: 1.1em; margin: 0; }
#status { color: #666; font-size: 0.85em; }
#controls { display: flex; align-items: center; gap: 0.8em; padding: 0.4em 1em; }
#controls input[type=range] { flex: 1; }
#clock { min-width: 16em; font-variant-numeric: tabular-nums; }
#main { display: flex; flex-wrap: wrap; }
#scene { flex: 3 1 560px; height: 78vh; min-height: 420px; }
#plots { flex: 2 1 420px; height: 78vh; min-height: 420px; }
#readout { padding: 0.3em 1em; font-size: 0.85em; line-height: 1.5; }
footer { padding: 0.3em 1em 1em; font-size: 0.75em; color: #777; }
"""


#: plotly.js's gl3d partial bundle (npm's ``plotly.js-gl3d-dist-min``: scatter and scatter3d,
#: all the viewer draws), put into the environment by scripts/setup.sh
PARTIAL_BUNDLE = Path(sys.prefix) / "share" / "thermalsoar" / "plotly-gl3d.min.js"


@functools.lru_cache(maxsize=4)
def plotly_bundle(partial: Path | None = PARTIAL_BUNDLE) -> tuple[str, str]:
    """(plotly.js version, its minified bundle gzipped and base64-encoded), made once per process.

    The gl3d partial bundle where ``partial`` exists (1.75 MB of script: 0.74 MB in a page,
    and a 200 s episode's page drawn with 0.9 s of the browser's main thread), else the
    ``plotly`` package's full one (4.8 MB: 1.96 MB in a page, 2.1 s; scripts/bench_view.py).
    """
    if partial is not None and partial.is_file():
        text = partial.read_text(encoding="utf-8")
        found = re.search(r"plotly\.js \(gl3d[^)]*\) v(\d+\.\d+\.\d+)", text[:400])
        version = f"{found[1] if found else 'unknown'} (gl3d)"
    else:
        from plotly.offline import get_plotlyjs, get_plotlyjs_version

        text, version = get_plotlyjs(), get_plotlyjs_version()
    packed = gzip.compress(text.encode("utf-8"), compresslevel=9, mtime=0)
    return version, base64.b64encode(packed).decode("ascii")


def _json_for_script(data: object) -> str:
    """JSON that cannot end its <script> element early (every '</' escaped)."""
    return json.dumps(data, separators=(",", ":"), allow_nan=False).replace("</", "<\\/")


def page_html(
    sources: Sequence[ViewSource], title: str = "thermalsoar flight viewer", max_points: int = MAX_POINTS
) -> str:
    """The page for ``sources`` (each thinned to at most ``max_points`` samples)."""
    if not sources:
        raise ConfigError("nothing to view: give at least one SOURCE or --agent")
    shown = [decimate(s, max_points) for s in sources]
    data = {"title": title, "sources": [source_json(s) for s in shown]}
    version, bundle = plotly_bundle()
    notes = "; ".join(
        f"{html.escape(s.label)}: {len(s.time_s)} of {s.samples_in_source} samples"
        for s in shown
        if len(s.time_s) < s.samples_in_source
    )
    return "\n".join(
        [
            "<!DOCTYPE html>",
            '<html lang="en"><head><meta charset="utf-8">',
            '<meta name="viewport" content="width=device-width, initial-scale=1">',
            f"<title>{html.escape(title)}</title><style>{_STYLE}</style></head><body>",
            f'<header><h1>{html.escape(title)}</h1><span id="status">loading ...</span></header>',
            '<div id="controls"><button id="play" type="button">play</button>',
            '<input id="time" type="range" min="0" max="1" step="1" value="0" aria-label="time">',
            '<span id="clock"></span><label>speed <select id="speed">'
            '<option value="1">x1</option><option value="10" selected>x10</option>'
            '<option value="30">x30</option><option value="100">x100</option></select></label></div>',
            '<div id="main"><div id="scene"></div><div id="plots"></div></div>',
            '<div id="readout"></div>',
            "<footer>Path coloured by climb rate; dashed: the thermal's core line, ring: its radius at the "
            "glider's height (in a field: every living thermal, squares sized by its core updraft there); "
            "times from each flight's own start. Drag to turn the scene; a legend click hides a flight."
            + (f" Thinned for the page: {notes}." if notes else "")
            + f" plotly.js {html.escape(version)}.</footer>",
            f'<script id="view-data" type="application/json">{_json_for_script(data)}</script>',
            f'<script id="plotly-gz" type="application/octet-stream" data-version="{version}">{bundle}</script>',
            f"<script>{PAGE_SCRIPT.read_text(encoding='utf-8')}</script>",
            "</body></html>",
        ]
    )


def write_page(
    sources: Sequence[ViewSource],
    path: str | Path,
    title: str = "thermalsoar flight viewer",
    max_points: int = MAX_POINTS,
) -> Path:
    """Write the page for ``sources`` to ``path`` (its folder is made) and return the path."""
    text = page_html(sources, title, max_points)
    if len(text) > MAX_PAGE_BYTES:
        raise ConfigError(
            f"the page would be {len(text) / 1e6:.1f} MB (limit {MAX_PAGE_BYTES / 1e6:.0f} MB): "
            "lower --max-points or view fewer sources"
        )
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text, encoding="utf-8")
    return path

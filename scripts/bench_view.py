"""The viewer page's size and load time in a headless browser: a 200 s episode and a 30-minute field flight.

    python scripts/bench_view.py [--repeats 5]

Writes the two pages ``thermalsoar view`` makes for them (the ``circling`` controller at
u = 3 m/s on the point mass; ``ardusoar`` in a field of thermals for 1800 s), opens each
``--repeats`` times in Debian's chromium through playwright (a fresh page each time, from
the file, no network), and prints the page size and the time from navigation to the
viewer's ``ready`` flag (the scene and the time plots drawn): median, best and worst, and
the main thread's busy time the browser reports (``Performance.getMetrics``: script,
layout and style). A benchmark: it prints figures and asserts nothing.
"""

from __future__ import annotations

import argparse
import shutil
import statistics
import tempfile
import time
from pathlib import Path

from thermalsoar.training.analysis.view_sources import agent_sources
from thermalsoar.training.view_page import plotly_bundle, write_page

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
#: as the viewer's tests launch it (tests/training/analysis/test_view.py)
ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
AIR = {"dynamics": "air"}


def load_times(browser, path: Path, repeats: int) -> tuple[list[float], list[float], list[dict[str, float]]]:
    """Wall seconds from navigation to ``ready``, the main thread's busy seconds, and the
    page's own marks (seconds from navigation: its script starts, plotly unpacked and
    started, the scene drawn, the time plots drawn), per load."""
    walls, busy, marks = [], [], []
    for _ in range(repeats):
        page = browser.new_page(viewport={"width": 1400, "height": 900})
        cdp = page.context.new_cdp_session(page)
        cdp.send("Performance.enable")
        t0 = time.monotonic()
        page.goto(path.resolve().as_uri())
        page.wait_for_function("() => window.thermalsoarView && window.thermalsoarView.ready", timeout=60_000)
        walls.append(time.monotonic() - t0)
        marks.append(page.evaluate("({...window.thermalsoarView.marks, ready: window.thermalsoarView.readyMs})"))
        metrics = {m["name"]: m["value"] for m in cdp.send("Performance.getMetrics")["metrics"]}
        busy.append(
            metrics.get("ScriptDuration", 0.0)
            + metrics.get("LayoutDuration", 0.0)
            + metrics.get("RecalcStyleDuration", 0.0)
        )
        page.close()
    return walls, busy, [{k: v / 1e3 for k, v in m.items()} for m in marks]


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=5, help="loads per page (default 5)")
    args = parser.parse_args()
    if not 1 <= args.repeats <= 100:
        parser.error(f"--repeats must be in [1, 100], got {args.repeats}")
    if not Path(CHROMIUM).is_file():
        raise SystemExit(f"no chromium at {CHROMIUM}: run scripts/setup.sh as root (it installs Debian's chromium)")
    from playwright.sync_api import sync_playwright

    out = Path(tempfile.mkdtemp(prefix="bench_view-"))
    version, bundle = plotly_bundle()
    print(f"plotly.js {version}, bundle {len(bundle) / 1e6:.2f} MB in the page (gzipped, base64)")
    pages = {
        "200 s episode (circling, u = 3)": write_page(agent_sources("circling", [3.0], 0, AIR), out / "episode.html"),
        "30-minute field flight (ardusoar, u = 3)": write_page(
            agent_sources("ardusoar", [3.0], 0, {"episode_s": 1800.0, "thermals": "field", **AIR}), out / "field.html"
        ),
    }
    with sync_playwright() as p:
        browser = p.chromium.launch(executable_path=CHROMIUM, args=ARGS)
        load_times(browser, next(iter(pages.values())), 1)  # warm-up: the browser's own start
        for label, path in pages.items():
            walls, busy, marks = load_times(browser, path, args.repeats)
            print(
                f"{label}: {path.stat().st_size / 1e6:.2f} MB; ready after {statistics.median(walls):.2f} s "
                f"(best {min(walls):.2f}, worst {max(walls):.2f}; {args.repeats} loads); main thread busy "
                f"{statistics.median(busy):.2f} s"
            )
            mid = {k: statistics.median(m[k] for m in marks) for k in marks[0]}
            print(
                f"  the page's own clock (median, s from navigation): script starts {mid['start']:.2f}, plotly "
                f"ready {mid['plotly']:.2f}, scene drawn {mid['scene']:.2f}, plots drawn {mid['plots']:.2f}, "
                f"ready {mid['ready']:.2f}"
            )
        browser.close()


if __name__ == "__main__":
    main()

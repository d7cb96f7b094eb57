"""The flight viewer: the data on a page is the flight's, and the page works in a real browser.

The browser tests drive Debian's chromium (scripts/setup.sh installs it) through playwright,
headless, from file:// URLs, with every request that is not the page's own refused and
recorded: a page must draw without the network.
"""

from __future__ import annotations

import base64
import gzip
import io
import json
import math
import re
import shutil
import urllib.request
from pathlib import Path

import numpy as np
import pytest

from thermalsoar.envs.errors import ConfigError, SoaringError, TrackError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.units import DEFAULT_ORIGIN
from thermalsoar.training.analysis.replay import fly_flight, save_trajectory, write_igc
from thermalsoar.training.analysis.tracks import read_igc
from thermalsoar.training.analysis.view import serve
from thermalsoar.training.analysis.view_sources import agent_sources, flight_file_source, igc_source
from thermalsoar.training.cli import main
from thermalsoar.training.episodes import episode_seed
from thermalsoar.training.policies.policy import controller_policy
from thermalsoar.training.view_data import MAX_POINTS, ViewSource, decimate
from thermalsoar.training.view_page import write_page

CHROMIUM = shutil.which("chromium") or "/usr/bin/chromium"
BROWSER_ARGS = [
    "--headless",
    "--no-sandbox",
    "--disable-gpu",
    "--disable-background-networking",
    "--disable-component-update",
    "--disable-sync",
    "--no-first-run",
]
#: traces of one flight in the 3-D scene and in the time plots, by what the source has
EPISODE_TRACES = (5, 8)  # path, marker, core line, ring, wind / height, climb, updraft, bank x2, AoA x2, distance
TRAJECTORY_TRACES = (4, 5)  # path, marker, core line, ring / height, climb, bank, AoA, distance
#: the air-relative point mass: a constant-bank circle drifts with the air and stays in the thermal
AIR = {"dynamics": "air"}


def page_data(path: Path) -> dict:
    """The JSON a page embeds."""
    text = Path(path).read_text(encoding="utf-8")
    return json.loads(re.search(r'<script id="view-data" type="application/json">(.*?)</script>', text, re.S)[1])


def fly_circling(wind_mps: float, episode_s: float, seed: int = 0, **options) -> ThermalSoaringEnv:
    """The episode ``view --agent circling`` flies, flown here on its own."""
    env = ThermalSoaringEnv(episode_s=episode_s, **options)
    policy = controller_policy("circling", env.config)
    obs, info = env.reset(seed=episode_seed(seed, wind_mps, 0), options={"wind_mps": wind_mps})
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(policy(obs, info))
        done = terminated or truncated
    return env


@pytest.fixture(scope="module")
def pages(tmp_path_factory) -> dict[str, Path]:
    """A page of one 200 s episode, and one of three flights: that episode, a field
    episode and the episode again as a trajectory file (no wind, no thermal profile)."""
    folder = tmp_path_factory.mktemp("pages")
    episode = agent_sources("circling", [3.0], 0, {"episode_s": 200.0, **AIR})
    field = agent_sources("circling", [2.0], 1, {"episode_s": 120.0, "thermals": "field", **AIR})
    _, trajectory = fly_flight("circling", 3.0, 200.0, env_options=AIR)
    csv = save_trajectory({k: v for k, v in trajectory.items() if k != "field"}, folder / "flown.csv")
    return {
        "one": write_page(episode, folder / "one.html"),
        "three": write_page([*episode, *field, flight_file_source(csv)], folder / "three.html"),
    }


# -- the data -----------------------------------------------------------------------------------
def test_the_page_holds_the_episode_to_rounding(pages):
    env = fly_circling(3.0, 200.0, **AIR)
    tr, atm = env.trajectory, env.atmosphere
    (src,) = page_data(pages["one"])["sources"]
    assert src["label"] == "circling u=3 m/s" and len(src["time_s"]) == len(tr["time_s"]) == 201
    for key, tol in (("time_s", 5e-4), ("north_m", 5e-3), ("east_m", 5e-3), ("height_m", 5e-3)):
        np.testing.assert_allclose(src[key], tr[key], rtol=0, atol=tol, err_msg=key)
    for key, tol in (("climb_mps", 5e-4), ("bank_rad", 5e-5), ("alpha_rad", 5e-5), ("distance_m", 5e-3)):
        np.testing.assert_allclose(src["series"][key], tr[key], rtol=0, atol=tol, err_msg=key)
    core = src["core"]
    np.testing.assert_allclose(core["centre_north_m"], tr["centre_north_m"], rtol=0, atol=5e-3)
    np.testing.assert_allclose(core["centre_east_m"], tr["centre_east_m"], rtol=0, atol=5e-3)
    np.testing.assert_allclose(core["radius_m"], atm.thermal_radius_m(np.array(tr["height_m"])), rtol=0, atol=5e-3)
    assert src["wind_ne_mps"] == [3.0, 0.0]
    # the circler holds its commands: commanded bank and AoA are the flown ones on the point mass
    np.testing.assert_allclose(src["series"]["bank_cmd_rad"][1:], src["series"]["bank_rad"][1:], atol=1e-4)


def test_a_field_page_holds_every_living_thermal(pages):
    env = fly_circling(2.0, 120.0, seed=1, thermals="field", **AIR)
    rows = np.asarray(env.trajectory["field"], dtype=float)
    src = page_data(pages["three"])["sources"][1]
    assert src["core"] is None and src["field"] is not None
    field = src["field"]
    for j, key in enumerate(("time_s", "id", "north_m", "east_m", "core_updraft_mps")):
        np.testing.assert_allclose(field[key], rows[:, j], rtol=0, atol=5e-3, err_msg=key)
    assert len(set(field["time_s"])) == 13 and len(set(field["id"])) > 5  # every 10 s, the whole field


def test_long_flights_are_thinned_and_keep_their_ends():
    t = np.arange(20001) * 0.1
    source = ViewSource("long", "trajectory", t, 30 * np.sin(t / 4), 30 * np.cos(t / 4), 500 + 0.5 * t)
    thin = decimate(source, MAX_POINTS)
    assert len(thin.time_s) <= MAX_POINTS and thin.samples_in_source == 20001
    assert thin.time_s[0] == 0.0 and thin.time_s[-1] == t[-1]
    keep = np.searchsorted(t, thin.time_s)
    np.testing.assert_array_equal(thin.north_m, source.north_m[keep])
    np.testing.assert_array_equal(thin.series["climb_mps"], source.series["climb_mps"][keep])
    assert decimate(source, 100_000) is source
    with pytest.raises(ConfigError, match="--max-points"):
        decimate(source, 5)


def test_an_igc_file_is_viewed_with_its_thermals(tmp_path):
    flight, _ = fly_flight(
        "circling", 3.0, 400.0, env_options={"dynamics": "air", "glider": "vulture", "start_distance_m": (10.0, 20.0)}
    )
    igc = write_igc(flight, tmp_path / "circles.igc")
    src = igc_source(igc)
    assert src.kind == "igc" and src.start_utc_s == 12 * 3600.0  # replay's default start, 12:00 UTC
    track = read_igc(igc)
    for key in ("time_s", "north_m", "east_m", "height_m"):
        np.testing.assert_array_equal(getattr(src, key), getattr(track, key), err_msg=key)
    # heights above sea level, in whole metres: the flight's plus the origin's altitude
    np.testing.assert_allclose(
        src.height_m, np.interp(src.time_s, flight.time_s, flight.height_m) + DEFAULT_ORIGIN[2], atol=0.51
    )
    assert len(src.thermals) == 1 and src.thermals[0]["climb_mps"] > 0.0
    assert src.wind_ne_mps[0] == pytest.approx(3.0, abs=0.3)  # the drift of its circles
    data = page_data(write_page([src], tmp_path / "igc.html"))["sources"][0]
    assert data["thermals"][0]["start_s"] == pytest.approx(src.thermals[0]["start_s"])


def test_a_bridge_log_is_viewed_dead_reckoned_with_its_commands(tmp_path):
    from thermalsoar.envs.observation import SensorSample
    from thermalsoar.hil.flightlog import DecisionLog
    from thermalsoar.training.analysis.replay import read_flight

    log = DecisionLog(tmp_path / "bridge.csv", n_obs=6, n_actions=2)
    for k in range(60):
        sample = SensorSample(
            airspeed_mps=13.0,
            climb_mps=0.4,
            bank_rad=0.4,
            alpha_rad=0.15,
            heading_rad=0.3 * k % (2 * math.pi),
            wind_north_mps=2.0,
            wind_east_mps=-1.0,
        )
        log.decision(
            mono_s=k,
            vehicle_time_s=float(k),
            mode="GUIDED",
            step=k,
            obs_reset=k == 0,
            sample=sample,
            height_m=300.0 + 0.4 * k,
            gamma_rad=0.03,
            prev_commands=(0.0, 0.0, 0.0),
            action=np.zeros(2),
            commands=(0.01 * k, 0.2, 0.0),
            roll_target_rad=0.0,
            pitch_target_rad=0.0,
            latency_ms=1.0,
            observation=np.zeros(6),
        )
        if k == 30:  # a health row between decisions: not a sample
            log.event(kind="failsafe", mono_s=k, vehicle_time_s=float(k), mode="GUIDED", healthy=False, reason="t")
    log.close()
    src = flight_file_source(tmp_path / "bridge.csv")
    flight = read_flight(tmp_path / "bridge.csv")
    assert src.kind == "bridge" and src.wind_ne_mps == pytest.approx((2.0, -1.0))
    np.testing.assert_array_equal(src.north_m, flight.north_m)
    np.testing.assert_allclose(src.series["bank_cmd_rad"], 0.01 * np.arange(60))
    np.testing.assert_allclose(src.series["alpha_rad"], 0.15)


def test_the_view_command_and_its_errors(tmp_path, capsys):
    out = tmp_path / "v.html"
    assert main(["view", "--agent", "circling", "--wind-mps", "2", "--episode-s", "30", "--out", str(out)]) == 0
    assert page_data(out)["sources"][0]["time_s"][-1] == 30.0
    for argv, needle in (
        (["--agent", "circling", "--wind-mps", "99"], "--wind-mps"),
        (["--agent", "circling", "--max-points", "5"], "--max-points"),
        ([str(tmp_path / "missing.igc")], "missing.igc"),
        ([], "nothing to view"),
        ([str(tmp_path)], "not an evaluation folder"),
    ):
        assert main(["view", *argv, "--out", str(out)]) == 2, argv
        assert needle in capsys.readouterr().err, argv
    with pytest.raises(TrackError, match="needs at least 2"):
        ViewSource("one", "igc", [0.0], [0.0], [0.0], [0.0])
    assert issubclass(TrackError, SoaringError)


def test_an_evaluation_folder_is_flown_again_as_evaluate_flew_it(tmp_path):
    from thermalsoar.training.evaluation.evaluate import evaluate, write_results

    result = evaluate(
        {"kind": "controller", "name": "circling"}, {"episode_s": 40.0, **AIR}, [3.0], 2, record_episodes=1
    )
    write_results(result, tmp_path / "eval")
    written = page_data(tmp_path / "eval" / "view.html")["sources"][0]
    assert main(["view", str(tmp_path / "eval"), "--out", str(tmp_path / "again.html")]) == 0
    again = page_data(tmp_path / "again.html")["sources"][0]
    recorded = result["episodes"][0]["samples"]["trajectory"]
    for key in ("north_m", "east_m", "height_m"):
        np.testing.assert_allclose(written[key], recorded[key], atol=5e-3)
        assert again[key] == written[key]
    write_results(result, tmp_path / "quiet", view=False)
    assert not (tmp_path / "quiet" / "view.html").exists()


def test_an_experiment_folder_shows_each_variant_on_the_same_episode(tmp_path, capsys):
    """The committed state-u experiment: one source per variant (its first seed's policy, in
    its own world), flying the episode `evaluate` flies for that policy."""
    from thermalsoar.training.evaluation.evaluate import evaluate
    from thermalsoar.training.policies.agent_world import world_options

    folder = Path(__file__).resolve().parents[3] / "training" / "experiments" / "state-u"
    out = tmp_path / "exp.html"
    assert main(["view", str(folder), "--out", str(out)]) == 0
    sources = page_data(out)["sources"]
    assert [s["label"].split()[1] for s in sources] == ["with_u", "without_u"]
    policy = str(folder / "policies" / "without_u-s0.onnx")
    options = world_options(policy)
    options.pop("wind_range_mps", None)
    flown = evaluate({"kind": "model", "path": policy, "algorithm": "ppo"}, options, [3.0], 1, record_episodes=1)[
        "episodes"
    ][0]["samples"]["trajectory"]
    for key in ("north_m", "height_m"):
        np.testing.assert_allclose(sources[1][key], flown[key], atol=5e-3)
    assert main(["view", str(folder.parent / "robustness"), "--out", str(tmp_path / "r.html")]) == 2
    assert "no trained policies" in capsys.readouterr().err


def test_fly_compare_and_replay_write_a_page_unless_told_not_to(tmp_path):
    from thermalsoar.training.analysis.compare import compare_plants
    from thermalsoar.training.cli.fly import fly_episodes

    fly_episodes("pointmass", "circling", [0.0, 3.0], 1, 0, tmp_path / "fly", {"episode_s": 20.0}, verbose=False)
    assert [s["label"] for s in page_data(tmp_path / "fly" / "view_pointmass.html")["sources"]] == [
        "circling on pointmass, u=0 m/s",
        "circling on pointmass, u=3 m/s",
    ]
    fly_episodes("pointmass", "circling", [3.0], 1, 0, tmp_path / "nofly", {"episode_s": 5.0}, False, view=False)
    assert not (tmp_path / "nofly" / "view_pointmass.html").exists()
    compare_plants(
        [(0.0, math.radians(30.0), math.radians(10.0))], tmp_path / "cmp", duration_s=10.0, plants=["air", "paper"]
    )
    assert [s["label"] for s in page_data(tmp_path / "cmp" / "view.html")["sources"]] == [
        "pointmass-air",
        "pointmass-paper",
    ]
    assert main(["replay", "--agent", "circling", "--episode-s", "10", "--igc", str(tmp_path / "r" / "a.igc")]) == 0
    assert page_data(tmp_path / "r" / "view.html")["sources"][0]["core"] is not None
    assert (
        main(
            ["replay", "--agent", "circling", "--episode-s", "10", "--no-view", "--igc", str(tmp_path / "q" / "a.igc")]
        )
        == 0
    )
    assert not (tmp_path / "q" / "view.html").exists()


def test_serve_answers_on_the_loopback_only(pages):
    server = serve(pages["one"], 0)
    try:
        host, port = server.server_address
        assert host == "127.0.0.1"
        with urllib.request.urlopen(f"http://127.0.0.1:{port}/", timeout=10) as reply:
            assert reply.read() == pages["one"].read_bytes()
    finally:
        server.shutdown()
        server.server_close()


# -- in the browser ------------------------------------------------------------------------------
@pytest.fixture(scope="module")
def browser():
    if not Path(CHROMIUM).is_file():
        pytest.fail(f"no chromium at {CHROMIUM}: run scripts/setup.sh as root (it installs Debian's chromium)")
    from playwright.sync_api import sync_playwright

    with sync_playwright() as p:
        chromium = p.chromium.launch(executable_path=CHROMIUM, args=BROWSER_ARGS)
        yield chromium
        chromium.close()


def open_page(browser, path: Path):
    """The page loaded and drawn, with the console errors and outside requests it caused."""
    page = browser.new_page(viewport={"width": 1400, "height": 900})
    problems: list[str] = []
    page.on("console", lambda m: problems.append(f"console {m.text}") if m.type == "error" else None)
    page.on("pageerror", lambda exc: problems.append(f"page error {exc}"))

    def only_local(route):
        if route.request.url.startswith(("file:", "data:", "blob:")):
            route.continue_()
        else:
            problems.append(f"request {route.request.url}")
            route.abort()

    page.route("**/*", only_local)
    page.goto(path.resolve().as_uri())
    page.wait_for_function(
        "() => window.thermalsoarView.ready || document.getElementById('status').textContent.startsWith('could')",
        timeout=60_000,
    )
    return page, problems


def distinct_colours(png: bytes) -> int:
    from PIL import Image

    return len(Image.open(io.BytesIO(png)).convert("RGB").getcolors(maxcolors=1 << 24))


@pytest.mark.slow
def test_one_flight_draws_without_errors_or_network(browser, pages):
    page, problems = open_page(browser, pages["one"])
    try:
        assert page.evaluate("window.thermalsoarView.ready"), page.text_content("#status")
        assert problems == []
        counts = page.evaluate(
            "[document.getElementById('scene').data.length, document.getElementById('plots').data.length]"
        )
        assert tuple(counts) == EPISODE_TRACES
        assert distinct_colours(page.screenshot()) > 200  # a drawn scene, not a blank page
    finally:
        page.close()


@pytest.mark.slow
def test_three_flights_overlay_with_a_legend_each(browser, pages):
    page, problems = open_page(browser, pages["three"])
    try:
        assert problems == []
        scene = page.evaluate("document.getElementById('scene').data.map(t => [t.legendgroup, !!t.showlegend])")
        plots = page.evaluate("document.getElementById('plots').data.length")
        # the field episode: path, marker, thermals' lines, their marks, wind
        assert len(scene) == EPISODE_TRACES[0] + 5 + TRAJECTORY_TRACES[0]
        assert plots == EPISODE_TRACES[1] + 8 + TRAJECTORY_TRACES[1]
        legend = [group for group, shown in scene if shown]
        assert legend == ["circling u=3 m/s", "circling u=2 m/s", "flown"]
        assert page.evaluate("window.thermalsoarView.tMax") == 200.0  # the longest flight, times from each start
    finally:
        page.close()


@pytest.mark.slow
def test_the_slider_moves_the_glider_and_the_thermal(browser, pages):
    data = page_data(pages["one"])["sources"][0]
    page, problems = open_page(browser, pages["one"])
    try:

        def marker() -> list[float]:
            return page.evaluate(
                "(() => { const s = window.thermalsoarView.sources[0]; const d = "
                "document.getElementById('scene').data; return [d[s.idx.marker].x[0], "
                "d[s.idx.marker].y[0], d[s.idx.marker].z[0], d[s.idx.core].y[0]]; })()"
            )

        assert marker()[:3] == [data["east_m"][0], data["north_m"][0], data["height_m"][0]]
        page.eval_on_selector("#time", "el => { el.value = 120; el.dispatchEvent(new Event('input')); }")
        page.wait_for_function("window.thermalsoarView.drawn === 120")
        i = data["time_s"].index(120.0)
        east, north, height, core_north = marker()
        assert [east, north, height] == [data["east_m"][i], data["north_m"][i], data["height_m"][i]]
        assert core_north == pytest.approx(data["core"]["centre_north_m"][i] - data["lean_m_per_m"] * height)
        assert core_north == pytest.approx(3.0 * 120.0, abs=1.0)  # the core has drifted with the 3 m/s wind
        assert page.evaluate("document.getElementById('plots').layout.shapes[0].x0") == 120
        page.click("#play")
        page.wait_for_function("window.thermalsoarView.t > 125")
        assert problems == []
    finally:
        page.close()


@pytest.mark.slow
def test_a_30_minute_field_flight_stays_small(browser, tmp_path):
    sources = agent_sources("ardusoar", [3.0], 0, {"episode_s": 1800.0, "thermals": "field", **AIR})
    path = write_page(sources, tmp_path / "field.html")
    assert path.stat().st_size < 3_000_000
    page, problems = open_page(browser, path)
    try:
        assert problems == [] and page.evaluate("window.thermalsoarView.ready")
        assert page.evaluate("window.thermalsoarView.sources[0].time_s.length") == 1801
    finally:
        page.close()


def test_the_page_carries_the_partial_bundle_where_setup_put_it(tmp_path):
    from thermalsoar.training.view_page import plotly_bundle

    partial = tmp_path / "plotly-gl3d.min.js"
    partial.write_text("/**\n* plotly.js (gl3d - minified) v9.8.7\n*/\nwindow.Plotly = {};\n", encoding="utf-8")
    version, packed = plotly_bundle(partial)
    assert version == "9.8.7 (gl3d)"
    assert gzip.decompress(base64.b64decode(packed)).decode() == partial.read_text(encoding="utf-8")
    full_version, full = plotly_bundle(tmp_path / "absent.js")  # no partial bundle: the plotly package's own
    assert "gl3d" not in full_version and len(full) > 10 * len(packed)

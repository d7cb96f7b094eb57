"""``thermalsoar experiment tracks``: the agent's thermalling against recorded tracks (Figs. 8-9)."""

from __future__ import annotations

import datetime as dt
import json
import math

import numpy as np
import pytest

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.units import ne_to_latlon
from thermalsoar.training import cli
from thermalsoar.training.analysis.igc import igc_text
from thermalsoar.training.episodes import episode_seed
from thermalsoar.training.experiments import catalogue
from thermalsoar.training.experiments import track_segments as ts

RADIUS_M = 30.0
AIRSPEED_MPS = 11.0
WIND_NE_MPS = (2.0, 1.0)
CLIMB_MPS = 1.5


def circling_flight(legs: list[tuple[float, float | None, float]]) -> tuple[np.ndarray, ...]:
    """1 Hz (time, north, east, height) of legs (duration_s, turn radius or None, climb_mps)
    flown at AIRSPEED_MPS through the air, which drifts with WIND_NE_MPS: circles of a
    known radius drifting with a known wind, as a glider in a thermal flies them."""
    fine_s = 0.05
    rates, climbs = [], []
    for duration, radius, climb in legs:
        n = round(duration / fine_s)
        rates += [0.0 if radius is None else AIRSPEED_MPS / radius] * n
        climbs += [climb] * n
    heading = np.r_[0.0, np.cumsum(np.array(rates) * fine_s)]
    north = np.r_[0.0, np.cumsum((AIRSPEED_MPS * np.cos(heading[1:]) + WIND_NE_MPS[0]) * fine_s)]
    east = np.r_[0.0, np.cumsum((AIRSPEED_MPS * np.sin(heading[1:]) + WIND_NE_MPS[1]) * fine_s)]
    height = 900.0 + np.r_[0.0, np.cumsum(np.array(climbs) * fine_s)]
    every = round(1.0 / fine_s)
    t = fine_s * np.arange(len(north))
    return t[::every], north[::every], east[::every], height[::every]


def write_igc(path, legs) -> str:
    t, north, east, height = circling_flight(legs)
    lat, lon = np.array([ne_to_latlon(n, e, 46.5, 7.8) for n, e in zip(north, east)]).T
    path.write_text(igc_text(dt.datetime(2025, 7, 1, 11, 0, 0), t, lat, lon, height, glider="test"))
    return str(path)


#: a glide, a 240 s thermal, a glide, a 200 s thermal, a glide (circles of RADIUS_M)
LEGS = [
    (80.0, None, -1.0),
    (240.0, RADIUS_M, CLIMB_MPS),
    (90.0, None, -1.0),
    (200.0, RADIUS_M, CLIMB_MPS),
    (60.0, None, -1.0),
]


def _run(out, *extra: str) -> int:
    argv = ["experiment", "tracks", "--episodes", "2", "--address", "local", "--workers", "1", "--out", str(out)]
    return cli.main([*argv, *extra])


# -- the pieces ------------------------------------------------------------------------------------
def test_registered_without_training_and_with_its_own_protocol():
    exp = catalogue.get("tracks")
    assert not exp.trains and exp.run is not None and exp.episodes == 100
    assert exp.winds == (1.0, 2.0, 3.0, 4.0, 5.0)


def test_episode_winds_follow_the_reference_and_reuse_evaluate_seeds():
    plan = ts.episode_winds([1.0, 2.0, 3.0, 4.0, 5.0], 100)
    assert [sum(u == w for u, _, _ in plan) for w in (1.0, 2.0, 3.0, 4.0, 5.0)] == [20] * 5
    assert all(seed == episode_seed(0, u, i) for u, i, seed in plan)  # the starts `evaluate --seed 0` flies
    skewed = ts.episode_winds([0.5] * 30 + [4.0] * 10, 8)  # three quarters of the reference in light wind
    assert [u for u, _, _ in skewed] == [0.5] * 6 + [4.0] * 2
    with pytest.raises(ConfigError, match="episodes"):
        ts.episode_winds([1.0], 0)


def test_theta_peak_wraps_around_180():
    counts = np.ones(ts.THETA_BINS)
    counts[0], counts[-1] = 9, 7  # -175 and +175 deg: one peak across the seam
    assert abs(ts.theta_peak_deg(counts)) == pytest.approx(175.0)
    counts = np.ones(ts.THETA_BINS)
    counts[18] = 5  # +5 deg: headwind
    assert ts.theta_peak_deg(counts) == pytest.approx(5.0)
    assert ts.theta_peak_deg(np.zeros(ts.THETA_BINS)) is None


def test_reference_recovers_the_circles_and_skips_copies_and_bad_files(tmp_path):
    logs = tmp_path / "logs"
    logs.mkdir()
    write_igc(logs / "a.igc", LEGS)
    (logs / "sub").mkdir()
    (logs / "sub" / "A-copy.IGC").write_bytes((logs / "a.igc").read_bytes())
    (logs / "broken.igc").write_text("AXXX\nHFDTE010725\nB1100\n")
    ref = ts.reference_from_igc([logs], log=lambda _: None)
    assert [f["file"] for f in ref["files"]] == ["a.igc"]
    assert {s["file"] for s in ref["skipped"]} == {"A-copy.IGC", "broken.igc"}
    assert "broken.igc" in next(s["why"] for s in ref["skipped"] if s["file"] == "broken.igc")
    segments = ref["segments"]
    assert len(segments) == 2
    for s in segments:
        assert s["radius_m"] == pytest.approx(RADIUS_M, abs=3.0)
        assert s["wind_mps"] == pytest.approx(math.hypot(*WIND_NE_MPS), abs=0.3)
        assert s["climb_mps"] == pytest.approx(CLIMB_MPS, abs=0.1)
        assert s["bank_deg"] == pytest.approx(math.degrees(math.atan(AIRSPEED_MPS**2 / (9.81 * RADIUS_M))), rel=0.1)
    # the ground speed swings between V - u and V + u around the circle; its mean is about V
    # (0.1 m/s above it, less the 2 % the 1 Hz differences cut off a 30 m circle)
    assert segments[0]["speed_mps"] == pytest.approx(AIRSPEED_MPS, rel=0.03)
    assert segments[0]["airspeed_mps"] == pytest.approx(AIRSPEED_MPS, rel=0.03)
    peak = ts.theta_peak_deg(ref["theta_ground"])
    assert 180.0 - abs(peak) <= 20.0  # a drifting circle's ground course dwells downwind
    with pytest.raises(ConfigError, match="no such file"):
        ts.reference_from_igc([tmp_path / "missing"])
    with pytest.raises(ConfigError, match="no thermalling segments"):
        ts.reference_from_igc([write_igc(tmp_path / "glide.igc", [(400.0, None, -1.0)])])


# -- end to end ------------------------------------------------------------------------------------
@pytest.mark.slow
def test_against_an_igc_log_end_to_end(tmp_path, capsys):
    log = write_igc(tmp_path / "thermals.igc", LEGS)
    out = tmp_path / "out"
    assert _run(out, "--igc", log) == 0
    for name in ("results.json", "results.csv", "README.md", "radius_hist.png", "theta_hist.png", "track_means.png"):
        assert (out / name).is_file(), name
    r = json.loads((out / "results.json").read_text())
    ref, agent = r["reference"], r["agent"]
    assert ref["source"] == "igc" and ref["stats"]["radius_m"]["n"] == 2
    assert ref["stats"]["radius_m"]["mean"] == pytest.approx(RADIUS_M, abs=3.0)
    winds = sorted(round(s["wind_mps"], 1) for s in ref["segments"])  # the two thermals' drift, about |(2, 1)|
    assert winds == pytest.approx([math.hypot(*WIND_NE_MPS)] * 2, abs=0.3)
    assert [e["wind_mps"] for e in agent["episodes"]] == winds and len(agent["segments"]) >= 1
    for s in agent["segments"]:  # the bank estimated from the track against the bank flown
        assert s["bank_deg"] == pytest.approx(s["bank_true_deg"], rel=0.1)
    assert [c["held"] is None for c in r["claims"]] == [False] * 4  # all four measured against the log
    rows = (out / "results.csv").read_text().splitlines()
    assert len(rows) == 1 + 2 + len(agent["segments"]) and rows[1].startswith("reference,thermals,")
    text = (out / "README.md").read_text()
    assert "| paper | tested here | measured | held |" in text and "| thermals.igc | 1 | 2 | 0 | 0 |" in text
    assert str(tmp_path) not in text and str(tmp_path) not in (out / "results.json").read_text()
    capsys.readouterr()
    stamp = (out / "runs" / "agent" / "chunk_000" / "result.json").stat().st_mtime_ns
    assert _run(out, "--igc", log) == 0  # a rerun reuses the finished job
    assert "0 job(s) to run, 1 finished" in capsys.readouterr().out
    assert (out / "runs" / "agent" / "chunk_000" / "result.json").stat().st_mtime_ns == stamp


@pytest.mark.slow
def test_without_logs_against_the_papers_figures(tmp_path):
    out = tmp_path / "out"
    assert _run(out) == 0
    r = json.loads((out / "results.json").read_text())
    assert r["reference"]["source"] == "paper" and r["reference"]["stats"]["radius_m"]["mean"] == 30.0
    assert r["winds"] == [2.0, 4.0]  # two episodes spread over u = 1..5 m/s
    radius, narrower, theta, fig9 = (c["held"] for c in r["claims"])
    assert narrower is None and fig9 is None  # the paper's text states no spread, no V, v_z or sigma
    assert radius in (True, False) and theta in (True, False)
    text = (out / "README.md").read_text()
    assert "No flight logs were given" in text and "Flato et al. 2024" in text and "about 30 m" in text
    assert (out / "results.csv").read_text().splitlines()[0].startswith("source,name,wind_mps")
    assert (out / "radius_hist.png").is_file() and (out / "track_means.png").is_file()


def test_igc_is_refused_for_other_experiments_and_missing_logs(tmp_path, capsys):
    assert cli.main(["experiment", "rewards", "--igc", "x.igc", "--out", str(tmp_path / "a")]) == 2
    assert "--igc is for" in capsys.readouterr().err
    assert _run(tmp_path / "b", "--igc", str(tmp_path / "none")) == 2
    assert "no such file or folder" in capsys.readouterr().err
    assert not (tmp_path / "a").exists() and not (tmp_path / "b").exists()

import math

import numpy as np
import pytest

from thermalsoar.envs.controllers import circling_controller
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.units import ne_to_latlon
from thermalsoar.training.cli import main
from thermalsoar.training.tracks import Track, find_thermals, read_igc


@pytest.fixture(scope="module")
def simulated():
    """A 300 s constant-bank thermalling flight at u = 3 m/s, with its truth (air-relative
    dynamics: a real circle, as the track analysis assumes, drifts with the air)."""
    env = ThermalSoaringEnv(glider="vulture", episode_s=300.0, dynamics="air")  # real circles drift with the air
    ctrl = circling_controller(30.0, 12.0)
    obs, info = env.reset(seed=0, options={"wind_mps": 3.0, "start": {"north_m": 25.0, "east_m": 0.0,
                                                                       "heading_rad": math.pi / 2}})
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(ctrl(obs, info))
        done = terminated or truncated
    tr = env.trajectory
    track = Track(np.array(tr["time_s"]), np.array(tr["north_m"]), np.array(tr["east_m"]), np.array(tr["height_m"]))
    return env, track, info


def _igc_line(t: float, lat: float, lon: float, alt: float) -> str:
    hh, mm, ss = int(t // 3600) % 24, int(t % 3600 // 60), int(t % 60)
    def coord(value, width):
        d = int(abs(value))
        m = round((abs(value) - d) * 60000)
        return f"{d:0{width}d}{m:05d}"
    ns, ew = ("N" if lat >= 0 else "S"), ("E" if lon >= 0 else "W")
    return f"B{hh:02d}{mm:02d}{ss:02d}{coord(lat, 2)}{ns}{coord(lon, 3)}{ew}A{int(alt):05d}{int(alt):05d}"


def test_analysis_recovers_the_simulated_truth(simulated):
    env, track, info = simulated
    thermals = find_thermals(track, min_duration_s=100.0)
    assert len(thermals) == 1
    th = thermals[0]
    assert th.duration_s > 250.0
    assert th.wind_north_mps == pytest.approx(3.0, abs=0.3)
    assert th.wind_east_mps == pytest.approx(0.0, abs=0.3)
    assert th.turn_direction == 1
    assert th.bank_deg == pytest.approx(30.0, rel=0.1)  # the paper validated within 7 %
    steady_radius = th.airspeed_mps**2 / (9.81 * math.tan(math.radians(30.0)))
    assert th.radius_m == pytest.approx(steady_radius, rel=0.15)
    assert th.climb_mps > 0.0
    assert np.all(np.abs(th.theta_rad) <= math.pi)


def test_igc_round_trip_and_cli(simulated, tmp_path, capsys):
    _, track, _ = simulated
    lines = ["AXXX test", "HFDTE010125"]
    for t, n, e, h in zip(track.time_s, track.north_m, track.east_m, track.height_m):
        lat, lon = ne_to_latlon(n, e, -33.5, -70.6)  # southern and western hemispheres
        lines.append(_igc_line(86000.0 + t, lat, lon, h))  # crosses midnight UTC
    path = tmp_path / "sim.igc"
    path.write_text("\n".join(lines) + "\n")
    parsed = read_igc(path)
    assert len(parsed.time_s) == len(track.time_s)
    assert np.all(np.diff(parsed.time_s) > 0)
    assert parsed.north_m[-1] - parsed.north_m[0] == pytest.approx(track.north_m[-1] - track.north_m[0], abs=3.0)
    thermals = find_thermals(parsed)
    assert len(thermals) == 1 and thermals[0].wind_north_mps == pytest.approx(3.0, abs=0.5)
    assert main(["track", str(path), "--out", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "sim_thermals.csv").read_text().count("\n") == 2
    assert (tmp_path / "out" / "sim_thermals.png").stat().st_size > 10_000


def test_bad_igc_is_reported(tmp_path):
    path = tmp_path / "empty.igc"
    path.write_text("AXXX\nHFDTE010125\n")
    with pytest.raises(ConfigError, match="B records"):
        read_igc(path)

import datetime as dt
import math
import socket

import numpy as np
import pytest

from thermalsoar.envs.errors import ConfigError, TrackError
from thermalsoar.envs.observation import SensorSample
from thermalsoar.envs.units import DEFAULT_ORIGIN, ne_to_latlon
from thermalsoar.training.analysis.replay import (
    acmi_text,
    fly_agent,
    fly_flight,
    read_flight,
    save_trajectory,
    write_acmi,
    write_igc,
)
from thermalsoar.training.analysis.tracks import find_thermals, read_igc
from thermalsoar.training.cli import main

ORIGIN = (47.25, 11.35, 600.0)


@pytest.fixture(scope="module")
def circling():
    """120 s of the scripted circling controller on the point-mass plant in still air."""
    return fly_flight("circling", wind_mps=0.0, episode_s=120.0, plant="pointmass", seed=0)


def curvature_radius_m(time_s, north_m, east_m, after_s=20.0) -> float:
    """The true radius of the circles flown: ground speed over turn rate (still air)."""
    vn, ve = np.gradient(north_m, time_s), np.gradient(east_m, time_s)
    rate = np.gradient(np.unwrap(np.arctan2(ve, vn)), time_s)
    steady = (time_s > after_s) & (time_s < time_s[-1] - 5.0)
    return float(np.mean(np.hypot(vn, ve)[steady] / np.abs(rate[steady])))


def test_simulated_circling_exported_to_igc_reads_back_its_radius(circling, tmp_path):
    flight, trajectory = circling
    assert flight.time_s[-1] == pytest.approx(120.0)
    truth = curvature_radius_m(flight.time_s, flight.north_m, flight.east_m)
    path = write_igc(flight, tmp_path / "sim.igc", ORIGIN)
    track = read_igc(path)
    assert track.warnings == () and len(track.time_s) == 121
    (th,) = find_thermals(track, min_duration_s=60.0)
    assert th.radius_m == pytest.approx(truth, rel=0.10)
    assert th.bank_deg == pytest.approx(30.0, rel=0.10)  # the controller's bank
    climb = (trajectory["height_m"][-1] - trajectory["height_m"][0]) / 120.0
    assert th.climb_mps == pytest.approx(climb, abs=0.1) and th.wind_mps < 0.5


def _parse_acmi(text: str, obj_id: int | None = 0x101):
    """A small ACMI 2.x text reader: global properties and (time, object properties)
    frames of object ``obj_id`` (None: (time, id, properties) of every object, a removal
    ``-ID`` as properties {"removed": "1"})."""
    lines = text.lstrip("\ufeff").splitlines()
    assert lines[0] == "FileType=text/acmi/tacview" and lines[1] == "FileVersion=2.1"
    header, frames, now = {}, [], None
    for line in lines[2:]:
        if line.startswith("#"):
            now = float(line[1:])
            continue
        if line.startswith("-"):
            frames.append((now, int(line[1:], 16), {"removed": "1"}))
            continue
        obj, _, rest = line.partition(",")
        props = dict(item.split("=", 1) for item in rest.split(","))
        if obj == "0":
            header.update(props)
        else:
            assert now is not None and int(obj, 16) > 0  # object ids are hexadecimal
            frames.append((now, int(obj, 16), props))
    if obj_id is None:
        return header, frames
    return header, [(t, props) for t, k, props in frames if k == obj_id]


def test_acmi_parses_with_times_and_coordinates_in_range(circling, tmp_path):
    flight, _ = circling
    start = dt.datetime(2025, 7, 1, 9, 30, tzinfo=dt.timezone.utc)
    path = write_acmi(flight, tmp_path / "sim.acmi", ORIGIN, start)
    header, frames = _parse_acmi(path.read_text(encoding="utf-8"))
    assert dt.datetime.fromisoformat(header["ReferenceTime"].replace("Z", "+00:00")) == start
    times = np.array([t for t, _ in frames])
    assert len(frames) == len(flight.time_s) and np.all(np.diff(times) > 0)
    values = np.array([[float(v) for v in props["T"].split("|")] for _, props in frames])
    assert values.shape[1] == 6  # lon | lat | alt | roll | pitch | yaw
    lon, lat, alt, roll, pitch, yaw = values.T
    assert np.all(np.abs(lat - ORIGIN[0]) < 0.01) and np.all(np.abs(lon - ORIGIN[1]) < 0.01)
    assert np.allclose(alt, ORIGIN[2] + flight.height_m, atol=0.01)
    assert np.all((yaw >= 0) & (yaw < 360)) and np.all(np.abs(pitch) < 90)
    assert roll[0] == 0.0 and np.allclose(roll[20:], 30.0)
    assert frames[0][1]["Type"] == "Air+FixedWing" and "Type" not in frames[1][1]


def test_acmi_of_a_thermal_flight_holds_the_thermal_and_the_glider_s_climb(tmp_path):
    """An agent's episode in wind: the thermal is an object at its core at the glider's
    height, with its radius and updraft; the glider carries climb rate, AoA and the wind."""
    from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig

    flight, trajectory, _, _ = fly_agent("circling", 3.0, 60.0, "pointmass", seed=0)
    header, frames = _parse_acmi(acmi_text(flight, ORIGIN), obj_id=None)
    assert "mean wind 3.0 m/s from 180 deg" in header["Comments"]
    glider = [(t, p) for t, k, p in frames if k == 0x101]
    thermal = [(t, p) for t, k, p in frames if k == 0x200]
    assert len(glider) == len(thermal) == len(flight.time_s)
    first = glider[0][1]
    assert first["WindSpeed"] == "3.00" and first["WindDirection"] == "180"
    climbs = np.array([float(p["ClimbRate"]) for _, p in glider])
    assert np.allclose(climbs, trajectory["climb_mps"], atol=0.006)
    assert all("AOA" in p and p["Label"].startswith("climb ") for _, p in glider)
    assert thermal[0][1]["Type"] == "Misc+Beacon" and "Type" not in thermal[1][1]
    # the core's place and strength at the glider's height, as the atmosphere has them
    atm = Atmosphere(ThermalConfig(), 3.0)
    k = len(thermal) // 2
    t, props = thermal[k]
    lon, lat, alt = (float(v) for v in props["T"].split("|"))
    height = alt - ORIGIN[2]
    assert height == pytest.approx(trajectory["height_m"][k], abs=0.01)
    cn, ce = atm.centre_ne_m(height, t)
    assert (lat, lon) == pytest.approx(ne_to_latlon(cn, ce, ORIGIN[0], ORIGIN[1]), abs=1e-6)
    assert float(props["Updraft"]) == pytest.approx(float(atm.core_updraft_mps(height)), abs=0.006)
    assert float(props["Radius"]) == pytest.approx(float(atm.thermal_radius_m(height)), abs=0.06)


def test_acmi_field_thermals_appear_and_are_removed_when_they_decay():
    """A field's thermals from the env's records: each first record names it, and one
    that is gone from a later record is removed there."""
    from thermalsoar.training.analysis.replay import Flight

    t = np.arange(0.0, 31.0)
    rows = np.array(
        [
            [0, 1, 10, 0, 500, 2.0, 60],
            [0, 2, 300, 0, 500, 1.5, 60],
            [10, 1, 12, 0, 505, 2.1, 60],
            [10, 2, 302, 0, 505, 0.4, 60],
            [20, 1, 14, 0, 510, 2.2, 60],
            [20, 3, -200, 50, 510, 0.2, 60],
        ],
        float,
    )
    flight = Flight(t, np.zeros_like(t), t, np.full_like(t, 500.0), thermals=rows, name="field")
    _, frames = _parse_acmi(acmi_text(flight, ORIGIN), obj_id=None)
    events = [(time, k, "removed" in p, "Name" in p) for time, k, p in frames if k != 0x101]
    assert events == [
        (0, 0x201, False, True),
        (0, 0x202, False, True),
        (10, 0x201, False, False),
        (10, 0x202, False, False),
        (20, 0x202, True, False),
        (20, 0x201, False, False),
        (20, 0x203, False, True),
    ]


def test_trajectory_files_round_trip(circling, tmp_path):
    flight, trajectory = circling
    for suffix in (".npz", ".csv"):
        again = read_flight(save_trajectory(trajectory, tmp_path / f"episode{suffix}"))
        assert np.allclose(again.north_m, flight.north_m) and np.allclose(again.roll_rad, flight.roll_rad)
    with pytest.raises(TrackError, match="no such file"):
        read_flight(tmp_path / "nothing.csv")
    (tmp_path / "other.csv").write_text("a,b\n1,2\n")
    with pytest.raises(TrackError, match="time_s"):
        read_flight(tmp_path / "other.csv")


def test_sitl_log_replays_to_its_circle(tmp_path):
    """A real SITL run log (CIRCLE mode, still air) through replay and track."""
    from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
    from thermalsoar.envs.plant import InitialCondition
    from thermalsoar.envs.pointmass import PointMassPlant
    from thermalsoar.hil import ardupilot as ap
    from thermalsoar.hil.sitl import SitlOptions, SitlVehicle

    with socket.socket(socket.AF_INET, socket.SOCK_DGRAM) as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    vehicle = SitlVehicle(
        PointMassPlant(),
        Atmosphere(ThermalConfig(), 0.0),
        InitialCondition(north_m=-60.0),
        f"udpin:127.0.0.1:{port}",
        SitlOptions(log_path=tmp_path / "sitl.csv", initial_mode=ap.CIRCLE),
    )
    try:
        for _ in range(round(150.0 / vehicle.options.frame_s)):
            vehicle.step()
    finally:
        vehicle.close()
    flight = read_flight(tmp_path / "sitl.csv")
    assert flight.source == "sitl" and flight.time_s[-1] == pytest.approx(150.0, abs=0.1)
    truth = curvature_radius_m(flight.time_s, flight.north_m, flight.east_m)
    (th,) = find_thermals(read_igc(write_igc(flight, tmp_path / "sitl.igc")))
    assert th.radius_m == pytest.approx(truth, rel=0.10)
    assert th.bank_deg == pytest.approx(25.0, rel=0.10)  # CIRCLE's bank
    _, frames = _parse_acmi(acmi_text(flight))
    assert len(frames) == len(flight.time_s)


def test_bridge_log_is_dead_reckoned(tmp_path):
    """A bridge decision log of a steady turn in a 2 m/s wind: the positions come from
    airspeed, heading and wind, and the track analysis finds that wind and radius."""
    from thermalsoar.hil.flightlog import DecisionLog

    log = DecisionLog(tmp_path / "bridge.csv", n_obs=6, n_actions=2)
    airspeed, radius, wind_north = 14.0, 40.0, 2.0
    rate = airspeed / radius
    for k in range(200):
        t = float(k)
        sample = SensorSample(
            airspeed_mps=airspeed,
            climb_mps=0.5,
            bank_rad=math.atan(airspeed * rate / 9.81),
            alpha_rad=0.2,
            heading_rad=(rate * t) % (2 * math.pi),
            wind_north_mps=wind_north,
            wind_east_mps=0.0,
        )
        log.decision(
            mono_s=t,
            vehicle_time_s=t,
            mode="GUIDED",
            step=k,
            obs_reset=k == 0,
            sample=sample,
            height_m=300.0 + 0.5 * t,
            gamma_rad=math.asin(0.5 / airspeed),
            prev_commands=(0.0, 0.0, 0.0),
            action=np.zeros(2),
            commands=(0.0, 0.0, 0.0),
            roll_target_rad=0.0,
            pitch_target_rad=0.0,
            latency_ms=1.0,
            observation=np.zeros(6),
        )
        if k == 100:
            log.event(kind="failsafe", mono_s=t, vehicle_time_s=t, mode="GUIDED", healthy=False, reason="test")
    log.close()
    flight = read_flight(tmp_path / "bridge.csv")
    assert flight.source == "bridge" and len(flight.time_s) == 200
    (th,) = find_thermals(read_igc(write_igc(flight, tmp_path / "bridge.igc", ORIGIN)))
    assert th.wind_north_mps == pytest.approx(wind_north, abs=0.2) and th.wind_east_mps == pytest.approx(0.0, abs=0.2)
    assert th.radius_m == pytest.approx(radius, rel=0.10) and th.climb_mps == pytest.approx(0.5, abs=0.05)
    ground = read_flight(tmp_path / "bridge.csv", bridge_velocity="ground")  # the same numbers read as ground speed
    assert ground.north_m[-1] != pytest.approx(flight.north_m[-1], abs=50.0)


def test_replay_cli(tmp_path, capsys):
    out = tmp_path / "cli"
    argv = [
        "replay",
        "--agent",
        "circling",
        "--episode-s",
        "30",
        "--igc",
        str(out / "c.igc"),
        "--acmi",
        str(out / "c.acmi"),
        "--origin",
        "46.0,8.0,450",
        "--save-trajectory",
        str(out / "c.npz"),
    ]
    assert main(argv) == 0
    assert (out / "c.igc").read_text().startswith("AXXX")
    assert read_igc(out / "c.igc").time_s[-1] == pytest.approx(30.0)
    assert main(["replay", str(out / "c.npz"), "--acmi", str(out / "again.acmi"), "--origin", "46.0,8.0,450"]) == 0
    replayed, flown = (_parse_acmi((out / name).read_text())[1] for name in ("again.acmi", "c.acmi"))
    assert [props["T"] for _, props in replayed] == [props["T"] for _, props in flown]
    capsys.readouterr()
    for bad in (
        ["replay", "--igc", str(out / "x.igc")],
        ["replay", str(out / "c.npz")],
        ["replay", str(out / "c.npz"), "--igc", "x.igc", "--origin", "95,0"],
    ):
        try:
            rc = main(bad)
        except SystemExit as exc:
            rc = exc.code
        assert rc not in (0, None)
        err = capsys.readouterr().err.strip()
        assert len(err.splitlines()) == 1 and "Traceback" not in err


def test_origin_and_start_are_validated():
    from thermalsoar.training.analysis.replay import parse_origin, parse_start

    assert parse_origin("46.5,7.8") == (46.5, 7.8, DEFAULT_ORIGIN[2])
    assert parse_start("2025-07-01T10:00:00Z").tzinfo is not None
    for bad in ("46.5", "a,b", "91,0", "0,181,5"):
        with pytest.raises(ConfigError, match="origin"):
            parse_origin(bad)
    with pytest.raises(ConfigError, match="ISO 8601"):
        parse_start("yesterday")

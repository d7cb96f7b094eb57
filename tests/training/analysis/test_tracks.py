import math

import numpy as np
import pytest

from thermalsoar.envs.controllers import circling_controller
from thermalsoar.envs.errors import SoaringError, TrackError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.units import ne_to_latlon
from thermalsoar.training.analysis.tracks import Track, find_thermals, flight_segments, read_igc
from thermalsoar.training.cli import main

ORIGIN = (46.5, 7.8)  # lat, lon deg


@pytest.fixture(scope="module")
def simulated():
    """A 300 s constant-bank thermalling flight at u = 3 m/s, with its truth (air-relative
    dynamics: a real circle, as the track analysis assumes, drifts with the air)."""
    env = ThermalSoaringEnv(glider="vulture", episode_s=300.0, dynamics="air")  # real circles drift with the air
    ctrl = circling_controller(30.0, 12.0)
    obs, info = env.reset(
        seed=0, options={"wind_mps": 3.0, "start": {"north_m": 25.0, "east_m": 0.0, "heading_rad": math.pi / 2}}
    )
    done = False
    while not done:
        obs, _, terminated, truncated, info = env.step(ctrl(obs, info))
        done = terminated or truncated
    tr = env.trajectory
    track = Track(np.array(tr["time_s"]), np.array(tr["north_m"]), np.array(tr["east_m"]), np.array(tr["height_m"]))
    return env, track, info


# -- synthetic IGC logs ---------------------------------------------------------------------
def _coord(value: float, width: int, hemispheres: str) -> str:
    thousandths = round(abs(value) * 60000)
    d, m = divmod(thousandths, 60000)
    return f"{d:0{width}d}{m:05d}{hemispheres[0] if value >= 0 else hemispheres[1]}"


def _alt(value: float) -> str:
    v = round(value)
    return f"-{-v:04d}" if v < 0 else f"{v:05d}"


def _igc_line(t: float, lat: float, lon: float, alt: float, validity: str = "A") -> str:
    t = round(t) % 86400
    hh, mm, ss = t // 3600, t % 3600 // 60, t % 60
    return f"B{hh:02d}{mm:02d}{ss:02d}{_coord(lat, 2, 'NS')}{_coord(lon, 3, 'EW')}{validity}{_alt(alt)}{_alt(alt)}"


def _igc_lines(t, north, east, height, start_s=36000.0, origin=ORIGIN) -> list[str]:
    lines = []
    for tk, n, e, h in zip(t, north, east, height):
        lat, lon = ne_to_latlon(n, e, *origin)
        lines.append(_igc_line(start_s + tk, lat, lon, h))
    return lines


def _write(path, lines) -> str:
    path.write_text("\n".join(["AXXXABC test", "HFDTE010725", *lines]) + "\n")
    return str(path)


def flight_path(legs, wind_ne=(0.0, 0.0), fine_s=0.05, height_m=800.0):
    """A flight from legs (duration_s, airspeed_mps, turn_radius_m or None, climb_mps),
    flown air-relative and drifted by the wind; returns a function of time giving
    (north, east, height). Circles at known radius, bank arctan(V^2 / (g R)), climb."""
    ts, vs, rates, climbs = [0.0], [], [], []
    for duration, speed, radius, climb in legs:
        n = round(duration / fine_s)
        vs += [speed] * n
        rates += [0.0 if radius is None else speed / radius] * n
        climbs += [climb] * n
        ts += list(ts[-1] + fine_s * np.arange(1, n + 1))
    t = np.array(ts)
    heading = np.r_[0.0, np.cumsum(np.array(rates) * fine_s)]
    v = np.r_[vs[0], vs]
    north = np.r_[0.0, np.cumsum((v[1:] * np.cos(heading[1:]) + wind_ne[0]) * fine_s)]
    east = np.r_[0.0, np.cumsum((v[1:] * np.sin(heading[1:]) + wind_ne[1]) * fine_s)]
    height = height_m + np.r_[0.0, np.cumsum(np.array(climbs) * fine_s)]
    return lambda times: tuple(np.interp(times, t, x) for x in (north, east, height))


def circling_log(
    path, step_s=1.0, radius_m=25.0, airspeed_mps=12.0, wind_ne=(2.0, 1.0), climb_mps=1.5, duration_s=300.0
) -> str:
    """An IGC file of a 300 s circling climb sampled every ``step_s``."""
    at = flight_path([(duration_s, airspeed_mps, radius_m, climb_mps)], wind_ne)
    times = np.arange(0.0, duration_s + 1e-9, step_s)
    return _write(path, _igc_lines(times, *at(times)))


def steady_bank_deg(airspeed_mps=12.0, radius_m=25.0) -> float:
    return math.degrees(math.atan(airspeed_mps**2 / (9.81 * radius_m)))


# -- the analysis ---------------------------------------------------------------------------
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


def test_igc_round_trip_across_midnight_and_cli(simulated, tmp_path, capsys):
    _, track, _ = simulated
    lines = _igc_lines(
        track.time_s, track.north_m, track.east_m, track.height_m, start_s=86200.0, origin=(-33.5, -70.6)
    )  # southern and western hemispheres, 23:56:40 to 00:01:40 UTC
    path = _write(tmp_path / "sim.igc", lines)
    parsed = read_igc(path)
    assert len(parsed.time_s) == len(track.time_s) and parsed.time_s[-1] == pytest.approx(300.0)
    assert np.all(np.diff(parsed.time_s) > 0) and parsed.warnings == ()
    assert parsed.north_m[-1] - parsed.north_m[0] == pytest.approx(track.north_m[-1] - track.north_m[0], abs=3.0)
    thermals = find_thermals(parsed)
    assert len(thermals) == 1 and thermals[0].wind_north_mps == pytest.approx(3.0, abs=0.5)
    assert main(["track", path, "--out", str(tmp_path / "out")]) == 0
    assert (tmp_path / "out" / "sim_thermals.csv").read_text().count("\n") == 2
    assert (tmp_path / "out" / "sim_thermals.png").stat().st_size > 10_000
    assert "take-off 23:56:40 UTC, landing 00:01:40 UTC" in capsys.readouterr().out


# -- errors: the project's error, naming file and line; one line from the CLI ---------------
def _cli_error(argv, capsys) -> str:
    try:
        rc = main(argv)
    except SystemExit as exc:
        rc = exc.code
    assert rc not in (0, None)
    err = capsys.readouterr().err.strip()
    assert len(err.splitlines()) == 1 and "Traceback" not in err
    return err


def test_missing_binary_and_empty_files_are_errors(tmp_path, capsys):
    missing = tmp_path / "missing.igc"
    with pytest.raises(TrackError, match=r"missing\.igc: no such file"):
        read_igc(missing)
    assert "missing.igc" in _cli_error(["track", str(missing), "--out", str(tmp_path)], capsys)
    binary = tmp_path / "binary.igc"
    binary.write_bytes(bytes(range(256)) * 8)
    with pytest.raises(TrackError, match="binary"):
        read_igc(binary)
    assert "binary.igc" in _cli_error(["track", str(binary), "--out", str(tmp_path)], capsys)
    empty = tmp_path / "empty.igc"
    empty.write_text("AXXX\nHFDTE010125\n")
    with pytest.raises(TrackError, match="B records"):
        read_igc(empty)


GOOD = _igc_line(36000.0, 46.5, 7.8, 1200.0)


@pytest.mark.parametrize(
    ("bad", "why"),
    [
        (GOOD[:30], "characters"),
        ("B25" + GOOD[3:], "time of day"),
        (GOOD[:9] + "6" + GOOD[10:], "minutes of arc"),
        (GOOD[:9] + "x" + GOOD[10:], "latitude minutes"),
        ("B100000" + "9100000N" + GOOD[15:], "out of range"),
        (GOOD[:14] + "Q" + GOOD[15:], "hemisphere"),
        (GOOD[:23] + "X" + GOOD[24:], "hemisphere"),
        (GOOD[:24] + "Z" + GOOD[25:], "validity"),
        (GOOD[:25] + "01a00" + GOOD[30:], "pressure altitude"),
        (GOOD[:30] + "30000", "GNSS altitude"),
    ],
)
def test_malformed_b_records_name_file_and_line(tmp_path, capsys, bad, why):
    at = flight_path([(60.0, 12.0, None, -1.0)])
    lines = _igc_lines(np.arange(30.0), *at(np.arange(30.0)))
    lines[12] = bad  # line 15 of the file (after the A and H records)
    path = _write(tmp_path / "bad.igc", lines)
    with pytest.raises(TrackError, match=rf"bad.igc, line 15: malformed B record \(.*{why}"):
        read_igc(path)
    assert "line 15" in _cli_error(["track", path, "--out", str(tmp_path)], capsys)


# -- issue 6: the minimum duration is time, not samples -------------------------------------
def test_min_duration_is_time_on_a_variable_rate_log(tmp_path):
    """8 s fixes in cruise, 1 s while circling (as loggers do): a 40 s circle is no thermal
    of >= 100 s (counted in samples at the median 8 s step it was)."""
    legs = [
        (800.0, 20.0, None, -1.0),
        (40.0, 12.0, 25.0, 1.0),
        (800.0, 20.0, None, -1.0),
        (150.0, 12.0, 25.0, 1.0),
        (200.0, 20.0, None, -1.0),
    ]
    at = flight_path(legs, height_m=2500.0)
    times = np.r_[
        np.arange(0.0, 800.0, 8.0),
        np.arange(800.0, 840.0),
        np.arange(840.0, 1640.0, 8.0),
        np.arange(1640.0, 1790.0),
        np.arange(1790.0, 1990.0 + 1e-9, 8.0),
    ]
    track = read_igc(_write(tmp_path / "mixed.igc", _igc_lines(times, *at(times))))
    thermals = find_thermals(track, min_duration_s=100.0)
    assert len(thermals) == 1
    assert thermals[0].duration_s >= 100.0 and thermals[0].start_s == pytest.approx(1640.0, abs=10.0)
    assert thermals[0].resolved and thermals[0].bank_deg == pytest.approx(steady_bank_deg(), rel=0.1)
    assert [round(th.duration_s) >= 30 for th in find_thermals(track, min_duration_s=30.0)] == [True, True]


# -- issue 7: take-off and landing ----------------------------------------------------------
def test_only_the_flight_is_analysed(tmp_path):
    """Parked with GPS jitter, a slow taxi in circles, the flight, then a taxi in circles
    after landing: only the flight's thermal remains."""
    rng = np.random.default_rng(1)
    taxi = flight_path([(150.0, 3.0, 12.0, 0.0)], height_m=0.0)
    flight = flight_path(
        [(60.0, 25.0, None, 5.0), (240.0, 12.0, 25.0, 1.5), (300.0, 20.0, None, -1.5)], wind_ne=(3.0, 0.0), height_m=0.0
    )
    parts, t0 = [], 0.0
    parked = np.zeros((3, 150))
    for kind in (parked, taxi, flight, taxi):
        times = np.arange(0.0, 150.0 if kind is parked or kind is taxi else 600.0)
        n, e, h = kind if kind is parked else kind(times)
        offset = parts[-1][:, -1] if parts else np.zeros(4)
        parts.append(np.array([t0 + times, offset[1] + n, offset[2] + e, offset[3] + h]))
        t0 += len(times)
    t, n, e, h = np.concatenate(parts, axis=1)
    n, e = n + rng.normal(0.0, 1.5, len(t)), e + rng.normal(0.0, 1.5, len(t))
    h = 400.0 + h + rng.normal(0.0, 1.0, len(t))
    track = read_igc(_write(tmp_path / "day.igc", _igc_lines(t, n, e, h)))
    everything = find_thermals(track, min_duration_s=100.0, flight=None)
    assert len(everything) >= 3  # without flight detection the taxi circles read as thermals
    ((a, b),) = flight_segments(track)
    assert track.time_s[a] == pytest.approx(300.0, abs=15.0)  # take-off
    assert track.time_s[b - 1] == pytest.approx(900.0, abs=15.0)  # landing
    thermals = find_thermals(track, min_duration_s=100.0)
    assert len(thermals) == 1
    assert thermals[0].wind_north_mps == pytest.approx(3.0, abs=0.5) and thermals[0].climb_mps > 1.0


# -- issue 8: time steps, validity flags, duplicates ----------------------------------------
def _cruise_lines(n=200):
    at = flight_path([(n, 20.0, None, -1.0)], height_m=2000.0)
    times = np.arange(float(n))
    return _igc_lines(times, *at(times))


def test_swapped_fixes_are_reordered_not_a_day_long_flight(tmp_path):
    lines = _cruise_lines()
    lines[50], lines[51] = lines[51], lines[50]
    track = read_igc(_write(tmp_path / "swapped.igc", lines))
    assert track.time_s[-1] == pytest.approx(199.0)  # not 24 h
    assert any("out-of-order" in w for w in track.warnings)
    assert np.all(np.abs(np.diff(track.north_m)) < 25.0)  # the order is right again


def test_backward_and_forward_time_glitches_drop_the_bad_fix(tmp_path):
    lines = _cruise_lines()
    lines[80] = "B0955" + lines[80][5:]  # 10:00:80 s -> 09:55: 5 minutes back, mid-day
    lines[120] = "B1200" + lines[120][5:]  # 2 h ahead, then back to normal
    track = read_igc(_write(tmp_path / "glitch.igc", lines))
    assert track.time_s[-1] == pytest.approx(199.0)
    assert any("2 fixes more than 10 s out of time order" in w for w in track.warnings)


def test_duplicate_time_stamp_drops_the_fix_not_the_file(tmp_path):
    lines = _cruise_lines()
    lines.insert(101, lines[100][:7] + lines[101][7:])  # the next position, with the same time
    track = read_igc(_write(tmp_path / "dup.igc", lines))
    assert track.time_s[-1] == pytest.approx(199.0) and len(track.time_s) == 200
    assert any("1 fixes repeating an earlier time stamp" in w for w in track.warnings)


def test_invalid_and_zero_fixes_do_not_corrupt_a_thermal(tmp_path):
    clean = find_thermals(read_igc(circling_log(tmp_path / "clean.igc")))[0]
    lines = (tmp_path / "clean.igc").read_text().splitlines()
    for k in range(40, 300, 37):
        lines[k] = lines[k][:7] + "0000000N00000000E" + lines[k][24:]  # (0, 0)
    for k in range(60, 300, 41):
        lines[k] = lines[k][:7] + lines[2][7:24] + "V" + lines[k][25:30] + "00000"  # no 3-D fix: a stale position
    track = read_igc(_write(tmp_path / "holes.igc", lines[2:]))
    (th,) = find_thermals(track)
    assert th.wind_mps == pytest.approx(clean.wind_mps, abs=0.05)
    assert th.bank_deg == pytest.approx(clean.bank_deg, rel=0.03)
    assert th.radius_m == pytest.approx(clean.radius_m, rel=0.03)
    assert th.resolved
    assert any("(0, 0) dropped" in w for w in track.warnings)
    assert any("flagged V" in w for w in track.warnings)


# -- issue 9: resampled to 1 Hz; sparse fixes give no bank or radius -------------------------
def test_tracks_are_resampled_and_sparse_logs_refuse_bank_and_radius(tmp_path, capsys):
    truth = steady_bank_deg()
    by_step = {}
    for step in (1.0, 2.0, 4.0):
        track = read_igc(circling_log(tmp_path / f"every{step:.0f}s.igc", step_s=step))
        assert np.allclose(np.diff(track.time_s), 1.0)  # the docstring's promise: 1 Hz
        (by_step[step],) = find_thermals(track)
    one, two, four = by_step[1.0], by_step[2.0], by_step[4.0]
    assert track.fix_interval_s == 4.0
    assert one.bank_deg == pytest.approx(truth, rel=0.05) and one.radius_m == pytest.approx(25.0, rel=0.05)
    assert two.bank_deg == pytest.approx(one.bank_deg, rel=0.03) and two.radius_m == pytest.approx(
        one.radius_m, rel=0.03
    )
    assert not four.resolved and math.isnan(four.bank_deg) and math.isnan(four.radius_m)
    assert four.climb_mps == pytest.approx(1.5, abs=0.05) and four.wind_mps == pytest.approx(math.hypot(2, 1), abs=0.1)
    assert main(["track", str(tmp_path / "every4s.igc"), "--out", str(tmp_path / "out")]) == 0
    out = capsys.readouterr().out
    assert "fixes every 4 s" in out and "not estimated" in out and "bank_deg" not in out


def test_errors_are_soaring_errors():
    assert issubclass(TrackError, SoaringError) and issubclass(TrackError, ValueError)


def test_any_min_duration_leaves_out_segments_too_short_to_analyse(tmp_path):
    """issue 23 item 12: `track --min-duration-s 0` raised an IndexError in np.gradient."""
    track = read_igc(circling_log(tmp_path / "c.igc"))
    for min_duration in (0.0, 1.0):
        thermals = find_thermals(track, min_duration_s=min_duration, flight=None)
        assert thermals and all(th.end_s - th.start_s >= 2.0 for th in thermals)


def test_two_logs_of_one_name_get_distinct_outputs(tmp_path, capsys):
    """issue 23 item 10: `track a/flight.igc b/flight.igc` wrote both to one file name."""
    from thermalsoar.training.cli.track import output_names

    for folder in ("a", "b"):
        (tmp_path / folder).mkdir()
        circling_log(tmp_path / folder / "flight.igc")
    files = [str(tmp_path / "a" / "flight.igc"), str(tmp_path / "b" / "flight.igc")]
    assert output_names(files) == ["a_flight", "b_flight"]
    assert output_names(["x/f.igc", "x/f.igc", "y/g.igc"]) == ["x_f", "x_f-2", "g"]
    out = tmp_path / "out"
    assert main(["track", *files, "--no-view", "--out", str(out)]) == 0
    capsys.readouterr()
    assert {p.name for p in out.glob("*.geojson")} == {"a_flight.geojson", "b_flight.geojson"}


def test_a_file_name_that_is_not_utf8_is_analysed(tmp_path):
    """issue 23 item 12: printing a non-UTF-8 IGC file name raised UnicodeEncodeError.
    A process of its own: its stdout is a real UTF-8 stream, as a user's terminal."""
    import os
    import subprocess
    import sys

    name = os.fsdecode(b"caf\xe9.igc")  # Latin-1 bytes: not UTF-8
    circling_log(tmp_path / name)
    done = subprocess.run(
        [
            sys.executable,
            "-m",
            "thermalsoar.training.cli",
            "track",
            str(tmp_path / name),
            "--no-view",
            "--out",
            str(tmp_path / "out"),
        ],
        capture_output=True,
        timeout=120,
        env={**os.environ, "PYTHONIOENCODING": "utf-8", "PYTHONWARNINGS": "ignore"},
    )
    assert done.returncode == 0, done.stderr.decode(errors="replace")
    assert b"caf_: " in done.stdout and (tmp_path / "out" / "caf_.geojson").is_file()

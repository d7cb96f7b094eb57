"""The bridge against the SITL vehicle's ArduPlane limits, as two processes on loopback:
it reads them at connect, plans within them (nothing it sends is beyond them, so the
vehicle has nothing to clip), warns once and counts; it reads the centidegree names of
older firmware, and warns when its time scale is not the vehicle's SIM_SPEEDUP."""

from __future__ import annotations

import math
from pathlib import Path

import numpy as np
import pytest

from thermalsoar.hil.ardupilot import quaternion_to_euler
from thermalsoar.hil.flightlog import decision_arrays, read_log
from thermalsoar.hil.mav import mavutil

from .conftest import bridge_csv, read_sitl

pytestmark = pytest.mark.slow
#: the float32 quaternion on the wire carries the angles to about 1e-7 rad
WIRE_RAD = 1e-5


def sent_targets(log_dir: Path) -> tuple[np.ndarray, np.ndarray]:
    """(roll, pitch) of every SET_ATTITUDE_TARGET the bridge sent, and (roll, pitch) of
    the newest ATTITUDE it had received before each, from its tlog."""
    tlog = mavutil.mavlink_connection(str(sorted(log_dir.glob("*.tlog"))[-1]))
    targets, attitude, now = [], [], (math.nan, math.nan)
    while (m := tlog.recv_match()) is not None:
        if m.get_type() == "ATTITUDE":
            now = (m.roll, m.pitch)
        elif m.get_type() == "SET_ATTITUDE_TARGET":
            targets.append(quaternion_to_euler(m.q)[:2])
            attitude.append(now)
    return np.array(targets), np.array(attitude)


def test_bridge_reads_the_limits_and_never_sends_beyond_them(sitl_and_bridge, tmp_path):
    """A vehicle with limits below what the circling controller (30 deg of bank, 12 deg of
    AoA) needs: every target is inside ArduPlane's limits at the attitude the bridge had
    measured, the vehicle clips none, the operator is told once and the clipped decisions
    are counted."""
    limits = ("--roll-limit-deg", "25", "--pitch-max-deg", "3", "--pitch-min-deg", "-20")
    flight = sitl_and_bridge(45, bridge_duration_s=30, sitl_args=limits, bridge_args=("--status-interval-s", "1"))
    out = flight.finish(90, 60)
    assert flight.bridge.returncode == 0, out
    assert (
        "vehicle limits ROLL_LIMIT_DEG 25, PTCH_LIM_MAX_DEG 3, PTCH_LIM_MIN_DEG -20 (read from the vehicle)" in out
    ), out
    assert out.count("the policy asks for more than the vehicle's limits") == 1, out
    assert "SIM_SPEEDUP" not in out and "not commanding" not in out, out  # matched time scale, quiet start
    # nothing sent beyond the limits in force at the attitude measured before it
    targets, attitude = sent_targets(tmp_path / "logs")
    assert len(targets) > 100
    roll_lim = math.radians(25.0) * np.cos(attitude[:, 1])
    pitch_min = math.radians(-20.0) * np.abs(np.cos(attitude[:, 0]))
    assert np.all(np.abs(targets[:, 0]) <= roll_lim + WIRE_RAD)
    assert np.all(targets[:, 1] <= math.radians(3.0) + WIRE_RAD)
    assert np.all(targets[:, 1] >= pitch_min - WIRE_RAD)
    # the policy asked for more, so the targets sit at the roll limit, less the margin
    d = decision_arrays(read_log(bridge_csv(tmp_path / "logs")))
    assert len(d["vehicle_time_s"]) >= 25
    steady = slice(3, None)  # the commands reach 30 deg of bank 15 deg a decision
    assert np.all(d["clipped"][steady] == 1) and np.all(d["wanted_roll_rad"][steady] > math.radians(25.0))
    np.testing.assert_allclose(d["roll_target_rad"][steady], d["roll_limit_rad"][steady], atol=1e-9)
    # and the AoA range still commandable at that bank and flight path is stated
    assert np.all(np.isfinite(d["alpha_max_rad"])) and np.all(d["alpha_min_rad"] < d["alpha_max_rad"])
    n_clipped = int(d["clipped"].sum())
    assert f"{n_clipped} decisions (" in out and "clipped to the vehicle's limits" in out, out
    # the vehicle had nothing left to clip
    veh = read_sitl(tmp_path / "sitl.csv")
    forced = (veh["roll_forced"] == 1) | (veh["pitch_forced"] == 1)
    assert forced.sum() > 100 and not veh["target_clipped"][forced].any()
    assert np.all(np.abs(veh["roll_rad"][forced]) <= math.radians(25.0) + 1e-3)
    # the operator's status line, once a second of wall time
    status = [line for line in out.splitlines() if line.startswith("bridge: t ") and "GUIDED commanding" in line]
    assert len(status) >= 3, out
    assert "| height " in status[-1] and "climb " in status[-1] and "clipped " in status[-1]


def test_older_firmware_limits_and_a_time_scale_mismatch(sitl_and_bridge, tmp_path):
    """A vehicle with LIM_ROLL_CD & co. (centidegrees) and SIM_SPEEDUP 4, a bridge told
    --time-scale 2: the limits are read by their old names and the mismatch is warned about."""
    flight = sitl_and_bridge(
        30,
        bridge_duration_s=8,
        speedup="4",
        time_scale="2",
        sitl_args=("--legacy-limit-params", "--roll-limit-deg", "35"),
    )
    out = flight.finish(60, 30, stop_sitl=True)
    assert flight.bridge.returncode == 0, out
    assert (
        "vehicle limits ROLL_LIMIT_DEG 35, PTCH_LIM_MAX_DEG 20, PTCH_LIM_MIN_DEG -25 (read from the vehicle "
        "(LIM_ROLL_CD, LIM_PITCH_MAX, LIM_PITCH_MIN))" in out
    ), out
    assert "the vehicle's SIM_SPEEDUP is 4 but the bridge's time scale is 2" in out, out
    assert "pass --time-scale 4" in out
    rows = read_log(bridge_csv(tmp_path / "logs"))
    assert [r["kind"] for r in rows if r["kind"] in ("limits", "time_scale")][:2] == ["limits", "time_scale"]

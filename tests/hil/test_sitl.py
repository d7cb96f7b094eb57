"""The SITL vehicle's MAVLink behaviour, stepped by hand (no real time involved)."""

from __future__ import annotations

import csv
import math
import subprocess
import sys
import time

import numpy as np
import pytest

from thermalsoar.envs import attitude as att
from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.envs.pointmass import PointMassPlant
from thermalsoar.envs.units import DEFAULT_ORIGIN, deg_to_rad
from thermalsoar.hil import ardupilot as ap
from thermalsoar.hil.autopilot import FULL_RUDDER_SIDESLIP_RAD
from thermalsoar.hil.mav import drain, mavlink, open_connection
from thermalsoar.hil.sitl import SitlOptions, SitlVehicle


@pytest.fixture
def rig(port, tmp_path):
    plant = PointMassPlant()
    vehicle = SitlVehicle(
        plant,
        Atmosphere(ThermalConfig(), 2.0),
        InitialCondition(north_m=-60.0),
        f"udpin:127.0.0.1:{port}",
        SitlOptions(log_path=tmp_path / "sitl.csv"),
    )
    gcs = open_connection(f"udpout:127.0.0.1:{port}", 255, 190)
    gcs.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
    vehicle.service(0.2)
    yield vehicle, gcs
    vehicle.close()
    gcs.close()


def collect(vehicle, gcs, frames=1, wait_s=0.05):
    """Service the vehicle, step it ``frames`` times and return what the GCS received."""
    out = []
    for _ in range(frames):
        vehicle.service(0.0)
        vehicle.step()
    vehicle.service(wait_s)
    deadline = time.monotonic() + wait_s
    while time.monotonic() < deadline:
        out += drain(gcs, 0.01)
    return out


def of_type(msgs, name):
    return [m for m in msgs if m.get_type() == name]


def command(vehicle, gcs, cmd, *params, target=1):
    p = list(params) + [0.0] * (7 - len(params))
    gcs.mav.command_long_send(target, 1, cmd, 0, *p)
    return collect(vehicle, gcs, frames=0, wait_s=0.1)


def ack_result(msgs, cmd):
    acks = [m for m in of_type(msgs, "COMMAND_ACK") if m.command == cmd]
    return acks[-1].result if acks else None


def test_heartbeat_and_ground_station_basics(rig):
    vehicle, gcs = rig
    msgs = collect(vehicle, gcs, frames=25)
    hb = of_type(msgs, "HEARTBEAT")[0]
    assert (hb.type, hb.autopilot, hb.custom_mode) == (
        mavlink.MAV_TYPE_FIXED_WING,
        mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA,
        ap.FBWA,
    )
    assert of_type(msgs, "GPS_RAW_INT")[0].fix_type == mavlink.GPS_FIX_TYPE_3D_FIX
    assert of_type(msgs, "SYS_STATUS")
    for name in ("ATTITUDE", "GLOBAL_POSITION_INT", "VFR_HUD", "WIND", "AOA_SSA"):
        assert of_type(msgs, name), name
    wind = of_type(msgs, "WIND")[-1]
    assert math.isclose(wind.direction, 180.0, abs_tol=1e-3) and math.isclose(wind.speed, 2.0, rel_tol=1e-6)
    home = of_type(command(vehicle, gcs, mavlink.MAV_CMD_GET_HOME_POSITION), "HOME_POSITION")
    assert home and home[0].latitude == round(DEFAULT_ORIGIN[0] * 1e7)
    msgs = command(vehicle, gcs, mavlink.MAV_CMD_REQUEST_MESSAGE, mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
    assert of_type(msgs, "AUTOPILOT_VERSION")
    assert ack_result(msgs, mavlink.MAV_CMD_REQUEST_MESSAGE) == mavlink.MAV_RESULT_ACCEPTED
    assert ack_result(command(vehicle, gcs, 31000), 31000) == mavlink.MAV_RESULT_UNSUPPORTED


def test_parameters(rig):
    vehicle, gcs = rig
    gcs.mav.param_request_list_send(1, 1)
    values = of_type(collect(vehicle, gcs, frames=0, wait_s=0.1), "PARAM_VALUE")
    assert len(values) == len(vehicle.params) and {v.param_count for v in values} == {len(values)}
    assert sorted(v.param_index for v in values) == list(range(len(values)))
    gcs.mav.param_set_send(1, 1, b"FBWA_AOA_DEG", 8.0, mavlink.MAV_PARAM_TYPE_REAL32)
    gcs.mav.param_set_send(1, 1, b"SIM_SPEEDUP", 50.0, mavlink.MAV_PARAM_TYPE_REAL32)  # read-only
    gcs.mav.param_request_read_send(1, 1, b"SYSID_THISMAV", -1)
    replies = {v.param_id: v.param_value for v in of_type(collect(vehicle, gcs, 0, 0.1), "PARAM_VALUE")}
    assert replies == {"FBWA_AOA_DEG": 8.0, "SIM_SPEEDUP": 1.0, "SYSID_THISMAV": 1.0}
    collect(vehicle, gcs, frames=1)
    assert math.isclose(vehicle.commands[1], deg_to_rad(8.0))


def test_modes_and_message_intervals(rig):
    vehicle, gcs = rig
    assert (
        ack_result(command(vehicle, gcs, mavlink.MAV_CMD_DO_SET_MODE, 1, ap.GUIDED), mavlink.MAV_CMD_DO_SET_MODE)
        == mavlink.MAV_RESULT_ACCEPTED
    )
    assert vehicle.mode == ap.GUIDED
    assert (
        ack_result(command(vehicle, gcs, mavlink.MAV_CMD_DO_SET_MODE, 1, 11), mavlink.MAV_CMD_DO_SET_MODE)
        == mavlink.MAV_RESULT_DENIED
    )
    gcs.mav.set_mode_send(1, 1, ap.CIRCLE)
    collect(vehicle, gcs, frames=0, wait_s=0.1)
    assert vehicle.mode == ap.CIRCLE
    command(vehicle, gcs, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_ATTITUDE, 500_000)
    gcs.mav.request_data_stream_send(1, 1, mavlink.MAV_DATA_STREAM_EXTRA3, 0, 0)  # stop WIND (ArduPlane's EXTRA3)
    collect(vehicle, gcs, frames=0, wait_s=0.1)
    msgs = collect(vehicle, gcs, frames=40)  # 2 s of simulated time
    assert len(of_type(msgs, "ATTITUDE")) in (4, 5)
    assert not of_type(msgs, "WIND")
    assert len(of_type(msgs, "VFR_HUD")) >= 19 and len(of_type(msgs, "AOA_SSA")) >= 19  # AOA_SSA is in EXTRA1
    gcs.mav.request_data_stream_send(1, 1, mavlink.MAV_DATA_STREAM_EXTRA1, 0, 0)
    collect(vehicle, gcs, frames=0, wait_s=0.1)
    msgs = collect(vehicle, gcs, frames=20)
    assert not of_type(msgs, "ATTITUDE") and not of_type(msgs, "AOA_SSA")


def send_target(gcs, roll, pitch, mask=ap.ROLL_PITCH_TYPE_MASK, target=1):
    gcs.mav.set_attitude_target_send(0, target, 1, mask, ap.euler_to_quaternion(roll, pitch, 0.3), 0, 0, 0, 0)


def test_attitude_target_only_in_guided_and_lapses_after_3_s(rig):
    vehicle, gcs = rig
    send_target(gcs, 0.5, 0.1)
    collect(vehicle, gcs, frames=2)
    assert vehicle.commands[0] == 0.0  # FBWA: ignored
    command(vehicle, gcs, mavlink.MAV_CMD_DO_SET_MODE, 1, ap.GUIDED)
    send_target(gcs, 0.5, 0.1)
    collect(vehicle, gcs, frames=20)
    # the Euler attitude is held (the point mass flies its commands at once, set on the
    # flight path of the frame before: a lag of one frame while the path still changes)
    roll, pitch, _ = vehicle.euler
    assert roll == pytest.approx(0.5, abs=2e-3) and pitch == pytest.approx(0.1, abs=2e-3)
    # by a wind-axis bank and an AoA that are not the Euler angles
    bank, alpha = vehicle.commands
    s = vehicle.state
    assert abs(bank - 0.5) > 1e-3 and abs(alpha - (0.1 - s.flight_path_rad)) > 1e-3
    assert alpha == pytest.approx(att.alpha_for_pitch(0.5, 0.1, s.flight_path_rad), abs=2e-3)
    collect(vehicle, gcs, frames=39)  # 2.95 s after the target
    assert vehicle.targets == pytest.approx((0.5, 0.1), rel=1e-6)
    collect(vehicle, gcs, frames=3)  # 3.05 s
    assert vehicle.commands == (0.0, deg_to_rad(6.0))  # wings level at the default AoA
    assert vehicle.targets[0] == 0.0 and math.isnan(vehicle.targets[1])
    # roll only (attitude ignored, pitch-rate bit ignored): the AoA stays the default
    send_target(gcs, -0.4, 0.3, mask=0x80 | 0x02 | 0x04 | 0x40)
    collect(vehicle, gcs, frames=2)
    assert vehicle.euler[0] == pytest.approx(-0.4, abs=3e-3) and vehicle.commands[1] == deg_to_rad(6.0)


def test_forced_yaw_is_a_rudder_command(rig):
    """ArduPlane reads a forced yaw as rudder (yaw in centidegrees, +-45 deg = full)."""
    vehicle, gcs = rig
    command(vehicle, gcs, mavlink.MAV_CMD_DO_SET_MODE, 1, ap.GUIDED)
    gcs.mav.set_attitude_target_send(0, 1, 1, 0x44, ap.euler_to_quaternion(0.0, 0.05, math.radians(22.5)), 0, 0, 0, 0)
    collect(vehicle, gcs, frames=2)
    assert vehicle.state.beta_rad == pytest.approx(-0.5 * FULL_RUDDER_SIDESLIP_RAD)  # half right rudder
    send_target(gcs, 0.0, 0.05)  # the bridge's mask leaves yaw alone: coordinated again
    collect(vehicle, gcs, frames=62)
    assert vehicle.state.beta_rad == 0.0


def test_foreign_and_malformed_packets_change_nothing(rig, port):
    vehicle, gcs = rig
    command(vehicle, gcs, mavlink.MAV_CMD_DO_SET_MODE, 1, ap.GUIDED)
    send_target(gcs, 0.5, 0.1)
    collect(vehicle, gcs, frames=1)
    before = vehicle.targets
    send_target(gcs, -0.7, 0.0, target=7)  # addressed to another vehicle
    command(vehicle, gcs, mavlink.MAV_CMD_DO_SET_MODE, 1, ap.FBWA, target=7)
    assert vehicle.foreign == 2
    rng = np.random.default_rng(1)
    for _ in range(20):
        gcs.write(bytes(rng.integers(0, 256, size=int(rng.integers(1, 300)), dtype=np.uint8)))
    good = gcs.mav.set_attitude_target_encode(0, 1, 1, 0x44, ap.euler_to_quaternion(-0.7, 0.0, 0.0), 0, 0, 0, 0)
    frame = bytearray(good.pack(gcs.mav))
    frame[-1] ^= 0xFF  # bad checksum
    gcs.write(bytes(frame))
    collect(vehicle, gcs, frames=1)
    collect(vehicle, gcs, frames=1)
    assert vehicle.mode == ap.GUIDED
    assert vehicle.targets == pytest.approx(before)
    assert (vehicle.forced_roll[0], vehicle.forced_pitch[0]) == pytest.approx((0.5, 0.1), abs=1e-6)


def test_protocol_gaps_a_ground_station_trips_over(rig):
    vehicle, gcs = rig
    # a NaN interval is refused and the stream goes on
    msgs = command(vehicle, gcs, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, mavlink.MAVLINK_MSG_ID_ATTITUDE, math.nan)
    assert ack_result(msgs, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL) == mavlink.MAV_RESULT_DENIED
    assert len(of_type(collect(vehicle, gcs, frames=20), "ATTITUDE")) >= 9  # 10 Hz for 1 s
    # a command whose handler fails is still answered
    assert (
        ack_result(command(vehicle, gcs, mavlink.MAV_CMD_DO_SET_MODE, 1, math.nan), mavlink.MAV_CMD_DO_SET_MODE)
        == mavlink.MAV_RESULT_FAILED
    )
    # EXTENDED_SYS_STATE, and a fence that is neither there nor breached
    msgs = collect(vehicle, gcs, frames=21)
    ext = of_type(msgs, "EXTENDED_SYS_STATE")[-1]
    assert (ext.landed_state, ext.vtol_state) == (mavlink.MAV_LANDED_STATE_IN_AIR, mavlink.MAV_VTOL_STATE_FW)
    status = of_type(msgs, "SYS_STATUS")[-1]
    fence = mavlink.MAV_SYS_STATUS_GEOFENCE
    assert not status.onboard_control_sensors_present & fence and not status.onboard_control_sensors_enabled & fence
    assert status.onboard_control_sensors_health & fence
    # arming: accepted when armed; a disarm in flight fails unless forced
    arm = mavlink.MAV_CMD_COMPONENT_ARM_DISARM
    assert ack_result(command(vehicle, gcs, arm, 1), arm) == mavlink.MAV_RESULT_ACCEPTED
    assert ack_result(command(vehicle, gcs, arm, 0), arm) == mavlink.MAV_RESULT_FAILED
    assert of_type(collect(vehicle, gcs, frames=21), "HEARTBEAT")[-1].base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED
    msgs = command(vehicle, gcs, arm, 0, 21196)
    assert ack_result(msgs, arm) == mavlink.MAV_RESULT_ACCEPTED
    assert not of_type(msgs, "HEARTBEAT")[-1].base_mode & mavlink.MAV_MODE_FLAG_SAFETY_ARMED


def ftp_request(gcs, seq, opcode):
    payload = seq.to_bytes(2, "little") + bytes([0, opcode, 0, 0, 0, 0]) + bytes(4)
    gcs.mav.file_transfer_protocol_send(0, 1, 1, list(payload.ljust(251, b"\0")))


def test_ftp_gets_a_nak_at_once(rig):
    vehicle, gcs = rig
    ftp_request(gcs, 7, mavlink.MAV_FTP_OPCODE_OPENFILERO)  # MAVProxy's @PARAM/param.pck
    ftp_request(gcs, 8, 99)
    ftp_request(gcs, 9, mavlink.MAV_FTP_OPCODE_RESETSESSION)
    replies = [bytes(m.payload) for m in of_type(collect(vehicle, gcs, frames=0, wait_s=0.1), "FILE_TRANSFER_PROTOCOL")]
    by_seq = {int.from_bytes(r[0:2], "little"): r for r in replies}
    assert sorted(by_seq) == [8, 9, 10]  # the request's seq + 1
    nak, err = mavlink.MAV_FTP_OPCODE_NAK, 12  # data starts after the 12-byte header
    assert (by_seq[8][3], by_seq[8][5], by_seq[8][err]) == (
        nak,
        mavlink.MAV_FTP_OPCODE_OPENFILERO,
        mavlink.MAV_FTP_ERR_FILENOTFOUND,
    )
    assert (by_seq[9][3], by_seq[9][err]) == (nak, mavlink.MAV_FTP_ERR_UNKNOWNCOMMAND)
    assert by_seq[10][3] == mavlink.MAV_FTP_OPCODE_ACK


def test_refused_parameter_sets_are_answered(rig):
    vehicle, gcs = rig
    gcs.mav.param_set_send(1, 1, b"SIM_SPEEDUP", 50.0, mavlink.MAV_PARAM_TYPE_REAL32)  # read-only
    gcs.mav.param_set_send(1, 1, b"FBWA_AOA_DEG", 45.0, mavlink.MAV_PARAM_TYPE_REAL32)  # out of range
    gcs.mav.param_set_send(1, 1, b"NO_SUCH_PARAM", 1.0, mavlink.MAV_PARAM_TYPE_REAL32)
    msgs = collect(vehicle, gcs, frames=0, wait_s=0.1)
    values = {v.param_id: v.param_value for v in of_type(msgs, "PARAM_VALUE")}
    assert values == {"SIM_SPEEDUP": 1.0, "FBWA_AOA_DEG": 6.0}  # unchanged, as ArduPilot answers
    errors = {e.param_id: e.error for e in of_type(msgs, "PARAM_ERROR")}
    assert errors == {
        "SIM_SPEEDUP": mavlink.MAV_PARAM_ERROR_READ_ONLY,
        "FBWA_AOA_DEG": mavlink.MAV_PARAM_ERROR_VALUE_OUT_OF_RANGE,
        "NO_SUCH_PARAM": mavlink.MAV_PARAM_ERROR_DOES_NOT_EXIST,
    }
    gcs.mav.param_request_read_send(1, 1, b"NO_SUCH_PARAM", -1)  # a read: no PARAM_VALUE, an error at once
    msgs = collect(vehicle, gcs, frames=0, wait_s=0.1)
    assert not of_type(msgs, "PARAM_VALUE")
    assert [e.error for e in of_type(msgs, "PARAM_ERROR")] == [mavlink.MAV_PARAM_ERROR_DOES_NOT_EXIST]


def test_a_bad_listen_url_is_a_clean_error():
    out = subprocess.run(
        [sys.executable, "-m", "thermalsoar.hil.sitl_cli", "--plant", "pointmass", "--listen", "bogus://x"],
        capture_output=True,
        text=True,
        timeout=60,
    )
    assert out.returncode == 2 and "Traceback" not in out.stderr
    assert out.stderr.strip().splitlines()[-1].startswith("thermalsoar sitl: error: connection must look like")


def step_and_check_clip(vehicle, gcs, roll_target, pitch_target, limits_deg, frames=30):
    """Step with the target held; each frame the held target must be ArduPlane's
    constrain of it at the attitude flown at that frame's start. Returns the last euler."""
    roll_lim, pitch_max, pitch_min = (math.radians(x) for x in limits_deg)
    clipped = []
    for frame in range(frames):
        if frame % 20 == 0:  # 1 s apart: the axes lapse 3 s after the last target
            send_target(gcs, roll_target, pitch_target)
            vehicle.service(0.05)
        roll_now, pitch_now, _ = vehicle.euler
        vehicle.service(0.0)
        vehicle.step()
        lim = roll_lim * math.cos(pitch_now)
        pmin = pitch_min * abs(math.cos(roll_now))
        asked_roll, asked_pitch = vehicle.asked  # as received: the quaternion is float32 on the wire
        assert (asked_roll, asked_pitch) == pytest.approx((roll_target, pitch_target), abs=1e-6)
        expected = (min(max(asked_roll, -lim), lim), min(max(asked_pitch, pmin), pitch_max))
        assert vehicle.targets == pytest.approx(expected, abs=1e-12)
        clipped.append(vehicle.target_clipped)
    return clipped


def test_guided_targets_are_clipped_to_arduplanes_default_limits(rig):
    vehicle, gcs = rig
    command(vehicle, gcs, mavlink.MAV_CMD_DO_SET_MODE, 1, ap.GUIDED)
    clipped = step_and_check_clip(vehicle, gcs, math.radians(60.0), math.radians(8.0), (45.0, 20.0, -25.0), frames=80)
    assert all(clipped)
    roll, pitch, _ = vehicle.euler  # flown at the roll limit: 45 deg x cos(8 deg)
    assert roll == pytest.approx(math.radians(45.0) * math.cos(math.radians(8.0)), abs=5e-3)
    assert all(step_and_check_clip(vehicle, gcs, math.radians(30.0), math.radians(30.0), (45.0, 20.0, -25.0))[1:])
    # pitch down beyond the minimum, banked: -25 deg x |cos(roll)|
    clipped = step_and_check_clip(vehicle, gcs, math.radians(40.0), math.radians(-40.0), (45.0, 20.0, -25.0))
    assert all(clipped[5:])
    assert vehicle.euler[1] == pytest.approx(math.radians(-25.0) * math.cos(vehicle.euler[0]), abs=1e-2)
    # inside the limits nothing changes, and the state log says so
    assert not any(step_and_check_clip(vehicle, gcs, math.radians(20.0), math.radians(5.0), (45.0, 20.0, -25.0)))
    vehicle.close()
    with open(vehicle.options.log_path, newline="") as f:
        rows = list(csv.DictReader(f))
    assert {r["target_clipped"] for r in rows[-5:]} == {"0"} and "1" in {r["target_clipped"] for r in rows}
    assert float(rows[-1]["roll_asked_rad"]) == pytest.approx(math.radians(20.0), abs=1e-6)


def test_limit_parameters_are_reported_set_and_applied(rig):
    vehicle, gcs = rig
    gcs.mav.param_request_list_send(1, 1)
    values = {v.param_id: v.param_value for v in of_type(collect(vehicle, gcs, frames=0, wait_s=0.1), "PARAM_VALUE")}
    assert (values["ROLL_LIMIT_DEG"], values["PTCH_LIM_MAX_DEG"], values["PTCH_LIM_MIN_DEG"]) == (45.0, 20.0, -25.0)
    assert "LIM_ROLL_CD" not in values
    for name, value in (
        (b"ROLL_LIMIT_DEG", 60.0),
        (b"PTCH_LIM_MAX_DEG", 35.0),
        (b"PTCH_LIM_MIN_DEG", -10.0),
        (b"ROLL_LIMIT_DEG", 95.0),
        (b"PTCH_LIM_MIN_DEG", 5.0),
    ):  # the last two out of range
        gcs.mav.param_set_send(1, 1, name, value, mavlink.MAV_PARAM_TYPE_REAL32)
    msgs = collect(vehicle, gcs, frames=0, wait_s=0.1)
    assert [v.param_value for v in of_type(msgs, "PARAM_VALUE")] == [60.0, 35.0, -10.0, 60.0, -10.0]
    assert [e.error for e in of_type(msgs, "PARAM_ERROR")] == [mavlink.MAV_PARAM_ERROR_VALUE_OUT_OF_RANGE] * 2
    gcs.mav.param_request_read_send(1, 1, b"PTCH_LIM_MAX_DEG", -1)
    assert [v.param_value for v in of_type(collect(vehicle, gcs, 0, 0.1), "PARAM_VALUE")] == [35.0]
    command(vehicle, gcs, mavlink.MAV_CMD_DO_SET_MODE, 1, ap.GUIDED)
    limits = (60.0, 35.0, -10.0)
    assert not any(step_and_check_clip(vehicle, gcs, math.radians(50.0), math.radians(5.0), limits, frames=80))
    assert vehicle.euler[0] == pytest.approx(math.radians(50.0), abs=5e-3)  # beyond the stock 45 deg
    assert all(step_and_check_clip(vehicle, gcs, math.radians(20.0), math.radians(40.0), limits))
    assert all(step_and_check_clip(vehicle, gcs, math.radians(70.0), math.radians(-20.0), limits)[5:])


def test_a_vehicle_of_older_firmware_has_the_centidegree_names(port, tmp_path):
    vehicle = SitlVehicle(
        PointMassPlant(),
        Atmosphere(ThermalConfig(), 0.0),
        InitialCondition(),
        f"udpin:127.0.0.1:{port}",
        SitlOptions(legacy_limit_params=True, roll_limit_deg=35.0),
    )
    gcs = open_connection(f"udpout:127.0.0.1:{port}", 255, 190)
    try:
        gcs.mav.heartbeat_send(mavlink.MAV_TYPE_GCS, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, 0)
        vehicle.service(0.2)
        gcs.mav.param_request_list_send(1, 1)
        values = {v.param_id: v.param_value for v in of_type(collect(vehicle, gcs, 0, 0.1), "PARAM_VALUE")}
        assert (values["LIM_ROLL_CD"], values["LIM_PITCH_MAX"], values["LIM_PITCH_MIN"]) == (3500.0, 2000.0, -2500.0)
        assert "ROLL_LIMIT_DEG" not in values
        gcs.mav.param_set_send(1, 1, b"LIM_ROLL_CD", 2500.0, mavlink.MAV_PARAM_TYPE_REAL32)
        collect(vehicle, gcs, 0, 0.1)
        command(vehicle, gcs, mavlink.MAV_CMD_DO_SET_MODE, 1, ap.GUIDED)
        assert all(step_and_check_clip(vehicle, gcs, math.radians(40.0), math.radians(3.0), (25.0, 20.0, -25.0)))
    finally:
        vehicle.close()
        gcs.close()


def test_limit_options_are_checked_by_name():
    with pytest.raises(ConfigError, match="pitch_min_deg"):
        SitlOptions(pitch_min_deg=10.0)

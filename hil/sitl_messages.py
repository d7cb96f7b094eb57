"""What the SITL vehicle sends: its telemetry streams, when, their encoding, FTP answers.

The streams and their REQUEST_DATA_STREAM groups follow ArduPlane (AOA_SSA rides with
ATTITUDE in EXTRA1, WIND in EXTRA3). Angles follow ArduPilot's conventions: ATTITUDE
is the Euler attitude with yaw the heading of the body x axis, VFR_HUD.heading and
GLOBAL_POSITION_INT.hdg are that yaw, GPS_RAW_INT.cog the course over the ground; WIND
is where the wind blows from and carries no vertical wind (ArduPilot estimates none).
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING, Any

from thermalsoar.envs import attitude as att
from thermalsoar.envs.units import (
    deg_to_degE7,
    m_to_cm,
    m_to_mm,
    ne_to_latlon,
    rad_to_cdeg,
    rad_to_deg,
    s_to_us,
    wrap_pi,
)
from thermalsoar.hil import ardupilot as ap
from thermalsoar.hil.mav import mavlink

if TYPE_CHECKING:
    from thermalsoar.hil.sitl import SitlVehicle

#: messages the vehicle can stream, with their default rates (Hz of simulated time)
STREAMS = (
    "ATTITUDE",
    "GLOBAL_POSITION_INT",
    "VFR_HUD",
    "WIND",
    "AOA_SSA",
    "SYS_STATUS",
    "GPS_RAW_INT",
    "EXTENDED_SYS_STATE",
)
STATUS_STREAMS = ("SYS_STATUS", "GPS_RAW_INT", "EXTENDED_SYS_STATE")  # at status_hz
#: REQUEST_DATA_STREAM groups as ArduPlane forms them (AOA_SSA rides with ATTITUDE)
DATA_STREAM_GROUPS = {
    mavlink.MAV_DATA_STREAM_EXTENDED_STATUS: ("SYS_STATUS", "GPS_RAW_INT", "EXTENDED_SYS_STATE"),
    mavlink.MAV_DATA_STREAM_POSITION: ("GLOBAL_POSITION_INT",),
    mavlink.MAV_DATA_STREAM_EXTRA1: ("ATTITUDE", "AOA_SSA"),
    mavlink.MAV_DATA_STREAM_EXTRA2: ("VFR_HUD",),
    mavlink.MAV_DATA_STREAM_EXTRA3: ("WIND",),
}
FLIGHT_SW_VERSION = (4 << 24) | (5 << 16) | (0 << 8) | 255  # "4.5.0 official", as ArduPilot encodes it
SENSORS = (
    mavlink.MAV_SYS_STATUS_SENSOR_3D_GYRO
    | mavlink.MAV_SYS_STATUS_SENSOR_3D_ACCEL
    | mavlink.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE
    | mavlink.MAV_SYS_STATUS_SENSOR_DIFFERENTIAL_PRESSURE
    | mavlink.MAV_SYS_STATUS_SENSOR_GPS
    | mavlink.MAV_SYS_STATUS_AHRS
)
#: no fence: not present, not enabled, and healthy (ArduPilot sets the health bit
#: unless the fence has failed; a ground station reads a clear health bit as a breach)
SENSORS_HEALTH = SENSORS | mavlink.MAV_SYS_STATUS_GEOFENCE
FTP_SESSION_OPCODES = (mavlink.MAV_FTP_OPCODE_TERMINATESESSION, mavlink.MAV_FTP_OPCODE_RESETSESSION)
FTP_FILE_OPCODES = (
    mavlink.MAV_FTP_OPCODE_LISTDIRECTORY,
    mavlink.MAV_FTP_OPCODE_OPENFILERO,
    mavlink.MAV_FTP_OPCODE_READFILE,
    mavlink.MAV_FTP_OPCODE_BURSTREADFILE,
    mavlink.MAV_FTP_OPCODE_CALCFILECRC,
    mavlink.MAV_FTP_OPCODE_REMOVEFILE,
    mavlink.MAV_FTP_OPCODE_REMOVEDIRECTORY,
    mavlink.MAV_FTP_OPCODE_OPENFILEWO,
    mavlink.MAV_FTP_OPCODE_TRUNCATEFILE,
    mavlink.MAV_FTP_OPCODE_RENAME,
)


class StreamSchedule:
    """When each stream is due, in simulated time, and how requests change its rate.

    SET_MESSAGE_INTERVAL sets one message (interval < 0: off, 0: default rate);
    REQUEST_DATA_STREAM a group (or all) on or off at a rate. A change restarts the
    message's phase at once; otherwise the phase is kept, without a burst after a change.
    """

    def __init__(self, telemetry_hz: float, status_hz: float, t0_s: float) -> None:
        self.intervals: dict[str, float | None] = {
            n: 1.0 / (status_hz if n in STATUS_STREAMS else telemetry_hz) for n in STREAMS
        }
        self._defaults = dict(self.intervals)
        self._next_due: dict[str, float] = dict.fromkeys(STREAMS, t0_s)

    def set_interval(self, msg_id: float, interval_us: float, now_s: float) -> bool:
        """MAV_CMD_SET_MESSAGE_INTERVAL; False (DENIED) for a non-finite or unknown one."""
        if not (math.isfinite(msg_id) and math.isfinite(interval_us)):
            return False
        name = message_name(int(msg_id))
        if name not in STREAMS:
            return False
        if interval_us < 0:
            self.intervals[name] = None
        elif interval_us == 0:
            self.intervals[name] = self._defaults[name]
        else:
            self.intervals[name] = max(interval_us * 1e-6, 0.001)
        self._next_due[name] = now_s
        return True

    def data_stream(self, stream_id: int, rate_hz: float, start: bool, now_s: float) -> None:
        """REQUEST_DATA_STREAM for one of ArduPlane's groups or MAV_DATA_STREAM_ALL."""
        if stream_id == mavlink.MAV_DATA_STREAM_ALL:
            groups = list(DATA_STREAM_GROUPS.values())
        else:
            groups = [DATA_STREAM_GROUPS[stream_id]] if stream_id in DATA_STREAM_GROUPS else []
        for names in groups:
            for name in names:
                self.intervals[name] = (1.0 / rate_hz) if start and rate_hz > 0 else None
                self._next_due[name] = now_s

    def due(self, now_s: float) -> list[str]:
        """The messages to send now (their next time is set)."""
        out = []
        for name, interval in self.intervals.items():
            if interval is not None and now_s + 1e-9 >= self._next_due[name]:
                # keep the phase, but never queue a burst after a rate change
                self._next_due[name] = max(self._next_due[name] + interval, now_s + 0.5 * interval)
                out.append(name)
        return out


def ftp_reply(request: bytes) -> list[int] | None:
    """The answer of a MAVLink FTP server with no files to one request payload.

    NAK FileNotFound for file and directory requests, NAK UnknownCommand for anything
    else, ACK for session resets; None for a too short payload or an ACK/NAK. The header
    is seq (u16), session, opcode, size, req_opcode, burst_complete, padding, offset
    (u32); the reply's seq is the request's plus one.
    """
    if len(request) < 12:
        return None
    seq, session, opcode = int.from_bytes(request[0:2], "little"), request[2], request[3]
    if opcode in (mavlink.MAV_FTP_OPCODE_ACK, mavlink.MAV_FTP_OPCODE_NAK):
        return None
    if opcode in FTP_SESSION_OPCODES:
        reply_opcode, data = mavlink.MAV_FTP_OPCODE_ACK, b""
    else:
        error = mavlink.MAV_FTP_ERR_FILENOTFOUND if opcode in FTP_FILE_OPCODES else mavlink.MAV_FTP_ERR_UNKNOWNCOMMAND
        reply_opcode, data = mavlink.MAV_FTP_OPCODE_NAK, bytes([error])
    header = ((seq + 1) & 0xFFFF).to_bytes(2, "little") + bytes([session, reply_opcode, len(data), opcode, 0, 0])
    return list((header + (0).to_bytes(4, "little") + data).ljust(251, b"\0"))


def encode(vehicle: SitlVehicle, name: str) -> Any:
    """The message ``name`` from the vehicle's current state (KeyError if unknown)."""
    s, mav, opt = vehicle.state, vehicle.mav, vehicle.options
    lat, lon = ne_to_latlon(s.north_m, s.east_m, opt.origin[0], opt.origin[1])
    alt_amsl = opt.origin[2] + s.height_m
    ground_course = s.ground_course_rad
    roll, pitch, yaw = vehicle.euler
    yaw_360 = yaw % (2.0 * math.pi)
    if name == "ATTITUDE":
        (r0, p0, y0), dt = vehicle.prev_euler, max(s.time_s - vehicle.prev_state.time_s, 1e-6)
        rates = att.body_rates(roll, pitch, wrap_pi(roll - r0) / dt, (pitch - p0) / dt, wrap_pi(yaw - y0) / dt)
        return mav.attitude_encode(vehicle.boot_ms(), roll, pitch, yaw, *rates)
    if name == "GLOBAL_POSITION_INT":
        return mav.global_position_int_encode(
            vehicle.boot_ms(),
            deg_to_degE7(lat),
            deg_to_degE7(lon),
            m_to_mm(alt_amsl),
            m_to_mm(s.height_m),
            m_to_cm(s.vel_north_mps),
            m_to_cm(s.vel_east_mps),
            m_to_cm(-s.climb_mps),
            rad_to_cdeg(yaw_360) % 36000,  # ArduPilot's hdg is the yaw
        )
    if name == "VFR_HUD":
        return mav.vfr_hud_encode(
            s.airspeed_mps,
            s.ground_speed_mps,
            int(rad_to_deg(yaw_360)) % 360,
            0,
            alt_amsl,
            s.climb_mps,
        )
    if name == "WIND":  # ArduPilot estimates no vertical wind; neither do we report one
        speed = math.hypot(s.wind_north_mps, s.wind_east_mps)
        return mav.wind_encode(ap.wind_from_direction_deg(s.wind_north_mps, s.wind_east_mps), speed, 0.0)
    if name == "AOA_SSA":
        alpha, beta = vehicle.attitude.aero_angles(s)
        return mav.aoa_ssa_encode(s_to_us(vehicle.sim_time_s), rad_to_deg(alpha), rad_to_deg(beta))
    if name == "SYS_STATUS":
        return mav.sys_status_encode(SENSORS, SENSORS, SENSORS_HEALTH, 0, 12600, -1, -1, 0, 0, 0, 0, 0, 0)
    if name == "EXTENDED_SYS_STATE":
        landed = mavlink.MAV_LANDED_STATE_ON_GROUND if vehicle.ground_contact else mavlink.MAV_LANDED_STATE_IN_AIR
        return mav.extended_sys_state_encode(mavlink.MAV_VTOL_STATE_FW, landed)
    if name == "GPS_RAW_INT":
        return mav.gps_raw_int_encode(
            s_to_us(vehicle.sim_time_s),
            mavlink.GPS_FIX_TYPE_3D_FIX,
            deg_to_degE7(lat),
            deg_to_degE7(lon),
            m_to_mm(alt_amsl),
            100,
            150,
            m_to_cm(s.ground_speed_mps),
            rad_to_cdeg(ground_course) % 36000,
            12,
        )
    if name == "HOME_POSITION":
        return mav.home_position_encode(
            deg_to_degE7(opt.origin[0]),
            deg_to_degE7(opt.origin[1]),
            m_to_mm(opt.origin[2]),
            0.0,
            0.0,
            0.0,
            [1.0, 0.0, 0.0, 0.0],
            0.0,
            0.0,
            0.0,
            s_to_us(vehicle.sim_time_s),
        )
    if name == "AUTOPILOT_VERSION":
        caps = (
            mavlink.MAV_PROTOCOL_CAPABILITY_MAVLINK2
            | mavlink.MAV_PROTOCOL_CAPABILITY_SET_ATTITUDE_TARGET
            | mavlink.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT
            | mavlink.MAV_PROTOCOL_CAPABILITY_COMMAND_INT
        )
        return mav.autopilot_version_encode(caps, FLIGHT_SW_VERSION, 0, 0, 0, [0] * 8, [0] * 8, [0] * 8, 0, 0, 0)
    raise KeyError(name)


def message_name(msg_id: int) -> str:
    """The message name of a MAVLink message id ("" if the dialect has none)."""
    cls = mavlink.mavlink_map.get(msg_id)
    return cls.msgname if cls is not None else ""

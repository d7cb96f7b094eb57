"""A Plant flown as a MAVLink vehicle: the project's own ArduPlane-like SITL.

Any :class:`~thermalsoar.envs.plant.Plant` (point mass today, JSBSim when it lands)
in the drifting thermal is advanced in fixed frames of simulated time, at real time
or a chosen speed-up, and speaks enough ArduPlane MAVLink for the bridge and a ground
station: HEARTBEAT as a fixed-wing ArduPilot vehicle with ArduPlane's mode numbers,
telemetry at rates in *simulated* time (changeable by SET_MESSAGE_INTERVAL or
REQUEST_DATA_STREAM), mode changes with COMMAND_ACK, parameters, home position and
autopilot version on request.

SET_ATTITUDE_TARGET is honoured only in GUIDED and read as ArduPlane reads it (see
:func:`~thermalsoar.hil.ardupilot.attitude_target_axes`); each axis lapses 3 s after
its last message. The roll target becomes the bank command; the pitch target is held
as a pitch attitude and flown as AoA = pitch - gamma with gamma = asin(climb/airspeed)
from the reported climb and airspeed, the exact inverse of the bridge. Without a
forced axis (and in FBWA or MANUAL, which have no sticks here) the vehicle flies wings
level at ``FBWA_AOA_DEG``; CIRCLE banks at a fixed angle.
"""

from __future__ import annotations

import csv
import dataclasses
import logging
import math
import time
from dataclasses import dataclass
from pathlib import Path
from typing import Any

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.errors import PlantDivergedError
from thermalsoar.envs.plant import InitialCondition, Plant, PlantState
from thermalsoar.envs.units import (
    deg_to_degE7,
    deg_to_rad,
    m_to_cm,
    m_to_mm,
    ne_to_latlon,
    rad_to_cdeg,
    rad_to_deg,
    s_to_ms,
    s_to_us,
    wrap_pi,
)
from thermalsoar.hil import ardupilot as ap
from thermalsoar.hil.mav import drain, mavlink, open_connection
from thermalsoar.hil.params import Param, ParamTable

log = logging.getLogger(__name__)

#: messages the vehicle can stream, with their default rates (Hz of simulated time)
STREAMS = ("ATTITUDE", "GLOBAL_POSITION_INT", "VFR_HUD", "WIND", "AOA_SSA", "SYS_STATUS", "GPS_RAW_INT")
_DATA_STREAM_GROUPS = {
    mavlink.MAV_DATA_STREAM_EXTENDED_STATUS: ("SYS_STATUS", "GPS_RAW_INT"),
    mavlink.MAV_DATA_STREAM_POSITION: ("GLOBAL_POSITION_INT",),
    mavlink.MAV_DATA_STREAM_EXTRA1: ("ATTITUDE",),
    mavlink.MAV_DATA_STREAM_EXTRA2: ("VFR_HUD",),
    mavlink.MAV_DATA_STREAM_EXTRA3: ("WIND", "AOA_SSA"),
}
_SUPPORTED_MODES = (ap.MANUAL, ap.CIRCLE, ap.FBWA, ap.GUIDED)
_FLIGHT_SW_VERSION = (4 << 24) | (5 << 16) | (0 << 8) | 255  # "4.5.0 official", as ArduPilot encodes it
_SENSORS = (
    mavlink.MAV_SYS_STATUS_SENSOR_3D_GYRO | mavlink.MAV_SYS_STATUS_SENSOR_3D_ACCEL
    | mavlink.MAV_SYS_STATUS_SENSOR_ABSOLUTE_PRESSURE | mavlink.MAV_SYS_STATUS_SENSOR_DIFFERENTIAL_PRESSURE
    | mavlink.MAV_SYS_STATUS_SENSOR_GPS | mavlink.MAV_SYS_STATUS_AHRS
)
_LOG_FIELDS = (
    "time_s", "mode", "north_m", "east_m", "height_m", "airspeed_mps", "climb_mps", "bank_rad", "alpha_rad",
    "heading_rad", "pitch_rad", "gamma_rad", "wind_north_mps", "wind_east_mps", "updraft_mps", "distance_m",
    "roll_forced", "pitch_forced", "cmd_bank_rad", "cmd_alpha_rad", "targets_rx", "last_target_rx_s",
)


@dataclass
class SitlOptions:
    """How the vehicle presents itself and how fast it runs."""

    sysid: int = 1
    compid: int = 1
    speedup: float = 1.0
    frame_s: float = 0.05
    telemetry_hz: float = 10.0  # ATTITUDE, GLOBAL_POSITION_INT, VFR_HUD, WIND, AOA_SSA
    status_hz: float = 1.0  # SYS_STATUS, GPS_RAW_INT
    origin: tuple[float, float, float] = (-35.363261, 149.165230, 584.0)  # lat, lon deg, alt AMSL m
    initial_mode: int = ap.FBWA
    fallback_alpha_deg: float = 6.0
    circle_bank_deg: float = 25.0
    alpha_limit_deg: float = 30.0
    bank_limit_deg: float = 60.0
    duration_s: float | None = None  # simulated seconds; None = until stopped
    log_path: str | Path | None = None
    log_hz: float = 10.0
    gcs_sysid: int | None = None  # accept commands only from this system id
    wait_for_gcs: bool = False  # hold the sim clock until the first message from a peer

    def __post_init__(self) -> None:
        if not (0.01 <= self.speedup <= 1000.0):
            raise ValueError(f"speedup must be in [0.01, 1000], got {self.speedup}")
        if not (0.001 <= self.frame_s <= 0.2):
            raise ValueError(f"frame_s must be in [0.001, 0.2] s, got {self.frame_s}")
        if self.initial_mode not in _SUPPORTED_MODES:
            raise ValueError(f"initial mode must be one of {[ap.mode_name(m) for m in _SUPPORTED_MODES]}")
        for name in ("telemetry_hz", "status_hz", "log_hz"):
            if not (0.0 < getattr(self, name) <= 1000.0):
                raise ValueError(f"{name} must be in (0, 1000], got {getattr(self, name)}")


class SitlVehicle:
    """The vehicle: a plant, its atmosphere, a MAVLink endpoint and an ArduPlane-ish mode logic."""

    def __init__(
        self,
        plant: Plant,
        atmosphere: Atmosphere,
        initial: InitialCondition,
        listen: str,
        options: SitlOptions | None = None,
    ) -> None:
        self.plant = plant
        self.atmosphere = atmosphere
        self.options = opt = options or SitlOptions()
        self.conn = open_connection(listen, opt.sysid, opt.compid)
        self.mav = self.conn.mav
        self.state: PlantState = plant.reset(initial, atmosphere)
        self.t0 = self.state.time_s
        self.mode = opt.initial_mode
        self.params = ParamTable([
            Param("SYSID_THISMAV", float(opt.sysid)),
            Param("SIM_SPEEDUP", float(opt.speedup)),
            Param("SIM_WIND_SPD", float(atmosphere.mean_wind_mps)),
            Param("SIM_WIND_DIR", ap.wind_from_direction_deg(atmosphere.mean_wind_mps, 0.0)),
            Param("THML_W_STAR", float(atmosphere.config.w_star_mps)),
            Param("THML_Z_STAR", float(atmosphere.config.z_star_m)),
            Param("FBWA_AOA_DEG", float(opt.fallback_alpha_deg), writable=True, low=-5.0, high=20.0),
        ])
        interval = 1.0 / opt.telemetry_hz
        self.intervals: dict[str, float | None] = {
            n: (1.0 / opt.status_hz if n in ("SYS_STATUS", "GPS_RAW_INT") else interval) for n in STREAMS
        }
        self._defaults = dict(self.intervals)
        self._next_due: dict[str, float] = dict.fromkeys(STREAMS, self.t0)
        self._next_heartbeat = self.t0
        self._next_log = self.t0
        self.forced_roll = (math.nan, -math.inf)  # (target rad, sim time received)
        self.forced_pitch = (math.nan, -math.inf)
        self.targets_rx = 0
        self.last_target_rx_s = math.nan
        self.commands = (0.0, deg_to_rad(opt.fallback_alpha_deg))
        self.ground_contact = False
        self.malformed = 0
        self.foreign = 0
        self.peer_seen = False
        self._prev_state = self.state
        self._log_file = None
        self._log: Any = None
        if opt.log_path is not None:
            Path(opt.log_path).parent.mkdir(parents=True, exist_ok=True)
            self._log_file = open(opt.log_path, "w", newline="")  # noqa: SIM115 - closed in close()
            self._log = csv.writer(self._log_file)
            self._log.writerow(_LOG_FIELDS)

    # -- clock ------------------------------------------------------------------------------
    @property
    def sim_time_s(self) -> float:
        return self.state.time_s - self.t0

    def _boot_ms(self) -> int:
        return s_to_ms(self.sim_time_s) & 0xFFFFFFFF

    # -- main loop --------------------------------------------------------------------------
    def run(self, stop: Any = None) -> None:
        """Fly until ``duration_s`` of simulated time, or until ``stop()`` returns True."""
        opt = self.options
        try:
            next_hb = time.monotonic()
            while opt.wait_for_gcs and not self.peer_seen and (stop is None or not stop()):
                if time.monotonic() >= next_hb:  # in wall time: the sim clock is held
                    next_hb += 1.0
                    self._send_heartbeat()
                self.service(0.05)
            wall0 = time.monotonic()
            sim0 = self.sim_time_s
            while stop is None or not stop():
                if opt.duration_s is not None and self.sim_time_s >= opt.duration_s:
                    break
                target = wall0 + (self.sim_time_s + opt.frame_s - sim0) / opt.speedup
                while True:
                    remaining = target - time.monotonic()
                    self.service(max(0.0, min(remaining, 0.05)))
                    if remaining <= 0.0:
                        break
                self.step()
        finally:
            self.close()

    def service(self, timeout_s: float = 0.0) -> None:
        """Handle every message that is waiting (or arrives within ``timeout_s``)."""
        for msg in drain(self.conn, timeout_s):
            try:
                self.handle(msg)
            except (AttributeError, TypeError, ValueError, KeyError) as exc:
                self.malformed += 1
                log.debug("ignored malformed %s: %s", msg.get_type(), exc)

    def step(self) -> None:
        """Advance one frame: commands from the mode logic, plant, telemetry, log."""
        opt = self.options
        self.commands = self._control()
        if not self.ground_contact:
            self.plant.set_commands(*self.commands)
            self._prev_state = self.state
            try:
                self.state = self.plant.advance(opt.frame_s)
            except PlantDivergedError as exc:
                log.error("plant diverged: %s; holding the last state", exc)
                self.ground_contact = True
            if self.state.ground_contact:
                log.warning("ground contact at t = %.1f s", self.sim_time_s)
                self.ground_contact = True
        else:  # the clock keeps running so links stay alive, the aircraft does not move
            self.state = dataclasses.replace(self.state, time_s=self.state.time_s + opt.frame_s)
        self._send_due()
        if self._log is not None and self.sim_time_s + 1e-9 >= self._next_log - self.t0:
            self._next_log += 1.0 / opt.log_hz
            self._write_log()

    # -- mode logic -------------------------------------------------------------------------
    def _gamma(self, s: PlantState) -> float:
        return ap.flight_path_rad(s.climb_mps, s.airspeed_mps)

    def _control(self) -> tuple[float, float]:
        """(bank, alpha) commands for this frame from the mode and the forced axes."""
        opt = self.options
        t = self.sim_time_s
        alpha_default = deg_to_rad(self.params["FBWA_AOA_DEG"])
        bank, alpha = 0.0, alpha_default
        if self.mode == ap.CIRCLE:
            bank = deg_to_rad(opt.circle_bank_deg)
        elif self.mode == ap.GUIDED:
            roll, t_roll = self.forced_roll
            pitch, t_pitch = self.forced_pitch
            if t - t_roll < ap.GUIDED_AXIS_TIMEOUT_S:
                bank = roll
            if t - t_pitch < ap.GUIDED_AXIS_TIMEOUT_S:
                alpha = pitch - self._gamma(self.state)
        blim, alim = deg_to_rad(opt.bank_limit_deg), deg_to_rad(opt.alpha_limit_deg)
        return max(-blim, min(blim, bank)), max(-alim, min(alim, alpha))

    def _set_mode(self, custom_mode: int) -> int:
        if custom_mode not in _SUPPORTED_MODES:
            return mavlink.MAV_RESULT_DENIED
        if custom_mode != self.mode:
            log.info("mode %s -> %s at t = %.1f s", ap.mode_name(self.mode), ap.mode_name(custom_mode),
                     self.sim_time_s)
            self.forced_roll = (math.nan, -math.inf)  # ArduPlane clears forced axes on entering GUIDED
            self.forced_pitch = (math.nan, -math.inf)
        self.mode = custom_mode
        self._send_heartbeat()
        return mavlink.MAV_RESULT_ACCEPTED

    # -- incoming ---------------------------------------------------------------------------
    def _for_me(self, msg: Any) -> bool:
        target = getattr(msg, "target_system", None)
        if target is not None and target not in (0, self.options.sysid):
            return False
        gcs = self.options.gcs_sysid
        return gcs is None or msg.get_srcSystem() == gcs

    def handle(self, msg: Any) -> None:
        """React to one incoming message (public so tests can inject messages)."""
        name = msg.get_type()
        own = (self.options.sysid, self.options.compid)
        if name == "BAD_DATA" or (msg.get_srcSystem(), msg.get_srcComponent()) == own:
            return
        self.peer_seen = True
        if name == "HEARTBEAT":
            return
        if not self._for_me(msg):
            self.foreign += 1
            return
        if name == "SET_ATTITUDE_TARGET":
            self._on_attitude_target(msg)
        elif name == "COMMAND_LONG":
            result = self._on_command(msg)
            self.mav.command_ack_send(msg.command, result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent())
        elif name == "SET_MODE":
            result = self._set_mode(int(msg.custom_mode)) if msg.base_mode & 1 else mavlink.MAV_RESULT_DENIED
            self.mav.command_ack_send(mavlink.MAVLINK_MSG_ID_SET_MODE, result, 0, 0, msg.get_srcSystem(),
                                      msg.get_srcComponent())
        elif name == "REQUEST_DATA_STREAM":
            self._on_data_stream(msg)
        elif name == "PARAM_REQUEST_LIST":
            for m in self.params.all_messages(self.mav):
                self.mav.send(m)
        elif name == "PARAM_REQUEST_READ":
            reply = self.params.read(self.mav, msg.param_id, int(msg.param_index))
            if reply is not None:
                self.mav.send(reply)
        elif name == "PARAM_SET":
            reply = self.params.set(self.mav, msg.param_id, float(msg.param_value))
            if reply is not None:
                self.mav.send(reply)

    def _on_attitude_target(self, msg: Any) -> None:
        if self.mode != ap.GUIDED:
            return
        q = [float(c) for c in msg.q]
        if not all(math.isfinite(c) for c in q):
            self.malformed += 1
            return
        roll, pitch, _ = ap.quaternion_to_euler(q)
        axes = ap.attitude_target_axes(int(msg.type_mask))
        t = self.sim_time_s
        if axes.roll:
            self.forced_roll = (roll, t)
        if axes.pitch:
            self.forced_pitch = (pitch, t)
        if axes.roll or axes.pitch:
            self.targets_rx += 1
            self.last_target_rx_s = t

    def _on_command(self, msg: Any) -> int:
        cmd = int(msg.command)
        p1, p2 = float(msg.param1), float(msg.param2)
        if cmd == mavlink.MAV_CMD_DO_SET_MODE:
            return self._set_mode(int(p2)) if int(p1) & 1 else mavlink.MAV_RESULT_DENIED
        if cmd == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL:
            name = _message_name(int(p1))
            if name not in STREAMS:
                return mavlink.MAV_RESULT_DENIED
            if p2 < 0:
                self.intervals[name] = None
            elif p2 == 0:
                self.intervals[name] = self._defaults[name]
            else:
                self.intervals[name] = max(p2 * 1e-6, 0.001)
            self._next_due[name] = self.state.time_s
            return mavlink.MAV_RESULT_ACCEPTED
        if cmd == mavlink.MAV_CMD_REQUEST_MESSAGE:
            return mavlink.MAV_RESULT_ACCEPTED if self._send_once(int(p1)) else mavlink.MAV_RESULT_DENIED
        if cmd == mavlink.MAV_CMD_GET_HOME_POSITION:
            self._send_once(mavlink.MAVLINK_MSG_ID_HOME_POSITION)
            return mavlink.MAV_RESULT_ACCEPTED
        if cmd == mavlink.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES:
            self._send_once(mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
            return mavlink.MAV_RESULT_ACCEPTED
        return mavlink.MAV_RESULT_UNSUPPORTED

    def _on_data_stream(self, msg: Any) -> None:
        stream, rate, on = int(msg.req_stream_id), float(msg.req_message_rate), bool(msg.start_stop)
        groups = _DATA_STREAM_GROUPS.values() if stream == mavlink.MAV_DATA_STREAM_ALL else (
            [_DATA_STREAM_GROUPS[stream]] if stream in _DATA_STREAM_GROUPS else [])
        for names in groups:
            for name in names:
                self.intervals[name] = (1.0 / rate) if on and rate > 0 else None
                self._next_due[name] = self.state.time_s

    # -- outgoing ---------------------------------------------------------------------------
    def _send_due(self) -> None:
        t = self.state.time_s
        if t + 1e-9 >= self._next_heartbeat:
            self._next_heartbeat += 1.0
            self._send_heartbeat()
        for name, interval in self.intervals.items():
            if interval is not None and t + 1e-9 >= self._next_due[name]:
                # keep the phase, but never queue a burst after a rate change
                self._next_due[name] = max(self._next_due[name] + interval, t + 0.5 * interval)
                self.mav.send(self._encode(name))

    def _send_heartbeat(self) -> None:
        base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED | mavlink.MAV_MODE_FLAG_SAFETY_ARMED
        if self.mode == ap.MANUAL:
            base |= mavlink.MAV_MODE_FLAG_MANUAL_INPUT_ENABLED
        else:
            base |= mavlink.MAV_MODE_FLAG_STABILIZE_ENABLED
        if self.mode in (ap.GUIDED, ap.CIRCLE):
            base |= mavlink.MAV_MODE_FLAG_GUIDED_ENABLED
        self.mav.heartbeat_send(
            mavlink.MAV_TYPE_FIXED_WING, mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA, base, self.mode,
            mavlink.MAV_STATE_ACTIVE,
        )

    def _send_once(self, msg_id: int) -> bool:
        name = _message_name(msg_id)
        if name in STREAMS or name in ("HOME_POSITION", "AUTOPILOT_VERSION"):
            self.mav.send(self._encode(name))
            return True
        if name == "HEARTBEAT":
            self._send_heartbeat()
            return True
        return False

    def _encode(self, name: str) -> Any:
        s, mav, opt = self.state, self.mav, self.options
        lat, lon = ne_to_latlon(s.north_m, s.east_m, opt.origin[0], opt.origin[1])
        alt_amsl = opt.origin[2] + s.height_m
        ground_course = math.atan2(s.vel_east_mps, s.vel_north_mps) % (2.0 * math.pi)
        if name == "ATTITUDE":
            p, dt = self._prev_state, max(s.time_s - self._prev_state.time_s, 1e-6)
            return mav.attitude_encode(
                self._boot_ms(), s.bank_rad, s.pitch_rad, wrap_pi(s.heading_rad),
                (s.bank_rad - p.bank_rad) / dt, (s.pitch_rad - p.pitch_rad) / dt,
                wrap_pi(s.heading_rad - p.heading_rad) / dt,
            )
        if name == "GLOBAL_POSITION_INT":
            return mav.global_position_int_encode(
                self._boot_ms(), deg_to_degE7(lat), deg_to_degE7(lon), m_to_mm(alt_amsl), m_to_mm(s.height_m),
                m_to_cm(s.vel_north_mps), m_to_cm(s.vel_east_mps), m_to_cm(-s.climb_mps),
                rad_to_cdeg(ground_course) % 36000,
            )
        if name == "VFR_HUD":
            return mav.vfr_hud_encode(
                s.airspeed_mps, s.ground_speed_mps, int(rad_to_deg(s.heading_rad % (2.0 * math.pi))) % 360, 0,
                alt_amsl, s.climb_mps,
            )
        if name == "WIND":  # ArduPilot estimates no vertical wind; neither do we report one
            speed = math.hypot(s.wind_north_mps, s.wind_east_mps)
            return mav.wind_encode(ap.wind_from_direction_deg(s.wind_north_mps, s.wind_east_mps), speed, 0.0)
        if name == "AOA_SSA":
            return mav.aoa_ssa_encode(s_to_us(self.sim_time_s), rad_to_deg(s.alpha_rad), rad_to_deg(s.beta_rad))
        if name == "SYS_STATUS":
            return mav.sys_status_encode(_SENSORS, _SENSORS, _SENSORS, 0, 12600, -1, -1, 0, 0, 0, 0, 0, 0)
        if name == "GPS_RAW_INT":
            return mav.gps_raw_int_encode(
                s_to_us(self.sim_time_s), mavlink.GPS_FIX_TYPE_3D_FIX, deg_to_degE7(lat), deg_to_degE7(lon),
                m_to_mm(alt_amsl), 100, 150, m_to_cm(s.ground_speed_mps), rad_to_cdeg(ground_course) % 36000, 12,
            )
        if name == "HOME_POSITION":
            return mav.home_position_encode(
                deg_to_degE7(opt.origin[0]), deg_to_degE7(opt.origin[1]), m_to_mm(opt.origin[2]),
                0.0, 0.0, 0.0, [1.0, 0.0, 0.0, 0.0], 0.0, 0.0, 0.0, s_to_us(self.sim_time_s),
            )
        if name == "AUTOPILOT_VERSION":
            caps = (mavlink.MAV_PROTOCOL_CAPABILITY_MAVLINK2 | mavlink.MAV_PROTOCOL_CAPABILITY_SET_ATTITUDE_TARGET
                    | mavlink.MAV_PROTOCOL_CAPABILITY_PARAM_FLOAT | mavlink.MAV_PROTOCOL_CAPABILITY_COMMAND_INT)
            return mav.autopilot_version_encode(caps, _FLIGHT_SW_VERSION, 0, 0, 0, [0] * 8, [0] * 8, [0] * 8, 0, 0, 0)
        raise KeyError(name)

    # -- log --------------------------------------------------------------------------------
    def _write_log(self) -> None:
        s = self.state
        cn, ce = self.atmosphere.centre_ne_m(s.height_m, s.time_s)
        t = self.sim_time_s
        self._log.writerow([
            f"{t:.3f}", ap.mode_name(self.mode), s.north_m, s.east_m, s.height_m, s.airspeed_mps, s.climb_mps,
            s.bank_rad, s.alpha_rad, s.heading_rad, s.pitch_rad, s.flight_path_rad, s.wind_north_mps,
            s.wind_east_mps, s.updraft_mps, math.hypot(s.north_m - cn, s.east_m - ce),
            int(self.mode == ap.GUIDED and t - self.forced_roll[1] < ap.GUIDED_AXIS_TIMEOUT_S),
            int(self.mode == ap.GUIDED and t - self.forced_pitch[1] < ap.GUIDED_AXIS_TIMEOUT_S),
            self.commands[0], self.commands[1], self.targets_rx, self.last_target_rx_s,
        ])

    def close(self) -> None:
        if self._log_file is not None and not self._log_file.closed:
            self._log_file.close()
        try:
            self.conn.close()
        finally:
            self.plant.close()


def _message_name(msg_id: int) -> str:
    cls = mavlink.mavlink_map.get(msg_id)
    return cls.msgname if cls is not None else ""

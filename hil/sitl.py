"""A Plant flown as a MAVLink vehicle: the project's own ArduPlane-like SITL.

Any :class:`~thermalsoar.envs.plant.Plant` (the point mass or the JSBSim glider) in the
drifting thermal is advanced in fixed frames of simulated time, at real time or a chosen
speed-up, and speaks enough ArduPlane MAVLink for the bridge and a ground station:
HEARTBEAT as a fixed-wing ArduPilot vehicle with ArduPlane's mode numbers, telemetry at
rates in *simulated* time (changeable by SET_MESSAGE_INTERVAL or REQUEST_DATA_STREAM,
grouped in ArduPlane's streams), mode changes and arming with COMMAND_ACK (FAILED when
a command handler fails), parameters (PARAM_ERROR for refused sets), home position,
autopilot version, EXTENDED_SYS_STATE, and a MAVLink FTP server with no files (every
request gets its NAK at once, so a ground station does not wait for a timeout).

SET_ATTITUDE_TARGET is honoured only in GUIDED and read as ArduPlane reads it (see
:func:`~thermalsoar.hil.ardupilot.attitude_target_axes`); each axis lapses 3 s after
its last message. The roll and pitch targets are Euler angles, held as ArduPlane holds
them (:mod:`thermalsoar.hil.autopilot`): the plant gets, each frame, the bank and AoA
that put its body at that attitude on its current air-relative flight path. A forced
yaw is ArduPlane's rudder command. Without a forced axis (and in FBWA or MANUAL, which
have no sticks here) the vehicle flies wings level at ``FBWA_AOA_DEG``; CIRCLE banks at
a fixed angle. ATTITUDE carries the true Euler angles (yaw = heading of the body x
axis), as do VFR_HUD.heading and GLOBAL_POSITION_INT.hdg; GPS_RAW_INT.cog is the course
over the ground.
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
from thermalsoar.envs.errors import ConfigError, PlantDivergedError
from thermalsoar.envs.plant import InitialCondition, Plant, PlantState
from thermalsoar.envs.units import DEFAULT_ORIGIN, deg_to_rad, s_to_ms
from thermalsoar.hil import ardupilot as ap
from thermalsoar.hil import sitl_messages as sm
from thermalsoar.hil.autopilot import PlantAttitude, rudder_sideslip_rad
from thermalsoar.hil.mav import drain, mavlink, open_connection
from thermalsoar.hil.params import Param, ParamTable

log = logging.getLogger(__name__)

_SUPPORTED_MODES = (ap.MANUAL, ap.CIRCLE, ap.FBWA, ap.GUIDED)
_FORCE_DISARM_MAGIC = 21196  # ArduPilot's param2 of a forced disarm
_LOG_FIELDS = (
    "time_s", "mode", "north_m", "east_m", "height_m", "airspeed_mps", "climb_mps", "bank_rad", "alpha_rad",
    "heading_rad", "pitch_rad", "gamma_rad", "wind_north_mps", "wind_east_mps", "updraft_mps", "distance_m",
    "roll_forced", "pitch_forced", "cmd_bank_rad", "cmd_alpha_rad", "targets_rx", "last_target_rx_s",
    "roll_rad", "euler_pitch_rad", "yaw_rad", "roll_target_rad", "pitch_target_rad", "beta_rad",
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
    origin: tuple[float, float, float] = DEFAULT_ORIGIN  # lat, lon deg, alt AMSL m: the project's one default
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
            raise ConfigError(f"speedup must be in [0.01, 1000], got {self.speedup}")
        if not (0.001 <= self.frame_s <= 0.2):
            raise ConfigError(f"frame_s must be in [0.001, 0.2] s, got {self.frame_s}")
        if self.initial_mode not in _SUPPORTED_MODES:
            raise ConfigError(f"initial mode must be one of {[ap.mode_name(m) for m in _SUPPORTED_MODES]}")
        for name in ("telemetry_hz", "status_hz", "log_hz"):
            if not (0.0 < getattr(self, name) <= 1000.0):
                raise ConfigError(f"{name} must be in (0, 1000], got {getattr(self, name)}")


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
        self.attitude = PlantAttitude(plant)
        self.state: PlantState = plant.reset(initial, atmosphere)
        self.euler = self.attitude.euler(self.state)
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
            n: (1.0 / opt.status_hz if n in sm.STATUS_STREAMS else interval) for n in sm.STREAMS
        }
        self._defaults = dict(self.intervals)
        self._next_due: dict[str, float] = dict.fromkeys(sm.STREAMS, self.t0)
        self._next_heartbeat = self.t0
        self._next_log = self.t0
        self.forced_roll = (math.nan, -math.inf)  # (target rad, sim time received)
        self.forced_pitch = (math.nan, -math.inf)
        self.forced_yaw = (math.nan, -math.inf)  # ArduPlane's rudder command
        self.targets = (0.0, math.nan)  # Euler (roll, pitch) held this frame; NaN pitch = AoA hold
        self.targets_rx = 0
        self.last_target_rx_s = math.nan
        self.commands = (0.0, deg_to_rad(opt.fallback_alpha_deg))  # plant (bank, AoA)
        self.armed = True  # a glider in the air; a disarm is refused while flying
        self.ground_contact = False
        self.malformed = 0
        self.foreign = 0
        self.peer_seen = False
        self.prev_state = self.state
        self.prev_euler = self.euler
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

    def boot_ms(self) -> int:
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
        bank, alpha, beta = self._control()
        self.commands = (bank, alpha)
        if not self.ground_contact:
            self.plant.set_commands(bank, alpha, beta)
            self.prev_state, self.prev_euler = self.state, self.euler
            try:
                self.state = self.plant.advance(opt.frame_s)
                self.euler = self.attitude.euler(self.state)
            except PlantDivergedError as exc:
                log.error("plant diverged: %s; holding the last state", exc)
                self.ground_contact = True
            if self.state.ground_contact:
                log.warning("ground contact at t = %.1f s", self.sim_time_s)
                self.ground_contact = True
        else:  # the clock keeps running so links stay alive, the aircraft does not move
            self.prev_state, self.prev_euler = self.state, self.euler
            self.state = dataclasses.replace(self.state, time_s=self.state.time_s + opt.frame_s)
        self._send_due()
        if self._log is not None and self.sim_time_s + 1e-9 >= self._next_log - self.t0:
            self._next_log += 1.0 / opt.log_hz
            self._write_log()

    # -- mode logic -------------------------------------------------------------------------
    def _forced(self, axis: tuple[float, float]) -> float | None:
        value, t_rx = axis
        return value if self.mode == ap.GUIDED and self.sim_time_s - t_rx < ap.GUIDED_AXIS_TIMEOUT_S else None

    def _control(self) -> tuple[float, float, float]:
        """Plant (bank, AoA, sideslip) for this frame from the mode and the forced axes.

        The targets are Euler roll and pitch (pitch None: hold ``FBWA_AOA_DEG``), turned
        into plant commands about the plant's current flight path by
        :meth:`PlantAttitude.commands`; the plant's AoA is then limited to
        ``alpha_limit_deg`` (the stall protection a pitch limit gives ArduPlane)."""
        opt = self.options
        alpha_default = deg_to_rad(self.params["FBWA_AOA_DEG"])
        roll, pitch, sideslip = 0.0, None, 0.0
        if self.mode == ap.CIRCLE:
            roll = deg_to_rad(opt.circle_bank_deg)
        elif self.mode == ap.GUIDED:
            forced_roll, pitch, yaw = (self._forced(a) for a in (self.forced_roll, self.forced_pitch, self.forced_yaw))
            roll = forced_roll if forced_roll is not None else 0.0
            if yaw is not None:
                sideslip = rudder_sideslip_rad(yaw)
        blim, alim = deg_to_rad(opt.bank_limit_deg), deg_to_rad(opt.alpha_limit_deg)
        roll = max(-blim, min(blim, roll))
        self.targets = (roll, math.nan if pitch is None else pitch)
        bank, alpha, beta = self.attitude.commands(self.state, roll, pitch, alpha_default, sideslip)
        return max(-blim, min(blim, bank)), max(-alim, min(alim, alpha)), beta

    def _set_mode(self, custom_mode: int) -> int:
        if custom_mode not in _SUPPORTED_MODES:
            return mavlink.MAV_RESULT_DENIED
        if custom_mode != self.mode:
            log.info("mode %s -> %s at t = %.1f s", ap.mode_name(self.mode), ap.mode_name(custom_mode),
                     self.sim_time_s)
            self.forced_roll = (math.nan, -math.inf)  # ArduPlane clears forced axes on entering GUIDED
            self.forced_pitch = (math.nan, -math.inf)
            self.forced_yaw = (math.nan, -math.inf)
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
        elif name in ("COMMAND_LONG", "COMMAND_INT"):
            try:
                result = self._on_command(msg)
            except Exception as exc:  # never leave a command unanswered
                log.warning("command %s failed: %s", getattr(msg, "command", "?"), exc)
                result = mavlink.MAV_RESULT_FAILED
            self.mav.command_ack_send(int(msg.command), result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent())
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
            index = int(msg.param_index)
            reply = self.params.read(self.mav, msg.param_id, index)
            if reply is not None:
                self.mav.send(reply)
            else:  # ArduPilot stays silent; PARAM_ERROR spares a client its retries
                self._param_error(msg, index, mavlink.MAV_PARAM_ERROR_DOES_NOT_EXIST)
        elif name == "PARAM_SET":
            reply, error = self.params.set(self.mav, msg.param_id, float(msg.param_value))
            if reply is not None:
                self.mav.send(reply)
            if error != mavlink.MAV_PARAM_ERROR_NO_ERROR:
                self._param_error(msg, self.params.index_of(msg.param_id), error)
        elif name == "FILE_TRANSFER_PROTOCOL":
            self._on_ftp(msg)

    def _param_error(self, msg: Any, index: int, error: int) -> None:
        name = msg.param_id.encode("ascii") if isinstance(msg.param_id, str) else bytes(msg.param_id)
        self.mav.param_error_send(msg.get_srcSystem(), msg.get_srcComponent(), name, index, error)

    def _on_attitude_target(self, msg: Any) -> None:
        if self.mode != ap.GUIDED:
            return
        q = [float(c) for c in msg.q]
        if not all(math.isfinite(c) for c in q):
            self.malformed += 1
            return
        roll, pitch, yaw = ap.quaternion_to_euler(q)
        axes = ap.attitude_target_axes(int(msg.type_mask))
        t = self.sim_time_s
        if axes.roll:
            self.forced_roll = (roll, t)
        if axes.pitch:
            self.forced_pitch = (pitch, t)
        if axes.yaw:
            self.forced_yaw = (yaw, t)
        if axes.roll or axes.pitch or axes.yaw:
            self.targets_rx += 1
            self.last_target_rx_s = t

    def _on_command(self, msg: Any) -> int:
        cmd = int(msg.command)
        p1, p2 = float(msg.param1), float(msg.param2)
        if cmd == mavlink.MAV_CMD_DO_SET_MODE:
            return self._set_mode(int(p2)) if int(p1) & 1 else mavlink.MAV_RESULT_DENIED
        if cmd == mavlink.MAV_CMD_SET_MESSAGE_INTERVAL:
            if not (math.isfinite(p1) and math.isfinite(p2)):
                return mavlink.MAV_RESULT_DENIED
            name = sm.message_name(int(p1))
            if name not in sm.STREAMS:
                return mavlink.MAV_RESULT_DENIED
            if p2 < 0:
                self.intervals[name] = None
            elif p2 == 0:
                self.intervals[name] = self._defaults[name]
            else:
                self.intervals[name] = max(p2 * 1e-6, 0.001)
            self._next_due[name] = self.state.time_s
            return mavlink.MAV_RESULT_ACCEPTED
        if cmd == mavlink.MAV_CMD_COMPONENT_ARM_DISARM:
            return self._arm(p1, p2)
        if cmd == mavlink.MAV_CMD_REQUEST_MESSAGE:
            return mavlink.MAV_RESULT_ACCEPTED if self._send_once(int(p1)) else mavlink.MAV_RESULT_DENIED
        if cmd == mavlink.MAV_CMD_GET_HOME_POSITION:
            self._send_once(mavlink.MAVLINK_MSG_ID_HOME_POSITION)
            return mavlink.MAV_RESULT_ACCEPTED
        if cmd == mavlink.MAV_CMD_REQUEST_AUTOPILOT_CAPABILITIES:
            self._send_once(mavlink.MAVLINK_MSG_ID_AUTOPILOT_VERSION)
            return mavlink.MAV_RESULT_ACCEPTED
        return mavlink.MAV_RESULT_UNSUPPORTED

    def _arm(self, p1: float, p2: float) -> int:
        """ARM_DISARM as ArduPlane answers it: arming an armed vehicle is accepted; a
        disarm in flight fails unless forced (param2 21196), on the ground it is accepted.
        A glider has no motor to stop: disarmed, it flies on (the heartbeat says so)."""
        if p1 == 1.0:
            self.armed = True
        elif p1 == 0.0:
            flying = not self.ground_contact
            if flying and round(p2) != _FORCE_DISARM_MAGIC:
                return mavlink.MAV_RESULT_FAILED
            self.armed = False
        else:
            return mavlink.MAV_RESULT_DENIED
        self._send_heartbeat()
        return mavlink.MAV_RESULT_ACCEPTED

    def _on_ftp(self, msg: Any) -> None:
        if int(msg.target_network) == 0 and (reply := sm.ftp_reply(bytes(msg.payload))) is not None:
            self.mav.file_transfer_protocol_send(0, msg.get_srcSystem(), msg.get_srcComponent(), reply)

    def _on_data_stream(self, msg: Any) -> None:
        stream, rate, on = int(msg.req_stream_id), float(msg.req_message_rate), bool(msg.start_stop)
        groups = sm.DATA_STREAM_GROUPS.values() if stream == mavlink.MAV_DATA_STREAM_ALL else (
            [sm.DATA_STREAM_GROUPS[stream]] if stream in sm.DATA_STREAM_GROUPS else [])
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
                self.mav.send(sm.encode(self, name))

    def _send_heartbeat(self) -> None:
        base = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
        if self.armed:
            base |= mavlink.MAV_MODE_FLAG_SAFETY_ARMED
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
        name = sm.message_name(msg_id)
        if name in sm.STREAMS or name in ("HOME_POSITION", "AUTOPILOT_VERSION"):
            self.mav.send(sm.encode(self, name))
            return True
        if name == "HEARTBEAT":
            self._send_heartbeat()
            return True
        return False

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
            *self.euler, *self.targets, s.beta_rad,
        ])

    def close(self) -> None:
        if self._log_file is not None and not self._log_file.closed:
            self._log_file.close()
        try:
            self.conn.close()
        finally:
            self.plant.close()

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
its last message. The roll and pitch targets are Euler angles, clipped each frame to
ArduPlane's limits at the attitude flown then (``ROLL_LIMIT_DEG``, ``PTCH_LIM_MAX_DEG``,
``PTCH_LIM_MIN_DEG``, parameters a ground station can read and set; the centidegree
names of older firmware with ``legacy_limit_params``; see :mod:`thermalsoar.hil.limits`)
and held as ArduPlane holds them (:mod:`thermalsoar.hil.autopilot`): the plant gets,
each frame, the bank and AoA that put its body at that attitude on its current
air-relative flight path. A forced
yaw is ArduPlane's rudder command. Without a forced axis (and in FBWA or MANUAL, which
have no sticks here) the vehicle flies wings level at ``FBWA_AOA_DEG``; CIRCLE banks at
a fixed angle. ATTITUDE carries the true Euler angles (yaw = heading of the body x
axis), as do VFR_HUD.heading and GLOBAL_POSITION_INT.hdg; GPS_RAW_INT.cog is the course
over the ground.
"""

from __future__ import annotations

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
from thermalsoar.envs.validation import check_int, check_number
from thermalsoar.hil import ardupilot as ap
from thermalsoar.hil import params as pt
from thermalsoar.hil import sitl_messages as sm
from thermalsoar.hil import sitl_params as sp
from thermalsoar.hil.autopilot import PlantAttitude, rudder_sideslip_rad
from thermalsoar.hil.mav import drain, mavlink, open_connection
from thermalsoar.hil.sitl_log import StateLog

log = logging.getLogger(__name__)

_SUPPORTED_MODES = (ap.MANUAL, ap.CIRCLE, ap.FBWA, ap.GUIDED)
_FORCE_DISARM_MAGIC = 21196  # ArduPilot's param2 of a forced disarm


@dataclass(frozen=True)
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
    bank_limit_deg: float = 60.0  # the plant's own bank limit, beyond the autopilot's
    roll_limit_deg: float = 45.0  # ArduPlane's ROLL_LIMIT_DEG, PTCH_LIM_MAX_DEG, PTCH_LIM_MIN_DEG defaults
    pitch_max_deg: float = 20.0
    pitch_min_deg: float = -25.0
    legacy_limit_params: bool = False  # name them LIM_ROLL_CD ... in centidegrees, as ArduPlane 4.4 did
    duration_s: float | None = None  # simulated seconds; None = until stopped
    log_path: str | Path | None = None
    log_hz: float = 10.0
    gcs_sysid: int | None = None  # accept commands only from this system id
    wait_for_gcs: bool = False  # hold the sim clock until the first message from a peer

    def __post_init__(self) -> None:
        check_int("sysid", self.sysid, 1, 255)
        check_int("compid", self.compid, 0, 255)
        if self.gcs_sysid is not None:
            check_int("gcs_sysid", self.gcs_sysid, 1, 255)
        if self.duration_s is not None:
            check_number("duration_s", self.duration_s, 0.0, 1e7, low_open=True)
        lat, lon, alt = self.origin
        check_number("origin latitude", lat, -85.0, 85.0)  # as replay's --origin: the flat-earth frame
        check_number("origin longitude", lon, -180.0, 180.0)
        check_number("origin altitude", alt, -500.0, 1e4)
        if not (0.01 <= self.speedup <= 1000.0):
            raise ConfigError(f"speedup must be in [0.01, 1000], got {self.speedup}")
        if not (0.001 <= self.frame_s <= 0.2):
            raise ConfigError(f"frame_s must be in [0.001, 0.2] s, got {self.frame_s}")
        if self.initial_mode not in _SUPPORTED_MODES:
            raise ConfigError(f"initial mode must be one of {[ap.mode_name(m) for m in _SUPPORTED_MODES]}")
        for name in ("telemetry_hz", "status_hz", "log_hz"):
            if not (0.0 < getattr(self, name) <= 1000.0):
                raise ConfigError(f"{name} must be in (0, 1000], got {getattr(self, name)}")
        sp.check_limit_options(self)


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
        self.params = sp.vehicle_params(opt, atmosphere)
        self.limits = sp.limits_of(self.params, opt)
        self.streams = sm.StreamSchedule(opt.telemetry_hz, opt.status_hz, self.t0)
        self._next_heartbeat = self.t0
        self._next_log = self.t0
        self.forced_roll = (math.nan, -math.inf)  # (target rad, sim time received)
        self.forced_pitch = (math.nan, -math.inf)
        self.forced_yaw = (math.nan, -math.inf)  # ArduPlane's rudder command
        self.targets = (0.0, math.nan)  # Euler (roll, pitch) held this frame; NaN pitch = AoA hold
        self.asked = (math.nan, math.nan)  # forced (roll, pitch) as received, before the limits
        self.target_clipped = False  # the limits changed a forced target this frame
        self.clipped_frames = 0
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
        self._log = StateLog(opt.log_path) if opt.log_path is not None else None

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
            self._log.write(self)

    # -- mode logic -------------------------------------------------------------------------
    def _forced(self, axis: tuple[float, float]) -> float | None:
        value, t_rx = axis
        return value if self.mode == ap.GUIDED and self.sim_time_s - t_rx < ap.GUIDED_AXIS_TIMEOUT_S else None

    def _control(self) -> tuple[float, float, float]:
        """Plant (bank, AoA, sideslip) for this frame from the mode and the forced axes.

        The targets are Euler roll and pitch (pitch None: hold ``FBWA_AOA_DEG``); forced
        ones are clipped to ArduPlane's limits at the attitude flown now, as
        ``ModeGuided::update`` does each loop; then they are turned into plant commands
        about the plant's current flight path by :meth:`PlantAttitude.commands`. The
        plant's AoA is limited to ``alpha_limit_deg`` and its bank to ``bank_limit_deg``
        (what the airframe can fly, beyond the autopilot's limits)."""
        opt = self.options
        alpha_default = deg_to_rad(self.params["FBWA_AOA_DEG"])
        roll, pitch, sideslip = 0.0, None, 0.0
        self.asked, self.target_clipped = (math.nan, math.nan), False
        if self.mode == ap.CIRCLE:
            roll = deg_to_rad(opt.circle_bank_deg)
        elif self.mode == ap.GUIDED:
            asked_roll, asked_pitch, yaw = (
                self._forced(a) for a in (self.forced_roll, self.forced_pitch, self.forced_yaw)
            )
            if yaw is not None:
                sideslip = rudder_sideslip_rad(yaw)
            self.asked = tuple(math.nan if x is None else x for x in (asked_roll, asked_pitch))
            held_roll, pitch = self.limits.clip_forced(asked_roll, asked_pitch, self.euler[0], self.euler[1])
            roll = held_roll if held_roll is not None else 0.0
            self.target_clipped = (held_roll, pitch) != (asked_roll, asked_pitch)
            self.clipped_frames += int(self.target_clipped)
        blim, alim = deg_to_rad(opt.bank_limit_deg), deg_to_rad(opt.alpha_limit_deg)
        self.targets = (roll, math.nan if pitch is None else pitch)
        bank, alpha, beta = self.attitude.commands(self.state, roll, pitch, alpha_default, sideslip)
        return max(-blim, min(blim, bank)), max(-alim, min(alim, alpha)), beta

    def _set_mode(self, custom_mode: int) -> int:
        if custom_mode not in _SUPPORTED_MODES:
            return mavlink.MAV_RESULT_DENIED
        if custom_mode != self.mode:
            log.info("mode %s -> %s at t = %.1f s", ap.mode_name(self.mode), ap.mode_name(custom_mode), self.sim_time_s)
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
            self.mav.command_ack_send(
                mavlink.MAVLINK_MSG_ID_SET_MODE, result, 0, 0, msg.get_srcSystem(), msg.get_srcComponent()
            )
        elif name == "REQUEST_DATA_STREAM":
            self.streams.data_stream(
                int(msg.req_stream_id), float(msg.req_message_rate), bool(msg.start_stop), self.state.time_s
            )
        elif name in pt.PARAM_MESSAGES:
            if pt.answer(self.params, self.mav, msg):
                self.limits = sp.limits_of(self.params, self.options)
        elif name == "FILE_TRANSFER_PROTOCOL":
            self._on_ftp(msg)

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
            ok = self.streams.set_interval(p1, p2, self.state.time_s)
            return mavlink.MAV_RESULT_ACCEPTED if ok else mavlink.MAV_RESULT_DENIED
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

    # -- outgoing ---------------------------------------------------------------------------
    def _send_due(self) -> None:
        t = self.state.time_s
        if t + 1e-9 >= self._next_heartbeat:
            self._next_heartbeat += 1.0
            self._send_heartbeat()
        for name in self.streams.due(t):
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
            mavlink.MAV_TYPE_FIXED_WING,
            mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA,
            base,
            self.mode,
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

    def close(self) -> None:
        if self._log is not None:
            self._log.close()
        try:
            self.conn.close()
        finally:
            self.plant.close()

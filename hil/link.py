"""The bridge's MAVLink link: find the vehicle, ask for telemetry, change mode, command.

One :class:`VehicleLink` talks to one ArduPlane. It locks onto the first heartbeat of
a fixed-wing ArduPilot vehicle (or the given system id) and from then on drops every
message from other system ids, so a second vehicle or a ground station on the same
network cannot feed the controller. All waits are bounded and use ``time.monotonic``.

Like any companion computer it speaks as a component of the vehicle it flies: once the
vehicle's heartbeat is seen its system id is the vehicle's, its component id
MAV_COMP_ID_ONBOARD_COMPUTER (191), unless a system id is given. Before that its
heartbeat (which a vehicle listening on udpin needs to learn where to send) goes out as
255, the id no vehicle uses.
"""

from __future__ import annotations

import logging
import math
import time
from collections import deque
from collections.abc import Callable
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError, LinkTimeoutError
from thermalsoar.hil.ardupilot import ROLL_PITCH_TYPE_MASK, euler_to_quaternion, mode_name
from thermalsoar.hil.mav import TlogWriter, drain, mavlink, open_connection

log = logging.getLogger(__name__)

#: telemetry message -> REQUEST_DATA_STREAM group ArduPilot sends it in
STREAM_OF_MESSAGE = {
    "ATTITUDE": "MAV_DATA_STREAM_EXTRA1",
    "GLOBAL_POSITION_INT": "MAV_DATA_STREAM_POSITION",
    "VFR_HUD": "MAV_DATA_STREAM_EXTRA2",
    "WIND": "MAV_DATA_STREAM_EXTRA3",
    "AOA_SSA": "MAV_DATA_STREAM_EXTRA1",  # ArduPlane sends it with ATTITUDE
}
ONBOARD_COMPUTER_COMPID = 191
_UNLOCKED_SYSID = 255
_ACK_TIMEOUT_S = 1.0


class VehicleLink:
    """A MAVLink connection to one fixed-wing ArduPilot vehicle.

    Args:
        url: pymavlink connection string (udpin:, udpout:, tcp:, tcpin:, serial:).
        source_system: our system id; None (default) takes the vehicle's once its
            heartbeat is seen.
        source_component: our component id (default the onboard computer's, 191).
        tlog_path: if given, every message in and out is written there in tlog format.
    """

    def __init__(
        self,
        url: str,
        source_system: int | None = None,
        source_component: int = ONBOARD_COMPUTER_COMPID,
        tlog_path: str | Path | None = None,
    ) -> None:
        self.url = url
        self.fixed_source_system = source_system
        self.conn = open_connection(
            url, source_system if source_system is not None else _UNLOCKED_SYSID, source_component
        )
        self.tlog = TlogWriter(tlog_path) if tlog_path is not None else None
        if self.tlog is not None:
            self.tlog.attach(self.conn)
        self.target_system: int | None = None
        self.target_component = 1
        self.ignored = 0  # messages dropped because they came from another system
        self._pending: deque[Any] = deque()
        self._boot = time.monotonic()
        self._last_own_heartbeat = -1e9

    # -- receiving --------------------------------------------------------------------------
    def poll(self, timeout_s: float = 0.0) -> list[Any]:
        """Messages from the locked vehicle (all vehicles before lock-on), oldest first."""
        if self._pending:
            out = list(self._pending)
            self._pending.clear()
            return out + self._receive(0.0)
        return self._receive(timeout_s)

    def _receive(self, timeout_s: float) -> list[Any]:
        """Messages now on the socket; each is stamped with its arrival on the monotonic
        clock (``arrival_s``), which stays true while it waits in the pending queue."""
        out = []
        for msg in drain(self.conn, timeout_s):
            msg.arrival_s = time.monotonic()
            if self.tlog is not None:
                self.tlog.write(msg)
            if self.target_system is not None and msg.get_srcSystem() != self.target_system:
                self.ignored += 1
                continue
            out.append(msg)
        return out

    @staticmethod
    def is_fixed_wing_ardupilot(msg: Any) -> bool:
        return (
            msg.get_type() == "HEARTBEAT"
            and msg.type == mavlink.MAV_TYPE_FIXED_WING
            and msg.autopilot == mavlink.MAV_AUTOPILOT_ARDUPILOTMEGA
        )

    def wait_vehicle(
        self, timeout_s: float, target_system: int | None = None, stop: Callable[[], bool] | None = None
    ) -> Any:
        """Block until a fixed-wing ArduPilot heartbeat arrives and lock onto its sender.

        Our own heartbeat goes out once a second meanwhile, so a vehicle listening on
        udpin learns where to send. Raises LinkTimeoutError after ``timeout_s``; returns
        None as soon as ``stop()`` says so (SIGTERM or Ctrl-C while waiting).
        """
        if not (math.isfinite(timeout_s) and timeout_s > 0.0):
            raise ConfigError(f"connect timeout must be a finite number of seconds > 0, got {timeout_s}")
        deadline = time.monotonic() + timeout_s
        others: set[tuple[int, int, int]] = set()
        while True:
            if stop is not None and stop():
                return None
            now = time.monotonic()
            if now >= deadline:
                seen = f"; heard only {sorted(others)} (sysid, type, autopilot)" if others else ""
                raise LinkTimeoutError(
                    f"no heartbeat from a fixed-wing ArduPilot vehicle on {self.url} within {timeout_s:g} s{seen}"
                )
            self.heartbeat_tick()
            for msg in self._receive(min(0.1, deadline - now)):
                if msg.get_type() != "HEARTBEAT":
                    continue
                sysid = msg.get_srcSystem()
                if self.is_fixed_wing_ardupilot(msg) and target_system in (None, sysid):
                    self.target_system = sysid
                    self.target_component = msg.get_srcComponent()
                    if self.fixed_source_system is None:
                        self._set_source_system(sysid)
                    log.info("vehicle %d/%d found, mode %s", sysid, self.target_component, mode_name(msg.custom_mode))
                    return msg
                others.add((sysid, msg.type, msg.autopilot))

    @property
    def source_system(self) -> int:
        """The system id we send as."""
        return int(self.conn.mav.srcSystem)

    def _set_source_system(self, sysid: int) -> None:
        self.conn.mav.srcSystem = sysid
        self.conn.source_system = sysid
        log.info("sending as %d/%d (the vehicle's system id)", sysid, self.conn.mav.srcComponent)

    # -- sending ----------------------------------------------------------------------------
    def heartbeat_tick(self) -> None:
        """Send our heartbeat if the last one is a second old (wall clock)."""
        now = time.monotonic()
        if now - self._last_own_heartbeat >= 1.0:
            self._last_own_heartbeat = now
            self.conn.mav.heartbeat_send(
                mavlink.MAV_TYPE_ONBOARD_CONTROLLER, mavlink.MAV_AUTOPILOT_INVALID, 0, 0, mavlink.MAV_STATE_ACTIVE
            )

    def command_long(self, command: int, params: list[float], timeout_s: float = _ACK_TIMEOUT_S) -> int | None:
        """Send a COMMAND_LONG and wait for its COMMAND_ACK; returns the result or None.

        Every other message that arrives meanwhile, also those that come in the same
        batch after the ack, is kept for the next :meth:`poll` (dropping those left the
        bridge's first decision on telemetry up to a second old in vehicle time).
        """
        p = [float(x) for x in params] + [0.0] * (7 - len(params))
        self.conn.mav.command_long_send(self._target(), self.target_component, command, 0, *p[:7])
        deadline = time.monotonic() + timeout_s
        result: int | None = None
        while result is None and (now := time.monotonic()) < deadline:
            for msg in self._receive(min(0.05, deadline - now)):
                if result is None and msg.get_type() == "COMMAND_ACK" and msg.command == command:
                    result = int(msg.result)
                else:
                    self._pending.append(msg)
        return result

    def read_params(self, names: tuple[str, ...], timeout_s: float = 1.0, attempts: int = 2) -> dict[str, float]:
        """The vehicle's values of ``names`` (PARAM_REQUEST_READ by name), those it has.

        All are asked at once, and those still unanswered after ``timeout_s`` once more
        (``attempts`` in all: UDP may lose a request). A PARAM_ERROR answers "no such
        parameter" at once (the project's SITL sends one); ArduPilot stays silent about a
        name it lacks, which then costs the whole wait. Other messages that arrive
        meanwhile are kept for the next :meth:`poll`."""
        values: dict[str, float] = {}
        unknown: set[str] = set()
        for _ in range(attempts):
            wanted = [n for n in names if n not in values and n not in unknown]
            if not wanted:
                break
            for name in wanted:
                self.conn.mav.param_request_read_send(self._target(), self.target_component, name.encode("ascii"), -1)
            deadline = time.monotonic() + timeout_s
            while (now := time.monotonic()) < deadline and any(n not in values and n not in unknown for n in wanted):
                for msg in self._receive(min(0.05, deadline - now)):
                    kind = msg.get_type()
                    param = _param_name(getattr(msg, "param_id", ""))
                    if kind == "PARAM_VALUE" and param in names:
                        values[param] = float(msg.param_value)
                    elif kind == "PARAM_ERROR" and param in names:
                        unknown.add(param)
                    else:
                        self._pending.append(msg)
        return values

    def request_streams(self, rate_hz: float, names: tuple[str, ...]) -> str:
        """Ask for each telemetry message at ``rate_hz``; returns the method that worked.

        MAV_CMD_SET_MESSAGE_INTERVAL per message first; if any is not acknowledged as
        accepted, fall back to the older REQUEST_DATA_STREAM groups.
        """
        ok = True
        for name in names:
            result = self.command_long(mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, self._interval_params(name, rate_hz))
            if result != mavlink.MAV_RESULT_ACCEPTED:
                log.warning("SET_MESSAGE_INTERVAL %s: %s", name, "no ack" if result is None else f"result {result}")
                ok = False
        if ok:
            return "message_interval"
        self._request_data_streams(rate_hz, names)
        return "data_stream"

    def reassert_streams(self, rate_hz: float, names: tuple[str, ...], method: str) -> None:
        """Ask again, by ``method``, without waiting for acks (the control loop must not
        block; the acks arrive with the telemetry and are ignored)."""
        if method == "message_interval":
            for name in names:
                p = self._interval_params(name, rate_hz) + [0.0] * 5
                self.conn.mav.command_long_send(
                    self._target(), self.target_component, mavlink.MAV_CMD_SET_MESSAGE_INTERVAL, 0, *p
                )
        else:
            self._request_data_streams(rate_hz, names)

    @staticmethod
    def _interval_params(name: str, rate_hz: float) -> list[float]:
        return [float(getattr(mavlink, f"MAVLINK_MSG_ID_{name}")), 1e6 / rate_hz]

    def _request_data_streams(self, rate_hz: float, names: tuple[str, ...]) -> None:
        for stream in sorted({STREAM_OF_MESSAGE[n] for n in names if n in STREAM_OF_MESSAGE}):
            self.conn.mav.request_data_stream_send(
                self._target(), self.target_component, getattr(mavlink, stream), max(1, round(rate_hz)), 1
            )

    def set_mode(self, custom_mode: int) -> bool:
        """Ask for an ArduPlane mode (DO_SET_MODE, then legacy SET_MODE); True if accepted."""
        flag = mavlink.MAV_MODE_FLAG_CUSTOM_MODE_ENABLED
        result = self.command_long(mavlink.MAV_CMD_DO_SET_MODE, [flag, custom_mode])
        if result == mavlink.MAV_RESULT_ACCEPTED:
            return True
        self.conn.mav.set_mode_send(self._target(), flag, custom_mode)
        return False

    def send_attitude_target(self, roll_rad: float, pitch_rad: float) -> None:
        """SET_ATTITUDE_TARGET forcing Euler roll and pitch only (see ROLL_PITCH_TYPE_MASK).

        The quaternion's yaw is 0: ArduPlane does not force yaw with this mask, and were
        it to, it would read the yaw as a rudder deflection, of which 0 is neutral."""
        q = euler_to_quaternion(roll_rad, pitch_rad, 0.0)
        boot_ms = int((time.monotonic() - self._boot) * 1000.0) & 0xFFFFFFFF
        self.conn.mav.set_attitude_target_send(
            boot_ms, self._target(), self.target_component, ROLL_PITCH_TYPE_MASK, q, 0.0, 0.0, 0.0, 0.0
        )

    def _target(self) -> int:
        if self.target_system is None:
            raise RuntimeError("no vehicle yet: call wait_vehicle() first")
        return self.target_system

    def close(self) -> None:
        try:
            self.conn.close()
        finally:
            if self.tlog is not None:
                self.tlog.close()


def _param_name(param_id: object) -> str:
    """A PARAM_VALUE / PARAM_ERROR id as text, without its NUL padding."""
    if isinstance(param_id, (bytes, bytearray)):
        param_id = param_id.decode("ascii", errors="replace")
    return str(param_id).split("\x00", 1)[0].strip()

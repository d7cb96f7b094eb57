"""The companion-computer control loop: telemetry -> observation -> policy -> attitude.

Once per decision step (``decision_s`` of *vehicle* time, read from the telemetry's
``time_boot_ms``, so a SITL running faster than real time is flown at its own pace) the
bridge builds the observation with the env's :class:`ObservationBuilder`, asks the
policy for an action and updates the commanded bank and AoA with the env's
:class:`CommandIntegrator`. Between decisions it repeats SET_ATTITUDE_TARGET at a
steady rate, because ArduPlane drops each forced axis 3 s after its last message. The
target is the Euler roll and pitch that fly the commanded bank and AoA, without
sideslip, on the current air-relative flight path, which is measured from ATTITUDE and
AOA_SSA (:func:`thermalsoar.envs.attitude.attitude_target`); only roll and pitch are
forced (ArduPlane reads a forced yaw as rudder). The bank is the Euler roll for a
policy trained on JSBSim and the wind-axis bank for a point-mass one, as each was
trained.

The telemetry rates are watched (:class:`~thermalsoar.hil.streams.StreamWatch`): when
another ground station turns them down, the bridge asks again and logs it.

Failsafes stop the commands at once; the autopilot then falls back by itself:

* telemetry older than ``telemetry_timeout_s`` (or never received),
* no vehicle heartbeat for ``heartbeat_timeout_s``,
* the vehicle not in GUIDED (the bridge switches it there only with
  ``allow_mode_switch``, and only once at start: a pilot who leaves GUIDED keeps control),
* a non-finite sample, observation or action.

Commanding resumes when all are healthy again, with the observation memory refilled and
the commands restarted from the measured attitude. Timeouts run on ``time.monotonic``
divided by ``time_scale`` (the SITL speed-up, 1 for a real aircraft).
"""

from __future__ import annotations

import logging
import math
import time
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from thermalsoar.envs.actions import CommandIntegrator
from thermalsoar.envs.attitude import attitude_target
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import ObservationBuilder, SensorSample
from thermalsoar.hil.ardupilot import GUIDED, mode_name
from thermalsoar.hil.flightlog import DecisionLog
from thermalsoar.hil.link import VehicleLink
from thermalsoar.hil.policy import Policy, check_measurable
from thermalsoar.hil.sensor_info import SensorInfo
from thermalsoar.hil.streams import StreamWatch
from thermalsoar.hil.telemetry import TELEMETRY_MESSAGES, TelemetryCache

log = logging.getLogger(__name__)


@dataclass
class BridgeOptions:
    """How the bridge runs; defaults suit a real aircraft."""

    command_rate_hz: float = 10.0
    telemetry_rate_hz: float = 10.0
    allow_mode_switch: bool = False
    duration_s: float | None = None  # vehicle seconds from the first telemetry; None = forever
    time_scale: float = 1.0
    telemetry_timeout_s: float = 2.0
    heartbeat_timeout_s: float = 3.0
    connect_timeout_s: float = 30.0
    target_system: int | None = None
    climb_source: str = "vfr_hud"
    stream_window_s: float = 2.0  # vehicle seconds the telemetry rate is measured over

    def __post_init__(self) -> None:
        if not (math.isfinite(self.command_rate_hz) and self.command_rate_hz >= 5.0):
            raise ConfigError(
                f"command rate must be >= 5 Hz (ArduPlane drops axes after 3 s), got {self.command_rate_hz}"
            )
        if not (math.isfinite(self.telemetry_rate_hz) and 1.0 <= self.telemetry_rate_hz <= 100.0):
            raise ConfigError(f"telemetry rate must be in [1, 100] Hz, got {self.telemetry_rate_hz}")
        if not (math.isfinite(self.time_scale) and 0.01 <= self.time_scale <= 1000.0):
            raise ConfigError(f"time scale must be in [0.01, 1000], got {self.time_scale}")
        if self.duration_s is not None and not (self.duration_s > 0 and math.isfinite(self.duration_s)):
            raise ConfigError(f"duration must be > 0 s, got {self.duration_s}")
        if not (math.isfinite(self.stream_window_s) and 0.5 <= self.stream_window_s <= 60.0):
            raise ConfigError(f"stream window must be in [0.5, 60] s, got {self.stream_window_s}")


@dataclass
class BridgeSummary:
    """What a session did, for the CLI's last line and for the benchmark."""

    decisions: int = 0
    commands_sent: int = 0
    commanding_wall_s: float = 0.0
    commanding_vehicle_s: float = 0.0
    failsafes: list[tuple[float, str]] = field(default_factory=list)
    latencies_ms: list[float] = field(default_factory=list)
    stream_method: str = ""
    first_height_m: float = math.nan
    last_height_m: float = math.nan
    first_vehicle_time_s: float = math.nan
    last_vehicle_time_s: float = math.nan
    ignored_messages: int = 0
    stream_requests: list[tuple[float, str]] = field(default_factory=list)  # re-requests (vehicle time, why)

    @property
    def command_rate_hz(self) -> float:
        """SET_ATTITUDE_TARGET per second of vehicle time while commanding."""
        t = self.commanding_vehicle_s
        return self.commands_sent / t if t > 0 else math.nan

    @property
    def mean_latency_ms(self) -> float:
        return float(np.mean(self.latencies_ms)) if self.latencies_ms else math.nan


class Bridge:
    """Flies ``policy`` on the vehicle behind ``link`` (see the module docstring)."""

    def __init__(
        self,
        link: VehicleLink,
        policy: Policy,
        config: EnvConfig,
        options: BridgeOptions | None = None,
        decision_log: DecisionLog | None = None,
    ) -> None:
        check_measurable(config)
        self.link = link
        self.policy = policy
        self.config = config
        self.options = options or BridgeOptions()
        self.decision_log = decision_log
        self.builder = ObservationBuilder(config.observation, config.memory)
        self.commands = CommandIntegrator(config.actions, config.action_limits())
        self.telemetry = TelemetryCache(self.options.climb_source)
        #: what the commanded bank is about: the body (JSBSim's loop holds Euler roll)
        #: or the wind axes (the point-mass model's bank)
        self.bank_axis = "wind" if config.plant == "pointmass" else "body"
        self.sensor_info = SensorInfo()
        self.streams = StreamWatch(self.options.telemetry_rate_hz, TELEMETRY_MESSAGES, self.options.time_scale,
                                   self.options.stream_window_s)
        self.summary = BridgeSummary()
        self.mode: int | None = None
        self.commanding = False
        self._reasons: list[str] = ["starting"]
        self._last_heartbeat = -math.inf
        self._step = 0
        self._need_reset = True
        self._next_decision_vt = -math.inf
        self._next_send = -math.inf
        self._engaged_since = math.nan
        self._engaged_vt = math.nan
        self._fault: tuple[float, str] | None = None  # (vehicle time it lasts until, reason)
        self._stop = False

    # -- clocks -------------------------------------------------------------------------
    def _scaled(self, wall_s: float) -> float:
        return wall_s / self.options.time_scale

    # -- health -------------------------------------------------------------------------
    def health(self, now: float) -> list[str]:
        """Reasons not to command right now (empty = healthy)."""
        opt = self.options
        reasons = []
        if self._fault is not None:
            until, text = self._fault
            if self.telemetry.vehicle_time_s < until:
                reasons.append(text)
            else:
                self._fault = None
        if now - self._last_heartbeat > self._scaled(opt.heartbeat_timeout_s):
            reasons.append(f"heartbeat lost (> {opt.heartbeat_timeout_s:g} s)")
        if self.mode != GUIDED:
            current = mode_name(self.mode) if self.mode is not None else "unknown mode"
            reasons.append(f"vehicle in {current}, not GUIDED")
        stale = self.telemetry.stale(now, self._scaled(opt.telemetry_timeout_s))
        if stale:
            reasons.append(f"telemetry stale (> {opt.telemetry_timeout_s:g} s): {','.join(stale)}")
        else:
            try:
                values = self.builder.physical(self._sample())
                extra = (self.telemetry.flight_path_rad(), self.telemetry.climb_mps())
            except (KeyError, ValueError) as exc:
                reasons.append(f"telemetry unusable: {exc}")
            else:
                if not (np.all(np.isfinite(values)) and all(math.isfinite(x) for x in extra)):
                    bad = [v for v, x in zip(self.builder.variables, values) if not math.isfinite(x)]
                    reasons.append(f"non-finite observation: {','.join(bad) or 'flight path/climb'}")
        return reasons

    def _set_health(self, reasons: list[str], now: float) -> None:
        if reasons == self._reasons:
            return
        vt = self.telemetry.vehicle_time_s
        mode = mode_name(self.mode) if self.mode is not None else ""
        if reasons:
            text = "; ".join(reasons)
            kind = "failsafe" if self.commanding else "waiting"
            if self.commanding:
                log.warning("failsafe: commands stopped: %s", text)
                self.summary.failsafes.append((vt, text))
                self._stop_commanding(now)
            else:
                log.info("not commanding: %s", text)
            if self.decision_log is not None:
                self.decision_log.event(kind=kind, mono_s=now, vehicle_time_s=vt, mode=mode,
                                        healthy=False, reason=text)
        else:
            log.info("healthy: commanding")
            if self.decision_log is not None:
                self.decision_log.event(kind="resume", mono_s=now, vehicle_time_s=vt, mode=mode,
                                        healthy=True, reason="")
        self._reasons = reasons

    def _stop_commanding(self, now: float) -> None:
        if self.commanding:
            self.summary.commanding_wall_s += now - self._engaged_since
            vt = self.telemetry.vehicle_time_s
            if math.isfinite(vt) and math.isfinite(self._engaged_vt):
                self.summary.commanding_vehicle_s += max(0.0, vt - self._engaged_vt)
        self.commanding = False

    def _sample(self) -> SensorSample:
        """The newest telemetry as the policy's env observed it."""
        return self.telemetry.sample(self.config.observed_velocity, self.bank_axis)

    def _engage(self, now: float) -> None:
        """Start (or restart) commanding from the measured attitude with fresh memory."""
        s = self._sample()
        self.commands.reset(s.bank_rad, s.alpha_rad, 0.0)
        self._need_reset = True
        self._next_decision_vt = -math.inf
        self._next_send = -math.inf
        self._engaged_since = now
        self._engaged_vt = self.telemetry.vehicle_time_s
        self.commanding = True

    # -- messages -------------------------------------------------------------------------
    def _handle(self, msg: Any, now: float) -> None:
        name = msg.get_type()
        if name == "HEARTBEAT":
            if msg.get_srcComponent() == self.link.target_component and self.link.is_fixed_wing_ardupilot(msg):
                self._last_heartbeat = now
                if msg.custom_mode != self.mode and self.mode is not None:
                    log.info("vehicle mode %s -> %s", mode_name(self.mode), mode_name(msg.custom_mode))
                self.mode = int(msg.custom_mode)
        elif name in TELEMETRY_MESSAGES:
            self.telemetry.update(msg, now)
            if math.isnan(self.summary.first_vehicle_time_s):
                self.summary.first_vehicle_time_s = self.telemetry.vehicle_time_s

    # -- control ---------------------------------------------------------------------------
    def _decide(self, now: float) -> None:
        tel = self.telemetry
        sample = self._sample()
        prev = (self.commands.bank_rad, self.commands.alpha_rad, self.commands.sideslip_rad)
        reset = self._need_reset
        obs = self.builder.reset(sample) if reset else self.builder.push(sample)
        info = self.sensor_info(tel, prev, self.bank_axis)  # the env's sensor entries (rule-based controllers)
        action = np.asarray(self.policy(obs, info), dtype=np.float32).reshape(-1)
        try:
            cmd = self.commands.apply(action)
        except ValueError as exc:  # a non-finite action: stop, never send it; retry next step
            self._fault = (tel.vehicle_time_s + self.config.decision_s, f"non-finite action: {exc}")
            self._set_health(self.health(now), now)
            return
        self._need_reset = False
        roll, pitch, gamma = self._send(now, restart=True)
        sent = time.monotonic()
        latency_ms = (sent - tel.newest_arrival_s()) * 1000.0
        self.summary.latencies_ms.append(latency_ms)
        self.summary.decisions += 1
        height = tel.height_m()
        if math.isnan(self.summary.first_height_m):
            self.summary.first_height_m = height
        self.summary.last_height_m = height
        if self.decision_log is not None:
            self.decision_log.decision(
                mono_s=now, vehicle_time_s=tel.vehicle_time_s, mode=mode_name(self.mode or 0), step=self._step,
                obs_reset=reset, sample=sample, height_m=height, gamma_rad=gamma, prev_commands=prev,
                action=action, commands=cmd, roll_target_rad=roll, pitch_target_rad=pitch, latency_ms=latency_ms,
                observation=obs,
            )
        self._step += 1

    def _send(self, now: float, restart: bool = False) -> tuple[float, float, float]:
        """One SET_ATTITUDE_TARGET from the held commands on the current air path;
        returns (roll, pitch, gamma_a)."""
        gamma = self.telemetry.flight_path_rad()
        roll, pitch = attitude_target(self.commands.bank_rad, self.commands.alpha_rad, gamma, self.bank_axis,
                                      roll_now_rad=self.telemetry.roll_rad())
        self.link.send_attitude_target(roll, pitch)
        self.summary.commands_sent += 1
        period = self._scaled(1.0 / self.options.command_rate_hz)
        # keep a steady phase; after a decision (or a stall) restart it from now
        restart = restart or now - self._next_send > period
        self._next_send = now + period if restart else self._next_send + period
        return roll, pitch, gamma

    def _watch_streams(self, now: float) -> None:
        """Re-assert the telemetry rates when another station turned them down; log it."""
        event = self.streams.check(self.telemetry, now)
        if event is None:
            return
        vt = self.telemetry.vehicle_time_s
        if event.kind == "low":
            log.warning("%s", event.text)
            self.link.reassert_streams(self.options.telemetry_rate_hz, TELEMETRY_MESSAGES, self.summary.stream_method)
            self.streams.requested(now)
            self.summary.stream_requests.append((vt, event.text))
        else:
            log.info("%s", event.text)
        if self.decision_log is not None:
            self.decision_log.event(kind="streams", mono_s=now, vehicle_time_s=vt,
                                    mode=mode_name(self.mode) if self.mode is not None else "",
                                    healthy=event.kind == "restored", reason=event.text)

    def stop(self) -> None:
        """Ask :meth:`run` to return after the current iteration (e.g. from a signal)."""
        self._stop = True

    def run(self) -> BridgeSummary:
        """Connect, engage and fly until ``duration_s`` of vehicle time (or :meth:`stop`)."""
        opt = self.options
        hb = self.link.wait_vehicle(opt.connect_timeout_s, opt.target_system)
        start = time.monotonic()
        self._last_heartbeat = start
        self.mode = int(hb.custom_mode)
        self.summary.stream_method = self.link.request_streams(opt.telemetry_rate_hz, TELEMETRY_MESSAGES)
        log.info("telemetry requested at %g Hz via %s", opt.telemetry_rate_hz, self.summary.stream_method)
        self.streams.requested(time.monotonic())
        if self.mode != GUIDED:
            if opt.allow_mode_switch:
                accepted = self.link.set_mode(GUIDED)
                log.info("asked for GUIDED (%s)", "accepted" if accepted else "sent SET_MODE, waiting")
            else:
                log.warning("vehicle in %s: waiting for GUIDED (pass --allow-mode-switch to switch it)",
                            mode_name(self.mode))
        # a bound on the whole session even if the vehicle clock stalls
        wall_limit = None if opt.duration_s is None else start + self._scaled(2.0 * opt.duration_s) + 10.0
        decision_s = self.config.decision_s
        try:
            while not self._stop:
                now = time.monotonic()
                wait = 0.02 if not self.commanding else max(0.0, min(0.02, self._next_send - now))
                for msg in self.link.poll(wait):
                    self._handle(msg, time.monotonic())
                now = time.monotonic()
                self.link.heartbeat_tick()
                self._watch_streams(now)
                reasons = self.health(now)
                self._set_health(reasons, now)
                if not reasons and not self.commanding:
                    self._engage(now)
                vt = self.telemetry.vehicle_time_s
                if self.commanding:
                    if vt >= self._next_decision_vt:
                        self._next_decision_vt = (
                            vt + decision_s if vt - self._next_decision_vt > decision_s
                            else self._next_decision_vt + decision_s
                        )
                        self._decide(now)
                    elif now >= self._next_send:
                        self._send(now)
                if not math.isnan(vt):
                    self.summary.last_vehicle_time_s = vt
                first = self.summary.first_vehicle_time_s
                if opt.duration_s is not None and not math.isnan(first) and vt - first >= opt.duration_s:
                    break
                if wall_limit is not None and now > wall_limit:
                    log.warning("stopping: the vehicle clock did not reach the duration in time")
                    break
        finally:
            self._stop_commanding(time.monotonic())
            self.summary.ignored_messages = self.link.ignored
        return self.summary

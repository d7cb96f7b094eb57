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

At connect the bridge reads the vehicle's attitude limits (ArduPlane's ROLL_LIMIT_DEG,
PTCH_LIM_MAX_DEG, PTCH_LIM_MIN_DEG; :mod:`thermalsoar.hil.connect`) and plans every
target within them as ArduPlane applies them (:func:`thermalsoar.hil.limits.plan_target`):
a policy asking for more flies the nearest target the vehicle accepts, the decision log
states the AoA range still commandable at that bank and flight path, the first such
decision is warned about and all are counted. Nothing beyond the limits is sent.

The telemetry rates are watched (:class:`~thermalsoar.hil.streams.StreamWatch`): when
another ground station turns them down, the bridge asks again and logs it. For the
operator (:mod:`thermalsoar.hil.status`): a status line every ``status_interval_s``,
waiting reported only after the start-up grace, a warning for a time scale that is not
the vehicle's, and one line when a vehicle silent for ``vehicle_gone_s`` ends the session.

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
from typing import Any

import numpy as np

from thermalsoar.envs.actions import CommandIntegrator
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.observation import ObservationBuilder, SensorSample
from thermalsoar.hil.ardupilot import GUIDED, mode_name
from thermalsoar.hil.bridge_config import BridgeOptions, BridgeSummary
from thermalsoar.hil.connect import VehicleLimits, connect_vehicle
from thermalsoar.hil.flightlog import DecisionLog
from thermalsoar.hil.limits import PlannedTarget, plan_target
from thermalsoar.hil.link import VehicleLink
from thermalsoar.hil.policy import Policy, check_measurable
from thermalsoar.hil.sensor_info import SensorInfo
from thermalsoar.hil.status import ClockWatch, OperatorStatus
from thermalsoar.hil.streams import StreamWatch
from thermalsoar.hil.telemetry import TELEMETRY_MESSAGES, TelemetryCache

__all__ = ["Bridge", "BridgeOptions", "BridgeSummary"]

log = logging.getLogger(__name__)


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
        self.bank_axis = config.bank_axis
        self.sensor_info = SensorInfo()
        self.streams = StreamWatch(
            self.options.telemetry_rate_hz, TELEMETRY_MESSAGES, self.options.time_scale, self.options.stream_window_s
        )
        self.summary = BridgeSummary()
        self.vehicle_limits = VehicleLimits()
        self.planned: PlannedTarget | None = None  # the last target sent
        self.status = OperatorStatus(self.options.status_interval_s)
        self.clock = ClockWatch(self.options.time_scale)
        self.mode: int | None = None
        self.commanding = False
        self._reasons: list[str] = ["starting"]
        self._last_heartbeat = -math.inf
        self._last_message = -math.inf  # anything at all from the vehicle
        self._grace_until = math.inf  # start-up: waiting is not reported before this (wall clock)
        self._waiting_told = False
        self._clip_warned = False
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
            if reasons and not self._waiting_told and now >= self._grace_until:  # still waiting after the start-up
                log.info("not commanding: %s", "; ".join(reasons))
                self._waiting_told = True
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
                self._waiting_told = True  # the failsafe line said why; the status line goes on saying it
            elif not self._waiting_told and now >= self._grace_until:
                log.info("not commanding: %s", text)
                self._waiting_told = True
            else:  # at start-up (normal for a moment) or a change while waiting: the status line has it
                log.debug("not commanding: %s", text)
            if self.decision_log is not None:
                self.decision_log.event(kind=kind, mono_s=now, vehicle_time_s=vt, mode=mode, healthy=False, reason=text)
        else:
            log.info("healthy: commanding")
            self._waiting_told = False
            if self.decision_log is not None:
                self.decision_log.event(
                    kind="resume", mono_s=now, vehicle_time_s=vt, mode=mode, healthy=True, reason=""
                )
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
        self._last_message = max(self._last_message, now)  # (a message kept while connecting may be older)
        if name == "HEARTBEAT":
            if msg.get_srcComponent() == self.link.target_component and self.link.is_fixed_wing_ardupilot(msg):
                self._last_heartbeat = max(self._last_heartbeat, now)
                if msg.custom_mode != self.mode and self.mode is not None:
                    log.info("vehicle mode %s -> %s", mode_name(self.mode), mode_name(msg.custom_mode))
                self.mode = int(msg.custom_mode)
        elif name in TELEMETRY_MESSAGES:
            self.telemetry.update(msg, now)
            if math.isnan(self.summary.first_vehicle_time_s):
                self.summary.first_vehicle_time_s = self.telemetry.vehicle_time_s
        elif name == "PARAM_VALUE" and self.vehicle_limits.on_param_value(msg):
            self.summary.limits = self.vehicle_limits.limits
            self._note("limits", now, f"vehicle limits changed: {self.vehicle_limits.limits.describe()}")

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
        planned, gamma = self._send(now, restart=True)
        sent = time.monotonic()
        latency_ms = (sent - tel.newest_arrival_s()) * 1000.0
        self.summary.latencies_ms.append(latency_ms)
        self.summary.decisions += 1
        height = tel.height_m()
        if math.isnan(self.summary.first_height_m):
            self.summary.first_height_m = height
        self.summary.last_height_m = height
        if planned.clipped:
            self.summary.clipped_decisions += 1
            if not self._clip_warned:
                self._clip_warned = True
                log.warning("%s", planned.explain(cmd[0], cmd[1], self.vehicle_limits.limits))
        if self.decision_log is not None:
            self.decision_log.decision(
                mono_s=now,
                vehicle_time_s=tel.vehicle_time_s,
                mode=mode_name(self.mode or 0),
                step=self._step,
                obs_reset=reset,
                sample=sample,
                height_m=height,
                gamma_rad=gamma,
                prev_commands=prev,
                action=action,
                commands=cmd,
                planned=planned,
                latency_ms=latency_ms,
                observation=obs,
            )
        self._step += 1

    def _send(self, now: float, restart: bool = False) -> tuple[PlannedTarget, float]:
        """One SET_ATTITUDE_TARGET from the held commands on the current air path, within
        the vehicle's limits at the attitude measured now; returns (the target, gamma_a)."""
        tel = self.telemetry
        gamma = tel.flight_path_rad()
        planned = plan_target(
            self.commands.bank_rad,
            self.commands.alpha_rad,
            gamma,
            self.bank_axis,
            tel.roll_rad(),
            tel.pitch_rad(),
            self.vehicle_limits.limits,
            self.options.limit_margin_rad,
        )
        self.link.send_attitude_target(planned.roll_rad, planned.pitch_rad)
        self.planned = planned
        self.summary.commands_sent += 1
        self.summary.clipped_commands += int(planned.clipped)
        period = self._scaled(1.0 / self.options.command_rate_hz)
        # keep a steady phase; after a decision (or a stall) restart it from now
        restart = restart or now - self._next_send > period
        self._next_send = now + period if restart else self._next_send + period
        return planned, gamma

    def _watch_streams(self, now: float) -> None:
        """Re-assert the telemetry rates when another station turned them down; log it."""
        if now - self._last_heartbeat > self._scaled(self.options.heartbeat_timeout_s):
            return  # the vehicle is silent: a request would go nowhere (the failsafe has it)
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
            self.decision_log.event(
                kind="streams",
                mono_s=now,
                vehicle_time_s=vt,
                mode=mode_name(self.mode) if self.mode is not None else "",
                healthy=event.kind == "restored",
                reason=event.text,
            )

    def stop(self) -> None:
        """Ask :meth:`run` to return after the current iteration (e.g. from a signal)."""
        self._stop = True

    def _note(self, kind: str, now: float, text: str, warning: bool = False) -> None:
        """A line for the operator and an event row for the log."""
        (log.warning if warning else log.info)("%s", text)
        if self.decision_log is not None:
            self.decision_log.event(
                kind=kind,
                mono_s=now,
                vehicle_time_s=self.telemetry.vehicle_time_s,
                mode=mode_name(self.mode) if self.mode is not None else "",
                healthy=not warning,
                reason=text,
            )

    def _connect(self) -> float | None:
        """Find the vehicle, learn its limits and speed-up, ask for telemetry and GUIDED
        (:func:`~thermalsoar.hil.connect.connect_vehicle`); returns the wall time connected,
        or None when :meth:`stop` came first."""
        connected = connect_vehicle(
            self.link, self.options, self.vehicle_limits, self.summary, self._note, lambda: self._stop
        )
        if connected is None:
            return None
        self.mode, start = connected
        self._last_heartbeat = self._last_message = start
        self.streams.requested(time.monotonic())
        self._grace_until = time.monotonic() + self.options.startup_grace_s
        return start

    def _operator(self, now: float) -> None:
        """The status line when due, and the clock check."""
        vt = self.telemetry.vehicle_time_s
        # the clock is measured from the end of the start-up, when the telemetry flows as asked
        if now >= self._grace_until and (text := self.clock.update(now, vt)) is not None:
            self.summary.time_scale_warnings.append(text)
            self._note("time_scale", now, text, warning=True)
        if not self.status.due(now):
            return
        tel, nan = self.telemetry, math.nan
        try:
            flown = self._sample()
            height, climb, flown_rad = tel.height_m(), tel.climb_mps(), (flown.bank_rad, flown.alpha_rad)
        except (KeyError, ValueError):
            height, climb, flown_rad = nan, nan, (nan, nan)
        commanded = (self.commands.bank_rad, self.commands.alpha_rad) if self.commanding else (nan, nan)
        rates = self.streams.rates(tel, now)
        log.info(
            "%s",
            self.status.line(
                vehicle_time_s=vt,
                mode=mode_name(self.mode) if self.mode is not None else "-",
                reasons=self._reasons,
                height_m=height,
                climb_mps=climb,
                commanded_rad=commanded,
                flown_rad=flown_rad,
                alpha_max_rad=self.planned.alpha_max_rad if self.planned is not None and self.commanding else nan,
                telemetry_hz=min(rates.values()) if rates else nan,
                commands_sent=self.summary.commands_sent,
                failsafes=len(self.summary.failsafes),
                clipped_decisions=self.summary.clipped_decisions,
                decisions=self.summary.decisions,
            ),
        )

    def run(self) -> BridgeSummary:
        """Connect, engage and fly until ``duration_s`` of vehicle time, :meth:`stop`, or
        the vehicle going silent for ``vehicle_gone_s``."""
        opt = self.options
        start = self._connect()
        if start is None:
            self.summary.stop_reason = "stopped before the vehicle answered"
            log.info("stopping: %s", self.summary.stop_reason)
            return self.summary
        # a bound on the whole session even if the vehicle clock stalls
        wall_limit = None if opt.duration_s is None else start + self._scaled(2.0 * opt.duration_s) + 10.0
        decision_s = self.config.decision_s
        try:
            while not self._stop:
                now = time.monotonic()
                wait = 0.02 if not self.commanding else max(0.0, min(0.02, self._next_send - now))
                for msg in self.link.poll(wait):
                    self._handle(msg, getattr(msg, "arrival_s", time.monotonic()))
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
                            vt + decision_s
                            if vt - self._next_decision_vt > decision_s
                            else self._next_decision_vt + decision_s
                        )
                        self._decide(now)
                    elif now >= self._next_send:
                        self._send(now)
                if not math.isnan(vt):
                    self.summary.last_vehicle_time_s = vt
                self._operator(now)
                first = self.summary.first_vehicle_time_s
                if opt.duration_s is not None and not math.isnan(first) and vt - first >= opt.duration_s:
                    self.summary.stop_reason = "duration reached"
                    break
                if now - self._last_message > self._scaled(opt.vehicle_gone_s):
                    self.summary.stop_reason = f"vehicle gone: nothing heard for {opt.vehicle_gone_s:g} s"
                    self._note("stop", now, f"stopping: {self.summary.stop_reason}", warning=True)
                    break
                if wall_limit is not None and now > wall_limit:
                    self.summary.stop_reason = "the vehicle clock did not reach the duration in time"
                    log.warning("stopping: %s", self.summary.stop_reason)
                    break
        finally:
            self._stop_commanding(time.monotonic())
            self.summary.ignored_messages = self.link.ignored
        return self.summary

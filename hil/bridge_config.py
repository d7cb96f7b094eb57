"""What a bridge session is told (:class:`BridgeOptions`) and what it reports
(:class:`BridgeSummary`), apart from the control loop that uses them.

Times are of two kinds, as a companion computer has them: the failsafe timeouts, the
vehicle-gone timeout and the stream window are *vehicle* seconds (wall seconds times
``time_scale``, the SITL speed-up, 1 on a real aircraft), so a SITL at 10x fails safe as
an aircraft would; the operator's status period and the start-up grace are wall
seconds, what a person watching the console sees.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field

import numpy as np

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.validation import check_int, check_number
from thermalsoar.hil.limits import AttitudeLimits

#: exit status of ``thermalsoar fly`` when the vehicle went silent (see ``vehicle_gone_s``)
EXIT_VEHICLE_GONE = 3


@dataclass(frozen=True)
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
    #: vehicle seconds without a single message from the vehicle before the bridge stops
    vehicle_gone_s: float = 10.0
    #: wall seconds between the operator's status lines (0: none)
    status_interval_s: float = 5.0
    #: wall seconds after the stream request in which waiting is not reported (the
    #: telemetry and the mode switch take a moment at every start)
    startup_grace_s: float = 3.0
    #: wall seconds to wait for PARAM_VALUE answers at connect (each of two tries)
    param_timeout_s: float = 1.0
    #: how far inside ArduPlane's limits the targets are planned, so that the attitude
    #: changing before a target arrives leaves the vehicle nothing to clip
    limit_margin_rad: float = math.radians(0.5)

    def __post_init__(self) -> None:
        if not (math.isfinite(self.command_rate_hz) and self.command_rate_hz >= 5.0):
            raise ConfigError(
                f"command_rate_hz must be >= 5 Hz (ArduPlane drops axes after 3 s), got {self.command_rate_hz}"
            )
        check_number("telemetry_rate_hz", self.telemetry_rate_hz, 1.0, 100.0)
        check_number("time_scale", self.time_scale, 0.01, 1000.0)
        check_number("connect_timeout_s", self.connect_timeout_s, 0.0, 86400.0, low_open=True)
        if self.target_system is not None:
            check_int("target_system", self.target_system, 1, 255)
        if self.duration_s is not None:
            check_number("duration_s", self.duration_s, 0.0, math.inf, low_open=True)
        check_number("stream_window_s", self.stream_window_s, 0.5, 60.0)
        check_number("vehicle_gone_s", self.vehicle_gone_s, 0.0, 3600.0, low_open=True)
        if self.vehicle_gone_s <= self.heartbeat_timeout_s:
            raise ConfigError(
                f"vehicle_gone_s must exceed heartbeat_timeout_s ({self.heartbeat_timeout_s} s), "
                f"got {self.vehicle_gone_s}"
            )
        check_number("status_interval_s", self.status_interval_s, 0.0, 3600.0)
        check_number("startup_grace_s", self.startup_grace_s, 0.0, 60.0)
        check_number("param_timeout_s", self.param_timeout_s, 0.05, 10.0)
        check_number("limit_margin_rad", self.limit_margin_rad, 0.0, math.radians(5.0))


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
    limits: AttitudeLimits | None = None  # the vehicle's, as planned within (None before connect)
    limits_source: str = ""  # which parameters they came from, or why the defaults
    vehicle_speedup: float = math.nan  # the vehicle's SIM_SPEEDUP (NaN: it has none)
    time_scale_warnings: list[str] = field(default_factory=list)
    clipped_decisions: int = 0  # decisions whose target the limits changed
    clipped_commands: int = 0  # every SET_ATTITUDE_TARGET so changed
    stop_reason: str = ""

    @property
    def command_rate_hz(self) -> float:
        """SET_ATTITUDE_TARGET per second of vehicle time while commanding."""
        t = self.commanding_vehicle_s
        return self.commands_sent / t if t > 0 else math.nan

    @property
    def mean_latency_ms(self) -> float:
        return float(np.mean(self.latencies_ms)) if self.latencies_ms else math.nan

    @property
    def vehicle_gone(self) -> bool:
        return self.stop_reason.startswith("vehicle gone")

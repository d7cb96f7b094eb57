"""The bridge's start: find the vehicle, learn its attitude limits and its speed-up from
its parameters, ask for telemetry and for GUIDED.

At connect the bridge reads ArduPlane's ``ROLL_LIMIT_DEG``, ``PTCH_LIM_MAX_DEG`` and
``PTCH_LIM_MIN_DEG`` (ArduPlane 4.5 on), or, from a vehicle that has none of them,
``LIM_ROLL_CD``, ``LIM_PITCH_MAX`` and ``LIM_PITCH_MIN`` (centidegrees, 4.4 and older),
and plans every target within them (:func:`thermalsoar.hil.limits.plan_target`). A
vehicle that answers neither is flown within ArduPlane's defaults (45, 20, -25 deg), with
a warning: a stock vehicle has those, and a lower limit set on purpose is not known.
ArduPilot sends a PARAM_VALUE to every link when a ground station changes a parameter,
so a limit raised (or lowered) in flight is taken up at once.

It also reads ``SIM_SPEEDUP``, which ArduPilot's SITL and the project's publish, to check
the bridge's ``--time-scale`` (:func:`thermalsoar.hil.status.time_scale_warning`).
"""

from __future__ import annotations

import logging
import math
import time
from collections.abc import Callable
from typing import TYPE_CHECKING, Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.hil.ardupilot import GUIDED, mode_name
from thermalsoar.hil.limits import LEGACY_LIMIT_PARAMS, LIMIT_PARAMS, AttitudeLimits
from thermalsoar.hil.status import time_scale_warning
from thermalsoar.hil.telemetry import TELEMETRY_MESSAGES

if TYPE_CHECKING:
    from thermalsoar.hil.bridge_config import BridgeOptions, BridgeSummary
    from thermalsoar.hil.link import VehicleLink

log = logging.getLogger(__name__)

SPEEDUP_PARAM = "SIM_SPEEDUP"
DEFAULTS_SOURCE = "ArduPlane's defaults: the vehicle answered none of its limit parameters"


class VehicleLimits:
    """The vehicle's attitude limits as the bridge knows them, and where they came from."""

    def __init__(self) -> None:
        self.values: dict[str, float] = {}
        self.limits = AttitudeLimits()
        self.source = DEFAULTS_SOURCE
        self.speedup = math.nan  # SIM_SPEEDUP; NaN when the vehicle has none

    def read(self, link: Any, timeout_s: float) -> None:
        """Ask the vehicle behind ``link`` (a :class:`~thermalsoar.hil.link.VehicleLink`)."""
        self.values = link.read_params((*LIMIT_PARAMS, SPEEDUP_PARAM), timeout_s)
        self.speedup = self.values.get(SPEEDUP_PARAM, math.nan)
        if not all(n in self.values for n in LIMIT_PARAMS):
            self.values.update(link.read_params(LEGACY_LIMIT_PARAMS, timeout_s))
        self._rebuild()

    def on_param_value(self, msg: Any) -> bool:
        """Take up a PARAM_VALUE the vehicle sent; True when the limits changed."""
        name = str(msg.param_id).split("\x00", 1)[0].strip()
        if name not in LIMIT_PARAMS + LEGACY_LIMIT_PARAMS:
            return False
        before = self.limits
        self.values[name] = float(msg.param_value)
        self._rebuild()
        return self.limits != before

    def _rebuild(self) -> None:
        try:
            limits = AttitudeLimits.from_params(self.values)
        except ConfigError as exc:  # a value outside the documented range: keep the last good limits
            log.warning("ignoring the vehicle's attitude limits: %s", exc)
            return
        if limits is None:
            self.limits, self.source = AttitudeLimits(), DEFAULTS_SOURCE
        elif all(n in self.values for n in LIMIT_PARAMS):
            self.limits, self.source = limits, "read from the vehicle"
        else:
            self.limits, self.source = limits, "read from the vehicle (LIM_ROLL_CD, LIM_PITCH_MAX, LIM_PITCH_MIN)"


def connect_vehicle(
    link: VehicleLink,
    options: BridgeOptions,
    limits: VehicleLimits,
    summary: BridgeSummary,
    note: Callable[..., None],
    stop: Callable[[], bool] | None = None,
) -> tuple[int, float] | None:
    """Wait for the vehicle's heartbeat, read its limits and SIM_SPEEDUP (``note`` tells
    the operator and the log), request the telemetry and, with ``allow_mode_switch``,
    GUIDED. Returns (the vehicle's mode, the wall time its heartbeat came), or None when
    ``stop()`` ended the wait first."""
    hb = link.wait_vehicle(options.connect_timeout_s, options.target_system, stop)
    if hb is None:
        return None
    start = time.monotonic()
    limits.read(link, options.param_timeout_s)
    summary.limits, summary.limits_source, summary.vehicle_speedup = limits.limits, limits.source, limits.speedup
    note(
        "limits",
        start,
        f"vehicle limits {limits.limits.describe()} ({limits.source}); targets are planned within them",
        warning=limits.source == DEFAULTS_SOURCE,
    )
    if (text := time_scale_warning(limits.speedup, options.time_scale)) is not None:
        summary.time_scale_warnings.append(text)
        note("time_scale", start, text, warning=True)
    summary.stream_method = link.request_streams(options.telemetry_rate_hz, TELEMETRY_MESSAGES)
    log.info("telemetry requested at %g Hz via %s", options.telemetry_rate_hz, summary.stream_method)
    mode = int(hb.custom_mode)
    if mode != GUIDED:
        if options.allow_mode_switch:
            accepted = link.set_mode(GUIDED)
            log.info("asked for GUIDED (%s)", "accepted" if accepted else "sent SET_MODE, waiting")
        else:
            log.warning("vehicle in %s: waiting for GUIDED (pass --allow-mode-switch to switch it)", mode_name(mode))
    return mode, start

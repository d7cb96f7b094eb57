"""What the operator sees while the bridge flies: a status line every few seconds, and
the checks of the bridge's time scale against the vehicle's clock.

The status line is one line of text, so a console, a journal or ``tail -f`` shows it as
it is::

    t 35.2 s GUIDED commanding | height 512.3 m, climb +0.62 m/s | bank 30.0/29.8 deg,
    AoA 12.0/11.9 deg (commanded/flown; AoA up to 17.3) | telemetry 10.0 Hz, commands 10.0 Hz
    | failsafes 0 | clipped 0 of 35 decisions

(on one line). Rates are per second of vehicle time. While the bridge does not command,
the reasons take the place of "commanding".

The time scale (``--time-scale``) must equal the SITL's speed-up, or the failsafe
timeouts and the command rate are off by that factor in vehicle time. Two checks:
the vehicle's SIM_SPEEDUP parameter at connect (ArduPilot's SITL and the project's
publish it; an aircraft has none), and, for any vehicle, the rate of its clock
(``time_boot_ms``) against the wall clock once a few seconds have passed.
"""

from __future__ import annotations

import math

from thermalsoar.envs.units import rad_to_deg

#: relative difference between the vehicle clock's rate and the time scale that is reported
CLOCK_TOLERANCE = 0.25
_CLOCK_MIN_WALL_S = 3.0
_SPEEDUP_TOLERANCE = 1e-3


def time_scale_warning(vehicle_speedup: float, time_scale: float) -> str | None:
    """The warning for a SIM_SPEEDUP that differs from the bridge's time scale (None: they
    agree, or the vehicle has no SIM_SPEEDUP)."""
    if not math.isfinite(vehicle_speedup) or vehicle_speedup <= 0.0:
        return None
    if abs(vehicle_speedup - time_scale) <= _SPEEDUP_TOLERANCE * max(vehicle_speedup, time_scale):
        return None
    return (
        f"the vehicle's SIM_SPEEDUP is {vehicle_speedup:g} but the bridge's time scale is {time_scale:g}: "
        f"its failsafe timeouts and command rate are {vehicle_speedup / time_scale:.3g}x off in vehicle time; "
        f"pass --time-scale {vehicle_speedup:g}"
    )


class ClockWatch:
    """Compares how fast the vehicle's clock runs with the time scale, once.

    Args:
        time_scale: vehicle seconds per wall second the bridge assumes.
    """

    def __init__(self, time_scale: float) -> None:
        self.time_scale = time_scale
        self._first: tuple[float, float] | None = None  # (wall, vehicle) of the first stamp
        self.checked = False
        self.rate = math.nan

    def update(self, now_s: float, vehicle_time_s: float) -> str | None:
        """Feed the bridge clock and the vehicle clock; returns a warning once, if due."""
        if self.checked or not math.isfinite(vehicle_time_s):
            return None
        if self._first is None:
            self._first = (now_s, vehicle_time_s)
            return None
        wall0, veh0 = self._first
        if now_s - wall0 < _CLOCK_MIN_WALL_S:
            return None
        self.checked = True
        self.rate = (vehicle_time_s - veh0) / (now_s - wall0)
        if abs(self.rate / self.time_scale - 1.0) <= CLOCK_TOLERANCE:
            return None
        return (
            f"the vehicle's clock runs at {self.rate:.3g}x wall time but the bridge's time scale is "
            f"{self.time_scale:g}: failsafe timeouts and the command rate are off in vehicle time"
        )


class OperatorStatus:
    """Formats the status line and says when the next is due (every ``interval_s`` wall
    seconds; 0: never)."""

    def __init__(self, interval_s: float) -> None:
        self.interval_s = interval_s
        self._next = -math.inf
        self._last: tuple[float, int] | None = None  # (vehicle time, commands sent) at the last line

    def due(self, now_s: float) -> bool:
        if self.interval_s <= 0.0 or now_s < self._next:
            return False
        self._next = now_s + self.interval_s
        return True

    def line(
        self,
        *,
        vehicle_time_s: float,
        mode: str,
        reasons: list[str],
        height_m: float,
        climb_mps: float,
        commanded_rad: tuple[float, float],
        flown_rad: tuple[float, float],
        alpha_max_rad: float,
        telemetry_hz: float,
        commands_sent: int,
        failsafes: int,
        clipped_decisions: int,
        decisions: int,
    ) -> str:
        """One status line; NaN values (telemetry not there yet) print as '-'."""
        if self._last is not None and vehicle_time_s > self._last[0] and not reasons:
            command_hz = (commands_sent - self._last[1]) / (vehicle_time_s - self._last[0])
        else:
            command_hz = math.nan
        self._last = (vehicle_time_s, commands_sent)
        state = "commanding" if not reasons else "waiting: " + "; ".join(reasons)
        (cb, ca), (fb, fa) = commanded_rad, flown_rad
        return (
            f"t {_num(vehicle_time_s, '.1f')} s {mode} {state} | height {_num(height_m, '.1f')} m, "
            f"climb {_num(climb_mps, '+.2f')} m/s | bank {_deg(cb)}/{_deg(fb)} deg, AoA {_deg(ca)}/{_deg(fa)} deg "
            f"(commanded/flown; AoA up to {_deg(alpha_max_rad)}) | telemetry {_num(telemetry_hz, '.1f')} Hz, "
            f"commands {_num(command_hz, '.1f')} Hz | failsafes {failsafes} | "
            f"clipped {clipped_decisions} of {decisions} decisions"
        )


def _num(x: float, spec: str) -> str:
    return format(x, spec) if math.isfinite(x) else "-"


def _deg(x_rad: float) -> str:
    return _num(rad_to_deg(x_rad), ".1f") if math.isfinite(x_rad) else "-"

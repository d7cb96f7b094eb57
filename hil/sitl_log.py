"""The SITL vehicle's state log: one CSV row per log period of simulated time.

Kept apart from the vehicle so the vehicle module holds the mode logic and MAVLink only.
A row has the plant's truth (position, speeds, bank, AoA, the thermal's distance), what
the autopilot held (forced axes, plant commands, Euler targets) and, since the vehicle
clips GUIDED targets to ArduPlane's limits, the targets as received beside those held
(``roll_asked_rad``, ``pitch_asked_rad``, ``target_clipped``). Columns are only ever
added at the end, so readers by name (the replay, the tests) keep working.
"""

from __future__ import annotations

import csv
import math
from pathlib import Path
from typing import TYPE_CHECKING

from thermalsoar.hil import ardupilot as ap

if TYPE_CHECKING:
    from thermalsoar.hil.sitl import SitlVehicle

FIELDS = (
    "time_s",
    "mode",
    "north_m",
    "east_m",
    "height_m",
    "airspeed_mps",
    "climb_mps",
    "bank_rad",
    "alpha_rad",
    "heading_rad",
    "pitch_rad",
    "gamma_rad",
    "wind_north_mps",
    "wind_east_mps",
    "updraft_mps",
    "distance_m",
    "roll_forced",
    "pitch_forced",
    "cmd_bank_rad",
    "cmd_alpha_rad",
    "targets_rx",
    "last_target_rx_s",
    "roll_rad",
    "euler_pitch_rad",
    "yaw_rad",
    "roll_target_rad",
    "pitch_target_rad",
    "beta_rad",
    "roll_asked_rad",
    "pitch_asked_rad",
    "target_clipped",
)


class StateLog:
    """CSV writer of the vehicle's state; flushed on close."""

    def __init__(self, path: str | Path) -> None:
        self.path = Path(path)
        self.path.parent.mkdir(parents=True, exist_ok=True)
        self._file = open(self.path, "w", newline="")  # noqa: SIM115 - closed in close()
        self._writer = csv.writer(self._file)
        self._writer.writerow(FIELDS)

    def write(self, v: SitlVehicle) -> None:
        s = v.state
        cn, ce = v.atmosphere.centre_ne_m(s.height_m, s.time_s)
        t = v.sim_time_s
        guided = v.mode == ap.GUIDED
        self._writer.writerow(
            [
                f"{t:.3f}",
                ap.mode_name(v.mode),
                s.north_m,
                s.east_m,
                s.height_m,
                s.airspeed_mps,
                s.climb_mps,
                s.bank_rad,
                s.alpha_rad,
                s.heading_rad,
                s.pitch_rad,
                s.flight_path_rad,
                s.wind_north_mps,
                s.wind_east_mps,
                s.updraft_mps,
                math.hypot(s.north_m - cn, s.east_m - ce),
                int(guided and t - v.forced_roll[1] < ap.GUIDED_AXIS_TIMEOUT_S),
                int(guided and t - v.forced_pitch[1] < ap.GUIDED_AXIS_TIMEOUT_S),
                v.commands[0],
                v.commands[1],
                v.targets_rx,
                v.last_target_rx_s,
                *v.euler,
                *v.targets,
                s.beta_rad,
                *v.asked,
                int(v.target_clipped),
            ]
        )

    def close(self) -> None:
        if not self._file.closed:
            self._file.close()

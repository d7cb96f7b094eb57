"""Telemetry in: the latest ArduPilot messages -> the env's :class:`SensorSample`.

The bridge keeps the newest copy of each message it needs, stamped with its arrival
time on the bridge's monotonic clock, and builds a sample from them when a decision is
due. Mapping (all SI, angles in radians):

======================  ==============================================================
SensorSample field      source
======================  ==============================================================
airspeed_mps            VFR_HUD.airspeed
climb_mps               VFR_HUD.climb (or -GLOBAL_POSITION_INT.vz with climb_source="gps")
bank_rad                ATTITUDE.roll (Euler roll), or for a point-mass policy the
                        wind-axis bank of ATTITUDE + AOA_SSA (:func:`.attitude.air_path`)
alpha_rad               AOA_SSA.AOA (degrees on the wire)
heading_rad             course of the air-relative velocity, from ATTITUDE (roll, pitch,
                        yaw) and AOA_SSA (AoA, sideslip)
wind_north/east_mps     WIND.direction (where it blows FROM, deg) and WIND.speed
======================  ==============================================================

The heading is not ATTITUDE.yaw: yaw is where the nose points, and in a banked turn at
AoA a the air-relative velocity is about a sin(bank) outside it (10 deg at 15 deg AoA
and 45 deg of bank). The env's theta is the angle of the air-relative velocity against
the wind, so the bridge rotates the measured aerodynamic angles out of the attitude.
The alternative, GPS ground velocity minus the WIND estimate, gives the same course
with a real aircraft's slower, filtered wind estimate in it.

For a policy trained on the point-mass "paper" formulation (``observed_velocity`` =
"ground") the speed is the GPS ground speed, climb included, and the course the GPS
course over the ground, both from GLOBAL_POSITION_INT.vx/vy/vz, as that model observes.

The air-relative flight-path angle (:meth:`TelemetryCache.flight_path_rad`) comes from
the same rotation, not from asin(climb / airspeed): the climb rate includes the updraft,
which would make a glider in a thermal fly an AoA off by about updraft / airspeed.

The cache also measures each message's arrival rate, so the bridge can tell when
another ground station has turned its streams down.

No pymavlink import: the messages are read by attribute, so tests can feed any object
with the same fields.
"""

from __future__ import annotations

import math
from collections import deque
from dataclasses import dataclass
from typing import Any

from thermalsoar.envs.attitude import BANK_AXES, AirPath, air_path
from thermalsoar.envs.observation import SensorSample
from thermalsoar.envs.units import cm_to_m, deg_to_rad, degE7_to_deg, mm_to_m
from thermalsoar.hil.ardupilot import wind_ne_from_direction

#: messages the observation is built from (all must be fresh to command)
TELEMETRY_MESSAGES = ("ATTITUDE", "GLOBAL_POSITION_INT", "VFR_HUD", "WIND", "AOA_SSA")
CLIMB_SOURCES = ("vfr_hud", "gps")
_RATE_HISTORY = 256  # arrivals kept per message for the rate measurement


@dataclass
class _Entry:
    msg: Any
    arrival_s: float


class TelemetryCache:
    """Newest telemetry message of each kind, with its arrival time.

    Args:
        climb_source: "vfr_hud" (VFR_HUD.climb, default) or "gps" (-GLOBAL_POSITION_INT.vz).
    """

    def __init__(self, climb_source: str = "vfr_hud") -> None:
        if climb_source not in CLIMB_SOURCES:
            raise ValueError(f"climb_source must be one of {list(CLIMB_SOURCES)}, got {climb_source!r}")
        self.climb_source = climb_source
        self._latest: dict[str, _Entry] = {}
        self._arrivals: dict[str, deque[float]] = {n: deque(maxlen=_RATE_HISTORY) for n in TELEMETRY_MESSAGES}
        #: vehicle clock (time_boot_ms of ATTITUDE / GLOBAL_POSITION_INT), s; NaN until seen
        self.vehicle_time_s = math.nan

    def update(self, msg: Any, arrival_s: float) -> bool:
        """Store ``msg`` if it is telemetry the bridge uses; returns whether it was."""
        name = msg.get_type()
        if name not in TELEMETRY_MESSAGES:
            return False
        self._latest[name] = _Entry(msg, arrival_s)
        self._arrivals[name].append(arrival_s)
        boot_ms = getattr(msg, "time_boot_ms", None)
        if boot_ms is not None:
            t = boot_ms * 1e-3
            cur = self.vehicle_time_s
            # first stamp, clock moved on, or the vehicle rebooted (clock went far back)
            if math.isnan(cur) or t > cur or t < cur - 5.0:
                self.vehicle_time_s = t
        return True

    def clear(self) -> None:
        self._latest.clear()
        for arrivals in self._arrivals.values():
            arrivals.clear()
        self.vehicle_time_s = math.nan

    def arrivals_within(self, name: str, now_s: float, window_s: float) -> int:
        """How many ``name`` messages arrived in the last ``window_s`` (bridge clock)."""
        return sum(1 for t in self._arrivals[name] if now_s - window_s < t <= now_s)

    # -- freshness ------------------------------------------------------------------------
    def missing(self) -> list[str]:
        return [n for n in TELEMETRY_MESSAGES if n not in self._latest]

    def stale(self, now_s: float, max_age_s: float) -> list[str]:
        """Names of messages never received or older than ``max_age_s``."""
        return [n for n in TELEMETRY_MESSAGES if n not in self._latest or now_s - self._latest[n].arrival_s > max_age_s]

    def newest_arrival_s(self) -> float:
        return max((e.arrival_s for e in self._latest.values()), default=math.nan)

    def message(self, name: str) -> Any | None:
        entry = self._latest.get(name)
        return entry.msg if entry is not None else None

    # -- derived quantities ---------------------------------------------------------------
    def climb_mps(self) -> float:
        if self.climb_source == "gps":
            return -cm_to_m(self._require("GLOBAL_POSITION_INT").vz)
        return float(self._require("VFR_HUD").climb)

    def airspeed_mps(self) -> float:
        return float(self._require("VFR_HUD").airspeed)

    def air_path(self) -> AirPath:
        """Course, flight-path angle and wind-axis bank of the air-relative velocity, from
        ATTITUDE and AOA_SSA (see :func:`thermalsoar.envs.attitude.air_path`)."""
        att = self._require("ATTITUDE")
        aoa = self._require("AOA_SSA")
        return air_path(
            float(att.roll), float(att.pitch), float(att.yaw), deg_to_rad(float(aoa.AOA)), deg_to_rad(float(aoa.SSA))
        )

    def flight_path_rad(self) -> float:
        """Air-relative flight-path angle gamma_a, the path the pitch target is set on."""
        return self.air_path().gamma_rad

    def yaw_rad(self) -> float:
        return float(self._require("ATTITUDE").yaw)

    def roll_rad(self) -> float:
        return float(self._require("ATTITUDE").roll)

    def pitch_rad(self) -> float:
        return float(self._require("ATTITUDE").pitch)

    def height_m(self) -> float:
        """Height above home (GLOBAL_POSITION_INT.relative_alt)."""
        return mm_to_m(self._require("GLOBAL_POSITION_INT").relative_alt)

    def latlon_deg(self) -> tuple[float, float]:
        gpi = self._require("GLOBAL_POSITION_INT")
        return degE7_to_deg(gpi.lat), degE7_to_deg(gpi.lon)

    def sample(self, velocity: str = "air", bank_axis: str = "body") -> SensorSample:
        """The sensor sample of the newest telemetry (KeyError while any is missing).

        ``velocity``: "air" (airspeed and air-relative course) or "ground" (GPS ground
        speed, climb included, and course over the ground), as the policy's env observed.
        ``bank_axis``: "body" (Euler roll, JSBSim's bank) or "wind" (wind-axis bank,
        the point-mass model's)."""
        att = self._require("ATTITUDE")
        wind = self._require("WIND")
        aoa = self._require("AOA_SSA")
        if bank_axis not in BANK_AXES:
            raise ValueError(f"bank_axis must be one of {list(BANK_AXES)}, got {bank_axis!r}")
        wind_n, wind_e = wind_ne_from_direction(float(wind.direction), float(wind.speed))
        path = self.air_path()
        if velocity == "ground":
            gpi = self._require("GLOBAL_POSITION_INT")
            vn, ve, vd = cm_to_m(gpi.vx), cm_to_m(gpi.vy), cm_to_m(gpi.vz)
            speed, course = math.sqrt(vn * vn + ve * ve + vd * vd), math.atan2(ve, vn)
        elif velocity == "air":
            speed, course = self.airspeed_mps(), path.course_rad
        else:
            raise ValueError(f"velocity must be 'air' or 'ground', got {velocity!r}")
        return SensorSample(
            airspeed_mps=speed,
            climb_mps=self.climb_mps(),
            bank_rad=float(att.roll) if bank_axis == "body" else path.bank_rad,
            alpha_rad=deg_to_rad(float(aoa.AOA)),
            heading_rad=course % (2.0 * math.pi),
            wind_north_mps=wind_n,
            wind_east_mps=wind_e,
        )

    def _require(self, name: str) -> Any:
        entry = self._latest.get(name)
        if entry is None:
            raise KeyError(f"no {name} received yet")
        return entry.msg

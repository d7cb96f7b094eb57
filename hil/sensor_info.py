"""The env's sensor entries of ``info`` from MAVLink telemetry.

A policy is called as ``policy(observation, info)``. Trained agents read only the
observation, but a rule-based controller such as ``ardusoar``
(:mod:`thermalsoar.envs.ardusoar`) reads the sensor entries of the env's info
(:data:`thermalsoar.envs.soaring_env.SENSOR_INFO_KEYS`). :class:`SensorInfo` builds the
same entries from the bridge's telemetry, so such a controller flies an aircraft as it
flies the env:

========================  ============================================================
info entry                source
========================  ============================================================
time_s                    the vehicle clock (time_boot_ms)
position_ned_m            GLOBAL_POSITION_INT lat/lon (north/east of the first fix,
                          flat earth) and relative_alt (height above home)
ground_velocity_ned_mps   GLOBAL_POSITION_INT vx, vy, vz
height_m                  GLOBAL_POSITION_INT relative_alt
airspeed_mps, climb_mps   VFR_HUD (climb as the bridge's climb source)
bank_rad, alpha_rad,      the telemetry's air-relative sample (attitude, AOA_SSA)
heading_rad
wind_estimate_ne_mps      WIND
commands_rad              the bridge's held commands
========================  ============================================================
"""

from __future__ import annotations

from typing import Any

from thermalsoar.envs.units import cm_to_m, latlon_to_ne
from thermalsoar.hil.telemetry import TelemetryCache


class SensorInfo:
    """Builds the sensor entries of ``info``; positions are relative to the first fix."""

    def __init__(self) -> None:
        self.origin_deg: tuple[float, float] | None = None

    def __call__(
        self, telemetry: TelemetryCache, commands_rad: tuple[float, float, float], bank_axis: str = "body"
    ) -> dict[str, Any]:
        """The entries of the newest telemetry (KeyError while any message is missing)."""
        lat, lon = telemetry.latlon_deg()
        if self.origin_deg is None:
            self.origin_deg = (lat, lon)
        north, east = latlon_to_ne(lat, lon, *self.origin_deg)
        gpi = telemetry.message("GLOBAL_POSITION_INT")
        sample = telemetry.sample("air", bank_axis)
        height = telemetry.height_m()
        return {
            "time_s": telemetry.vehicle_time_s,
            "position_ned_m": (north, east, -height),
            "ground_velocity_ned_mps": (cm_to_m(gpi.vx), cm_to_m(gpi.vy), cm_to_m(gpi.vz)),
            "height_m": height,
            "airspeed_mps": telemetry.airspeed_mps(),
            "climb_mps": telemetry.climb_mps(),
            "bank_rad": sample.bank_rad,
            "alpha_rad": sample.alpha_rad,
            "heading_rad": sample.heading_rad,
            "wind_estimate_ne_mps": (sample.wind_north_mps, sample.wind_east_mps),
            "commands_rad": tuple(commands_rad),
        }

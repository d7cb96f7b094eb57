"""The env's sensor entries from MAVLink telemetry, and the ardusoar controller flying the
SITL over MAVLink on them."""

from __future__ import annotations

import math
from types import SimpleNamespace

import numpy as np
import pytest

from thermalsoar.envs.soaring_env import SENSOR_INFO_KEYS
from thermalsoar.hil.flightlog import decision_arrays, read_log
from thermalsoar.hil.policy import load_agent
from thermalsoar.hil.sensor_info import SensorInfo
from thermalsoar.hil.telemetry import TelemetryCache

from .conftest import bridge_csv, read_sitl


def message(kind, time_boot_ms=1000, **fields):
    return SimpleNamespace(get_type=lambda: kind, time_boot_ms=time_boot_ms, **fields)


def cache_at(lat_e7: int, lon_e7: int, boot_ms: int) -> TelemetryCache:
    c = TelemetryCache("vfr_hud")
    c.update(message("ATTITUDE", boot_ms, roll=0.3, pitch=0.05, yaw=1.2), 0.0)
    c.update(
        message(
            "GLOBAL_POSITION_INT",
            boot_ms,
            lat=lat_e7,
            lon=lon_e7,
            alt=600_000,
            relative_alt=450_000,
            vx=300,
            vy=1400,
            vz=-50,
            hdg=0,
        ),
        0.0,
    )
    c.update(
        message("VFR_HUD", boot_ms, airspeed=14.2, groundspeed=14.3, heading=80, throttle=0, alt=600.0, climb=0.5), 0.0
    )
    c.update(message("WIND", boot_ms, direction=180.0, speed=3.0, speed_z=0.0), 0.0)
    c.update(message("AOA_SSA", boot_ms, AOA=9.0, SSA=0.0), 0.0)
    return c


def test_the_entries_are_the_envs_sensor_entries() -> None:
    sensors = SensorInfo()
    first = sensors(cache_at(329_000_000, 357_000_000, 1000), (0.1, 0.2, 0.0))
    assert set(first) == set(SENSOR_INFO_KEYS)
    assert first["position_ned_m"] == pytest.approx((0.0, 0.0, -450.0))  # north/east of the first fix
    assert first["ground_velocity_ned_mps"] == pytest.approx((3.0, 14.0, -0.5))
    assert first["wind_estimate_ne_mps"] == pytest.approx((3.0, 0.0), abs=1e-9)  # from the south: to the north
    assert (first["time_s"], first["airspeed_mps"], first["climb_mps"]) == pytest.approx((1.0, 14.2, 0.5))
    later = sensors(cache_at(329_000_000 + 9_000, 357_000_000, 2000), (0.1, 0.2, 0.0))
    assert later["position_ned_m"][0] == pytest.approx(0.0009 * math.pi / 180.0 * 6.35e6, rel=0.01)  # ~100 m north
    policy, config, _ = load_agent("ardusoar")
    assert np.all(np.isfinite(policy(np.zeros(1), later)))


@pytest.mark.slow
def test_ardusoar_flies_the_sitl_over_mavlink_and_climbs(sitl_and_bridge, tmp_path) -> None:
    flight = sitl_and_bridge(95, bridge_duration_s=85, agent="ardusoar")
    out = flight.finish(90, 30)
    assert flight.bridge.returncode == 0, out
    assert len(decision_arrays(read_log(bridge_csv(tmp_path / "logs")))["obs"]) >= 80, out
    veh = read_sitl(tmp_path / "sitl.csv")
    guided = veh["mode"] == "GUIDED"
    climb = (veh["height_m"][-1] - veh["height_m"][guided][0]) / (veh["time_s"][-1] - veh["time_s"][guided][0])
    assert climb > 0.1, climb

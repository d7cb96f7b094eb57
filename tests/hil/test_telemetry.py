"""Telemetry -> SensorSample: the speed and course a policy observes follow its env's
``observed_velocity`` (air-relative for the air formulation and JSBSim, ground-relative
for the paper's formulation)."""

import math
from types import SimpleNamespace

import pytest

from thermalsoar.hil.telemetry import TelemetryCache


def message(kind, **fields):
    return SimpleNamespace(get_type=lambda: kind, time_boot_ms=1000, **fields)


@pytest.fixture
def cache():
    c = TelemetryCache("vfr_hud")
    c.update(message("ATTITUDE", roll=0.3, pitch=0.05, yaw=math.radians(80.0)), 0.0)
    # flying east at 14 m/s over the ground, 1 m/s down, in a 3 m/s wind from the south
    c.update(message("GLOBAL_POSITION_INT", lat=0, lon=0, alt=500_000, relative_alt=500_000,
                     vx=300, vy=1400, vz=100, hdg=0), 0.0)
    c.update(message("VFR_HUD", airspeed=14.2, groundspeed=14.3, heading=80, throttle=0, alt=500.0, climb=-1.0), 0.0)
    c.update(message("WIND", direction=180.0, speed=3.0, speed_z=0.0), 0.0)
    c.update(message("AOA_SSA", AOA=8.0, SSA=0.0), 0.0)
    return c


def test_air_sample_reads_airspeed_and_yaw(cache):
    s = cache.sample()
    assert s.airspeed_mps == pytest.approx(14.2)
    assert s.heading_rad == pytest.approx(math.radians(80.0))
    assert s.alpha_rad == pytest.approx(math.radians(8.0))


def test_ground_sample_reads_gps_speed_and_course(cache):
    s = cache.sample("ground")
    assert s.airspeed_mps == pytest.approx(math.sqrt(3.0**2 + 14.0**2 + 1.0**2))
    assert s.heading_rad == pytest.approx(math.atan2(14.0, 3.0))
    assert s.climb_mps == pytest.approx(-1.0)
    with pytest.raises(ValueError, match="velocity"):
        cache.sample("body")

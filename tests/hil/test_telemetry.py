"""Telemetry -> SensorSample: the speed and course a policy observes follow its env's
``observed_velocity`` (air-relative for the air formulation and JSBSim, ground-relative
for the paper's formulation); the course and the flight path are the air-relative
velocity's, rotated out of the attitude with the measured AoA and sideslip."""

import math
from types import SimpleNamespace

import pytest

from thermalsoar.envs.attitude import euler_from_air_path
from thermalsoar.hil.telemetry import TelemetryCache

# a right turn: air path at course 80 deg, 4 deg down, wind-axis bank 40 deg, AoA 15 deg
COURSE, GAMMA, MU, ALPHA, BETA = (math.radians(x) for x in (80.0, -4.0, 40.0, 15.0, 1.0))
ROLL, PITCH, YAW = euler_from_air_path(COURSE, GAMMA, MU, ALPHA, BETA)


def message(kind, **fields):
    return SimpleNamespace(get_type=lambda: kind, time_boot_ms=1000, **fields)


@pytest.fixture
def cache():
    c = TelemetryCache("vfr_hud")
    c.update(message("ATTITUDE", roll=ROLL, pitch=PITCH, yaw=YAW), 0.0)
    # flying east at 14 m/s over the ground, 1 m/s down, in a 3 m/s wind from the south
    c.update(
        message("GLOBAL_POSITION_INT", lat=0, lon=0, alt=500_000, relative_alt=500_000, vx=300, vy=1400, vz=100, hdg=0),
        0.0,
    )
    c.update(message("VFR_HUD", airspeed=14.2, groundspeed=14.3, heading=80, throttle=0, alt=500.0, climb=-1.0), 0.0)
    c.update(message("WIND", direction=180.0, speed=3.0, speed_z=0.0), 0.0)
    c.update(message("AOA_SSA", AOA=15.0, SSA=1.0), 0.0)
    return c


def test_air_sample_reads_airspeed_and_air_course(cache):
    s = cache.sample()
    assert s.airspeed_mps == pytest.approx(14.2)
    # the nose points into the turn: yaw is several degrees right of the air path
    assert math.degrees(YAW - COURSE) > 4.0
    assert s.heading_rad == pytest.approx(COURSE, abs=1e-9)
    assert s.alpha_rad == pytest.approx(ALPHA)
    assert s.bank_rad == pytest.approx(ROLL)  # Euler roll for a JSBSim policy ...
    assert cache.sample(bank_axis="wind").bank_rad == pytest.approx(MU, abs=1e-9)  # ... wind-axis bank for a point mass
    assert abs(ROLL - MU) > math.radians(0.1)
    # the air-relative flight path, whatever the climb rate says (VFR_HUD.climb -1 m/s)
    assert cache.flight_path_rad() == pytest.approx(GAMMA, abs=1e-9)


def test_ground_sample_reads_gps_speed_and_course(cache):
    s = cache.sample("ground")
    assert s.airspeed_mps == pytest.approx(math.sqrt(3.0**2 + 14.0**2 + 1.0**2))
    assert s.heading_rad == pytest.approx(math.atan2(14.0, 3.0))
    assert s.climb_mps == pytest.approx(-1.0)
    with pytest.raises(ValueError, match="velocity"):
        cache.sample("body")

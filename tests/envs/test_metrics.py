import math

import pytest

from thermalsoar.envs.aero import nominal_glider, vulture_glider
from thermalsoar.envs.atmosphere import ThermalConfig
from thermalsoar.envs.metrics import efficiency_bounds, steady_turn, summarize_episode


def test_nominal_bounds_match_the_paper():
    b = efficiency_bounds(nominal_glider(), ThermalConfig())
    assert -0.78 <= b.v_base_mps <= -0.73  # paper: -0.75
    assert 0.69 <= b.v_opt_mps <= 0.76  # paper: 0.72
    assert math.degrees(b.glide.alpha_rad) == pytest.approx(6.0, abs=0.5)
    assert math.degrees(b.circle.bank_rad) == pytest.approx(31.5, abs=1.5)
    assert math.degrees(b.circle.alpha_rad) == pytest.approx(13.75, abs=1.0)
    assert b.circle.radius_m == pytest.approx(27.0, abs=1.5)
    assert b.eta(b.v_base_mps) == pytest.approx(0.0)
    assert b.eta(b.v_opt_mps) == pytest.approx(1.0)


def test_bounds_follow_the_thermal_and_glider():
    weak = efficiency_bounds(nominal_glider(), ThermalConfig(w_star_mps=3.0))
    strong = efficiency_bounds(nominal_glider(), ThermalConfig(w_star_mps=9.0))
    assert weak.v_opt_mps < 0.72 < strong.v_opt_mps
    assert weak.v_base_mps == pytest.approx(strong.v_base_mps)
    vulture = efficiency_bounds(vulture_glider(), ThermalConfig())
    assert vulture.v_base_mps < -0.75  # lower aspect ratio sinks faster in straight glide


def test_steady_turn_classic_mistake_guard():
    v, gamma, vz, radius = steady_turn(nominal_glider(), math.radians(30.0), math.radians(10.0))
    cl, cd, _ = nominal_glider().coefficients(math.radians(10.0))
    assert math.sin(math.atan(math.tan(gamma))) == pytest.approx(math.sin(gamma))
    assert math.tan(gamma) == pytest.approx(-(cd / cl) / math.cos(math.radians(30.0)))
    assert radius == pytest.approx(37.0, rel=0.02)


def test_episode_summary():
    b = efficiency_bounds(nominal_glider(), ThermalConfig())
    s = summarize_episode([500, 501, 503], [100, 70, 50], [0, 1, 2], b, 3.0, "time_limit", 1.5)
    assert s.mean_climb_mps == pytest.approx(1.5)
    assert s.time_in_thermal_frac == pytest.approx(1.0)
    assert s.mean_distance_m == pytest.approx(60.0)
    assert s.eta == pytest.approx(b.eta(1.5))

"""The scenario's own bound: the best circle held over the ground around a standing core."""

from __future__ import annotations

import math

import pytest

from thermalsoar.envs.aero import vulture_glider
from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.held_circle import best_held_circle, scenario_bounds
from thermalsoar.envs.metrics import best_circle
from thermalsoar.envs.scenarios import scenario_options


def test_in_still_air_the_held_circle_is_v_opt_s_steady_circle():
    glider, thermal = vulture_glider(), ThermalConfig()
    held, steady = best_held_circle(glider, thermal, 0.0), best_circle(glider, thermal)
    assert held.climb_mps == pytest.approx(steady.climb_mps, abs=1e-3)
    assert held.radius_m == pytest.approx(steady.radius_m, rel=0.02)
    assert held.max_bank_rad == pytest.approx(held.min_bank_rad, abs=1e-6)  # one bank all round


def test_wind_makes_the_held_circle_bank_harder_downwind_and_climb_less():
    glider, thermal = vulture_glider(), ThermalConfig()
    calm, windy = best_held_circle(glider, thermal, 0.0), best_held_circle(glider, thermal, 6.0)
    assert windy.max_bank_rad - windy.min_bank_rad > math.radians(20)  # upwind shallow, downwind steep
    assert windy.max_bank_rad <= math.radians(50) + 1e-9
    assert 0.005 < calm.climb_mps - windy.climb_mps < 0.1
    with pytest.raises(ConfigError, match="wind_mps"):
        best_held_circle(glider, thermal, math.nan)


def test_in_the_windy_plume_the_circle_follows_the_leaning_core_as_it_climbs():
    cfg = EnvConfig(glider="vulture", dynamics="air", **scenario_options("windy-plume"))
    (held,) = scenario_bounds(cfg, [4.0])
    lean = Atmosphere(cfg.thermal(), 4.0).lean
    assert held.drift_mps == pytest.approx(lean * held.climb_mps, abs=2e-3)
    assert 0.0 < held.drift_mps < held.wind_mps  # the air blows through the circle faster than it moves

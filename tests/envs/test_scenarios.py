"""The named physical scenario: its core line, and what a constant-command circle does in it."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs.atmosphere import MOUNTAIN_UPDRAFT_FACTOR, Atmosphere
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.controllers import circling_controller
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.scenarios import scenario_options
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.episodes import run_episode


def test_the_windy_plume_leans_downwind_from_a_ground_source():
    cfg = EnvConfig(**scenario_options("windy-plume"))
    for u in (0.0, 3.0, 6.0):
        atm = Atmosphere(cfg.thermal(), u)
        for t in (0.0, 100.0):  # anchored: the same at every time
            n, e = atm.centre_ne_m(500.0, t)
            assert n == pytest.approx(500.0 * u / (MOUNTAIN_UPDRAFT_FACTOR * 5.0)) and e == 0.0
        assert atm.centre_ne_m(0.0, 0.0)[0] == pytest.approx(0.0)
    wind = Atmosphere(cfg.thermal(), 3.0).wind_ned_mps(
        np.array([0.0, 0.0]), np.array([0.0, 0.0]), np.array([100.0, 500.0]), 0.0
    )
    assert wind[1, 0] == pytest.approx(3.0) and wind[0, 0] == pytest.approx(3.0 * 0.2 ** (1 / 7))
    with pytest.raises(ConfigError, match="windy-plume"):
        scenario_options("windy")


@pytest.mark.parametrize("plant", ["pointmass", pytest.param("jsbsim", marks=pytest.mark.slow)])
def test_a_constant_circle_stays_in_the_plume_at_u0_and_leaves_it_at_u4(plant):
    options = {**scenario_options("windy-plume"), "plant": plant, "episode_s": 120.0}
    if plant == "pointmass":
        options["dynamics"] = "air"
    env = ThermalSoaringEnv(**options)
    controller = circling_controller(30.0, 10.0)
    final = {}
    for wind in (0.0, 4.0):
        lean_n = 500.0 * wind / (MOUNTAIN_UPDRAFT_FACTOR * 5.0)
        start = {"north_m": lean_n + 30.0, "east_m": 0.0, "heading_rad": math.pi / 2}
        summary, tr = run_episode(env, controller, 0, {"wind_mps": wind, "start": start})
        final[wind] = (tr["distance_m"][-1], float(env.atmosphere.thermal_radius_m(tr["height_m"][-1])), summary)
    d0, r0, s0 = final[0.0]
    d4, r4, s4 = final[4.0]
    assert d0 < r0 and s0["mean_climb_mps"] > 0.2
    assert d4 > r4 and s4["mean_climb_mps"] < 0.0

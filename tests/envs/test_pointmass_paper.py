"""The paper's point-mass formulation ("paper"), against figures measured on the paper's
published simulator (MicroFlightLab/RLGlidingProject_2024, nominal glider, w* 5, z* 2000,
commands held constant), and what makes the wind matter in it and not in "air"."""

import math

import numpy as np
import pytest

from thermalsoar.envs.aero import nominal_glider
from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.envs.pointmass import PointMassPlant
from thermalsoar.envs.pointmass_batch import PointMassBatch

STILL = ThermalConfig(w_star_mps=0.0)
r = math.radians


def flight(dynamics, wind_mps, heading_rad, bank_deg, alpha_deg, seconds, thermal=STILL, north_m=0.0, step_s=1.0):
    """The paper's reset (V 15 m/s, gamma +5 deg, 500 m) and constant commands."""
    plant = PointMassPlant(nominal_glider(), dynamics=dynamics)
    start = InitialCondition(
        north_m=north_m,
        height_m=500.0,
        airspeed_mps=15.0,
        flight_path_rad=r(5.0),
        heading_rad=heading_rad,
        bank_rad=r(bank_deg),
        alpha_rad=r(alpha_deg),
    )
    states = [plant.reset(start, Atmosphere(thermal, wind_mps))]
    plant.set_commands(r(bank_deg), r(alpha_deg))
    for _ in range(round(seconds / step_s)):
        states.append(plant.advance(step_s))
        if states[-1].ground_contact:
            break
    return states


def test_straight_still_air_glide_sinks_as_the_papers_code():
    s = flight("paper", 0.0, 0.0, 0.0, 6.0, 300.0)[-1]
    assert s.climb_mps == pytest.approx(-0.759, abs=0.03)
    assert math.degrees(s.aero_alpha_rad) == pytest.approx(6.0, abs=0.01)


def test_tailwind_raises_the_aerodynamic_angle_of_attack():
    s = flight("paper", 3.0, 0.0, 0.0, 6.0, 300.0)[-1]  # heading north = downwind
    assert math.degrees(s.aero_alpha_rad) == pytest.approx(6.43, abs=0.1)
    assert s.airspeed_mps == pytest.approx(16.03, abs=0.05)
    assert s.ground_speed_mps > s.airspeed_mps


def test_headwind_glide_at_the_same_commands_is_unstable_and_ends_on_the_ground():
    plant = PointMassPlant(nominal_glider(), dynamics="paper")
    plant.reset(
        InitialCondition(
            height_m=500.0, airspeed_mps=15.0, flight_path_rad=r(5.0), heading_rad=math.pi, alpha_rad=r(6.0)
        ),
        Atmosphere(STILL, 3.0),
    )
    plant.set_commands(0.0, r(6.0))
    looped = False
    for _ in range(600):
        s = plant.advance(0.1)
        looped |= s.pitch_loop
        if s.ground_contact:
            break
    assert looped
    assert s.ground_contact and s.time_s < 60.0


def test_circle_near_the_core_climbs_as_the_papers_code_and_meets_a_higher_aoa():
    # The published code integrates 0.99 s per decision: its "120 s" are 118.8 s of flight.
    states = flight("paper", 0.0, math.pi / 2, 30.0, 10.0, 118.8, thermal=ThermalConfig(), north_m=20.0, step_s=0.99)
    climb = (states[-1].height_m - states[0].height_m) / (states[-1].time_s - states[0].time_s)
    assert climb == pytest.approx(0.69, abs=0.03)
    core_aoa = np.mean([math.degrees(s.aero_alpha_rad) for s in states[60:]])
    assert core_aoa == pytest.approx(19.0, abs=0.5)  # the updraft adds about w cos(sigma) / V_a
    air = flight("air", 0.0, math.pi / 2, 30.0, 10.0, 118.8, thermal=ThermalConfig(), north_m=20.0, step_s=0.99)
    air_climb = (air[-1].height_m - air[0].height_m) / (air[-1].time_s - air[0].time_s)
    assert air_climb == pytest.approx(0.57, abs=0.03)


@pytest.mark.parametrize("dynamics", ["paper", "air"])
def test_steady_glide_depends_on_wind_and_heading_only_in_paper(dynamics):
    """No thermal: in "air" a 3 m/s wind changes nothing about the glide, whatever the
    heading; in "paper" the downwind glide meets a higher AoA and flies slower, and the
    upwind one at the same commands is unstable and loops in pitch."""
    calm = flight(dynamics, 0.0, 0.0, 0.0, 6.0, 300.0)[-1]
    downwind = flight(dynamics, 3.0, 0.0, 0.0, 6.0, 300.0)[-1]
    upwind = flight(dynamics, 3.0, math.pi, 0.0, 6.0, 300.0)
    glide = (calm.airspeed_mps, calm.aero_alpha_rad, calm.climb_mps)
    if dynamics == "air":
        for s in (downwind, upwind[-1]):
            assert (s.airspeed_mps, s.aero_alpha_rad, s.climb_mps) == pytest.approx(glide, abs=1e-9)
    else:
        assert downwind.airspeed_mps < calm.airspeed_mps - 0.3
        assert downwind.aero_alpha_rad > calm.aero_alpha_rad + r(0.3)
        assert any(s.pitch_loop for s in upwind if s.time_s < 60.0)


@pytest.mark.parametrize("dynamics", ["air"])
def test_constant_command_circle_drifts_out_of_an_anchored_thermal(dynamics):
    """The glider must fly against the air to stay over a fixed source: at u = 0 the
    circle stays in the core, at u = 4 m/s it drifts out. (In "paper" a constant-command
    circle is a circle over the ground; there it is the drifting thermal it leaves.)"""
    distances = {}
    for wind in (0.0, 4.0):
        thermal = ThermalConfig(drift="anchored")
        atm = Atmosphere(thermal, wind)
        states = flight(dynamics, wind, math.pi / 2, 30.0, 12.0, 120.0, thermal=thermal, north_m=20.0)
        distances[wind] = [math.hypot(s.north_m - atm.centre_ne_m(s.height_m, s.time_s)[0], s.east_m) for s in states]
    radius = float(Atmosphere(ThermalConfig(), 0.0).thermal_radius_m(500.0))
    assert max(distances[0.0]) < 0.6 * radius
    assert distances[4.0][-1] > radius


@pytest.mark.parametrize("dynamics", ["paper", "air"])
def test_batch_flies_every_glider_exactly_as_a_single_plant(dynamics):
    thermal = ThermalConfig(gust_std_mps=1.0, gust_period_s=7.3, drift="wind", wind_profile="power")
    n = 5
    batch = PointMassBatch(nominal_glider(), n, dynamics=dynamics)
    plants = [PointMassPlant(nominal_glider(), dynamics=dynamics) for _ in range(n)]
    for i in range(n):
        ic = InitialCondition(north_m=15.0 * i, east_m=5.0, heading_rad=1.3 * i, bank_rad=0.3, alpha_rad=0.2)
        plants[i].reset(ic, Atmosphere(thermal, 0.7 * i, rng=np.random.default_rng(i)))
        batch.reset(i, ic, Atmosphere(thermal, 0.7 * i, rng=np.random.default_rng(i)))
    for k in range(60):
        bank = 0.6 * np.sin(0.2 * k + np.arange(n))
        batch.set_commands(bank, np.full(n, 0.2), np.zeros(n))
        for i in range(n):
            plants[i].set_commands(bank[i], 0.2)
        rows = batch.advance(1.0)
        for i in range(n):
            assert rows.row(i) == plants[i].advance(1.0)


def test_bad_formulation_names_the_option():
    with pytest.raises(ConfigError, match="dynamics"):
        PointMassPlant(dynamics="ground")
    with pytest.raises(ConfigError, match="dynamics"):
        PointMassBatch(n=2, dynamics="ground")

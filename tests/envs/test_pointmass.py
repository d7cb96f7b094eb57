import math

import numpy as np
import pytest

from thermalsoar.envs.aero import G_MPS2, glider_preset, nominal_glider, vulture_glider
from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.envs.pointmass import PointMassPlant

STILL = ThermalConfig(w_star_mps=0.0)


def settle(plant, bank_deg, alpha_deg, seconds=120.0, **ic):
    start = InitialCondition(height_m=1500.0, bank_rad=math.radians(bank_deg), alpha_rad=math.radians(alpha_deg), **ic)
    plant.reset(start, Atmosphere(STILL, 0.0))
    for _ in range(int(seconds)):
        state = plant.advance(1.0)
    return state


def test_presets():
    nominal, vulture = nominal_glider(), vulture_glider()
    assert nominal.wing_area_m2 == pytest.approx(0.390625)
    assert vulture.wing_area_m2 == pytest.approx(0.87)
    assert vulture.mass_kg == 7.75
    assert 2.5 <= vulture.span_m <= 2.7
    with pytest.raises(ConfigError, match="glider"):
        glider_preset("albatross")


def test_straight_glide_steady_state_matches_design_notes():
    s = settle(PointMassPlant(nominal_glider()), 0.0, 6.0)
    assert s.airspeed_mps == pytest.approx(16.4, rel=0.02)
    assert s.climb_mps == pytest.approx(-0.755, rel=0.02)


def test_steady_turn_matches_design_notes():
    plant = PointMassPlant(nominal_glider())
    s = settle(plant, 30.0, 10.0)
    assert s.airspeed_mps == pytest.approx(14.5, rel=0.02)
    assert s.climb_mps == pytest.approx(-1.02, rel=0.02)
    # radius from the turn rate over the next 10 s
    chi0 = plant.integrated_state[5]
    plant.advance(10.0)
    rate = (plant.integrated_state[5] - chi0) / 10.0
    radius = s.airspeed_mps * math.cos(s.flight_path_rad) / rate
    assert radius == pytest.approx(37.0, rel=0.02)
    assert rate > 0.0  # positive bank turns right: heading from north grows


def test_total_energy_never_rises_in_still_air():
    plant = PointMassPlant(nominal_glider())
    plant.reset(InitialCondition(height_m=800.0, airspeed_mps=20.0), Atmosphere(STILL, 0.0))
    rng = np.random.default_rng(1)
    m = plant.glider.mass_kg
    energy = [m * G_MPS2 * 800.0 + 0.5 * m * 20.0**2]
    for _ in range(150):
        plant.set_commands(math.radians(rng.uniform(-50, 50)), math.radians(rng.uniform(-2, 20)))
        s = plant.advance(1.0)
        energy.append(m * G_MPS2 * s.height_m + 0.5 * m * s.airspeed_mps**2)
    assert np.all(np.diff(energy) <= 1e-9)
    assert energy[-1] < energy[0]


def test_constant_bank_circle_centred_in_a_still_air_thermal_climbs():
    glider = vulture_glider()
    bank, alpha = math.radians(30.0), math.radians(12.0)
    # start on the circle the glider will fly, centred on the thermal
    plant = PointMassPlant(glider)
    s = settle(plant, 30.0, 12.0, seconds=30.0)
    radius = s.airspeed_mps**2 * math.cos(s.flight_path_rad) / (G_MPS2 * math.tan(bank))
    start = InitialCondition(
        north_m=radius,
        east_m=0.0,
        height_m=500.0,
        airspeed_mps=s.airspeed_mps,
        flight_path_rad=s.flight_path_rad,
        heading_rad=math.pi / 2,
        bank_rad=bank,
        alpha_rad=alpha,
    )
    plant.reset(start, Atmosphere(ThermalConfig(), 0.0))
    s = plant.advance(120.0)
    assert (s.height_m - 500.0) / 120.0 > 0.5
    assert math.hypot(s.north_m, s.east_m) == pytest.approx(radius, rel=0.1)


def test_crash_is_detected_at_the_ground():
    plant = PointMassPlant(nominal_glider())
    plant.reset(InitialCondition(height_m=5.0, flight_path_rad=-0.3), Atmosphere(STILL, 0.0))
    s = plant.advance(10.0)
    assert s.ground_contact and s.height_m <= 0.0
    assert s.time_s < 10.0  # stopped at the event


def test_a_loop_in_pitch_is_detected():
    plant = PointMassPlant(nominal_glider())
    plant.reset(
        InitialCondition(height_m=500.0, airspeed_mps=30.0, flight_path_rad=0.0, alpha_rad=math.radians(30.0)),
        Atmosphere(STILL, 0.0),
    )
    s = plant.advance(10.0)
    assert s.pitch_loop
    assert s.time_s < 10.0


def test_wind_jump_keeps_ground_velocity():
    atm = Atmosphere(
        ThermalConfig(w_star_mps=0.0, gust_std_mps=2.0, gust_period_s=1.0), 3.0, rng=np.random.default_rng(5)
    )
    plant = PointMassPlant(nominal_glider())
    plant.reset(InitialCondition(height_m=900.0, airspeed_mps=16.43, flight_path_rad=-0.046), atm)
    prev = plant.advance(0.9)
    after = plant.advance(0.2)  # crosses the gust change at t = 1 s
    assert atm.horizontal_wind_mps(0.5) != atm.horizontal_wind_mps(1.05)
    assert after.vel_north_mps == pytest.approx(prev.vel_north_mps, abs=0.05)
    assert after.airspeed_mps != pytest.approx(prev.airspeed_mps, abs=0.05)


def test_bad_step_and_commands_are_rejected():
    with pytest.raises(ConfigError, match="step_s"):
        PointMassPlant(step_s=0.0)
    plant = PointMassPlant()
    with pytest.raises(ValueError, match="finite"):
        plant.set_commands(float("nan"), 0.1)
    with pytest.raises(RuntimeError, match="reset"):
        plant.advance(1.0)

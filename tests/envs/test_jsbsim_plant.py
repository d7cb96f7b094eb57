"""The JSBSim plant: interface, thermal in JSBSim's wind (both paths, every drift mode
and wind profile), climbing in a thermal, leaving an anchored one in wind, divergence,
ground contact, pitch loops and configuration errors."""

from __future__ import annotations

import math
from typing import Any

import numpy as np
import pytest

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import (
    AircraftLoadError,
    ConfigError,
    PlantDivergedError,
    PropertyError,
)
from thermalsoar.envs.jsbsim_plant import JSBSimPlant
from thermalsoar.envs.jsbsim_properties import resolve_properties
from thermalsoar.envs.plant import InitialCondition

STILL_AIR = ThermalConfig(centre_start_ne_m=(1e5, 1e5))


def circling_start(radius_m: float = 25.0, bank_deg: float = 30.0) -> InitialCondition:
    """West of the thermal's start, heading north, banked right: a circle around it."""
    return InitialCondition(
        north_m=0.0,
        east_m=-radius_m,
        height_m=500.0,
        airspeed_mps=12.0,
        flight_path_rad=math.radians(-5.0),
        heading_rad=0.0,
        bank_rad=math.radians(bank_deg),
        alpha_rad=math.radians(12.0),
    )


@pytest.fixture(scope="module")
def plant() -> JSBSimPlant:
    return JSBSimPlant()


def test_reset_state_matches_initial_condition(plant: JSBSimPlant) -> None:
    ic = InitialCondition(
        north_m=30.0,
        east_m=-40.0,
        height_m=600.0,
        airspeed_mps=14.0,
        heading_rad=1.0,
        bank_rad=math.radians(20.0),
        alpha_rad=math.radians(7.0),
        time_s=15.0,
    )
    s = plant.reset(ic, Atmosphere(ThermalConfig(), wind_mps=2.0))
    assert plant.name == "jsbsim"
    assert s.time_s == pytest.approx(15.0)
    assert (s.north_m, s.east_m, s.height_m) == pytest.approx((30.0, -40.0, 600.0), abs=1e-3)
    assert s.airspeed_mps == pytest.approx(14.0, abs=1e-6)
    assert s.heading_rad == pytest.approx(1.0, abs=3e-3)
    assert s.flight_path_rad == pytest.approx(ic.flight_path_rad, abs=3e-3)
    assert s.bank_rad == pytest.approx(ic.bank_rad, abs=3e-3)
    assert s.alpha_rad == pytest.approx(ic.alpha_rad, abs=3e-3)
    assert abs(s.beta_rad) < 3e-3
    assert s.wind_north_mps == pytest.approx(2.0)
    # ground velocity = air velocity + wind
    assert s.vel_north_mps == pytest.approx(14.0 * math.cos(ic.flight_path_rad) * math.cos(1.0) + 2.0, abs=1e-6)
    assert not s.ground_contact and not s.pitch_loop
    s2 = plant.advance(1.0)
    assert s2.time_s == pytest.approx(16.0)


@pytest.mark.parametrize("source", ["xml", "python"])
@pytest.mark.parametrize("gust_std", [0.0, 1.5])
def test_wind_in_jsbsim_matches_atmosphere(source: str, gust_std: float) -> None:
    atm = Atmosphere(
        ThermalConfig(gust_std_mps=gust_std, gust_period_s=5.0, lean_m_per_m=0.05),
        wind_mps=3.0,
        rng=np.random.default_rng(3),
    )
    plant = JSBSimPlant(thermal_source=source)
    plant.reset(circling_start(), atm)
    plant.set_commands(math.radians(30.0), math.radians(12.0))
    worst = 0.0
    for _ in range(60):
        s = plant.advance(0.5 + 1.0 / 120.0)
        if gust_std > 0.0 and s.time_s % 5.0 < 3.5 / 120.0:
            continue  # JSBSim applies a new gust at most 3 FDM steps late
        ref = atm.wind_ned_mps(s.north_m, s.east_m, s.height_m, s.time_s)
        got = np.array([s.wind_north_mps, s.wind_east_mps, s.wind_down_mps])
        err = float(np.max(np.abs(got - ref)))
        # JSBSim applies the wind written during a step at the next one: the error is
        # the change of the air over the glider's 1/120 s of flight.
        worst = max(worst, err)
        assert err < 0.02, (s.time_s, got, ref)
    assert abs(s.updraft_mps) > 0.5  # it really flew in the thermal
    print(f"{source} gusts={gust_std}: max wind error {worst:.4f} m/s")


#: thermals whose drift or wind profile differ from the default drifting, uniform one:
#: (ThermalConfig options, start time s). Reference heights away from the flight's
#: 500 m and strong exponents make a profile the XML ignored show up as a wind error
#: of 0.9-1.1 m/s; a start time away from 0 checks the drift offset of a "speed" thermal.
NEW_THERMALS: dict[str, tuple[dict[str, Any], float]] = {
    "anchored": ({"drift": "anchored"}, 0.0),
    "mountain": ({"drift": "mountain"}, 0.0),
    "speed": ({"drift": "speed", "drift_speed_mps": -1.5, "lean_m_per_m": 0.05}, 12.5),
    "power": ({"wind_profile": "power", "wind_ref_height_m": 150.0, "wind_profile_exponent": 0.25}, 0.0),
    "log": ({"wind_profile": "log", "wind_ref_height_m": 100.0, "roughness_length_m": 0.5}, 0.0),
    "gusts+speed": ({"drift": "speed", "drift_speed_mps": 2.0, "gust_std_mps": 1.5, "gust_period_s": 5.0}, 0.0),
    "gusts+anchored": ({"drift": "anchored", "gust_std_mps": 1.5, "gust_period_s": 5.0}, 7.0),
    "gusts+mountain+power": (
        {
            "drift": "mountain",
            "wind_profile": "power",
            "wind_ref_height_m": 200.0,
            "gust_std_mps": 1.0,
            "gust_period_s": 5.0,
        },
        0.0,
    ),
}


def centred_circling_start(atm: Atmosphere, time_s: float, radius_m: float = 25.0) -> InitialCondition:
    """:func:`circling_start` moved to the centre line at the start height and time (a
    mountain thermal's centre at 500 m is hundreds of metres downwind of its base)."""
    ic = circling_start(radius_m)
    cn, ce = atm.centre_ne_m(ic.height_m, time_s)
    return InitialCondition(
        north_m=ic.north_m + cn,
        east_m=ic.east_m + ce,
        height_m=ic.height_m,
        airspeed_mps=ic.airspeed_mps,
        flight_path_rad=ic.flight_path_rad,
        heading_rad=ic.heading_rad,
        bank_rad=ic.bank_rad,
        alpha_rad=ic.alpha_rad,
        time_s=time_s,
    )


@pytest.mark.parametrize("source", ["xml", "python"])
@pytest.mark.parametrize("case", list(NEW_THERMALS))
def test_wind_in_jsbsim_matches_atmosphere_for_drifts_and_profiles(source: str, case: str) -> None:
    options, t0 = NEW_THERMALS[case]
    wind_mps = 3.0
    atm = Atmosphere(ThermalConfig(**options), wind_mps=wind_mps, rng=np.random.default_rng(3))
    # Today's thermal (drifting with a uniform wind, the configured lean only), with the
    # same gusts: the air the plant would fly in if it ignored the new options.
    plain_options = {k: v for k, v in options.items() if k in ("lean_m_per_m", "gust_std_mps", "gust_period_s")}
    plain = Atmosphere(ThermalConfig(**plain_options), wind_mps=wind_mps, rng=np.random.default_rng(3))
    gusty = atm.config.gust_std_mps > 0.0
    plant = JSBSimPlant(thermal_source=source)
    plant.reset(centred_circling_start(atm, t0), atm)
    plant.set_commands(math.radians(30.0), math.radians(12.0))
    worst = contrast = updraft = 0.0
    for _ in range(60):
        s = plant.advance(0.5 + 1.0 / 120.0)
        if gusty and s.time_s % atm.config.gust_period_s < 3.5 / 120.0:
            continue  # JSBSim applies a new gust at most 3 FDM steps late
        ref = atm.wind_ned_mps(s.north_m, s.east_m, s.height_m, s.time_s)
        got = np.array([s.wind_north_mps, s.wind_east_mps, s.wind_down_mps])
        err = float(np.max(np.abs(got - ref)))
        worst = max(worst, err)
        assert err < 0.02, (case, s.time_s, got, ref)
        alt = plain.wind_ned_mps(s.north_m, s.east_m, s.height_m, s.time_s)
        contrast = max(contrast, float(np.max(np.abs(alt - ref))))
        updraft = max(updraft, -float(ref[2]))
    assert not s.ground_contact and s.time_s == pytest.approx(t0 + 60 * (0.5 + 1.0 / 120.0))
    assert updraft > 0.5  # it really flew in the thermal
    # the case's air differs from today's thermal along this flight by far more than
    # the tolerance, so a plant that ignored the option would fail above
    assert contrast > 0.3, contrast
    print(f"{source} {case}: max wind error {worst:.4f} m/s (option changes the wind by {contrast:.2f} m/s)")


@pytest.mark.parametrize("case", [c for c, (options, _) in NEW_THERMALS.items() if "gust_std_mps" not in options])
def test_xml_and_python_thermal_sources_fly_the_same_flight(case: str) -> None:
    # Without gusts both sources put the same wind into JSBSim at every step (with
    # gusts the XML takes a new gust 1-3 steps late), so the flights coincide to
    # rounding: a far tighter check of the XML's formulas than the lag-limited one above.
    options, t0 = NEW_THERMALS[case]
    flights = []
    for source in ("xml", "python"):
        atm = Atmosphere(ThermalConfig(**options), wind_mps=3.0)
        plant = JSBSimPlant(thermal_source=source)
        plant.reset(centred_circling_start(atm, t0), atm)
        plant.set_commands(math.radians(30.0), math.radians(12.0))
        states = [plant.advance(0.5) for _ in range(60)]
        flights.append(np.array([[s.north_m, s.east_m, s.height_m, s.wind_north_mps, s.wind_down_mps] for s in states]))
    diff = np.abs(flights[0] - flights[1]).max(axis=0)
    print(f"{case}: xml vs python position {diff[:3].max():.1e} m, wind {diff[3:].max():.1e} m/s")
    assert diff[:3].max() < 1e-5 and diff[3:].max() < 1e-6


@pytest.mark.parametrize("source", ["xml", "python"])
def test_constant_circle_drifts_out_of_anchored_thermal_in_wind(source: str) -> None:
    # An air-relative circle drifts with the air; an anchored thermal stays over the
    # ground, so at u = 4 m/s the circle is carried about u t = 480 m away in 120 s and
    # ends up sinking outside the updraft, while in still air it stays around the core
    # and climbs.
    plant = JSBSimPlant(thermal_source=source)
    results = {}
    for wind_mps in (0.0, 4.0):
        atm = Atmosphere(ThermalConfig(drift="anchored"), wind_mps=wind_mps)
        plant.reset(circling_start(radius_m=30.0), atm)
        plant.set_commands(math.radians(30.0), math.radians(10.0))
        distances, radii, heights = [], [], []
        for _ in range(120):
            s = plant.advance(1.0)
            distances.append(float(atm.distance_to_centre_m(s.north_m, s.east_m, s.height_m, s.time_s)))
            radii.append(float(atm.thermal_radius_m(s.height_m)))
            heights.append(s.height_m)
        assert s.time_s == pytest.approx(120.0) and not s.ground_contact and not s.pitch_loop
        climb = (heights[-1] - heights[59]) / 60.0  # over the last minute
        results[wind_mps] = (distances, radii, climb, s.updraft_mps)
        print(
            f"{source} u={wind_mps}: distance {min(distances):.0f}-{max(distances):.0f} m, "
            f"final {distances[-1]:.0f} m, R {radii[-1]:.0f} m, last-minute climb {climb:+.2f} m/s"
        )
    still_d, still_r, still_climb, _ = results[0.0]
    assert max(d - r for d, r in zip(still_d, still_r)) < 0.0  # always within R
    assert still_climb > 0.3
    windy_d, windy_r, windy_climb, windy_updraft = results[4.0]
    assert windy_d[-1] > windy_r[-1]
    assert windy_d[-1] == pytest.approx(4.0 * 120.0, abs=60.0)  # carried by the air
    # the plant's own air agrees: it left the updraft (JSBSim's wind, not the distance)
    assert abs(windy_updraft) < 0.05 and windy_climb < -0.5


@pytest.mark.parametrize("wind_mps", [0.0, 3.0])
def test_constant_bank_circle_around_thermal_climbs(plant: JSBSimPlant, wind_mps: float) -> None:
    # An air-relative circle drifts with the wind exactly as the thermal does, so a
    # constant bank keeps the glider centred in both cases.
    atm = Atmosphere(ThermalConfig(), wind_mps=wind_mps)
    s0 = plant.reset(circling_start(), atm)
    plant.set_commands(math.radians(30.0), math.radians(12.0))
    s = plant.advance(20.0)
    h20 = s.height_m
    distances = []
    for _ in range(60):
        s = plant.advance(1.0)
        distances.append(float(atm.distance_to_centre_m(s.north_m, s.east_m, s.height_m, s.time_s)))
    climb = (s.height_m - h20) / 60.0
    print(f"u={wind_mps}: mean climb {climb:.2f} m/s, distance {min(distances):.0f}-{max(distances):.0f} m")
    assert climb > 0.3
    assert max(distances) < 60.0
    assert s.height_m > s0.height_m
    assert not s.pitch_loop and not s.ground_contact


def test_divergence_raises_then_resets_cleanly(plant: JSBSimPlant) -> None:
    ic = InitialCondition(height_m=500.0)
    plant.reset(ic, Atmosphere(STILL_AIR))
    plant.fdm["atmosphere/wind-down-fps"] = float("nan")  # poison the FDM
    plant.fdm["thermal/enabled"] = 0.0
    with pytest.raises(PlantDivergedError):
        plant.advance(1.0)
    with pytest.raises(RuntimeError):
        plant.advance(1.0)
    s = plant.reset(ic, Atmosphere(STILL_AIR))
    assert math.isfinite(s.airspeed_mps)
    s = plant.advance(5.0)
    assert all(math.isfinite(v) for v in (s.airspeed_mps, s.height_m, s.north_m, s.climb_mps))
    assert s.height_m == pytest.approx(500.0, abs=30.0)


def test_ground_contact_stops_the_flight(plant: JSBSimPlant) -> None:
    ic = InitialCondition(height_m=15.0, airspeed_mps=15.0, alpha_rad=math.radians(4.0))
    plant.reset(ic, Atmosphere(STILL_AIR))
    s = plant.advance(60.0)
    assert s.ground_contact
    assert s.time_s < 30.0  # stopped early, at the touch-down
    assert s.height_m < 1.0
    assert math.isfinite(s.airspeed_mps)


def test_pitch_loop_detected_and_steady_turns_are_not_loops(plant: JSBSimPlant) -> None:
    fast = InitialCondition(height_m=800.0, airspeed_mps=45.0, flight_path_rad=0.0, alpha_rad=math.radians(3.0))
    plant.reset(fast, Atmosphere(STILL_AIR))
    plant.set_commands(0.0, math.radians(25.0))  # a hard pull at high speed loops
    s = plant.advance(30.0)
    assert s.pitch_loop
    assert s.time_s < 30.0
    plant.reset(circling_start(bank_deg=50.0), Atmosphere(STILL_AIR))
    plant.set_commands(math.radians(50.0), math.radians(10.0))
    s = plant.advance(60.0)  # many full circles in heading, none in pitch
    assert not s.pitch_loop and s.time_s == pytest.approx(60.0)


def test_configuration_and_load_errors() -> None:
    with pytest.raises(ConfigError, match="thermal_source"):
        JSBSimPlant(thermal_source="fortran")
    with pytest.raises(ConfigError, match="fdm_rate_hz"):
        JSBSimPlant(fdm_rate_hz=5.0)
    with pytest.raises(ConfigError, match="check_every_steps"):
        JSBSimPlant(check_every_steps=0)
    with pytest.raises(AircraftLoadError, match="no aircraft"):
        JSBSimPlant(aircraft="albatross")


def test_property_typo_raises(plant: JSBSimPlant) -> None:
    with pytest.raises(PropertyError, match="fcs/bank-cmd-dgs"):
        resolve_properties(plant.fdm, {"bank": "fcs/bank-cmd-dgs"})

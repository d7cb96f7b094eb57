"""The "paper" formulation is the paper's published simulator (RLGlidingProject_2024).

The reference figures below were measured on that code (Simulation/glider_simulation.py,
``GliderFlight.glider_equations_with_wind``), integrated by scipy's RK45 over 1 s spans at
rtol = atol = 1e-10 from the same start: 500 m up (1900 m for the glides, which leave the
thermal's range), 15 m/s ground speed, flight path -5 deg, commands held throughout, its
thermal w* = 5 m/s (0 for the glides), z* = 2000 m, its "moving" mode. Its x is our north.
At its default tolerance the code's own flights differ from these by up to 1.9 m (the
headwind glide, which loops) and 0.009 m/s of climb over 120 s.
"""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs.aero import nominal_glider
from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.envs.pointmass import PointMassPlant
from thermalsoar.envs.soaring_env import ThermalSoaringEnv

# name: (u, w*, start north, heading deg, bank deg, AoA deg, start height,
#        {t: (north, east, height)} of the published code)
REFERENCE = {
    "still-air glide": (
        0.0,
        0.0,
        0.0,
        0.0,
        0.0,
        6.0,
        1900.0,
        {60: (984.031, 0.0, 1852.422), 120: (1968.661, 0.0, 1806.962)},
    ),
    "tailwind glide, u = 3": (
        3.0,
        0.0,
        0.0,
        0.0,
        0.0,
        6.0,
        1900.0,
        {60: (1137.001, 0.0, 1848.728), 120: (2277.731, 0.0, 1803.414)},
    ),
    # unstable at constant commands: it pitches up and loops 22 times in 120 s
    "headwind glide, u = 3": (
        3.0,
        0.0,
        0.0,
        180.0,
        0.0,
        6.0,
        1900.0,
        {60: (-113.446, 0.0, 1304.262), 120: (-157.527, 0.0, 659.860)},
    ),
    "circle in the thermal, u = 0": (
        0.0,
        5.0,
        20.0,
        90.0,
        30.0,
        10.0,
        500.0,
        {60: (19.265, -1.533, 544.565), 120: (21.613, -2.968, 583.941)},
    ),
    # a circle over the ground: the drifting thermal leaves it, and it loops too
    "circle, thermal moving, u = 3": (
        3.0,
        5.0,
        20.0,
        90.0,
        30.0,
        10.0,
        500.0,
        {60: (228.824, 239.392, 445.721), 120: (405.784, 472.146, 386.009)},
    ),
}


def fly(u, w_star, north, heading_deg, bank_deg, alpha_deg, height, seconds=120, tolerance=None):
    plant = PointMassPlant(nominal_glider(), dynamics="paper", tolerance=tolerance)
    ic = InitialCondition(
        north_m=north,
        east_m=0.0,
        height_m=height,
        airspeed_mps=15.0,
        flight_path_rad=math.radians(-5.0),
        heading_rad=math.radians(heading_deg),
        bank_rad=math.radians(bank_deg),
        alpha_rad=math.radians(alpha_deg),
    )
    plant.reset(ic, Atmosphere(ThermalConfig(w_star_mps=w_star), u))
    plant.set_commands(math.radians(bank_deg), math.radians(alpha_deg), 0.0)
    track = {0: np.array(plant.integrated_state[:3])}
    for t in range(1, seconds + 1):
        plant.advance(1.0)
        track[t] = np.array(plant.integrated_state[:3])
    return track


#: (largest distance, m, and climb difference, m/s) over 120 s allowed per integration;
#: measured: RK4 at 0.1 s 0.46 m; 1e-5 0.09 m; 1e-3 (the env's default) 1.99 m and 0.0103 m/s
#: on the headwind glide, as close as the code's own default run (1.9 m, 0.009 m/s)
BOUNDS = {None: (1.0, 0.005), 1e-5: (0.2, 0.001), 1e-3: (2.5, 0.012)}


@pytest.mark.parametrize("tolerance", list(BOUNDS), ids=["rk4-0.1s", "adaptive-1e-5", "adaptive-1e-3"])
@pytest.mark.parametrize("name", list(REFERENCE))
def test_constant_command_flights_follow_the_published_code(name, tolerance):
    """RK4 at 0.1 s (measured: under 0.5 m from the reference over 120 s) and adaptive
    Dormand-Prince at 1e-5 (under 0.1 m) follow the code's flights closer than the code's
    own default tolerance does (up to 1.9 m); the env's default, 1e-3, as close as it."""
    *args, ref = REFERENCE[name]
    track = fly(*args, tolerance=tolerance)
    bound_m, bound_climb = BOUNDS[tolerance]
    for t, expected in ref.items():
        assert np.linalg.norm(track[t] - np.array(expected)) < bound_m, (name, t, track[t], expected)
    climb = (track[120][2] - track[0][2]) / 120.0
    ref_climb = (ref[120][2] - args[-1]) / 120.0
    assert climb == pytest.approx(ref_climb, abs=bound_climb)


def test_dchi_has_no_cos_gamma_as_in_the_published_code():
    """In a steep climb a 1/cos(gamma) would turn the glider much faster; the code's
    dchi/dt = F_y / V does not (a circle at 30 deg bank, 10 deg AoA climbing at 60 deg)."""
    plant = PointMassPlant(nominal_glider(), dynamics="paper")
    ic = InitialCondition(
        height_m=1000.0,
        airspeed_mps=20.0,
        flight_path_rad=math.radians(60.0),
        bank_rad=math.radians(30.0),
        alpha_rad=math.radians(10.0),
    )
    plant.reset(ic, Atmosphere(ThermalConfig(w_star_mps=0.0), 0.0))
    plant.set_commands(math.radians(30.0), math.radians(10.0), 0.0)
    x0 = plant.integrated_state
    plant.advance(0.01)
    x1 = plant.integrated_state
    dchi = (x1[5] - x0[5]) / 0.01
    # lift per unit mass L/m = rho V^2 S C_L / (2 m) at alpha = 10 deg, still air
    g = nominal_glider()
    cl = g.coefficients(math.radians(10.0), 0.0)[0]
    lift = 0.5 * 1.225 * 20.0**2 * g.wing_area_m2 * cl / g.mass_kg
    assert dchi == pytest.approx(lift * math.sin(math.radians(30.0)) / 20.0, rel=0.01)


def test_the_plant_flies_on_through_loops_and_the_env_ends_on_the_first():
    """The headwind glide loops in pitch; the plant goes on (as the published code), the
    env ends the episode at the step the first loop completes, with the stability penalty."""
    track = fly(3.0, 0.0, 0.0, 180.0, 0.0, 6.0, 1900.0, seconds=60)
    assert np.isfinite(track[60]).all()
    env = ThermalSoaringEnv(w_star_mps=0.0, start_height_m=1900.0, alpha_limit_deg=30.0)
    env.reset(
        seed=0,
        options={
            "wind_mps": 3.0,
            "start": {"north_m": 0.0, "east_m": 0.0, "heading_rad": math.pi, "flight_path_rad": math.radians(-5.0)},
        },
    )
    # hold the start commands (bank 0, the start AoA) by a zero action
    for _ in range(200):
        _, reward, terminated, truncated, info = env.step(np.zeros(2))
        if terminated or truncated:
            break
    assert terminated and info["termination"] == "instability"
    left = env.config.episode_s - info["time_s"]
    assert info["reward_terms"]["stability"] == pytest.approx(-left)
    assert info["episode_summary"]["ended_early"]


def test_a_ground_speed_below_the_wind_speed_is_the_codes_movement_error():
    """A near-vertical pull-up downwind at 8 m/s of ground speed in a 6 m/s wind falls below
    the wind speed within a second: the published code's env ends the episode ("movement
    error") and charges 1 per remaining second; "air" has no such end."""
    start = {"airspeed_mps": 8.0, "flight_path_rad": 1.5, "heading_rad": 0.0}
    env = ThermalSoaringEnv(episode_s=50.0)
    env.reset(seed=1, options={"wind_mps": 6.0, "start": start})
    _, reward, terminated, _, info = env.step(np.zeros(2))
    assert terminated and info["termination"] == "movement_error"
    assert info["reward_terms"]["stability"] == pytest.approx(-(50.0 - info["time_s"]))
    assert sum(info["reward_terms"].values()) == pytest.approx(reward)
    air = ThermalSoaringEnv(episode_s=50.0, dynamics="air")
    air.reset(seed=1, options={"wind_mps": 6.0, "start": {**start, "airspeed_mps": 12.0}})
    _, _, terminated, _, info = air.step(np.zeros(2))
    assert not terminated, info["termination"]


def test_one_decision_at_the_default_tolerance_stays_near_a_tight_reference():
    """The env's default integration (adaptive at 1e-3) against a 1e-9 reference, one 1 s
    decision at a time from the reference's own states, over random-action flights (the
    loops and near-stalls of an untrained policy, the hardest the integrator meets), each
    glider's next step carried over as the env does. Measured on 256 gliders x 40
    decisions: position off by a median 0.009 m and 0.45 m at the 99th percentile per
    decision, speed by 0.002 and 0.11 m/s (at 1e-5: 0.0001 and 0.002 m); a steady circle
    in the thermal: 0.0009 and 0.25 m."""
    from thermalsoar.envs.config import PAPER_TOLERANCE
    from thermalsoar.envs.pointmass_batch import PointMassBatch

    n, rng = 64, np.random.default_rng(1)
    atms = [Atmosphere(ThermalConfig(), float(u)) for u in rng.uniform(0.0, 7.0, n)]
    ics = [
        InitialCondition(
            north_m=float(rng.uniform(-100, 100)),
            east_m=float(rng.uniform(-100, 100)),
            height_m=400.0,
            airspeed_mps=12.0,
            flight_path_rad=-0.1,
            heading_rad=float(rng.uniform(0, 2 * math.pi)),
            alpha_rad=0.15,
        )
        for _ in range(n)
    ]
    ref = PointMassBatch(nominal_glider(), n, "paper", tolerance=1e-9)
    fast = PointMassBatch(nominal_glider(), n, "paper", tolerance=PAPER_TOLERANCE)
    ref.reset_many(range(n), ics, atms)
    fast.reset_many(range(n), ics, atms)
    bank, alpha, errors = np.zeros(n), np.full(n, 0.15), []
    for _ in range(40):
        bank = np.clip(bank + rng.uniform(-1, 1, n) * math.radians(15), -math.radians(50), math.radians(50))
        alpha = np.clip(alpha + rng.uniform(-1, 1, n) * math.radians(10), -math.radians(30), math.radians(30))
        fast._x[:], fast._t[:], fast._gamma0[:] = ref._x, ref._t, ref._gamma0  # the same start
        for batch in (ref, fast):
            batch.set_commands(bank, alpha, np.zeros(n))
        a, b = ref.advance(1.0), fast.advance(1.0)
        ok = ~a.diverged & ~b.diverged & (a.height_m > 0)
        errors.append(np.hypot(np.hypot(a.north_m - b.north_m, a.east_m - b.east_m), a.height_m - b.height_m)[ok])
        ended = np.flatnonzero(~ok | (ref._x[:, 3] < 1.0))
        if ended.size:
            for batch in (ref, fast):
                batch.reset_many(ended.tolist(), [ics[i] for i in ended], [atms[i] for i in ended])
    e = np.concatenate(errors)
    assert e.size > 1000
    assert np.median(e) < 0.02 and np.percentile(e, 99) < 1.0, (np.median(e), np.percentile(e, 99), e.max())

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


def test_an_early_end_scores_the_aircraft_lost_below_every_full_flight():
    """A zoom climb that ends after 2 s (+5 m/s while it flew) scores the start height lost
    over the whole episode, below the worst flight that is still up at the time limit."""
    b = efficiency_bounds(nominal_glider(), ThermalConfig())
    early = summarize_episode([500, 505, 510], [10, 10, 10], [0, 1, 2], b, 3.0, "instability", -198.0, episode_s=200.0)
    assert early.ended_early and early.flown_climb_mps == pytest.approx(5.0)
    assert early.mean_climb_mps == pytest.approx(-500.0 / 200.0)
    assert early.eta == pytest.approx(b.eta(-2.5))
    worst_full = summarize_episode([500, 1.0], [10, 10], [0, 200], b, 3.0, "time_limit", 0.0, episode_s=200.0)
    assert not worst_full.ended_early
    assert early.mean_climb_mps < worst_full.mean_climb_mps and early.eta < worst_full.eta
    # a crash is exactly that figure, whenever it happens
    crash = summarize_episode([500, 250, 0], [10, 10, 10], [0, 50, 100], b, 3.0, "crash", -1000.0, episode_s=200.0)
    assert crash.mean_climb_mps == pytest.approx(early.mean_climb_mps)


def test_the_shipped_search_tables_flattering_case_now_scores_below_the_full_flights():
    """The case of the old pointmass_paper search table: two 1 s "diverged" episodes at +6.9
    and +6.4 m/s made eta +1.055 at u = 3; counted as lost they pull the mean down."""
    b = efficiency_bounds(nominal_glider(), ThermalConfig())
    rows = [
        summarize_episode([500, 500 + c], [10, 10], [0, 1], b, 3.0, "diverged", 0.0, episode_s=200.0)
        for c in (6.9, 6.4)
    ]
    rows += [
        summarize_episode([500, 500 - 0.65 * 200], [10, 10], [0, 200], b, 3.0, "time_limit", 0.0, episode_s=200.0)
    ] * 8
    assert all(r.eta < 0 for r in rows[:2])
    assert sum(r.eta for r in rows) / len(rows) < b.eta(-0.65)

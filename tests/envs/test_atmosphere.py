import math

import numpy as np
import pytest

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.errors import ConfigError, SoaringError


def test_hand_checks_at_500_m():
    atm = Atmosphere(ThermalConfig(), 0.0)
    assert float(atm.core_updraft_mps(500.0)) == pytest.approx(2.28, abs=0.005)
    assert float(atm.thermal_radius_m(500.0)) == pytest.approx(94.5, abs=0.05)


def test_radial_profile_sign_and_ground():
    atm = Atmosphere(ThermalConfig(), 0.0)
    r_edge = float(atm.thermal_radius_m(500.0))
    w = atm.updraft_mps(np.array([0.0, 0.5 * r_edge, r_edge, 1.3 * r_edge, 2.0 * r_edge]), 500.0)
    assert w[0] > w[1] > 0.0
    assert w[2] == pytest.approx(0.0, abs=1e-12)
    assert w[3] < 0.0 and w[4] < 0.0  # the ring of downdraft beyond R
    assert np.all(atm.updraft_mps(np.array([0.0, 10.0]), np.array([0.0, -5.0])) == 0.0)


def test_wind_is_vectorised_and_drifts_with_the_wind():
    u = 3.0
    atm = Atmosphere(ThermalConfig(), u)
    north = np.linspace(-200, 200, 11)[:, None]
    east = np.linspace(-100, 100, 5)[None, :]
    wind = atm.wind_ned_mps(north, east, 500.0, 10.0)
    assert wind.shape == (11, 5, 3)
    assert np.all(wind[..., 0] == u) and np.all(wind[..., 1] == 0.0)
    # the strongest updraft (most negative down component) sits at the drifted centre
    t = 40.0
    samples = np.linspace(-300, 300, 601)
    down = atm.wind_ned_mps(samples, 0.0, 500.0, t)[:, 2]
    assert samples[np.argmin(down)] == pytest.approx(u * t, abs=1.0)
    assert atm.centre_ne_m(500.0, t) == (pytest.approx(u * t), 0.0)


def test_scalar_fast_path_matches_vectorised_call():
    atm = Atmosphere(ThermalConfig(w_star_mps=7.0, z_star_m=1500.0, lean_m_per_m=0.1), 2.5)
    rng = np.random.default_rng(3)
    for _ in range(50):
        n, e, h, t = rng.uniform(-150, 150), rng.uniform(-150, 150), rng.uniform(1, 1300), rng.uniform(0, 100)
        u, w, _, _ = atm.wind_rates(n, e, h, t)
        ref = atm.wind_ned_mps(n, e, h, t)
        assert u == pytest.approx(ref[0])
        assert -w == pytest.approx(ref[2], abs=1e-12)


def test_gusts_are_reproducible_piecewise_constant_and_carry_the_thermal():
    cfg = ThermalConfig(gust_std_mps=1.0, gust_period_s=20.0)
    a = Atmosphere(cfg, 3.0, rng=np.random.default_rng(7))
    b = Atmosphere(cfg, 3.0, rng=np.random.default_rng(7))
    winds = [a.horizontal_wind_mps(t) for t in np.arange(0, 2000, 5.0)]
    assert winds == [b.horizontal_wind_mps(t) for t in np.arange(0, 2000, 5.0)]
    assert winds[0] == winds[3] != winds[4]  # redrawn every 20 s
    segment_means = winds[::4]
    assert np.mean(segment_means) == pytest.approx(3.0, abs=0.3)
    assert np.std(segment_means) == pytest.approx(1.0, abs=0.3)
    # drift is the integral of the gusty wind
    assert a.drift_m(40.0) == pytest.approx(20.0 * (winds[0] + winds[4]))


def test_leaning_chimney_moves_the_centre_with_height():
    atm = Atmosphere(ThermalConfig(lean_m_per_m=0.25), 0.0)
    assert atm.centre_ne_m(400.0, 0.0)[0] == pytest.approx(100.0)
    assert atm.distance_to_centre_m(100.0, 0.0, 400.0, 0.0) == pytest.approx(0.0)


@pytest.mark.parametrize(
    ("field", "value"),
    [("w_star_mps", -1.0), ("z_star_m", 10.0), ("gust_std_mps", float("nan")), ("lean_m_per_m", 5.0)],
)
def test_bad_thermal_options_name_the_field(field, value):
    with pytest.raises(ConfigError, match=field) as err:
        ThermalConfig(**{field: value})
    assert isinstance(err.value, SoaringError) and isinstance(err.value, ValueError)


def test_bad_wind_is_rejected():
    with pytest.raises(ConfigError, match="wind_mps"):
        Atmosphere(ThermalConfig(), math.inf)


@pytest.mark.parametrize(
    "cfg",
    [
        ThermalConfig(lean_m_per_m=0.2),
        ThermalConfig(drift="anchored", wind_profile="power"),
        ThermalConfig(drift="mountain", wind_profile="log"),
        ThermalConfig(drift="speed", drift_speed_mps=1.5, lean_m_per_m=0.1),
    ],
    ids=["wind-lean", "anchored-power", "mountain-log", "speed-lean"],
)
def test_wind_and_updraft_rates_along_a_path_match_finite_differences_in_every_drift_mode(cfg):
    atm = Atmosphere(cfg, 4.0)
    rng = np.random.default_rng(1)
    for _ in range(30):
        p = np.array([rng.uniform(-120, 120), rng.uniform(-120, 120), rng.uniform(100, 1500)])
        air = rng.uniform(-15, 15, size=3)
        t = rng.uniform(0, 50)
        u, w, du_dt, dw_dt = atm.wind_rates(*p, t, *air)
        ground = air + np.array([u, 0.0, w])
        eps = 1e-4
        u2, w2, _, _ = atm.wind_rates(*(p + eps * ground), t + eps)
        u1, w1, _, _ = atm.wind_rates(*(p - eps * ground), t - eps)
        assert dw_dt == pytest.approx((w2 - w1) / (2 * eps), rel=1e-4, abs=1e-7)
        assert du_dt == pytest.approx((u2 - u1) / (2 * eps), rel=1e-4, abs=1e-7)


def test_drift_modes_move_the_centre_as_documented():
    u, w_star = 4.0, 5.0
    moving = Atmosphere(ThermalConfig(), u)
    anchored = Atmosphere(ThermalConfig(drift="anchored", centre_start_ne_m=(10.0, -5.0)), u)
    mountain = Atmosphere(ThermalConfig(drift="mountain", w_star_mps=w_star), u)
    speed = Atmosphere(ThermalConfig(drift="speed", drift_speed_mps=1.5), u)
    for t in (0.0, 30.0, 100.0):
        assert moving.centre_ne_m(500.0, t) == (pytest.approx(u * t), 0.0)
        assert anchored.centre_ne_m(500.0, t) == (10.0, -5.0)
        assert speed.centre_ne_m(500.0, t) == (pytest.approx(1.5 * t), 0.0)
        # the paper's "mountain" slope: u / (0.4576 w*) metres downwind per metre of height
        assert mountain.centre_ne_m(300.0, t)[0] == pytest.approx(300.0 * u / (0.4576 * w_star))
    # the centre is where the updraft peaks
    for atm in (anchored, mountain, speed):
        cn, ce = atm.centre_ne_m(500.0, 50.0)
        w_at = [atm.wind_ned_mps(cn + dn, ce, 500.0, 50.0)[2] for dn in (-5.0, 0.0, 5.0)]
        assert w_at[1] < w_at[0] and w_at[1] < w_at[2]  # most negative down-wind = strongest updraft


def test_wind_profiles_give_u_at_the_reference_height_and_less_below():
    for profile in ("power", "log"):
        atm = Atmosphere(ThermalConfig(wind_profile=profile, wind_ref_height_m=500.0), 4.0)
        u = atm.wind_at_height_mps(np.array([0.0, 50.0, 500.0, 1000.0]), 0.0)
        assert u[0] == 0.0
        assert u[2] == pytest.approx(4.0)
        assert 0.0 < u[1] < 4.0 < u[3]
    power = Atmosphere(ThermalConfig(wind_profile="power", wind_profile_exponent=0.2), 4.0)
    assert power.wind_at_height_mps(250.0, 0.0) == pytest.approx(4.0 * 0.5**0.2)
    assert np.all(Atmosphere(ThermalConfig(), 4.0).wind_at_height_mps(np.array([10.0, 900.0]), 0.0) == 4.0)


@pytest.mark.parametrize(
    ("changes", "field"),
    [
        ({"drift": "sideways"}, "thermal_drift"),
        ({"drift": "mountain", "lean_m_per_m": 0.1}, "lean_m_per_m"),
        ({"drift": "speed", "drift_speed_mps": 99.0}, "drift_speed_mps"),
        ({"drift_speed_mps": 1.0}, "drift_speed_mps"),
        ({"wind_profile": "cubic"}, "wind_profile"),
        ({"wind_profile_exponent": -0.1}, "wind_profile_exponent"),
        ({"wind_ref_height_m": 0.0}, "wind_ref_height_m"),
        ({"roughness_length_m": 20.0}, "roughness_length_m"),
    ],
)
def test_bad_drift_and_profile_options_name_the_option(changes, field):
    with pytest.raises(ConfigError, match=field):
        ThermalConfig(**changes)


@pytest.mark.parametrize(
    "changes",
    [
        {},
        {"gust_std_mps": 1.5, "gust_period_s": 7.0},
        {"drift": "anchored"},
        {"drift": "mountain"},
        {"drift": "speed", "drift_speed_mps": 1.2},
    ],
    ids=["wind", "gusty wind", "anchored", "mountain", "speed"],
)
def test_the_thermal_base_moves_by_one_rule_in_the_atmosphere_and_the_batch(changes):
    """X(t) and dX/dt written once (thermal_shape.base_drift_float): the single thermal's
    drift, its rate, and the batched plant's drift (its compiled kernel, which the plant's
    integrator uses) agree at every time, gust changes included; and the drift grows at
    its rate."""
    from thermalsoar.envs.aero import nominal_glider
    from thermalsoar.envs.plant import InitialCondition
    from thermalsoar.envs.pointmass_batch import PointMassBatch

    cfg = ThermalConfig(**changes)
    times = np.linspace(0.0, 60.0, 241)
    one = Atmosphere(cfg, 2.5, rng=np.random.default_rng(3))
    x = np.array([one.drift_m(t) for t in times])
    rate = np.array([one.drift_rate_mps(t) for t in times])
    twin = Atmosphere(cfg, 2.5, rng=np.random.default_rng(3))  # the same schedule, asked by the batch
    batch = PointMassBatch(nominal_glider(), 2, "paper")
    other = Atmosphere(cfg, 0.5, rng=np.random.default_rng(4))
    batch.reset_many([0, 1], [InitialCondition(height_m=800.0)] * 2, [twin, other])
    bx, brate = batch.base_drift(np.zeros(times.size, dtype=np.int64), times)
    np.testing.assert_allclose(bx, x, atol=1e-12)
    np.testing.assert_allclose(brate, rate, atol=1e-12)
    steady = rate[1:] == rate[:-1]  # within a gust segment X grows at its rate
    np.testing.assert_allclose(np.diff(x)[steady], (rate[1:] * np.diff(times))[steady], atol=1e-9)
    assert np.all(np.abs(np.diff(x)) <= np.maximum(np.abs(rate[1:]), np.abs(rate[:-1])) * np.diff(times) + 1e-9)
    expected = {"anchored": 0.0, "mountain": 0.0, "speed": 1.2}.get(cfg.drift)
    if expected is not None:
        assert np.all(rate == expected)
    elif cfg.gust_std_mps == 0.0:
        np.testing.assert_allclose(x, 2.5 * times)
    else:
        assert np.ptp(rate) > 0.5  # the gusts did change the wind it drifts with

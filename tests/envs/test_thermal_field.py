"""A field of thermals: options, layout, life cycle and replacement, the summed updraft and
its rates, the nearest living thermal as the env's centre, and the plots."""

from __future__ import annotations

import math

import numpy as np
import pytest

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.thermal_field import BIRTH, DECAY, GROWTH, MATURE, W_STAR, FieldConfig, envelope

#: a small, fast-living field: several generations within a minute or two
FAST = FieldConfig(
    density_per_km2=6.0, size_m=1000.0, min_spacing_m=150.0, growth_s=20.0, mature_s=(10.0, 30.0), decay_s=15.0
)


def wrapped_distance(a: np.ndarray, b: np.ndarray, size: float) -> float:
    d = a - b
    d -= size * np.floor(d / size + 0.5)
    return float(np.hypot(*d))


def test_the_single_thermal_stays_the_default_and_draws_nothing() -> None:
    assert EnvConfig().thermals == "single" and EnvConfig().thermal().field is None
    rng = np.random.default_rng(4)
    before = rng.bit_generator.state
    atm = Atmosphere(ThermalConfig(), 3.0, rng=rng)
    assert atm.field is None and rng.bit_generator.state == before  # starts drawn as before
    Atmosphere(ThermalConfig(field=FieldConfig()), 3.0, rng=rng)
    assert rng.bit_generator.state != before  # a field seeds its own generator from the env's


@pytest.mark.parametrize(
    ("option", "value", "match"),
    [
        ("thermals", "many", "thermals"),
        ("field_density_per_km2", 0.0, "field_density_per_km2"),
        ("field_density_per_km2", 20.0, "field_density_per_km2"),  # 180 thermals on 3 km x 3 km
        ("field_size_m", 50.0, "field_size_m"),
        ("field_min_spacing_m", 900.0, "field_min_spacing_m"),  # nine thermals cannot be 900 m apart on 3 km
        ("field_w_star_mps", (5.0, 2.0), "field_w_star_mps"),
        ("field_growth_s", 0.0, "field_growth_s"),
        ("field_mature_s", (-1.0, 10.0), "field_mature_s"),
        ("field_decay_s", math.nan, "field_decay_s"),
    ],
)
def test_bad_field_options_name_the_option(option: str, value: object, match: str) -> None:
    with pytest.raises(ConfigError, match=match):
        EnvConfig(**{option: value})


def test_layout_holds_the_density_the_spacing_and_the_reference_thermal() -> None:
    cfg = FieldConfig()
    assert cfg.count == 9
    atm = Atmosphere(ThermalConfig(field=cfg, w_star_mps=4.5), 0.0, rng=np.random.default_rng(0))
    rows, ids = atm.field_rows(0.0, 0.0)
    alive = [r for r in rows if envelope(0.0, r[BIRTH], r[GROWTH], r[MATURE], r[DECAY])[0] > 0.0]
    assert len(alive) == 9
    assert ids[0] == 0 and tuple(rows[0, :2]) == (0.0, 0.0) and rows[0, W_STAR] == 4.5
    assert envelope(0.0, *rows[0, BIRTH:])[0] == 1.0  # the reference thermal starts mature
    assert all(3.0 <= r[W_STAR] <= 7.0 for r in rows[1:])
    for i in range(9):
        for j in range(i):
            assert wrapped_distance(rows[i, :2], rows[j, :2], cfg.size_m) >= cfg.min_spacing_m


def test_thermals_grow_mature_decay_and_are_replaced_elsewhere() -> None:
    atm = Atmosphere(ThermalConfig(field=FAST), 0.0, rng=np.random.default_rng(1))
    for t in np.arange(0.0, 400.0, 2.5):
        rows, _ = atm.field_rows(t, t)
        s = [envelope(t, *r[BIRTH:])[0] for r in rows]
        assert sum(x > 0.0 for x in s) == FAST.count, t  # the density holds at every moment
    instances = atm.field.instances()
    assert len(instances) > 4 * FAST.count  # generations came and went
    for k, row in enumerate(instances[FAST.count :], start=FAST.count):
        born = row[BIRTH]
        # replacements keep their distance from every thermal living at their birth
        for other in instances[:k]:
            if other[BIRTH] < born < other[BIRTH] + other[GROWTH] + other[MATURE] + other[DECAY]:
                assert wrapped_distance(row[:2], other[:2], FAST.size_m) >= FAST.min_spacing_m
        # the life cycle: half strength half-way through growth, full when mature, half in decay
        assert envelope(born + 10.0, *row[BIRTH:])[0] == pytest.approx(0.5)
        assert envelope(born + 20.0 + row[MATURE] / 2, *row[BIRTH:]) == (1.0, 0.0)
        end = born + row[GROWTH] + row[MATURE] + row[DECAY]
        assert envelope(end - 7.5, *row[BIRTH:])[0] == pytest.approx(0.5)
        assert envelope(end + 1e-6, *row[BIRTH:])[0] == 0.0


def test_the_field_is_the_same_whatever_order_it_is_asked_in() -> None:
    a = Atmosphere(ThermalConfig(field=FAST), 2.0, rng=np.random.default_rng(9))
    b = Atmosphere(ThermalConfig(field=FAST), 2.0, rng=np.random.default_rng(9))
    late = a.wind_ned_mps(100.0, 50.0, 400.0, 300.0)
    for t in np.arange(0.0, 300.0, 7.0):
        b.wind_ned_mps(0.0, 0.0, 400.0, t)
    np.testing.assert_array_equal(b.wind_ned_mps(100.0, 50.0, 400.0, 300.0), late)
    n = min(len(a.field.instances()), len(b.field.instances()))
    assert n > 2 * FAST.count
    np.testing.assert_array_equal(a.field.instances()[:n], b.field.instances()[:n])


@pytest.mark.parametrize("drift", ["wind", "anchored", "mountain"])
def test_updraft_sums_the_thermals_drifts_and_tiles(drift: str) -> None:
    u, z = 3.0, 500.0
    atm = Atmosphere(ThermalConfig(field=FieldConfig(), drift=drift), u, rng=np.random.default_rng(2))
    single = Atmosphere(ThermalConfig(drift=drift), u)  # the reference thermal alone
    t = 40.0
    cn, ce = atm.centre_ne_m(z, t)
    assert (cn, ce) == single.centre_ne_m(z, t)
    snapshot = atm.field_snapshot(t, z)
    if drift != "mountain":  # (mountain thermals lean by u / (0.4576 w*) each: centre lines may cross)
        # at the reference thermal's centre the others (300+ m away) add almost nothing
        w_field = -atm.wind_ned_mps(cn, ce, z, t)[2]
        assert w_field == pytest.approx(-single.wind_ned_mps(cn, ce, z, t)[2], abs=1e-3)
        # every living thermal peaks at its centre with its own strength
        for _, n, e, core in snapshot:
            assert -atm.wind_ned_mps(n, e, z, t)[2] == pytest.approx(core, abs=2e-3)
    else:
        rows, ids = atm.field_rows(t, t)
        for i, n, _, _ in snapshot:  # each leans by its own w*
            row = rows[list(ids).index(int(i))]
            lean = u / (0.4576 * row[W_STAR])
            assert (n - (row[0] + lean * z) + 1500.0) % 3000.0 == pytest.approx(1500.0)
    # the field repeats
    for _, n, e, _ in snapshot:
        for dn, de in ((3000.0, 0.0), (0.0, -3000.0)):
            assert atm.wind_ned_mps(n + dn, e + de, z, t)[2] == pytest.approx(atm.wind_ned_mps(n, e, z, t)[2])
    # the horizontal wind is the single thermal's
    assert atm.wind_ned_mps(cn + 40.0, ce, z, t)[0] == single.wind_ned_mps(cn + 40.0, ce, z, t)[0]


def test_rates_in_a_field_match_finite_differences_growth_and_decay_included() -> None:
    atm = Atmosphere(
        ThermalConfig(field=FAST, drift="mountain", wind_profile="power"), 4.0, rng=np.random.default_rng(3)
    )
    rng = np.random.default_rng(1)
    checked = 0
    for _ in range(200):
        t = rng.uniform(0.0, 200.0)
        snap = atm.field_snapshot(t, 400.0)
        _, n, e, _ = snap[rng.integers(len(snap))]
        p = np.array([n + rng.uniform(-60, 60), e + rng.uniform(-60, 60), rng.uniform(300, 500)])
        air = rng.uniform(-15, 15, size=3)
        u, w, du_dt, dw_dt = atm.wind_rates(*p, t, *air)
        ground = air + np.array([u, 0.0, w])
        eps = 1e-4
        _, w2, _, _ = atm.wind_rates(*(p + eps * ground), t + eps)
        _, w1, _, _ = atm.wind_rates(*(p - eps * ground), t - eps)
        if abs(w) > 0.05:
            checked += 1
            assert dw_dt == pytest.approx((w2 - w1) / (2 * eps), rel=1e-3, abs=1e-6)
    assert checked > 100


def test_the_env_centre_is_the_nearest_living_thermal() -> None:
    env = ThermalSoaringEnv(
        thermals="field",
        field_density_per_km2=6.0,
        field_size_m=1000.0,
        field_min_spacing_m=150.0,
        field_growth_s=20.0,
        field_mature_s=(10.0, 30.0),
        field_decay_s=15.0,
        episode_s=120.0,
        start_distance_m=(0.0, 50.0),
    )
    obs, info = env.reset(seed=3, options={"wind_mps": 2.0})
    ids = set()
    for _ in range(120):
        obs, _, terminated, truncated, info = env.step(np.array([0.3, 0.0]))
        n, e, down = info["position_ned_m"]
        cn, ce, d, i = env.atmosphere.nearest_centre(n, e, -down, info["time_s"])
        assert info["distance_to_centre_m"] == pytest.approx(d)
        assert info["relative_position_ne_m"] == pytest.approx((n - cn, e - ce))
        assert info["reward_terms"]["center"] == pytest.approx(-d / 50.0)
        # no other living thermal is nearer
        for _, sn, se, _ in env.atmosphere.field_snapshot(info["time_s"], -down, (n, e)):
            assert math.hypot(n - sn, e - se) >= d - 1e-6
        ids.add(i)
        if terminated or truncated:
            break
    assert len(ids) > 1  # the nearest one changed as thermals came and went
    assert env.trajectory["field"] and len(env.trajectory["field"][0]) == 5
    image = ThermalSoaringEnv(render_mode="rgb_array", config=env.config)
    image.reset(seed=3)
    image.step(np.zeros(2))
    assert image.render().ndim == 3

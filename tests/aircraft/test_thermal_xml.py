"""aircraft/systems/thermal.xml on its own, as the JSBSim program and a SITL see it:
its defaults are thermalsoar's default thermal (drifting with a uniform wind), and its
drift and profile properties do what its header says. Property strings on purpose: they
are this file's interface to programs other than the Python plant."""

from __future__ import annotations

import math

import jsbsim
import pytest

from thermalsoar.envs.atmosphere import Atmosphere, ThermalConfig
from thermalsoar.envs.jsbsim_plant import aircraft_root_dir
from thermalsoar.envs.units import FT_PER_M

WIND_MPS = 3.0


def fly_reset00(seconds: float, properties: dict[str, float]) -> jsbsim.FGFDMExec:
    """Load the vulture at reset00 (500 m over the thermal's base), set only the given
    thermal properties and fly with the XML defaults for everything else."""
    fdm = jsbsim.FGFDMExec(str(aircraft_root_dir()))
    fdm.set_debug_level(0)
    fdm.set_aircraft_path("aircraft")
    fdm.set_systems_path("aircraft/systems")
    assert fdm.load_model("vulture")
    fdm.load_ic("reset00", True)
    assert fdm.run_ic()
    for name, value in properties.items():
        fdm[name] = value
    for _ in range(round(seconds * 120.0)):
        fdm.run()
    return fdm


def test_defaults_are_the_default_thermal_drifting_with_a_uniform_wind() -> None:
    cfg = ThermalConfig()
    fdm = fly_reset00(10.0, {"thermal/wind-speed-mps": WIND_MPS})
    # the numbers a standalone run starts from are the Python defaults
    assert fdm["thermal/w-star-mps"] == pytest.approx(cfg.w_star_mps)
    assert fdm["thermal/z-star-m"] == pytest.approx(cfg.z_star_m)
    assert fdm["thermal/lean-m_per_m"] == cfg.lean_m_per_m
    assert fdm["thermal/wind-ref-height-m"] == pytest.approx(cfg.wind_ref_height_m)
    assert fdm["thermal/wind-profile-exponent-norm"] == pytest.approx(cfg.wind_profile_exponent, rel=1e-12)
    assert fdm["thermal/roughness-length-m"] == pytest.approx(cfg.roughness_length_m)
    # today's behaviour: the base drifts with the wind and the wind is u at every height
    t = fdm["simulation/sim-time-sec"]
    assert t == pytest.approx(10.0, abs=1e-6)
    assert fdm["thermal/drift-rate-mps"] == pytest.approx(WIND_MPS)
    assert fdm["thermal/centre-north-now-m"] == pytest.approx(WIND_MPS * t, abs=1e-9)
    assert fdm["thermal/wind-profile-norm"] == 1.0
    assert fdm["atmosphere/wind-north-fps"] == pytest.approx(WIND_MPS * FT_PER_M, rel=1e-9)
    # and the updraft is the Python thermal's (to the glider's motion over one step)
    atm = Atmosphere(cfg, WIND_MPS)
    w_ref = -atm.wind_ned_mps(fdm["thermal/north-m"], fdm["thermal/east-m"], fdm["thermal/height-m"], t)[2]
    assert abs(w_ref) > 0.2
    assert fdm["thermal/updraft-mps"] == pytest.approx(w_ref, abs=0.02)


@pytest.mark.parametrize(
    ("factor", "speed_mps", "rate_mps"),
    [(0.0, 0.0, 0.0), (0.0, -1.5, -1.5), (0.5, 1.0, 0.5 * WIND_MPS + 1.0)],
)
def test_drift_rate_is_wind_factor_times_u_plus_speed(factor: float, speed_mps: float, rate_mps: float) -> None:
    fdm = fly_reset00(
        5.0,
        {
            "thermal/wind-speed-mps": WIND_MPS,
            "thermal/drift-wind-factor-norm": factor,
            "thermal/drift-speed-mps": speed_mps,
            "thermal/drift-offset-m": 7.0,
            "thermal/lean-m_per_m": 0.2,
        },
    )
    t = fdm["simulation/sim-time-sec"]
    h = fdm["thermal/height-m"]
    assert fdm["thermal/centre-north-now-m"] == pytest.approx(7.0 + rate_mps * t + 0.2 * h, abs=1e-9)
    # the wind itself is still the reference wind: only the thermal's motion changed
    assert fdm["atmosphere/wind-north-fps"] == pytest.approx(WIND_MPS * FT_PER_M, rel=1e-9)


@pytest.mark.parametrize(("profile", "profile_id"), [("power", 1.0), ("log", 2.0)])
def test_wind_profiles_scale_the_reference_wind(profile: str, profile_id: float) -> None:
    cfg = ThermalConfig(
        wind_profile=profile, wind_ref_height_m=150.0, wind_profile_exponent=0.3, roughness_length_m=0.3
    )
    fdm = fly_reset00(
        2.0,
        {
            "thermal/wind-speed-mps": WIND_MPS,
            "thermal/wind-profile-id": profile_id,
            "thermal/wind-ref-height-m": cfg.wind_ref_height_m,
            "thermal/wind-profile-exponent-norm": cfg.wind_profile_exponent,
            "thermal/roughness-length-m": cfg.roughness_length_m,
        },
    )
    u_mps = float(Atmosphere(cfg, WIND_MPS).wind_at_height_mps(fdm["thermal/height-m"], 0.0))
    assert u_mps > 1.15 * WIND_MPS  # 490 m is well above the 150 m reference height
    assert fdm["thermal/wind-profile-norm"] == pytest.approx(u_mps / WIND_MPS, rel=1e-9)
    assert fdm["atmosphere/wind-north-fps"] == pytest.approx(u_mps * FT_PER_M, rel=1e-9)
    assert math.isfinite(fdm["thermal/updraft-mps"])


@pytest.mark.parametrize("wind_mps", [0.0, 4.0])
def test_the_windy_plume_leans_and_shears_alike_in_python_and_the_xml(wind_mps: float) -> None:
    """The windy-plume scenario (envs/scenarios.py) as the JSBSim plant writes it to
    thermal.xml: the core's position at the glider's height, the sheared wind and the
    updraft there are the Python atmosphere's."""
    from thermalsoar.envs.config import EnvConfig
    from thermalsoar.envs.jsbsim_thermal import WIND_PROFILE_IDS, xml_drift
    from thermalsoar.envs.scenarios import scenario_options

    cfg = EnvConfig(**scenario_options("windy-plume")).thermal()
    atm = Atmosphere(cfg, wind_mps)
    factor, speed = xml_drift(cfg)
    fdm = fly_reset00(
        10.0,
        {
            "thermal/wind-speed-mps": wind_mps,
            "thermal/lean-m_per_m": atm.lean,
            "thermal/drift-wind-factor-norm": factor,
            "thermal/drift-speed-mps": speed,
            "thermal/wind-profile-id": float(WIND_PROFILE_IDS[cfg.wind_profile]),
            "thermal/wind-ref-height-m": cfg.wind_ref_height_m,
            "thermal/wind-profile-exponent-norm": cfg.wind_profile_exponent,
            "thermal/w-star-mps": cfg.w_star_mps,
            "thermal/z-star-m": cfg.z_star_m,
        },
    )
    t, h = fdm["simulation/sim-time-sec"], fdm["thermal/height-m"]
    north, east = fdm["thermal/north-m"], fdm["thermal/east-m"]
    centre_n, centre_e = atm.centre_ne_m(h, t)
    assert fdm["thermal/centre-north-now-m"] == pytest.approx(centre_n, abs=1e-6)
    assert centre_e == 0.0 and centre_n == pytest.approx(wind_mps / (0.4576 * cfg.w_star_mps) * h, rel=1e-3)
    wind = atm.wind_ned_mps(north, east, h, t)
    assert fdm["atmosphere/wind-north-fps"] == pytest.approx(wind[0] * FT_PER_M, rel=1e-9, abs=1e-12)
    assert wind[0] == pytest.approx(wind_mps * (h / 500.0) ** (1.0 / 7.0), rel=1e-9)  # the power-law shear
    if wind_mps == 0.0:  # reset00's glider is in the sinking ring; at u = 4 the core leaned 870 m away
        assert abs(wind[2]) > 0.05
    assert fdm["thermal/updraft-mps"] == pytest.approx(-wind[2], abs=0.02)

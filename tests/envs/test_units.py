"""The one Earth model (envs/units.py): WGS-84 radii of curvature in a local flat-earth
projection, shared by the JSBSim plant, the SITL's GPS and the IGC analysis."""

from __future__ import annotations

import pytest

from thermalsoar.envs import units as un


@pytest.mark.parametrize("lat_deg", [-60.0, -33.5, 0.0, 32.9, 45.0, 70.0])
def test_round_trip(lat_deg: float) -> None:
    for north_m, east_m in [(0.0, 0.0), (1500.0, -800.0), (-3000.0, 2500.0)]:
        lat, lon = un.ne_to_latlon(north_m, east_m, lat_deg, 35.7)
        n, e = un.latlon_to_ne(lat, lon, lat_deg, 35.7)
        assert n == pytest.approx(north_m, abs=1e-6)
        assert e == pytest.approx(east_m, abs=1e-6)


def test_degree_lengths_are_the_ellipsoid_s() -> None:
    # published WGS-84 lengths of a degree: latitude at 45 deg 111,132 m (a sphere would
    # give 111,195 m), longitude at the equator 111,320 m
    lat, _ = un.ne_to_latlon(1000.0, 0.0, 45.0, 0.0)
    assert 1000.0 / (lat - 45.0) == pytest.approx(111_132.0, abs=2.0)
    _, lon = un.ne_to_latlon(0.0, 1000.0, 0.0, 0.0)
    assert 1000.0 / lon == pytest.approx(111_320.0, abs=2.0)


def test_jsbsim_plant_uses_the_same_earth_and_origin() -> None:
    import inspect

    from thermalsoar.envs import jsbsim_plant

    params = inspect.signature(jsbsim_plant.JSBSimPlant).parameters
    assert (params["origin_lat_deg"].default, params["origin_lon_deg"].default) == un.DEFAULT_ORIGIN[:2]
    assert not hasattr(jsbsim_plant, "local_radii_m")  # no second copy of the formula

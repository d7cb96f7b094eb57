"""The atmosphere's per-point formulas, compiled (numba, envs/jit.py): the thermal's core
profile, the wind profile u(z), and the wind with its rate of change along a path, for the
single thermal (:func:`wind_at`) and a field (:func:`field_wind_at`).

They are plain scalar arithmetic so that the batched point-mass kernels
(envs/pointmass_dynamics.py) call them from compiled code; :class:`thermalsoar.envs.
atmosphere.Atmosphere` wraps them for NumPy arrays. Units SI; frame local NED with the
mean wind along +north.
"""

from __future__ import annotations

import math
from typing import NamedTuple

from thermalsoar.envs.jit import jit
from thermalsoar.envs.thermal_field import field_updraft
from thermalsoar.envs.thermal_shape import core_profile, radial_shape

__all__ = ["ThermalParams", "field_wind_at", "profile_at", "thermal_wind_profile", "wind_at"]


class ThermalParams(NamedTuple):
    """The thermal as the kernels take it (:meth:`ThermalConfig.kernel_params`): floats
    only, named so no kernel reads a parameter by its position."""

    w_star_mps: float
    z_star_m: float
    centre_north_m: float  # the centre line's base at t = 0 (the field's origin)
    centre_east_m: float
    wind_profile: float  # index in atmosphere.WIND_PROFILES (a float: the record is all floats)
    wind_ref_height_m: float
    wind_profile_exponent: float
    roughness_length_m: float


@jit
def profile_at(code: int, z_ref: float, p: float, z0: float, height_m: float) -> tuple[float, float]:
    """u(z) / u and its height derivative (per metre) at one height; ``code`` is the
    index of the profile in :data:`WIND_PROFILES`."""
    if code == 0:
        return 1.0, 0.0
    if code == 1:
        if height_m <= 0.0:
            return 0.0, 0.0
        f = (height_m / z_ref) ** p
        return f, p * f / height_m
    if height_m <= z0:
        return 0.0, 0.0
    inv = 1.0 / math.log(z_ref / z0)
    return math.log(height_m / z0) * inv, inv / height_m


@jit
def thermal_wind_profile(th, height_m):
    """:func:`profile_at` with the profile of the thermal's record ``th``."""
    return profile_at(
        int(th.wind_profile), th.wind_ref_height_m, th.wind_profile_exponent, th.roughness_length_m, height_m
    )


@jit
def wind_at(
    th, lean, u_ref, drift_m, drift_rate_mps, north_m, east_m, height_m, air_north_mps, air_east_mps, air_up_mps
):
    """The wind at one point and its rate of change along the point's path.

    Args:
        th: the thermal (:class:`ThermalParams`, :meth:`ThermalConfig.kernel_params`).
        lean: effective lean (:attr:`Atmosphere.lean`), m per m.
        u_ref: horizontal wind at the reference height now (gusty), m/s.
        drift_m, drift_rate_mps: X(t) and dX/dt of the centre line's base.
        north_m, east_m, height_m: the point; air_*: its air-relative velocity, m/s.

    Returns:
        (u, w, du_dt, dw_dt): horizontal wind at the height, updraft, and their rates
        along the path (ground velocity = air velocity + wind), all zero at and below
        the ground. Between gust changes the wind is steady, so the rates are spatial.
    """
    if height_m <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    f, df_dz = thermal_wind_profile(th, height_m)
    u = u_ref * f
    dn = north_m - (th.centre_north_m + drift_m + lean * height_m)
    de = east_m - th.centre_east_m
    core, radius, dcore_dz, dr_dz = core_profile(height_m / th.z_star_m, th.z_star_m)
    w_core, dwc_dz = th.w_star_mps * core, th.w_star_mps * dcore_dz
    r2 = dn * dn + de * de
    inv_r2 = 1.0 / (radius * radius)
    q = r2 * inv_r2
    shape, slope = radial_shape(q)
    w = w_core * shape
    fac = w_core * slope * inv_r2  # dw/dr = 2 r fac
    # dw/dz at fixed r: through w_core and through R (q = r^2/R^2).
    dw_dz = dwc_dz * shape - 2.0 * q * fac * radius * dr_dz
    climb = air_up_mps + w
    # d(dn)/dt = ground north velocity - the centre's motion (its drift and its lean)
    dn_dot = air_north_mps + u - drift_rate_mps - lean * climb
    dw_dt = 2.0 * fac * (dn * dn_dot + de * air_east_mps) + dw_dz * climb
    return u, w, u_ref * df_dz * climb, dw_dt


@jit
def field_wind_at(
    th,
    rows,
    m,
    size,
    u_ref,
    drift_m,
    drift_rate_mps,
    t,
    north_m,
    east_m,
    height_m,
    air_north_mps,
    air_east_mps,
    air_up_mps,
):
    """:func:`wind_at` of a field: the wind at one point from the first ``m`` thermal rows
    (:data:`thermal_field.ROW`, leans filled in, positions relative to the field's origin
    th.centre_north_m, th.centre_east_m) on a square of side ``size`` tiled in north and east; the rates include each
    thermal's growth or decay."""
    if height_m <= 0.0:
        return 0.0, 0.0, 0.0, 0.0
    f, df_dz = thermal_wind_profile(th, height_m)
    u = u_ref * f
    w, dw_dt = field_updraft(
        rows,
        m,
        size,
        th.z_star_m,
        drift_m,
        drift_rate_mps,
        t,
        north_m - th.centre_north_m,
        east_m - th.centre_east_m,
        height_m,
        air_north_mps,
        air_east_mps,
        air_up_mps,
        u,
    )
    return u, w, u_ref * df_dz * (air_up_mps + w), dw_dt

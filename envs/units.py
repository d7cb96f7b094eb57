"""Unit conversions at the edges of the project (JSBSim and MAVLink).

Inside thermalsoar everything is SI (metres, seconds, radians, kilograms). Feet, knots,
degrees and degE7 appear only where JSBSim or MAVLink need them, and they are converted
here, in one place.
"""

from __future__ import annotations

import math

FT_PER_M = 1.0 / 0.3048
M_PER_FT = 0.3048
KT_PER_MPS = 3600.0 / 1852.0
MPS_PER_KT = 1852.0 / 3600.0
SLUG_PER_KG = 1.0 / 14.5939029
LBS_PER_KG = 1.0 / 0.45359237
FT2_PER_M2 = FT_PER_M**2
SLUGFT2_PER_KGM2 = SLUG_PER_KG * FT2_PER_M2
RAD_PER_DEG = math.pi / 180.0
DEG_PER_RAD = 180.0 / math.pi

#: Mean Earth radius used for the local flat-earth projection, m (WGS-84 mean radius).
EARTH_RADIUS_M = 6_371_008.8


def m_to_ft(x_m: float) -> float:
    return x_m * FT_PER_M


def ft_to_m(x_ft: float) -> float:
    return x_ft * M_PER_FT


def mps_to_kt(v_mps: float) -> float:
    return v_mps * KT_PER_MPS


def kt_to_mps(v_kt: float) -> float:
    return v_kt * MPS_PER_KT


def deg_to_rad(x_deg: float) -> float:
    return x_deg * RAD_PER_DEG


def rad_to_deg(x_rad: float) -> float:
    return x_rad * DEG_PER_RAD


def deg_to_degE7(x_deg: float) -> int:
    """Degrees to MAVLink's integer 1e-7 degrees."""
    return round(x_deg * 1e7)


def degE7_to_deg(x_degE7: int) -> float:
    return x_degE7 * 1e-7


def wrap_pi(angle_rad: float) -> float:
    """Wrap an angle to [-pi, pi)."""
    return (angle_rad + math.pi) % (2.0 * math.pi) - math.pi


def ne_to_latlon(
    north_m: float, east_m: float, origin_lat_deg: float, origin_lon_deg: float
) -> tuple[float, float]:
    """Local north/east offsets to geodetic latitude/longitude, flat-earth approximation.

    Good to well under a metre over the few kilometres a soaring episode covers.
    """
    lat_deg = origin_lat_deg + rad_to_deg(north_m / EARTH_RADIUS_M)
    coslat = math.cos(deg_to_rad(origin_lat_deg))
    lon_deg = origin_lon_deg + rad_to_deg(east_m / (EARTH_RADIUS_M * coslat))
    return lat_deg, lon_deg


def latlon_to_ne(
    lat_deg: float, lon_deg: float, origin_lat_deg: float, origin_lon_deg: float
) -> tuple[float, float]:
    """Inverse of :func:`ne_to_latlon`."""
    north_m = deg_to_rad(lat_deg - origin_lat_deg) * EARTH_RADIUS_M
    coslat = math.cos(deg_to_rad(origin_lat_deg))
    east_m = deg_to_rad(lon_deg - origin_lon_deg) * EARTH_RADIUS_M * coslat
    return north_m, east_m


# -- MAVLink's integer scalings (cm, mm, centidegrees, ms, us) ------------------------------
def m_to_cm(x_m: float) -> int:
    return round(x_m * 100.0)


def cm_to_m(x_cm: float) -> float:
    return x_cm * 0.01


def m_to_mm(x_m: float) -> int:
    return round(x_m * 1000.0)


def mm_to_m(x_mm: float) -> float:
    return x_mm * 0.001


def rad_to_cdeg(x_rad: float) -> int:
    return round(rad_to_deg(x_rad) * 100.0)


def cdeg_to_rad(x_cdeg: float) -> float:
    return deg_to_rad(x_cdeg * 0.01)


def s_to_ms(t_s: float) -> int:
    return round(t_s * 1000.0)


def s_to_us(t_s: float) -> int:
    return round(t_s * 1e6)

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

#: The one Earth model of the project: WGS-84, in a local flat-earth projection about an
#: origin with the ellipsoid's radii of curvature there (the JSBSim plant, thermal.xml, the
#: SITL's GPS and the IGC analysis all use it).
WGS84_A_M = 6378137.0
WGS84_E2 = 0.00669438

#: Where the local NED frame's origin is on Earth unless told otherwise (lat deg, lon deg,
#: ground altitude AMSL m): the Hula valley, where the paper's vultures were tracked.
DEFAULT_ORIGIN = (32.9, 35.7, 70.0)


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


def local_radii_m(origin_lat_deg: float) -> tuple[float, float]:
    """Metres per radian of latitude and of longitude at the origin: the WGS-84 meridian
    and prime-vertical radii of curvature (the latter times cos(lat))."""
    lat = deg_to_rad(origin_lat_deg)
    k = 1.0 - WGS84_E2 * math.sin(lat) ** 2
    return WGS84_A_M * (1.0 - WGS84_E2) / k**1.5, WGS84_A_M * math.cos(lat) / math.sqrt(k)


def ne_to_latlon(north_m: float, east_m: float, origin_lat_deg: float, origin_lon_deg: float) -> tuple[float, float]:
    """Local north/east offsets to geodetic latitude/longitude (flat earth, WGS-84 radii at
    the origin): good to well under a metre over the few kilometres an episode covers."""
    per_rad_lat, per_rad_lon = local_radii_m(origin_lat_deg)
    return origin_lat_deg + rad_to_deg(north_m / per_rad_lat), origin_lon_deg + rad_to_deg(east_m / per_rad_lon)


def latlon_to_ne(lat_deg: float, lon_deg: float, origin_lat_deg: float, origin_lon_deg: float) -> tuple[float, float]:
    """Inverse of :func:`ne_to_latlon`."""
    per_rad_lat, per_rad_lon = local_radii_m(origin_lat_deg)
    return deg_to_rad(lat_deg - origin_lat_deg) * per_rad_lat, deg_to_rad(lon_deg - origin_lon_deg) * per_rad_lon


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

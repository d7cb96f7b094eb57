"""MAVLink's integer field scalings (cm, mm, centidegrees, ms), in one place.

:mod:`thermalsoar.envs.units` owns the unit conversions of the project (degrees,
degE7, lat/lon); these helpers only add MAVLink's decimal scalings on top of it, and
call it for anything angular, so hil/ never multiplies by 180/pi itself.
"""

from __future__ import annotations

from thermalsoar.envs.units import deg_to_degE7, deg_to_rad, degE7_to_deg, rad_to_deg

__all__ = [
    "cdeg_to_rad",
    "cm_to_m",
    "degE7_to_deg",
    "deg_to_degE7",
    "m_to_cm",
    "m_to_mm",
    "mm_to_m",
    "rad_to_cdeg",
    "s_to_ms",
    "s_to_us",
]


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

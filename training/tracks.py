"""Thermalling analysis of recorded tracks (IGC flight logs), as the paper does for vultures.

The paper compares its agent with GPS tracks of free-ranging vultures (Methods,
"Comparing the RL agent to soaring vultures data"). The same analysis runs here on any
1 Hz track, for instance the glider logs in IGC format:

* thermalling segments: sustained turning in one direction (turn rate above a threshold
  for at least ``min_duration_s``, 100 s in the paper);
* wind from drift: the mean horizontal ground velocity over a whole segment (the paper's
  estimate; a full circle of air-relative flight averages out);
* bank from radial acceleration: sigma = arctan(a_r / g), from the air-relative velocity
  (ground velocity minus the segment's wind), averaged over the segment;
* thermalling radius by the paper's triangle method: points where the air-relative
  course crosses downwind (A) and upwind (B) form interlacing ABA and BAB triangles;
  each triangle's altitude from its middle vertex is a local diameter;
* theta (0 = headwind, mirrored by turn direction) along the segment, for histograms.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from thermalsoar.envs.aero import G_MPS2
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import theta_rad
from thermalsoar.envs.units import latlon_to_ne


@dataclass(frozen=True)
class Track:
    """A track resampled to local north/east metres around its first fix."""

    time_s: np.ndarray
    north_m: np.ndarray
    east_m: np.ndarray
    height_m: np.ndarray
    name: str = ""


def _igc_coordinate(text: str, degree_digits: int) -> float:
    degrees = int(text[:degree_digits])
    minutes = int(text[degree_digits:-1]) / 1000.0
    value = degrees + minutes / 60.0
    return -value if text[-1] in "SW" else value


def read_igc(path: str | Path) -> Track:
    """Parse the B (fix) records of an IGC file; GPS altitude is used when present."""
    times, lats, lons, heights = [], [], [], []
    day_offset = 0.0
    last = -1.0
    for line in Path(path).read_text(errors="replace").splitlines():
        if not line.startswith("B") or len(line) < 35:
            continue
        t = int(line[1:3]) * 3600 + int(line[3:5]) * 60 + int(line[5:7]) + day_offset
        if t < last:  # past midnight UTC
            day_offset += 86400.0
            t += 86400.0
        last = t
        lat = _igc_coordinate(line[7:15], 2)
        lon = _igc_coordinate(line[15:24], 3)
        pressure_alt, gps_alt = int(line[25:30]), int(line[30:35])
        times.append(t)
        lats.append(lat)
        lons.append(lon)
        heights.append(float(gps_alt if gps_alt != 0 else pressure_alt))
    if len(times) < 10:
        raise ConfigError(f"{path}: fewer than 10 B records, not a usable IGC track")
    ne = [latlon_to_ne(la, lo, lats[0], lons[0]) for la, lo in zip(lats, lons)]
    t = np.asarray(times, float)
    return Track(t - t[0], np.array([p[0] for p in ne]), np.array([p[1] for p in ne]), np.asarray(heights),
                 Path(path).stem)


@dataclass(frozen=True)
class Thermal:
    """One thermalling segment and its estimated figures."""

    start_s: float
    end_s: float
    climb_mps: float
    wind_north_mps: float
    wind_east_mps: float
    airspeed_mps: float
    bank_deg: float
    radius_m: float
    turn_direction: int  # +1 right (clockwise from above), -1 left
    theta_rad: np.ndarray
    climb_series_mps: np.ndarray

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s

    @property
    def wind_mps(self) -> float:
        return math.hypot(self.wind_north_mps, self.wind_east_mps)

    def summary(self) -> dict[str, float]:
        return {
            "start_s": self.start_s, "duration_s": self.duration_s, "climb_mps": self.climb_mps,
            "wind_mps": self.wind_mps, "airspeed_mps": self.airspeed_mps, "bank_deg": self.bank_deg,
            "radius_m": self.radius_m, "turn_direction": self.turn_direction,
        }


def _unwrap_course(vn: np.ndarray, ve: np.ndarray) -> np.ndarray:
    return np.unwrap(np.arctan2(ve, vn))


def _segments(turn_rate: np.ndarray, threshold: float, min_len: int) -> list[tuple[int, int, int]]:
    """Runs where the turn rate keeps one sign above ``threshold`` (smoothed)."""
    out = []
    sign = np.where(turn_rate > threshold, 1, np.where(turn_rate < -threshold, -1, 0))
    i = 0
    while i < len(sign):
        if sign[i] == 0:
            i += 1
            continue
        j = i
        while j + 1 < len(sign) and sign[j + 1] == sign[i]:
            j += 1
        if j - i + 1 >= min_len:
            out.append((i, j + 1, int(sign[i])))
        i = j + 1
    return out


def triangle_radii_m(north_m: np.ndarray, east_m: np.ndarray, theta: np.ndarray) -> np.ndarray:
    """Local radii by the paper's ABA/BAB triangle method.

    A points: the mirrored theta crosses +-pi (downwind); B points: it crosses 0 (upwind).
    In each consecutive triple of alternating points the distance of the middle vertex
    from the line through the outer two is a local diameter.
    """
    events: list[tuple[float, str]] = []
    for k in range(len(theta) - 1):
        a, b = theta[k], theta[k + 1]
        if a < 0.0 <= b and b - a < math.pi:
            events.append((k + (-a) / (b - a), "B"))
        elif a > 0.0 > b and a - b > math.pi:  # wrapped from +pi to -pi
            events.append((k + 0.5, "A"))
    pts = [(np.interp(s, np.arange(len(north_m)), north_m), np.interp(s, np.arange(len(east_m)), east_m), kind)
           for s, kind in events]
    radii = []
    for p, q, r in zip(pts, pts[1:], pts[2:]):
        if not (p[2] == r[2] != q[2]):
            continue
        base = np.array([r[0] - p[0], r[1] - p[1]])
        length = float(np.hypot(*base))
        if length < 1e-6:
            continue
        rel = np.array([q[0] - p[0], q[1] - p[1]])
        diameter = abs(base[0] * rel[1] - base[1] * rel[0]) / length
        radii.append(0.5 * diameter)
    return np.asarray(radii)


def find_thermals(
    track: Track,
    min_duration_s: float = 100.0,
    min_turn_rate_deg_s: float = 4.0,
    smooth_s: int = 9,
) -> list[Thermal]:
    """Thermalling segments of a track with their wind, climb, bank and radius."""
    t, n, e, h = track.time_s, track.north_m, track.east_m, track.height_m
    dt = np.gradient(t)
    if np.any(dt <= 0):
        raise ConfigError(f"{track.name}: time stamps must increase")
    vn, ve = np.gradient(n) / dt, np.gradient(e) / dt
    rate = np.gradient(_unwrap_course(vn, ve)) / dt
    kernel = np.ones(smooth_s) / smooth_s
    smooth_rate = np.convolve(rate, kernel, mode="same")
    thermals = []
    med_dt = float(np.median(dt))
    for i, j, direction in _segments(smooth_rate, math.radians(min_turn_rate_deg_s), int(min_duration_s / med_dt)):
        sl = slice(i, j)
        wn, we = float(np.mean(vn[sl])), float(np.mean(ve[sl]))
        an, ae = vn[sl] - wn, ve[sl] - we
        air_course = _unwrap_course(an, ae)
        airspeed = np.hypot(an, ae)
        air_rate = np.gradient(air_course) / dt[sl]
        bank = np.degrees(np.arctan(np.abs(airspeed * air_rate) / G_MPS2))
        theta = np.array([theta_rad(c, wn, we, float(direction)) for c in air_course])
        radii = triangle_radii_m(n[sl], e[sl], theta)
        climb = np.gradient(h[sl]) / dt[sl]
        thermals.append(Thermal(
            start_s=float(t[i]), end_s=float(t[j - 1]),
            climb_mps=float((h[j - 1] - h[i]) / (t[j - 1] - t[i])),
            wind_north_mps=wn, wind_east_mps=we,
            airspeed_mps=float(np.mean(airspeed)), bank_deg=float(np.mean(bank)),
            radius_m=float(np.median(radii)) if len(radii) else float(np.mean(airspeed / np.abs(air_rate))),
            turn_direction=direction, theta_rad=theta, climb_series_mps=climb,
        ))
    return thermals

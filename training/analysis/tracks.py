"""Thermalling analysis of recorded tracks (IGC flight logs), as the paper does for vultures.

The paper compares its agent with GPS tracks of free-ranging vultures (Methods,
"Comparing the RL agent to soaring vultures data"). The same analysis runs here on any
track, for instance the glider logs in IGC format (read by :mod:`thermalsoar.training.analysis.igc`):

* the track is resampled to 1 Hz, because the bank and radius estimates below are
  derivatives that alias on sparser fixes: cubic (Hermite) in local north/east across
  gaps up to ``MAX_INTERP_GAP_S``, linear beyond, where the samples are marked
  unresolved and bank, radius and airspeed are not estimated (a 4 s log gives thermals,
  climb and wind only);
* only the flight is analysed: take-off and landing are found from ground speed and
  height change over a window (:class:`FlightDetection`), so ground runs, taxiing and
  a parked logger's GPS jitter never become thermals;
* thermalling segments: sustained turning in one direction (turn rate above a threshold
  for at least ``min_duration_s`` seconds of time, 100 s in the paper);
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

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from thermalsoar.envs.aero import G_MPS2
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import theta_rad
from thermalsoar.envs.units import latlon_to_ne
from thermalsoar.training.analysis.igc import read_igc_fixes

STEP_S = 1.0
#: the longest gap between fixes interpolated for the bank, radius and airspeed estimates.
#: On circles of 22-30 m at 11-12 m/s the cubic resampling of 2 s fixes gives bank and
#: radius within 1.5 % of the 1 Hz figures, 3 s fixes within 6 %, 4 s fixes 4-18 % low
#: (linear resampling: 6 % low at 2 s, 30 % low at 4 s)
MAX_INTERP_GAP_S = 2.0
#: the longest gap bridged by the cubic (beyond it a straight line: no overshoot across a
#: logger's dropout); up to it sparse fixes still give a smooth course for finding thermals
MAX_CUBIC_GAP_S = 10.0
#: the fewest 1 Hz samples a thermalling segment is analysed from (derivatives need three)
MIN_SEGMENT_SAMPLES = 3
#: share of a thermal's samples that must be resolved for bank, radius and airspeed
MIN_RESOLVED_FRACTION = 0.9


@dataclass(frozen=True)
class Track:
    """A track in local north/east metres around its first fix and height (m), with time
    from the first fix. :func:`read_igc` returns it resampled to 1 Hz (see
    :func:`resample_track`); ``resolved`` (None = every sample) marks the samples that
    lie within ``MAX_INTERP_GAP_S`` of real fixes, ``warnings`` what reading repaired."""

    time_s: np.ndarray
    north_m: np.ndarray
    east_m: np.ndarray
    height_m: np.ndarray
    name: str = ""
    resolved: np.ndarray | None = None
    warnings: tuple[str, ...] = ()
    start_utc_s: float = math.nan
    fix_interval_s: float = math.nan  # median interval of the fixes before resampling

    def __post_init__(self) -> None:
        n = len(self.time_s)
        for name in ("north_m", "east_m", "height_m"):
            if len(getattr(self, name)) != n:
                raise ConfigError(f"Track.{name} has {len(getattr(self, name))} samples, time_s has {n}")
        if n and np.any(np.diff(self.time_s) <= 0.0):
            raise ConfigError(f"{self.name or 'track'}: time stamps must increase")

    def resolved_mask(self) -> np.ndarray:
        return np.ones(len(self.time_s), bool) if self.resolved is None else np.asarray(self.resolved, bool)


def _hermite(grid: np.ndarray, t: np.ndarray, y: np.ndarray) -> np.ndarray:
    """Cubic Hermite interpolation with central-difference tangents (a circle sampled
    every 2 s keeps its curvature, where straight chords would cut it)."""
    slope = np.gradient(y, t)
    k = np.clip(np.searchsorted(t, grid, side="right") - 1, 0, len(t) - 2)
    h = t[k + 1] - t[k]
    s = (grid - t[k]) / h
    return (
        (2 * s**3 - 3 * s**2 + 1) * y[k]
        + (s**3 - 2 * s**2 + s) * h * slope[k]
        + (3 * s**2 - 2 * s**3) * y[k + 1]
        + (s**3 - s**2) * h * slope[k + 1]
    )


def resample_track(track: Track, step_s: float = STEP_S, max_gap_s: float = MAX_INTERP_GAP_S) -> Track:
    """The track on a regular ``step_s`` grid: north/east cubic (:func:`_hermite`) where
    the fixes are at most ``max_gap_s`` apart, linear across longer gaps; height linear.

    A track already on the grid comes back as it is. A grid sample is resolved when the
    fixes around it (both neighbours for a sample on a fix) are at most ``max_gap_s``
    apart; when samples are not, a warning says how many."""
    t = np.asarray(track.time_s, float)
    if len(t) < 2:
        raise ConfigError(f"{track.name or 'track'}: fewer than 2 samples")
    d = np.diff(t)
    interval = float(np.median(d))
    if np.allclose(d, step_s, rtol=0.0, atol=1e-6):
        resolved = track.resolved_mask() if step_s <= max_gap_s + 1e-9 else np.zeros(len(t), bool)
        return dataclasses.replace(track, resolved=resolved, fix_interval_s=interval)
    grid = t[0] + step_s * np.arange(math.floor((t[-1] - t[0]) / step_s + 1e-9) + 1)
    hi = np.searchsorted(t, grid - 1e-9, side="left")  # first fix at or after the sample
    lo = np.searchsorted(t, grid + 1e-9, side="right") - 1  # last fix at or before it
    on_fix = lo == hi
    span = t[np.minimum(hi, len(t) - 1)] - t[np.maximum(lo, 0)]
    before = np.where(lo > 0, t[lo] - t[np.maximum(lo - 1, 0)], 0.0)
    after = np.where(lo < len(t) - 1, t[np.minimum(lo + 1, len(t) - 1)] - t[lo], 0.0)
    span = np.where(on_fix, np.maximum(before, after), span)
    resolved = span <= max_gap_s + 1e-6
    warnings = list(track.warnings)
    if not resolved.all():
        warnings.append(
            f"{100.0 * (1.0 - resolved.mean()):.0f} % of the track lies in gaps between fixes longer than "
            f"{max_gap_s:g} s (median fix interval {interval:g} s): interpolated to 1 Hz to find thermals, "
            "but bank, radius and airspeed are not estimated there"
        )
    smooth = span <= MAX_CUBIC_GAP_S + 1e-6
    north, east = (
        np.where(smooth, _hermite(grid, t, np.asarray(y, float)), np.interp(grid, t, y))
        for y in (track.north_m, track.east_m)
    )
    return dataclasses.replace(
        track,
        time_s=grid,
        north_m=north,
        east_m=east,
        height_m=np.interp(grid, t, track.height_m),
        resolved=resolved,
        warnings=tuple(warnings),
        fix_interval_s=interval,
    )


def read_igc(path: str | Path, max_gap_s: float = MAX_INTERP_GAP_S) -> Track:
    """An IGC file as a 1 Hz :class:`Track` (validated and repaired as
    :func:`thermalsoar.training.analysis.igc.read_igc_fixes` describes)."""
    fixes = read_igc_fixes(path)
    lat0, lon0 = float(fixes.lat_deg[0]), float(fixes.lon_deg[0])
    ne = np.array([latlon_to_ne(la, lo, lat0, lon0) for la, lo in zip(fixes.lat_deg, fixes.lon_deg)])
    t = fixes.time_s
    raw = Track(
        t - t[0], ne[:, 0], ne[:, 1], fixes.height_m, Path(path).stem, warnings=fixes.warnings, start_utc_s=float(t[0])
    )
    return resample_track(raw, max_gap_s=max_gap_s)


@dataclass(frozen=True)
class FlightDetection:
    """When a 1 Hz track is in the air, from ground speed and height change.

    A sample is airborne when, over the ``window_s`` centred on it, the mean ground speed
    is at least ``min_ground_speed_mps`` (15 km/h; speed as the chord over ``speed_span_s``,
    which the GPS jitter of a parked logger barely moves, unlike fix-to-fix speed) or the
    height changes by at least ``min_height_change_m`` (a glider hovering in a strong
    wind). A stop shorter than ``min_ground_s`` does not end a flight; an airborne stretch
    shorter than ``min_flight_s`` is not a flight (a take-off run, a taxi). A retrieve
    drive with the logger still on passes these thresholds too: it shows as a flight of
    its own after the landing stop, never as part of the real one."""

    window_s: float = 20.0
    speed_span_s: float = 5.0
    min_ground_speed_mps: float = 4.0
    min_height_change_m: float = 10.0
    min_ground_s: float = 30.0
    min_flight_s: float = 60.0

    def __post_init__(self) -> None:
        for f in dataclasses.fields(self):
            value = getattr(self, f.name)
            if not (isinstance(value, (int, float)) and math.isfinite(value) and 0.0 < value <= 3600.0):
                raise ConfigError(f"FlightDetection.{f.name} must be in (0, 3600], got {value!r}")


def _fill_short_runs(mask: np.ndarray, value: bool, min_len: int) -> np.ndarray:
    """Runs of ``value`` shorter than ``min_len`` samples take the opposite value."""
    out = mask.copy()
    edges = np.flatnonzero(np.diff(mask.astype(np.int8))) + 1
    starts, stops = np.r_[0, edges], np.r_[edges, len(mask)]
    for a, b in zip(starts, stops):
        if mask[a] == value and b - a < min_len:
            out[a:b] = not value
    return out


def airborne_mask(track: Track, detection: FlightDetection = FlightDetection()) -> np.ndarray:
    """Per sample of a 1 Hz track: in flight (see :class:`FlightDetection`)."""
    n = len(track.time_s)
    idx = np.arange(n)

    def around(half_s: float) -> tuple[np.ndarray, np.ndarray]:
        half = max(1, round(half_s / STEP_S))
        return np.clip(idx - half, 0, n - 1), np.clip(idx + half, 0, n - 1)

    lo, hi = around(0.5 * detection.speed_span_s)
    elapsed = np.maximum(track.time_s[hi] - track.time_s[lo], 1e-9)
    chord = np.hypot(track.north_m[hi] - track.north_m[lo], track.east_m[hi] - track.east_m[lo]) / elapsed
    lo, hi = around(0.5 * detection.window_s)
    cumulative = np.r_[0.0, np.cumsum(chord)]
    speed = (cumulative[hi + 1] - cumulative[lo]) / (hi - lo + 1)
    climb = np.abs(track.height_m[hi] - track.height_m[lo])
    air = (speed >= detection.min_ground_speed_mps) | (climb >= detection.min_height_change_m)
    air = _fill_short_runs(air, False, round(detection.min_ground_s / STEP_S))
    return _fill_short_runs(air, True, round(detection.min_flight_s / STEP_S))


def flight_segments(track: Track, detection: FlightDetection | None = FlightDetection()) -> list[tuple[int, int]]:
    """(first, stop) sample indices of each flight, take-off to landing (all, without detection)."""
    if detection is None:
        return [(0, len(track.time_s))]
    air = airborne_mask(track, detection)
    edges = np.flatnonzero(np.diff(air.astype(np.int8))) + 1
    starts, stops = np.r_[0, edges], np.r_[edges, len(air)]
    return [(int(a), int(b)) for a, b in zip(starts, stops) if air[a]]


@dataclass(frozen=True)
class Thermal:
    """One thermalling segment and its estimated figures (airspeed, bank and radius are
    NaN when the segment is not ``resolved``: fixes too sparse, see MAX_INTERP_GAP_S)."""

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
    resolved: bool = field(default=True)

    @property
    def duration_s(self) -> float:
        return self.end_s - self.start_s

    @property
    def wind_mps(self) -> float:
        return math.hypot(self.wind_north_mps, self.wind_east_mps)

    def summary(self) -> dict[str, float]:
        return {
            "start_s": self.start_s,
            "duration_s": self.duration_s,
            "climb_mps": self.climb_mps,
            "wind_mps": self.wind_mps,
            "airspeed_mps": self.airspeed_mps,
            "bank_deg": self.bank_deg,
            "radius_m": self.radius_m,
            "turn_direction": self.turn_direction,
            "resolved": int(self.resolved),
        }


def _unwrap_course(vn: np.ndarray, ve: np.ndarray) -> np.ndarray:
    return np.unwrap(np.arctan2(ve, vn))


def _segments(
    time_s: np.ndarray, turn_rate: np.ndarray, threshold: float, min_duration_s: float
) -> list[tuple[int, int, int]]:
    """Runs where the turn rate keeps one sign above ``threshold`` for ``min_duration_s``."""
    out = []
    sign = np.where(turn_rate > threshold, 1, np.where(turn_rate < -threshold, -1, 0))
    edges = np.flatnonzero(np.diff(sign)) + 1
    for i, j in zip(np.r_[0, edges], np.r_[edges, len(sign)]):
        if sign[i] != 0 and time_s[j - 1] - time_s[i] >= min_duration_s - 1e-9:
            out.append((int(i), int(j), int(sign[i])))
    return out


def triangle_radii_m(
    north_m: np.ndarray, east_m: np.ndarray, theta: np.ndarray, wind_course_rad: float | None = None
) -> np.ndarray:
    """Local radii by the paper's ABA/BAB triangle method.

    A points: the mirrored theta crosses +-pi (downwind); B points: it crosses 0 (upwind).
    In each consecutive triple of alternating points the distance of the middle vertex
    from the line through the outer two is a local diameter.

    With ``wind_course_rad`` (the direction theta is measured from) the diameter is the
    middle vertex's offset from the outer two's midpoint, across that direction. In a
    steady wind this is the paper's figure: the outer vertices lie one drift apart along
    the wind, their midpoint is where the drift had carried the circle when the middle
    one was flown, and A and B are ends of the diameter across the wind. It stays right
    when the drift of a circle is not along the estimated wind, and in calm air, where
    the outer vertices nearly coincide and the line through them points anywhere (the
    paper's construction then reads far too small: 21 m for a 33 m circle).
    """
    events: list[tuple[float, str]] = []
    for k in range(len(theta) - 1):
        a, b = theta[k], theta[k + 1]
        if a < 0.0 <= b and b - a < math.pi:
            events.append((k + (-a) / (b - a), "B"))
        elif a > 0.0 > b and a - b > math.pi:  # wrapped from +pi to -pi
            events.append((k + (math.pi - a) / (b + 2.0 * math.pi - a), "A"))
    index = np.arange(len(north_m))
    pts = [(float(np.interp(s, index, north_m)), float(np.interp(s, index, east_m)), kind) for s, kind in events]
    radii = []
    for p, q, r in zip(pts, pts[1:], pts[2:]):
        if not (p[2] == r[2] != q[2]):
            continue
        if wind_course_rad is None:
            base = np.array([r[0] - p[0], r[1] - p[1]])
            rel = np.array([q[0] - p[0], q[1] - p[1]])
        else:
            base = np.array([math.cos(wind_course_rad), math.sin(wind_course_rad)])
            rel = np.array([q[0] - 0.5 * (p[0] + r[0]), q[1] - 0.5 * (p[1] + r[1])])
        length = float(np.hypot(*base))
        if length < 1e-6:
            continue
        diameter = abs(base[0] * rel[1] - base[1] * rel[0]) / length
        radii.append(0.5 * diameter)
    return np.asarray(radii)


def find_thermals(
    track: Track,
    min_duration_s: float = 100.0,
    min_turn_rate_deg_s: float = 4.0,
    smooth_s: float = 9.0,
    flight: FlightDetection | None = FlightDetection(),
) -> list[Thermal]:
    """Thermalling segments of the flights in a track with their wind, climb, bank and radius.

    The track is resampled to 1 Hz first (a no-op for :func:`read_igc`'s tracks); with
    ``flight`` None the whole track counts as flight."""
    track = resample_track(track)
    thermals = []
    for a, b in flight_segments(track, flight):
        thermals += _thermals_in(track, slice(a, b), min_duration_s, min_turn_rate_deg_s, smooth_s)
    return thermals


def _thermals_in(
    track: Track, piece: slice, min_duration_s: float, min_turn_rate_deg_s: float, smooth_s: float
) -> list[Thermal]:
    t, n, e, h = track.time_s[piece], track.north_m[piece], track.east_m[piece], track.height_m[piece]
    resolved = track.resolved_mask()[piece]
    if len(t) < 3:
        return []
    vn, ve = np.gradient(n, t), np.gradient(e, t)
    rate = np.gradient(_unwrap_course(vn, ve), t)
    width = max(1, round(smooth_s / STEP_S))
    smooth_rate = np.convolve(rate, np.ones(width) / width, mode="same")
    thermals = []
    for i, j, direction in _segments(t, smooth_rate, math.radians(min_turn_rate_deg_s), min_duration_s):
        if j - i < MIN_SEGMENT_SAMPLES:  # too short for a rate of turn, a climb or a triangle
            continue
        sl = slice(i, j)
        wn, we = float(np.mean(vn[sl])), float(np.mean(ve[sl]))
        an, ae = vn[sl] - wn, ve[sl] - we
        air_course = _unwrap_course(an, ae)
        airspeed = np.hypot(an, ae)
        air_rate = np.gradient(air_course, t[sl])
        theta = theta_rad(air_course, wn, we, float(direction))
        ok = bool(np.mean(resolved[sl]) >= MIN_RESOLVED_FRACTION)
        airspeed_mps = bank_deg = radius_m = math.nan
        if ok:
            good = resolved[sl]
            bank = np.degrees(np.arctan(np.abs(airspeed * air_rate) / G_MPS2))
            wind_course = 0.0 if wn == 0.0 and we == 0.0 else math.atan2(we, wn)  # as theta_rad
            radii = triangle_radii_m(n[sl], e[sl], theta, wind_course)
            airspeed_mps, bank_deg = float(np.mean(airspeed[good])), float(np.mean(bank[good]))
            radius_m = float(np.median(radii)) if len(radii) else float(np.mean(airspeed / np.abs(air_rate)))
        thermals.append(
            Thermal(
                start_s=float(t[i]),
                end_s=float(t[j - 1]),
                climb_mps=float((h[j - 1] - h[i]) / (t[j - 1] - t[i])),
                wind_north_mps=wn,
                wind_east_mps=we,
                airspeed_mps=airspeed_mps,
                bank_deg=bank_deg,
                radius_m=radius_m,
                turn_direction=direction,
                theta_rad=theta,
                climb_series_mps=np.gradient(h[sl], t[sl]),
                resolved=ok,
            )
        )
    return thermals

"""Where a replayed flight is on Earth, and its IGC and Tacview ACMI files.

Local north/east/height (height = -down) become latitude, longitude and altitude through
:func:`thermalsoar.envs.units.ne_to_latlon` around an origin (default the project's one,
``envs.units.DEFAULT_ORIGIN``). The IGC file has 1 Hz fixes at whole seconds (the
source's own times when it is sparser) and is read back by ``thermalsoar track``; a
height or position IGC cannot hold is a TrackError naming the file, nothing written.
The ACMI file (Tacview's text format 2.1) has the glider (object 101) with
``T=lon|lat|alt|roll|pitch|yaw`` at every source sample, its true airspeed (``TAS``) and
angle of attack (``AOA``), and its climb rate as a ``Label`` (shown beside it) and as the
custom number ``ClimbRate`` (m/s); the mean wind, where known, as the custom numbers
``WindSpeed`` (m/s) and ``WindDirection`` (deg, where it blows from) on the glider and in
the file's comments. Where the flight carries its thermals (an env episode flown with
``--agent``), each is an object (ids 200 + its number, hexadecimal as ACMI's ids are):
its core at the glider's height at that time (``T=lon|lat|alt``), its radius
(``Radius``, m) and its core updraft there (``Label`` and the custom ``Updraft``, m/s); a
field's thermals appear with their first record and are removed (``-ID``) when they decay.
:mod:`thermalsoar.training.analysis.replay` reads the sources and runs the command.
"""

from __future__ import annotations

import datetime as dt
import math
from pathlib import Path
from typing import TYPE_CHECKING

import numpy as np

from thermalsoar.envs.errors import ConfigError, TrackError
from thermalsoar.envs.units import DEFAULT_ORIGIN, ne_to_latlon, rad_to_deg
from thermalsoar.training.analysis.igc import igc_text

if TYPE_CHECKING:
    from thermalsoar.training.analysis.flight_file import Flight

DEFAULT_START = "2024-06-21T12:00:00Z"
ACMI_OBJECT_ID = "101"
#: ACMI object id of thermal k: 0x200 + k
ACMI_THERMAL_BASE = 0x200
#: columns of a Flight's ``thermals`` rows
THERMAL_COLUMNS = ("time_s", "id", "north_m", "east_m", "height_m", "core_updraft_mps", "radius_m")


# -- geodetic output ------------------------------------------------------------------------
def geodetic(flight: Flight, origin: tuple[float, float, float]) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Latitude, longitude (deg) and altitude (m AMSL) of every sample."""
    lat, lon = np.array([ne_to_latlon(n, e, origin[0], origin[1]) for n, e in zip(flight.north_m, flight.east_m)]).T
    return lat, lon, origin[2] + flight.height_m


def attitude_deg(flight: Flight) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Roll (bank, right wing down positive), pitch and yaw (0-360, clockwise from north)."""
    t = flight.time_s
    vn, ve, vu = (np.gradient(x, t) for x in (flight.north_m, flight.east_m, flight.height_m))
    bank = flight.roll_rad if flight.roll_rad is not None else np.zeros_like(t)
    if flight.pitch_rad is not None:
        pitch = flight.pitch_rad
    else:
        alpha = flight.alpha_rad if flight.alpha_rad is not None else np.zeros_like(t)
        pitch = np.arctan2(vu, np.hypot(vn, ve)) + alpha * np.cos(bank)
    heading = flight.yaw_rad if flight.yaw_rad is not None else np.arctan2(ve, vn)
    return (
        rad_to_deg(np.nan_to_num(bank)),
        rad_to_deg(np.nan_to_num(pitch)),
        rad_to_deg(np.mod(np.nan_to_num(heading), 2.0 * math.pi)),
    )


def parse_start(text: str) -> dt.datetime:
    """An ISO 8601 UTC time (``2024-06-21T12:00:00Z``) as an aware datetime."""
    try:
        start = dt.datetime.fromisoformat(text.replace("Z", "+00:00"))
    except ValueError:
        raise ConfigError(f"start time must be ISO 8601 like {DEFAULT_START!r}, got {text!r}") from None
    return start.replace(tzinfo=dt.timezone.utc) if start.tzinfo is None else start.astimezone(dt.timezone.utc)


def parse_origin(text: str) -> tuple[float, float, float]:
    """``LAT,LON`` or ``LAT,LON,ALT`` (deg, deg, m AMSL), validated."""
    try:
        values = [float(v) for v in text.split(",")]
    except ValueError:
        values = []
    if len(values) not in (2, 3) or not all(math.isfinite(v) for v in values):
        raise ConfigError(f"origin must be LAT,LON or LAT,LON,ALT in degrees and metres, got {text!r}")
    if not (-85.0 <= values[0] <= 85.0 and -180.0 <= values[1] <= 180.0):
        raise ConfigError(f"origin latitude must be in [-85, 85] and longitude in [-180, 180], got {text!r}")
    return values[0], values[1], values[2] if len(values) == 3 else DEFAULT_ORIGIN[2]


def write_igc(
    flight: Flight,
    path: str | Path,
    origin: tuple[float, float, float] = DEFAULT_ORIGIN,
    start: dt.datetime | None = None,
) -> Path:
    """The flight as an IGC file readable by ``thermalsoar track`` (see the module docstring)."""
    start = start or parse_start(DEFAULT_START)
    t = flight.time_s
    if np.median(np.diff(t)) <= 1.0 + 1e-6:  # at least 1 Hz: whole seconds, interpolated
        grid = np.arange(math.ceil(t[0] - 1e-6), math.floor(t[-1] + 1e-6) + 1, dtype=float)
    else:  # sparser: the source's own times, to the second
        grid = np.unique(np.round(t))
    resampled = type(flight)(
        grid, *(np.interp(grid, t, x) for x in (flight.north_m, flight.east_m, flight.height_m)), name=flight.name
    )
    lat, lon, alt = geodetic(resampled, origin)
    path = Path(path)
    try:
        text = igc_text(start, grid, lat, lon, alt, glider=flight.source, pilot=flight.name)
    except TrackError as exc:  # a height or position IGC cannot hold: nothing written
        raise TrackError(f"{path}: {exc}") from None
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(text)
    return path


def _acmi_value(text: str) -> str:
    """A text property for ACMI: commas (the property separator) escaped, one line."""
    return " ".join(str(text).split()).replace(",", "\\,")


def acmi_text(
    flight: Flight, origin: tuple[float, float, float] = DEFAULT_ORIGIN, start: dt.datetime | None = None
) -> str:
    """The flight in Tacview's ACMI 2.1 text format (see the module docstring)."""
    start = start or parse_start(DEFAULT_START)
    lat, lon, alt = geodetic(flight, origin)
    roll, pitch, yaw = attitude_deg(flight)
    lines = [
        "FileType=text/acmi/tacview",
        "FileVersion=2.1",
        f"0,ReferenceTime={start:%Y-%m-%dT%H:%M:%SZ}",
        "0,DataRecorder=thermalsoar replay",
        f"0,DataSource=thermalsoar {_acmi_value(flight.source)}",
        f"0,Title={_acmi_value(flight.name)}",
    ]
    wind = ""
    if flight.wind_mps is not None and math.isfinite(flight.wind_mps):
        # u blows towards +north: it comes from the south (180 deg), or from the north if negative
        speed, source_deg = abs(flight.wind_mps), 180.0 if flight.wind_mps >= 0 else 0.0
        wind = f",WindSpeed={speed:.2f},WindDirection={source_deg:.0f}"
        lines.append(f"0,Comments=mean wind {speed:.1f} m/s from {source_deg:.0f} deg")
    thermals = _thermal_records(flight, origin)
    times = sorted(set(flight.time_s.tolist()) | set(thermals))
    sample = {t: k for k, t in enumerate(flight.time_s.tolist())}
    for t in times:
        lines.append(f"#{t:.2f}")
        k = sample.get(t)
        if k is not None:
            place = f"{lon[k]:.7f}|{lat[k]:.7f}|{alt[k]:.2f}|{roll[k]:.1f}|{pitch[k]:.1f}|{yaw[k]:.1f}"
            record = f"{ACMI_OBJECT_ID},T={place}"
            if flight.airspeed_mps is not None and math.isfinite(flight.airspeed_mps[k]):
                record += f",TAS={flight.airspeed_mps[k]:.2f}"
            if flight.alpha_rad is not None and math.isfinite(flight.alpha_rad[k]):
                record += f",AOA={rad_to_deg(flight.alpha_rad[k]):.1f}"
            if flight.climb_mps is not None and math.isfinite(flight.climb_mps[k]):
                record += f",ClimbRate={flight.climb_mps[k]:.2f},Label=climb {flight.climb_mps[k]:+.1f} m/s"
            if k == 0:
                record += f",Type=Air+FixedWing,Name=Glider,Pilot={_acmi_value(flight.name)},Color=Blue{wind}"
            lines.append(record)
        lines.extend(thermals.get(t, ()))
    return "\n".join(lines) + "\n"


def _thermal_records(flight: Flight, origin: tuple[float, float, float]) -> dict[float, list[str]]:
    """ACMI lines of the flight's thermals by time: each thermal's record at the times it
    has rows, and its removal at the first later row time it has none (it decayed)."""
    rows = flight.thermals
    if rows is None or len(rows) == 0:
        return {}
    rows = np.asarray(rows, float)
    lat, lon = np.array([ne_to_latlon(n, e, origin[0], origin[1]) for n, e in rows[:, 2:4].tolist()]).T
    alt = origin[2] + rows[:, 4]
    out: dict[float, list[str]] = {}
    seen: set[int] = set()
    alive: set[int] = set()
    for t in sorted(set(rows[:, 0].tolist())):
        now = np.flatnonzero(rows[:, 0] == t)
        ids = {int(rows[j, 1]) for j in now}
        lines = [f"-{ACMI_THERMAL_BASE + k:x}" for k in sorted(alive - ids)]
        for j in now:
            k = int(rows[j, 1])
            core = rows[j, 5]
            record = (
                f"{ACMI_THERMAL_BASE + k:x},T={lon[j]:.7f}|{lat[j]:.7f}|{alt[j]:.2f},"
                f"Radius={rows[j, 6]:.1f},Updraft={core:.2f},Label=updraft {core:.1f} m/s"
            )
            if k not in seen:
                record += f",Type=Misc+Beacon,Name=Thermal {k},Color=Red"
                seen.add(k)
            lines.append(record)
        alive = ids
        out[float(t)] = lines
    return out


def write_acmi(
    flight: Flight,
    path: str | Path,
    origin: tuple[float, float, float] = DEFAULT_ORIGIN,
    start: dt.datetime | None = None,
) -> Path:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    path.write_text(acmi_text(flight, origin, start), encoding="utf-8")
    return path

"""IGC flight logs: B records read strictly, and written for replays.

Reading takes what a real logger writes and refuses or repairs, with a warning, what
would silently corrupt the analysis downstream:

* every B record is validated (time of day, latitude and longitude digits, ranges and
  hemispheres, the A/V validity flag, the two altitudes); a malformed one raises
  :class:`~thermalsoar.envs.errors.TrackError` naming the file and line, as do a
  missing, unreadable or binary file and one with fewer than 10 usable fixes;
* fixes flagged V (no 3-D GNSS fix) and fixes at (0, 0) carry no position and are dropped;
* a backward time step is a midnight rollover only when the previous fix lies in the
  last hour of the UTC day and the new one in the first hour; a fix up to
  ``MAX_REORDER_S`` before the latest is put back in order, an earlier one is dropped;
  a repeated time stamp drops the later fix.

The altitude is the GNSS one unless the file has none (all zero), then the pressure
altitude; never a mix, whose offset would read as climb.
"""

from __future__ import annotations

import datetime as dt
import math
import re
from dataclasses import dataclass
from pathlib import Path

import numpy as np

from thermalsoar.envs.errors import TrackError

#: a fix at most this far before the latest one is reordered; an earlier one is dropped
MAX_REORDER_S = 10.0
#: a midnight rollover: previous fix in the day's last hour, new fix in the next day's first
ROLLOVER_WINDOW_S = 3600.0
MIN_FIXES = 10
ALTITUDE_RANGE_M = (-1000, 20000)
_ALTITUDE = re.compile(r"-\d{4}|\d{5}")
_DATE = re.compile(r"HFDTE(?:DATE:)?(\d{2})(\d{2})(\d{2})")


@dataclass(frozen=True)
class IgcFixes:
    """The usable fixes of an IGC file, in time order.

    ``time_s`` counts from midnight UTC of the first fix's day (past 86400 after a
    rollover); ``height_m`` is GNSS altitude, or pressure altitude when the file has no
    GNSS altitude (``altitude_source`` says which)."""

    time_s: np.ndarray
    lat_deg: np.ndarray
    lon_deg: np.ndarray
    height_m: np.ndarray
    altitude_source: str
    date: dt.date | None
    warnings: tuple[str, ...]


def _digits(line: str, start: int, stop: int, what: str, fail) -> int:
    text = line[start:stop]
    if not text.isdigit() or len(text) != stop - start:
        fail(f"{what} {text!r} is not {stop - start} digits")
    return int(text)


def _parse_b(line: str, fail) -> tuple[int, float, float, str, int, int]:
    """(seconds of day, lat, lon, validity, pressure alt, GNSS alt) of one B record."""
    if len(line) < 35:
        fail(f"{len(line)} characters, a B record has at least 35")
    hh, mm, ss = (_digits(line, i, i + 2, name, fail) for i, name in ((1, "hours"), (3, "minutes"), (5, "seconds")))
    if hh > 23 or mm > 59 or ss > 59:
        fail(f"time {line[1:7]!r} is not a time of day (HHMMSS)")
    lat_deg, lat_mmin = _digits(line, 7, 9, "latitude degrees", fail), _digits(line, 9, 14, "latitude minutes", fail)
    lon_deg, lon_mmin = (
        _digits(line, 15, 18, "longitude degrees", fail),
        _digits(line, 18, 23, "longitude minutes", fail),
    )
    if line[14] not in "NS":
        fail(f"latitude hemisphere {line[14]!r} is not N or S")
    if line[23] not in "EW":
        fail(f"longitude hemisphere {line[23]!r} is not E or W")
    if lat_mmin >= 60000 or lon_mmin >= 60000:
        fail("minutes of arc must be below 60")
    lat = lat_deg + lat_mmin / 60000.0
    lon = lon_deg + lon_mmin / 60000.0
    if lat > 90.0 or lon > 180.0:
        fail(f"latitude {lat:.5f} or longitude {lon:.5f} out of range (90, 180 deg)")
    validity = line[24]
    if validity not in "AV":
        fail(f"fix validity {validity!r} is not A (3-D fix) or V (no 3-D fix)")
    alts = []
    for start, name in ((25, "pressure altitude"), (30, "GNSS altitude")):
        text = line[start : start + 5]
        if not _ALTITUDE.fullmatch(text):
            fail(f"{name} {text!r} is not 5 digits (or '-' and 4 digits)")
        value = int(text)
        if not ALTITUDE_RANGE_M[0] <= value <= ALTITUDE_RANGE_M[1]:
            fail(f"{name} {value} m outside {ALTITUDE_RANGE_M} m")
        alts.append(value)
    return (
        hh * 3600 + mm * 60 + ss,
        -lat if line[14] == "S" else lat,
        -lon if line[23] == "W" else lon,
        validity,
        alts[0],
        alts[1],
    )


def _read_lines(path: Path) -> list[str]:
    try:
        data = path.read_bytes()
    except FileNotFoundError:
        raise TrackError(f"{path}: no such file") from None
    except OSError as exc:
        raise TrackError(f"{path}: cannot be read ({exc.strerror or exc})") from None
    if b"\x00" in data:
        raise TrackError(f"{path}: binary content, not a text IGC file")
    return data.decode("latin-1").splitlines()


def read_igc_fixes(path: str | Path) -> IgcFixes:
    """The validated, time-ordered fixes of an IGC file (see the module docstring)."""
    path = Path(path)
    lines = _read_lines(path)
    date = None
    counts = {"V": 0, "zero": 0, "reordered": 0, "dropped": 0, "duplicate": 0}
    first_line: dict[str, int] = {}
    fixes: list[tuple[float, float, float, int, int, int]] = []  # t, lat, lon, alts, line
    seen: set[float] = set()
    day, latest = 0, -math.inf
    for lineno, line in enumerate(lines, start=1):
        match = _DATE.match(line)
        if match and date is None:
            d, m, y = (int(g) for g in match.groups())
            try:
                date = dt.date(1900 + y if y >= 80 else 2000 + y, m, d)
            except ValueError:
                raise TrackError(f"{path}, line {lineno}: date {line[5:]!r} is not a valid DDMMYY date") from None
        if not line.startswith("B"):
            continue

        def fail(why: str, lineno: int = lineno, line: str = line) -> None:
            raise TrackError(f"{path}, line {lineno}: malformed B record ({why}): {line[:40]!r}")

        tod, lat, lon, validity, p_alt, g_alt = _parse_b(line.rstrip(), fail)

        def note(kind: str, lineno: int = lineno) -> None:
            counts[kind] += 1
            first_line.setdefault(kind, lineno)

        if validity == "V":
            note("V")
            continue
        if lat == 0.0 and lon == 0.0:
            note("zero")
            continue
        t = float(tod + 86400 * day)
        if t < latest:
            if latest % 86400 >= 86400 - ROLLOVER_WINDOW_S and tod < ROLLOVER_WINDOW_S:
                day += 1
                t += 86400.0
            elif latest - t <= MAX_REORDER_S:
                note("reordered")
            elif len(fixes) >= 2 and fixes[-1][0] == latest and t - fixes[-2][0] >= -MAX_REORDER_S:
                bad = fixes.pop()  # the previous fix jumped ahead alone: it is the bad one
                seen.discard(bad[0])
                note("dropped", bad[5])
                latest = max(f[0] for f in fixes[-int(MAX_REORDER_S) - 2 :])
            else:
                note("dropped")
                continue
        if t in seen:
            note("duplicate")
            continue
        seen.add(t)
        latest = max(latest, t)
        fixes.append((t, lat, lon, p_alt, g_alt, lineno))
    if len(fixes) < MIN_FIXES:
        raise TrackError(
            f"{path}: {len(fixes)} usable B records (fixes), fewer than {MIN_FIXES}: not a usable IGC track"
        )
    fixes.sort(key=lambda f: f[0])
    arr = np.asarray(fixes, dtype=float)
    use_gnss = bool(np.any(arr[:, 4] != 0.0))
    messages = {
        "V": "fixes flagged V (no 3-D GNSS fix) dropped",
        "zero": "fixes at latitude and longitude (0, 0) dropped",
        "reordered": f"out-of-order fixes (at most {MAX_REORDER_S:.0f} s back) put back in time order",
        "dropped": f"fixes more than {MAX_REORDER_S:.0f} s out of time order (not a midnight rollover) dropped",
        "duplicate": "fixes repeating an earlier time stamp dropped",
    }
    warnings = [f"{counts[k]} {text} (first at line {first_line[k]})" for k, text in messages.items() if counts[k]]
    if not use_gnss:
        warnings.append("no GNSS altitude in the file: pressure altitude used")
    return IgcFixes(
        arr[:, 0],
        arr[:, 1],
        arr[:, 2],
        arr[:, 4] if use_gnss else arr[:, 3],
        "gnss" if use_gnss else "pressure",
        date,
        tuple(warnings),
    )


# -- writing --------------------------------------------------------------------------------
def _coordinate(value_deg: float, degree_digits: int, hemispheres: str) -> str:
    thousandths = round(abs(value_deg) * 60000.0)  # thousandths of a minute, carried into degrees
    degrees, minutes = divmod(thousandths, 60000)
    return f"{degrees:0{degree_digits}d}{minutes:05d}{hemispheres[0] if value_deg >= 0 else hemispheres[1]}"


def _altitude(value_m: float, what: str) -> str:
    """A 5-character altitude; one outside what :func:`read_igc_fixes` accepts is refused
    (clamping it would write a file whose heights lie)."""
    v = round(float(value_m)) if math.isfinite(value_m) else value_m
    if not (math.isfinite(value_m) and ALTITUDE_RANGE_M[0] <= v <= ALTITUDE_RANGE_M[1]):
        raise TrackError(f"IGC {what} must be in [{ALTITUDE_RANGE_M[0]}, {ALTITUDE_RANGE_M[1]}] m, got {value_m}")
    return f"-{-v:04d}" if v < 0 else f"{v:05d}"


def wrap_longitude(lon_deg: float) -> float:
    """A longitude in [-180, 180): a flight east of 180 E is west of it (the antimeridian)."""
    return (float(lon_deg) + 180.0) % 360.0 - 180.0


def b_record(time_of_day_s: float, lat_deg: float, lon_deg: float, pressure_alt_m: float, gnss_alt_m: float) -> str:
    """One B record with validity A; time of day modulo 24 h, rounded to the second; the
    longitude wrapped across the antimeridian; a latitude beyond a pole or an altitude
    outside the reader's range is a TrackError."""
    if not (math.isfinite(lat_deg) and -90.0 <= lat_deg <= 90.0) or not math.isfinite(lon_deg):
        raise TrackError(f"IGC latitude must be in [-90, 90] deg and longitude finite, got {lat_deg}, {lon_deg}")
    t = round(float(time_of_day_s)) % 86400
    lon = wrap_longitude(lon_deg)
    if round(abs(lon) * 60000.0) > 180 * 60000:  # rounds to beyond 180 W: it is 180 E
        lon = 180.0
    return (
        f"B{t // 3600:02d}{t % 3600 // 60:02d}{t % 60:02d}{_coordinate(lat_deg, 2, 'NS')}"
        f"{_coordinate(lon, 3, 'EW')}A{_altitude(pressure_alt_m, 'pressure altitude')}"
        f"{_altitude(gnss_alt_m, 'GNSS altitude')}"
    )


def igc_text(
    start: dt.datetime,
    time_s: np.ndarray,
    lat_deg: np.ndarray,
    lon_deg: np.ndarray,
    gnss_alt_m: np.ndarray,
    pressure_alt_m: np.ndarray | None = None,
    glider: str = "",
    pilot: str = "",
    flight_recorder: str = "thermalsoar replay",
) -> str:
    """An IGC file: A and H records, then one B record per fix (``time_s`` from ``start``,
    whole seconds, UTC). Without a pressure altitude the GNSS one stands in for it."""
    start = start.astimezone(dt.timezone.utc) if start.tzinfo else start.replace(tzinfo=dt.timezone.utc)
    pressure = gnss_alt_m if pressure_alt_m is None else pressure_alt_m
    lines = [
        "AXXXTSR thermalsoar",
        f"HFDTEDATE:{start:%d%m%y},01",
        f"HFPLTPILOTINCHARGE:{pilot}",
        f"HFGTYGLIDERTYPE:{glider}",
        "HFGIDGLIDERID:",
        "HFDTMGPSDATUM:WGS84",
        "HFRFWFIRMWAREVERSION:thermalsoar",
        f"HFFTYFRTYPE:{flight_recorder}",
        "HFALGALTGPS:GEO",
        "HFALPALTPRESSURE:ISA",
    ]
    midnight = start.replace(hour=0, minute=0, second=0, microsecond=0)
    offset_s = (start - midnight).total_seconds()
    for t, la, lo, p, g in zip(time_s, lat_deg, lon_deg, pressure, gnss_alt_m):
        lines.append(b_record(offset_s + float(t), float(la), float(lo), float(p), float(g)))
    return "\n".join(lines) + "\n"

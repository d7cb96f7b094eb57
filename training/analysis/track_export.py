"""What ``thermalsoar track`` hands a movement ecologist: a table, a map file and an overview.

* :func:`thermal_table`: one row per thermal, in the units and frames a field study
  uses: its start as UTC clock time (and date, where the file has one), where it was
  (latitude and longitude of the segment's mean position), entry and exit height, the
  height gained, the climb rate, the radius and bank, and the wind drifted in it as a
  speed and the direction it blows *from* (degrees clockwise from true north, as
  weather reports give it). The columns of :meth:`~thermalsoar.training.analysis.tracks.Thermal.summary`
  stay, so older readers of the CSV keep working.
* :func:`geojson`: the track as a LineString (longitude, latitude, altitude: GeoJSON's
  order) and every thermal as a Point carrying its row, for QGIS, geojson.io or movebank.
* :func:`overview_figure`: the whole flight from above, coloured by climb, with the
  thermals numbered, and its height against time with the thermals shaded.
"""

from __future__ import annotations

import datetime as dt
import json
import math
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.units import ne_to_latlon


def wind_from_deg(wind_north_mps: float, wind_east_mps: float) -> float:
    """The direction a wind blows from, degrees clockwise from north in [0, 360) (NaN in calm):
    a drift towards +north (the env's wind) is a wind from 180."""
    if wind_north_mps == 0.0 and wind_east_mps == 0.0:
        return math.nan
    return math.degrees(math.atan2(-wind_east_mps, -wind_north_mps)) % 360.0


def utc_text(start_utc_s: float, date: dt.date | None, t_s: float) -> str:
    """ISO 8601 UTC time of track time ``t_s`` (date included when the file gives one;
    '' when the track has no clock)."""
    if not math.isfinite(start_utc_s):
        return ""
    seconds = round(start_utc_s + t_s)
    if date is not None:
        stamp = dt.datetime.combine(date, dt.time(), tzinfo=dt.timezone.utc) + dt.timedelta(seconds=seconds)
        return stamp.strftime("%Y-%m-%dT%H:%M:%SZ")
    s = seconds % 86400
    return f"{s // 3600:02d}:{s % 3600 // 60:02d}:{s % 60:02d}Z"


def thermal_table(
    track: Any, thermals: list, origin_deg: tuple[float, float], date: dt.date | None = None
) -> list[dict[str, Any]]:
    """One row per thermal (see the module docstring); ``origin_deg`` is the (lat, lon)
    of the track's local origin, its first fix."""
    rows = []
    for k, th in enumerate(thermals, start=1):
        inside = (track.time_s >= th.start_s - 1e-9) & (track.time_s <= th.end_s + 1e-9)
        lat, lon = ne_to_latlon(
            float(np.mean(track.north_m[inside])), float(np.mean(track.east_m[inside])), *origin_deg
        )
        entry, exit_ = float(track.height_m[inside][0]), float(track.height_m[inside][-1])
        rows.append(
            {
                "thermal": k,
                "start_utc": utc_text(track.start_utc_s, date, th.start_s),
                "lat_deg": round(lat, 6),
                "lon_deg": round(lon, 6),
                "entry_height_m": entry,
                "exit_height_m": exit_,
                "gain_m": exit_ - entry,
                **th.summary(),
                "wind_from_deg": wind_from_deg(th.wind_north_mps, th.wind_east_mps),
            }
        )
    return rows


def geojson(
    track: Any, rows: list[dict[str, Any]], origin_deg: tuple[float, float], date: dt.date | None = None
) -> dict[str, Any]:
    """A FeatureCollection: the track (LineString, with the UTC time of its first fix) and
    one Point per thermal row (at its mean position and entry height)."""
    coordinates = []
    for n, e, h in zip(track.north_m, track.east_m, track.height_m):
        lat, lon = ne_to_latlon(float(n), float(e), *origin_deg)
        coordinates.append([round(lon, 6), round(lat, 6), round(float(h), 1)])

    def clean(value: Any) -> Any:  # GeoJSON is JSON: no NaN
        return None if isinstance(value, float) and not math.isfinite(value) else value

    start = utc_text(track.start_utc_s, date, 0.0)
    features = [
        {
            "type": "Feature",
            "geometry": {"type": "LineString", "coordinates": coordinates},
            "properties": {"name": track.name, "kind": "track", "start_utc": start},
        }
    ]
    for row in rows:
        features.append(
            {
                "type": "Feature",
                "geometry": {"type": "Point", "coordinates": [row["lon_deg"], row["lat_deg"], row["entry_height_m"]]},
                "properties": {"kind": "thermal", **{k: clean(v) for k, v in row.items()}},
            }
        )
    return {"type": "FeatureCollection", "features": features}


def write_geojson(
    path: Path, track: Any, rows: list[dict[str, Any]], origin_deg: tuple[float, float], date: dt.date | None = None
) -> Path:
    path.write_text(json.dumps(geojson(track, rows, origin_deg, date), allow_nan=False), encoding="utf-8")
    return path


def overview_figure(track: Any, thermals: list, path: Path, title: str) -> Path:
    """The whole flight: plan view coloured by climb with numbered thermals, and height
    against time with the thermals shaded."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    climb = np.gradient(track.height_m, track.time_s)
    fig, (plan, side) = plt.subplots(1, 2, figsize=(14, 5), dpi=80, gridspec_kw={"width_ratios": [1, 1.6]})
    sc = plan.scatter(track.east_m / 1000, track.north_m / 1000, c=climb, cmap="coolwarm", s=2, vmin=-3, vmax=3)
    plan.set_aspect("equal", adjustable="datalim")
    plan.set(xlabel="east (km)", ylabel="north (km)", title="from above")
    fig.colorbar(sc, ax=plan, label="climb (m/s)", shrink=0.8)
    minutes = track.time_s / 60
    side.plot(minutes, track.height_m, color="0.3", lw=0.8)
    for k, th in enumerate(thermals, start=1):
        inside = (track.time_s >= th.start_s) & (track.time_s <= th.end_s)
        centre_km = (float(np.mean(track.east_m[inside])) / 1000, float(np.mean(track.north_m[inside])) / 1000)
        plan.annotate(str(k), centre_km, fontsize=8, weight="bold")
        side.axvspan(th.start_s / 60, th.end_s / 60, color="tab:orange", alpha=0.25, lw=0)
        side.annotate(str(k), (th.start_s / 60, float(np.max(track.height_m[inside]))), fontsize=8)
    side.set(xlabel="time from the first fix (min)", ylabel="height (m)", title=f"{len(thermals)} thermals (shaded)")
    side.grid(True, alpha=0.3)
    fig.suptitle(title)
    fig.tight_layout()
    fig.savefig(path)
    plt.close(fig)
    return path

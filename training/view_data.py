"""What the flight viewer draws: one :class:`ViewSource` per flight, from any source.

The viewer (``thermalsoar view``, :mod:`thermalsoar.training.view_page`) puts env
episodes, SITL and bridge logs, trajectory files and IGC tracks on one page. They share
nothing but a path through time, so each is turned into the same record here: time,
north, east and height (m, the source's own local frame, height up), the time series
the page plots where the source has them (climb, bank and AoA flown and commanded,
distance to the core, updraft), what is known of the thermal (its centre at the
glider's height, the lean of its core line, its core updraft and radius there; or, in a
field, every living thermal every few seconds), the wind and any thermals found in it.

Only the page's JSON is written here (:func:`source_json`): numbers rounded to what
can be seen (centimetres, milliseconds, 1e-4 rad), NaN as null, long flights thinned
to at most ``max_points`` samples (:func:`decimate`), so a page stays small and fast.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.errors import ConfigError, TrackError

#: the time series a source may carry (angles in rad, as the env records them)
SERIES = ("climb_mps", "bank_rad", "bank_cmd_rad", "alpha_rad", "alpha_cmd_rad", "distance_m", "updraft_mps")
#: per-sample thermal figures at the glider's height (single thermal)
CORE_KEYS = ("centre_north_m", "centre_east_m", "core_updraft_mps", "radius_m")
#: columns of a field's rows: time, thermal id, centre north/east at the glider's height,
#: core updraft there, that height and the core line's lean (m per m)
FIELD_COLUMNS = ("time_s", "id", "north_m", "east_m", "core_updraft_mps", "height_m", "lean_m_per_m")
#: decimals kept in the page: by the unit at the end of a name
DECIMALS = {"_s": 3, "_m": 2, "_mps": 3, "_rad": 4, "_per_m": 4}
#: the most samples of one source on a page (a 30-minute flight at 1 Hz keeps every one)
MAX_POINTS = 4000
MAX_POINTS_RANGE = (100, 100_000)


@dataclass
class ViewSource:
    """One flight as the viewer draws it (arrays of one length, in the source's local frame)."""

    label: str
    kind: str  # "episode", "igc", "sitl", "bridge", "trajectory", "compare"
    time_s: np.ndarray
    north_m: np.ndarray
    east_m: np.ndarray
    height_m: np.ndarray
    series: dict[str, np.ndarray] = field(default_factory=dict)
    core: dict[str, np.ndarray] | None = None  # CORE_KEYS, per sample
    lean_m_per_m: float = 0.0
    field_rows: np.ndarray | None = None  # (k, 7): FIELD_COLUMNS
    wind_ne_mps: tuple[float, float] | None = None
    thermals: list[dict[str, float]] = field(default_factory=list)  # start_s, end_s, climb_mps, gain_m ...
    start_utc_s: float | None = None
    samples_in_source: int = 0

    def __post_init__(self) -> None:
        arrays = {k: np.asarray(getattr(self, k), dtype=float) for k in ("time_s", "north_m", "east_m", "height_m")}
        n = len(arrays["time_s"])
        if n < 2:
            raise TrackError(f"{self.label}: {n} samples, a flight to view needs at least 2")
        for key, value in arrays.items():
            if len(value) != n:
                raise TrackError(f"{self.label}: {key} has {len(value)} samples, time_s has {n}")
            if not np.all(np.isfinite(value)):
                raise TrackError(f"{self.label}: {key} has non-finite values")
            setattr(self, key, value)
        if np.any(np.diff(self.time_s) <= 0.0):
            raise TrackError(f"{self.label}: time_s must increase")
        self.series = {k: _checked(self.label, k, v, n) for k, v in self.series.items() if v is not None}
        if "climb_mps" not in self.series:  # every page plots it: from the heights when the source has none
            self.series["climb_mps"] = np.gradient(self.height_m, self.time_s)
        if self.core is not None:
            self.core = {k: _checked(self.label, k, self.core[k], n) for k in CORE_KEYS}
        if self.field_rows is not None:
            self.field_rows = np.asarray(self.field_rows, dtype=float).reshape(-1, len(FIELD_COLUMNS))
        self.samples_in_source = self.samples_in_source or n


def _checked(label: str, key: str, value: Any, n: int) -> np.ndarray:
    array = np.asarray(value, dtype=float)
    if array.shape != (n,):
        raise TrackError(f"{label}: {key} has {array.size} samples, time_s has {n}")
    return array


class EpisodeRecorder:
    """An observer for :func:`~thermalsoar.training.episodes.run_episode` keeping what the
    env's trajectory lacks: the held commands and the updraft at the glider, one value per
    trajectory sample (the reset's and every step's but a diverged one, which records none)."""

    def __init__(self) -> None:
        self.bank_cmd_rad: list[float] = []
        self.alpha_cmd_rad: list[float] = []
        self.updraft_mps: list[float] = []

    def __call__(self, obs: np.ndarray, info: Mapping[str, Any]) -> None:
        if info.get("termination") == "diverged":
            return
        self.bank_cmd_rad.append(float(info["commands_rad"][0]))
        self.alpha_cmd_rad.append(float(info["commands_rad"][1]))
        self.updraft_mps.append(-float(info["wind_ned_mps"][2]))

    def series(self) -> dict[str, list[float]]:
        return {"bank_cmd_rad": self.bank_cmd_rad, "alpha_cmd_rad": self.alpha_cmd_rad, "updraft_mps": self.updraft_mps}


def profile_atmosphere(config: Any, wind_mps: float) -> Any:
    """The single thermal of an env config as an Atmosphere, for its lean and its profile
    (core updraft and radius against height) only: the centres come from the trajectory."""
    # lazy: loads numba, which importing this module does not need
    from thermalsoar.envs.atmosphere import Atmosphere

    return Atmosphere(dataclasses.replace(config.thermal(), field=None), float(wind_mps))


def from_trajectory(
    trajectory: Mapping[str, Sequence[Any]],
    label: str,
    *,
    atmosphere: Any = None,
    config: Any = None,
    wind_mps: float | None = None,
    extra: Mapping[str, Sequence[float]] | None = None,
    kind: str = "episode",
) -> ViewSource:
    """A source from an env ``trajectory`` dict (or a SITL log's columns).

    ``atmosphere`` (the env's, still holding the episode) or ``config`` and ``wind_mps``
    give the thermal's lean and profile; ``extra`` adds series (an :class:`EpisodeRecorder`'s).
    """
    missing = [k for k in ("time_s", "north_m", "east_m", "height_m") if k not in trajectory]
    if missing:
        raise TrackError(f"{label}: no column(s) {missing}; a flight needs time_s, north_m, east_m, height_m")
    columns = {**trajectory, **(extra or {})}
    t, n, e, h = (np.asarray(columns[k], dtype=float) for k in ("time_s", "north_m", "east_m", "height_m"))
    series = {k: np.asarray(columns[k], dtype=float) for k in SERIES if k in columns and len(columns[k]) == len(t)}
    if atmosphere is None and config is not None:
        atmosphere = profile_atmosphere(config, wind_mps if wind_mps is not None else 0.0)
    wind = atmosphere.mean_wind_mps if atmosphere is not None else wind_mps
    core, lean, field_rows = None, 0.0, None
    rows = columns.get("field")
    if rows is not None and len(rows):
        field_rows = _field_rows(np.asarray(rows, dtype=float).reshape(-1, 5), t, h, atmosphere)
    elif "centre_north_m" in columns and "centre_east_m" in columns:
        core = {
            "centre_north_m": columns["centre_north_m"],
            "centre_east_m": columns["centre_east_m"],
            "core_updraft_mps": np.full(len(t), math.nan),
            "radius_m": np.full(len(t), math.nan),
        }
        if atmosphere is not None and atmosphere.field is None:
            lean = float(atmosphere.lean)
            core["core_updraft_mps"] = atmosphere.core_updraft_mps(h)
            core["radius_m"] = atmosphere.thermal_radius_m(h)
    return ViewSource(
        label,
        kind,
        t,
        n,
        e,
        h,
        series,
        core=core,
        lean_m_per_m=lean,
        field_rows=field_rows,
        wind_ne_mps=None if wind is None else (float(wind), 0.0),
    )


def _field_rows(rows: np.ndarray, t: np.ndarray, h: np.ndarray, atmosphere: Any) -> np.ndarray:
    """The env's field rows (time, id, north, east, core updraft), with the glider's height
    at each row's time and each thermal's lean (the live field's, else the config's)."""
    lean = np.zeros(len(rows))
    if atmosphere is not None:
        lean[:] = atmosphere.config.lean_m_per_m
        if atmosphere.field is not None:
            # lazy: loads numba, which importing this module does not need
            from thermalsoar.envs.thermal_field import LEAN

            table, ids = atmosphere.field_rows(0.0, float(t[-1]))
            by_id = dict(zip(ids.tolist(), table[:, LEAN].tolist()))
            lean = np.array([by_id.get(int(i), lean[0]) for i in rows[:, 1]])
    height = np.interp(rows[:, 0], t, h)
    return np.column_stack([rows, height, lean])


def check_max_points(max_points: int) -> int:
    """``max_points`` if it is an allowed sample count, else a ConfigError naming the option."""
    if (
        isinstance(max_points, bool)
        or not isinstance(max_points, int)
        or not (MAX_POINTS_RANGE[0] <= max_points <= MAX_POINTS_RANGE[1])
    ):
        raise ConfigError(
            f"--max-points must be an integer in [{MAX_POINTS_RANGE[0]}, {MAX_POINTS_RANGE[1]}], got {max_points!r}"
        )
    return max_points


def decimate(source: ViewSource, max_points: int = MAX_POINTS) -> ViewSource:
    """Every k-th sample (and the last), with k the smallest stride that keeps at most
    ``max_points``: what a screen cannot show, at a step the eye does not see (a 30-minute
    flight at 1 Hz is kept whole; a 50 Hz log becomes about 2 Hz)."""
    check_max_points(max_points)
    n = len(source.time_s)
    if n <= max_points:
        return source
    stride = math.ceil((n - 1) / (max_points - 1))
    keep = np.unique(np.r_[np.arange(0, n, stride), n - 1])
    pick = {f.name: getattr(source, f.name) for f in dataclasses.fields(ViewSource)}
    for key in ("time_s", "north_m", "east_m", "height_m"):
        pick[key] = getattr(source, key)[keep]
    pick["series"] = {k: v[keep] for k, v in source.series.items()}
    pick["core"] = None if source.core is None else {k: v[keep] for k, v in source.core.items()}
    pick["samples_in_source"] = source.samples_in_source
    return ViewSource(**pick)


def rounded(name: str, values: Any) -> Any:
    """Values as the page stores them: rounded by the unit their name ends in, NaN as None."""
    decimals = next(
        (d for suffix, d in sorted(DECIMALS.items(), key=lambda kv: -len(kv[0])) if name.endswith(suffix)), 4
    )
    array = np.round(np.asarray(values, dtype=float), decimals)
    if not array.ndim:
        return float(array) if math.isfinite(float(array)) else None
    return [x if math.isfinite(x) else None for x in array.tolist()]


def source_json(source: ViewSource) -> dict[str, Any]:
    """The page's record of one source (see the module docstring)."""
    out: dict[str, Any] = {"label": source.label, "kind": source.kind, "samples_in_source": source.samples_in_source}
    for key in ("time_s", "north_m", "east_m", "height_m"):
        out[key] = rounded(key, getattr(source, key))
    out["series"] = {k: rounded(k, v) for k, v in source.series.items()}
    out["core"] = None if source.core is None else {k: rounded(k, v) for k, v in source.core.items()}
    out["lean_m_per_m"] = rounded("lean_m_per_m", source.lean_m_per_m)
    out["field"] = (
        None
        if source.field_rows is None
        else {name: rounded(name, source.field_rows[:, j]) for j, name in enumerate(FIELD_COLUMNS)}
    )
    out["wind_ne_mps"] = None if source.wind_ne_mps is None else [rounded("_mps", w) for w in source.wind_ne_mps]
    out["thermals"] = [{k: rounded(k, v) for k, v in th.items()} for th in source.thermals]
    out["start_utc_s"] = source.start_utc_s
    return out


def agent_label(spec: str) -> str:
    """A short name for a policy: a controller's name, a model's folder name."""
    path = Path(spec)
    return spec if path.suffix.lower() not in (".zip", ".onnx") else (path.parent.name or path.stem)


def recorded_source(
    trajectory: Mapping[str, Sequence[Any]], label: str, env_options: Mapping[str, Any], wind_mps: float
) -> ViewSource:
    """An episode a command has flown and kept (its trajectory dict), drawn with the
    thermal profile of the env options it was flown with."""
    from thermalsoar.envs.config import EnvConfig  # lazy: envs.config loads numba, which --help does not need

    config = EnvConfig().replace(**dict(env_options))
    return from_trajectory(trajectory, label, config=config, wind_mps=wind_mps)

"""A flight read from a file or an env's trajectory dict: local north/east/height metres
with attitude where the source has it (:class:`Flight`), for ``thermalsoar replay`` and
the viewer. Sources, told apart by their columns: an env trajectory saved by
:func:`save_trajectory` (.npz or .csv), a SITL run log, a bridge decision log (positions
dead-reckoned, :func:`read_flight`)."""

from __future__ import annotations

import csv
import math
import zipfile
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.envs.errors import ConfigError, TrackError

_POSITION = ("time_s", "north_m", "east_m", "height_m")


@dataclass(frozen=True)
class Flight:
    """A flight in local north/east/height metres, with attitude where the source has it."""

    time_s: np.ndarray
    north_m: np.ndarray
    east_m: np.ndarray
    height_m: np.ndarray
    roll_rad: np.ndarray | None = None  # the bank where the source has no Euler roll
    pitch_rad: np.ndarray | None = None
    yaw_rad: np.ndarray | None = None  # the heading where the source has no Euler yaw
    alpha_rad: np.ndarray | None = None
    airspeed_mps: np.ndarray | None = None
    climb_mps: np.ndarray | None = None
    #: the mean horizontal wind u along +north, m/s, where known
    wind_mps: float | None = None
    #: the thermals along the flight, rows of replay_output.THERMAL_COLUMNS (time, id,
    #: core north and east at ``height_m``, that height, the core's updraft there, radius)
    thermals: np.ndarray | None = None
    name: str = "flight"
    source: str = "env"

    def __post_init__(self) -> None:
        n = len(self.time_s)
        if n < 2:
            raise TrackError(f"{self.name}: {n} samples, a flight needs at least 2")
        for key in (
            "north_m",
            "east_m",
            "height_m",
            "roll_rad",
            "pitch_rad",
            "yaw_rad",
            "alpha_rad",
            "airspeed_mps",
            "climb_mps",
        ):
            value = getattr(self, key)
            if value is None:
                continue
            if len(value) != n:
                raise TrackError(f"{self.name}: {key} has {len(value)} samples, time_s has {n}")
            if key in _POSITION and not np.all(np.isfinite(value)):
                raise TrackError(f"{self.name}: {key} has non-finite values")
        if np.any(np.diff(self.time_s) <= 0.0):
            raise TrackError(f"{self.name}: time_s must increase")


def _floats(data: Mapping[str, Any], key: str, name: str) -> np.ndarray:
    """Column ``key`` as floats; a cell that is no number is a TrackError naming the
    column and its row (row 1 is the first below a CSV's header)."""
    values = data[key]
    try:
        return np.asarray(values, dtype=float).reshape(-1)
    except (TypeError, ValueError):
        pass
    for row, cell in enumerate(values, start=1):
        try:
            float(cell)
        except (TypeError, ValueError):
            raise TrackError(
                f"{name}: column {key!r} has a cell that is not a number in row {row}: {str(cell)[:40]!r}"
            ) from None
    raise TrackError(f"{name}: column {key!r} is not a column of numbers")


def _column(data: Mapping[str, Any], *keys: str, name: str = "flight") -> np.ndarray | None:
    """The first of ``keys`` that ``data`` has, as floats."""
    for key in keys:
        if key in data:
            return _floats(data, key, name)
    return None


def flight_from_trajectory(
    trajectory: Mapping[str, Sequence[float]], name: str = "episode", source: str = "env"
) -> Flight:
    """A Flight from an env ``trajectory`` dict (or a SITL log's columns): the Euler
    attitude (roll_rad, euler_pitch_rad, yaw_rad) where logged, else bank, pitch, heading."""
    missing = [k for k in _POSITION if k not in trajectory]
    if missing:
        raise TrackError(f"{name}: no column(s) {missing}; a trajectory needs {list(_POSITION)}")
    return Flight(
        *(_floats(trajectory, k, name) for k in _POSITION),
        roll_rad=_column(trajectory, "roll_rad", "bank_rad", name=name),
        pitch_rad=_column(trajectory, "euler_pitch_rad", "pitch_rad", name=name),
        yaw_rad=_column(trajectory, "yaw_rad", "heading_rad", name=name),
        alpha_rad=_column(trajectory, "alpha_rad", name=name),
        airspeed_mps=_column(trajectory, "airspeed_mps", name=name),
        climb_mps=_column(trajectory, "climb_mps", name=name),
        name=name,
        source=source,
    )


def save_trajectory(trajectory: Mapping[str, Sequence[float]], path: str | Path) -> Path:
    """An env's trajectory dict as .npz (arrays) or .csv (one row per step), for replay."""
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    columns = {k: np.asarray(v, dtype=float) for k, v in trajectory.items()}
    if path.suffix == ".npz":
        np.savez(path, **columns)
    elif path.suffix == ".csv":
        with open(path, "w", newline="") as fh:
            writer = csv.writer(fh)
            writer.writerow(list(columns))
            writer.writerows(zip(*(map(repr, map(float, c)) for c in columns.values())))
    else:
        raise ConfigError(f"trajectory file must end in .npz or .csv, got {str(path)!r}")
    return path


def _read_csv(path: Path) -> dict[str, np.ndarray | list[str]]:
    with open(path, newline="") as fh:
        reader = csv.reader(fh)
        header = next(reader, None)
        if not header:
            raise TrackError(f"{path}: empty CSV, no header row")
        rows = list(reader)
    columns: dict[str, Any] = {}
    for k, name in enumerate(header):
        values = [row[k] if k < len(row) else "" for row in rows]
        try:
            columns[name] = np.array([float(v) if v != "" else math.nan for v in values])
        except ValueError:
            columns[name] = values  # a text column (mode, kind, reason)
    return columns


def _dead_reckoned(columns: Mapping[str, Any], path: Path, velocity: str) -> Flight:
    """A bridge decision log's flight: positions integrated from the logged velocity."""
    need = (
        "vehicle_time_s",
        "airspeed_mps",
        "heading_rad",
        "climb_mps",
        "height_m",
        "wind_north_mps",
        "wind_east_mps",
        "gamma_rad",
        "bank_rad",
        "alpha_rad",
    )
    missing = [k for k in need if k not in columns]
    if missing:
        raise TrackError(f"{path}: bridge log without column(s) {missing}")
    rows = np.array([kind == "decision" for kind in columns["kind"]])
    data = {k: _floats(columns, k, str(path))[rows] for k in need}
    rows = np.all([np.isfinite(v) for v in data.values()], axis=0)
    data = {k: v[rows] for k, v in data.items()}
    if velocity == "air":  # airspeed along the yaw, plus the wind
        horizontal = data["airspeed_mps"] * np.cos(data["gamma_rad"])
        vn = horizontal * np.cos(data["heading_rad"]) + data["wind_north_mps"]
        ve = horizontal * np.sin(data["heading_rad"]) + data["wind_east_mps"]
    elif velocity == "ground":  # 3-D ground speed along the course over the ground
        horizontal = np.sqrt(np.maximum(data["airspeed_mps"] ** 2 - data["climb_mps"] ** 2, 0.0))
        vn, ve = horizontal * np.cos(data["heading_rad"]), horizontal * np.sin(data["heading_rad"])
    else:
        raise ConfigError(f"bridge velocity must be 'air' or 'ground', got {velocity!r}")
    t = data["vehicle_time_s"]
    step = np.diff(t)
    north = np.r_[0.0, np.cumsum(0.5 * (vn[1:] + vn[:-1]) * step)]
    east = np.r_[0.0, np.cumsum(0.5 * (ve[1:] + ve[:-1]) * step)]
    return Flight(
        t,
        north,
        east,
        data["height_m"],
        roll_rad=data["bank_rad"],
        pitch_rad=data["gamma_rad"] + data["alpha_rad"],
        yaw_rad=data["heading_rad"] if velocity == "air" else None,
        alpha_rad=data["alpha_rad"],
        airspeed_mps=data["airspeed_mps"] if velocity == "air" else None,
        name=path.stem,
        source="bridge",
    )


def read_flight(path: str | Path, bridge_velocity: str = "air") -> Flight:
    """A Flight from a trajectory (.npz/.csv), a SITL log or a bridge decision log."""
    path = Path(path)
    if not path.is_file():
        raise TrackError(f"{path}: no such file")
    try:
        if path.suffix == ".npz":
            with np.load(path, allow_pickle=False) as data:
                columns = {k: data[k] for k in data.files}
        else:
            columns = _read_csv(path)
    except (OSError, ValueError, UnicodeDecodeError, EOFError, KeyError, zipfile.BadZipFile) as exc:
        if isinstance(exc, TrackError):
            raise
        why = " ".join(str(exc).split())[:120] or type(exc).__name__
        raise TrackError(f"{path}: cannot be read as a trajectory or log (damaged or not one: {why})") from None
    if "kind" in columns and "vehicle_time_s" in columns:
        return _dead_reckoned(columns, path, bridge_velocity)
    try:
        return flight_from_trajectory(columns, path.stem, source="sitl" if "mode" in columns else "env")
    except TrackError as exc:  # named after the file, not the flight
        text = str(exc).removeprefix(f"{path.stem}: ")
        raise TrackError(f"{path}: {text}") from None

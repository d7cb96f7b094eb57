"""Episode starts, drawn for many envs at once: the one place an episode's start is decided.

The single env (:class:`~thermalsoar.envs.soaring_env.ThermalSoaringEnv`) is a batch of
one here and the batched env (:class:`~thermalsoar.envs.vec_env.BatchedSoaringTask`) resets
all its ended envs in one call, so env i of a batch starts exactly as the single env
seeded alike: each env draws from its own generator, in the same order (the wind, a
field's seed inside :class:`Atmosphere`, the place around the centre, the heading).
An env's uniforms come from ``rng.random`` calls, which give the numbers that successive
``rng.uniform(low, high)`` calls would (both are ``low + (high - low) * next_double``)
at a fraction of the cost, and the starts come back as arrays, with no per-episode
objects but the atmosphere.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.plant import InitialCondition
from thermalsoar.envs.validation import check_number

#: largest |u| a reset accepts, m/s: these gliders fly at 10-20 m/s, so a stronger wind
#: blows them out of any thermal (training draws from ``wind_range_mps``, at most 20)
MAX_WIND_MPS = 15.0
#: the keys of the ``start`` reset option (relative to the thermal frame's origin)
START_KEYS = ("north_m", "east_m", "height_m", "airspeed_mps", "flight_path_rad", "heading_rad")
#: (low, high, low end open) of each start key, as InitialCondition holds them
_START_BOUNDS = {
    "north_m": (-1e7, 1e7, False),
    "east_m": (-1e7, 1e7, False),
    "height_m": (0.0, 1e5, True),
    "airspeed_mps": (1.0, 60.0, False),
    "flight_path_rad": (-1e7, 1e7, False),
    "heading_rad": (-1e7, 1e7, False),
}


@dataclass(frozen=True)
class Starts:
    """The starts of k episodes: one array of shape (k,) per initial-condition field and
    each episode's atmosphere (in the "paper" formulation speed, flight path and heading
    are of the ground velocity)."""

    north_m: np.ndarray
    east_m: np.ndarray
    height_m: np.ndarray
    airspeed_mps: np.ndarray
    flight_path_rad: np.ndarray
    heading_rad: np.ndarray
    bank_rad: np.ndarray
    alpha_rad: np.ndarray
    atmospheres: list[Atmosphere]

    def __len__(self) -> int:
        return len(self.atmospheres)

    def initial(self, j: int) -> InitialCondition:
        """Episode j's start as the plant interface takes it."""
        return InitialCondition(
            north_m=float(self.north_m[j]),
            east_m=float(self.east_m[j]),
            height_m=float(self.height_m[j]),
            airspeed_mps=float(self.airspeed_mps[j]),
            flight_path_rad=float(self.flight_path_rad[j]),
            heading_rad=float(self.heading_rad[j]),
            bank_rad=float(self.bank_rad[j]),
            alpha_rad=float(self.alpha_rad[j]),
        )


def _checked_options(options: Mapping[str, Any] | None) -> tuple[float | None, dict[str, float]]:
    """(fixed wind or None, start overrides) of one env's reset options; ConfigError names
    the bad option and what is allowed."""
    options = dict(options or {})
    wind = options.pop("wind_mps", None)
    if wind is not None:
        if isinstance(wind, bool) or not isinstance(wind, (int, float, np.number)) or not math.isfinite(wind):
            raise ConfigError(f"reset option 'wind_mps' must be a finite number (m/s), got {wind!r}")
        if abs(wind) > MAX_WIND_MPS:  # type: ignore[operator]  # abs() of int | float | np.number joins to object
            raise ConfigError(
                f"reset option 'wind_mps' must be in [-{MAX_WIND_MPS:g}, {MAX_WIND_MPS:g}] m/s "
                f"(stronger winds blow these gliders out of any thermal), got {wind!r}"
            )
        wind = float(wind)
    start = options.pop("start", None)
    if options:
        raise ConfigError(f"unknown reset option(s) {sorted(options)}; known: ['start', 'wind_mps']")
    if start is None:
        return wind, {}
    if not isinstance(start, Mapping):
        raise ConfigError(f"reset option 'start' must be a mapping with keys from {list(START_KEYS)}, got {start!r}")
    bad = sorted(set(start) - set(START_KEYS))
    if bad:
        raise ConfigError(f"unknown start key(s) {bad}; known: {list(START_KEYS)}")
    return wind, dict(start)


def sample_starts(
    cfg: EnvConfig,
    rngs: Sequence[np.random.Generator],
    wind_ranges_mps: Sequence[tuple[float, float]],
    start_distances_m: Sequence[tuple[float, float]],
    options: Sequence[Mapping[str, Any] | None] | None = None,
) -> Starts:
    """The starts of ``len(rngs)`` episodes, episode j drawn from ``rngs[j]`` with its own
    wind range, start-distance range and reset options (see the env's "Reset options")."""
    k = len(rngs)
    thermal = cfg.thermal()
    ring = cfg.start_shape == "ring"
    low_deg, high_deg = cfg.start_heading_deg
    rows = np.empty((k, 6))
    atmospheres: list[Atmosphere] = []
    for j, rng in enumerate(rngs):
        wind, start = _checked_options(options[j] if options is not None else None)
        if wind is None:
            low, high = wind_ranges_mps[j]
            wind = low + (high - low) * float(rng.random())
        atmosphere = Atmosphere(thermal, wind, rng=rng)  # a field draws its seed here
        atmospheres.append(atmosphere)
        cn, ce = atmosphere.centre_ne_m(cfg.start_height_m, 0.0)  # a gusty drift draws its first gust here
        u0, u1, u2 = rng.random(3).tolist()  # the place around the centre, then the heading
        near, far = start_distances_m[j]
        if ring:
            dist, bearing = near + (far - near) * u0, 2.0 * math.pi * u1
            dn, de = dist * math.cos(bearing), dist * math.sin(bearing)
        else:
            dn, de = -far + 2.0 * far * u0, -far + 2.0 * far * u1
        row = [
            cn + dn,
            ce + de,
            cfg.start_height_m,
            cfg.start_airspeed_mps,
            math.radians(cfg.start_flight_path_deg),
            math.radians(low_deg + (high_deg - low_deg) * u2),
        ]
        for key, value in start.items():
            bounds = _START_BOUNDS[key]
            row[START_KEYS.index(key)] = check_number(
                f"reset option start[{key!r}]", value, *bounds[:2], low_open=bounds[2]
            )
        rows[j] = row
    north, east, height, airspeed, flight_path, heading = rows.T  # the six columns of START_KEYS
    return Starts(
        north,
        east,
        height,
        airspeed,
        flight_path,
        heading,
        bank_rad=np.zeros(k),
        alpha_rad=np.full(k, math.radians(cfg.start_alpha_deg)),
        atmospheres=atmospheres,
    )


def sample_start(
    cfg: EnvConfig,
    rng: np.random.Generator,
    wind_range_mps: tuple[float, float],
    start_distance_m: tuple[float, float],
    options: Mapping[str, Any] | None = None,
) -> tuple[Atmosphere, InitialCondition]:
    """One episode's atmosphere and initial condition (:func:`sample_starts` for one)."""
    starts = sample_starts(cfg, [rng], [wind_range_mps], [start_distance_m], [options])
    return starts.atmospheres[0], starts.initial(0)

"""The agent's observation: sensor sample -> scaled vector with memory.

One builder serves the simulated env and the MAVLink bridge, so a policy sees exactly
the same numbers in both. A :class:`SensorSample` holds what an aircraft can measure
(airspeed, climb rate, bank, angle of attack, heading, horizontal wind); the builder
derives theta (the angle between the horizontal velocity and the wind, 0 = headwind,
+-pi = tailwind, mirrored by turn direction so it grows while circling), scales every
variable to [-1, 1] with fixed ranges, adds optional Gaussian sensor noise and stacks
the current frame with the ``memory`` previous ones (newest first).

The scaling ranges are fixed (not taken from the run's limits) so that a policy keeps
meaning the same thing when a curriculum widens the wind range or an evaluation uses
other limits.

Written once, on floats and arrays alike (:func:`theta_rad`,
:meth:`ObservationBuilder.physical_array`, :meth:`ObservationBuilder.scale`): the batched env
(:mod:`thermalsoar.envs.vec_env`) builds the frames of N gliders at once with them, and the
scalar env and the bridge call the same code with one sample's floats, so every env sees
the same numbers.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np
from gymnasium import spaces

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.task import Numeric

#: variable -> (centre, half range) of the linear map to [-1, 1], SI units.
SCALES: dict[str, tuple[float, float]] = {
    "airspeed": (15.0, 15.0),  # 0..30 m/s
    "climb": (0.0, 5.0),  # -5..5 m/s
    "bank": (0.0, math.radians(50.0)),
    "alpha": (0.0, math.radians(30.0)),
    "theta": (0.0, math.pi),
    "wind": (5.0, 5.0),  # 0..10 m/s
    "distance": (100.0, 100.0),  # 0..200 m to the thermal centre (privileged)
    "wing_updraft_diff": (0.0, 0.5),  # right minus left wing-tip updraft, m/s (privileged)
}
OBSERVATION_VARIABLES = tuple(SCALES)
NOMINAL_VARIABLES = ("airspeed", "climb", "bank", "alpha", "theta", "wind")
#: the longest memory, in previous frames: a minute of 1 s decisions, about two or three
#: circles, so that a searching policy can see how long it has circled without lift
MAX_MEMORY = 60


@dataclass(frozen=True, slots=True)
class SensorSample:
    """What the aircraft measures at one instant (SI, NED).

    ``distance_m`` and ``wing_updraft_diff_mps`` are privileged (simulation-only)
    quantities; they are only needed when the observation asks for them.
    """

    airspeed_mps: float
    climb_mps: float
    bank_rad: float
    alpha_rad: float
    heading_rad: float
    wind_north_mps: float
    wind_east_mps: float
    distance_m: float = math.nan
    wing_updraft_diff_mps: float = math.nan


def theta_rad(heading_rad: Numeric, wind_north_mps: Numeric, wind_east_mps: Numeric, bank_rad: Numeric) -> Numeric:
    """Angle between the horizontal velocity and the wind, mirrored by turn direction.

    0 means flying into the wind, +-pi downwind. For a left turn (negative bank) the
    sign is flipped so that theta increases from headwind to tailwind either way. In
    calm air the wind direction is undefined and north is used.

    Floats (one glider: the scalar env, the bridge) or arrays that broadcast together
    (the batched env): the masks are written as arithmetic (a bool times a number) so
    one expression serves both without numpy's per-call overhead on scalars.
    """
    calm = (wind_north_mps == 0.0) & (wind_east_mps == 0.0)
    wind_course = np.arctan2(wind_east_mps, wind_north_mps) * (1 - calm)  # calm: 0 (arctan2 of +-0 may be pi)
    theta = np.mod(heading_rad - wind_course, 2.0 * math.pi) - math.pi
    return theta * (1 - 2 * (bank_rad < 0.0))


class ObservationBuilder:
    """Turns sensor samples into the agent's observation vector.

    Args:
        variables: which variables, in order (names from ``OBSERVATION_VARIABLES``).
        memory: how many previous frames to append (0 = current frame only).
        noise_std: Gaussian sensor-noise standard deviation per variable, in the
            variable's SI unit (rad for angles, m/s for speeds), added before scaling.
    """

    def __init__(
        self,
        variables: tuple[str, ...] = NOMINAL_VARIABLES,
        memory: int = 8,
        noise_std: dict[str, float] | None = None,
    ) -> None:
        variables = tuple(variables)
        unknown = [v for v in variables if v not in SCALES]
        if unknown or not variables or len(set(variables)) != len(variables):
            raise ConfigError(
                f"observation must be a non-empty list of distinct names from "
                f"{list(OBSERVATION_VARIABLES)}, got {list(variables)}"
            )
        if not isinstance(memory, int) or isinstance(memory, bool) or not 0 <= memory <= MAX_MEMORY:
            raise ConfigError(f"memory must be an integer in [0, {MAX_MEMORY}], got {memory!r}")
        noise = dict(noise_std or {})
        for name, std in noise.items():
            if name not in variables:
                raise ConfigError(f"sensor_noise_std has {name!r}, which is not an observed variable {list(variables)}")
            if not isinstance(std, (int, float)) or not math.isfinite(std) or std < 0:
                raise ConfigError(f"sensor_noise_std[{name!r}] must be a finite number >= 0, got {std!r}")
        self.variables = variables
        self.memory = memory
        self._centre = np.array([SCALES[v][0] for v in variables])
        self._inv_half = np.array([1.0 / SCALES[v][1] for v in variables])
        self._noise = np.array([float(noise.get(v, 0.0)) for v in variables])
        self._has_noise = bool(np.any(self._noise > 0.0))
        self._history = np.zeros((memory + 1, len(variables)))
        self.observation_space = spaces.Box(-1.0, 1.0, shape=((memory + 1) * len(variables),), dtype=np.float32)

    def physical(self, s: SensorSample) -> np.ndarray:
        """The observed variables of one sample in SI units, before noise and scaling:
        :meth:`physical_array` on its floats, so the scalar env, the batched env and the
        bridge agree. Shape (variables,)."""
        return self.physical_array(
            s.airspeed_mps,
            s.climb_mps,
            s.bank_rad,
            s.alpha_rad,
            s.heading_rad,
            s.wind_north_mps,
            s.wind_east_mps,
            s.distance_m,
            s.wing_updraft_diff_mps,
        )

    def physical_array(
        self,
        airspeed_mps: Numeric,
        climb_mps: Numeric,
        bank_rad: Numeric,
        alpha_rad: Numeric,
        heading_rad: Numeric,
        wind_north_mps: Numeric,
        wind_east_mps: Numeric,
        distance_m: Numeric | None = None,
        wing_updraft_diff_mps: Numeric | None = None,
    ) -> np.ndarray:
        """The observed variables of n samples given as arrays of shape (n,): shape
        (n, variables); of one sample given as floats: shape (variables,).

        The privileged inputs are only read when observed (None otherwise is fine).
        """
        columns: list[Numeric | None] = []
        for v in self.variables:
            if v == "airspeed":
                columns.append(airspeed_mps)
            elif v == "climb":
                columns.append(climb_mps)
            elif v == "bank":
                columns.append(bank_rad)
            elif v == "alpha":
                columns.append(alpha_rad)
            elif v == "theta":
                columns.append(theta_rad(heading_rad, wind_north_mps, wind_east_mps, bank_rad))
            elif v == "wind":
                columns.append(np.hypot(wind_north_mps, wind_east_mps))
            elif v == "distance":
                columns.append(distance_m)
            else:
                columns.append(wing_updraft_diff_mps)
        return np.array(columns, dtype=float).T  # (variables,) -> itself; (variables, n) -> (n, variables)

    @property
    def has_noise(self) -> bool:
        """Whether any variable has sensor noise (then frames need a generator)."""
        return self._has_noise

    def check_finite(self, x: np.ndarray) -> None:
        """ValueError naming the variables of ``x`` (physical, last axis) that are not finite."""
        finite = np.isfinite(x)
        if not np.all(finite):
            bad_columns = ~np.all(finite.reshape(-1, len(self.variables)), axis=0)
            bad = [v for v, b in zip(self.variables, bad_columns) if b]
            raise ValueError(f"non-finite sensor value(s) for {bad}")

    def add_noise(self, x: np.ndarray, rng: np.random.Generator | None) -> np.ndarray:
        """One frame's physical values plus the configured noise, drawn from ``rng``.

        One ``normal`` draw per variable (also for noiseless ones), so a generator is
        consumed the same way whichever variables are noisy.
        """
        if not self._has_noise:
            return x
        if rng is None:
            raise ValueError("sensor noise is configured: pass the random generator")
        return x + rng.normal(0.0, 1.0, size=x.shape) * self._noise

    def scale(self, x: np.ndarray) -> np.ndarray:
        """Physical values (last axis: the variables) scaled and clipped to [-1, 1]."""
        return np.clip((x - self._centre) * self._inv_half, -1.0, 1.0)

    def _frame(self, s: SensorSample, rng: np.random.Generator | None) -> np.ndarray:
        x = self.physical(s)
        self.check_finite(x)
        return self.scale(self.add_noise(x, rng))

    def reset(self, sample: SensorSample, rng: np.random.Generator | None = None) -> np.ndarray:
        """Start a new episode: the memory is filled with the first frame."""
        self._history[:] = self._frame(sample, rng)
        return self._history.ravel().astype(np.float32)

    def push(self, sample: SensorSample, rng: np.random.Generator | None = None) -> np.ndarray:
        """Add a frame and return the stacked observation (newest frame first)."""
        frame = self._frame(sample, rng)
        self._history[1:] = self._history[:-1]
        self._history[0] = frame
        return self._history.ravel().astype(np.float32)

"""The batched task's envs one at a time: env i as ``get_attr`` / ``env_method`` see it
(:class:`SubEnv`) and the per-env seeding, reset options and attribute access both
vector views share (:class:`EnvHandles`).

The batch (:mod:`thermalsoar.envs.vec_env`) steps N gliders as arrays; curricula and
evaluations still address its envs one by one, with the scalar env's hooks and the
scalar env's seeds, and that bookkeeping lives here so the array code stays readable.
"""

from __future__ import annotations

import copy
import math
from collections.abc import Iterable, Sequence
from typing import TYPE_CHECKING, Any

import numpy as np

from thermalsoar.envs.atmosphere import Atmosphere
from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError

if TYPE_CHECKING:
    from thermalsoar.envs.vec_env import BatchedSoaringTask

#: env indices as the attribute calls take them: None (every env), one index or several
Indices = int | Iterable[int] | None


class SubEnv:
    """Env i of a :class:`~thermalsoar.envs.vec_env.BatchedSoaringTask` as ``get_attr`` /
    ``set_attr`` / ``env_method`` see it: the scalar env's curriculum hooks and read-only
    views of its state."""

    render_mode: str | None = None

    def __init__(self, vec: BatchedSoaringTask, index: int) -> None:
        self._vec = vec
        self.index = index
        self._wind_range = vec.config.wind_range_mps
        self._start_distance = vec.config.start_distance_m

    def set_wind_range(self, low_mps: float, high_mps: float) -> None:
        """Change the range u is drawn from at this env's next reset (for curricula)."""
        self._vec.config.replace(wind_range_mps=(low_mps, high_mps))  # validates
        self._wind_range = (float(low_mps), float(high_mps))

    def set_start_distance(self, low_m: float, high_m: float) -> None:
        """Change how far from the thermal's centre this env's next episodes start."""
        self._vec.config.replace(start_distance_m=(low_m, high_m))  # validates
        self._start_distance = (float(low_m), float(high_m))

    @property
    def wind_range_mps(self) -> tuple[float, float]:
        return self._wind_range

    @property
    def start_distance_m(self) -> tuple[float, float]:
        return self._start_distance

    @property
    def config(self) -> EnvConfig:
        return self._vec.config

    @property
    def np_random(self) -> np.random.Generator | None:
        return self._vec._rngs[self.index]

    @property
    def atmosphere(self) -> Atmosphere | None:
        return self._vec._atms[self.index]

    @property
    def wind_mps(self) -> float:
        atm = self.atmosphere
        return atm.mean_wind_mps if atm is not None else math.nan

    @property
    def bounds(self) -> Any:
        return self._vec.bounds

    @property
    def observation_space(self) -> Any:
        return self._vec.single_observation_space

    @property
    def action_space(self) -> Any:
        return self._vec.single_action_space


class EnvHandles:
    """Seeds, reset options and attribute access per env (a base of the batched task)."""

    num_envs: int
    envs: list[SubEnv]
    _seeds: list[int | None]  # for the next reset, then None
    _options: list[dict[str, Any]]  # for the next reset, then {}

    def seed(self, seed: int | None = None) -> list[int | None]:
        """Seed env i with ``seed + i`` at the next reset (SB3's ``seed()``: None draws one
        seed from NumPy's global generator, as SB3 does); returns the seeds."""
        if seed is None:
            seed = int(np.random.randint(0, np.iinfo(np.uint32).max, dtype=np.uint32))
        self._seeds = [seed + i for i in range(self.num_envs)]
        return self._seeds

    def seed_each(self, seeds: Sequence[int | None]) -> None:
        """Seed env i with ``seeds[i]`` at the next reset (any seeds, where SB3's
        ``seed(s)`` gives s + i): env i then flies as the scalar env reset with that seed,
        so a list of seeded episodes can be flown all at once."""
        if len(seeds) != self.num_envs:
            raise ConfigError(f"seeds must have one entry per env ({self.num_envs}), got {len(seeds)}")
        self._seeds = [None if s is None else int(s) for s in seeds]

    def set_options(self, options: list[dict[str, Any]] | dict[str, Any] | None = None) -> None:
        """Reset options (the scalar env's) for the next reset: one dict for every env, or one per env."""
        if options is None:
            options = {}
        self._options = copy.deepcopy([options] * self.num_envs if isinstance(options, dict) else list(options))

    def _indices(self, indices: Indices) -> Iterable[int]:
        return range(self.num_envs) if indices is None else [indices] if isinstance(indices, int) else indices

    def get_attr(self, attr_name: str, indices: Indices = None) -> list[Any]:
        """``attr_name`` of each env (of ``indices``) as :class:`SubEnv` shows it."""
        return [getattr(self.envs[i], attr_name) for i in self._indices(indices)]

    def set_attr(self, attr_name: str, value: Any, indices: Indices = None) -> None:
        """Set ``attr_name`` to ``value`` on each env (of ``indices``)."""
        for i in self._indices(indices):
            setattr(self.envs[i], attr_name, value)

    def env_method(
        self, method_name: str, *method_args: Any, indices: Indices = None, **method_kwargs: Any
    ) -> list[Any]:
        """Call ``method_name`` of each env (of ``indices``), e.g. the curriculum hooks."""
        return [getattr(self.envs[i], method_name)(*method_args, **method_kwargs) for i in self._indices(indices)]

"""Search spaces of ``thermalsoar sweep``: dotted config keys mapped to choices or ranges.

A space file maps keys of a training config to one search form each::

    algorithm.learning_rate: {loguniform: [1.0e-5, 1.0e-3]}
    algorithm.name: {choice: [ppo, ddpg]}
    network.layers: {choice: [1, 2, 3]}
    network.width: {choice: [64, 200, 400]}
    env.memory: {randint: [2, 9]}

Keys: ``algorithm.FIELD`` (a learner setting), ``env.FIELD`` (an env option), one of
:data:`TOP_KEYS`, or the paper's two network dimensions ``network.layers`` and
``network.width``: the number of hidden layers and their size, for the actor and the
critic alike (the other one, when only one is searched, comes from the config's actor).

Forms: ``{choice: [v1, v2, ...]}`` (any YAML values, lists included),
``{uniform: [low, high]}``, ``{loguniform: [low, high]}`` (0 < low) and
``{randint: [low, high]}`` (integers, both ends included).

A trial's ``algorithm.name`` other than the config's brings that learner's shipped recipe
(``n_envs``, ``vec_env`` and the whole ``algorithm`` section, :data:`LEARNER_RECIPES`), as
the ``algorithms`` experiment does: PPO's 128 batched envs and 4,096-sample minibatches
are no setting for DDPG. The trial's other values apply on top.

Sampling is seeded (``numpy.random.default_rng(seed)``) and draws trial after trial,
key after key in the file's order, so the first N trials of a larger sweep with the same
seed are the N trials of a smaller one. A space of choices only is searched as a grid:
every combination, or with ``n`` a seeded subset of it (again a prefix of a larger one).
"""

from __future__ import annotations

import contextlib
import copy
import dataclasses
import itertools
import json
import math
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import yaml

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.config import AlgorithmConfig, from_dict
from thermalsoar.training.experiments.registry import learner, merge

FORMS = ("choice", "uniform", "loguniform", "randint")
ALLOWED = (
    "{choice: [v1, v2, ...]}, {uniform: [low, high]}, {loguniform: [low, high]} with 0 < low < high, "
    "{randint: [low, high]} (integers, both included)"
)
#: top-level training config fields a sweep may vary (the rest are sized by the budget or name the run)
TOP_KEYS = ("seed", "n_envs", "vec_env", "init_from", "init_action_std")
NETWORK_KEYS = ("network.layers", "network.width")
#: the shipped recipe of each learner (configs/NAME.yaml), as in the algorithms experiment
LEARNER_RECIPES = {"ppo": "ppo", "ddpg": "nominal", "sac": "sac_fast", "td3": "td3_fast"}
#: significant digits kept of a sampled float (readable tables, exact reruns)
DIGITS = 6
DEFAULT_TRIALS = 10


@dataclass(frozen=True)
class Dimension:
    """One searched key: its form and the choices, or the (low, high) of its range."""

    key: str
    form: str
    values: tuple[Any, ...]

    def describe(self) -> str:
        if self.form == "choice":
            return "one of " + ", ".join(json.dumps(v) if isinstance(v, (list, dict)) else str(v) for v in self.values)
        return f"{self.form} in [{self.values[0]:g}, {self.values[1]:g}]"

    def corners(self) -> tuple[Any, ...]:
        """The values that bound the dimension: every choice, or both ends of the range."""
        return self.values

    def draw(self, rng: np.random.Generator) -> Any:
        if self.form == "choice":
            return copy.deepcopy(self.values[int(rng.integers(len(self.values)))])
        low, high = self.values
        if self.form == "randint":
            return int(rng.integers(low, high + 1))
        x = rng.uniform(low, high) if self.form == "uniform" else math.exp(rng.uniform(math.log(low), math.log(high)))
        return float(f"{x:.{DIGITS}g}")


def _check_key(key: Any) -> None:
    if not isinstance(key, str):
        raise ConfigError(f"sweep space: key {key!r} must be a dotted config key such as 'algorithm.learning_rate'")
    section, dot, name = key.partition(".")
    algorithm = {f.name for f in dataclasses.fields(AlgorithmConfig)}
    env = {f.name for f in dataclasses.fields(EnvConfig)} - {"plant"}
    ok = (
        key in TOP_KEYS
        or key in NETWORK_KEYS
        or (dot and section == "algorithm" and name in algorithm)
        or (dot and section == "env" and name in env)
    )
    if not ok:
        raise ConfigError(
            f"sweep space: unknown key {key!r}; keys are algorithm.FIELD ({', '.join(sorted(algorithm))}), "
            f"env.FIELD (an env option), {', '.join(NETWORK_KEYS)}, or one of {', '.join(TOP_KEYS)}"
        )


def _number(key: str, form: str, x: Any) -> float:
    if isinstance(x, str):  # YAML reads 1e-3 (no dot) as a string
        with contextlib.suppress(ValueError):
            x = float(x)
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise ConfigError(
            f"sweep space key {key!r}: {form} bounds must be finite numbers, got {x!r}; allowed: {ALLOWED}"
        )
    return x


def dimension(key: Any, spec: Any) -> Dimension:
    """One key's search form, checked (a one-line ConfigError names the key and the forms)."""
    _check_key(key)
    if not isinstance(spec, Mapping) or len(spec) != 1 or next(iter(spec)) not in FORMS:
        raise ConfigError(f"sweep space key {key!r}: {spec!r} is not a search form; allowed: {ALLOWED}")
    form, values = next(iter(spec.items()))
    if not isinstance(values, list) or not values:
        raise ConfigError(f"sweep space key {key!r}: {form} needs a non-empty list, got {values!r}; allowed: {ALLOWED}")
    if form == "choice":
        if key in NETWORK_KEYS and not all(isinstance(v, int) and not isinstance(v, bool) and v >= 1 for v in values):
            raise ConfigError(f"sweep space key {key!r}: choices must be integers >= 1, got {values!r}")
        return Dimension(key, form, tuple(values))
    if len(values) != 2:
        raise ConfigError(f"sweep space key {key!r}: {form} needs [low, high], got {values!r}; allowed: {ALLOWED}")
    low, high = (_number(key, form, x) for x in values)
    if form == "randint":
        if not (float(low).is_integer() and float(high).is_integer()) or low > high:
            raise ConfigError(f"sweep space key {key!r}: randint needs integers low <= high, got {values!r}")
        return Dimension(key, form, (int(low), int(high)))
    if not low < high or (form == "loguniform" and low <= 0):
        need = "0 < low < high" if form == "loguniform" else "low < high"
        raise ConfigError(f"sweep space key {key!r}: {form} needs {need}, got {values!r}; allowed: {ALLOWED}")
    if key in NETWORK_KEYS:
        raise ConfigError(f"sweep space key {key!r}: layer counts and sizes are integers: use choice or randint")
    return Dimension(key, form, (float(low), float(high)))


def parse(data: Any, source: str = "sweep space") -> tuple[Dimension, ...]:
    """A space mapping (as read from YAML) as its dimensions, in the file's order."""
    if not isinstance(data, Mapping) or not data:
        raise ConfigError(f"{source} must map config keys to search forms ({ALLOWED}), got {data!r}")
    space = tuple(dimension(k, v) for k, v in data.items())
    searched = {d.key for d in space}
    if searched & set(NETWORK_KEYS) and searched & {"algorithm.actor", "algorithm.critic"}:
        raise ConfigError("sweep space: network.layers/width set the actor and the critic; drop algorithm.actor/critic")
    return space


def load(path: str | Path) -> tuple[Dimension, ...]:
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"sweep space {str(path)!r} does not exist")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path.name} is not valid YAML: {' '.join(str(exc).split())}") from None
    return parse(data, f"sweep space {path.name}")


def as_mapping(space: tuple[Dimension, ...]) -> dict[str, Any]:
    """The space as its file would write it."""
    return {d.key: {d.form: list(d.values)} for d in space}


def is_grid(space: tuple[Dimension, ...]) -> bool:
    return all(d.form == "choice" for d in space)


def trials(space: tuple[Dimension, ...], n: int | None, seed: int) -> list[dict[str, Any]]:
    """The trials' parameters: a seeded random sample of ``n`` (default :data:`DEFAULT_TRIALS`),
    or for a space of choices the grid (all of it, or a seeded subset of ``n``)."""
    if n is not None and (isinstance(n, bool) or not isinstance(n, int) or n < 1):
        raise ConfigError(f"--trials must be an integer >= 1, got {n!r}")
    rng = np.random.default_rng(seed)
    if is_grid(space):
        grid = [dict(zip((d.key for d in space), combo)) for combo in itertools.product(*(d.values for d in space))]
        if n is None or n >= len(grid):
            return copy.deepcopy(grid)
        return [copy.deepcopy(grid[int(i)]) for i in rng.permutation(len(grid))[:n]]
    return [{d.key: d.draw(rng) for d in space} for _ in range(DEFAULT_TRIALS if n is None else n)]


def apply(base: Mapping[str, Any], params: Mapping[str, Any]) -> dict[str, Any]:
    """A full config mapping with one trial's values (learner swap and network keys as in
    the module docstring)."""
    out = copy.deepcopy(dict(base))
    name = params.get("algorithm.name")
    if name is not None and name != out.get("algorithm", {}).get("name") and name in LEARNER_RECIPES:
        out = merge(out, learner(LEARNER_RECIPES[name]))
    for key, value in params.items():
        section, _, field = key.partition(".")
        if section in ("algorithm", "env"):
            out.setdefault(section, {})[field] = copy.deepcopy(value)
        elif section != "network":
            out[key] = copy.deepcopy(value)
    if any(k in params for k in NETWORK_KEYS):
        actor = list(out.get("algorithm", {}).get("actor") or [200, 200])
        layers = int(params.get("network.layers", len(actor)))
        width = int(params.get("network.width", actor[0]))
        if layers < 1 or width < 1:
            raise ConfigError(f"network.layers and network.width must be >= 1, got {layers} and {width}")
        out.setdefault("algorithm", {}).update(actor=[width] * layers, critic=[width] * layers)
    return out


def check(base: Mapping[str, Any], space: tuple[Dimension, ...]) -> None:
    """Build the config with each dimension's bounding values alone, so that a value the
    config refuses fails now, naming its key, rather than as a trial."""
    for d in space:
        for value in d.corners():
            try:
                from_dict(apply(base, {d.key: value}))
            except ConfigError as exc:
                raise ConfigError(f"sweep space key {d.key!r}, value {value!r}: {exc}") from None

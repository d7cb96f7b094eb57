"""Training configuration: YAML in, validated dataclasses out.

A run is described by one YAML file (see ``training/configs/``). Everything is checked
on load so that a typo fails in the first second with a message naming the field and
what it accepts, instead of an hour into a run. Env options are checked by building the
env's own :class:`EnvConfig`, so the two can never disagree about what is valid.

Layout of a config file::

    name: nominal
    seed: 0
    plant: pointmass          # or jsbsim (overrides env.plant)
    n_envs: 1
    vec_env: auto             # batched, subproc, dummy, or auto (batched point-mass, subproc JSBSim)
    total_steps: null         # null: the sum of the curriculum stage lengths
    checkpoint_every: 50000   # env steps (= simulated seconds, decision_s = 1)
    algorithm: {name: ddpg, learning_rate: 1.0e-3, actor: [200, 200], critic: [200, 200], ...}
    env: {reward_terms: [climb, center, stability, crash]}
    curriculum:
      - {u_min: 0, u_max: 2, steps: 300000}
      - {u_min: 0, u_max: 4, steps: 300000, gate: {window: 50, min_climb_mps: 0.0, mode: early}}
    monitor: {every: 20000, episodes: 10, wind_mps: 3.0}
    residual: {base: ardusoar, scale: 1.0}   # optional: learn a correction on top of a controller
"""

from __future__ import annotations

import dataclasses
import math
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import yaml

from thermalsoar.envs.config import PLANTS, EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.validation import check_pair
from thermalsoar.envs.vec_env import batch_refusal

#: The one registry of learners: config name -> Stable-Baselines3 class name. Adding an
#: algorithm is an entry here (and its defaults in AlgorithmConfig, and a test).
SB3_CLASSES = {"ddpg": "DDPG", "td3": "TD3", "sac": "SAC", "ppo": "PPO"}
ALGORITHMS = tuple(SB3_CLASSES)
OFF_POLICY = ("ddpg", "td3", "sac")
NOISE_TYPES = ("none", "normal", "ou")
GATE_MODES = ("early", "required")
VEC_ENVS = ("auto", "batched", "subproc", "dummy")
LR_SCHEDULES = ("constant", "linear")
#: rule-based controllers a residual agent can learn on top of (training/policies/residual.py)
RESIDUAL_BASES = ("ardusoar",)


class LinearSchedule:
    """SB3 learning-rate schedule: ``start`` at the beginning of the budget, 0 at its end.

    SB3 passes the fraction of the budget still to go, counted over the whole run, so a
    resumed run continues the same line; a resume that raises ``--total-steps`` draws a new
    line from the rate that fraction gives down to 0 at the new end."""

    def __init__(self, start: float) -> None:
        self.start = start

    def __call__(self, progress_remaining: float) -> float:
        return self.start * max(progress_remaining, 0.0)


def _num(name: str, value: Any, low: float, high: float, *, integer: bool = False, low_open: bool = False):
    """A number within [low, high] (or (low, high]); YAML's "1e-3" strings are accepted."""
    if isinstance(value, str):
        try:
            value = float(value)
        except ValueError:
            raise ConfigError(f"{name} must be a number, got {value!r}") from None
    if isinstance(value, bool) or not isinstance(value, (int, float)):
        raise ConfigError(f"{name} must be a number, got {value!r}")
    if integer:
        if not float(value).is_integer():
            raise ConfigError(f"{name} must be an integer, got {value!r}")
        value = int(value)
    ok = math.isfinite(value) and (low < value if low_open else low <= value) and value <= high
    if not ok:
        raise ConfigError(f"{name} must be in {'(' if low_open else '['}{low}, {high}], got {value}")
    return value


def _choice(name: str, value: Any, allowed: tuple[str, ...]) -> str:
    if value not in allowed:
        raise ConfigError(f"{name} must be one of {list(allowed)}, got {value!r}")
    return value


def _layers(name: str, value: Any) -> tuple[int, ...]:
    if not isinstance(value, (list, tuple)) or not value:
        raise ConfigError(f"{name} must be a non-empty list of layer sizes, got {value!r}")
    return tuple(_num(f"{name}[{i}]", v, 1, 4096, integer=True) for i, v in enumerate(value))


def _check_keys(section: str, data: dict[str, Any], cls: type) -> None:
    known = {f.name for f in dataclasses.fields(cls)}
    unknown = sorted(set(data) - known)
    if unknown:
        raise ConfigError(f"unknown field(s) {unknown} in {section}; known fields: {sorted(known)}")


@dataclass(frozen=True)
class AlgorithmConfig:
    """The learner and its settings; fields not used by an algorithm are ignored by it."""

    name: str = "ddpg"
    learning_rate: float = 1e-3
    #: "constant", or "linear": from learning_rate down to 0 at the end of the budget (the
    #: usual PPO setting; it damps the late wandering of an on-policy learner)
    lr_schedule: str = "constant"
    #: scale rewards by a running estimate of the return's spread (SB3's VecNormalize,
    #: rewards only: observations are already in [-1, 1], so a policy needs no statistics
    #: to be flown). Crash and instability penalties are hundreds of times a step's climb
    #: reward; without this they dominate the value loss.
    normalize_reward: bool = False
    actor: tuple[int, ...] = (200, 200)
    critic: tuple[int, ...] = (200, 200)
    batch_size: int = 256
    buffer_size: int = 1_000_000
    gamma: float = 0.99
    tau: float = 0.005
    action_noise: str = "normal"  # DDPG/TD3 exploration; SAC explores by its entropy term
    noise_sigma: float = 0.1
    train_freq: int = 1
    gradient_steps: int = 1
    learning_starts: int = 1000
    ent_coef: str | float = "auto"  # SAC: "auto", "auto_<init>" or a number; PPO: a number ("auto" means 0)
    policy_delay: int = 2  # TD3
    n_steps: int = 2048  # PPO rollout length per env
    n_epochs: int = 10  # PPO
    gae_lambda: float = 0.95  # PPO
    clip_range: float = 0.2  # PPO
    #: PPO: log of the policy's initial action standard deviation (SB3's default 0: an
    #: action std of 1, a random bank change of up to 15 deg every second, which loops a
    #: "paper" glider into a movement error within seconds; -1 starts at 0.37)
    log_std_init: float = 0.0
    device: str = "cpu"

    def __post_init__(self) -> None:
        p = "algorithm."
        _choice(p + "name", self.name, ALGORITHMS)
        set_ = object.__setattr__
        set_(self, "learning_rate", float(_num(p + "learning_rate", self.learning_rate, 0.0, 1.0, low_open=True)))
        set_(self, "actor", _layers(p + "actor", self.actor))
        set_(self, "critic", _layers(p + "critic", self.critic))
        for name, low, high in (
            ("batch_size", 1, 1 << 20),
            ("buffer_size", 1, 100_000_000),
            ("train_freq", 1, 100_000),
            ("gradient_steps", 1, 100_000),
            ("learning_starts", 0, 10**9),
            ("policy_delay", 1, 1000),
            ("n_steps", 2, 1 << 20),
            ("n_epochs", 1, 1000),
        ):
            set_(self, name, _num(p + name, getattr(self, name), low, high, integer=True))
        set_(self, "gamma", float(_num(p + "gamma", self.gamma, 0.0, 1.0)))
        set_(self, "tau", float(_num(p + "tau", self.tau, 0.0, 1.0, low_open=True)))
        set_(self, "gae_lambda", float(_num(p + "gae_lambda", self.gae_lambda, 0.0, 1.0)))
        set_(self, "clip_range", float(_num(p + "clip_range", self.clip_range, 0.0, 10.0, low_open=True)))
        set_(self, "log_std_init", float(_num(p + "log_std_init", self.log_std_init, -5.0, 2.0)))
        _choice(p + "action_noise", self.action_noise, NOISE_TYPES)
        _choice(p + "lr_schedule", self.lr_schedule, LR_SCHEDULES)
        if not isinstance(self.normalize_reward, bool):
            raise ConfigError(f"{p}normalize_reward must be true or false, got {self.normalize_reward!r}")
        set_(self, "noise_sigma", float(_num(p + "noise_sigma", self.noise_sigma, 0.0, 10.0)))
        if self.ent_coef != "auto" and not (isinstance(self.ent_coef, str) and self.ent_coef.startswith("auto_")):
            set_(self, "ent_coef", float(_num(p + "ent_coef", self.ent_coef, 0.0, 100.0)))
        if self.name == "ppo" and isinstance(self.ent_coef, str) and self.ent_coef != "auto":
            raise ConfigError(f"{p}ent_coef {self.ent_coef!r} is SAC's automatic tuning; PPO needs a number")
        _choice(p + "device", self.device, ("cpu", "cuda", "auto"))


@dataclass(frozen=True)
class GateConfig:
    """Performance gate: mean climb rate over the last ``window`` episodes >= threshold.

    ``early``: the stage ends when the gate passes or its length is flown, whichever is
    first. ``required``: the stage ends only once its length is flown and the gate passes.
    """

    window: int = 50
    min_climb_mps: float = 0.0
    mode: str = "early"

    def __post_init__(self) -> None:
        object.__setattr__(self, "window", _num("gate.window", self.window, 1, 100_000, integer=True))
        object.__setattr__(self, "min_climb_mps", float(_num("gate.min_climb_mps", self.min_climb_mps, -50, 50)))
        _choice("gate.mode", self.mode, GATE_MODES)


@dataclass(frozen=True)
class StageConfig:
    """One curriculum stage: u is drawn from [u_min, u_max] for ``steps`` env steps."""

    u_min: float = 0.0
    u_max: float = 2.0
    steps: int = 100_000
    gate: GateConfig | None = None
    #: (low, high) distance of the start from the thermal's centre in this stage, m;
    #: None keeps the env's own ``start_distance_m``
    start_distance_m: tuple[float, float] | None = None


@dataclass(frozen=True)
class ResidualConfig:
    """A residual agent (training/policies/residual.py): the network's action is a correction,
    ``scale`` times its output, added to the ``base`` controller's action for the step.
    Its observation is the env's plus what the base knows (its action, mode and thermal
    estimate), so a residual agent starts flying as well as its base."""

    base: str = "ardusoar"
    scale: float = 1.0
    #: the exploration noise the untrained agent starts with, in [-1, 1] action units
    action_std: float = 0.2

    def __post_init__(self) -> None:
        _choice("residual.base", self.base, RESIDUAL_BASES)
        object.__setattr__(self, "scale", float(_num("residual.scale", self.scale, 0.0, 2.0, low_open=True)))
        object.__setattr__(self, "action_std", float(_num("residual.action_std", self.action_std, 1e-4, 2.0)))


@dataclass(frozen=True)
class MonitorConfig:
    """Periodic deterministic evaluation at one wind speed (the learning curve)."""

    every: int = 20_000
    episodes: int = 10
    wind_mps: float = 3.0
    seed: int = 12345

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "every", _num("monitor.every", self.every, 1, 10**10, integer=True))
        set_(self, "episodes", _num("monitor.episodes", self.episodes, 1, 10_000, integer=True))
        set_(self, "wind_mps", float(_num("monitor.wind_mps", self.wind_mps, 0.0, 20.0)))
        set_(self, "seed", _num("monitor.seed", self.seed, 0, 2**31 - 1, integer=True))


@dataclass(frozen=True)
class TrainConfig:
    name: str = "run"
    seed: int = 0
    plant: str = "pointmass"
    n_envs: int = 1
    #: how the n_envs envs run: "batched" (point-mass only: all of them as arrays in the
    #: learner's process, :class:`~thermalsoar.training.learn.sb3_vec_env.PointMassVecEnv`), "subproc"
    #: (one process each, for JSBSim), "dummy" (one after the other in the learner's
    #: process) or "auto" (batched for the point-mass plant, subproc for JSBSim)
    vec_env: str = "auto"
    total_steps: int | None = None
    checkpoint_every: int = 50_000
    algorithm: AlgorithmConfig = field(default_factory=AlgorithmConfig)
    env: dict[str, Any] = field(default_factory=dict)
    curriculum: tuple[StageConfig, ...] = (
        StageConfig(0.0, 2.0, 300_000),
        StageConfig(0.0, 4.0, 300_000),
        StageConfig(0.0, 6.0, 300_000),
    )
    monitor: MonitorConfig | None = field(default_factory=MonitorConfig)
    #: an SB3 model zip whose policy weights the new run starts from (fine-tuning, e.g. a
    #: drifting-thermal agent retrained on an anchored thermal); same algorithm, network
    #: and spaces required. Relative paths are from the working directory.
    init_from: str | None = None
    #: with ``init_from``: reset the policy's action noise to this standard deviation (in
    #: the [-1, 1] action units; PPO's state-independent Gaussian). A converged policy's
    #: noise has shrunk (0.016 for the paper agent), so fine-tuning on a harder task
    #: barely explores; re-injecting it is what taught the paper agent u = 6 m/s.
    init_action_std: float | None = None
    #: learn a correction on top of a rule-based controller (None: the network flies alone)
    residual: ResidualConfig | None = None

    @property
    def budget(self) -> int:
        """Env steps to train for: ``total_steps`` or the sum of the stage lengths."""
        return self.total_steps if self.total_steps is not None else sum(s.steps for s in self.curriculum)

    def env_config(self) -> EnvConfig:
        return EnvConfig().replace(**self.env_options())

    def env_options(self) -> dict[str, Any]:
        """The options the env is built with (the config's env mapping plus the plant)."""
        return {**self.env, "plant": self.plant}

    def to_dict(self) -> dict[str, Any]:
        def plain(v: Any) -> Any:
            if isinstance(v, tuple):
                return [plain(x) for x in v]
            if isinstance(v, dict):
                return {k: plain(x) for k, x in v.items()}
            if isinstance(v, list):
                return [plain(x) for x in v]
            return v

        return plain(dataclasses.asdict(self))

    def replace(self, **changes: Any) -> TrainConfig:
        return from_dict({**self.to_dict(), **changes})


def _section(data: Any, name: str, cls: type) -> Any:
    if data is None:
        return None
    if not isinstance(data, dict):
        raise ConfigError(f"{name} must be a mapping, got {data!r}")
    _check_keys(name, data, cls)
    try:
        return cls(**data)
    except TypeError as exc:
        raise ConfigError(f"{name}: {exc}") from None


def _stage(i: int, data: Any) -> StageConfig:
    name = f"curriculum[{i}]"
    if not isinstance(data, dict):
        raise ConfigError(f"{name} must be a mapping with u_min, u_max, steps, got {data!r}")
    _check_keys(name, data, StageConfig)
    missing = [k for k in ("u_max", "steps") if k not in data]
    if missing:  # a default would silently train u in [0, 2] for 100,000 steps
        raise ConfigError(
            f"{name} lacks {' and '.join(missing)}; every stage gives u_max and steps (u_min defaults to 0)"
        )
    u_min = float(_num(f"{name}.u_min", data.get("u_min", 0.0), 0.0, 20.0))
    u_max = float(_num(f"{name}.u_max", data.get("u_max", 2.0), 0.0, 20.0))
    if u_min > u_max:
        raise ConfigError(f"{name}: u_min ({u_min}) must not exceed u_max ({u_max})")
    steps = _num(f"{name}.steps", data.get("steps", 100_000), 1, 10**10, integer=True)
    gate = data.get("gate")
    if gate is not None:
        if not isinstance(gate, dict):
            raise ConfigError(f"{name}.gate must be a mapping, got {gate!r}")
        _check_keys(f"{name}.gate", gate, GateConfig)
        gate = GateConfig(**gate)
    start = data.get("start_distance_m")
    if start is not None:
        start = check_pair(f"{name}.start_distance_m", start, 0.0, 5000.0)
    return StageConfig(u_min, u_max, steps, gate, start)


def _init_from(value: Any) -> str | None:
    if value is None:
        return None
    if not isinstance(value, str) or not value.endswith(".zip"):
        raise ConfigError(f"init_from must be the path of an SB3 model .zip, got {value!r}")
    return value


def from_dict(data: dict[str, Any]) -> TrainConfig:
    """Validate a parsed config mapping; raises ConfigError naming the bad field."""
    if not isinstance(data, dict):
        raise ConfigError(f"a training config must be a mapping, got {type(data).__name__}")
    data = dict(data)
    _check_keys("the training config", data, TrainConfig)
    name = data.get("name", "run")
    if not isinstance(name, str) or not name or "/" in name:
        raise ConfigError(f"name must be a non-empty string without '/', got {name!r}")
    env = data.get("env") or {}
    if not isinstance(env, dict):
        raise ConfigError(f"env must be a mapping of env options, got {env!r}")
    plant = _choice("plant", data.get("plant", env.get("plant", "pointmass")), PLANTS)
    stages = data.get("curriculum")
    if stages is None:
        stages = [dataclasses.asdict(s) for s in TrainConfig.curriculum]
    if not isinstance(stages, (list, tuple)) or not stages:
        raise ConfigError(f"curriculum must be a non-empty list of stages, got {stages!r}")
    total = data.get("total_steps")
    monitor = data.get("monitor", {})
    cfg = TrainConfig(
        name=name,
        seed=_num("seed", data.get("seed", 0), 0, 2**31 - 1, integer=True),
        plant=plant,
        n_envs=_num("n_envs", data.get("n_envs", 1), 1, 256, integer=True),
        vec_env=_choice("vec_env", data.get("vec_env", "auto"), VEC_ENVS),
        total_steps=None if total is None else _num("total_steps", total, 1, 10**10, integer=True),
        checkpoint_every=_num("checkpoint_every", data.get("checkpoint_every", 50_000), 1, 10**10, integer=True),
        algorithm=_section(data.get("algorithm") or {}, "algorithm", AlgorithmConfig),
        env={k: v for k, v in env.items() if k != "plant"},
        curriculum=tuple(_stage(i, s) for i, s in enumerate(stages)),
        monitor=_section(monitor, "monitor", MonitorConfig),
        init_from=_init_from(data.get("init_from")),
        init_action_std=None
        if data.get("init_action_std") is None
        else _num("init_action_std", data["init_action_std"], 1e-4, 2.0),
        residual=_section(data.get("residual"), "residual", ResidualConfig),
    )
    if cfg.residual is not None and cfg.algorithm.name != "ppo":
        raise ConfigError(
            f"residual agents are trained with PPO (its action layer starts at zero, so the "
            f"untrained agent flies as its base), got algorithm {cfg.algorithm.name!r}"
        )
    if cfg.init_action_std is not None and (cfg.init_from is None or cfg.algorithm.name != "ppo"):
        raise ConfigError(
            "init_action_std resets a PPO policy's noise after init_from: give init_from and "
            f"algorithm ppo (got init_from {cfg.init_from!r}, algorithm {cfg.algorithm.name!r})"
        )
    if cfg.algorithm.name == "ppo" and cfg.algorithm.batch_size < 2:  # SB3 asserts on it mid-set-up
        raise ConfigError(
            f"algorithm.batch_size must be in [2, {1 << 20}] for ppo (its advantages are normalised "
            f"over each minibatch), got {cfg.algorithm.batch_size}"
        )
    env_cfg = cfg.env_config()  # unknown or out-of-range env options raise here, by name
    if cfg.vec_env == "batched":
        refusal = batch_refusal(env_cfg)
        if refusal is not None:
            raise ConfigError(f"vec_env 'batched' cannot fly this config ({refusal}); use subproc, dummy or auto")
    for i, s in enumerate(cfg.curriculum):
        try:
            env_cfg.replace(wind_range_mps=(s.u_min, s.u_max))
        except ConfigError as exc:
            raise ConfigError(f"curriculum[{i}]: {exc}") from None
    return cfg


def load_config(path: str | Path) -> TrainConfig:
    """Read and validate a YAML training config."""
    path = Path(path)
    if not path.is_file():
        raise ConfigError(f"training config {str(path)!r} does not exist")
    try:
        data = yaml.safe_load(path.read_text(encoding="utf-8"))
    except UnicodeDecodeError:
        raise ConfigError(f"{path.name} is not a text file (a YAML training config is expected)") from None
    except yaml.YAMLError as exc:
        raise ConfigError(f"{path.name} is not valid YAML: {exc}") from None
    except OSError as exc:
        raise ConfigError(f"cannot read training config {str(path)!r}: {exc.strerror or exc}") from None
    if data is None:  # an empty file would silently train the defaults
        raise ConfigError(
            f"{path.name} is empty or holds only comments; a training config needs at least "
            "one option (see training/configs/)"
        )
    try:
        return from_dict(data)
    except ConfigError as exc:
        raise ConfigError(f"{path.name}: {exc}") from None


def save_config(cfg: TrainConfig, path: str | Path) -> None:
    Path(path).write_text(yaml.safe_dump(cfg.to_dict(), sort_keys=False))

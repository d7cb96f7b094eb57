"""Options of the soaring env, validated once on construction.

The defaults are the paper's nominal configuration ("The learning problem" in the
design notes): 200 s episodes with 1 s decisions, start at 500 m and 15 m/s with a
-5 deg glide angle near (not in) the thermal, observation {V, v_z, sigma, alpha, theta,
u} with 8 frames of memory, action (d_sigma, d_alpha) scaled to 15 and 10 deg, limits of
50 and 30 deg, reward v_z + P_center with the instability and crash penalties, and u
drawn per episode from [0, 6] m/s.
"""

from __future__ import annotations

import dataclasses
import functools
import importlib
import inspect
import math
import types
import typing
from dataclasses import dataclass, field
from typing import Any

from thermalsoar.envs.actions import ACTION_SETS, ActionLimits
from thermalsoar.envs.aero import glider_preset
from thermalsoar.envs.atmosphere import ThermalConfig
from thermalsoar.envs.autopilot_limits import AttitudeLimits
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.observation import MAX_MEMORY, NOMINAL_VARIABLES, OBSERVATION_VARIABLES
from thermalsoar.envs.pointmass_dynamics import DYNAMICS  # the kernels' codes are its indices
from thermalsoar.envs.thermal_field import FieldConfig
from thermalsoar.envs.validation import check_number as _number
from thermalsoar.envs.validation import check_pair as _pair


@dataclass(frozen=True)
class PlantEntry:
    """A plant the env can fly: where its class lives (imported only when used, so JSBSim
    is loaded only by JSBSim envs) and the constructor arguments the env sets from its own
    options, as {argument: env option}, with the function that builds them."""

    module: str
    class_name: str
    env_set_args: dict[str, str]
    env_kwargs: typing.Callable[[EnvConfig], dict[str, Any]]

    def plant_class(self) -> type[Any]:
        return getattr(importlib.import_module(self.module), self.class_name)


def _pointmass_kwargs(config: EnvConfig) -> dict[str, Any]:
    return {
        "glider": glider_preset(config.glider),
        "step_s": config.pointmass_step_s,
        "dynamics": config.dynamics,
        "tolerance": config.pointmass_tolerance,
    }


#: The one registry of plants: adding a plant is an entry here (and its tests).
PLANT_REGISTRY: dict[str, PlantEntry] = {
    "pointmass": PlantEntry(
        "thermalsoar.envs.pointmass",
        "PointMassPlant",
        {"glider": "glider", "step_s": "pointmass_step_s", "dynamics": "dynamics", "tolerance": "pointmass_tolerance"},
        _pointmass_kwargs,
    ),
    "jsbsim": PlantEntry("thermalsoar.envs.jsbsim_plant", "JSBSimPlant", {}, lambda config: {}),
}
PLANTS = tuple(PLANT_REGISTRY)
REWARD_TERMS = ("climb", "center", "stability", "crash")
OBSERVED_VELOCITIES = ("ground", "air")
START_SHAPES = ("ring", "square")
THERMALS = ("single", "field")
#: largest per-step change of a commanded angle (what ActionLimits accepts), deg
MAX_STEP_DEG = 89.0
#: the "paper" formulation's default integration tolerance (see ``pointmass_tolerance``)
PAPER_TOLERANCE = 1e-3


#: (low, high, low end open) of every plain number option of :class:`EnvConfig`, checked
#: by :func:`check_ranges` with one message form: "NAME must be in [low, high] ..."
NUMBER_RANGES: dict[str, tuple[float, float, bool]] = {
    "bank_step_deg": (0.0, MAX_STEP_DEG, True),
    "alpha_step_deg": (0.0, MAX_STEP_DEG, True),
    "sideslip_step_deg": (0.0, MAX_STEP_DEG, True),
    "bank_limit_deg": (0.0, 80.0, True),
    "alpha_limit_deg": (0.0, 45.0, True),
    "sideslip_limit_deg": (0.0, 30.0, True),
    "center_scale_m": (0.0, 1e5, True),
    "crash_penalty": (0.0, 1e6, False),
    "stability_penalty_per_s": (0.0, 1e4, False),
    "episode_s": (0.0, 1e5, True),
    "decision_s": (0.01, 10.0, False),
    "start_height_m": (0.0, 10000.0, True),
    "start_airspeed_mps": (3.0, 60.0, False),
    "start_flight_path_deg": (-60.0, 60.0, False),
    "in_thermal_m": (0.0, 1e4, True),
    "pointmass_step_s": (1e-4, 1.0, False),
}
#: (low, high) of every (low, high) pair option, each end within them and low <= high
PAIR_RANGES: dict[str, tuple[float, float]] = {
    "wind_range_mps": (0.0, 20.0),
    "start_distance_m": (0.0, 5000.0),
    "start_heading_deg": (-360.0, 720.0),
}


def check_ranges(config: Any) -> dict[str, Any]:
    """Check every option of :data:`NUMBER_RANGES` and :data:`PAIR_RANGES` on ``config``
    (a ConfigError naming the first one out of its range); returns the pairs as tuples."""
    for name, (low, high, low_open) in NUMBER_RANGES.items():
        _number(name, getattr(config, name), low, high, low_open=low_open)
    return {name: _pair(name, getattr(config, name), low, high) for name, (low, high) in PAIR_RANGES.items()}


def _names(option: str, value: Any) -> tuple[str, ...]:
    """A list of names as a tuple; a lone string is refused rather than read letter by letter."""
    if isinstance(value, str):
        raise ConfigError(f"{option} must be a list of names, got the string {value!r} (write [{value}])")
    if not isinstance(value, (list, tuple)):
        raise ConfigError(f"{option} must be a list of names, got {value!r}")
    return tuple(value)


@functools.cache
def _plant_arguments(plant: str) -> tuple[list[str], dict[str, Any]]:
    """Keyword arguments of a plant's constructor and their type hints (read once)."""
    cls = PLANT_REGISTRY[plant].plant_class()
    params = [
        p.name
        for p in inspect.signature(cls.__init__).parameters.values()
        if p.name != "self" and p.kind in (p.POSITIONAL_OR_KEYWORD, p.KEYWORD_ONLY)
    ]
    return params, typing.get_type_hints(cls.__init__)


def _is_a(value: Any, hint: Any) -> bool:
    """Whether ``value`` fits a constructor's type hint (bool is no number; int is a float)."""
    if hint is Any:
        return True
    if typing.get_origin(hint) in (typing.Union, types.UnionType):
        return any(_is_a(value, h) for h in typing.get_args(hint))
    if hint is type(None):
        return value is None
    if hint is float:
        return isinstance(value, (int, float)) and not isinstance(value, bool)
    if hint is int:
        return isinstance(value, int) and not isinstance(value, bool)
    origin = typing.get_origin(hint) or hint
    return isinstance(origin, type) and isinstance(value, origin)


def check_plant_options(plant: str, options: Any) -> None:
    """``plant_options`` against the plant's constructor: every key one of its arguments
    (not one the env sets itself) and every value of the argument's type, so a typo fails
    when the config is made, not when the first env is built. Ranges are the plant's to
    check (it raises ConfigError naming the argument)."""
    if not isinstance(options, dict):
        raise ConfigError(f"plant_options must be a mapping, got {options!r}")
    if not options:
        return
    params, hints = _plant_arguments(plant)
    owned = PLANT_REGISTRY[plant].env_set_args
    allowed = [p for p in params if p not in owned]
    for key in options:
        if key in owned:
            raise ConfigError(f"plant_options[{key!r}] is set by the env option {owned[key]!r}; set that instead")
        if key not in allowed:
            raise ConfigError(
                f"unknown plant_options key {key!r} for plant {plant!r}; "
                f"known: {allowed if allowed else 'none (give no plant_options)'}"
            )
    for key, value in options.items():
        hint = hints.get(key, Any)
        if not _is_a(value, hint):
            raise ConfigError(
                f"plant_options[{key!r}] must be of type {getattr(hint, '__name__', hint)}, "
                f"got {type(value).__name__} {value!r}"
            )


def options_on_plant(options: dict[str, Any], plant: str) -> dict[str, Any]:
    """Env options moved to ``plant``: on JSBSim, which has one aircraft and 6-DOF
    physics, the point-mass glider and formulation fall back to its defaults; the other
    plant's constructor options (``plant_options``) are dropped."""
    out = {**options, "plant": plant}
    if options.get("plant", "pointmass") != plant:
        out.pop("plant_options", None)
    if plant == "jsbsim":
        out.pop("dynamics", None)
        if out.get("glider") not in (None, "vulture"):
            out.pop("glider")
    return out


@dataclass(frozen=True)
class EnvConfig:
    """Everything the paper varies, as one validated, immutable record.

    Angles are given in degrees here (the unit people type) and converted once.
    """

    plant: str = "pointmass"
    glider: str | None = None  # None: "nominal" on the point-mass plant, "vulture" on JSBSim
    #: point-mass formulation: "paper" (ground-relative state and attitude, the paper's
    #: published simulator; default) or "air" (air-relative). None: "paper" on the
    #: point-mass plant; JSBSim is a 6-DOF model and takes no formulation.
    dynamics: str | None = None
    #: which velocity the observation's speed and theta use: "ground" or "air".
    #: None: "ground" for dynamics "paper" (as the paper), "air" otherwise (a pitot).
    observed_velocity: str | None = None
    observation: tuple[str, ...] = NOMINAL_VARIABLES
    memory: int = 8
    actions: tuple[str, ...] = ("bank", "alpha")
    bank_step_deg: float = 15.0
    alpha_step_deg: float = 10.0
    sideslip_step_deg: float = 5.0
    bank_limit_deg: float = 50.0
    alpha_limit_deg: float = 30.0
    sideslip_limit_deg: float = 10.0
    #: an autopilot's attitude limits the commands are flown within, as ArduPlane's
    #: (ROLL_LIMIT_DEG, PTCH_LIM_MAX_DEG, PTCH_LIM_MIN_DEG), deg: each decision the held
    #: bank and AoA become the Euler target the MAVLink bridge sends, clipped as ArduPlane
    #: clips it (envs/autopilot_limits.py), so an agent trained with them flies a stock
    #: autopilot as it trained. None (default): no autopilot between policy and plant.
    #: [45, 20, -25] is a stock ArduPlane.
    autopilot_limits_deg: tuple[float, float, float] | None = None
    reward_terms: tuple[str, ...] = REWARD_TERMS
    center_scale_m: float = 50.0
    crash_penalty: float = 1000.0
    stability_penalty_per_s: float = 1.0
    wind_range_mps: tuple[float, float] = (0.0, 6.0)
    gust_std_mps: float = 0.0
    gust_period_s: float = 20.0
    w_star_mps: float = 5.0
    z_star_m: float = 2000.0
    lean_m_per_m: float = 0.0
    thermal_drift: str = "wind"
    drift_speed_mps: float = 0.0
    wind_profile: str = "uniform"
    wind_ref_height_m: float = 500.0
    wind_profile_exponent: float = 1.0 / 7.0
    roughness_length_m: float = 0.1
    #: "single": the paper's one thermal (default); "field": several thermals at random
    #: places that grow, mature, decay and are replaced (thermalsoar.envs.thermal_field;
    #: the field_* options). In a field the "center" reward term, the distance and the
    #: time in thermal refer to the nearest living thermal.
    thermals: str = "single"
    # the field's defaults are FieldConfig's, stated once there
    field_density_per_km2: float = FieldConfig.density_per_km2
    field_size_m: float = FieldConfig.size_m
    field_min_spacing_m: float = FieldConfig.min_spacing_m
    field_w_star_mps: tuple[float, float] = FieldConfig.w_star_mps
    field_growth_s: float = FieldConfig.growth_s
    field_mature_s: tuple[float, float] = FieldConfig.mature_s
    field_decay_s: float = FieldConfig.decay_s
    sensor_noise_std: dict[str, float] = field(default_factory=dict)
    episode_s: float = 200.0
    decision_s: float = 1.0
    start_height_m: float = 500.0
    start_airspeed_mps: float = 15.0
    start_flight_path_deg: float = -5.0
    start_alpha_deg: float = 6.0
    start_distance_m: tuple[float, float] = (80.0, 150.0)
    #: "ring": distance from the centre uniform in start_distance_m, bearing uniform;
    #: "square": north and east offsets each uniform in +-start_distance_m[1] (the
    #: paper's published reset uses (0, 50))
    start_shape: str = "ring"
    #: course at the start, from north (= downwind), uniform in this range, deg
    #: (the paper's published reset: (-100, 100))
    start_heading_deg: tuple[float, float] = (0.0, 360.0)
    in_thermal_m: float = 80.0
    #: point-mass integration: fixed RK4 steps of pointmass_step_s (pointmass_tolerance
    #: None) or adaptive Dormand-Prince 5(4) steps at this error tolerance. "auto" (the
    #: default): 1e-3 for "paper", the published code's own solver tolerance (scipy RK45,
    #: rtol 1e-3), which flies that code's tight-tolerance flights to within 2.0 m and
    #: 0.010 m/s of climb over 120 s, as close as the code's own default run (1.9 m, 0.009),
    #: and 1.3x (steady flight) to 40x (random actions' loops and stalls) faster than 1e-5
    #: (within 0.1 m, kept for verification; scripts/bench_pointmass.py prints the cost
    #: of each, tests/envs/test_paper_formulation.py the accuracy); RK4 at 0.1 s for "air", whose cheaper
    #: equations RK4 integrates faster (adaptive: 25 % slower, measured)
    pointmass_step_s: float = 0.1
    pointmass_tolerance: float | str | None = "auto"
    plant_options: dict[str, Any] = field(default_factory=dict)

    def __post_init__(self) -> None:
        if self.plant not in PLANTS:
            raise ConfigError(f"plant must be one of {list(PLANTS)}, got {self.plant!r}")
        glider = self.glider or ("nominal" if self.plant == "pointmass" else "vulture")
        if glider not in ("nominal", "vulture"):
            raise ConfigError(f"glider must be 'nominal' or 'vulture', got {glider!r}")
        if self.plant == "jsbsim" and glider != "vulture":
            raise ConfigError("glider must be 'vulture' for plant='jsbsim' (the JSBSim aircraft)")
        object.__setattr__(self, "glider", glider)
        if self.plant == "jsbsim":
            if self.dynamics not in (None, "air"):
                raise ConfigError(f"dynamics must be None for plant='jsbsim' (a 6-DOF model), got {self.dynamics!r}")
            object.__setattr__(self, "dynamics", None)
        else:
            dyn = self.dynamics if self.dynamics is not None else "paper"
            if dyn not in DYNAMICS:
                raise ConfigError(f"dynamics must be one of {list(DYNAMICS)} (or None), got {dyn!r}")
            object.__setattr__(self, "dynamics", dyn)
        velocity = self.observed_velocity
        if velocity is None:
            velocity = "ground" if self.dynamics == "paper" else "air"
        if velocity not in OBSERVED_VELOCITIES:
            raise ConfigError(
                f"observed_velocity must be one of {list(OBSERVED_VELOCITIES)} (or None), got {velocity!r}"
            )
        object.__setattr__(self, "observed_velocity", velocity)
        obs = _names("observation", self.observation)
        if not obs or len(set(obs)) != len(obs) or any(v not in OBSERVATION_VARIABLES for v in obs):
            raise ConfigError(f"observation must be distinct names from {list(OBSERVATION_VARIABLES)}, got {list(obs)}")
        object.__setattr__(self, "observation", obs)
        if isinstance(self.memory, bool) or not isinstance(self.memory, int) or not 0 <= self.memory <= MAX_MEMORY:
            raise ConfigError(f"memory must be an integer in [0, {MAX_MEMORY}], got {self.memory!r}")
        for name, pair in check_ranges(self).items():  # the plain numbers and pairs, from one table
            object.__setattr__(self, name, pair)
        acts = _names("actions", self.actions)
        if acts not in ACTION_SETS:
            raise ConfigError(f"actions must be one of {[list(a) for a in ACTION_SETS]}, got {list(acts)}")
        object.__setattr__(self, "actions", acts)
        if self.autopilot_limits_deg is not None:
            lim = self.autopilot_limits_deg
            if isinstance(lim, (str, bytes)) or not hasattr(lim, "__len__") or len(lim) != 3:
                raise ConfigError(
                    f"autopilot_limits_deg must be [roll limit, pitch max, pitch min] in deg (or null), got {lim!r}"
                )
            _number("autopilot_limits_deg[0] (roll limit)", lim[0], 0.0, 90.0, low_open=True)
            _number("autopilot_limits_deg[1] (pitch max)", lim[1], 0.0, 90.0)
            _number("autopilot_limits_deg[2] (pitch min)", lim[2], -90.0, 0.0)
            object.__setattr__(self, "autopilot_limits_deg", tuple(float(x) for x in lim))
        terms = _names("reward_terms", self.reward_terms)
        if len(set(terms)) != len(terms) or any(t not in REWARD_TERMS for t in terms):
            raise ConfigError(f"reward_terms must be distinct names from {list(REWARD_TERMS)}, got {list(terms)}")
        object.__setattr__(self, "reward_terms", terms)
        if self.start_shape not in START_SHAPES:
            raise ConfigError(f"start_shape must be one of {list(START_SHAPES)}, got {self.start_shape!r}")
        if self.decision_s > self.episode_s:
            raise ConfigError(f"decision_s ({self.decision_s}) must not exceed episode_s ({self.episode_s})")
        _number("start_alpha_deg", self.start_alpha_deg, -self.alpha_limit_deg, self.alpha_limit_deg)
        if self.pointmass_tolerance == "auto":
            object.__setattr__(self, "pointmass_tolerance", PAPER_TOLERANCE if self.dynamics == "paper" else None)
        if self.pointmass_tolerance is not None:
            if isinstance(self.pointmass_tolerance, str):
                raise ConfigError(
                    f"pointmass_tolerance must be 'auto', None or a number in [1e-12, 1e-2], "
                    f"got {self.pointmass_tolerance!r}"
                )
            _number("pointmass_tolerance", self.pointmass_tolerance, 1e-12, 1e-2)
        if not isinstance(self.sensor_noise_std, dict):
            raise ConfigError(f"sensor_noise_std must be a mapping variable -> std, got {self.sensor_noise_std!r}")
        for name, std in self.sensor_noise_std.items():
            if name not in obs:
                raise ConfigError(f"sensor_noise_std has {name!r}, which is not in observation {list(obs)}")
            _number(f"sensor_noise_std[{name!r}]", std, 0.0, 1e3)
        check_plant_options(self.plant, self.plant_options)
        for name in ("field_w_star_mps", "field_mature_s"):  # YAML lists as pairs (FieldConfig checks them)
            if isinstance(getattr(self, name), list):
                object.__setattr__(self, name, tuple(getattr(self, name)))
        self.thermal()  # validates w*, z*, lean, gusts and the field with their own messages
        self.action_limits()

    # -- derived objects ---------------------------------------------------------------
    def thermal(self) -> ThermalConfig:
        """The thermal's config (built and validated once, then reused: every reset asks)."""
        cached = self.__dict__.get("_thermal")
        if cached is not None:
            return cached
        if self.thermals not in THERMALS:
            raise ConfigError(f"thermals must be one of {list(THERMALS)}, got {self.thermals!r}")
        field_config = FieldConfig(  # validates the field_* options whether a field is flown or not
            density_per_km2=self.field_density_per_km2,
            size_m=self.field_size_m,
            min_spacing_m=self.field_min_spacing_m,
            w_star_mps=self.field_w_star_mps,
            growth_s=self.field_growth_s,
            mature_s=self.field_mature_s,
            decay_s=self.field_decay_s,
        )
        cached = ThermalConfig(
            field=field_config if self.thermals == "field" else None,
            w_star_mps=self.w_star_mps,
            z_star_m=self.z_star_m,
            lean_m_per_m=self.lean_m_per_m,
            drift=self.thermal_drift,
            drift_speed_mps=self.drift_speed_mps,
            wind_profile=self.wind_profile,
            wind_ref_height_m=self.wind_ref_height_m,
            wind_profile_exponent=self.wind_profile_exponent,
            roughness_length_m=self.roughness_length_m,
            gust_std_mps=self.gust_std_mps,
            gust_period_s=self.gust_period_s,
        )
        object.__setattr__(self, "_thermal", cached)
        return cached

    def action_limits(self) -> ActionLimits:
        r = math.radians
        return ActionLimits(
            bank_step_rad=r(self.bank_step_deg),
            alpha_step_rad=r(self.alpha_step_deg),
            sideslip_step_rad=r(self.sideslip_step_deg),
            bank_limit_rad=r(self.bank_limit_deg),
            alpha_limit_rad=r(self.alpha_limit_deg),
            sideslip_limit_rad=r(self.sideslip_limit_deg),
        )

    @property
    def bank_axis(self) -> str:
        """What the commanded bank is: "wind" (the point mass's wind-axis bank mu) or
        "body" (Euler roll, which JSBSim's attitude loop holds)."""
        return "wind" if self.plant == "pointmass" else "body"

    def autopilot_limits(self) -> AttitudeLimits | None:
        """The autopilot's limits the commands are flown within (None: none)."""
        if self.autopilot_limits_deg is None:
            return None
        return AttitudeLimits.from_degrees(*self.autopilot_limits_deg)

    def replace(self, **changes: Any) -> EnvConfig:
        """A copy with some options changed; unknown names raise ConfigError."""
        known = {f.name for f in dataclasses.fields(self)}
        unknown = sorted(set(changes) - known)
        if unknown:
            raise ConfigError(f"unknown env option(s) {unknown}; known options: {sorted(known)}")
        # options that depend on the plant or the formulation follow them only when these
        # really change: re-stating the current value changes nothing
        if "plant" in changes and changes["plant"] != self.plant:
            new_plant = changes["plant"]
            if new_plant == "jsbsim":  # a 6-DOF model: no formulation, the vulture glider only
                changes.setdefault("dynamics", None)
                if self.glider != "vulture":
                    changes.setdefault("glider", None)
            elif self.plant == "jsbsim":  # JSBSim's physics is air-relative: keep that
                changes.setdefault("dynamics", "air")
        if changes.get("dynamics", self.dynamics) != self.dynamics:
            changes.setdefault("observed_velocity", None)
            changes.setdefault("pointmass_tolerance", "auto")
        return dataclasses.replace(self, **changes)

    def differences(self, other: EnvConfig) -> dict[str, tuple[Any, Any]]:
        """The options whose values differ from ``other``'s: name -> (other's, this one's)."""
        return {
            f.name: (getattr(other, f.name), getattr(self, f.name))
            for f in dataclasses.fields(self)
            if getattr(other, f.name) != getattr(self, f.name)
        }

    def to_dict(self) -> dict[str, Any]:
        d = dataclasses.asdict(self)
        for k, v in d.items():
            if isinstance(v, tuple):
                d[k] = list(v)
        return d

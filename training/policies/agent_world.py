"""An agent flies in its own world: the env options every command flies a policy with.

A trained agent was trained on one plant, glider and point-mass formulation, through one
set of sensors (observed variables, memory, observed velocity, noise), with one set of
action limits, in one kind of thermal. Its run config (beside ``model.zip``, or one level
up) or, for an exported policy, its ONNX metadata says which
(:func:`thermalsoar.training.policies.policy.env_options_for`). ``fly``, ``evaluate``, ``replay``,
``compare`` and ``view`` all start from those options, so an agent is never flown on the
nominal point mass only because a command has a default plant.

What a command line changes on top (``--plant``, ``--env KEY=VALUE``) is applied to the
agent's own config and reported in one line naming each option with the agent's own
value beside the flown one (:meth:`EnvConfig.differences`); an option re-stated with the
value it already has changes nothing and prints nothing. Switching the plant keeps the
glider, the formulation (air-relative physics) and the sensor where the new plant has
them, and the line says what the new plant could not keep. Options a command sets as its
protocol (an episode length, a task's starts) are applied without a note.
"""

from __future__ import annotations

import re
from collections.abc import Callable, Mapping, Sequence
from pathlib import Path
from typing import Any

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.starts import MAX_WIND_MPS
from thermalsoar.training.config import load_config
from thermalsoar.training.outputs import default_out
from thermalsoar.training.policies.onnx_policy import OnnxPolicy
from thermalsoar.training.policies.policy import CONTROLLERS, env_options_for, find_run_config, is_onnx

Say = Callable[[str], None]
#: options a plant switch can lose (the new plant has no such glider, formulation or constructor options)
PLANT_BOUND = ("glider", "dynamics", "plant_options")


def _say(text: str) -> None:
    """Notes and warnings go to stdout: stderr carries only the one line of an error."""
    print(text, flush=True)


def is_controller(spec: str) -> bool:
    return str(spec) in CONTROLLERS


def agent_options(spec: str) -> dict[str, Any]:
    """The env options the agent was trained with ({} for a scripted controller)."""
    return {} if is_controller(spec) else dict(env_options_for(spec))


def agent_name(spec: str) -> str:
    """A name for output folders and labels, distinct for distinct models of one folder:
    a controller's name; ``model.zip`` by its folder (an agent or run folder); any other
    file of a run (``best_model.zip``, a checkpoint) as ``RUN-STEM``; else the file's stem."""
    if is_controller(spec):
        return str(spec)
    path = Path(spec).resolve()
    if path.stem == "model":
        return path.parent.name or "model"
    run_config = find_run_config(path)
    if run_config is not None:
        return f"{run_config.parent.name}-{path.stem}"
    return path.stem


def training_wind_range(spec: str) -> tuple[float, float] | None:
    """The winds the agent was trained in, m/s: its curriculum's span (run config), the
    range an exported policy records, else its env's ``wind_range_mps``; None for a
    controller or a model without run config."""
    if is_controller(spec):
        return None
    if is_onnx(spec):
        policy = OnnxPolicy(spec)
        stored = policy.metadata.get("training_wind_range_mps") or policy.env_options.get("wind_range_mps")
        return None if stored is None else (float(stored[0]), float(stored[1]))
    cfg_path = find_run_config(spec)
    if cfg_path is None:
        return None
    cfg = load_config(cfg_path)
    return (min(s.u_min for s in cfg.curriculum), max(s.u_max for s in cfg.curriculum))


def check_winds(
    winds_mps: Sequence[float], spec: str | None = None, option: str = "--wind-mps", say: Say | None = None
) -> list[float]:
    """Winds to fly, as floats: each finite and within what the gliders can fly
    (:data:`~thermalsoar.envs.starts.MAX_WIND_MPS`), distinct (a repeated wind
    would fly the same seeded episodes twice and overwrite or inflate its results), with
    one warning for those outside the agent's training range."""
    import math

    winds = []
    for u in winds_mps:
        if isinstance(u, bool) or not isinstance(u, (int, float)) or not math.isfinite(u) or abs(u) > MAX_WIND_MPS:
            raise ConfigError(
                f"{option} must be wind speeds in [-{MAX_WIND_MPS:g}, {MAX_WIND_MPS:g}] m/s "
                f"(stronger winds blow these gliders out of any thermal), got {u!r}"
            )
        winds.append(float(u))
    if not winds:
        raise ConfigError(f"{option}: give at least one wind speed")
    keys = [round(u * 1000) for u in winds]  # the resolution of the episode seeds and file names
    repeated = sorted({u for u, k in zip(winds, keys) if keys.count(k) > 1})
    if repeated:
        raise ConfigError(
            f"{option} names a wind speed twice ({', '.join(f'{u:g}' for u in repeated)} m/s; "
            "winds are told apart to 0.001 m/s)"
        )
    trained = training_wind_range(spec) if spec is not None else None
    if trained is not None:
        outside = [u for u in winds if not trained[0] - 1e-9 <= u <= trained[1] + 1e-9]
        if outside:
            (say or _say)(
                f"warning: {agent_name(str(spec))} was trained in winds of {trained[0]:g}-{trained[1]:g} "
                f"m/s; u = {', '.join(f'{u:g}' for u in outside)} m/s lies outside that range"
            )
    return winds


def _value(value: Any) -> str:
    return repr(list(value) if isinstance(value, tuple) else value)


def world_options(
    spec: str,
    *,
    plant: str | None = None,
    overrides: Mapping[str, Any] | None = None,
    protocol: Mapping[str, Any] | None = None,
    say: Say | None = None,
) -> dict[str, Any]:
    """The env options to fly ``spec`` with: the agent's own, the command's ``protocol``
    (silently), then a plant switch and the command line's ``overrides``, reported in one
    line through ``say`` (default: stdout) when they change anything.

    Returns the agent's options plus every option the result resolves differently, so
    the env built from them is the reported one; unknown or out-of-range options raise
    ConfigError naming them.
    """
    own_options = agent_options(spec)
    overrides = dict(overrides or {})
    plant = plant or overrides.pop("plant", None)
    overrides.pop("plant", None)
    asked = {**own_options, **dict(protocol or {}), **({} if plant is None else {"plant": plant}), **overrides}
    if is_controller(spec):  # no world of its own: the options as asked
        EnvConfig().replace(**asked)  # validate, naming the option
        return asked
    own = EnvConfig().replace(**own_options)
    base = own.replace(**dict(protocol or {}))
    flown, lost = base, {}
    if plant is not None and plant != base.plant:
        flown = base.replace(plant=plant, observed_velocity=base.observed_velocity, plant_options={})
        lost = {
            k: getattr(base, k)
            for k in PLANT_BOUND
            if getattr(base, k) not in (None, {}) and getattr(flown, k) != getattr(base, k) and k not in overrides
        }
    if overrides:
        flown = flown.replace(**overrides)
    changed = flown.differences(base)
    if changed:
        text = ", ".join(f"{k}={_value(new)} (its own: {_value(old)})" for k, (old, new) in changed.items())
        line = f"note: {agent_name(spec)} flies with {text}"
        if lost:
            kept = ", ".join(f"{k}={_value(v)}" for k, v in lost.items())
            line += f"; the {flown.plant} plant cannot keep its {kept}"
        (say or _say)(line)
    if flown.plant != base.plant:  # what the old plant's glider, formulation and constructor took goes
        asked = {k: v for k, v in asked.items() if k not in PLANT_BOUND or k in overrides}
    return options_giving(flown, asked)


def options_giving(config: EnvConfig, start: Mapping[str, Any]) -> dict[str, Any]:
    """``start`` plus whatever options an env built from them (``EnvConfig().replace``,
    which resolves some options from others: the observed velocity from the formulation)
    needs to be ``config``."""
    options = dict(start)
    for _ in range(3):
        missing = config.differences(EnvConfig().replace(**options))
        if not missing:
            return options
        options.update({k: new for k, (_, new) in missing.items()})
    raise ConfigError(f"cannot express the env config as options (still differing in {sorted(missing)})")


#: a number in scientific notation without a decimal point, which YAML 1.1 leaves a string
_SCIENTIFIC = re.compile(r"^[+-]?(\d+\.?\d*|\.\d+)[eE][+-]?\d+$")


def parse_env_overrides(items: Sequence[str] | None, option: str = "--env") -> dict[str, Any]:
    """``KEY=VALUE`` items (values in YAML) as env options; bad items raise ConfigError."""
    import yaml

    options: dict[str, Any] = {}
    for item in items or ():
        key, sep, value = item.partition("=")
        if not sep or not key:
            raise ConfigError(f"{option} expects KEY=VALUE, got {item!r}")
        try:
            parsed = yaml.safe_load(value)
        except yaml.YAMLError as exc:
            raise ConfigError(f"{option} {key}: {value!r} is not a YAML value ({' '.join(str(exc).split())})") from None
        if isinstance(parsed, str) and _SCIENTIFIC.match(parsed):  # YAML 1.1 reads 1e-5 (no dot) as a string
            parsed = float(parsed)
        options[key] = tuple(parsed) if isinstance(parsed, list) else parsed
    return options


def default_folder(spec: str, env_options: dict[str, Any], *suffixes: str) -> Path:
    """``runs/evaluate/AGENT[-on-PLANT][-SUFFIX]``: the agent's name, and the plant when it
    is not the agent's own, so evaluations of one agent in two worlds never share a folder."""
    own = EnvConfig().replace(**agent_options(spec)).plant
    flown = EnvConfig().replace(**env_options).plant
    return default_out("evaluate", agent_name(spec), "" if flown == own else f"on-{flown}", *suffixes)

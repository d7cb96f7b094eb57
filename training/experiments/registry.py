"""Experiments as data: variants of a base config, an evaluation, and the paper's claims.

An :class:`Experiment` names a base training config (a plain mapping, as in a YAML file)
and its :class:`Variant` s, each a set of overrides of that base; the ``env`` and
``algorithm`` sections are merged key by key, every other field is replaced. A variant
becomes a validated :class:`~thermalsoar.training.config.TrainConfig` only through
:func:`job_config`, which also sizes the run: for ``sim_s`` simulated seconds (exactly that
many env steps, so a job flies the same whatever the machine's speed, with any wall-clock
budget only a cap), or for a wall-clock budget:

- the learner recipe has a reference rate (simulated seconds per wall-clock second of one
  job on one core, measured on the project's 2-core machine, :data:`REFERENCE_RATE`), so a
  budget of S seconds is expected to fly ``S x rate`` simulated seconds;
- curriculum stages keep their proportions and are scaled to that expectation (the last
  stage never ends, so a faster machine spends longer in it, a slower one less);
- ``total_steps`` is the expectation times :data:`HEADROOM`: the wall clock, not the step
  count, ends a run (equal wall-clock comparisons), while a linearly decaying learning rate
  still decays over about the expected run;
- checkpoints every tenth of the expected run (a killed job loses at most that), and the
  replay buffer no larger than the run can fill (a buffer that never wraps behaves the same
  whatever its size; a smaller one keeps checkpoints small).

Experiments that evaluate one trained agent without training (``trains=False``) put their
changes in ``eval_env``: env options applied at evaluation only.
"""

from __future__ import annotations

import copy
import math
import re
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import TYPE_CHECKING, Any

import yaml

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.scenarios import scenario_options
from thermalsoar.training.config import TrainConfig, from_dict
from thermalsoar.training.policies.policy import env_options_for

if TYPE_CHECKING:
    from thermalsoar.training.experiments.claims import Measured, Verdict

CONFIG_DIR = Path(__file__).resolve().parent.parent / "configs"
AGENT_DIR = Path(__file__).resolve().parent.parent / "agents"
#: the shipped JSBSim agents: trained in a drifting thermal (the paper's), and fine-tuned in
#: a ground-anchored one
JSBSIM_AGENT = AGENT_DIR / "jsbsim_vulture" / "model.zip"
JSBSIM_ANCHORED_AGENT = AGENT_DIR / "jsbsim_anchored" / "model.zip"
#: simulated seconds per wall-clock second of one JSBSim job on one core (8 FDMs in the learner's
#: process, jsbsim_ppo.yaml's PPO): 440-560 measured by the actions-jsbsim jobs with the
#: project's 2 cores shared by two jobs, against the point mass's 10,000
JSBSIM_REFERENCE_RATE = {"ppo": 400.0}

#: simulated seconds per wall-clock second of one job on one core, by learner. PPO: the
#: CPU-tuned batched recipe of ppo.yaml (configs/README.md measured 12,000 with a core
#: free); the off-policy learners make one 200-200 gradient step per env step (7-11 ms).
REFERENCE_RATE = {"ppo": 10_000.0, "ddpg": 100.0, "td3": 120.0, "sac": 80.0}
#: the most an off-policy learner on batched envs flies, simulated s per wall-clock s (DDPG
#: with 200-200 networks, 64 envs, a gradient step per 32 decisions: 2,700 per CPU second)
OFF_POLICY_RATE_CAP = 2_700.0
HEADROOM = 1.5
CHECKPOINTS_PER_RUN = 10
#: where ``experiment`` writes by default (the committed results are in training/experiments)
DEFAULT_OUT = Path("runs") / "experiments"
_NAME = re.compile(r"^[a-z0-9][a-z0-9_.-]*$")


@dataclass(frozen=True)
class Variant:
    """One arm of an experiment.

    ``overrides``: changes to the base training config; ``eval_env``: env options used
    only when evaluating (robustness studies of one agent); ``params``: the values the
    figures put on their axes (e.g. ``{"memory": 3}``).
    """

    name: str
    label: str
    overrides: Mapping[str, Any] = field(default_factory=dict)
    eval_env: Mapping[str, Any] = field(default_factory=dict)
    params: Mapping[str, Any] = field(default_factory=dict)


@dataclass(frozen=True)
class Claim:
    """A finding of the paper (``paper``), how it is tested here (``test``, with its
    thresholds) and the test itself, on the measured results."""

    paper: str
    test: str
    check: Callable[[Measured], Verdict]


@dataclass(frozen=True)
class Experiment:
    name: str
    title: str
    #: where the paper shows it, e.g. "Fig. 4"
    figure: str
    summary: str
    variants: tuple[Variant, ...]
    #: wind speeds of the evaluation, m/s
    winds: tuple[float, ...]
    claims: tuple[Claim, ...]
    #: names of figure functions in :mod:`.plots`
    figures: tuple[str, ...]
    base: Callable[[], dict[str, Any]]
    #: evaluation episodes per wind speed and model (the paper: 100; 20 for Fig. 6)
    episodes: int = 100
    #: the wind of the learning-curve episodes, m/s
    curve_wind_mps: float = 3.0
    trains: bool = True
    #: for experiments without training: the model they evaluate (path from the repository root)
    model: str | None = None
    #: for experiments without training: the agent ``--plant jsbsim`` evaluates instead
    #: (default: :func:`jsbsim_model`'s choice)
    jsbsim_model: str | None = None
    #: deviations from the paper and other things a reader must know, one sentence each
    notes: tuple[str, ...] = ()
    #: an experiment with its own protocol instead of the variants' evaluation table (tracks):
    #: ``run(experiment, out, **options) -> results``, or None (a dry run); the CLI calls it
    #: in place of :func:`.runner.plan` and :func:`.runner.run`
    run: Callable[..., dict[str, Any] | None] | None = None
    #: save the policy at every learning-curve point (``RUN/snapshots/``, :mod:`.curve`)
    snapshots: bool = False
    #: training on JSBSim (``--plant jsbsim``, :func:`on_jsbsim`): None where it is offered,
    #: else why not
    jsbsim_training: str | None = None
    #: the default training budget of each job, simulated seconds (None: a wall-clock
    #: default); where measured, one at which the nominal variant's learning curve is flat
    sim_s: float | None = None
    #: an analysis of each finished job, ``"module:function"`` called as
    #: ``function(job, run_dir, env_options) -> dict`` after the evaluation; its result goes
    #: into the job's result as ``analysis`` (the clusters experiment's, :mod:`.clusters`)
    analysis: str | None = None

    def __post_init__(self) -> None:
        names = [v.name for v in self.variants]
        if not names:
            raise ConfigError(f"experiment {self.name!r} has no variants")
        if len(set(names)) != len(names):
            raise ConfigError(f"experiment {self.name!r} has duplicate variant names {names}")
        for n in [self.name, *names]:
            if not _NAME.match(n):
                raise ConfigError(f"experiment/variant name {n!r} must be lower case letters, digits, '_.-'")
        if not self.winds or any(not (0.0 <= u <= 20.0) for u in self.winds):
            raise ConfigError(f"experiment {self.name!r}: winds must be in [0, 20] m/s, got {self.winds}")
        if not self.trains and self.model is None:
            raise ConfigError(f"experiment {self.name!r} does not train, so it needs a model to evaluate")

    def variant(self, name: str) -> Variant:
        for v in self.variants:
            if v.name == name:
                return v
        raise ConfigError(f"experiment {self.name!r} has no variant {name!r}; it has {[v.name for v in self.variants]}")


# -- base configs ----------------------------------------------------------------------------------
def shown_path(path: str | Path | None) -> str | None:
    """A path as results files show it: relative to the working directory (the project's
    root, where the command runs) when it lies below it, so no machine's folders end up
    in committed results."""
    if path is None:
        return None
    p = Path(path)
    try:
        return p.resolve().relative_to(Path.cwd().resolve()).as_posix()
    except ValueError:
        return p.name if p.is_absolute() else p.as_posix()


def load_recipe(name: str) -> dict[str, Any]:
    """The shipped training config ``configs/NAME.yaml``, validated, as a full mapping."""
    path = CONFIG_DIR / f"{name}.yaml"
    if not path.is_file():
        raise ConfigError(f"no training config {path.name} in {CONFIG_DIR}")
    return from_dict(yaml.safe_load(path.read_text())).to_dict()


def learner(name: str) -> dict[str, Any]:
    """The learner of a shipped config (``n_envs``, ``vec_env`` and the whole algorithm
    section), so a variant can swap learners without inheriting the base's settings."""
    cfg = load_recipe(name)
    return {"n_envs": cfg["n_envs"], "vec_env": cfg["vec_env"], "algorithm": cfg["algorithm"]}


def paper_base() -> dict[str, Any]:
    """The paper's nominal problem: ``paper.yaml`` (its formulation, reset, reward terms and
    wind curriculum) with the fast PPO learner of ``quickstart.yaml`` (128 batched envs,
    minibatch 4,096, 5 epochs, 64-64 networks starting at an action spread of 0.14).

    Why not ``ppo.yaml``'s 200-200 networks (the paper's size): on one core they cost about
    2.4x as much per simulated second and, measured from scratch on this task, had not left
    the ground (every monitored episode sinking, eta -0.3) after 8e5 s, where the fast learner
    soars (eta >= 0.8 at u = 3, every episode stable) after 0.9-1.5e6 s; the claims are about
    rewards, state, memory and curriculum, which a converged small network tests and an
    unconverged large one does not (training/configs/README.md)."""
    return merge(load_recipe("paper"), learner("quickstart"))


def merge(base: Mapping[str, Any], overrides: Mapping[str, Any]) -> dict[str, Any]:
    """``base`` with ``overrides``: ``env`` and ``algorithm`` key by key, the rest replaced."""
    out = copy.deepcopy(dict(base))
    for key, value in overrides.items():
        if key in ("env", "algorithm") and isinstance(value, Mapping):
            out[key] = {**out.get(key, {}), **copy.deepcopy(dict(value))}
        else:
            out[key] = copy.deepcopy(value)
    return out


#: the plants an experiment runs on (``--plant``)
EXPERIMENT_PLANTS = ("pointmass", "jsbsim")


def check_plant(plant: str) -> str:
    """``plant`` if an experiment can run on it, else a ConfigError naming ``--plant``."""
    if plant not in EXPERIMENT_PLANTS:
        raise ConfigError(f"--plant must be one of {list(EXPERIMENT_PLANTS)}, got {plant!r}")
    return plant


def agent_for(experiment: Experiment, plant: str, model: str | None) -> str | None:
    """The agent an experiment evaluates: ``model`` if given; on JSBSim, for an experiment
    without training, its JSBSim agent (:func:`jsbsim_model`); else None (its default)."""
    if model is None and check_plant(plant) == "jsbsim" and not experiment.trains:
        return jsbsim_model(experiment)
    return model


def jsbsim_model(experiment: Experiment) -> str:
    """The JSBSim agent an experiment without training evaluates with ``--plant jsbsim``.

    Its own ``jsbsim_model`` if it names one; else the ground-anchored agent where the
    experiment flies an anchored thermal (its model was trained in one, or a variant
    evaluates in one), since only that agent learnt to hold against the wind; else the
    drifting-thermal ``jsbsim_vulture``, which flies the paper's problem. Raises
    ConfigError for an experiment that trains (it trains on JSBSim instead, :func:`on_jsbsim`).
    """
    if experiment.trains:
        raise ConfigError(f"experiment {experiment.name!r} trains its own agents: it has no agent to evaluate")
    if experiment.jsbsim_model is not None:
        return experiment.jsbsim_model
    drifts = [env_options_for(experiment.model).get("thermal_drift")] if experiment.model else []
    drifts += [v.eval_env.get("thermal_drift") for v in experiment.variants]
    return str(JSBSIM_ANCHORED_AGENT if "anchored" in drifts else JSBSIM_AGENT)


def on_jsbsim(data: Mapping[str, Any]) -> dict[str, Any]:
    """A point-mass experiment's training config flown on the JSBSim glider instead.

    What the experiment varies stays: reward terms, observation, memory, actions,
    curriculum, start and episode. What belongs to the plant changes: the plant (its
    vulture-like glider; the point mass's ``dynamics`` and glider go, JSBSim's moving air
    is the "air" formulation), AoA commands within +-20 deg (jsbsim_ppo.yaml: its wing
    stalls near 30), and the learner, jsbsim_ppo.yaml's PPO with 8 FDMs in the job's one
    process (a job has one CPU).
    """
    recipe = load_recipe("jsbsim_ppo")
    out = merge(data, {"plant": "jsbsim", "n_envs": recipe["n_envs"], "vec_env": "dummy"})
    out["algorithm"] = copy.deepcopy(recipe["algorithm"])
    env = {k: v for k, v in out.get("env", {}).items() if k not in ("dynamics", "glider", "observed_velocity")}
    env["alpha_limit_deg"] = recipe["env"]["alpha_limit_deg"]
    out["env"] = env
    return out


def scenario_env(scenario: str | None, plant: str = "pointmass") -> dict[str, Any]:
    """The env options a named scenario (:mod:`thermalsoar.envs.scenarios`) adds to every
    job: its atmosphere, and on the point mass the air-relative formulation (a physical
    question is asked of physical equations) with the vulture glider, the point-mass twin
    of the JSBSim aircraft, so that the policies it trains are flown on JSBSim as the same
    aircraft (``--fly-on jsbsim``); {} for None."""
    if scenario is None:
        return {}
    env = scenario_options(scenario)
    if check_plant(plant) == "pointmass":
        env.update(dynamics="air", observed_velocity=None, glider="vulture")
    return env


def folder_name(
    experiment: str, plant: str = "pointmass", scenario: str | None = None, fly_on: str | None = None
) -> str:
    """An experiment's output folder name, for one setting: ``NAME``, ``NAME-jsbsim``
    (trained on JSBSim), ``NAME[-jsbsim]-SCENARIO`` (in a named scenario), and
    ``...-on-PLANT`` (policies trained in the folder without it, flown on PLANT by
    ``--fly-on``). The command line, the reports' Reproduce lines and the overview all
    name folders by it."""
    return (
        experiment
        + ("-jsbsim" if plant == "jsbsim" else "")
        + (f"-{scenario}" if scenario else "")
        + (f"-on-{fly_on}" if fly_on else "")
    )


def variant_dict(
    experiment: Experiment, variant: Variant, plant: str = "pointmass", scenario: str | None = None
) -> dict[str, Any]:
    """The variant's training config as a mapping, before any budget sizing; on JSBSim
    through :func:`on_jsbsim` (a ConfigError where the experiment does not offer it); in a
    named ``scenario`` with its env options over the variant's."""
    data = merge(experiment.base(), variant.overrides)
    extra = scenario_env(scenario, plant)
    if extra:
        data = merge(data, {"env": extra})
    if check_plant(plant) == "pointmass":
        return data
    if experiment.jsbsim_training is not None:
        raise ConfigError(f"experiment {experiment.name!r} does not train on JSBSim: {experiment.jsbsim_training}")
    return on_jsbsim(data)


def reference_rate(data: Mapping[str, Any], rate_scale: float = 1.0) -> float:
    """Expected simulated seconds per wall-clock second of one job of this config."""
    if not (rate_scale > 0 and math.isfinite(rate_scale)):
        raise ConfigError(f"rate scale must be a positive number, got {rate_scale}")
    algorithm = data.get("algorithm", {})
    algo = algorithm.get("name", "ddpg")
    rates = JSBSIM_REFERENCE_RATE if data.get("plant") == "jsbsim" else REFERENCE_RATE
    if algo not in rates:
        raise ConfigError(f"no reference rate for {algo} on {data.get('plant')}: it has {sorted(rates)}")
    rate = rates[algo]
    if algo != "ppo" and data.get("plant") != "jsbsim":
        # an off-policy learner's cost is its gradient steps: the rate grows with the decisions
        # per gradient step (n_envs x train_freq / gradient_steps) until the envs cost more
        per_update = (
            int(data.get("n_envs", 1))
            * int(algorithm.get("train_freq", 1))
            / max(int(algorithm.get("gradient_steps", 1)), 1)
        )
        rate = min(rate * max(per_update, 1.0), OFF_POLICY_RATE_CAP)
    return rate * rate_scale


def sized(
    data: Mapping[str, Any], budget_s: float | None, rate_scale: float = 1.0, sim_s: float | None = None
) -> dict[str, Any]:
    """A config mapping sized for ``sim_s`` simulated seconds of training (exactly that many
    env steps, whatever the machine's speed) or, without it, for ``budget_s`` of wall-clock
    training (module docstring)."""
    out = copy.deepcopy(dict(data))
    rate = reference_rate(out, rate_scale)
    if sim_s is not None:
        if not (sim_s > 0 and math.isfinite(sim_s)):
            raise ConfigError(f"--sim-s must be a positive number of simulated seconds, got {sim_s}")
        decision_s = float(out.get("env", {}).get("decision_s", 1.0))
        expected = max(1, round(sim_s / decision_s))
        total_steps = expected
    else:
        if budget_s is None or not (budget_s > 0 and math.isfinite(budget_s)):
            raise ConfigError(f"budget must be a positive number of seconds, got {budget_s}")
        expected = max(1, round(budget_s * rate))
        total_steps = max(1, math.ceil(expected * HEADROOM))
    stages = out["curriculum"]
    total = sum(int(s["steps"]) for s in stages)
    out["curriculum"] = [{**s, "steps": max(1, round(int(s["steps"]) * expected / total))} for s in stages]
    out["total_steps"] = total_steps
    out["checkpoint_every"] = max(1, expected // CHECKPOINTS_PER_RUN)
    if out.get("algorithm", {}).get("name", "ddpg") != "ppo":
        out["algorithm"] = {
            **out["algorithm"],
            "buffer_size": min(int(out["algorithm"]["buffer_size"]), out["total_steps"]),
        }
    out["monitor"] = None  # the experiment's own learning curve replaces it (curve.py)
    return out


def job_config(
    experiment: Experiment,
    variant: Variant,
    seed: int,
    budget_s: float | None,
    rate_scale: float = 1.0,
    plant: str = "pointmass",
    sim_s: float | None = None,
    scenario: str | None = None,
) -> TrainConfig:
    """The validated config of one training job (a ConfigError names a bad override)."""
    data = sized(variant_dict(experiment, variant, plant, scenario), budget_s, rate_scale, sim_s)
    data.update(name=f"{experiment.name}-{variant.name}-s{seed}", seed=int(seed))
    try:
        return from_dict(data)
    except ConfigError as exc:
        raise ConfigError(f"experiment {experiment.name!r}, variant {variant.name!r}: {exc}") from None

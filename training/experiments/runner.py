"""Run an experiment: plan its jobs, fan them out, collect their results, write the report.

Jobs (one per variant and seed) run as Ray Tune trials of one CPU each (:mod:`.engine`):
on a local Ray instance started with one slot per available core, or on an existing
cluster (``address``; every node needs this package installed, and resuming needs ``out``
on a filesystem all nodes see). Tune's trial logs go to ``OUT/runs/tune/``. Without Ray, or
with ``address="local"``, the same jobs run in a local process pool. Finished jobs (their
``result.json`` exists) are not run again, so rerunning a command after a kill continues
where it stopped; the report is rewritten from every finished job each time.
"""

from __future__ import annotations

import math
import time
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.experiments import policies
from thermalsoar.training.experiments.engine import available_cores, fan_out, tune_storage
from thermalsoar.training.experiments.job import RESULT_NAME, run_job
from thermalsoar.training.experiments.policies import run_folder
from thermalsoar.training.experiments.registry import (
    DEFAULT_OUT,
    EXPERIMENT_PLANTS,
    Experiment,
    agent_for,
    folder_name,
    job_config,
    reference_rate,
    scenario_env,
    shown_path,
    variant_dict,
)
from thermalsoar.training.policies.agent_world import world_options
from thermalsoar.training.policies.policy import env_options_for

#: wall-clock seconds per evaluation step of one job (policy + env on one core, the 200-200
#: PPO policy: 1.9 ms measured with both cores shared by four processes), and the start-up of a
#: job (imports, env, model)
EVAL_S_PER_STEP = 1.5e-3
#: what a JSBSim step adds (120 FDM steps of 1/120 s, configs/README.md)
JSBSIM_S_PER_STEP = 1.4e-3
JOB_START_S = 8.0
CURVE_POINTS = 20
CURVE_EPISODES = 5


@dataclass
class Plan:
    """The jobs of one command: those still to run and the results already there."""

    experiment: Experiment
    out: Path
    seeds: int
    #: wall-clock training seconds per job: the budget, or with ``sim_s`` a cap (None: none)
    budget_s: float | None
    episodes: int
    #: "pointmass", or "jsbsim": an experiment without training evaluating a JSBSim agent
    plant: str = "pointmass"
    #: simulated seconds of training per job (None: sized by the wall clock)
    sim_s: float | None = None
    #: expected simulated seconds per wall-clock second of one job (for the estimate)
    rate: float = math.inf
    #: a named scenario (thermalsoar.envs.scenarios) every job trains and flies in, or None
    scenario: str | None = None
    #: the plant the policies of an earlier run of this experiment are flown on, untrained
    #: again (``--fly-on``), and the folder whose ``policies/`` they come from; None: train
    fly_on: str | None = None
    policies_from: Path | None = None
    pending: list[dict[str, Any]] = field(default_factory=list)
    finished: list[dict[str, Any]] = field(default_factory=list)

    def train_estimate_s(self) -> float:
        """Expected wall-clock training time of one job."""
        if not self.experiment.trains or self.fly_on is not None:
            return 0.0
        if self.sim_s is None:
            return float(self.budget_s)
        return min(self.sim_s / self.rate, self.budget_s if self.budget_s is not None else math.inf)

    def estimate_s(self, workers: int) -> float:
        """Wall-clock time the pending jobs should take on ``workers`` parallel slots."""
        if not self.pending:
            return 0.0
        episode_s = 200.0
        train = self.train_estimate_s()
        flown = self.fly_on or self.plant
        step_s = EVAL_S_PER_STEP + (JSBSIM_S_PER_STEP if flown == "jsbsim" else 0.0)
        evaluation = self.episodes * len(self.experiment.winds) * episode_s * step_s
        return math.ceil(len(self.pending) / max(1, workers)) * (train + evaluation + JOB_START_S)


def plan(
    experiment: Experiment,
    out: Path,
    *,
    seeds: int = 3,
    budget_s: float | None = 300.0,
    episodes: int | None = None,
    variants: Sequence[str] | None = None,
    rate_scale: float = 1.0,
    model: str | None = None,
    eval_seed: int = 0,
    curve_points: int = CURVE_POINTS,
    curve_episodes: int = CURVE_EPISODES,
    plant: str = "pointmass",
    sim_s: float | None = None,
    scenario: str | None = None,
    fly_on: str | None = None,
    policies_from: Path | None = None,
    snapshots: bool = False,
) -> Plan:
    """The jobs of ``experiment`` with these settings; configs are validated here, before
    anything starts, so a bad override fails in the first second.

    ``sim_s``: train every job for exactly this many simulated seconds (``budget_s`` is
    then a wall-clock cap, or None for none); without it ``budget_s`` sizes the jobs by
    the learner's reference rate. A folder whose finished jobs were trained for another
    budget is refused (their results would be reported as this budget's).

    ``plant="jsbsim"``: an experiment without training evaluates the JSBSim agent of
    :func:`~.registry.jsbsim_model` (or ``model``, which must be a JSBSim one); a training
    experiment trains its variants on JSBSim (:func:`~.registry.on_jsbsim`), or a
    ConfigError says why it does not.

    ``fly_on``: train nothing; fly each variant's and seed's final policy from
    ``policies_from/policies/`` (an earlier run of the same experiment, settings and
    scenario: the folder it wrote, or its committed copy) on that plant, in the same
    scenario, each job one evaluation; the report then tests the claims on those flights.
    A missing policy is a ConfigError naming the file and the command that makes it.

    ``snapshots``: also save the policy at every learning-curve point (``RUN/snapshots/``),
    so convergence can be judged afterwards at every wind speed, not only the curve's one
    (the experiments with an analysis of their snapshots save them anyway)."""
    import json

    if seeds < 1:
        raise ConfigError(f"--seeds must be >= 1, got {seeds}")
    episodes = experiment.episodes if episodes is None else int(episodes)
    if episodes < 1:
        raise ConfigError(f"--episodes must be >= 1, got {episodes}")
    if curve_points < 1 or curve_episodes < 1:
        raise ConfigError("curve points and episodes must be >= 1")
    model = agent_for(experiment, plant, model)  # checks the plant
    if plant == "jsbsim" and not experiment.trains:
        trained_on = env_options_for(model).get("plant", "pointmass")
        if trained_on != "jsbsim":
            raise ConfigError(
                f"--plant jsbsim evaluates a JSBSim agent; {shown_path(model)} was trained on {trained_on!r} "
                "(fly a point-mass agent on JSBSim with 'thermalsoar evaluate MODEL --plant jsbsim')"
            )
    chosen = [experiment.variant(v) for v in variants] if variants else list(experiment.variants)
    out = Path(out).resolve()
    if fly_on is None and sim_s is None and budget_s is None:
        raise ConfigError("give a training budget: --sim-s (simulated seconds) or --budget-s (wall clock)")
    if budget_s is not None and not (budget_s > 0 and math.isfinite(budget_s)):
        raise ConfigError(f"--budget-s must be a positive number of seconds, got {budget_s}")
    if sim_s is not None and not (sim_s > 0 and math.isfinite(sim_s)):
        raise ConfigError(f"--sim-s must be a positive number of simulated seconds, got {sim_s}")
    p = Plan(
        experiment,
        out,
        seeds if experiment.trains else 1,
        None if budget_s is None else float(budget_s),
        episodes,
        plant,
        None if sim_s is None else float(sim_s),
        scenario=scenario,
    )
    extra_env = scenario_env(scenario, plant)  # also checks the name
    fly_env: dict[str, Any] = {}
    if fly_on is not None:
        p.fly_on, p.policies_from, fly_env = _flown_policies(experiment, fly_on, policies_from, plant, scenario)
    if experiment.trains and chosen:
        p.rate = reference_rate(variant_dict(experiment, chosen[0], plant, scenario), rate_scale)
    for variant in chosen:
        for seed in range(p.seeds):
            run = run_folder(out, variant.name, seed) if experiment.trains else out / "runs" / variant.name / "eval"
            job: dict[str, Any] = {
                "experiment": experiment.name,
                "variant": variant.name,
                "seed": seed,
                "budget_s": p.budget_s,
                "sim_s": p.sim_s,
                "run_dir": str(run),
                "episodes": episodes,
                "winds": list(experiment.winds),
                "eval_seed": eval_seed,
                # a training job's env (scenario included) comes from its config
                "eval_env": dict(variant.eval_env) if experiment.trains else {**extra_env, **variant.eval_env},
                "config": None,
                "model": None,
                "curve": {
                    "interval_s": p.train_estimate_s() / curve_points,
                    "interval_steps": None if p.sim_s is None else max(1, round(p.sim_s / curve_points)),
                    "episodes": curve_episodes,
                    "wind_mps": experiment.curve_wind_mps,
                    "snapshots": experiment.snapshots or snapshots,
                },
                "analysis": experiment.analysis,
            }
            if p.fly_on is not None and p.policies_from is not None:
                policy = p.policies_from / policies.FOLDER / policies.file_name(variant.name, seed)
                if not policy.is_file():
                    raise ConfigError(
                        f"{shown_path(policy)} does not exist: --fly-on flies the policies of a finished run of "
                        f"'thermalsoar experiment {experiment.name}' with the same settings and --seeds >= {seed + 1} "
                        f"(--policies-from names its folder)"
                    )
                # the policy's own world moved to the plant (its glider, sensors and actions kept),
                # in the scenario's atmosphere there; the variant's evaluation changes on top
                job.update(
                    model=str(policy.resolve()),
                    budget_s=None,
                    sim_s=None,
                    eval_env=dict(variant.eval_env),
                    env_options=world_options(str(policy), plant=p.fly_on, overrides=fly_env, say=lambda _: None),
                )
            elif experiment.trains:
                job["config"] = job_config(
                    experiment, variant, seed, p.budget_s, rate_scale, plant, p.sim_s, scenario
                ).to_dict()
            else:
                job["model"] = str(Path(model or experiment.model).resolve())
                if p.fly_on is not None:  # the one agent flown on the other plant, in its own world there
                    job.update(
                        eval_env=dict(variant.eval_env),
                        env_options=world_options(job["model"], plant=p.fly_on, overrides=fly_env, say=lambda _: None),
                    )
            if (run / RESULT_NAME).is_file():
                try:
                    old = json.loads((run / RESULT_NAME).read_text())
                except ValueError:
                    old = None
                if not isinstance(old, dict) or "evaluation" not in old:
                    raise ConfigError(
                        f"{shown_path(run / RESULT_NAME)} is not a complete job result; remove it to run that job again"
                    )
                if (
                    experiment.trains
                    and p.fly_on is None
                    and (old.get("sim_s"), old.get("budget_s")) != (p.sim_s, p.budget_s)
                ):
                    raise ConfigError(
                        f"{shown_path(run)} was trained for sim_s={old.get('sim_s')}, budget_s={old.get('budget_s')}, "
                        f"not sim_s={p.sim_s}, budget_s={p.budget_s}: give another --out (or the same budget)"
                    )
                p.finished.append(old)
            else:
                p.pending.append(job)
    return p


def _flown_policies(
    experiment: Experiment, fly_on: str, policies_from: Path | None, plant: str, scenario: str | None
) -> tuple[str, Path | None, dict[str, Any]]:
    """``--fly-on``'s plant, the folder its policies come from (None for an experiment
    that flies one agent, its ``--model``), and the scenario's env options on that plant;
    ConfigErrors name the option."""
    if fly_on not in EXPERIMENT_PLANTS:
        raise ConfigError(f"--fly-on must be one of {list(EXPERIMENT_PLANTS)}, got {fly_on!r}")
    if fly_on == plant:
        raise ConfigError(f"--fly-on {fly_on}: the policies were trained on {plant} already; name another plant")
    if not experiment.trains:  # its one agent (--model) flown on the plant
        if policies_from is not None:
            raise ConfigError(
                f"--policies-from names a training experiment's policies; {experiment.name} flies one "
                "agent: give it with --model"
            )
        return fly_on, None, scenario_env(scenario, fly_on)
    source = (
        Path(policies_from)
        if policies_from is not None
        else DEFAULT_OUT / folder_name(experiment.name, plant, scenario)
    )
    if not (source / policies.FOLDER).is_dir():
        raise ConfigError(
            f"--policies-from {shown_path(source)} has no {policies.FOLDER}/ folder: run "
            f"'thermalsoar experiment {experiment.name}' with the same settings first, or name its "
            "committed folder"
        )
    return fly_on, source.resolve(), scenario_env(scenario, fly_on)


# -- one command -----------------------------------------------------------------------------------
def _previous_run(out: Path) -> dict[str, Any]:
    """How the jobs in ``out`` were run (backend, slots, wall-clock), from its results.json,
    so a rerun that only redraws the report does not claim they took 0 s on no backend."""
    import json

    try:
        old = json.loads((out / "results.json").read_text())
    except (OSError, ValueError):
        return {}
    return {k: old[k] for k in ("backend", "workers", "command_wall_s") if k in old}


def run(
    p: Plan, *, address: str | None = None, workers: int | None = None, log: Callable[[str], None] = print
) -> dict[str, Any]:
    """Run the plan's pending jobs and write the report; returns the report's results."""
    # lazy: load Stable-Baselines3, which importing this module does not need
    from thermalsoar.training.experiments import report
    from thermalsoar.training.learn.callbacks import write_atomic

    workers = workers or available_cores()
    exp = p.experiment
    log(
        f"experiment {exp.name}: {len(p.pending)} job(s) to run, {len(p.finished)} already finished; "
        f"{workers} slot(s), about {p.estimate_s(workers) / 60:.1f} min"
    )
    finished = list(p.finished)
    failures: list[str] = []
    total = len(p.pending) + len(p.finished)
    t0 = time.monotonic()

    def done(job: dict[str, Any], result: dict[str, Any]) -> None:
        import json

        policies.receive(result, Path(job["run_dir"]))  # a remote worker's policy file
        path = Path(job["run_dir"]) / RESULT_NAME  # also written by the job; again for a remote worker's
        path.parent.mkdir(parents=True, exist_ok=True)
        write_atomic(path, lambda f: f.write_text(json.dumps(result, indent=1)))
        finished.append(result)
        table = result["evaluation"]["table"]
        eta = sum(r["eta_mean"] for r in table) / len(table)
        steps = (result.get("training") or {}).get("num_timesteps")
        trained = f", {steps:.3g} simulated s in {result['train_wall_s']:.0f} s" if steps else ""
        log(
            f"  {job['variant']} seed {job['seed']}: eta {eta:+.3f}{trained}, evaluated in "
            f"{result['eval_wall_s']:.0f} s ({len(finished)}/{total})"
        )

    def failed(job: dict[str, Any], tb: str) -> None:
        failures.append(f"{job['variant']} seed {job['seed']}")
        log(f"  {job['variant']} seed {job['seed']} FAILED:\n{tb}")

    backend = fan_out(
        run_job,
        p.pending,
        address=address,
        workers=workers,
        on_result=done,
        on_error=failed,
        storage=tune_storage(p.out),
        name=exp.name,
    )
    from importlib.metadata import PackageNotFoundError, version

    try:
        made_with = version("thermalsoar")
    except PackageNotFoundError:  # run from a source tree that is not installed
        made_with = None
    meta = {
        "version": made_with,
        "budget_s": p.budget_s,
        "sim_s": p.sim_s,
        "scenario": p.scenario,
        "fly_on": p.fly_on,
        "policies_from": None if p.policies_from is None else shown_path(p.policies_from),
        "seeds": p.seeds,
        "episodes": p.episodes,
        "plant": p.plant,
        "backend": backend,
        "workers": workers,
        "command_wall_s": round(time.monotonic() - t0, 1),
        "failed": failures,
    }
    if not p.pending:  # a report redrawn from finished jobs: keep how they were run
        meta.update(_previous_run(p.out))
    results = report.write(exp, finished, p.out, meta)
    log(f"written to {p.out} ({len(failures)} failed)" if failures else f"written to {p.out}")
    return results

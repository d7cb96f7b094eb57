"""One job of an experiment: train one variant with one seed (or resume it), evaluate it.

A job is a plain mapping (it travels to Ray workers and pool processes) and its result
is a plain mapping too, also written to ``RUN/result.json``: the marker of a finished
job. Its run folder is a normal training run folder (``thermalsoar train --resume RUN``
works on it) plus ``curve.csv`` (:mod:`.curve`) and ``result.json``.

Resuming, in order:

- ``result.json`` exists: nothing to do, the stored result is returned;
- ``summary.json`` and ``model.zip`` exist: training finished, only the evaluation runs;
- ``checkpoints/state.json`` exists: the run was killed; it resumes from that checkpoint
  with the rest of its budget (its simulated seconds, or the wall-clock budget minus the
  training time recorded in the checkpoint);
- otherwise the folder (if any) holds nothing reusable and the run starts afresh.

A trained job exports its final policy (the deterministic actor alone, as ONNX) to
``RUN/policy.onnx`` before evaluating it, and returns its bytes with the result
(:mod:`.policies`).

An experiment with an ``analysis`` (the clusters experiment's, :mod:`.clusters`) runs it
after the evaluation, and its result goes into ``result.json`` as ``analysis``; with
``snapshots`` the learning curve also saves the policy at every point (:mod:`.curve`).

Once a job is finished its replay buffer is deleted: it is only needed to resume, and it
is most of the run folder's size.
"""

from __future__ import annotations

import json
import math
import shutil
import time
from pathlib import Path
from typing import Any

from thermalsoar.envs.config import EnvConfig
from thermalsoar.envs.errors import ConfigError, TrainingStoppedError
from thermalsoar.training.config import from_dict, load_config, save_config
from thermalsoar.training.evaluation.evaluate import evaluate
from thermalsoar.training.experiments import policies
from thermalsoar.training.experiments.registry import shown_path
from thermalsoar.training.learn.train import CONFIG_NAME, train
from thermalsoar.training.policies.policy import algorithm_of, env_options_for

RESULT_NAME = "result.json"
CURVE_NAME = "curve.csv"
EPISODE_KEYS = (
    "wind_mps",
    "index",
    "seed",
    "eta",
    "mean_climb_mps",
    "time_in_thermal_frac",
    "mean_distance_m",
    "duration_s",
    "termination",
)


def finite(value: Any) -> Any:
    """``value`` with every NaN or infinity replaced by None (strict JSON)."""
    if isinstance(value, float):
        return value if math.isfinite(value) else None
    if isinstance(value, dict):
        return {k: finite(v) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return [finite(v) for v in value]
    return value


def _slim(row: dict[str, Any]) -> dict[str, Any]:
    return {k: round(row[k], 5) if isinstance(row[k], float) else row[k] for k in EPISODE_KEYS if k in row}


def eval_env_options(base: dict[str, Any], changes: dict[str, Any]) -> dict[str, Any]:
    """The env options of an evaluation: the model's own, without its training wind range,
    with the variant's ``eval_env`` changes (validated by building the env's config)."""
    out = {k: v for k, v in base.items() if k != "wind_range_mps"}
    out.update(changes)
    EnvConfig().replace(**out)
    return out


def _train(job: dict[str, Any], run: Path) -> dict[str, Any]:
    """Train the job's run to its wall-clock budget (new, resumed, or already done)."""
    # lazy: loads Stable-Baselines3, which importing this module does not need
    from thermalsoar.training.experiments.curve import SNAPSHOT_DIR, LearningCurveCallback

    if (run / "summary.json").is_file() and (run / "model.zip").is_file():
        done = json.loads((run / "summary.json").read_text())
        if not done.get("stopped_by"):  # a run stopped by a signal resumes from its checkpoint
            return done
    state_path = run / "checkpoints" / "state.json"
    budget = None if job.get("budget_s") is None else float(job["budget_s"])  # with sim_s: a cap, or none
    if state_path.is_file() and (run / CONFIG_NAME).is_file():
        cfg = load_config(run / CONFIG_NAME)
        state = json.loads(state_path.read_text())
        done_s, resume, resume_step = float(state.get("wall_s", 0.0)), True, int(state["num_timesteps"])
    else:
        if run.exists():
            shutil.rmtree(run)
        run.mkdir(parents=True)
        cfg = from_dict(job["config"])
        save_config(cfg, run / CONFIG_NAME)
        done_s, resume, resume_step = 0.0, False, None
    curve = job["curve"]
    callback = LearningCurveCallback(
        cfg.env_options(),
        run / CURVE_NAME,
        curve["interval_s"],
        curve["episodes"],
        curve["wind_mps"],
        wall_offset_s=done_s,
        resume_step=resume_step,
        snapshot_dir=run / SNAPSHOT_DIR if curve.get("snapshots") else None,
        interval_steps=curve.get("interval_steps"),
    )
    summary = train(
        cfg,
        run,
        resume=resume,
        progress=False,
        threads=1,
        max_wall_s=None if budget is None else max(budget - done_s, 0.0),
        extra_callbacks=[callback],
    )
    if summary.get("stopped_by"):  # not finished: the job fails, and a rerun resumes it
        raise TrainingStoppedError(
            f"{shown_path(run)}: stopped by {summary['stopped_by']}; rerun the command to resume"
        )
    return summary


def _source(job: dict[str, Any], run: Path) -> tuple[dict[str, Any], dict[str, Any]]:
    """What the evaluation flies (the run's model or the given one) and its env options."""
    if job.get("config") is not None:
        cfg = load_config(run / CONFIG_NAME)
        return ({"kind": "model", "path": str(run / "model.zip"), "algorithm": cfg.algorithm.name}, cfg.env_options())
    model = Path(job["model"])
    if not model.is_file():
        raise ConfigError(f"model {str(model)!r} does not exist")
    algorithm = (algorithm_of(model) or "").lower() or None
    # a job's own env options (a policy flown on another plant, runner.plan's fly_on) or the model's
    options = job.get("env_options") or env_options_for(model)
    return {"kind": "model", "path": str(model), "algorithm": algorithm}, dict(options)


def _analyse(job: dict[str, Any], run: Path, options: dict[str, Any]) -> dict[str, Any] | None:
    """The experiment's analysis of the finished job (``job["analysis"]``: "module:function"), or None."""
    if not job.get("analysis"):
        return None
    import importlib

    module, _, name = job["analysis"].partition(":")
    return getattr(importlib.import_module(module), name)(job, run, options)


def run_job(job: dict[str, Any]) -> dict[str, Any]:
    """Run one job to its result (see the module docstring for what is reused)."""
    # lazy: load Stable-Baselines3, which importing this module does not need
    from thermalsoar.training.experiments.curve import read_curve
    from thermalsoar.training.learn.callbacks import write_atomic

    run = Path(job["run_dir"])
    result_path = run / RESULT_NAME
    if result_path.is_file():
        return json.loads(result_path.read_text())
    t0 = time.monotonic()
    summary = None
    if job.get("config") is not None:
        summary = _train(job, run)
        if not (run / policies.POLICY_NAME).is_file():
            policies.export_run(run)  # the final policy alone, committed with the results (policies.py)
    else:
        run.mkdir(parents=True, exist_ok=True)
    t_eval = time.monotonic()
    source, options = _source(job, run)
    options = eval_env_options(options, dict(job.get("eval_env") or {}))
    result = evaluate(
        source,
        options,
        job["winds"],
        int(job["episodes"]),
        base_seed=int(job["eval_seed"]),
        workers=1,
        record_episodes=0,
    )
    out = {
        "experiment": job["experiment"],
        "variant": job["variant"],
        "seed": int(job["seed"]),
        "budget_s": job.get("budget_s") if summary is not None else None,
        "sim_s": job.get("sim_s") if summary is not None else None,
        "episode_s": EnvConfig().replace(**options).episode_s,
        "model": shown_path(source["path"]),
        "env_options": options,
        "training": summary,
        "curve": read_curve(run / CURVE_NAME),
        "evaluation": {
            "base_seed": result["base_seed"],
            "episodes_per_wind": result["episodes_per_wind"],
            "bounds": {k: result["bounds"][k] for k in ("v_base_mps", "v_opt_mps")},
            "table": result["table"],
            "episodes": [_slim(r) for r in result["episodes"]],
        },
        "analysis": _analyse(job, run, options),
        "train_wall_s": round(t_eval - t0, 1),
        "eval_wall_s": round(time.monotonic() - t_eval, 1),
    }
    out = finite(out)
    text = json.dumps(out, indent=1, allow_nan=False)
    write_atomic(result_path, lambda p: p.write_text(text))
    for buffer in (run / "checkpoints").glob("replay_buffer_*.pkl"):
        buffer.unlink()
    return policies.attach(out, run)

"""``thermalsoar sweep CONFIG --space SPACE.yaml``: a hyperparameter search on the experiments' machinery.

The paper tuned its learning rate, learner (DDPG/PPO), number of layers and layer size
(Methods; ``training/configs/sweep_paper.yaml`` is that space here). A sweep samples
trials from a space (:mod:`.space`), and each trial is one job of :mod:`.job`, as an
experiment's variant is: the config with the trial's values, sized for a wall-clock budget
(:func:`~.registry.sized`), trained, its final policy exported, then evaluated on seeded
episodes (base seed 0, the same starts for every trial) at the config's monitor wind or
``--winds``. The jobs go through :func:`~.engine.fan_out`: Ray Tune trials of one CPU each
on a local instance or a cluster (``--address``), or a local process pool (``--address
local``, or without Ray). The sampling is the space's own (seeded, reproducible, and the
same with or without Ray), so Tune runs the sampled trials and reports their learning
curves, and a killed trial resumes from its own checkpoint while a finished one is
skipped (``runs/TRIAL/result.json``).

A trial's folder is named after its index and a digest of its config and budget, so a
rerun of the same command skips what is done, a larger ``--trials`` with the same seed
adds trials, and a changed space or config never reuses a stale result.

Written to the output folder (:mod:`.sweep_report`): ``results.json`` and ``results.csv`` (trials ranked by the
metric), ``sweep.png`` (the metric against each hyperparameter), ``README.md`` with the
best config, ``best.yaml`` (the best trial's config, unsized: train it with ``thermalsoar
train``) and ``best.onnx`` (its final policy).
"""

from __future__ import annotations

import hashlib
import json
import math
import time
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.config import from_dict, load_config
from thermalsoar.training.experiments import engine, policies, runner, sweep_report
from thermalsoar.training.experiments import space as sp
from thermalsoar.training.experiments.job import RESULT_NAME, run_job
from thermalsoar.training.experiments.registry import shown_path, sized
from thermalsoar.training.experiments.runner import EVAL_S_PER_STEP, JOB_START_S
from thermalsoar.training.experiments.sweep_report import METRICS, scores, shown_value

CURVE_POINTS = 4
CURVE_EPISODES = 2


@dataclass
class Sweep:
    config: Path
    space_file: Path
    space: tuple[sp.Dimension, ...]
    out: Path
    budget_s: float
    episodes: int
    winds: list[float]
    metric: str
    seed: int
    grid: bool
    trials: list[dict[str, Any]] = field(default_factory=list)  # name, index, params, config (unsized)
    pending: list[dict[str, Any]] = field(default_factory=list)
    finished: list[dict[str, Any]] = field(default_factory=list)

    def estimate_s(self, workers: int) -> float:
        one = self.budget_s + self.episodes * len(self.winds) * 200.0 * EVAL_S_PER_STEP + JOB_START_S
        return math.ceil(len(self.pending) / max(1, workers)) * one if self.pending else 0.0


def _digest(data: Any) -> str:
    return hashlib.sha256(json.dumps(data, sort_keys=True, default=str).encode()).hexdigest()[:8]


def plan(
    config: str | Path,
    space_path: str | Path,
    out: str | Path,
    *,
    trials: int | None = None,
    budget_s: float = 300.0,
    episodes: int = 20,
    winds: list[float] | None = None,
    metric: str = "eta",
    seed: int = 0,
    rate_scale: float = 1.0,
    curve_points: int = CURVE_POINTS,
    curve_episodes: int = CURVE_EPISODES,
) -> Sweep:
    """The sweep's trials and their jobs, every config validated before anything runs."""
    if not (budget_s > 0 and math.isfinite(budget_s)):
        raise ConfigError(f"--budget-s must be > 0, got {budget_s}")
    if episodes < 1 or curve_points < 1 or curve_episodes < 1:
        raise ConfigError("--episodes, curve points and curve episodes must be >= 1")
    if metric not in METRICS:
        raise ConfigError(f"--metric must be one of {list(METRICS)}, got {metric!r}")
    cfg = load_config(config)
    base = cfg.to_dict()
    dims = sp.load(space_path)
    sp.check(base, dims)
    wind = cfg.monitor.wind_mps if cfg.monitor is not None else 3.0
    winds = [float(u) for u in (winds or [wind])]
    if any(not 0.0 <= u <= 20.0 for u in winds):
        raise ConfigError(f"--winds must be in [0, 20] m/s, got {winds}")
    out = Path(out).resolve()
    s = Sweep(
        Path(config),
        Path(space_path),
        dims,
        out,
        float(budget_s),
        int(episodes),
        winds,
        metric,
        int(seed),
        sp.is_grid(dims),
    )
    for index, params in enumerate(sp.trials(dims, trials, seed)):
        data = sp.apply(base, params)
        name = f"t{index:03d}-{_digest([data, s.budget_s])}"
        job_data = sized(data, s.budget_s, rate_scale)
        job_data["name"] = f"sweep-{name}"
        try:
            from_dict(data)
            job_cfg = from_dict(job_data)
        except ConfigError as exc:
            raise ConfigError(f"sweep trial {index} ({params}): {exc}") from None
        s.trials.append({"name": name, "index": index, "params": params, "config": data})
        run = out / "runs" / name
        job = {
            "experiment": "sweep",
            "variant": name,
            "seed": job_cfg.seed,
            "budget_s": s.budget_s,
            "run_dir": str(run),
            "episodes": s.episodes,
            "winds": winds,
            "eval_seed": 0,
            "eval_env": {},
            "config": job_cfg.to_dict(),
            "model": None,
            "curve": {"interval_s": s.budget_s / curve_points, "episodes": curve_episodes, "wind_mps": wind},
        }
        if (run / RESULT_NAME).is_file():
            s.finished.append(_finished_result(run / RESULT_NAME))
        else:
            s.pending.append(job)
    return s


def _finished_result(path: Path) -> dict[str, Any]:
    """A finished trial's result; a truncated or foreign file is a ConfigError naming it
    (delete it and the trial runs again)."""
    try:
        result = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as exc:
        raise ConfigError(
            f"{path} is not a complete trial result ({' '.join(str(exc).split())}); delete it to run that trial again"
        ) from None
    if not isinstance(result, dict):
        raise ConfigError(
            f"{path} must hold a trial's result (a JSON object), got {type(result).__name__}; "
            "delete it to run that trial again"
        )
    return result


# -- one command -----------------------------------------------------------------------------------
def run(s: Sweep, *, address: str | None = None, workers: int | None = None, log=print) -> dict[str, Any]:
    """Run the sweep's pending trials and write the report."""
    # lazy: loads Stable-Baselines3, which importing this module does not need
    from thermalsoar.training.learn.callbacks import write_atomic

    workers = workers or runner.available_cores()
    log(
        f"sweep {s.out.name}: {len(s.pending)} trial(s) to run, {len(s.finished)} already finished; "
        f"{workers} slot(s), about {s.estimate_s(workers) / 60:.1f} min"
    )
    finished, failures = list(s.finished), []
    params = {t["name"]: t["params"] for t in s.trials}
    t0 = time.monotonic()

    def done(job: dict[str, Any], result: dict[str, Any]) -> None:
        run_dir = Path(job["run_dir"])
        policies.receive(result, run_dir)
        path = run_dir / RESULT_NAME
        path.parent.mkdir(parents=True, exist_ok=True)
        text = json.dumps(result, indent=1)
        write_atomic(path, lambda p: p.write_text(text))
        finished.append(result)
        value = scores(result)[s.metric]
        shown = ", ".join(f"{k}={shown_value(v)}" for k, v in params[job["variant"]].items())
        log(f"  {job['variant']}: {s.metric} {'n/a' if value is None else f'{value:+.3f}'} ({shown})")

    def failed(job: dict[str, Any], tb: str) -> None:
        failures.append(job["variant"])
        log(f"  {job['variant']} FAILED:\n{tb}")

    backend = engine.fan_out(
        run_job,
        s.pending,
        address=address,
        workers=workers,
        on_result=done,
        on_error=failed,
        storage=engine.tune_storage(s.out),
        name="sweep",
    )
    meta = {
        "space_file": shown_path(s.space_file),
        "backend": backend,
        "workers": workers,
        "command_wall_s": round(time.monotonic() - t0, 1),
        "failed": failures,
    }
    data = sweep_report.write(s, finished, meta)
    best = data["best"]
    if best is not None:
        log(f"best: {best['trial']} {s.metric} {best[s.metric]:+.3f}; written to {s.out}")
    else:
        log(f"no trial finished; written to {s.out}")
    return data

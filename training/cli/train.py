"""``thermalsoar train``: train an agent from a YAML config, or resume a run.

The command line of :mod:`thermalsoar.training.learn.train` (the run folder, the model,
checkpoints and resume): the overrides of the config, the run folder's lock, and what is
printed before and after the run.
"""

from __future__ import annotations

import argparse
import json
import math
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.config import TrainConfig, load_config, save_config
from thermalsoar.training.learn.run_lock import RunLock
from thermalsoar.training.learn.train import CONFIG_NAME, new_run_folder, speed_warnings, train


def _apply_overrides(cfg: TrainConfig, args: argparse.Namespace) -> TrainConfig:
    changes: dict[str, Any] = {}
    if args.total_steps is not None:
        changes["total_steps"] = args.total_steps
    if args.n_envs is not None:
        changes["n_envs"] = args.n_envs
    if args.seed is not None:
        changes["seed"] = args.seed
    if getattr(args, "stage_steps", None) is not None:
        changes["curriculum"] = [{**s, "steps": args.stage_steps} for s in cfg.to_dict()["curriculum"]]
    return cfg.replace(**changes) if changes else cfg


def _handler(args: argparse.Namespace) -> int:
    if not 1 <= args.threads <= 64:
        raise ConfigError(f"--threads must be in [1, 64], got {args.threads}")
    if args.budget_s is not None and not (args.budget_s > 0 and math.isfinite(args.budget_s)):
        raise ConfigError(f"--budget-s must be a positive number of seconds, got {args.budget_s}")
    if (args.config is None) == (args.resume is None):
        raise ConfigError("give either a CONFIG file or --resume RUN (not both)")
    if args.resume is not None:
        run = Path(args.resume)
        saved = load_config(run / CONFIG_NAME)
        if args.stage_steps is not None:
            raise ConfigError("--stage-steps cannot change a run being resumed")
        if args.seed is not None and args.seed != saved.seed:
            raise ConfigError(
                f"--seed {args.seed}: the run {run} was trained with seed {saved.seed}, and a resumed "
                "run keeps it (start a new run for another seed)"
            )
        cfg, resume = _apply_overrides(saved, args), True
    else:
        cfg = _apply_overrides(load_config(args.config), args)
        run = new_run_folder(Path(args.out), cfg.name)
        saved, resume = None, False
    with RunLock(run) as lock:  # one process trains in a run folder at a time
        for note in lock.notes:
            print(f"note: {note}")
        if cfg != saved:
            save_config(cfg, run / CONFIG_NAME)
        print(f"run folder: {run}")
        for warning in speed_warnings(cfg):
            print(f"warning: {warning}")
        summary = train(
            cfg,
            run,
            resume=resume,
            progress=not args.no_progress,
            threads=args.threads,
            max_wall_s=args.budget_s,
            lock=False,
        )
    print(json.dumps(summary, indent=2))
    print(f"model: {run / 'model.zip'}")
    if summary.get("stopped_by") or summary["num_timesteps"] < cfg.budget:
        why = summary.get("stopped_by") or "the wall-clock budget"
        print(
            f"stopped by {why} at {summary['num_timesteps']} of {cfg.budget} steps; continue with: "
            f"thermalsoar train --resume {run}"
        )
    print(f"next: thermalsoar evaluate {run / 'model.zip'} --episodes 30")
    return {"SIGINT": 130, "SIGTERM": 143}.get(summary.get("stopped_by") or "", 0)


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "train",
        help="train an agent from a YAML config (or resume a run)",
        description="Train a soaring agent with SB3; see training/configs/.",
    )
    p.add_argument("config", nargs="?", help="training config (YAML)")
    p.add_argument("--resume", metavar="RUN", help="continue the run in folder RUN from its last checkpoint")
    p.add_argument("--out", default="runs", help="parent folder of new run folders (default: runs)")
    p.add_argument("--total-steps", type=int, help="override the training budget (env steps = simulated s)")
    p.add_argument("--stage-steps", type=int, help="override every curriculum stage's length")
    p.add_argument("--n-envs", type=int, help="override the number of parallel envs")
    p.add_argument("--seed", type=int, help="override the seed")
    p.add_argument("--threads", type=int, default=1, help="torch threads in the learner (1-64, default 1)")
    p.add_argument(
        "--budget-s",
        type=float,
        help="stop cleanly after this much wall-clock time, s (the model and a resumable checkpoint are saved)",
    )
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=_handler)
    return p

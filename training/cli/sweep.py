"""``thermalsoar sweep CONFIG --space SPACE.yaml``: a hyperparameter search on the experiments' machinery.

The command line of :mod:`thermalsoar.training.experiments.sweep` (the plan, the trials'
fan-out and the report): the checks of the counts, ``--dry-run``'s listing and the exit
status (1 when a trial failed).
"""

from __future__ import annotations

import argparse
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.cli.run_options import add_run_arguments
from thermalsoar.training.experiments import runner
from thermalsoar.training.experiments import space as sp
from thermalsoar.training.experiments.sweep import CURVE_EPISODES, CURVE_POINTS, plan, run
from thermalsoar.training.experiments.sweep_report import METRICS, shown_value


def _handler(args: argparse.Namespace) -> int:
    if args.workers is not None and args.workers < 1:
        raise ConfigError(f"--workers must be >= 1, got {args.workers}")
    if args.seed < 0:
        raise ConfigError(f"--seed must be an integer >= 0 (the sampling seed), got {args.seed}")
    default = Path("runs") / "sweeps" / f"{Path(args.config).stem}-{Path(args.space).stem}"
    s = plan(
        args.config,
        args.space,
        Path(args.out) if args.out else default,
        trials=args.trials,
        budget_s=args.budget_s,
        episodes=args.episodes,
        winds=args.winds,
        metric=args.metric,
        seed=args.seed,
        rate_scale=args.rate_scale,
        curve_points=args.curve_points,
        curve_episodes=args.curve_episodes,
    )
    if args.dry_run:
        workers = args.workers or runner.available_cores()
        print(
            f"sweep {s.out.name}: {len(s.trials)} trial(s) ({'grid' if s.grid else 'random'}), "
            f"{len(s.pending)} to run, {len(s.finished)} finished; about {s.estimate_s(workers) / 60:.1f} min "
            f"on {workers} slot(s)"
        )
        for t in s.trials:
            print(f"  {t['name']}: " + ", ".join(f"{k}={shown_value(v)}" for k, v in t["params"].items()))
        return 0
    data = run(s, address=args.address, workers=args.workers)
    return 1 if data.get("failed") else 0


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "sweep",
        help="hyperparameter search: train and evaluate trials sampled from a space (Ray or a local pool)",
        description="Sample trials from SPACE.yaml (dotted config keys mapped to {choice: [...]}, {uniform: [lo, hi]}, "
        "{loguniform: [lo, hi]} or {randint: [lo, hi]}; a grid when all are choices), train each for a wall-clock "
        "budget, evaluate it, and write the trials ranked, a figure, README.md and the best config as best.yaml. "
        "Rerunning skips finished trials.",
    )
    p.add_argument("config", help="the training config the trials vary (e.g. training/configs/paper.yaml)")
    p.add_argument(
        "--space", required=True, metavar="SPACE.yaml", help="the search space (training/configs/sweep_paper.yaml)"
    )
    p.add_argument(
        "--trials",
        type=int,
        help=f"trials to sample (default {sp.DEFAULT_TRIALS}; a space of choices only: the whole grid, or a subset)",
    )
    p.add_argument("--budget-s", type=float, default=300.0, help="wall-clock training seconds per trial (default 300)")
    p.add_argument("--episodes", type=int, default=20, help="evaluation episodes per wind speed (default 20)")
    p.add_argument(
        "--wind-mps",
        "--winds",
        dest="winds",
        type=float,
        nargs="+",
        help="evaluation wind speeds, m/s (default: the config's monitor wind)",
    )
    p.add_argument("--metric", choices=tuple(METRICS), default="eta", help="what ranks the trials (default eta)")
    p.add_argument("--seed", type=int, default=0, help="the sampling seed (default 0)")
    p.add_argument(
        "--out",
        help="output folder (default runs/sweeps/CONFIG-SPACE; the committed sweeps are in "
        "training/experiments/sweeps)",
    )
    add_run_arguments(p, "trials", CURVE_POINTS, CURVE_EPISODES)
    p.add_argument("--dry-run", action="store_true", help="list the trials and the time estimate, run nothing")
    p.set_defaults(func=_handler)
    return p

"""``thermalsoar evaluate``: the paper's evaluation protocol for a model or a controller.

The command line of :mod:`thermalsoar.training.evaluation.evaluate` (``--task search|field``:
:func:`~thermalsoar.training.cli.evaluate_task.run_task`): what to fly from MODEL or
``--controller``, the checks of the counts, and the printed tables.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from thermalsoar.envs.config import PLANTS
from thermalsoar.envs.errors import ConfigError
from thermalsoar.training.cli.evaluate_task import add_task_arguments, run_task
from thermalsoar.training.config import ALGORITHMS
from thermalsoar.training.episodes import worker_count
from thermalsoar.training.evaluation.evaluate import evaluate, format_table, model_algorithm, write_results
from thermalsoar.training.evaluation.wind_check import format_table as format_check
from thermalsoar.training.evaluation.wind_check import reported_wind
from thermalsoar.training.policies.agent_world import check_winds, default_folder, parse_env_overrides, world_options
from thermalsoar.training.policies.policy import CONTROLLERS


def resolve_source(args: argparse.Namespace) -> tuple[dict[str, Any], dict[str, Any]]:
    """What to fly and the env options: the agent's own world, then --plant and --env
    (reported in one line when they change it, :func:`~thermalsoar.training.policies.agent_world.world_options`)."""
    if args.controller and args.model:
        raise ConfigError(
            f"give a MODEL or --controller {args.controller}, not both (one source per evaluation; "
            "--task search|field flies baselines beside a model with --baselines)"
        )
    if args.controller:
        source = {"kind": "controller", "name": args.controller}
        spec = args.controller
    else:
        if not args.model:
            raise ConfigError("give a MODEL zip or --controller NAME")
        path = Path(args.model)
        if not path.is_file():
            raise ConfigError(f"model {str(path)!r} does not exist")
        source = {"kind": "model", "path": str(path), "algorithm": model_algorithm(path, args.algorithm)}
        spec = str(path)
    env_options = world_options(spec, plant=args.plant, overrides=parse_env_overrides(args.env))
    env_options.pop("wind_range_mps", None)  # every episode's u is given
    return source, env_options


def _handler(args: argparse.Namespace) -> int:
    if getattr(args, "task", "paper") != "paper":  # --task search|field: thermalsoar.training.evaluation.search_eval
        return run_task(args)
    if args.episodes < 1:
        raise ConfigError(f"--episodes must be >= 1, got {args.episodes}")
    if args.workers < 0:
        raise ConfigError(f"--workers must be >= 0 (0: up to 2), got {args.workers}")
    if args.seed < 0:
        raise ConfigError(f"--seed must be an integer >= 0, got {args.seed}")
    source, env_options = resolve_source(args)
    spec = source.get("path") or source.get("name")
    winds = check_winds(args.winds, spec, "--wind-mps")
    workers = worker_count(args.workers or min(2, os.cpu_count() or 1), len(winds) * args.episodes)
    check = reported_wind(args.wind_check, args.model if source["kind"] == "model" else None, env_options)
    result = evaluate(source, env_options, winds, args.episodes, args.seed, workers, wind_check=check)
    out = Path(args.out) if args.out else default_folder(spec, env_options, "wind-check" if check is not None else "")
    write_results(result, out, figures=not args.no_figures, view=not args.no_view)
    print(format_table(result))
    if "wind_check" in result:
        print(format_check(result["wind_check"]))
    print(f"written to {out}")
    return 0


def add_parser(subparsers: Any) -> argparse.ArgumentParser:
    p = subparsers.add_parser(
        "evaluate",
        help="evaluate a model or controller over wind speeds (paper protocol)",
        description="Evaluate a trained model (or a scripted controller) on seeded episodes.",
    )
    p.add_argument("model", nargs="?", help="model zip (a run's model.zip or an agent folder's) or exported .onnx")
    p.add_argument(
        "--controller", choices=sorted(CONTROLLERS), help="evaluate a scripted controller instead of a model"
    )
    p.add_argument("--algorithm", choices=ALGORITHMS, help="needed when no run config is found")
    p.add_argument("--episodes", type=int, default=100, help="episodes per wind speed (default 100)")
    p.add_argument(
        "--wind-mps",
        "--winds",
        dest="winds",
        type=float,
        nargs="+",
        default=[0, 1, 2, 3, 4, 5, 6],
        help="wind speeds, m/s (as fly's --wind-mps; --winds is the older spelling)",
    )
    p.add_argument("--seed", type=int, default=0, help="base seed of the episode seeds (default 0)")
    p.add_argument(
        "--plant",
        choices=PLANTS,
        help="fly on this plant instead of the agent's own (the glider, "
        "formulation and sensors are kept where the plant has them; one line says what changed)",
    )
    p.add_argument("--env", action="append", metavar="KEY=VALUE", help="override an env option (repeatable)")
    p.add_argument(
        "--workers",
        type=int,
        default=0,
        help="processes (default: up to 2; never more than the episodes nor 4 per core)",
    )
    p.add_argument(
        "--out", help="output folder (default runs/evaluate/AGENT, AGENT the model's folder name or the controller)"
    )
    p.add_argument("--no-figures", action="store_true", help="tables only")
    p.add_argument("--no-view", action="store_true", help="no viewer page (view.html) beside the figures")
    p.add_argument(
        "--wind-check",
        nargs="?",
        const="midpoint",
        default=None,
        metavar="U",
        help="also fly every episode told the wrong u (the wind channel reports U m/s; alone: the "
        "middle of the training wind range) and with theta = 0, and report the losses",
    )
    add_task_arguments(p)  # --task paper|search|field, --baselines
    p.set_defaults(func=_handler)
    return p

"""``thermalsoar evaluate --task search|field``: the command line of the search and field
tasks (:mod:`thermalsoar.training.evaluation.search_eval`): their options, what to fly
(the model, a controller, the baselines) in which world, and the printed table.
"""

from __future__ import annotations

import argparse
import os
from pathlib import Path
from typing import Any

from thermalsoar.envs.errors import ConfigError
from thermalsoar.envs.validation import check_number
from thermalsoar.training.evaluation.search_eval import (
    DEFAULT_BASELINES,
    TASKS,
    case_options,
    evaluate_task,
    format_table,
    write_results,
)
from thermalsoar.training.policies.agent_world import (
    agent_name,
    check_winds,
    default_folder,
    parse_env_overrides,
    world_options,
)
from thermalsoar.training.policies.policy import CONTROLLERS


def add_task_arguments(p: argparse.ArgumentParser) -> None:
    """``evaluate``'s task options (the parser's other options are shared)."""
    p.add_argument(
        "--task",
        choices=("paper", *TASKS),
        default="paper",
        help="paper: the paper's protocol (default); search: 200 s from 80-150 and 150-300 m; "
        "field: 1800 s in a field of thermals (see thermalsoar.training.evaluation.search_eval)",
    )
    p.add_argument(
        "--baselines",
        nargs="*",
        default=list(DEFAULT_BASELINES),
        metavar="CONTROLLER",
        help=f"controllers flown on the same episodes with --task search|field "
        f"(default: {' '.join(DEFAULT_BASELINES)}; none: --baselines)",
    )


#: env options each task sets itself (the agent's own are replaced; --env episode_s is honoured)
TASK_OPTIONS = ("wind_range_mps", "start_distance_m", "start_shape", "start_heading_deg", "episode_s")


def sources_and_options(args: argparse.Namespace) -> tuple[list[tuple[str, str]], dict[str, Any], float | None]:
    """The sources to fly (the model, the controller, the baselines), the shared env
    options (the model's own world, then --plant and --env, reported in one line when they
    change it) and the episode length asked with ``--env episode_s`` (None: the task's)."""
    sources: list[tuple[str, str]] = []
    if getattr(args, "model", None):
        if not Path(args.model).is_file():
            raise ConfigError(f"model {args.model!r} does not exist")
        sources.append((agent_name(args.model), str(args.model)))
    for name in ([args.controller] if getattr(args, "controller", None) else []) + list(args.baselines or []):
        if name not in CONTROLLERS:
            raise ConfigError(f"controller must be one of {sorted(CONTROLLERS)}, got {name!r}")
        if name not in [s for _, s in sources]:
            sources.append((name, name))
    if not sources:
        raise ConfigError("give a MODEL, --controller NAME or --baselines NAME ...")
    overrides = parse_env_overrides(getattr(args, "env", None))
    episode_s = overrides.pop("episode_s", None)
    set_by_task = sorted(k for k in overrides if k in case_options(args.task, 0))
    if set_by_task:
        raise ConfigError(
            f"--env {', '.join(set_by_task)}: the {args.task} task sets "
            f"{'it' if len(set_by_task) == 1 else 'them'} itself (of its options only episode_s "
            "can be changed)"
        )
    if episode_s is not None:
        episode_s = float(check_number("--env episode_s", episode_s, 0.0, 1e5, low_open=True))
    options = world_options(sources[0][1], plant=getattr(args, "plant", None), overrides=overrides)
    for key in TASK_OPTIONS:
        options.pop(key, None)
    return sources, options, episode_s


def run_task(args: argparse.Namespace) -> int:
    """The ``evaluate --task search|field`` command."""
    if getattr(args, "wind_check", None) is not None:
        raise ConfigError(f"--wind-check is for the paper protocol (--task paper), not --task {args.task}")
    if args.seed < 0:
        raise ConfigError(f"--seed must be an integer >= 0, got {args.seed}")
    if args.workers < 0:
        raise ConfigError(f"--workers must be >= 0 (0: up to 2), got {args.workers}")
    sources, options, episode_s = sources_and_options(args)
    winds = check_winds(args.winds, sources[0][1], "--wind-mps")
    workers = args.workers or min(2, os.cpu_count() or 1)
    result = evaluate_task(args.task, sources, options, winds, args.episodes, args.seed, workers, episode_s)
    if args.out:
        out = Path(args.out)
    else:
        out = default_folder(sources[0][1], options, args.task)
    write_results(result, out, figures=not getattr(args, "no_figures", False), view=not getattr(args, "no_view", False))
    print(format_table(result))
    print(f"written to {out}")
    return 0

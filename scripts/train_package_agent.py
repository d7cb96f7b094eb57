"""Package a finished training run as a shipped agent, with its evaluations and baseline.

    python scripts/train_package_agent.py runs/paper-YYYYmmdd-HHMMSS \
        --dest training/agents/pointmass_paper --episodes 300 --extra-episodes 20

Copies the small artefacts of the run (final model, resolved config, summary, learning
curve), draws the learning curve, and evaluates, all on seeded episodes over u = 0..6 m/s
with the deterministic policy:

- ``evaluation/``: the agent on its own plant, formulation and start (``--episodes`` per
  u; the paper's protocol is 100);
- ``baseline_circling/``: the scripted circling controller on exactly the same episodes;
- ``evaluation_on_<plant>/``: the agent flown on the other plants and point-mass
  formulations (JSBSim, point-mass "paper" and "air"; the vulture glider on the
  point-mass plant for a JSBSim agent), ``--extra-episodes`` per u;
- ``evaluation_search/``: the agent from the env's default start, 80-150 m out, in the
  sinking ring outside the updraft (a search task), ``--extra-episodes`` per u;
- ``wind_check/``: what the agent loses when its observation reports the wrong u or
  theta = 0 (``thermalsoar evaluate --wind-check``), ``--extra-episodes`` per u.

It writes a README with all tables; ``--notes FILE`` appends a hand-written verdict.
Replay buffers and TensorBoard logs stay in the run folder (too big to ship).
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path
from typing import Any

from thermalsoar.envs.config import EnvConfig
from thermalsoar.training.config import load_config
from thermalsoar.training.evaluation.agent_tables import bounds_text, markdown_table
from thermalsoar.training.evaluation.evaluate import evaluate, format_table, write_results
from thermalsoar.training.evaluation.plots import learning_curve_figure
from thermalsoar.training.evaluation.wind_check import format_table as format_check
from thermalsoar.training.evaluation.wind_check import training_midpoint_mps

FILES = ("config.yaml", "summary.json", "learning_curve.csv")
WINDS = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]


def _section(title: str, result: dict[str, Any], command: str) -> list[str]:
    return [f"## {title}", "", f"{bounds_text(result)}Reproduce: `{command}`", "", *markdown_table(result), ""]


def evaluation_options(config_path: Path) -> tuple[dict[str, Any], dict[str, dict[str, Any]], dict[str, Any]]:
    """The env options of an agent's evaluations: its own, on each other plant and
    formulation (``evaluation_on_NAME``: its glider, or the JSBSim aircraft's point-mass
    twin, and its own sensor), and from the env's default start (``evaluation_search``)."""
    own = load_config(config_path).env_options()
    own.pop("wind_range_mps", None)
    own_cfg = EnvConfig().replace(**own)
    plant = own["plant"]
    label = plant if plant == "jsbsim" else f"pointmass-{own_cfg.dynamics}"
    others: dict[str, dict[str, Any]] = {}
    for name in ("jsbsim", "pointmass-paper", "pointmass-air"):
        if name == label:
            continue
        options = {k: v for k, v in own.items() if k not in ("glider", "dynamics", "observed_velocity")}
        if name == "jsbsim":
            options["plant"] = "jsbsim"
        else:
            options["plant"], options["dynamics"] = "pointmass", name.split("-")[1]
            options["glider"] = "vulture" if plant == "jsbsim" else own_cfg.glider  # JSBSim's point-mass twin
        options["observed_velocity"] = own_cfg.observed_velocity  # the sensor the policy was trained with
        others[name] = options
    search = {k: v for k, v in own.items() if k not in ("start_distance_m", "start_shape", "start_heading_deg")}
    return own, others, search


def override_flags(model_path: str, options: dict[str, Any]) -> str:
    """The ``--plant`` and ``--env`` flags that make ``thermalsoar evaluate MODEL`` fly
    ``options``: evaluate starts from the agent's own world (its run config, moved to the
    plant asked for), so every option that world resolves differently gets a flag, and
    none that it already has (thermalsoar.training.policies.agent_world)."""
    from thermalsoar.training.policies.agent_world import agent_options, world_options

    wanted = EnvConfig().replace(**options)
    own_plant = EnvConfig().replace(**agent_options(model_path)).plant
    flown = EnvConfig().replace(**world_options(model_path, plant=wanted.plant, say=lambda _: None))
    flags = [] if wanted.plant == own_plant else [f"--plant {wanted.plant}"]
    for key, (_, value) in wanted.differences(flown).items():
        if key != "wind_range_mps":  # evaluate gives every episode its u
            text = json.dumps(list(value) if isinstance(value, tuple) else value).replace(" ", "")
            flags.append(f"--env {key}={text}")
    return " ".join(flags)


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path)
    p.add_argument("--dest", type=Path, required=True, help="agent folder, e.g. training/agents/pointmass_paper")
    p.add_argument("--episodes", type=int, default=100, help="episodes per u on the agent's own protocol")
    p.add_argument("--extra-episodes", type=int, default=20, help="episodes per u, cross-plant and search")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--notes", type=Path, help="markdown appended to the README (the verdict)")
    p.add_argument(
        "--policy",
        choices=("final", "best"),
        default="final",
        help="ship the run's final model.zip or its best monitored best_model.zip",
    )
    args = p.parse_args()
    args.dest.mkdir(parents=True, exist_ok=True)
    for name in FILES:
        shutil.copyfile(args.run / name, args.dest / name)
    if args.policy == "best":
        shutil.copyfile(args.run / "best_model.zip", args.dest / "model.zip")
        shutil.copyfile(args.run / "best_model.json", args.dest / "best_model.json")
        best = json.loads((args.run / "best_model.json").read_text())
        which = (
            f"the run's best monitored policy, at {best['step']:.3g} s and {best['wall_s'] / 60:.0f} min "
            f"(learning-curve climb {best['climb_mean_mps']:+.3f} m/s; `best_model.json`)"
        )
    else:
        shutil.copyfile(args.run / "model.zip", args.dest / "model.zip")
        which = "the run's final policy"
    summary = json.loads((args.dest / "summary.json").read_text())
    dest = args.dest.as_posix()
    # where the Reproduce lines write: a new folder, never the committed tables in dest
    again = f"runs/agents/{args.dest.name}"
    model = {"kind": "model", "path": str(args.dest / "model.zip"), "algorithm": summary["algorithm"]}
    own, others, search = evaluation_options(args.dest / "config.yaml")
    own_cfg = EnvConfig().replace(**own)
    plant = own["plant"]
    monitor = load_config(args.dest / "config.yaml").monitor
    monitor_u = monitor.wind_mps if monitor is not None else 3.0
    default_start = EnvConfig().start_distance_m

    def run(
        source: dict[str, Any], options: dict[str, Any], episodes: int, folder: str, check: float | None = None
    ) -> dict[str, Any]:
        result = evaluate(source, options, WINDS, episodes, args.seed, args.workers, wind_check=check)
        # figures for the agent's own evaluation only, no 2 MB viewer page: the rest is regenerable
        # with the command each table gives, so the shipped folder stays small
        write_results(result, args.dest / folder, figures=folder == "evaluation", view=False)
        print(f"{folder}:\n{format_table(result)}", flush=True)
        return result

    def env_flags(options: dict[str, Any]) -> str:
        """The --env flags that turn the env's defaults into ``options``."""
        default = EnvConfig().replace(plant=options.get("plant", "pointmass")).to_dict()
        resolved = EnvConfig().replace(**options).to_dict()
        flags = []
        for key, value in options.items():
            if key == "plant" or resolved.get(key) == default.get(key):
                continue
            text = json.dumps(value).replace(" ", "")
            flags.append(f"--env {key}={text}")
        return " ".join(flags)

    agent = run(model, own, args.episodes, "evaluation")
    baseline = run({"kind": "controller", "name": "circling"}, own, args.episodes, "baseline_circling")
    crossed = {
        name: run(model, options, args.extra_episodes, f"evaluation_on_{name}") for name, options in others.items()
    }
    searching = run(model, search, args.extra_episodes, "evaluation_search")
    check_u = training_midpoint_mps(str(args.dest / "model.zip"), own)
    checked = run(model, own, args.extra_episodes, "wind_check", check=check_u)
    print(format_check(checked["wind_check"]), flush=True)
    learning_curve_figure(args.dest / "learning_curve.csv", args.dest / "learning_curve.png", agent["bounds"])
    if own_cfg.start_shape == "square":
        half = own_cfg.start_distance_m[1]
        start_text = (
            f"Episodes start uniformly within +-{half:g} m of the thermal's centre in north and east, "
            f"heading {own_cfg.start_heading_deg[0]:g} to {own_cfg.start_heading_deg[1]:g} deg from "
            f"downwind, flight path {own_cfg.start_flight_path_deg:+g} deg"
        )
    else:
        start = own_cfg.start_distance_m
        start_text = (
            f"Episodes start {start[0]:g}-{start[1]:g} m from the thermal's centre at a random bearing and heading"
        )
    speed = "ground speed" if own_cfg.observed_velocity == "ground" and plant == "pointmass" else "airspeed"
    formulation = f", {own_cfg.dynamics} formulation" if plant == "pointmass" else ""
    readme = [
        f"# Shipped agent: {summary['name']} ({summary['algorithm'].upper()}, {plant} plant{formulation})",
        "",
        f"Trained for {summary['simulated_s']:.3g} simulated seconds in {summary['wall_min']:.0f} minutes of "
        "wall-clock time on a 2-core CPU machine (config: `config.yaml`; learning curve: "
        f"`learning_curve.csv`/`.png`, seeded deterministic evaluation at u = {monitor_u:g} m/s during training, "
        f"against simulated seconds and wall-clock time). Shipped policy: {which}.",
        "",
        f"{start_text}, 500 m up, 15 m/s {speed}; 200 s each; deterministic policy; seeds from (base seed, u, "
        "episode), so every table row below flies the same starts as the agent's own row.",
        "",
        *_section(
            f"Agent, {args.episodes} seeded episodes per wind speed",
            agent,
            f"thermalsoar evaluate {dest}/model.zip --episodes {args.episodes} --out {again}/evaluation",
        ),
        *_section(
            "Baseline: scripted circling (30 deg bank, 12 deg AoA), same episodes",
            baseline,
            f"thermalsoar evaluate --controller circling --plant {plant} {env_flags(own)} "
            f"--episodes {args.episodes} --out {again}/baseline_circling",
        ),
    ]
    zip_path = f"{dest}/model.zip"
    for name, result in crossed.items():
        readme += _section(
            f"The same policy on {name}, {args.extra_episodes} episodes per u",
            result,
            f"thermalsoar evaluate {zip_path} {override_flags(zip_path, others[name])} "
            f"--episodes {args.extra_episodes} --out {again}/evaluation_on_{name}",
        )
    readme += [
        *_section(
            f"Search: from the env's default start ({default_start[0]:g}-{default_start[1]:g} m, outside "
            f"the updraft), {args.extra_episodes} episodes per u",
            searching,
            f"thermalsoar evaluate {zip_path} {override_flags(zip_path, search)} "
            f"--episodes {args.extra_episodes} --out {again}/evaluation_search",
        ),
        f"## Wind check: told the wrong u ({check_u:g} m/s) or theta = 0, {args.extra_episodes} episodes per u",
        "",
        f"Reproduce: `thermalsoar evaluate {zip_path} --wind-check --episodes {args.extra_episodes} "
        f"--out {again}/wind_check`",
        "",
        "```",
        format_check(checked["wind_check"]),
        "```",
        "",
    ]
    if args.notes is not None:
        readme += [args.notes.read_text().rstrip(), ""]
    (args.dest / "README.md").write_text("\n".join(readme))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

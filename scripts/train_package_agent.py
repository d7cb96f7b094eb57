"""Package a finished training run as a shipped agent, with its evaluations and baseline.

    python scripts/train_package_agent.py runs/ppo-YYYYmmdd-HHMMSS \
        --dest training/agents/pointmass_nominal --episodes 100 --extra-episodes 20

Copies the small artefacts of the run (final model, resolved config, summary, learning
curve), draws the learning curve, and evaluates, all on seeded episodes over u = 0..6 m/s
with the deterministic policy:

- ``evaluation/``: the agent on its own plant and start distance (``--episodes`` per u;
  the paper's protocol is 100);
- ``baseline_circling/``: the scripted circling controller on exactly the same episodes;
- ``evaluation_on_<other plant>/``: the agent flown on the other plant (the vulture glider
  on the point-mass plant for a JSBSim agent), ``--extra-episodes`` per u;
- ``evaluation_search/``: the agent from the env's default start, 80-150 m out, in the
  sinking ring outside the updraft (a search task), ``--extra-episodes`` per u.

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
from thermalsoar.training.evaluate import evaluate, format_table, write_results
from thermalsoar.training.plots import learning_curve_figure

FILES = ("config.yaml", "summary.json", "learning_curve.csv")
WINDS = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]


def _table_md(result: dict[str, Any]) -> list[str]:
    lines = ["| u (m/s) | climb mean (m/s) | climb std | eta mean | time in thermal | bank std (deg) | terminations |",
             "|---|---|---|---|---|---|---|"]
    for r in result["table"]:
        term = ", ".join(f"{k} {v}" for k, v in sorted(r["terminations"].items()))
        lines.append(f"| {r['wind_mps']:g} | {r['climb_mean_mps']:+.3f} | {r['climb_std_mps']:.3f} | "
                     f"{r['eta_mean']:+.3f} | {r['time_in_thermal_mean']:.2f} | {r['bank_std_deg']:.1f} | {term} |")
    return lines


def _section(title: str, result: dict[str, Any], command: str) -> list[str]:
    b = result["bounds"]
    return [f"## {title}", "", f"v_base = {b['v_base_mps']:+.3f} m/s, v_opt = {b['v_opt_mps']:+.3f} m/s. "
            f"Reproduce: `{command}`", "", *_table_md(result), ""]


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path)
    p.add_argument("--dest", type=Path, default=Path("training/agents/pointmass_nominal"))
    p.add_argument("--episodes", type=int, default=100, help="episodes per u on the agent's own protocol")
    p.add_argument("--extra-episodes", type=int, default=20, help="episodes per u, cross-plant and search")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=2)
    p.add_argument("--notes", type=Path, help="markdown appended to the README (the verdict)")
    p.add_argument("--policy", choices=("final", "best"), default="final",
                   help="ship the run's final model.zip or its best monitored best_model.zip")
    args = p.parse_args()
    args.dest.mkdir(parents=True, exist_ok=True)
    for name in FILES:
        shutil.copyfile(args.run / name, args.dest / name)
    if args.policy == "best":
        shutil.copyfile(args.run / "best_model.zip", args.dest / "model.zip")
        shutil.copyfile(args.run / "best_model.json", args.dest / "best_model.json")
        best = json.loads((args.run / "best_model.json").read_text())
        which = (f"the run's best monitored policy, at {best['step']:.3g} s and {best['wall_s'] / 60:.0f} min "
                 f"(learning-curve climb {best['climb_mean_mps']:+.3f} m/s; `best_model.json`)")
    else:
        shutil.copyfile(args.run / "model.zip", args.dest / "model.zip")
        which = "the run's final policy"
    summary = json.loads((args.dest / "summary.json").read_text())
    dest = args.dest.as_posix()
    model = {"kind": "model", "path": str(args.dest / "model.zip"), "algorithm": summary["algorithm"]}
    own = load_config(args.dest / "config.yaml").env_options()
    own.pop("wind_range_mps", None)
    plant = own["plant"]
    other = "pointmass" if plant == "jsbsim" else "jsbsim"
    cross = {**own, "plant": other}
    cross.pop("glider", None)
    if other == "pointmass":
        cross["glider"] = "vulture"  # the JSBSim aircraft's point-mass twin
    search = {**own}
    search.pop("start_distance_m", None)
    default_start = EnvConfig().start_distance_m

    def run(source: dict[str, Any], options: dict[str, Any], episodes: int, folder: str) -> dict[str, Any]:
        result = evaluate(source, options, WINDS, episodes, args.seed, args.workers)
        write_results(result, args.dest / folder)
        print(f"{folder}:\n{format_table(result)}", flush=True)
        return result

    agent = run(model, own, args.episodes, "evaluation")
    baseline = run({"kind": "controller", "name": "circling"}, own, args.episodes, "baseline_circling")
    on_other = run(model, cross, args.extra_episodes, f"evaluation_on_{other}")
    searching = run(model, search, args.extra_episodes, "evaluation_search")
    learning_curve_figure(args.dest / "learning_curve.csv", args.dest / "learning_curve.png", agent["bounds"])
    start = own.get("start_distance_m", default_start)
    cross_env = " --env glider=vulture" if other == "pointmass" else ""
    readme = [
        f"# Shipped agent: {summary['name']} ({summary['algorithm'].upper()}, {plant} plant)", "",
        f"Trained for {summary['simulated_s']:.3g} simulated seconds in {summary['wall_min']:.0f} minutes of "
        "wall-clock time on a 2-core CPU machine (config: `config.yaml`; learning curve: "
        "`learning_curve.csv`/`.png`, seeded deterministic evaluation at u = 3 m/s during training, "
        f"against simulated seconds and wall-clock time). Shipped policy: {which}.", "",
        f"Episodes start {start[0]:g}-{start[1]:g} m from the thermal's centre at a random bearing and heading, "
        "500 m up, 15 m/s; 200 s each; deterministic policy; seeds from (base seed, u, episode), so every "
        "table row below flies the same starts as the agent's own row.", "",
        *_section(f"Agent, {args.episodes} seeded episodes per wind speed", agent,
                  f"thermalsoar evaluate {dest}/model.zip --episodes {args.episodes}"),
        *_section("Baseline: scripted circling (30 deg bank, 12 deg AoA), same episodes", baseline,
                  f"thermalsoar evaluate --controller circling --plant {plant} --env start_distance_m=[{start[0]:g},"
                  f"{start[1]:g}] --episodes {args.episodes}"),
        *_section(f"Cross-plant: the same policy on the {other} plant, {args.extra_episodes} episodes per u",
                  on_other, f"thermalsoar evaluate {dest}/model.zip --plant {other}{cross_env} "
                  f"--episodes {args.extra_episodes} --out {dest}/evaluation_on_{other}"),
        *_section(f"Search: from the env's default start ({default_start[0]:g}-{default_start[1]:g} m, outside "
                  f"the updraft), {args.extra_episodes} episodes per u", searching,
                  f"thermalsoar evaluate {dest}/model.zip --env start_distance_m=[{default_start[0]:g},"
                  f"{default_start[1]:g}] --episodes {args.extra_episodes} --out {dest}/evaluation_search"),
    ]
    if args.notes is not None:
        readme += [args.notes.read_text().rstrip(), ""]
    (args.dest / "README.md").write_text("\n".join(readme))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

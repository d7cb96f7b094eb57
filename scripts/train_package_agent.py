"""Package a finished training run as a shipped agent, with its evaluation and baseline.

    python scripts/train_package_agent.py runs/sac_fast-YYYYmmdd-HHMMSS \
        --dest training/agents/pointmass_nominal --episodes 20

Copies the small artefacts of the run (final model, resolved config, summary, learning
curve), draws the learning curve, evaluates the agent on the reduced protocol (N
episodes per u over 0..6 m/s, seeded) and the scripted circling controller on exactly
the same episodes, and writes a README with both tables. Replay buffers and TensorBoard
logs stay in the run folder (too big to ship).
"""

from __future__ import annotations

import argparse
import json
import shutil
from pathlib import Path

from thermalsoar.training.evaluate import evaluate, format_table, write_results
from thermalsoar.training.plots import learning_curve_figure

FILES = ("model.zip", "config.yaml", "summary.json", "learning_curve.csv")


def _table_md(result: dict) -> list[str]:
    lines = ["| u (m/s) | climb mean (m/s) | climb std | eta mean | time in thermal | terminations |",
             "|---|---|---|---|---|---|"]
    for r in result["table"]:
        term = ", ".join(f"{k} {v}" for k, v in sorted(r["terminations"].items()))
        lines.append(f"| {r['wind_mps']:g} | {r['climb_mean_mps']:+.3f} | {r['climb_std_mps']:.3f} | "
                     f"{r['eta_mean']:+.3f} | {r['time_in_thermal_mean']:.2f} | {term} |")
    return lines


def main() -> int:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("run", type=Path)
    p.add_argument("--dest", type=Path, default=Path("training/agents/pointmass_nominal"))
    p.add_argument("--episodes", type=int, default=20)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--workers", type=int, default=2)
    args = p.parse_args()
    args.dest.mkdir(parents=True, exist_ok=True)
    for name in FILES:
        shutil.copyfile(args.run / name, args.dest / name)
    summary = json.loads((args.dest / "summary.json").read_text())
    winds = [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0]
    model = {"kind": "model", "path": str(args.dest / "model.zip"), "algorithm": summary["algorithm"]}
    from thermalsoar.training.config import load_config

    env_options = load_config(args.dest / "config.yaml").env_options()
    agent = evaluate(model, env_options, winds, args.episodes, args.seed, args.workers)
    write_results(agent, args.dest / "evaluation")
    baseline = evaluate({"kind": "controller", "name": "circling"}, env_options, winds, args.episodes, args.seed,
                        args.workers)
    write_results(baseline, args.dest / "baseline_circling")
    learning_curve_figure(args.dest / "learning_curve.csv", args.dest / "learning_curve.png", agent["bounds"])
    b = agent["bounds"]
    readme = [
        f"# Shipped agent: {summary['name']} ({summary['algorithm'].upper()}, {summary['plant']} plant)", "",
        f"Trained for {summary['simulated_s']:.0f} simulated seconds in {summary['wall_min']:.0f} minutes of "
        f"wall-clock time on a 2-core CPU machine (config: `config.yaml`; learning curve: "
        f"`learning_curve.csv`/`.png`: seeded deterministic evaluation at u = 3 m/s during training).", "",
        f"Bounds of this glider and thermal: v_base = {b['v_base_mps']:+.3f} m/s, v_opt = {b['v_opt_mps']:+.3f} m/s.",
        "",
        f"## Agent, {args.episodes} seeded episodes per wind speed (deterministic policy)", "",
        *_table_md(agent), "",
        "## Baseline: scripted circling controller (30 deg bank, 12 deg AoA), same episodes", "",
        *_table_md(baseline), "",
        f"Reproduce: `thermalsoar evaluate {args.dest.as_posix()}/model.zip --episodes {args.episodes}` and "
        f"`thermalsoar evaluate --controller circling --plant {summary['plant']} --episodes {args.episodes}`.",
        "",
    ]
    (args.dest / "README.md").write_text("\n".join(readme))
    print(format_table(agent))
    print("baseline (circling):")
    print(format_table(baseline))
    return 0


if __name__ == "__main__":
    raise SystemExit(main())

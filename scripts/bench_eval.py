"""Evaluation throughput: the seeded protocol flown one env at a time against all at once.

    python scripts/bench_eval.py [MODEL.zip] [--episodes 30] [--wind-mps 0 3 6] [--task search|field]

Flies the same seeded episodes (``thermalsoar evaluate``'s seeds) of a point-mass agent
(default: the shipped pointmass_paper) twice, on the scalar env and on the batched env
(training/evaluation/batch_eval.py), after one warm-up episode on each, and prints CPU seconds and
episodes per CPU second of each, their ratio and the largest difference of an episode's
climb between the two. CPU time, so a
loaded machine still gives the per-core figure. Prints figures; asserts nothing.

With ``--task`` it times ``thermalsoar evaluate --task`` instead (training/evaluation/search_eval.py)
for the agent alone, as it runs (the first episode at each figure wind is recorded and
flies on the scalar env) and with every episode forced onto the scalar env.
"""

from __future__ import annotations

import argparse
import time

from thermalsoar.training.episodes import episode_plan
from thermalsoar.training.evaluation.batch_eval import batched_episodes, model_batch_policy
from thermalsoar.training.evaluation.evaluate import episode_row, make_env, policy_actor
from thermalsoar.training.policies.policy import env_options_for, load_model


def measure(model_path: str, winds: list[float], episodes: int) -> dict[str, float]:
    """Fly the seeded plan on both envs; CPU seconds of each, their ratio, the largest climb difference."""
    options = {k: v for k, v in env_options_for(model_path).items() if k != "wind_range_mps"}
    model = load_model(model_path)
    plan = episode_plan(0, winds, episodes)
    policy = model_batch_policy(model)
    env, act = make_env(options), policy_actor(model)
    batched_episodes(policy, options, [(winds[0], 10**6)])  # warm-up: compiled kernels, torch's first calls
    episode_row(env, act, winds[0], 10**6)
    t0 = time.process_time()
    rows = batched_episodes(policy, options, [(u, seed) for u, _, seed in plan])
    batched = time.process_time() - t0
    t0 = time.process_time()
    scalar_rows = [episode_row(env, act, u, seed) for u, _, seed in plan]
    scalar = time.process_time() - t0
    worst = max(abs(a["mean_climb_mps"] - b["mean_climb_mps"]) for a, b in zip(rows, scalar_rows, strict=True))
    return {
        "episodes": len(plan),
        "scalar_cpu_s": scalar,
        "batched_cpu_s": batched,
        "speed_up": scalar / batched,
        "largest_climb_difference_mps": worst,
    }


def measure_task(model_path: str, task: str, winds: list[float], episodes: int) -> dict[str, float]:
    """``evaluate_task`` for the agent, batched as it runs and all on the scalar env."""
    from thermalsoar.training.evaluation import search_eval

    options = {k: v for k, v in env_options_for(model_path).items() if k != "wind_range_mps"}
    args = (task, [("agent", model_path)], options, winds)
    search_eval.evaluate_task(task, [("agent", model_path)], options, winds[:1], 1)  # warm-up
    t0 = time.process_time()
    batched = search_eval.evaluate_task(*args, episodes)
    batched_s = time.process_time() - t0
    real = search_eval._fly_batched
    search_eval._fly_batched = lambda t, sources, o, e, jobs: (jobs, [])
    try:
        t0 = time.process_time()
        scalar = search_eval.evaluate_task(*args, episodes)
        scalar_s = time.process_time() - t0
    finally:
        search_eval._fly_batched = real
    key = "height_kept_m" if task == "field" else "mean_climb_mps"
    worst = max(abs(a[key] - b[key]) for a, b in zip(batched["rows"], scalar["rows"], strict=True))
    return {
        "episodes": len(batched["rows"]),
        "scalar_cpu_s": scalar_s,
        "batched_cpu_s": batched_s,
        "speed_up": scalar_s / batched_s,
        "largest_difference": worst,
        "key": key,
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", nargs="?", default="training/agents/pointmass_paper/model.zip")
    parser.add_argument("--episodes", type=int, default=30)
    parser.add_argument("--wind-mps", "--winds", dest="winds", type=float, nargs="+", default=[0.0, 3.0, 6.0])
    parser.add_argument(
        "--task",
        choices=("search", "field"),
        default=None,
        help="time thermalsoar evaluate --task instead of the paper's protocol",
    )
    args = parser.parse_args()
    if args.task is not None:
        m = measure_task(args.model, args.task, args.winds, args.episodes)
        n = m["episodes"]
        print(f"evaluate --task {args.task}: {n} episodes of {args.model}")
        print(f"  scalar env only:     {m['scalar_cpu_s']:7.2f} CPU s")
        print(f"  batched (as it runs): {m['batched_cpu_s']:7.2f} CPU s")
        print(f"  speed-up {m['speed_up']:.1f}x; largest {m['key']} difference {m['largest_difference']:.2e}")
        return
    m = measure(args.model, args.winds, args.episodes)
    n, scalar, batched = m["episodes"], m["scalar_cpu_s"], m["batched_cpu_s"]
    print(f"{n} episodes of {args.model}")
    print(f"  scalar env, one at a time: {scalar:7.2f} CPU s ({n / scalar:7.1f} episodes per CPU s)")
    print(f"  batched env, all at once:  {batched:7.2f} CPU s ({n / batched:7.1f} episodes per CPU s)")
    print(f"  speed-up {m['speed_up']:.1f}x; largest climb difference {m['largest_climb_difference_mps']:.2e} m/s")


if __name__ == "__main__":
    main()

"""Evaluation throughput: the seeded protocol flown one env at a time against all at once.

    python scripts/bench_eval.py [MODEL.zip] [--episodes 30] [--winds 0 3 6]

Flies the same seeded episodes (``thermalsoar evaluate``'s seeds) of a point-mass agent
(default: the shipped pointmass_paper) twice, on the scalar env and on the batched env
(training/batch_eval.py), after one warm-up episode on each, and prints CPU seconds and
episodes per CPU second of each, their ratio and the largest difference of an episode's
climb between the two. CPU time, so a
loaded machine still gives the per-core figure. Prints figures; asserts nothing.
"""

from __future__ import annotations

import argparse
import time

from thermalsoar.training.batch_eval import batched_episodes, model_batch_policy
from thermalsoar.training.episodes import episode_plan
from thermalsoar.training.evaluate import episode_row, make_env, policy_actor
from thermalsoar.training.policy import env_options_for, load_model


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
    return {"episodes": len(plan), "scalar_cpu_s": scalar, "batched_cpu_s": batched, "speed_up": scalar / batched,
            "largest_climb_difference_mps": worst}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("model", nargs="?", default="training/agents/pointmass_paper/model.zip")
    parser.add_argument("--episodes", type=int, default=30)
    parser.add_argument("--winds", type=float, nargs="+", default=[0.0, 3.0, 6.0])
    args = parser.parse_args()
    m = measure(args.model, args.winds, args.episodes)
    n, scalar, batched = m["episodes"], m["scalar_cpu_s"], m["batched_cpu_s"]
    print(f"{n} episodes of {args.model}")
    print(f"  scalar env, one at a time: {scalar:7.2f} CPU s ({n / scalar:7.1f} episodes per CPU s)")
    print(f"  batched env, all at once:  {batched:7.2f} CPU s ({n / batched:7.1f} episodes per CPU s)")
    print(f"  speed-up {m['speed_up']:.1f}x; largest climb difference {m['largest_climb_difference_mps']:.2e} m/s")


if __name__ == "__main__":
    main()

"""Point-mass env throughput: decision steps (1 s of flight each) per second, one core.

    python scripts/bench_pointmass.py [--seconds 10]

Runs the nominal configuration (54-value observation, RK4 at 0.1 s) with pre-drawn
random actions, resetting at episode ends, pinned to one CPU core, and prints the rate.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from thermalsoar.envs.soaring_env import ThermalSoaringEnv


def bench(seconds: float, policy: str) -> float:
    env = ThermalSoaringEnv()
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.0, 1.0, size=(4096, 2)).astype(np.float32)
    if policy == "hold":
        actions[:] = 0.0
    env.reset(seed=0)
    steps = 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        for _ in range(200):
            _, _, terminated, truncated, _ = env.step(actions[steps % len(actions)])
            steps += 1
            if terminated or truncated:
                env.reset()
    return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    for policy in ("random", "hold"):
        rate = bench(args.seconds, policy)
        print(f"point-mass env, nominal config, {policy} actions: {rate:,.0f} steps/s (1 step = 1 s of flight)")


if __name__ == "__main__":
    main()

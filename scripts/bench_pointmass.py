"""Point-mass env throughput: decision steps (1 s of flight each) per second, one core.

    python scripts/bench_pointmass.py [--seconds 10] [--n-envs 1024]

Runs the nominal configuration (54-value observation, the env's default integration: adaptive
Dormand-Prince at 1e-5 for the "paper" formulation) with pre-drawn
random actions, resetting at episode ends, pinned to one CPU core, and prints the rate
of the single env (``ThermalSoaringEnv``, random and held actions) and of the batched env
(``PointMassVecEnv``, N envs stepped as arrays, SB3 auto-resets) measured in the same run,
with their ratio. Compilation (numba) happens before the clock starts.
"""

from __future__ import annotations

import argparse
import os
import time

import numpy as np

from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.envs.vec_env import PointMassVecEnv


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


def bench_batched(seconds: float, n_envs: int) -> float:
    env = PointMassVecEnv(n_envs, seed=0)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.0, 1.0, size=(16, n_envs, 2)).astype(np.float32)
    env.reset()
    for a in actions[:2]:  # warm-up: compiled kernels, first auto-resets
        env.step(a)
    steps = 0
    start = time.perf_counter()
    while time.perf_counter() - start < seconds:
        env.step(actions[(steps // n_envs) % len(actions)])
        steps += n_envs
    return steps / (time.perf_counter() - start)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0)
    parser.add_argument("--n-envs", type=int, default=1024, help="envs of the batched env (default 1024)")
    args = parser.parse_args()
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    rates = {}
    for policy in ("random", "hold"):
        rates[policy] = bench(args.seconds, policy)
        print(f"point-mass env, nominal config, {policy} actions: {rates[policy]:,.0f} steps/s "
              "(1 step = 1 s of flight)")
    batched = bench_batched(args.seconds, args.n_envs)
    print(f"batched point-mass env (PointMassVecEnv), N = {args.n_envs}, nominal config, random actions: "
          f"{batched:,.0f} steps/s = {batched / rates['random']:.1f} x the single env")


if __name__ == "__main__":
    main()

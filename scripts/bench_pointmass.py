"""Point-mass env throughput: decision steps (1 s of flight each) per second, one core.

    python scripts/bench_pointmass.py [--seconds 10] [--n-envs 1024]

Runs the nominal configuration (54-value observation, the "paper" formulation at the
env's default integration, adaptive Dormand-Prince at 1e-3) with pre-drawn random
actions, resetting at episode ends, pinned to one CPU core, and prints:

- the single env (``ThermalSoaringEnv``) with random and held actions;
- the batched env (``PointMassVecEnv``, N envs stepped as arrays, SB3 auto-resets) with
  random actions, and its ratio to the single env;
- the batched env at the other integrations (1e-5, the verification setting, and RK4 at
  0.1 s), random and held actions;
- where a batched step's time goes (the plant's kernel, resets, observations, infos...).

CPU time is measured (``time.process_time``), so a busy machine does not distort the
figures much; compilation (numba) happens before the clock starts. The garbage
collector is frozen after set-up, as ``thermalsoar train`` does (see train.py).
"""

from __future__ import annotations

import argparse
import gc
import os
import time
from collections import defaultdict
from typing import Any

import numpy as np

from thermalsoar.envs import pointmass_flight, vec_env
from thermalsoar.envs.soaring_env import ThermalSoaringEnv
from thermalsoar.training.learn.sb3_vec_env import PointMassVecEnv


def bench(seconds: float, policy: str) -> float:
    env = ThermalSoaringEnv()
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.0, 1.0, size=(4096, 2)).astype(np.float32)
    if policy == "hold":
        actions[:] = 0.0
    env.reset(seed=0)
    steps = 0
    start = time.process_time()
    while time.process_time() - start < seconds:
        for _ in range(200):
            _, _, terminated, truncated, _ = env.step(actions[steps % len(actions)])
            steps += 1
            if terminated or truncated:
                env.reset()
    return steps / (time.process_time() - start)


def bench_batched(seconds: float, n_envs: int, policy: str = "random", **options: Any) -> float:
    env = PointMassVecEnv(n_envs, seed=0, **options)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.0, 1.0, size=(16, n_envs, 2)).astype(np.float32)
    if policy == "hold":
        actions[:] = 0.0
    env.reset()
    for a in actions[:2]:  # warm-up: compiled kernels, first auto-resets
        env.step(a)
    gc.freeze()
    steps = 0
    start = time.process_time()
    while time.process_time() - start < seconds:
        env.step(actions[(steps // n_envs) % len(actions)])
        steps += n_envs
    return steps / (time.process_time() - start)


def profile_batched(seconds: float, n_envs: int) -> dict[str, float]:
    """CPU ms per batched step spent in each part (the rest: the step's own array work)."""
    spent: dict[str, float] = defaultdict(float)

    def timed(owner: Any, name: str, label: str) -> None:
        inner = getattr(owner, name)

        def wrapper(*args: Any, **kwargs: Any) -> Any:
            t = time.process_time()
            try:
                return inner(*args, **kwargs)
            finally:
                spent[label] += time.process_time() - t

        setattr(owner, name, wrapper)

    timed(pointmass_flight, "advance_gliders", "plant kernel (integration)")
    timed(pointmass_flight, "glider_outputs", "plant outputs")
    timed(PointMassVecEnv, "_reset_envs", "resets (starts, plant, first frames)")
    timed(PointMassVecEnv, "_frames", "observation frames")
    timed(PointMassVecEnv, "_episode_summaries", "episode summaries")
    timed(vec_env, "lazy_infos", "info dicts")
    env = PointMassVecEnv(n_envs, seed=0)
    rng = np.random.default_rng(0)
    actions = rng.uniform(-1.0, 1.0, size=(16, n_envs, 2)).astype(np.float32)
    env.reset()
    for a in actions[:2]:
        env.step(a)
    gc.freeze()
    spent.clear()
    steps, start = 0, time.process_time()
    while time.process_time() - start < seconds:
        env.step(actions[steps % len(actions)])
        steps += 1
    total = time.process_time() - start
    out = {label: 1e3 * v / steps for label, v in spent.items()}
    out["step total"] = 1e3 * total / steps
    return out


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seconds", type=float, default=10.0, help="CPU seconds per measurement (default 10)")
    parser.add_argument("--n-envs", type=int, default=1024, help="envs of the batched env (default 1024)")
    args = parser.parse_args()
    if not 0.5 <= args.seconds <= 600:
        parser.error(f"--seconds must be in [0.5, 600], got {args.seconds}")
    if not 1 <= args.n_envs <= 100_000:
        parser.error(f"--n-envs must be in [1, 100000], got {args.n_envs}")
    if hasattr(os, "sched_setaffinity"):
        os.sched_setaffinity(0, {sorted(os.sched_getaffinity(0))[0]})
    rates = {}
    for policy in ("random", "hold"):
        rates[policy] = bench(args.seconds, policy)
        print(
            f"point-mass env, nominal config, {policy} actions: {rates[policy]:,.0f} steps/s (1 step = 1 s of flight)"
        )
    batched = bench_batched(args.seconds, args.n_envs)
    print(
        f"batched point-mass env (PointMassVecEnv), N = {args.n_envs}, nominal config, random actions: "
        f"{batched:,.0f} steps/s = {batched / rates['random']:.1f} x the single env"
    )
    for label, options in (
        ("adaptive at 1e-5 (verification)", {"pointmass_tolerance": 1e-5}),
        ("RK4 at 0.1 s", {"pointmass_tolerance": None}),
    ):
        for policy in ("random", "hold"):
            rate = bench_batched(min(args.seconds, 5.0), args.n_envs, policy, **options)
            print(f"  batched, {label}, {policy} actions: {rate:,.0f} steps/s")
    print(
        f"where a batched step's CPU time goes (N = {args.n_envs}, random actions, ms per step; the resets "
        "include their own plant outputs, frames and infos):"
    )
    for label, ms in profile_batched(min(args.seconds, 5.0), args.n_envs).items():
        print(f"  {label:40s} {ms:6.2f}")


if __name__ == "__main__":
    main()

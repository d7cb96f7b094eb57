"""Every figure of the "Soar in a minute" targets, one after another, with a summary table.

    python scripts/bench_train.py --all [--threads 1] [--out DIR]

Run by ``bench_train.py --all`` (which passes its ``bench_config``, the one-config
benchmark), in this order:

- the batched env at N = 1024 (``bench_pointmass.bench_batched``, random actions and
  resets, one core, CPU time): target >= 300,000 decisions/s and >= 40x the single env;
- evaluation on the batched env (``bench_eval.measure``: 30 seeded episodes per u = 0, 3,
  6 on both envs, CPU time): target >= 20x the scalar env on the same episodes;
- PPO 64-64 (``quickstart.yaml``), 90 s from scratch: target eta >= 0.8 at u = 3 with
  every monitored episode stable within 60 s; PPO 200-200 (the same recipe with the
  paper's networks), 150 s: the same within 120 s;
- SAC and DDPG on the batched env (``sac_batched.yaml``, ``ddpg_batched.yaml``), 60 s
  each: target >= 5,000 simulated s per wall s;
- JSBSim, one PPO job (``jsbsim_ppo.yaml``, 8 FDMs in worker processes), 90 s: target
  >= 1,500 simulated s per wall s on 2 cores.

The training rows give the wall-clock rate and, from the CPU time of the learner and its
env workers, the rate two free cores would give; on a busy machine read the second. A
benchmark prints figures and asserts nothing. About 12 minutes; run it on a quiet machine.
"""

from __future__ import annotations

import os
import time
from collections.abc import Callable
from pathlib import Path
from typing import Any

from bench_eval import measure
from bench_pointmass import bench, bench_batched

from thermalsoar.training.config import load_config

CONFIGS = Path(__file__).resolve().parent.parent / "training" / "configs"
SHIPPED_POINTMASS_AGENT = Path(__file__).resolve().parent.parent / "training" / "agents" / "paper_scratch" / "model.zip"


def _one_core(fn: Callable[[], Any]) -> Any:
    """``fn()`` pinned to one core (the single-core figures), the affinity restored after."""
    if not hasattr(os, "sched_setaffinity"):
        return fn()
    cores = os.sched_getaffinity(0)
    os.sched_setaffinity(0, {min(cores)})
    try:
        return fn()
    finally:
        os.sched_setaffinity(0, cores)


def _training_rows(
    out: Path, threads: int, workers: int, bench_config: Callable[..., dict[str, Any]], scale: float
) -> list[dict]:
    quick = load_config(CONFIGS / "quickstart.yaml")
    networks = {**quick.to_dict()["algorithm"], "actor": [200, 200], "critic": [200, 200]}
    big = quick.replace(name="quickstart_200", algorithm=networks)
    runs = [
        (quick, "PPO 64-64 (quickstart.yaml)", 90.0, 5),
        (big, "PPO 200-200 (quickstart.yaml, the paper's networks)", 150.0, 5),
        (load_config(CONFIGS / "sac_batched.yaml"), "SAC 64-64 (sac_batched.yaml)", 60.0, 0),
        (load_config(CONFIGS / "ddpg_batched.yaml"), "DDPG 200-200 (ddpg_batched.yaml)", 60.0, 0),
        (load_config(CONFIGS / "jsbsim_ppo.yaml"), "JSBSim PPO (jsbsim_ppo.yaml)", 90.0, 0),
    ]
    return [
        bench_config(cfg, label, budget * scale, threads, episodes, workers, out)
        for cfg, label, budget, episodes in runs
    ]


def run_all(
    out: Path, threads: int, workers: int, bench_config: Callable[..., dict[str, Any]], scale: float = 1.0
) -> None:
    """Measure every figure of the module's list, printing each as it lands, then the summary
    (``scale`` shortens every measurement, for a smoke run; the targets need 1)."""
    t0 = time.monotonic()
    print("env: single and batched point-mass env, random actions, one core (CPU time)", flush=True)
    single = _one_core(lambda: bench(5.0 * scale, "random"))
    batched = _one_core(lambda: bench_batched(5.0 * scale, 1024))
    print(
        f"  single env {single:,.0f} decisions/s; batched N = 1024 {batched:,.0f} decisions/s "
        f"= {batched / single:.1f}x",
        flush=True,
    )
    print(
        f"evaluation: {SHIPPED_POINTMASS_AGENT.parent.name}, 30 seeded episodes per u = 0, 3, 6 on both envs "
        "(CPU time)",
        flush=True,
    )
    ev = _one_core(lambda: measure(str(SHIPPED_POINTMASS_AGENT), [0.0, 3.0, 6.0], max(1, round(30 * scale))))
    print(
        f"  scalar {ev['scalar_cpu_s']:.1f} CPU s, batched {ev['batched_cpu_s']:.1f} CPU s: {ev['speed_up']:.1f}x; "
        f"largest climb difference {ev['largest_climb_difference_mps']:.1e} m/s",
        flush=True,
    )
    rows = _training_rows(out, threads, workers, bench_config, scale)

    def reached(row: dict, limit_s: float) -> tuple[str, bool]:
        hit = row["eta_0_8_at_u3_stable"]
        if hit is None:
            return f"not within {row['wall_s']:.0f} s", False
        return f"{hit[0]:.0f} s ({hit[1]:,.0f} sim s)", hit[0] <= limit_s

    table: list[tuple[str, str, str, bool]] = [
        (
            "batched env, N = 1024, one core",
            f"{batched:,.0f} /s, {batched / single:.1f}x",
            ">= 300,000 /s, >= 40x",
            batched >= 300_000 and batched >= 40 * single,
        ),
        ("evaluation, batched against scalar", f"{ev['speed_up']:.1f}x", ">= 20x", ev["speed_up"] >= 20.0),
    ]
    for row, limit in ((rows[0], 60.0), (rows[1], 120.0)):
        text, ok = reached(row, limit)
        table.append((f"{row['label']}: eta >= 0.8 at u = 3, all stable", text, f"<= {limit:.0f} s", ok))
    for row in rows[2:4]:
        rate, free = row["sim_s_per_wall_s"], row["sim_s_per_wall_s_2_free_cores"]
        table.append(
            (
                f"{row['label']}: simulated s per wall s",
                f"{rate:,.0f} ({free:,.0f} on 2 free cores)",
                ">= 5,000",
                rate >= 5_000,
            )
        )
    js = rows[4]
    table.append(
        (
            f"{js['label']}: simulated s per wall s",
            f"{js['sim_s_per_wall_s']:,.0f} ({js['sim_s_per_wall_s_2_free_cores']:,.0f} on 2 free cores)",
            ">= 1,500 on 2 cores",
            js["sim_s_per_wall_s"] >= 1_500,
        )
    )
    print(
        f"\nsummary ({time.monotonic() - t0:.0f} s, {os.cpu_count()} cores; load average "
        f"{os.getloadavg()[0]:.1f} at the end):"
    )
    print("| figure | measured | target | met |\n|---|---|---|---|")
    for what, measured, target, ok in table:
        print(f"| {what} | {measured} | {target} | {'yes' if ok else 'no'} |")

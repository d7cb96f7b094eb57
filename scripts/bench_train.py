"""End-to-end training benchmark of one config: throughput, time to eta >= 0.8, final eta.

    python scripts/bench_train.py CONFIG [--budget-s 300] [--threads 1] [--eval-episodes 10]
    python scripts/bench_train.py --all        # every "Soar in a minute" figure, about 12 minutes

Trains CONFIG exactly as ``thermalsoar train`` does (fresh run folder under --out, monitor,
checkpoints and curriculum included) for at most --budget-s seconds of wall-clock time or
the config's step budget, whichever ends first, then prints:

- simulated seconds per wall-clock second, end to end (the monitor's evaluations and the
  checkpoints count: they are part of training);
- the CPU time it took, the learner's process and its env worker processes apart, per
  simulated second, and the rate two free cores would give at that cost (on a shared
  machine the wall-clock rate measures the neighbours; the CPU time does not);
- the wall-clock and simulated seconds to the first learning-curve row (the monitor's
  seeded deterministic episodes, ``learning_curve.csv``) with eta >= 0.8 at u = 3 m/s;
- the final policy's eta at u = 1, 3 and 6 m/s over --eval-episodes seeded episodes each
  (``thermalsoar evaluate``'s protocol and episode seeds, so runs compare episode by episode).

Benchmarks print figures; nothing here asserts a target. Run one at a time on a quiet
machine: the two cores are the resource being measured.
"""

from __future__ import annotations

import argparse
import csv
import json
import os
import tempfile
import threading
import time
from pathlib import Path
from typing import Any

from bench_all import run_all  # the sibling script (python scripts/bench_train.py puts scripts/ on the path)

from thermalsoar.training.config import TrainConfig, load_config, save_config
from thermalsoar.training.evaluation.evaluate import evaluate
from thermalsoar.training.learn.build import vec_env_kind
from thermalsoar.training.learn.train import new_run_folder, train

ETA_TARGET = 0.8
TARGET_WIND_MPS = 3.0
EVAL_WINDS = (1.0, 3.0, 6.0)


def first_reaching(curve: Path, decision_s: float, stable: bool) -> tuple[float, float] | None:
    """(wall s, simulated s) of the first learning-curve row at u = 3 with eta >= 0.8 (with
    ``stable``: and no monitored episode ending in a loop, whose short zoom climbs can
    average a high eta without soaring)."""
    if not curve.is_file():
        return None
    for row in csv.DictReader(curve.open()):
        if (
            float(row["wind_mps"]) == TARGET_WIND_MPS
            and float(row["eta_mean"]) >= ETA_TARGET
            and (not stable or float(row["stable_frac"]) == 1.0)
        ):
            return float(row["wall_s"]), int(row["step"]) * decision_s
    return None


class DescendantsCPU:
    """CPU seconds of this process's descendants (SubprocVecEnv's workers are the
    forkserver's children, which ``getrusage(RUSAGE_CHILDREN)`` never sees): a thread
    reads their ``/proc/PID/stat`` every ``every_s`` and keeps each one's last figure (a
    worker's last fraction of a second before it exits is missed). Linux only; 0 elsewhere."""

    def __init__(self, every_s: float = 0.5) -> None:
        self.every_s = every_s
        self.last: dict[int, float] = {}
        self._stop = threading.Event()
        self._thread = threading.Thread(target=self._loop, daemon=True)
        self._tick = os.sysconf("SC_CLK_TCK") if hasattr(os, "sysconf") else 100

    def _sample(self) -> None:
        stats: dict[int, tuple[int, float]] = {}
        for entry in os.listdir("/proc"):
            if entry.isdigit():
                try:
                    fields = Path(f"/proc/{entry}/stat").read_text().rsplit(")", 1)[1].split()
                except OSError:
                    continue
                stats[int(entry)] = (int(fields[1]), (int(fields[11]) + int(fields[12])) / self._tick)
        family = {os.getpid()}
        grew = True
        while grew:
            grew = False
            for pid, (ppid, _) in stats.items():
                if ppid in family and pid not in family:
                    family.add(pid)
                    grew = True
        for pid in family - {os.getpid()}:
            self.last[pid] = stats[pid][1]

    def _loop(self) -> None:
        while not self._stop.wait(self.every_s):
            self._sample()

    def __enter__(self) -> DescendantsCPU:
        if Path("/proc/self/stat").is_file():
            self._thread.start()
        return self

    def __exit__(self, *exc: object) -> None:
        self._stop.set()

    @property
    def seconds(self) -> float:
        return sum(self.last.values())


def bench_config(
    cfg: TrainConfig, label: str, budget_s: float, threads: int, eval_episodes: int, workers: int, out: Path
) -> dict[str, Any]:
    """Train ``cfg`` for at most ``budget_s`` of wall clock as ``thermalsoar train`` does, print
    and return its figures (the module docstring's list)."""
    run = new_run_folder(out, cfg.name)
    save_config(cfg, run / "config.yaml")
    a = cfg.algorithm
    print(
        f"{label}: {a.name} {list(a.actor)}, plant {cfg.plant}, {cfg.n_envs} envs ({vec_env_kind(cfg)}), "
        f"torch threads {threads}; run folder {run}",
        flush=True,
    )
    t0 = time.monotonic()
    cpu0 = time.process_time()
    with DescendantsCPU() as workers_cpu:
        summary = train(cfg, run, progress=False, threads=threads, max_wall_s=budget_s)
    wall = time.monotonic() - t0
    learner_cpu, env_cpu = time.process_time() - cpu0, workers_cpu.seconds
    decision_s = cfg.env_config().decision_s
    simulated = summary["num_timesteps"] * decision_s
    print(
        f"  end to end: {simulated:,.0f} simulated s in {wall:,.0f} s of wall-clock time = "
        f"{simulated / wall:,.0f} simulated s per wall s"
    )
    cpu_ms = 1e3 * (learner_cpu + env_cpu) / simulated
    free_rate = 2e3 / cpu_ms
    print(
        f"  CPU time: learner process {learner_cpu:,.0f} s, env worker processes {env_cpu:,.0f} s = "
        f"{cpu_ms:.2f} CPU ms per simulated s ({1e3 * learner_cpu / simulated:.2f} + "
        f"{1e3 * env_cpu / simulated:.2f}): {free_rate:,.0f} simulated s per wall s on 2 free cores"
    )

    curve = run / "learning_curve.csv"
    reached = {stable: first_reaching(curve, decision_s, stable) for stable in (False, True)}
    for stable, what in ((False, ""), (True, ", every episode stable")):
        what = f"  eta >= {ETA_TARGET} at u = 3 (monitor seeds{what})"
        if cfg.monitor is None or cfg.monitor.wind_mps != TARGET_WIND_MPS:
            print(f"{what}: n/a (the config's monitor does not fly u = 3 m/s)")
        elif reached[stable] is None:
            print(f"{what}: not reached within the budget")
        else:
            wall_s, sim_s = reached[stable]
            print(f"{what}: after {wall_s:,.0f} s of wall-clock time, {sim_s:,.0f} simulated s")

    etas: dict[float, float] = {}
    if eval_episodes > 0:
        env_options = {k: v for k, v in cfg.env_options().items() if k != "wind_range_mps"}
        source = {"kind": "model", "path": str(run / "model.zip"), "algorithm": a.name}
        result = evaluate(
            source, env_options, EVAL_WINDS, eval_episodes, base_seed=0, workers=workers, record_episodes=0
        )
        etas = {row["wind_mps"]: row["eta_mean"] for row in result["table"]}
        print(
            f"  final eta ({eval_episodes} seeded episodes per u): "
            + ", ".join(f"u = {u:g}: {etas[u]:+.2f}" for u in EVAL_WINDS)
        )
    figures = {
        "label": label,
        "name": cfg.name,
        "wall_s": wall,
        "simulated_s": simulated,
        "sim_s_per_wall_s": simulated / wall,
        "sim_s_per_wall_s_2_free_cores": free_rate,
        "eta_0_8_at_u3": reached[False],
        "eta_0_8_at_u3_stable": reached[True],
        "final_eta": etas,
        "threads": threads,
        "n_envs": cfg.n_envs,
    }
    (run / "bench.json").write_text(json.dumps(figures, indent=2))
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", nargs="?", help="training config (YAML); or --all")
    parser.add_argument(
        "--all",
        action="store_true",
        help="every figure of the 'Soar in a minute' targets in one run (bench_all.py's list)",
    )
    parser.add_argument("--budget-s", type=float, default=300.0, help="wall-clock budget of the training, s")
    parser.add_argument("--threads", type=int, default=1, help="torch threads of the learner (default 1)")
    parser.add_argument("--n-envs", type=int, help="override the config's n_envs")
    parser.add_argument("--eval-episodes", type=int, default=10, help="episodes per wind speed (default 10)")
    parser.add_argument("--workers", type=int, default=2, help="evaluation processes (default 2)")
    parser.add_argument("--out", help="parent folder of the run folder (default: a temporary folder)")
    args = parser.parse_args()
    if not 1 <= args.threads <= 64:
        parser.error(f"--threads must be in [1, 64], got {args.threads}")
    if not 0 <= args.eval_episodes <= 1000:
        parser.error(f"--eval-episodes must be in [0, 1000], got {args.eval_episodes}")
    if not 10.0 <= args.budget_s <= 86400.0:
        parser.error(f"--budget-s must be in [10, 86400] s, got {args.budget_s}")
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="bench_train-"))
    if args.all:
        if args.config is not None:
            parser.error("give a CONFIG or --all, not both")
        run_all(out, args.threads, args.workers, bench_config)
        return
    if args.config is None:
        parser.error("give a training CONFIG (YAML), or --all")
    cfg = load_config(args.config)
    if args.n_envs is not None:
        cfg = cfg.replace(n_envs=args.n_envs)
    bench_config(cfg, args.config, args.budget_s, args.threads, args.eval_episodes, args.workers, out)


if __name__ == "__main__":
    main()

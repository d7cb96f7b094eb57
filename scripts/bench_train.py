"""End-to-end training benchmark of one config: throughput, time to eta >= 0.8, final eta.

    python scripts/bench_train.py CONFIG [--budget-s 300] [--threads 1] [--eval-episodes 10]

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

from thermalsoar.training.config import load_config, save_config
from thermalsoar.training.evaluate import evaluate
from thermalsoar.training.train import new_run_folder, train, vec_env_kind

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
        if float(row["wind_mps"]) == TARGET_WIND_MPS and float(row["eta_mean"]) >= ETA_TARGET \
                and (not stable or float(row["stable_frac"]) == 1.0):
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


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("config", help="training config (YAML)")
    parser.add_argument("--budget-s", type=float, default=300.0, help="wall-clock budget of the training, s")
    parser.add_argument("--threads", type=int, default=1, help="torch threads of the learner (default 1)")
    parser.add_argument("--n-envs", type=int, help="override the config's n_envs")
    parser.add_argument("--eval-episodes", type=int, default=10, help="episodes per wind speed (default 10)")
    parser.add_argument("--workers", type=int, default=2, help="evaluation processes (default 2)")
    parser.add_argument("--out", help="parent folder of the run folder (default: a temporary folder)")
    args = parser.parse_args()

    cfg = load_config(args.config)
    if args.n_envs is not None:
        cfg = cfg.replace(n_envs=args.n_envs)
    out = Path(args.out) if args.out else Path(tempfile.mkdtemp(prefix="bench_train-"))
    run = new_run_folder(out, cfg.name)
    save_config(cfg, run / "config.yaml")
    a = cfg.algorithm
    print(f"{args.config}: {a.name}, plant {cfg.plant}, {cfg.n_envs} envs ({vec_env_kind(cfg)}), "
          f"n_steps {a.n_steps}, batch {a.batch_size}, epochs {a.n_epochs}, torch threads {args.threads}; "
          f"run folder {run}")

    t0 = time.monotonic()
    cpu0 = time.process_time()
    with DescendantsCPU() as workers:
        summary = train(cfg, run, progress=False, threads=args.threads, max_wall_s=args.budget_s)
    wall = time.monotonic() - t0
    learner_cpu, workers_cpu = time.process_time() - cpu0, workers.seconds
    decision_s = cfg.env_config().decision_s
    simulated = summary["num_timesteps"] * decision_s
    print(f"end to end: {simulated:,.0f} simulated s in {wall:,.0f} s of wall-clock time = "
          f"{simulated / wall:,.0f} simulated s per wall s")
    cpu_ms = 1e3 * (learner_cpu + workers_cpu) / simulated
    print(f"CPU time: learner process {learner_cpu:,.0f} s, env worker processes {workers_cpu:,.0f} s = "
          f"{cpu_ms:.2f} CPU ms per simulated s ({1e3 * learner_cpu / simulated:.2f} + "
          f"{1e3 * workers_cpu / simulated:.2f}): {2e3 / cpu_ms:,.0f} simulated s per wall s on 2 free cores")

    curve = run / "learning_curve.csv"
    reached = {stable: first_reaching(curve, decision_s, stable) for stable in (False, True)}
    for stable, label in ((False, ""), (True, ", every episode stable")):
        what = f"eta >= {ETA_TARGET} at u = 3 (monitor seeds{label})"
        if cfg.monitor is None or cfg.monitor.wind_mps != TARGET_WIND_MPS:
            print(f"{what}: n/a (the config's monitor does not fly u = 3 m/s)")
        elif reached[stable] is None:
            print(f"{what}: not reached within the budget")
        else:
            wall_s, sim_s = reached[stable]
            print(f"{what}: after {wall_s:,.0f} s of wall-clock time, {sim_s:,.0f} simulated s")

    env_options = {k: v for k, v in cfg.env_options().items() if k != "wind_range_mps"}
    source = {"kind": "model", "path": str(run / "model.zip"), "algorithm": a.name}
    result = evaluate(source, env_options, EVAL_WINDS, args.eval_episodes, base_seed=0, workers=args.workers,
                      record_episodes=0)
    etas = {row["wind_mps"]: row["eta_mean"] for row in result["table"]}
    print(f"final eta ({args.eval_episodes} seeded episodes per u): "
          + ", ".join(f"u = {u:g}: {etas[u]:+.2f}" for u in EVAL_WINDS))
    (run / "bench.json").write_text(json.dumps({
        "config": args.config, "wall_s": wall, "simulated_s": simulated, "sim_s_per_wall_s": simulated / wall,
        "eta_0_8_at_u3": reached[False], "eta_0_8_at_u3_stable": reached[True],
        "final_eta": etas, "threads": args.threads, "n_envs": cfg.n_envs,
    }, indent=2))


if __name__ == "__main__":
    main()

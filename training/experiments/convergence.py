"""Convergence at every wind speed, from the policies saved along each run's learning curve.

An experiment's learning curve is flown at one wind (``curve_wind_mps``, 3 m/s for most),
so "flat over the last fifth" there says nothing about strong wind, where the nominal
agent is still learning long after it has mastered u = 3. A run trained with
``thermalsoar experiment NAME --snapshots`` keeps its policy at every curve point
(``RUN/snapshots/``); ``--convergence`` then flies each of them at every wind of the
experiment and writes:

- ``convergence.csv``: one row per variant, seed, snapshot step and wind (seeded
  deterministic episodes, the same starts for every snapshot);
- ``convergence.png``: eta against training time, one panel per wind, a line per variant;
- and the report's "Converged at every wind?" table (:func:`by_wind`), the same straight-line
  test as the curve's (:func:`last_fifth_change`) applied per wind.
"""

from __future__ import annotations

import csv
import json
import re
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from thermalsoar.training.experiments.curve import SNAPSHOT_DIR, UNSTABLE

FILE_NAME = "convergence.csv"
FIGURE_NAME = "convergence.png"
FIELDS = ("variant", "seed", "step", "wind_mps", "episodes", "eta_mean", "climb_mean_mps", "stable_frac")
#: the curve's own seeds (curve.LearningCurveCallback), so the u = 3 rows repeat its points
SEED = 12345
_STEP = re.compile(r"snapshot_(\d+)\.zip$")


def snapshots(run: Path) -> list[tuple[int, Path]]:
    """A run folder's saved policies as (step, path), in training order."""
    found = []
    for path in (Path(run) / SNAPSHOT_DIR).glob("snapshot_*.zip"):
        m = _STEP.search(path.name)
        if m:
            found.append((int(m.group(1)), path))
    return sorted(found)


def fly(
    jobs: Sequence[dict[str, Any]],
    winds: Sequence[float],
    episodes: int,
    progress: Any = print,
) -> list[dict[str, Any]]:
    """Fly every snapshot of every finished job (its ``result.json`` content, which names
    the run and its evaluation options) at each wind: ``episodes`` seeded deterministic
    episodes, batched where the options allow. Jobs without snapshots are skipped."""
    # lazy: load Stable-Baselines3 and numba, which importing this module does not need
    from thermalsoar.training.evaluation.batch_eval import model_job_rows
    from thermalsoar.training.evaluation.evaluate import make_env
    from thermalsoar.training.policies.policy import algorithm_of, load_model

    if episodes < 1:
        raise ValueError(f"episodes must be >= 1, got {episodes}")
    rows: list[dict[str, Any]] = []
    for job in jobs:
        run = Path(job["run_dir"])
        saved = snapshots(run)
        if not saved:
            continue
        options = dict(job["env_options"])
        env = make_env(options)
        algorithm = algorithm_of(saved[0][1])
        try:
            for step, path in saved:
                model = load_model(path, algorithm)
                seeds = [SEED + i for i in range(episodes)]
                flown = model_job_rows(model, env, options, [(float(u), seed) for u in winds for seed in seeds])
                for k, u in enumerate(winds):  # one batch for every wind, then a row per wind
                    at_u = flown[k * episodes : (k + 1) * episodes]
                    rows.append(
                        {
                            "variant": job["variant"],
                            "seed": int(job["seed"]),
                            "step": step,
                            "wind_mps": float(u),
                            "episodes": episodes,
                            "eta_mean": sum(r["eta"] for r in at_u) / episodes,
                            "climb_mean_mps": sum(r["mean_climb_mps"] for r in at_u) / episodes,
                            "stable_frac": sum(r["termination"] not in UNSTABLE for r in at_u) / episodes,
                        }
                    )
                progress(f"  {job['variant']} seed {job['seed']}: snapshot at {step:.3g} s flown at {len(winds)} winds")
        finally:
            env.close()
    return rows


def write(rows: Sequence[dict[str, Any]], out: Path) -> Path:
    """``out/convergence.csv``."""
    path = Path(out) / FILE_NAME
    with path.open("w", newline="") as fh:
        w = csv.DictWriter(fh, fieldnames=FIELDS)
        w.writeheader()
        w.writerows({k: r[k] for k in FIELDS} for r in rows)
    return path


def read(out: Path) -> list[dict[str, Any]]:
    """The rows of ``out/convergence.csv`` ([] when there is none)."""
    path = Path(out) / FILE_NAME
    if not path.is_file():
        return []
    rows = []
    with path.open(newline="") as fh:
        for r in csv.DictReader(fh):
            rows.append(
                {
                    "variant": r["variant"],
                    "seed": int(r["seed"]),
                    "step": int(r["step"]),
                    "wind_mps": float(r["wind_mps"]),
                    "episodes": int(r["episodes"]),
                    "eta_mean": float(r["eta_mean"]),
                    "climb_mean_mps": float(r["climb_mean_mps"]),
                    "stable_frac": float(r["stable_frac"]),
                }
            )
    return rows


def last_fifth_change(runs: list[dict[str, Any]], fraction: float = 0.2) -> dict[str, Any] | None:
    """Whether a variant's learning curves are flat over their last ``fraction`` of the
    training: per seed, the change in eta over that span from a straight-line fit (a
    single noisy point cannot decide it), then the mean and standard error over seeds.
    Flat: the mean change is within two standard errors of 0, or under 0.05 in eta.
    None without curves of at least three points in that span."""
    changes, start = [], None
    for j in runs:
        rows = [r for r in j.get("curve") or () if r.get("eta_mean") is not None]
        if not rows:
            continue
        last = max(float(r["step"]) for r in rows)
        span = [(float(r["step"]), float(r["eta_mean"])) for r in rows if float(r["step"]) >= (1 - fraction) * last]
        if len(span) < 3:
            continue
        x, y = np.array(span).T
        if np.ptp(x) <= 0:
            continue
        slope = np.polyfit(x, y, 1)[0]
        changes.append(float(slope * np.ptp(x)))
        start = (1 - fraction) * last if start is None else min(start, (1 - fraction) * last)
    if not changes:
        return None
    mean = float(np.mean(changes))
    se = float(np.std(changes, ddof=1) / np.sqrt(len(changes))) if len(changes) > 1 else None
    flat = abs(mean) < 0.05 or (se is not None and abs(mean) <= 2 * se)
    return {"from_step": start, "eta_change": mean, "eta_change_se": se, "seeds": len(changes), "flat": bool(flat)}


def by_wind(rows: Sequence[dict[str, Any]], fraction: float = 0.2) -> list[dict[str, Any]]:
    """Per variant and wind: the change in eta over the last ``fraction`` of training (the
    curve's test, :func:`last_fifth_change`, on the snapshots flown at that wind) and the
    eta of the last snapshot, mean over seeds."""
    out = []
    for variant in dict.fromkeys(r["variant"] for r in rows):
        mine = [r for r in rows if r["variant"] == variant]
        for u in sorted({r["wind_mps"] for r in mine}):
            at_u = [r for r in mine if r["wind_mps"] == u]
            runs = []
            finals = []
            for seed in sorted({r["seed"] for r in at_u}):
                curve = sorted((r for r in at_u if r["seed"] == seed), key=lambda r: r["step"])
                runs.append({"curve": curve})
                finals.append(curve[-1]["eta_mean"])
            c = last_fifth_change(runs, fraction)
            out.append(
                {
                    "variant": variant,
                    "wind_mps": u,
                    "final_eta": sum(finals) / len(finals),
                    **(c or {"from_step": None, "eta_change": None, "eta_change_se": None, "seeds": 0, "flat": None}),
                }
            )
    return out


def figure(rows: Sequence[dict[str, Any]], labels: dict[str, str], path: Path, title: str) -> Path | None:
    """eta against training time, one panel per wind: thin lines per seed, thick their mean."""
    if not rows:
        return None
    # lazy: load matplotlib, which importing this module does not need
    from thermalsoar.training.experiments.plot_style import _save, plt

    winds = sorted({r["wind_mps"] for r in rows})
    cols = min(4, len(winds))
    nrows = -(-len(winds) // cols)
    fig, axes = plt.subplots(nrows, cols, figsize=(4.2 * cols, 3.4 * nrows), squeeze=False, sharex=True)
    for ax, u in zip(axes.flat, winds):
        for i, variant in enumerate(dict.fromkeys(r["variant"] for r in rows)):
            color = f"C{i % 10}"
            curves = []
            for seed in sorted({r["seed"] for r in rows if r["variant"] == variant}):
                pts = sorted(
                    (r["step"], r["eta_mean"])
                    for r in rows
                    if r["variant"] == variant and r["seed"] == seed and r["wind_mps"] == u
                )
                if pts:
                    x, y = np.array(pts, float).T
                    ax.plot(x, y, color=color, lw=0.8, alpha=0.35)
                    curves.append((x, y))
            if curves:
                end = min(x[-1] for x, _ in curves)
                grid = np.linspace(0.0, end, 40) if end > 0 else np.zeros(1)
                mean = np.mean([np.interp(grid, x, y) for x, y in curves], axis=0)
                ax.plot(grid, mean, color=color, lw=2, label=labels.get(variant, variant))
        ax.axhline(0.0, color="k", ls="--", lw=0.8)
        ax.set_title(f"u = {u:g} m/s")
        ax.set_ylim(max(-1.5, ax.get_ylim()[0]), 1.05)
        ax.set_xlabel("learning time (simulated s)")
        ax.set_ylabel("eta")
    for ax in list(axes.flat)[len(winds) :]:
        ax.axis("off")
    axes.flat[0].legend(fontsize=8)
    return _save(fig, path, title)


def finished_jobs(out: Path) -> list[dict[str, Any]]:
    """The ``result.json`` of every finished job under ``out/runs``, with its run folder."""
    jobs = []
    for path in sorted((Path(out) / "runs").glob("*/seed_*/result.json")):
        job = json.loads(path.read_text())
        job["run_dir"] = str(path.parent)
        jobs.append(job)
    return jobs
